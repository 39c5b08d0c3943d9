//! The structural damping a neutral cycle of given torsion amplitude needs, along the
//! static path: the U-g method applied to the harmonic-balance equations (a describing
//! function of the stall). Its first change of sign brackets the onset of the torsion family.

use crate::error::{Error, Result};
use crate::flutter::harmonic_balance::FlutterModel;
use crate::numeric::newton::chord_newton;
use crate::numeric::small_lu::SmallLu;
use std::f64::consts::PI;

/// A neutral cycle held by an added structural damping at a given speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampedCycle {
    /// Flow speed, m/s.
    pub speed_mps: f64,
    /// `(q̃1o, q̃2o, q̃1s, q̃1c, g, k)`: the unknowns of eqs 3.144-3.149 with the structural
    /// damping coefficient `g` (hysteretic, on both modes) in place of `kα`.
    pub y: [f64; 6],
}

impl DampedCycle {
    /// The structural damping coefficient `g` the cycle needs: negative while the flow damps
    /// it (stable), positive when the flow feeds it.
    pub fn damping(&self) -> f64 {
        self.y[4]
    }

    /// The harmonic-balance unknowns `(q̃1o, q̃2o, q̃1s, q̃1c, kα, k)` at this speed.
    pub fn unknowns(&self, model: &FlutterModel) -> [f64; 6] {
        let ka = model.omega_alpha * model.semichord / self.speed_mps;
        let y = self.y;
        [y[0], y[1], y[2], y[3], ka, y[5]]
    }
}

/// Solves eqs 3.144-3.149 at speed `speed_mps` and torsion amplitude `q2s` with a hysteretic
/// structural damping `g` on both modes (stiffness `K (1 + i g)`) as the unknown in place of
/// `kα`, by chord Newton from `start` (`y` of [`DampedCycle`]); `warm` carries the factored
/// Jacobian between nearby speeds.
pub fn damped_cycle(
    model: &FlutterModel,
    speed_mps: f64,
    q2s: f64,
    start: [f64; 6],
    tol: f64,
    max_iters: usize,
    warm: &mut Option<SmallLu<6>>,
) -> Result<DampedCycle> {
    let ka = model.omega_alpha * model.semichord / speed_mps;
    // Generalised stiffnesses of the bending and torsion equations (as in the residual).
    let kb = model.mu * PI * model.integrals[0] * model.omega_ratio.powi(2) * ka * ka;
    let kt = model.mu * PI * 0.25 * model.r_alpha.powi(2) * model.integrals[2] * ka * ka;
    let unknowns = |y: &[f64; 6]| [y[0], y[1], y[2], y[3], ka, y[5]];
    // i g K q: the sine part of q moves into the cosine equation and the cosine part, with its
    // sign changed, into the sine equation.
    let residual = |y: &[f64; 6]| {
        let mut r = model.residual(&unknowns(y), q2s);
        let g = y[4];
        r[2] -= g * kb * y[3];
        r[3] += g * kb * y[2];
        r[5] += g * kt * q2s;
        r
    };
    let jacobian = |y: &[f64; 6]| {
        const COLS: [usize; 5] = [0, 1, 2, 3, 5];
        let jx = model.jacobian_columns(&unknowns(y), q2s, COLS);
        let mut j = [[0.0; 6]; 6];
        for (row, jrow) in j.iter_mut().zip(&jx) {
            for (c, &col) in COLS.iter().enumerate() {
                row[col] = jrow[c];
            }
        }
        let g = y[4];
        j[2][3] -= g * kb;
        j[3][2] += g * kb;
        j[2][4] = -kb * y[3];
        j[3][4] = kb * y[2];
        j[5][4] = kt * q2s;
        j
    };
    match chord_newton(
        start,
        residual,
        jacobian,
        |y| y[5] > 0.0,
        tol,
        max_iters,
        warm,
    ) {
        Ok(end) => Ok(DampedCycle {
            speed_mps,
            y: end.y,
        }),
        Err((_, end)) => Err(Error::NotConverged {
            what: format!("damped harmonic balance at {speed_mps} m/s, q2s = {q2s}"),
            iterations: end.iterations as u64,
            residual: end.norm,
        }),
    }
}

/// The damped cycles of the torsion mode at the speeds `speeds` (increasing), each started
/// from the previous one and the first from the wind-off torsion mode (`k = kα`, `g = 0`),
/// up to and including the first speed at which the required damping changes sign. Returns
/// the cycles computed; the last two bracket the sign change when there is one.
pub fn damping_path(model: &FlutterModel, q2s: f64, speeds: &[f64]) -> Result<Vec<DampedCycle>> {
    let mut out: Vec<DampedCycle> = Vec::new();
    let mut warm = None;
    for &u in speeds {
        let start = match out.last() {
            Some(c) => c.y,
            None => [
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                model.omega_alpha * model.semichord / u,
            ],
        };
        let c = damped_cycle(model, u, q2s, start, 1e-9, 30, &mut warm)?;
        let crossed = out
            .last()
            .is_some_and(|p| p.damping().signum() != c.damping().signum());
        out.push(c);
        if crossed {
            break;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::FitTable;
    use crate::structure::Wing;

    /// With no stall the damped cycle at the linear flutter speed needs no damping, and the
    /// path's sign change brackets the HBM flutter speed of Table 1 (21.70 m/s).
    #[test]
    fn sign_change_brackets_linear_flutter() {
        let wing = Wing::chen1993();
        let mut model = FlutterModel::new(&wing, FitTable::chen1993_table5().model(), 0.0).unwrap();
        model.stall = false;
        let speeds: Vec<f64> = (1..=20).map(|i| 2.0 * i as f64).collect();
        let path = damping_path(&model, 1e-3, &speeds).unwrap();
        let (a, b) = (path[path.len() - 2], path[path.len() - 1]);
        assert!(a.damping() < 0.0 && b.damping() > 0.0);
        assert!(a.speed_mps < 21.70 && 21.70 < b.speed_mps, "{a:?} {b:?}");
        // At the flutter speed itself the cycle needs no damping.
        let lin = crate::flutter::harmonic_balance::linear_hbm_flutter(&wing, model.aero).unwrap();
        let y = [lin.x[0], lin.x[1], lin.x[2], lin.x[3], 0.01, lin.x[5]];
        let c = damped_cycle(&model, lin.speed_mps, lin.q2s, y, 1e-12, 30, &mut None).unwrap();
        assert!(c.damping().abs() < 1e-9, "{}", c.damping());
    }
}
