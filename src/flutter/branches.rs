//! Static aeroelastic equilibria of the harmonic-balance equations (eqs 3.144-3.145 with no
//! oscillation): the mean twist and bending against speed for a root angle, each speed
//! started from the previous one, so the equilibrium is the one reached from low speed.

use super::harmonic_balance::FlutterModel;
use crate::aero::AirfoilModel;
use crate::error::{invalid, Error, Result};
use crate::structure::Wing;
use serde::Serialize;

/// A static equilibrium.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StaticPoint {
    /// Flow speed, m/s.
    pub speed_mps: f64,
    /// Mean angle at the stall station, degrees.
    pub mean_angle_deg: f64,
    /// Mean bending `q̃1o`.
    pub q1o: f64,
    /// Mean twist `q̃2o`.
    pub q2o: f64,
}

/// Static equilibria from `speeds` (increasing), each started from the previous one: the
/// equilibrium reached from low speed. Stops with an error naming the last good speed when
/// Newton fails (static divergence or the loss of the equilibrium).
pub fn statics(
    wing: &Wing,
    aero: AirfoilModel,
    root_angle_rad: f64,
    speeds: &[f64],
) -> Result<Vec<StaticPoint>> {
    let (points, lost) = static_path(wing, aero, root_angle_rad, speeds)?;
    match lost {
        Some(e) => Err(e),
        None => Ok(points),
    }
}

/// The static path as far as it goes: the equilibria found and, when the equilibrium was
/// lost at some speed, the error saying where.
pub fn static_path(
    wing: &Wing,
    aero: AirfoilModel,
    root_angle_rad: f64,
    speeds: &[f64],
) -> Result<(Vec<StaticPoint>, Option<Error>)> {
    let model = FlutterModel::new(wing, aero, root_angle_rad)?;
    let mut q = [0.0f64; 2];
    let mut out = Vec::new();
    for &u in speeds {
        if !(u.is_finite() && u > 0.0) {
            return Err(invalid("speed_mps", u, "speeds must be positive"));
        }
        let ka = model.omega_alpha * model.semichord / u;
        let f = |q: &[f64; 2]| {
            let r = model.residual(&[q[0], q[1], 0.0, 0.0, ka, 1.0], 0.0);
            [r[0], r[1]]
        };
        let mut r = f(&q);
        let mut ok = false;
        for _ in 0..50 {
            let n = r[0].hypot(r[1]);
            if n < 1e-13 {
                ok = true;
                break;
            }
            let j = model.jacobian(&[q[0], q[1], 0.0, 0.0, ka, 1.0], 0.0);
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            if det.abs() < 1e-300 || !det.is_finite() {
                break;
            }
            let dq = [
                (-r[0] * j[1][1] + r[1] * j[0][1]) / det,
                (-r[1] * j[0][0] + r[0] * j[1][0]) / det,
            ];
            let mut t = 1.0;
            let mut stepped = false;
            for _ in 0..30 {
                let trial = [q[0] + t * dq[0], q[1] + t * dq[1]];
                let rt = f(&trial);
                if rt[0].hypot(rt[1]) < n {
                    q = trial;
                    r = rt;
                    stepped = true;
                    break;
                }
                t *= 0.5;
            }
            if !stepped {
                break;
            }
        }
        if !ok {
            let lost = Error::NotFound {
                what: format!("static equilibrium at {u} m/s"),
                range: format!(
                    "continuing from {} (static divergence or loss of the equilibrium)",
                    out.last()
                        .map_or("the first speed".to_string(), |p: &StaticPoint| format!(
                            "{:.3} m/s",
                            p.speed_mps
                        ))
                ),
            };
            return Ok((out, Some(lost)));
        }
        out.push(StaticPoint {
            speed_mps: u,
            mean_angle_deg: (root_angle_rad + 0.5 * model.modes_at_stall.1 * q[1]).to_degrees(),
            q1o: q[0],
            q2o: q[1],
        });
    }
    Ok((out, None))
}

