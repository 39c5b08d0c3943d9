//! Flutter analyses of the wing: linear flutter and divergence, the harmonic-balance
//! equations of stall flutter with their branches and boundary, the time-domain simulation
//! that checks them, the stability of each cycle ([`floquet`]), and a whole study computed
//! once for the tables and figures ([`study`]).

pub mod branches;
pub mod floquet;
pub mod harmonic_balance;
pub mod linear;
pub mod section;
pub mod simulate;
pub mod study;
pub mod time_domain;

pub use linear::{
    divergence_speed, linear_flutter_table, pade_eigenvalues, pade_flutter, ug_flutter, ug_sweep,
    FlutterPoint, LinearFlutterResult, LinearMethod, LinearSettings, UgBranch, UgPoint,
};
pub use section::{AeroelasticSection, SectionModel};

/// The linear rows of Table 1 for a wing and an airfoil model: the Padé state space and the
/// U-g method (typical section, spanwise modes) with the model's lift slope, apparent-mass
/// coefficients and single-lag constants, then the linear harmonic-balance (HBM) row; with `exact_theodorsen`, the U-g rows with the exact Theodorsen function
/// follow. `stallfit tables 1` prints them all; the pipeline's report the single-lag and HBM
/// rows.
pub fn table1_rows(
    wing: &crate::structure::Wing,
    aero: crate::aero::AirfoilModel,
    exact_theodorsen: bool,
) -> crate::Result<Vec<LinearFlutterResult>> {
    use crate::aero::theodorsen::TheodorsenModel;
    let settings = LinearSettings::default();
    let lag = TheodorsenModel::SingleLag {
        lambda1: aero.lift.linear.lambda1,
        lambda2: aero.lift.linear.lambda2,
    };
    let mut rows = linear_flutter_table(wing, &aero, lag, &settings)?;
    rows.push(harmonic_balance::hbm_table1_row(wing, aero)?);
    if exact_theodorsen {
        rows.extend(linear_flutter_table(
            wing,
            &aero,
            TheodorsenModel::Exact,
            &settings,
        )?);
    }
    Ok(rows)
}

/// Where flutter solutions `(speed m/s, frequency Hz)` of `wing` lie outside the conditions
/// `fit` was fitted to: their Mach numbers (by the wing's speed of sound) and reduced
/// frequencies `k = ω b / U` against the fit file's data range. One sentence per condition
/// that some solutions leave, naming `what`, how many and their span; empty when all lie
/// inside or the fit file records no range (the published sets).
pub fn outside_fitted_range(
    fit: &crate::aero::FitTable,
    wing: &crate::structure::Wing,
    what: &str,
    solutions: &[(f64, f64)],
) -> Vec<String> {
    let Some(range) = &fit.provenance.data_range else {
        return Vec::new();
    };
    let conditions = solutions.iter().map(|&(u, f)| {
        (
            u / wing.speed_of_sound(),
            std::f64::consts::TAU * f * wing.semichord_m() / u,
        )
    });
    let mut out = Vec::new();
    let mut report = |name: &str, values: Vec<f64>, span: Option<[f64; 2]>| {
        let Some([lo, hi]) = span else { return };
        let outside: Vec<f64> = values.into_iter().filter(|v| *v < lo || *v > hi).collect();
        if outside.is_empty() {
            return;
        }
        let (a, b) = outside
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(*v), b.max(*v))
            });
        let at = if (b - a).abs() < 5e-4 {
            format!("{a:.3}")
        } else {
            format!("{a:.3}-{b:.3}")
        };
        out.push(format!(
            "{what}: {} of {} solution(s) at {name} {at}, outside the fit's data ({name} {lo:.3}-{hi:.3}): the model is extrapolated there",
            outside.len(),
            solutions.len()
        ));
    };
    report(
        "Mach",
        conditions.clone().map(|c| c.0).collect(),
        range.mach,
    );
    report(
        "k",
        conditions.map(|c| c.1).collect(),
        Some(range.reduced_frequency),
    );
    out
}
