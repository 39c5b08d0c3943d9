//! A branch of the thesis balance taken to `H` harmonics, and its stability from Hill's
//! matrix: the same rows, each the cycle of the whole system at the row's amplitude.

use super::{
    balance_cycle, balance_cycle_from, balance_cycle_near, hill_stability, monodromy_stability,
    BalanceCycle, BalanceSettings, CycleConstraint,
};
use crate::error::Result;
use crate::flutter::branches::{LimitCyclePoint, RootAnglePoint};
use crate::flutter::floquet::{BranchStability, CycleStability};
use crate::flutter::harmonic_balance::FlutterModel;
use rayon::prelude::*;

/// Cycles solved in turn, each from its neighbour; the runs go in parallel, each from its
/// first point's thesis balance. A fixed length, so that results do not depend on the number
/// of threads.
const RUN_LENGTH: usize = 12;

/// How much farther from its thesis cycle than its neighbour's a cycle started from the
/// neighbour may lie (relative amplitude) before it is solved again from its own point.
const NEIGHBOUR_SLACK: f64 = 0.01;

/// The cycle of `settings.harmonics` harmonics for each thesis branch point of `points`,
/// at the point's stall-station amplitude (its speed found): started from the neighbour's
/// cycle where there is one, else (or when that fails) from the point's own balance.
pub fn balance_branch(
    equations: &FlutterModel,
    points: &[LimitCyclePoint],
    settings: &BalanceSettings,
) -> Vec<Result<BalanceCycle>> {
    points
        .par_chunks(RUN_LENGTH)
        .flat_map_iter(|run| {
            let mut previous: Option<BalanceCycle> = None;
            run.iter().map(move |p| {
                let constraint =
                    CycleConstraint::StallAmplitude(p.point.amplitude_deg.to_radians());
                let from_neighbour = previous
                    .as_ref()
                    .and_then(|c| balance_cycle_from(equations, c, constraint, settings).ok());
                let cycle = match from_neighbour {
                    Some(c) => Ok(c),
                    None => balance_cycle(equations, &p.point, constraint, settings),
                };
                previous = cycle.as_ref().ok().cloned();
                cycle
            })
        })
        .collect()
}

/// How a balanced cycle's Floquet multipliers are found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BalancedStability {
    /// Hill's matrix ([`hill_stability`]).
    Hill,
    /// The monodromy matrix along the balanced cycle ([`monodromy_stability`]).
    Monodromy,
}

impl BalancedStability {
    /// The stability of `cycle` by this method.
    pub fn of(
        self,
        equations: &FlutterModel,
        cycle: &BalanceCycle,
        balance_amplitude_deg: f64,
        settings: &BalanceSettings,
    ) -> Result<CycleStability> {
        match self {
            BalancedStability::Hill => {
                hill_stability(equations, cycle, balance_amplitude_deg, settings)
            }
            BalancedStability::Monodromy => {
                monodromy_stability(equations, cycle, balance_amplitude_deg, settings)
            }
        }
    }
}

/// The cycle of `settings.harmonics` harmonics (more where the cycle needs them:
/// [`BalanceSettings::resolving`]) at the thesis point's own speed (the cycle the shooting
/// closes), with its stability by `method`, started from `neighbour` (a cycle of the same
/// order and the thesis point it came from) when given; where the balance at the speed does
/// not converge (a family of cycles at one speed, or a start too far from the cycle), the
/// cycle at the point's amplitude. Returns the cycle too, for the next point.
pub fn cycle_stability_by_balance(
    equations: &FlutterModel,
    point: &LimitCyclePoint,
    neighbour: Option<(&BalanceCycle, &LimitCyclePoint)>,
    method: BalancedStability,
    settings: &BalanceSettings,
) -> Result<(CycleStability, BalanceCycle)> {
    let p = &point.point;
    let settings = &settings.resolving(p);
    let near = neighbour
        .filter(|(c, _)| c.harmonics == settings.harmonics)
        .and_then(|(c, from)| {
            let found = balance_cycle_near(
                equations,
                p,
                (c, &from.point),
                CycleConstraint::Speed,
                settings,
            )
            .ok()?;
            // A start from the neighbour may slide to another cycle at the same speed: keep
            // it only while it lies as near its thesis cycle as the neighbour did its own.
            let off = |c: &BalanceCycle, q: &LimitCyclePoint| {
                (c.amplitude_deg / q.point.amplitude_deg - 1.0).abs()
            };
            (off(&found, point) <= off(c, from) + NEIGHBOUR_SLACK).then_some(found)
        });
    let cycle = match near {
        Some(c) => c,
        None => balance_cycle(equations, p, CycleConstraint::Speed, settings).or_else(|_| {
            balance_cycle(
                equations,
                p,
                CycleConstraint::StallAmplitude(p.amplitude_deg.to_radians()),
                settings,
            )
        })?,
    };
    let stability = method.of(equations, &cycle, p.amplitude_deg, settings)?;
    Ok((stability, cycle))
}

