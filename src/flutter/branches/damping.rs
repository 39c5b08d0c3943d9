//! The structural damping a neutral cycle of given torsion amplitude needs, along the
//! static path: the U-g method applied to the harmonic-balance equations (a describing
//! function of the stall). Its first change of sign brackets the onset of the torsion family.

use crate::aero::Scalar;
use crate::error::{Error, Result};
use crate::flutter::harmonic_balance::unknown;
use crate::flutter::harmonic_balance::FlutterModel;
use crate::numeric::newton::{chord_newton, NewtonSettings};
use crate::numeric::small_lu::SmallLu;
use num_dual::DualSVec64;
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
        self.y[unknown::DAMPING]
    }

    /// The harmonic-balance unknowns `(q̃1o, q̃2o, q̃1s, q̃1c, kα, k)` at this speed.
    pub fn unknowns(&self, model: &FlutterModel) -> [f64; 6] {
        let ka = model.omega_alpha * model.semichord / self.speed_mps;
        let mut x = self.y;
        x[unknown::K_ALPHA] = ka;
        x
    }
}

/// The generalised stiffnesses of the bending and torsion equations at `kα` (as in the
/// residual): the hysteretic damping `g` multiplies them.
fn generalised_stiffnesses(model: &FlutterModel, ka: f64) -> (f64, f64) {
    let kb = model.mu * PI * model.integrals[0] * model.omega_ratio.powi(2) * ka * ka;
    let kt = model.mu * PI * 0.25 * model.r_alpha.powi(2) * model.integrals[2] * ka * ka;
    (kb, kt)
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
    newton: NewtonSettings,
    warm: &mut Option<SmallLu<6>>,
) -> Result<DampedCycle> {
    let ka = model.omega_alpha * model.semichord / speed_mps;
    let (kb, kt) = generalised_stiffnesses(model, ka);
    let unknowns = |y: &[f64; 6]| {
        let mut x = *y;
        x[unknown::K_ALPHA] = ka;
        x
    };
    // i g K q: the sine part of q moves into the cosine equation and the cosine part, with its
    // sign changed, into the sine equation.
    let residual = |y: &[f64; 6]| {
        let mut r = model.residual(&unknowns(y), q2s);
        let g = y[unknown::DAMPING];
        r[2] -= g * kb * y[unknown::BENDING_COSINE];
        r[3] += g * kb * y[unknown::BENDING_SINE];
        r[5] += g * kt * q2s;
        r
    };
    let jacobian = |y: &[f64; 6]| {
        // Every unknown but the damping, which stands where kα does in eqs 3.144-3.149.
        const COLS: [usize; 5] = [
            unknown::BENDING_MEAN,
            unknown::TORSION_MEAN,
            unknown::BENDING_SINE,
            unknown::BENDING_COSINE,
            unknown::REDUCED_FREQUENCY,
        ];
        let jx = model.jacobian_columns(&unknowns(y), q2s, COLS);
        let mut j = [[0.0; 6]; 6];
        for (row, jrow) in j.iter_mut().zip(&jx) {
            for (c, &col) in COLS.iter().enumerate() {
                row[col] = jrow[c];
            }
        }
        let g = y[unknown::DAMPING];
        j[2][unknown::BENDING_COSINE] -= g * kb;
        j[3][unknown::BENDING_SINE] += g * kb;
        j[2][unknown::DAMPING] = -kb * y[unknown::BENDING_COSINE];
        j[3][unknown::DAMPING] = kb * y[unknown::BENDING_SINE];
        j[5][unknown::DAMPING] = kt * q2s;
        j
    };
    match chord_newton(
        start,
        residual,
        jacobian,
        |y| y[unknown::REDUCED_FREQUENCY] > 0.0,
        newton,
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

/// A march of the required damping along the static path, speed by speed.
#[derive(Debug)]
pub struct DampingMarch<C> {
    /// The cycles computed, in increasing speed, up to and including the first speed at which
    /// the required damping changes sign: the last two bracket the sign change when there is
    /// one.
    pub cycles: Vec<C>,
    /// Why the march stopped short of both a sign change and the last speed (Newton did not
    /// converge there: the branch folds, or its frequency collapses), if it did.
    pub stopped: Option<Error>,
}

impl<C> DampingMarch<C> {
    /// The last two cycles when the damping changes sign between them.
    pub fn bracket(&self, damping: impl Fn(&C) -> f64) -> Option<(&C, &C)> {
        match self.cycles.as_slice() {
            [.., lo, hi] if damping(lo).signum() != damping(hi).signum() => Some((lo, hi)),
            _ => None,
        }
    }
}

/// The march shared by both families: each speed solved from the previous cycle's state
/// (the first from `first`), up to the first change of sign of `damping`.
fn march<C>(
    speeds: &[f64],
    first: impl Fn(f64) -> C,
    mut solve: impl FnMut(f64, &C) -> Result<C>,
    damping: impl Fn(&C) -> f64,
) -> DampingMarch<C> {
    let mut cycles: Vec<C> = Vec::new();
    for &u in speeds {
        let solved = match cycles.last() {
            Some(c) => solve(u, c),
            None => solve(u, &first(u)),
        };
        let c = match solved {
            Ok(c) => c,
            Err(e) => {
                return DampingMarch {
                    cycles,
                    stopped: Some(e),
                }
            }
        };
        let crossed = cycles
            .last()
            .is_some_and(|p| damping(p).signum() != damping(&c).signum());
        cycles.push(c);
        if crossed {
            break;
        }
    }
    DampingMarch {
        cycles,
        stopped: None,
    }
}

/// The damped cycles of the torsion mode at the speeds `speeds` (increasing), each started
/// from the previous one and the first from the wind-off torsion mode (`k = kα`, `g = 0`),
/// up to and including the first speed at which the required damping changes sign.
pub fn damping_path(model: &FlutterModel, q2s: f64, speeds: &[f64]) -> DampingMarch<DampedCycle> {
    let mut warm = None;
    march(
        speeds,
        |u| {
            let mut y = [0.0; 6];
            y[unknown::REDUCED_FREQUENCY] = model.omega_alpha * model.semichord / u;
            DampedCycle { speed_mps: u, y }
        },
        |u, c| damped_cycle(model, u, q2s, c.y, NewtonSettings::new(1e-9, 30), &mut warm),
        DampedCycle::damping,
    )
}

/// A neutral cycle of the bending family held by an added structural damping, at a given
/// stall-station amplitude, with the phase referenced to the bending motion (`q̃1c = 0`):
/// the wind-off bending mode, which has no torsion at all, is then a regular start (in the
/// torsion-referenced phase of eqs 3.144-3.149 its bending amplitude would be infinite).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampedBendingCycle {
    /// Flow speed, m/s.
    pub speed_mps: f64,
    /// `(q̃1o, q̃2o, q̃1s, q̃2s, q̃2c, g, k)`: mean deflections, the bending amplitude, the
    /// torsion's sine and cosine parts, the structural damping coefficient `g` (hysteretic,
    /// on both modes) and the reduced frequency.
    pub y: [f64; 7],
}

/// Where each unknown of a [`DampedBendingCycle`] sits in its vector `y`.
pub mod bending_unknown {
    /// `q̃1o`: the bending displacement's mean.
    pub const BENDING_MEAN: usize = 0;
    /// `q̃2o`: the torsion's mean, radians.
    pub const TORSION_MEAN: usize = 1;
    /// The bending amplitude (the phase's reference: the bending has no cosine part).
    pub const BENDING_AMPLITUDE: usize = 2;
    /// `q̃2s`: the torsion's part in phase with the bending.
    pub const TORSION_SINE: usize = 3;
    /// `q̃2c`: the torsion's part in quadrature with the bending.
    pub const TORSION_COSINE: usize = 4;
    /// The structural damping coefficient `g`.
    pub const DAMPING: usize = 5;
    /// `k = ω b / U`: the cycle's reduced frequency.
    pub const REDUCED_FREQUENCY: usize = 6;
}

impl DampedBendingCycle {
    /// The structural damping coefficient `g` the cycle needs (negative while the flow damps
    /// it).
    pub fn damping(&self) -> f64 {
        self.y[bending_unknown::DAMPING]
    }

    /// The same motion in the torsion-referenced phase of eqs 3.144-3.149 (`q̃2c = 0`): the
    /// unknowns `(q̃1o, q̃2o, q̃1s, q̃1c, kα, k)` at this speed and the torsion amplitude `q̃2s`.
    /// With `q2 = B sin(θ + φ)` the time shift `θ' = θ + φ` turns the bending `a sin θ` into
    /// `a cos φ sin θ' - a sin φ cos θ'`.
    pub fn torsion_referenced(&self, model: &FlutterModel) -> ([f64; 6], f64) {
        let [q1o, q2o, a, q2s, q2c, _, k] = self.y;
        let phi = q2c.atan2(q2s);
        let ka = model.omega_alpha * model.semichord / self.speed_mps;
        (
            [q1o, q2o, a * phi.cos(), -a * phi.sin(), ka, k],
            q2s.hypot(q2c),
        )
    }
}

/// Eqs 3.144-3.149 with the damping `g` of [`damped_cycle`], in the bending-referenced phase,
/// and the stall-station amplitude equation `αv - amplitude_rad` (eqs 3.129-3.131) as the
/// seventh, at `y` of [`DampedBendingCycle`].
fn damped_bending_residual<T: Scalar>(
    model: &FlutterModel,
    speed_mps: f64,
    amplitude_rad: f64,
    y: &[T; 7],
) -> [T; 7] {
    let ka = model.omega_alpha * model.semichord / speed_mps;
    let (kb, kt) = generalised_stiffnesses(model, ka);
    let [q1o, q2o, q1s, q2s, q2c, g, k] = *y;
    let zero = T::from(0.0);
    let x = [q1o, q2o, q1s, zero, T::from(ka), k];
    let r = model.residual_in_any_phase(&x, q2s, q2c, T::from(model.root_angle_rad));
    let (ph, pa) = model.modes_at_stall;
    let alpha_s = (q2s * 0.5 + k * q2c * 0.25) * pa;
    let alpha_c = (q2c * 0.5 - k * q2s * 0.25) * pa - k * q1s * ph;
    let amplitude = (alpha_s * alpha_s + alpha_c * alpha_c).sqrt();
    // i g K q: sine parts move into the cosine equations, cosine parts (sign changed) into
    // the sine equations; the bending has no cosine part here.
    [
        r[0],
        r[1],
        r[2],
        r[3] + g * q1s * kb,
        r[4] - g * q2c * kt,
        r[5] + g * q2s * kt,
        amplitude - amplitude_rad,
    ]
}

/// Solves the bending-referenced damped cycle at speed `speed_mps` and stall-station
/// amplitude `amplitude_rad` by chord Newton from `start` (`y` of [`DampedBendingCycle`]),
/// the Jacobian by forward-mode vector dual numbers; `warm` carries the factored Jacobian between
/// nearby speeds.
pub fn damped_bending_cycle(
    model: &FlutterModel,
    speed_mps: f64,
    amplitude_rad: f64,
    start: [f64; 7],
    newton: NewtonSettings,
    warm: &mut Option<SmallLu<7>>,
) -> Result<DampedBendingCycle> {
    let residual = |y: &[f64; 7]| damped_bending_residual(model, speed_mps, amplitude_rad, y);
    // The Jacobian in one pass of vector dual numbers (all seven derivatives together).
    let jacobian = |y: &[f64; 7]| {
        let yd: [DualSVec64<7>; 7] =
            std::array::from_fn(|i| DualSVec64::from_re(y[i]).derivative(i));
        crate::numeric::dual_rows(&damped_bending_residual(
            model,
            speed_mps,
            amplitude_rad,
            &yd,
        ))
    };
    // The bending amplitude stays positive (its sign change is the same cycle half a period
    // later) and so does the frequency.
    let admissible = |y: &[f64; 7]| {
        y[bending_unknown::BENDING_AMPLITUDE] > 0.0 && y[bending_unknown::REDUCED_FREQUENCY] > 0.0
    };
    match chord_newton(start, residual, jacobian, admissible, newton, warm) {
        Ok(end) => Ok(DampedBendingCycle {
            speed_mps,
            y: end.y,
        }),
        Err((_, end)) => Err(Error::NotConverged {
            what: format!(
                "damped bending cycle at {speed_mps} m/s, stall-station amplitude {:.4} deg",
                amplitude_rad.to_degrees()
            ),
            iterations: end.iterations as u64,
            residual: end.norm,
        }),
    }
}

/// The damped cycles of the bending mode at the speeds `speeds` (increasing) and stall-station
/// amplitude `amplitude_rad`, each started from the previous one and the first from the
/// wind-off bending mode (`k = ωh b / U`, no torsion, `g = 0`), up to and including the first
/// speed at which the required damping changes sign: the march of [`damping_path`] for the
/// bending family.
pub fn bending_damping_path(
    model: &FlutterModel,
    amplitude_rad: f64,
    speeds: &[f64],
) -> DampingMarch<DampedBendingCycle> {
    let mut warm = None;
    let ph = model.modes_at_stall.0;
    march(
        speeds,
        |u| {
            let k = model.omega_ratio * model.omega_alpha * model.semichord / u;
            let mut y = [0.0; 7];
            y[bending_unknown::BENDING_AMPLITUDE] = amplitude_rad / (ph * k);
            y[bending_unknown::REDUCED_FREQUENCY] = k;
            DampedBendingCycle { speed_mps: u, y }
        },
        |u, c| {
            damped_bending_cycle(
                model,
                u,
                amplitude_rad,
                c.y,
                NewtonSettings::new(1e-9, 30),
                &mut warm,
            )
        },
        DampedBendingCycle::damping,
    )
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
        let path = damping_path(&model, 1e-3, &speeds);
        let (&a, &b) = path.bracket(DampedCycle::damping).unwrap();
        assert!(a.damping() < 0.0 && b.damping() > 0.0);
        assert!(a.speed_mps < 21.70 && 21.70 < b.speed_mps, "{a:?} {b:?}");
        // At the flutter speed itself the cycle needs no damping.
        let lin = crate::flutter::harmonic_balance::linear_hbm_flutter(&wing, model.aero).unwrap();
        // The linear flutter point with the damping unknown (in place of kα) at 0.01.
        let mut y = lin.x;
        y[unknown::DAMPING] = 0.01;
        let c = damped_cycle(
            &model,
            lin.speed_mps,
            lin.q2s,
            y,
            NewtonSettings::new(1e-12, 30),
            &mut None,
        )
        .unwrap();
        assert!(c.damping().abs() < 1e-9, "{}", c.damping());
    }
}
