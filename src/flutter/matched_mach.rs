//! Matched-point analysis with a Mach-dependent fit: the air loads at the Mach number of the
//! speed the analysis finds.
//!
//! A flutter speed depends on the air loads, and with a fit that has Mach nodes the air
//! loads depend on the Mach number `M = U / a` of that speed (`a` the wing's speed of sound).
//! The classical answer is the matched point: solve with the loads at a Mach number, take the
//! Mach number of the speed found, solve again there, until the two agree. The first solve uses
//! the fit of all Mach numbers together. The dependence on Mach number is weak (the loads
//! change by a few per cent over the nodes), so the iteration is a strong contraction; it stops
//! when the Mach number moves by less than [`MATCH_TOLERANCE`], and returns
//! [`crate::Error::NotConverged`] after [`MAX_MATCH_ITERATIONS`].

use super::branches::{BranchFamily, BranchSettings, LimitCyclePoint, StaticPoint};
use crate::aero::{AirfoilModel, FitTable};
use crate::error::{Error, Result};
use crate::structure::Wing;

/// Largest change of the Mach number between the last two solves of a matched point.
pub const MATCH_TOLERANCE: f64 = 1e-5;
/// Most solves of one matched point.
pub const MAX_MATCH_ITERATIONS: u64 = 20;

/// Where a matched point ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MatchedMach {
    /// The Mach number the air loads were evaluated at in the last solve.
    pub mach: f64,
    /// Solves run.
    pub iterations: u64,
}

impl std::fmt::Display for MatchedMach {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "matched at M {:.4} after {} solves",
            self.mach, self.iterations
        )
    }
}

/// The matched point of `solve` (module doc): `solve` takes a single-Mach table and returns
/// its result with the speed it found, m/s (`None`: no speed, the iteration stops there). A fit
/// without Mach nodes is solved once, and `None` is returned for the match.
pub fn matched_mach<T>(
    fit: &FitTable,
    wing: &Wing,
    what: &str,
    mut solve: impl FnMut(&FitTable) -> Result<(T, Option<f64>)>,
) -> Result<(T, Option<MatchedMach>)> {
    if fit.mach_nodes.is_empty() {
        return Ok((solve(fit)?.0, None));
    }
    let mut table = fit.clone();
    table.mach_nodes.clear();
    let mut at: Option<f64> = None;
    for iteration in 1..=MAX_MATCH_ITERATIONS {
        let (result, speed) = solve(&table)?;
        let Some(speed) = speed else {
            return Ok((result, None));
        };
        let mach = speed / wing.speed_of_sound();
        if let Some(previous) = at {
            if (mach - previous).abs() < MATCH_TOLERANCE {
                return Ok((
                    result,
                    Some(MatchedMach {
                        mach: previous,
                        iterations: iteration,
                    }),
                ));
            }
        }
        table = fit.at_mach(mach);
        at = Some(mach);
        if iteration == MAX_MATCH_ITERATIONS {
            return Err(Error::NotConverged {
                what: format!("{what}: the matched Mach number"),
                iterations: iteration,
                residual: at.map_or(f64::NAN, |p| (mach - p).abs()),
            });
        }
    }
    unreachable!("the loop returns by its last iteration")
}

/// The onsets of [`flutter_boundaries_observed`](super::branches::flutter_boundaries_observed),
/// each root angle's and family's at its own matched Mach number ([`matched_mach`]); for a
/// fit without Mach nodes, that function itself.
pub fn flutter_boundaries_matched(
    wing: &Wing,
    fit: &FitTable,
    root_angles_rad: &[f64],
    amplitude_rad: f64,
    families: &[BranchFamily],
    settings: &BranchSettings,
    on_angle: &(dyn Fn(f64, &Result<LimitCyclePoint>) + Sync),
) -> Vec<Vec<(f64, Result<LimitCyclePoint>)>> {
    use super::branches::flutter_boundaries_observed;
    if fit.mach_nodes.is_empty() {
        return flutter_boundaries_observed(
            wing,
            fit.model(),
            root_angles_rad,
            amplitude_rad,
            families,
            settings,
            on_angle,
        );
    }
    use rayon::prelude::*;
    families
        .iter()
        .map(|&family| {
            root_angles_rad
                .par_iter()
                .map(|&r| {
                    let found = matched_mach(fit, wing, "flutter boundary", |t| {
                        let mut v = flutter_boundaries_observed(
                            wing,
                            t.model(),
                            &[r],
                            amplitude_rad,
                            &[family],
                            settings,
                            &|_, _| {},
                        );
                        let (_, p) = v.remove(0).remove(0);
                        let speed = p.as_ref().ok().map(|p| p.point.speed_mps);
                        Ok((p, speed))
                    });
                    let p = found.and_then(|(p, _)| p);
                    on_angle(r, &p);
                    (r, p)
                })
                .collect()
        })
        .collect()
}