/// [`cycle_stability_by_balance`] of every point of a branch: in runs of 12 points in
/// parallel, each point after a run's first started from its neighbour's cycle.
pub fn branch_stability_by_balance(
    equations: &FlutterModel,
    points: &[LimitCyclePoint],
    method: BalancedStability,
    settings: &BalanceSettings,
) -> BranchStability {
    BranchStability::of(
        points
            .par_chunks(RUN_LENGTH)
            .flat_map_iter(|run| {
                let mut previous: Option<(BalanceCycle, &LimitCyclePoint)> = None;
                run.iter().map(move |p| {
                    let neighbour = previous.as_ref().map(|(c, q)| (c, *q));
                    match cycle_stability_by_balance(equations, p, neighbour, method, settings) {
                        Ok((s, c)) => {
                            previous = Some((c, p));
                            Ok(s)
                        }
                        Err(e) => {
                            previous = None;
                            Err(e)
                        }
                    }
                })
            })
            .collect(),
    )
}

/// [`cycle_stability_by_balance`] of every point of a flutter boundary (each at its own root
/// angle, with its own air loads `aero_of(point)`), in parallel, each from its own point.
pub fn boundary_stability_by_balance(
    wing: &crate::structure::Wing,
    aero_of: &(dyn Fn(&RootAnglePoint) -> crate::aero::AirfoilModel + Sync),
    points: &[RootAnglePoint],
    method: BalancedStability,
    settings: &BalanceSettings,
) -> BranchStability {
    BranchStability::of(
        points
            .par_iter()
            .map(|p| {
                let equations = FlutterModel::new(wing, aero_of(p), p.root_angle_rad)?;
                cycle_stability_by_balance(&equations, &p.cycle, None, method, settings)
                    .map(|(s, _)| s)
            })
            .collect(),
    )
}

/// Each boundary point (each at its own root angle, with its own air loads `aero_of(point)`)
/// taken to `settings.harmonics` harmonics at its stall-station amplitude, its speed found:
/// the points whose balance converged, rewritten as the balanced cycles (a static divergence,
/// which is no cycle, kept as it is), and the root angles of the others with why. In
/// parallel.
pub fn balance_boundary(
    wing: &crate::structure::Wing,
    aero_of: &(dyn Fn(&RootAnglePoint) -> crate::aero::AirfoilModel + Sync),
    points: Vec<RootAnglePoint>,
    settings: &BalanceSettings,
) -> (Vec<RootAnglePoint>, Vec<(f64, crate::Error)>) {
    let results: Vec<Option<Result<BalanceCycle>>> = points
        .par_iter()
        .map(|p| {
            if p.cycle.family == crate::flutter::branches::CycleKind::Divergence {
                return None;
            }
            Some(
                FlutterModel::new(wing, aero_of(p), p.root_angle_rad).and_then(|equations| {
                    let point = &p.cycle.point;
                    let amplitude =
                        CycleConstraint::StallAmplitude(point.amplitude_deg.to_radians());
                    balance_cycle(&equations, point, amplitude, settings)
                }),
            )
        })
        .collect();
    let (mut rows, mut failed) = (Vec::new(), Vec::new());
    for (p, r) in points.into_iter().zip(results) {
        match r {
            None => rows.push(p),
            Some(Ok(c)) => rows.push(RootAnglePoint {
                root_angle_rad: p.root_angle_rad,
                cycle: LimitCyclePoint {
                    point: c.to_point(),
                    family: p.cycle.family,
                },
            }),
            Some(Err(e)) => failed.push((p.root_angle_rad, e)),
        }
    }
    (rows, failed)
}

