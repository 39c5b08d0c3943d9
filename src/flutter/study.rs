//! A stall-flutter study of one wing and airfoil, computed once: the static paths, the
//! limit-cycle branches and the flutter boundary of each family, every cycle with its
//! stability. The pipeline's tables and Figures 10-12 are drawn from the same study, so a
//! report's Figure 12 is its boundary.csv.

use super::branches::{
    flutter_boundaries_observed, limit_cycle_branch_ended, split_boundary, static_path,
    BranchFamily, BranchSettings, LimitCyclePoint, RootAnglePoint, StaticPoint,
};
use super::floquet::{boundary_stability, branch_stability, BranchStability, FloquetSettings};
use super::harmonic_balance::FlutterModel;
use super::multi_harmonic::{
    boundary_stability_by_balance, branch_stability_by_balance, BalanceSettings, BalancedStability,
};
use crate::aero::AirfoilModel;
use crate::error::{Error, Result};
use crate::structure::Wing;
use rayon::prelude::*;

/// The grids of a study.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StudyGrids {
    /// Root angles of the static paths and limit-cycle branches, degrees (1, 5, 10, 15: the
    /// thesis's Figures 10 and 11).
    pub branch_root_angles_deg: Vec<f64>,
    /// Speeds of the static paths, m/s (0.5 to 30 by 0.5).
    pub static_speeds_mps: Vec<f64>,
    /// Largest stall-station amplitude of a branch, degrees (16).
    pub max_amplitude_deg: f64,
    /// Amplitude step of a branch, degrees (0.5).
    pub amplitude_step_deg: f64,
    /// Root angles of the boundary, degrees (0 to 15 by 0.25: Figure 12).
    pub boundary_root_angles_deg: Vec<f64>,
    /// Stall-station amplitude that defines the boundary, degrees (1).
    pub boundary_amplitude_deg: f64,
    /// Families whose boundary is found (torsion and bending).
    pub boundary_families: Vec<BranchFamily>,
}

impl StudyGrids {
    /// Refuses amplitudes, an amplitude step and speeds that are not positive, and root angles
    /// outside the range of the model.
    pub fn validate(&self) -> Result<()> {
        crate::aero::check_amplitude_deg("boundary_amplitude_deg", self.boundary_amplitude_deg)?;
        crate::aero::check_amplitude_deg("max_amplitude_deg", self.max_amplitude_deg)?;
        for &d in self
            .boundary_root_angles_deg
            .iter()
            .chain(&self.branch_root_angles_deg)
        {
            crate::aero::check_angle_deg("root_angle_deg", d)?;
        }
        crate::aero::check_amplitude_deg("amplitude_step_deg", self.amplitude_step_deg)?;
        for &u in &self.static_speeds_mps {
            if !(u.is_finite() && u > 0.0) {
                return Err(crate::error::invalid(
                    "static_speeds_mps",
                    u,
                    "must be positive",
                ));
            }
        }
        Ok(())
    }
}

impl Default for StudyGrids {
    fn default() -> Self {
        Self {
            branch_root_angles_deg: vec![1.0, 5.0, 10.0, 15.0],
            static_speeds_mps: (1..=60).map(|i| 0.5 * f64::from(i)).collect(),
            max_amplitude_deg: 16.0,
            amplitude_step_deg: 0.5,
            boundary_root_angles_deg: (0..=60).map(|i| 0.25 * f64::from(i)).collect(),
            boundary_amplitude_deg: 1.0,
            boundary_families: vec![BranchFamily::Torsion, BranchFamily::Bending],
        }
    }
}

/// How a study finds each cycle's stability.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StudyStability {
    /// Shooting the time-domain orbit from each cycle ([`crate::flutter::floquet`]).
    Shooting(FloquetSettings),
    /// From each cycle balanced to several harmonics ([`crate::flutter::multi_harmonic`]).
    Balanced {
        /// Hill's matrix or the monodromy along the cycle.
        method: BalancedStability,
        /// The balance's settings (raised per cycle where a slow cycle needs more).
        settings: BalanceSettings,
    },
}

impl Default for StudyStability {
    fn default() -> Self {
        StudyStability::Shooting(FloquetSettings::default())
    }
}

impl StudyStability {
    /// The stability of every cycle of a branch of `equations`.
    pub fn of_branch(
        &self,
        equations: &FlutterModel,
        points: &[LimitCyclePoint],
    ) -> BranchStability {
        match self {
            StudyStability::Shooting(f) => branch_stability(equations, points, f),
            StudyStability::Balanced { method, settings } => {
                branch_stability_by_balance(equations, points, *method, settings)
            }
        }
    }

    /// The stability of every cycle of a boundary of `wing` with air loads `aero`.
    pub fn of_boundary(
        &self,
        wing: &Wing,
        aero: AirfoilModel,
        points: &[RootAnglePoint],
    ) -> BranchStability {
        match self {
            StudyStability::Shooting(f) => boundary_stability(wing, aero, points, f),
            StudyStability::Balanced { method, settings } => {
                boundary_stability_by_balance(wing, &|_| aero, points, *method, settings)
            }
        }
    }
}