/// A limit-cycle point with its branch family.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LimitCyclePoint {
    /// The converged harmonic-balance solution (its residual is in it).
    pub point: super::harmonic_balance::HarmonicBalancePoint,
    /// `torsion` when the torsion amplitude dominates the bending amplitude
    /// (`q̃2s > |q̃1|`), else `bending` (the ~3 Hz family of ERRATA.md).
    pub family: &'static str,
}

fn family(p: &super::harmonic_balance::HarmonicBalancePoint) -> &'static str {
    if p.q2s.abs() >= p.x[2].hypot(p.x[3]) {
        "torsion"
    } else {
        "bending"
    }
}

/// The static twist `q̃2o` at speed `u`, interpolated on a static path.
fn static_q2o(path: &[StaticPoint], u: f64) -> Option<f64> {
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

/// The two families of solutions of eqs 3.144-3.149 (ERRATA.md): torsion-dominated limit
/// cycles (10-25 Hz for the thesis wing) and bending-type ones near 3 Hz, which come from the
/// negative plunge damping of deep stall (`b1 > a0L`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BranchFamily {
    /// Torsion amplitude `q̃2s` above the bending amplitude `|q̃1|`.
    Torsion,
    /// Bending amplitude above the torsion amplitude.
    Bending,
}

impl BranchFamily {
    /// `torsion` or `bending` (the `branch` column of the tables).
    pub fn name(&self) -> &'static str {
        match self {
            BranchFamily::Torsion => "torsion",
            BranchFamily::Bending => "bending",
        }
    }

    /// Parses `torsion` or `bending`.
    pub fn parse(text: &str) -> Result<Self> {
        match text {
            "torsion" => Ok(BranchFamily::Torsion),
            "bending" => Ok(BranchFamily::Bending),
            other => Err(invalid(
                &format!("family `{other}`"),
                f64::NAN,
                "expected `torsion` or `bending`",
            )),
        }
    }
}

/// The torsion-type limit cycle of stall-station amplitude `amplitude_deg` at the lowest
/// speed whose mean deflection lies on the static equilibrium reached from low speed (see
/// [`flutter_onset_of`]).
pub fn flutter_onset(
    wing: &Wing,
    aero: AirfoilModel,
    root_angle_rad: f64,
    amplitude_deg: f64,
    settings: &BranchSettings,
) -> Result<LimitCyclePoint> {
    flutter_onset_of(
        wing,
        aero,
        root_angle_rad,
        amplitude_deg,
        BranchFamily::Torsion,
        settings,
    )
}