/// The stability of cycles already balanced (`cycles[i]` of the thesis point `points[i]`)
/// by `method`, in parallel.
pub fn balanced_branch_stability(
    equations: &FlutterModel,
    points: &[LimitCyclePoint],
    cycles: &[Result<BalanceCycle>],
    method: BalancedStability,
    settings: &BalanceSettings,
) -> BranchStability {
    BranchStability::of(
        points
            .par_iter()
            .zip(cycles)
            .map(|(p, c)| match c {
                Ok(c) => method.of(equations, c, p.point.amplitude_deg, settings),
                Err(e) => Err(crate::error::failed(
                    "multi-harmonic cycle",
                    format_args!("{e}"),
                )),
            })
            .collect(),
    )
}

/// The rows of a branch taken to `H` harmonics: each converged cycle as a thesis point (with
/// its family), up to the first that did not converge, and the cycles themselves.
pub fn rows_of(
    thesis: &[LimitCyclePoint],
    cycles: Vec<Result<BalanceCycle>>,
) -> (Vec<LimitCyclePoint>, Vec<Result<BalanceCycle>>) {
    let found = cycles.iter().take_while(|c| c.is_ok()).count();
    let cycles: Vec<_> = cycles.into_iter().take(found).collect();
    let rows = thesis
        .iter()
        .zip(&cycles)
        .filter_map(|(t, c)| {
            c.as_ref().ok().map(|c| LimitCyclePoint {
                point: c.to_point(),
                family: t.family,
            })
        })
        .collect();
    (rows, cycles)
}

/// One paragraph on the truncation of a branch taken to `H` harmonics: its first, middle
/// and last cycle solved again at `2H` (at the same amplitude), how far speed and frequency
/// move, and the branch's end where a cycle did not converge.
pub fn describe_convergence(
    equations: &FlutterModel,
    cycles: &[Result<BalanceCycle>],
    settings: &BalanceSettings,
) -> String {
    let h = settings.harmonics;
    let mut s = format!(
        "multi-harmonic balance of {h} harmonics on {} samples a period:",
        settings.samples()
    );
    let found: Vec<&BalanceCycle> = cycles.iter().map_while(|c| c.as_ref().ok()).collect();
    if let Some(c) = found.first() {
        let needed = BalanceSettings::resolving_harmonics(c.reduced_frequency, c.k_alpha);
        if needed > h {
            s += &format!(
                " too few for these cycles, slower than the torsion mode (they need {needed}: \
                 `--harmonics {needed}`);"
            );
        }
    }
    if let Some(Err(e)) = cycles.get(found.len()) {
        s += &format!(
            " the branch ends at cycle {} of {} ({e});",
            found.len() + 1,
            cycles.len()
        );
    }
    let doubled = BalanceSettings {
        harmonics: 2 * h,
        time_samples: 0,
        ..*settings
    };
    let mut picks = vec![0, found.len() / 2, found.len().saturating_sub(1)];
    picks.dedup();
    let (mut speed, mut frequency, mut checked) = (0.0_f64, 0.0_f64, 0);
    for &i in picks.iter().filter(|_| !found.is_empty()) {
        let c = found[i];
        let constraint = CycleConstraint::StallAmplitude(c.amplitude_deg.to_radians());
        if let Ok(d) = balance_cycle_from(equations, &c.padded(2 * h), constraint, &doubled) {
            speed = speed.max((d.speed_mps - c.speed_mps).abs());
            frequency = frequency.max((d.frequency_hz / c.frequency_hz - 1.0).abs());
            checked += 1;
        }
    }
    if checked > 0 {
        s += &format!(
            " at {} harmonics the first, middle and last cycles move by at most {speed:.2e} m/s \
             in speed and {frequency:.2e} (relative) in frequency",
            2 * h
        );
    } else {
        s += &format!(" no cycle could be checked at {} harmonics", 2 * h);
    }
    s
}