/// The static path at one root angle.
#[derive(Debug)]
pub struct StudiedPath {
    /// Root angle, radians.
    pub root_angle_rad: f64,
    /// The equilibria found from low speed.
    pub points: Vec<StaticPoint>,
    /// Why the path stopped early, if it did.
    pub end: Option<Error>,
}

/// A limit-cycle branch at one root angle with each cycle's stability.
#[derive(Debug)]
pub struct StudiedBranch {
    /// Root angle, radians.
    pub root_angle_rad: f64,
    /// The branch's cycles, smallest amplitude first.
    pub points: Vec<LimitCyclePoint>,
    /// Why the branch stopped before the largest amplitude, if it did.
    pub end: Option<super::branches::BranchEnd>,
    /// Each cycle's stability.
    pub stability: BranchStability,
}

/// One family's flutter boundary with each boundary cycle's stability.
#[derive(Debug)]
pub struct StudiedBoundary {
    /// The family.
    pub family: BranchFamily,
    /// The boundary points found.
    pub points: Vec<RootAnglePoint>,
    /// Each point's stability.
    pub stability: BranchStability,
    /// Root angles (radians) without a point, and why.
    pub failed: Vec<(f64, Error)>,
}

/// What a study found.
#[derive(Debug)]
pub struct StallFlutterStudy {
    /// Static paths, one per branch root angle (an angle whose path failed is left out and
    /// named in `failures`).
    pub static_paths: Vec<StudiedPath>,
    /// Branches, one per branch root angle whose branch was found.
    pub branches: Vec<StudiedBranch>,
    /// Root angles (radians) whose static path or branch was not found, and why.
    pub failures: Vec<(f64, Error)>,
    /// Boundaries, one per family of the grids.
    pub boundaries: Vec<StudiedBoundary>,
}

impl StallFlutterStudy {
    /// The boundary of `family`, if it was studied.
    pub fn boundary(&self, family: BranchFamily) -> Option<&StudiedBoundary> {
        self.boundaries.iter().find(|b| b.family == family)
    }
}

/// Runs the study of `wing` with airfoil `aero` on `grids` (branches in parallel), each
/// cycle's stability found as `stability` says.
pub fn study(
    wing: &Wing,
    aero: AirfoilModel,
    grids: &StudyGrids,
    settings: &BranchSettings,
    stability: &StudyStability,
) -> Result<StallFlutterStudy> {
    crate::aero::check_amplitude_deg("max_amplitude_deg", grids.max_amplitude_deg)?;
    crate::aero::check_amplitude_deg("amplitude_deg", grids.boundary_amplitude_deg)?;
    let roots: Vec<f64> = grids
        .branch_root_angles_deg
        .iter()
        .map(|d| crate::aero::check_angle_deg("root_angle_deg", *d).map(f64::to_radians))
        .collect::<Result<_>>()?;
    let mut out = StallFlutterStudy {
        static_paths: Vec::new(),
        branches: Vec::new(),
        failures: Vec::new(),
        boundaries: Vec::new(),
    };
    let per_root: Vec<_> = roots
        .par_iter()
        .map(|&r| {
            let path = static_path(wing, aero, r, &grids.static_speeds_mps);
            let branch = limit_cycle_branch_ended(
                wing,
                aero,
                r,
                grids.max_amplitude_deg.to_radians(),
                grids.amplitude_step_deg.to_radians(),
                BranchFamily::Torsion,
                settings,
            )
            .and_then(|b| {
                let equations = FlutterModel::new(wing, aero, r)?;
                let stability = stability.of_branch(&equations, &b.points);
                Ok(StudiedBranch {
                    root_angle_rad: r,
                    points: b.points,
                    end: b.end,
                    stability,
                })
            });
            (r, path, branch)
        })
        .collect();
    for (r, path, branch) in per_root {
        match path {
            Ok((points, end)) => out.static_paths.push(StudiedPath {
                root_angle_rad: r,
                points,
                end,
            }),
            Err(e) => out.failures.push((r, e)),
        }
        match branch {
            Ok(b) => out.branches.push(b),
            Err(e) => out.failures.push((r, e)),
        }
    }
    let angles: Vec<f64> = grids
        .boundary_root_angles_deg
        .iter()
        .map(|d| d.to_radians())
        .collect();
    let boundaries = flutter_boundaries_observed(
        wing,
        aero,
        &angles,
        grids.boundary_amplitude_deg.to_radians(),
        &grids.boundary_families,
        settings,
        &|_, _| {},
    );
    for (&family, results) in grids.boundary_families.iter().zip(boundaries) {
        let (points, failed) = split_boundary(results);
        let stability = stability.of_boundary(wing, aero, &points);
        out.boundaries.push(StudiedBoundary {
            family,
            points,
            stability,
            failed,
        });
    }
    Ok(out)
}
