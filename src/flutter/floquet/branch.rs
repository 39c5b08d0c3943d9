//! The stability of a whole branch or boundary: per-point results, where stability changes,
//! the onset's kind, and a paragraph for a person.

use super::{
    cycle_stability_near, CycleStability, FloquetSettings, OnsetCriticality, ShootingHint,
    StabilityLoss,
};
use crate::aero::AirfoilModel;
use crate::error::{Error, Result};
use crate::flutter::branches::{LimitCyclePoint, RootAnglePoint};
use crate::flutter::harmonic_balance::FlutterModel;
use crate::structure::Wing;
use rayon::prelude::*;

/// The stability of every point of a branch (or of a boundary), with where it changes.
#[derive(Debug, Default)]
pub struct BranchStability {
    /// Per point: the cycle's orbit and multipliers, `None` where they were not found.
    pub cycles: Vec<Option<CycleStability>>,
    /// Per point: the kind of loss between the point before and this one
    /// ([`stability_changes`]).
    pub changes: Vec<Option<StabilityLoss>>,
    /// The points without a result (index, why): counted and reported, never dropped.
    pub failures: Vec<(usize, Error)>,
}

impl BranchStability {
    /// Gathers per-point results.
    pub fn of(results: Vec<Result<CycleStability>>) -> Self {
        let mut cycles = Vec::with_capacity(results.len());
        let mut failures = Vec::new();
        for (i, r) in results.into_iter().enumerate() {
            match r {
                Ok(s) => cycles.push(Some(s)),
                Err(e) => {
                    cycles.push(None);
                    failures.push((i, e));
                }
            }
        }
        // A cycle whose orbit is another's has no verdict to change from or to.
        let changes = stability_changes(
            &cycles
                .iter()
                .map(|c| c.as_ref().filter(|s| s.is_of_the_balance_cycle()))
                .collect::<Vec<_>>(),
        );
        Self {
            cycles,
            changes,
            failures,
        }
    }

    /// Point `i`'s stability, if found.
    pub fn at(&self, i: usize) -> Option<&CycleStability> {
        self.cycles.get(i).and_then(Option::as_ref)
    }

    /// The first cycle that is not neutral: a branch that starts inside one straight piece of
    /// the static curves rises vertically at the linear flutter speed through neutral cycles
    /// until the motion reaches a break point, and its onset is judged where it leaves them.
    fn first_decided(&self) -> Option<usize> {
        (0..self.cycles.len()).find(|&i| self.at(i).is_some_and(|s| !s.neutral()))
    }

    /// The onset's kind, from the branch's first cycle that is not neutral.
    pub fn onset(&self) -> Option<OnsetCriticality> {
        onset_criticality(self.first_decided().and_then(|i| self.at(i)))
    }

    /// One paragraph for a person: the onset's kind, the stretches of the branch by stability
    /// (amplitudes and speeds of `points`, the branch the results are of) and the points
    /// without a result.
    pub fn describe(&self, points: &[LimitCyclePoint]) -> String {
        let balanced = self
            .cycles
            .iter()
            .flatten()
            .any(|c| c.orbit.closure == super::OrbitClosure::Balanced);
        let mut s = String::from(if balanced {
            "stability (Floquet multipliers of the multi-harmonic balance's cycle):"
        } else {
            "stability (Floquet multipliers of the time-domain orbit):"
        });
        if let (Some(kind), Some(i)) = (self.onset(), self.first_decided()) {
            let p = &points[i].point;
            s += &format!(
                " the onset is {} (the {:.2}-deg cycle at {:.2} m/s is {}{});",
                kind.name(),
                p.amplitude_deg,
                p.speed_mps,
                self.at(i).map_or("unknown", CycleStability::label),
                if i > 0 {
                    ", the smaller ones being neutral or without an orbit"
                } else {
                    ""
                }
            );
        }
        let mut i = 0;
        let mut stretches = Vec::new();
        while i < points.len() {
            let label = self.at(i).map_or("unknown", CycleStability::label);
            let mut j = i;
            while j + 1 < points.len()
                && self.at(j + 1).map_or("unknown", CycleStability::label) == label
            {
                j += 1;
            }
            let (a, b) = (&points[i].point, &points[j].point);
            stretches.push(format!(
                "{label} from {:.2} to {:.2} deg ({:.2}-{:.2} m/s)",
                a.amplitude_deg, b.amplitude_deg, a.speed_mps, b.speed_mps
            ));
            i = j + 1;
        }
        s += &format!(" {}", stretches.join("; "));
        if let Some((i, e)) = self.failures.first() {
            s += &format!(
                "; {} of {} cycles without an orbit (first, point {}: {e})",
                self.failures.len(),
                points.len(),
                i + 1
            );
        }
        s
    }
}

