//! Static aeroelastic equilibria of the harmonic-balance equations (eqs 3.144-3.145 with no
//! oscillation): the mean twist and bending against speed for a root angle, each speed
//! started from the previous one, so the equilibrium is the one reached from low speed.

use crate::aero::AirfoilModel;
use crate::error::{invalid, Error, Result};
use crate::flutter::harmonic_balance::FlutterModel;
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

/// Step of the march along the static path, m/s: the path is followed from wind-off on the
/// lattice 0.5, 1.0, 1.5, ... m/s whatever speeds are asked for, so that the equilibrium
/// reported at a speed does not depend on the grid that asked for it.
pub const STATIC_PATH_STEP_MPS: f64 = 0.5;

/// Static equilibria at `speeds` (non-decreasing): the equilibrium reached from wind-off.
/// Stops with an error naming where the path ends when it is lost (static divergence or a
/// fold of the static path). See [`static_path`].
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

/// Newton on the two static equations at speed `u` from `q`; `None` when it does not
/// converge (residual 1e-13).
fn static_equilibrium(model: &FlutterModel, u: f64, mut q: [f64; 2]) -> Option<[f64; 2]> {
    let ka = model.omega_alpha * model.semichord / u;
    let f = |q: &[f64; 2]| {
        let r = model.residual(&[q[0], q[1], 0.0, 0.0, ka, 1.0], 0.0);
        [r[0], r[1]]
    };
    let mut r = f(&q);
    for _ in 0..50 {
        let n = r[0].hypot(r[1]);
        if n < 1e-13 {
            return Some(q);
        }
        let j = model.jacobian_columns(&[q[0], q[1], 0.0, 0.0, ka, 1.0], 0.0, [0, 1]);
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        if det.abs() < 1e-300 || !det.is_finite() {
            return None;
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
            return None;
        }
    }
    None
}

/// Largest change of the stall-station mean angle accepted in one step of the march, degrees:
/// a larger one is split into smaller steps, so that the path followed is continuous and a
/// Newton solve that lands on another branch of equilibria is not taken for the path.
const MAX_ANGLE_STEP_DEG: f64 = 1.0;

/// The equilibrium at speed `b` continuous with the one `qa` at speed `a < b`: solved in as
/// many smaller steps as keep each change of the mean angle within [`MAX_ANGLE_STEP_DEG`];
/// `None` where no such path reaches `b` (steps below a thousandth of
/// [`STATIC_PATH_STEP_MPS`] would be needed). The static stiffness is not asked to keep its
/// sign: the symmetric wing's undeflected equilibrium goes on past static divergence (20.83
/// m/s for the thesis wing), and its flutter onset at 21.4-21.7 m/s (Table 1) lies there.
fn continue_path(model: &FlutterModel, a: f64, qa: [f64; 2], b: f64) -> Option<[f64; 2]> {
    let angle = |q: [f64; 2]| (0.5 * model.modes_at_stall.1 * q[1]).to_degrees();
    let (mut u, mut q, mut h) = (a, qa, b - a);
    while u < b {
        let next = (u + h).min(b);
        let accepted = static_equilibrium(model, next, q)
            .filter(|&qn| (angle(qn) - angle(q)).abs() <= MAX_ANGLE_STEP_DEG);
        match accepted {
            Some(qn) => {
                u = next;
                q = qn;
                h *= 2.0;
            }
            None if h > 1e-3 * STATIC_PATH_STEP_MPS => h *= 0.5,
            None => return None,
        }
    }
    Some(q)
}

/// The static path as far as it goes: the equilibria at `speeds` (non-decreasing) and, when
/// the equilibrium is lost below the last of them, the error saying where.
///
/// The path is followed from wind-off (no deflection at zero speed) in steps of
/// `STATIC_PATH_STEP_MPS` (0.5 m/s) on a fixed lattice; a requested speed off the lattice is solved
/// from the lattice point just below it. Where Newton fails, the end of the path is located
/// by bisection to 1/1000 of a step and reported: past it the equilibrium reached from
/// wind-off no longer exists (static divergence, or a fold of the path in speed).
pub fn static_path(
    wing: &Wing,
    aero: AirfoilModel,
    root_angle_rad: f64,
    speeds: &[f64],
) -> Result<(Vec<StaticPoint>, Option<Error>)> {
    let model = FlutterModel::new(wing, aero, root_angle_rad)?;
    let mut previous = 0.0;
    for &u in speeds {
        if !(u.is_finite() && u > 0.0) {
            return Err(invalid("speed_mps", u, "speeds must be positive"));
        }
        if u < previous {
            return Err(invalid(
                "speed_mps",
                u,
                "speeds must not decrease along the static path",
            ));
        }
        previous = u;
    }
    let point = |u: f64, q: [f64; 2]| StaticPoint {
        speed_mps: u,
        mean_angle_deg: (root_angle_rad + 0.5 * model.modes_at_stall.1 * q[1]).to_degrees(),
        q1o: q[0],
        q2o: q[1],
    };
    // The end of the path between a good speed `a` (state `qa`) and a failing one `b`.
    let end_between = |mut a: f64, mut qa: [f64; 2], mut b: f64, asked: f64| {
        while b - a > 1e-3 * STATIC_PATH_STEP_MPS {
            let m = 0.5 * (a + b);
            match continue_path(&model, a, qa, m) {
                Some(q) => {
                    a = m;
                    qa = q;
                }
                None => b = m,
            }
        }
        Error::NotFound {
            what: format!("static equilibrium at {asked} m/s"),
            range: format!(
                "on the path from wind-off, which ends between {a:.4} and {b:.4} m/s \
                 (static divergence or a fold of the static path)"
            ),
        }
    };
    let mut out = Vec::with_capacity(speeds.len());
    // Lattice index and state: index 0 is wind-off, no deflection.
    let mut n = 0usize;
    let mut q = [0.0f64; 2];
    for &u in speeds {
        while (n + 1) as f64 * STATIC_PATH_STEP_MPS <= u * (1.0 + 1e-12) {
            let (a, b) = (
                n as f64 * STATIC_PATH_STEP_MPS,
                (n + 1) as f64 * STATIC_PATH_STEP_MPS,
            );
            match continue_path(&model, a, q, b) {
                Some(next) => {
                    q = next;
                    n += 1;
                }
                None => {
                    let start = if n == 0 { 0.5 * b } else { a };
                    return Ok((out, Some(end_between(start, q, b, u))));
                }
            }
        }
        let at_lattice = n as f64 * STATIC_PATH_STEP_MPS;
        if n > 0 && (u - at_lattice).abs() <= 1e-12 * u {
            out.push(point(u, q));
            continue;
        }
        match continue_path(&model, at_lattice, q, u) {
            Some(qu) => out.push(point(u, qu)),
            None => {
                let start = if n == 0 { 0.5 * u } else { at_lattice };
                return Ok((out, Some(end_between(start, q, u, u))));
            }
        }
    }
    Ok((out, None))
}
