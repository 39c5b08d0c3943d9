//! Limit-cycle branches of the harmonic-balance equations: static equilibria (the path the
//! branches start from), the onset of each solution family, continuation in amplitude and
//! by pseudo-arclength, and the flutter boundary against root angle.

mod band;
mod continuation;
mod damping;
mod onset;
mod root_angle;
mod statics;

pub use band::{
    bands_for, boundary_band, cycle_families, other_families, BoundaryBand, DrawOnset,
    FAMILY_FREQUENCY_GAP,
};
pub use continuation::{
    arclength_branch, limit_cycle_at_speed, limit_cycle_branch, limit_cycle_branch_ended,
    limit_cycle_branch_of, Branch, BranchEnd, BRANCH_START_AMPLITUDE_RAD,
};
pub use damping::{
    bending_damping_path, bending_unknown, damped_bending_cycle, damped_cycle, damping_path,
    DampedBendingCycle, DampedCycle, DampingMarch,
};
pub use onset::{
    flutter_boundaries_observed, flutter_boundary, flutter_boundary_observed, flutter_boundary_of,
    flutter_onset, flutter_onset_of, flutter_onsets, split_boundary, BranchFamily,
};
pub use root_angle::{
    root_angle_branch, RootAngleBranchEnd, RootAngleGrid, RootAnglePoint, RootAngleStop,
};
pub use statics::{static_path, statics, StaticPoint};

use crate::flutter::harmonic_balance::unknown;
use crate::numeric::newton::NewtonSettings;
use serde::Serialize;

/// What a converged harmonic-balance solution is: a limit cycle of one of the two solution
/// families, or a static divergence.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum CycleKind {
    /// A torsion-dominated limit cycle (`q̃2s > |q̃1|`).
    Torsion,
    /// A bending-type limit cycle (the ~3 Hz family of docs/ERRATA.md).
    Bending,
    /// A solution whose frequency collapsed to zero (below [`DIVERGENCE_FREQUENCY_HZ`]): a
    /// static divergence, not a limit cycle.
    Divergence,
}

impl CycleKind {
    /// `torsion`, `bending` or `divergence` (the `branch` column of the tables).
    pub fn name(self) -> &'static str {
        match self {
            CycleKind::Torsion => "torsion",
            CycleKind::Bending => "bending",
            CycleKind::Divergence => "divergence",
        }
    }

    /// The solution family of a limit cycle; `None` for a divergence.
    pub fn family(self) -> Option<BranchFamily> {
        match self {
            CycleKind::Torsion => Some(BranchFamily::Torsion),
            CycleKind::Bending => Some(BranchFamily::Bending),
            CycleKind::Divergence => None,
        }
    }
}

/// The limit-cycle kind of a searched family.
impl From<BranchFamily> for CycleKind {
    fn from(family: BranchFamily) -> Self {
        match family {
            BranchFamily::Torsion => CycleKind::Torsion,
            BranchFamily::Bending => CycleKind::Bending,
        }
    }
}

/// A kind compares equal to its name (`p.family == "torsion"`).
impl PartialEq<&str> for CycleKind {
    fn eq(&self, other: &&str) -> bool {
        self.name() == *other
    }
}

impl std::fmt::Display for CycleKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A limit-cycle point with what it is.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LimitCyclePoint {
    /// The converged harmonic-balance solution (its residual is in it).
    pub point: crate::flutter::harmonic_balance::HarmonicBalancePoint,
    /// Its family, or a static divergence.
    pub family: CycleKind,
}

impl LimitCyclePoint {
    /// A converged cycle with its family's label (see [`CycleKind`]).
    pub fn of(point: crate::flutter::harmonic_balance::HarmonicBalancePoint) -> Self {
        Self {
            point,
            family: family(&point),
        }
    }
}

/// Below this frequency a harmonic-balance solution is not an oscillation but a static
/// divergence (its frequency collapsed to zero), Hz. The wing's slowest mode is near 3 Hz.
pub const DIVERGENCE_FREQUENCY_HZ: f64 = 1e-3;

/// What a converged solution is: a divergence when its frequency collapsed below
/// [`DIVERGENCE_FREQUENCY_HZ`], else its family (torsion when `q̃2s >= |q̃1|`).
pub(crate) fn family(p: &crate::flutter::harmonic_balance::HarmonicBalancePoint) -> CycleKind {
    if p.frequency_hz.abs() < DIVERGENCE_FREQUENCY_HZ {
        CycleKind::Divergence
    } else if p.q2s.abs() >= p.x[unknown::BENDING_SINE].hypot(p.x[unknown::BENDING_COSINE]) {
        CycleKind::Torsion
    } else {
        CycleKind::Bending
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
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BranchSettings {
    /// Highest speed of the static path and of the seeds, m/s (40).
    pub max_speed_mps: f64,
    /// Residual norm a point must reach (1e-10; every reported point is below it).
    pub tolerance: f64,
}

impl BranchSettings {
    /// Refuses a speed range or a tolerance that is not positive.
    pub fn validate(&self) -> crate::error::Result<()> {
        for (name, v) in [
            ("max_speed_mps", self.max_speed_mps),
            ("tolerance", self.tolerance),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(crate::error::invalid(name, v, "must be positive"));
            }
        }
        Ok(())
    }

    /// Newton at this tolerance within `max_iterations`.
    pub fn newton(&self, max_iterations: usize) -> NewtonSettings {
        NewtonSettings::new(self.tolerance, max_iterations)
    }
}

impl Default for BranchSettings {
    fn default() -> Self {
        Self {
            max_speed_mps: 40.0,
            tolerance: 1e-10,
        }
    }
}