/// The limit cycle of the given family and stall-station amplitude `amplitude_deg` at the
/// lowest speed whose mean deflection lies on the static equilibrium reached from low speed:
/// Newton from seeds along the static path (mean deflections from the statics; for the
/// torsion family the oscillating part from the linear flutter mode, for the bending family
/// bending-dominated motions near the bending frequency), then the amplitude set exactly.
pub fn flutter_onset_of(
    wing: &Wing,
    aero: AirfoilModel,
    root_angle_rad: f64,
    amplitude_deg: f64,
    wanted: BranchFamily,
    settings: &BranchSettings,
) -> Result<LimitCyclePoint> {
    use super::harmonic_balance::linear_hbm_flutter;
    if !(amplitude_deg.is_finite() && amplitude_deg > 0.0) {
        return Err(invalid("amplitude_deg", amplitude_deg, "must be positive"));
    }
    let model = FlutterModel::new(wing, aero, root_angle_rad)?;
    let speeds: Vec<f64> = (1..=(settings.max_speed_mps * 2.0) as usize)
        .map(|i| 0.5 * i as f64)
        .collect();
    // The static path as far as it exists (it may end where the equilibrium is lost).
    let path = static_path(wing, aero, root_angle_rad, &speeds)?.0;
    let q2s = amplitude_deg.to_radians() / (0.5 * model.modes_at_stall.1);
    let b = model.semichord;
    // Oscillating parts of the seeds at a static point of speed U: (q1s, q1c, k).
    let shapes: Vec<(f64, f64, f64)> = match wanted {
        BranchFamily::Torsion => {
            let lin = linear_hbm_flutter(wing, aero)?;
            let mode = (lin.x[2] / lin.q2s, lin.x[3] / lin.q2s);
            vec![(mode.0, mode.1, lin.x[5])]
        }
        BranchFamily::Bending => {
            // k is set per speed from the bending frequency below (marked by a negative k).
            let mut v = Vec::new();
            for q1 in [2.0, 8.0, -2.0, -8.0] {
                for kf in [0.7, 1.0, 1.3] {
                    v.push((q1, q1, -kf));
                }
            }
            v
        }
    };
    let q2s_seed = match wanted {
        BranchFamily::Torsion => q2s,
        BranchFamily::Bending => 0.3 * q2s,
    };
    let wh = wing.bending_frequency_rad_s();
    // Newton from every fourth point of the static path, in parallel; the valid solution of
    // lowest speed wins (ties by seed order, so the result does not depend on threads).
    use rayon::prelude::*;
    let seeds: Vec<&StaticPoint> = path.iter().step_by(4).collect();
    let found: Vec<Option<super::harmonic_balance::HarmonicBalancePoint>> = seeds
        .par_iter()
        .map(|s| {
            let ka = model.omega_alpha * b / s.speed_mps;
            shapes.iter().find_map(|&(m1, m2, k)| {
                let k = if k < 0.0 {
                    -k * wh * b / s.speed_mps
                } else {
                    k
                };
                let x0 = [s.q1o, s.q2o, m1 * q2s_seed, m2 * q2s_seed, ka, k];
                let p = model.solve(x0, q2s_seed, settings.tolerance, 20).ok()?;
                let on_static = static_q2o(&path, p.speed_mps)
                    .is_some_and(|q| (p.x[1] - q).abs() <= 0.05 * q.abs() + 0.01);
                (family(&p) == wanted.name() && on_static).then_some(p)
            })
        })
        .collect();
    let best = found.into_iter().flatten().fold(
        None,
        |best: Option<super::harmonic_balance::HarmonicBalancePoint>, p| match best {
            Some(b) if b.speed_mps <= p.speed_mps + 1e-9 => Some(b),
            _ => Some(p),
        },
    );
    let mut p = best.ok_or_else(|| Error::NotFound {
        what: format!(
            "{} limit cycle of {amplitude_deg} deg at root angle {:.2} deg",
            wanted.name(),
            root_angle_rad.to_degrees()
        ),
        range: format!(
            "below {} m/s on the static equilibrium from low speed",
            settings.max_speed_mps
        ),
    })?;
    // Set the stall-station amplitude exactly (αv as the given parameter), in steps when the
    // seed's amplitude is far below it.
    for frac in [0.5, 0.75] {
        if p.amplitude_deg < 0.9 * frac * amplitude_deg {
            p = model.solve_at_amplitude(
                p.x,
                p.q2s,
                (frac * amplitude_deg).to_radians(),
                settings.tolerance,
                40,
            )?;
        }
    }
    if (p.amplitude_deg - amplitude_deg).abs() > 1e-9 * amplitude_deg {
        p = model.solve_at_amplitude(
            p.x,
            p.q2s,
            amplitude_deg.to_radians(),
            settings.tolerance,
            40,
        )?;
    }
    Ok(LimitCyclePoint {
        point: p,
        family: family(&p),
    })
}

/// The torsion-type limit-cycle branch at a root angle (see [`limit_cycle_branch_of`]).
pub fn limit_cycle_branch(
    wing: &Wing,
    aero: AirfoilModel,
    root_angle_rad: f64,
    max_amplitude_deg: f64,
    step_deg: f64,
    settings: &BranchSettings,
) -> Result<Vec<LimitCyclePoint>> {
    limit_cycle_branch_of(
        wing,
        aero,
        root_angle_rad,
        max_amplitude_deg,
        step_deg,
        BranchFamily::Torsion,
        settings,
    )
}

