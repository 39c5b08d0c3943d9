//! Limit-cycle branches of the harmonic-balance equations: static equilibria (the path the
//! branches start from), the onset of each solution family, continuation in amplitude and
//! by pseudo-arclength, and the flutter boundary against root angle.

mod continuation;
mod damping;
mod onset;
mod root_angle;
mod statics;

pub use continuation::{
    arclength_branch, limit_cycle_at_speed, limit_cycle_branch, limit_cycle_branch_of,
};
pub use damping::{damped_cycle, damping_path, DampedCycle};
pub use onset::{
    flutter_boundary, flutter_boundary_observed, flutter_boundary_of, flutter_onset,
    flutter_onset_of, BranchFamily,
};
pub use root_angle::{root_angle_branch, RootAngleGrid, RootAnglePoint};
pub use statics::{static_path, statics, StaticPoint};

use serde::Serialize;

/// A limit-cycle point with its branch family.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LimitCyclePoint {
    /// The converged harmonic-balance solution (its residual is in it).
    pub point: crate::flutter::harmonic_balance::HarmonicBalancePoint,
    /// `torsion` when the torsion amplitude dominates the bending amplitude
    /// (`q̃2s > |q̃1|`), else `bending` (the ~3 Hz family of ERRATA.md); `divergence` when
    /// the frequency collapsed to zero (below [`DIVERGENCE_FREQUENCY_HZ`]): a static
    /// divergence, not a limit cycle.
    pub family: &'static str,
}

/// Below this frequency a harmonic-balance solution is not an oscillation but a static
/// divergence (its frequency collapsed to zero), Hz. The wing's slowest mode is near 3 Hz.
pub const DIVERGENCE_FREQUENCY_HZ: f64 = 1e-3;

/// The label of a converged solution: `divergence` when its frequency collapsed below
/// [`DIVERGENCE_FREQUENCY_HZ`], else its family (`torsion` or `bending`).
pub(crate) fn family(p: &crate::flutter::harmonic_balance::HarmonicBalancePoint) -> &'static str {
    if p.frequency_hz.abs() < DIVERGENCE_FREQUENCY_HZ {
        "divergence"
    } else if p.q2s.abs() >= p.x[2].hypot(p.x[3]) {
        "torsion"
    } else {
        "bending"
    }
}

/// The static twist `q̃2o` at speed `u`, interpolated on a static path.
pub(crate) fn static_q2o(path: &[StaticPoint], u: f64) -> Option<f64> {
    let i = path
        .windows(2)
        .position(|w| w[0].speed_mps <= u && u <= w[1].speed_mps)?;
    let (a, b) = (path[i], path[i + 1]);
    let t = (u - a.speed_mps) / (b.speed_mps - a.speed_mps);
    Some(a.q2o + t * (b.q2o - a.q2o))
}

/// Settings of the limit-cycle searches.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BranchSettings {
    /// Highest speed of the static path and of the seeds, m/s (40).
    pub max_speed_mps: f64,
    /// Residual norm a point must reach (1e-10; every reported point is below it).
    pub tolerance: f64,
}

impl Default for BranchSettings {
    fn default() -> Self {
        Self {
            max_speed_mps: 40.0,
            tolerance: 1e-10,
        }
    }
}
