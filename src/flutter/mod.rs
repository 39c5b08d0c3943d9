//! Flutter analyses of the wing: linear flutter and divergence, the harmonic-balance
//! equations of stall flutter with their branches and boundary, the time-domain simulation
//! that checks them, the stability of each cycle ([`floquet`]), and a whole study computed
//! once for the tables and figures ([`study`]).

pub mod branches;
pub mod floquet;
pub mod harmonic_balance;
pub mod linear;
pub mod matched_mach;
pub mod multi_harmonic;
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

/// The conditions of one flutter solution that a fit's data range judges: its speed (hence
/// Mach number) and, where it has them, its frequency (hence `k`) and the stall station's
/// mean angle and amplitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolutionConditions {
    /// Flow speed, m/s.
    pub speed_mps: f64,
    /// Frequency, Hz (`None`: a static equilibrium).
    pub frequency_hz: Option<f64>,
    /// The stall station's mean angle, degrees (`None`: not judged, as in linear flutter).
    pub mean_angle_deg: Option<f64>,
    /// The stall station's amplitude, degrees (`None`: an infinitesimal or no motion).
    pub amplitude_deg: Option<f64>,
}

impl SolutionConditions {
    /// A linear flutter solution (an infinitesimal motion).
    pub fn linear(speed_mps: f64, frequency_hz: f64) -> Self {
        Self {
            speed_mps,
            frequency_hz: Some(frequency_hz),
            mean_angle_deg: None,
            amplitude_deg: None,
        }
    }

    /// A static equilibrium at the stall station's mean angle (no frequency, no amplitude).
    pub fn steady(speed_mps: f64, mean_angle_deg: f64) -> Self {
        Self {
            speed_mps,
            frequency_hz: None,
            mean_angle_deg: Some(mean_angle_deg),
            amplitude_deg: None,
        }
    }
}

impl From<&harmonic_balance::HarmonicBalancePoint> for SolutionConditions {
    fn from(p: &harmonic_balance::HarmonicBalancePoint) -> Self {
        Self {
            speed_mps: p.speed_mps,
            frequency_hz: Some(p.frequency_hz),
            mean_angle_deg: Some(p.mean_angle_deg),
            amplitude_deg: Some(p.amplitude_deg),
        }
    }
}

/// Where flutter solutions of `wing` lie outside the conditions `fit` was fitted to: their
/// Mach numbers (by the wing's speed of sound), reduced frequencies `k = ω b / U` and, for
/// limit cycles, the stall station's mean angle and amplitude, against the fit file's data
/// range. One sentence per condition that some solutions leave, naming `what`, how many and
/// their span; empty when all lie inside or the fit file records no range (the published
/// sets).
pub fn outside_fitted_range(
    fit: &crate::aero::FitTable,
    wing: &crate::structure::Wing,
    what: &str,
    solutions: &[SolutionConditions],
) -> Vec<String> {
    use crate::aero::Condition;
    let Some(range) = &fit.provenance.data_range else {
        return Vec::new();
    };
    let value = |c: Condition, s: &SolutionConditions| match c {
        Condition::Mach => Some(s.speed_mps / wing.speed_of_sound()),
        Condition::ReducedFrequency => s
            .frequency_hz
            .map(|f| std::f64::consts::TAU * f * wing.semichord_m() / s.speed_mps),
        Condition::MeanAngle => s.mean_angle_deg,
        Condition::Amplitude => s.amplitude_deg,
    };
    let mut out = Vec::new();
    for condition in [
        Condition::Mach,
        Condition::ReducedFrequency,
        Condition::MeanAngle,
        Condition::Amplitude,
    ] {
        let Some([lo, hi]) = range.span(condition) else {
            continue;
        };
        let outside: Vec<f64> = solutions
            .iter()
            .filter_map(|s| value(condition, s))
            .filter(|v| !range.outside(&[(condition, *v)]).is_empty())
            .collect();
        if outside.is_empty() {
            continue;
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
        let name = condition.name();
        out.push(format!(
            "{what}: {} of {} solution(s) at {name} {at}, outside the fit's data ({name} {lo:.3}-{hi:.3}): the model is extrapolated there",
            outside.len(),
            solutions.len()
        ));
    }
    out
}