/// The air loads of a fit at the Mach number of a solution's speed (the fit itself without
/// Mach nodes).
pub fn model_at_speed(fit: &FitTable, wing: &Wing, speed_mps: f64) -> AirfoilModel {
    if fit.mach_nodes.is_empty() {
        fit.model()
    } else {
        fit.at_mach(speed_mps / wing.speed_of_sound()).model()
    }
}

/// The static path of [`static_path`](super::branches::static_path), each speed's
/// equilibrium with the air loads at that speed's Mach number (continued from the path up
/// to it); for a fit without Mach nodes, that function itself.
pub fn static_path_matched(
    wing: &Wing,
    fit: &FitTable,
    root_angle_rad: f64,
    speeds: &[f64],
) -> Result<(Vec<StaticPoint>, Option<Error>)> {
    use super::branches::static_path;
    if fit.mach_nodes.is_empty() {
        return static_path(wing, fit.model(), root_angle_rad, speeds);
    }
    let mut points = Vec::new();
    for i in 0..speeds.len() {
        let aero = model_at_speed(fit, wing, speeds[i]);
        let (path, end) = static_path(wing, aero, root_angle_rad, &speeds[..=i])?;
        if let Some(end) = end {
            return Ok((points, Some(end)));
        }
        points.extend(path.last().copied());
    }
    Ok((points, None))
}

/// The rows of [`linear_flutter_table`](super::linear_flutter_table), each solved at the
/// Mach number of its own flutter speed (matched; its divergence speed at the same Mach
/// number); `theodorsen_of` gives each solve's Theodorsen function from its air loads. For a
/// fit without Mach nodes, that function itself.
pub fn linear_flutter_table_matched(
    wing: &Wing,
    fit: &FitTable,
    theodorsen_of: &dyn Fn(&AirfoilModel) -> crate::aero::theodorsen::TheodorsenModel,
    settings: &super::LinearSettings,
) -> Result<Vec<super::LinearFlutterResult>> {
    let rows_of = |t: &FitTable| {
        let aero = t.model();
        super::linear_flutter_table(wing, &aero, theodorsen_of(&aero), settings)
    };
    if fit.mach_nodes.is_empty() {
        return rows_of(fit);
    }
    let mut pooled = fit.clone();
    pooled.mach_nodes.clear();
    let methods = rows_of(&pooled)?.len();
    (0..methods)
        .map(|j| {
            matched_mach(fit, wing, "linear flutter", |t| {
                let row = rows_of(t)?.swap_remove(j);
                let u = row.flutter.speed_mps;
                Ok((row, u.is_finite().then_some(u)))
            })
            .map(|(row, _)| row)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::MachNode;

    /// A made-up analysis whose speed is 100 m/s times the lift slope over 2π: with the slope
    /// linear in Mach number, the matched point solves `U = 100 s(U / a) / 2π` exactly.
    #[test]
    fn the_matched_point_is_the_fixed_point_of_speed_and_mach() {
        let mut fit = FitTable::chen1993_table5();
        let mut high = fit.lift.clone();
        high.slope_per_rad = 7.0;
        fit.schema_version = 5;
        fit.mach_nodes = vec![
            MachNode {
                mach: 0.0,
                cases: 1,
                lift: fit.lift.clone(),
                moment: fit.moment.clone(),
                normal: None,
            },
            MachNode {
                mach: 0.5,
                cases: 1,
                lift: high,
                moment: fit.moment.clone(),
                normal: None,
            },
        ];
        let wing = Wing::chen1993();
        let a = wing.speed_of_sound();
        let s0 = fit.mach_nodes[0].lift.slope_per_rad;
        let ds = (7.0 - s0) / 0.5;
        let solve = |t: &FitTable| {
            let u = 100.0 * t.lift.slope_per_rad / std::f64::consts::TAU;
            Ok((u, Some(u)))
        };
        let (u, matched) = matched_mach(&fit, &wing, "test", solve).unwrap();
        // U = 100 (s0 + ds U / a) / 2π, solved by hand for U.
        let c = 100.0 / std::f64::consts::TAU;
        let want = c * s0 / (1.0 - c * ds / a);
        assert!((u - want).abs() < 1e-3, "{u} {want}");
        let matched = matched.unwrap();
        assert!((matched.mach - want / a).abs() < 1e-4);
        assert!(matched.iterations < 10);
        // A fit without nodes: one solve.
        let mut calls = 0;
        let (_, m) = matched_mach(&FitTable::chen1993_table5(), &wing, "test", |_| {
            calls += 1;
            Ok(((), Some(30.0)))
        })
        .unwrap();
        assert!(m.is_none() && calls == 1);
    }
}
