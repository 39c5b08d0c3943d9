//! Flutter analyses of the wing: linear flutter and divergence, the harmonic-balance
//! equations of stall flutter with their branches and boundary, and the time-domain
//! simulation that checks them.

pub mod branches;
pub mod harmonic_balance;
pub mod linear;
pub mod section;
pub mod simulate;
pub mod time_domain;

pub use linear::{
    divergence_speed, linear_flutter_table, pade_eigenvalues, pade_flutter, ug_flutter, ug_sweep,
    FlutterPoint, LinearFlutterResult, LinearSettings, UgBranch, UgPoint,
};
pub use section::{AeroelasticSection, SectionModel};

/// The linear rows of Table 1 for a wing and an airfoil model: the Padé state space and the
/// U-g method (typical section, spanwise modes) with the thesis's single-lag Theodorsen
/// function, then the linear harmonic-balance (HBM) row with the model's linear
/// coefficients; with `exact_theodorsen`, the U-g rows with the exact Theodorsen function
/// follow. `stallfit tables 1` prints them all; the pipeline's report the single-lag and HBM
/// rows.
pub fn table1_rows(
    wing: &crate::structure::Wing,
    aero: crate::aero::AirfoilModel,
    exact_theodorsen: bool,
) -> crate::Result<Vec<LinearFlutterResult>> {
    use crate::aero::theodorsen::TheodorsenModel;
    let settings = LinearSettings::default();
    let mut rows = linear_flutter_table(wing, TheodorsenModel::THESIS_SINGLE_LAG, &settings)?;
    rows.push(harmonic_balance::hbm_table1_row(wing, aero)?);
    if exact_theodorsen {
        rows.extend(linear_flutter_table(
            wing,
            TheodorsenModel::Exact,
            &settings,
        )?);
    }
    Ok(rows)
}