/// Points shot in turn, each from its neighbour's hint ([`ShootingHint`]); the runs go in
/// parallel, each from a cold start at its first point. A fixed length, so that the results
/// do not depend on the number of threads.
const RUN_LENGTH: usize = 12;

/// The stability of each of `points` by `shoot` (a point and its neighbour's hint, if any):
/// in runs of [`RUN_LENGTH`] points in parallel, each point after a run's first started from
/// its neighbour's hint, and from its own balance alone when the neighbour is neutral or
/// without an orbit, or when the hinted start fails.
fn stability_in_runs<P: Sync>(
    points: &[P],
    shoot: impl Fn(&P, Option<&ShootingHint>) -> Result<(CycleStability, Option<ShootingHint>)> + Sync,
) -> BranchStability {
    BranchStability::of(
        points
            .par_chunks(RUN_LENGTH)
            .flat_map_iter(|run| {
                let mut hint: Option<ShootingHint> = None;
                let shoot = &shoot;
                run.iter().map(move |p| {
                    let hinted = hint.as_ref().and_then(|h| shoot(p, Some(h)).ok());
                    match hinted.map_or_else(|| shoot(p, None), Ok) {
                        Ok((stability, handed_on)) => {
                            hint = handed_on;
                            Ok(stability)
                        }
                        Err(e) => {
                            hint = None;
                            Err(e)
                        }
                    }
                })
            })
            .collect(),
    )
}

/// [`cycle_stability`](super::cycle_stability) of every point of a branch of `equations`,
/// in runs of 12 points in parallel, each point after a run's first shot from its
/// neighbour's orbit where it can be: its balance moved by the neighbour's correction, the
/// neighbour's monodromy matrix as the first Newton matrix; from its own balance alone after
/// a neutral neighbour or none, or when the orbit found lies more than 1 % farther from its
/// balance than the neighbour's.
pub fn branch_stability(
    equations: &FlutterModel,
    points: &[LimitCyclePoint],
    settings: &FloquetSettings,
) -> BranchStability {
    stability_in_runs(points, |p, hint| {
        cycle_stability_near(equations, &p.point, settings, hint)
    })
}

/// [`cycle_stability`](super::cycle_stability) of every point of a flutter boundary (each
/// at its own root angle), in runs as [`branch_stability`] does.
pub fn boundary_stability(
    wing: &Wing,
    aero: AirfoilModel,
    points: &[RootAnglePoint],
    settings: &FloquetSettings,
) -> BranchStability {
    boundary_stability_by(wing, &|_| aero, points, settings)
}

/// [`boundary_stability`] with each point's own air loads, `aero_of(point)` (a Mach-dependent
/// fit at the point's Mach number).
pub fn boundary_stability_by(
    wing: &Wing,
    aero_of: &(dyn Fn(&RootAnglePoint) -> AirfoilModel + Sync),
    points: &[RootAnglePoint],
    settings: &FloquetSettings,
) -> BranchStability {
    stability_in_runs(points, |p, hint| {
        let equations = FlutterModel::new(wing, aero_of(p), p.root_angle_rad)?;
        cycle_stability_near(&equations, &p.cycle.point, settings, hint)
    })
}

/// Where stability changes along a branch: entry `i` is the kind of loss between point
/// `i - 1` and point `i` (read from the unstable side's critical multiplier), `None` where
/// nothing changes or either side is unknown.
pub fn stability_changes(stabilities: &[Option<&CycleStability>]) -> Vec<Option<StabilityLoss>> {
    let mut out = vec![None; stabilities.len()];
    for i in 1..stabilities.len() {
        if let (Some(a), Some(b)) = (stabilities[i - 1], stabilities[i]) {
            if a.stable() != b.stable() {
                let unstable = if a.stable() { b } else { a };
                out[i] = unstable.instability();
            }
        }
    }
    out
}

/// Whether the branch's onset is sub- or supercritical, from its first (smallest) cycle's
/// stability; `None` when that is unknown.
pub fn onset_criticality(first: Option<&CycleStability>) -> Option<OnsetCriticality> {
    first.map(|s| {
        if s.stable() {
            OnsetCriticality::Supercritical
        } else {
            OnsetCriticality::Subcritical
        }
    })
}
