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
            let j = model.jacobian_columns(&[q[0], q[1], 0.0, 0.0, ka, 1.0], 0.0, [0, 1]);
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