/// The limit-cycle branch of a family at a root angle: from the onset at `step_deg` amplitude up to
/// `max_amplitude_deg`, continued in `q̃2s` with a secant predictor. Stops with an error that
/// names the last good point when a step fails.
pub fn limit_cycle_branch_of(
    wing: &Wing,
    aero: AirfoilModel,
    root_angle_rad: f64,
    max_amplitude_deg: f64,
    step_deg: f64,
    family_wanted: BranchFamily,
    settings: &BranchSettings,
) -> Result<Vec<LimitCyclePoint>> {
    if !(step_deg > 0.0 && max_amplitude_deg >= step_deg) {
        return Err(invalid(
            "max_amplitude_deg",
            max_amplitude_deg,
            "must be at least the amplitude step",
        ));
    }
    let model = FlutterModel::new(wing, aero, root_angle_rad)?;
    let first = flutter_onset_of(
        wing,
        aero,
        root_angle_rad,
        step_deg,
        family_wanted,
        settings,
    )?;
    let per_deg = first.point.q2s / first.point.amplitude_deg;
    let n = (max_amplitude_deg / step_deg).round() as usize;
    let mut out = vec![first];
    for i in 2..=n {
        let cur = out[out.len() - 1].point;
        // The next point at the stall-station amplitude i × step (αv given), from a secant
        // predictor in the amplitude; failing that, in q2s near the same amplitude.
        let target = i as f64 * step_deg;
        let q2s = target * per_deg;
        let (guess, q2s_guess): ([f64; 6], f64) = if out.len() >= 2 {
            let prev = out[out.len() - 2].point;
            let t = (target - cur.amplitude_deg) / (cur.amplitude_deg - prev.amplitude_deg);
            (
                std::array::from_fn(|j| cur.x[j] + (cur.x[j] - prev.x[j]) * t),
                cur.q2s + (cur.q2s - prev.q2s) * t,
            )
        } else {
            (cur.x, q2s)
        };
        let next = match model
            .solve_at_amplitude(
                guess,
                q2s_guess,
                target.to_radians(),
                settings.tolerance,
                30,
            )
            .or_else(|_| model.solve(guess, q2s, settings.tolerance, 60))
            .or_else(|_| model.solve(cur.x, q2s, settings.tolerance, 100))
        {
            Ok(p) => p,
            Err(e) => {
                // The amplitude may turn back at a fold: continue by pseudo-arclength from
                // the last two points, up to the amplitude asked for.
                if out.len() >= 2 {
                    let prev = out[out.len() - 2].point;
                    let pack = |p: &super::harmonic_balance::HarmonicBalancePoint| {
                        let mut y = p.x.to_vec();
                        y.push(p.q2s);
                        y
                    };
                    let ds = pack(&cur)
                        .iter()
                        .zip(pack(&prev))
                        .map(|(a, b)| (a - b) * (a - b))
                        .sum::<f64>()
                        .sqrt();
                    if let Ok(arc) = arclength_branch(
                        &model,
                        &prev,
                        &cur,
                        ds,
                        4 * (n + 1 - i),
                        max_amplitude_deg,
                        settings.tolerance,
                    ) {
                        out.extend(arc.into_iter().skip(2));
                        return Ok(out);
                    }
                }
                let (iterations, residual) = match &e {
                    Error::NotConverged {
                        iterations,
                        residual,
                        ..
                    } => (*iterations, *residual),
                    _ => (0, f64::NAN),
                };
                return Err(Error::NotConverged {
                    what: format!(
                        "limit-cycle branch at root angle {:.2} deg beyond {:.2} deg amplitude, in amplitude and by arclength (last good point {:.3} m/s, {:.3} Hz)",
                        root_angle_rad.to_degrees(),
                        cur.amplitude_deg,
                        cur.speed_mps,
                        cur.frequency_hz
                    ),
                    iterations,
                    residual,
                });
            }
        };
        out.push(LimitCyclePoint {
            point: next,
            family: family(&next),
        });
    }
    Ok(out)
}

/// The flutter boundary of the torsion family (see [`flutter_boundary_of`]).
pub fn flutter_boundary(
    wing: &Wing,
    aero: AirfoilModel,
    root_angles_rad: &[f64],
    amplitude_deg: f64,
    settings: &BranchSettings,
) -> Vec<(f64, Result<LimitCyclePoint>)> {
    flutter_boundary_of(
        wing,
        aero,
        root_angles_rad,
        amplitude_deg,
        BranchFamily::Torsion,
        settings,
    )
}

/// The flutter boundary of a family: its onset at `amplitude_deg` for each root angle (in
/// parallel).
pub fn flutter_boundary_of(
    wing: &Wing,
    aero: AirfoilModel,
    root_angles_rad: &[f64],
    amplitude_deg: f64,
    family: BranchFamily,
    settings: &BranchSettings,
) -> Vec<(f64, Result<LimitCyclePoint>)> {
    use rayon::prelude::*;
    root_angles_rad
        .par_iter()
        .map(|&r| {
            (
                r,
                flutter_onset_of(wing, aero, r, amplitude_deg, family, settings),
            )
        })
        .collect()
}

/// Pseudo-arclength continuation of a branch in `y = (x, q̃2s)` from two converged points:
/// secant predictor of length `ds` in `y`, corrector Newton on `F(y) = 0` together with
/// `t · (y - y_pred) = 0` (`t` the unit secant). Unlike continuation in the amplitude, it
/// passes folds where the amplitude turns back. Runs `steps` steps or until the stall-station
/// amplitude exceeds `max_amplitude_deg` or the branch returns to zero amplitude (the static
/// equilibrium); shortens its step up to six times at sharp turns, then stops with an error
/// naming the last good point.
pub fn arclength_branch(
    model: &FlutterModel,
    first: &super::harmonic_balance::HarmonicBalancePoint,
    second: &super::harmonic_balance::HarmonicBalancePoint,
    ds: f64,
    steps: usize,
    max_amplitude_deg: f64,
    tolerance: f64,
) -> Result<Vec<LimitCyclePoint>> {
    let pack = |p: &super::harmonic_balance::HarmonicBalancePoint| -> [f64; 7] {
        [p.x[0], p.x[1], p.x[2], p.x[3], p.x[4], p.x[5], p.q2s]
    };
    let mut prev = pack(first);
    let mut cur = pack(second);
    let mut out = vec![
        LimitCyclePoint {
            point: *first,
            family: family(first),
        },
        LimitCyclePoint {
            point: *second,
            family: family(second),
        },
    ];
    let ds_max = ds;
    let mut ds = ds;
    let mut halvings = 0;
    let mut taken = 0;
    while taken < steps {
        let mut t: [f64; 7] = std::array::from_fn(|i| cur[i] - prev[i]);
        let n = t.iter().map(|v| v * v).sum::<f64>().sqrt();
        if n == 0.0 {
            return Err(invalid(
                "arclength",
                0.0,
                "the two starting points coincide",
            ));
        }
        t.iter_mut().for_each(|v| *v /= n);
        let pred: [f64; 7] = std::array::from_fn(|i| cur[i] + ds * t[i]);
        let mut y = pred;
        let mut converged = false;
        let mut res = f64::INFINITY;
        for _ in 0..30 {
            let x: [f64; 6] = std::array::from_fn(|i| y[i]);
            let f = model.residual(&x, y[6]);
            res = f.iter().map(|v| v * v).sum::<f64>().sqrt();
            let g7: f64 = (0..7).map(|i| t[i] * (y[i] - pred[i])).sum();
            if res < tolerance && g7.abs() < 1e-12 {
                converged = true;
                break;
            }
            let jx = model.jacobian(&x, y[6]);
            let jq = model.q2s_derivative(&x, y[6]);
            let a: [[f64; 7]; 7] = std::array::from_fn(|r| {
                std::array::from_fn(|c| match (r, c) {
                    (6, c) => t[c],
                    (r, 6) => jq[r],
                    (r, c) => jx[r][c],
                })
            });
            let b: [f64; 7] = std::array::from_fn(|r| if r < 6 { -f[r] } else { -g7 });
            let Some(d) = crate::numeric::small_lu::SmallLu::new(a).map(|lu| lu.solve(b)) else {
                break;
            };
            if d.iter().any(|v| !v.is_finite()) {
                break;
            }
            for i in 0..7 {
                y[i] += d[i];
            }
        }
        let last = out[out.len() - 1].point;
        if !converged || y[4] <= 0.0 || y[5] <= 0.0 {
            // A sharp turn: shorten the step, up to six times, before giving up.
            if halvings < 6 {
                ds *= 0.5;
                halvings += 1;
                continue;
            }
            return Err(Error::NotConverged {
                what: format!(
                    "arclength continuation beyond {:.3} deg amplitude at {:.3} m/s (step {ds:.2e})",
                    last.amplitude_deg, last.speed_mps
                ),
                iterations: 30,
                residual: res,
            });
        }
        taken += 1;
        if halvings > 0 {
            halvings -= 1;
            ds = (ds * 2.0).min(ds_max);
        }
        if y[6] <= 1e-6 * out[0].point.q2s.abs() {
            // The branch has come back to the static equilibrium (zero amplitude): beyond
            // it lies the trivial solution, on which k is arbitrary.
            break;
        }
        let x: [f64; 6] = std::array::from_fn(|i| y[i]);
        let p = model.solve(x, y[6], tolerance, 5)?;
        out.push(LimitCyclePoint {
            point: p,
            family: family(&p),
        });
        if p.amplitude_deg > max_amplitude_deg {
            break;
        }
        prev = cur;
        cur = y;
    }
    Ok(out)
}

/// The torsion-type limit cycle at exactly `speed_mps`: the first stretch of the branch
/// (from the onset, amplitude steps of 0.5 deg up to `max_amplitude_deg`) whose speeds
/// bracket `speed_mps`, refined in `q̃2s` by Brent's method.
pub fn limit_cycle_at_speed(
    wing: &Wing,
    aero: AirfoilModel,
    root_angle_rad: f64,
    speed_mps: f64,
    max_amplitude_deg: f64,
    settings: &BranchSettings,
) -> Result<LimitCyclePoint> {
    crate::error::finite("speed_mps", speed_mps)?;
    let branch = limit_cycle_branch(wing, aero, root_angle_rad, max_amplitude_deg, 0.5, settings)?;
    let model = FlutterModel::new(wing, aero, root_angle_rad)?;
    let not_found = || {
        Error::NotFound {
        what: format!(
            "torsion limit cycle at {speed_mps} m/s, root angle {:.2} deg",
            root_angle_rad.to_degrees()
        ),
        range: format!(
            "on the branch up to {max_amplitude_deg} deg amplitude (its speeds run from {:.3} to {:.3} m/s)",
            branch.first().map_or(f64::NAN, |p| p.point.speed_mps),
            branch.last().map_or(f64::NAN, |p| p.point.speed_mps)
        ),
    }
    };
    let pair = branch
        .windows(2)
        .find(|w| (w[0].point.speed_mps - speed_mps) * (w[1].point.speed_mps - speed_mps) <= 0.0)
        .ok_or_else(not_found)?;
    let (a, b) = (pair[0].point, pair[1].point);
    let guess = |q2s: f64| -> [f64; 6] {
        let t = (q2s - a.q2s) / (b.q2s - a.q2s);
        std::array::from_fn(|j| a.x[j] + t * (b.x[j] - a.x[j]))
    };
    let gap = |q2s: f64| {
        model
            .solve(guess(q2s), q2s, settings.tolerance, 60)
            .map_or(f64::NAN, |p| p.speed_mps - speed_mps)
    };
    let q2s = crate::numeric::find_root(gap, a.q2s, b.q2s, 1e-12 * a.q2s.abs().max(1e-12))
        .map_err(|_| not_found())?;
    let p = model.solve(guess(q2s), q2s, settings.tolerance, 60)?;
    Ok(LimitCyclePoint {
        point: p,
        family: family(&p),
    })
}
