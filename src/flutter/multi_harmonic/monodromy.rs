//! Floquet multipliers from the monodromy matrix along a balanced cycle.
//!
//! Hill's matrix ([`super::hill`]) has `n (2H + 1)` eigenvalues of which `n` are kept, and a
//! dense eigensolver spends nearly all of a cycle's cost on it; where a mode is several times
//! faster than the cycle, its kept copy is out of the truncation's reach. The same exponents
//! are those of the monodromy matrix `M = Φ(T)` of the variational equations `Φ' = J(y(τ)) Φ`,
//! `Φ(0) = I`, along the cycle. Here `y(τ)` is the balance's own Fourier series, not an
//! integration of the flow: a cycle whose multipliers are large (the bending family's run to
//! 1e5) is then as easy as a stable one, where single shooting loses the orbit within a
//! period. The equations are integrated by the classical fourth-order Runge-Kutta method on
//! steps no longer than a 32nd of a torsion period (64 change no multiplier of the Table 5
//! branches at 1 and 10 deg in its fourth decimal), each step cut where the stall-station
//! angle crosses a break of the static curves, the Jacobian on each piece taken with the
//! slopes of the side the piece lies on (so no step straddles a jump of `J`). The multipliers
//! are then the shooting's: the trivial one along the flow, the others those of the Poincaré
//! map ([`crate::flutter::floquet::poincare_multipliers`]).

use super::{BalanceCycle, BalanceSettings, FourierGrid};
use crate::error::Result;
use crate::flutter::floquet::{poincare_multipliers, CycleStability, Monodromy};
use crate::flutter::harmonic_balance::FlutterModel;
use crate::flutter::time_domain::{Jacobian, TimeDomainModel, STATES};
use std::f64::consts::TAU;

/// Steps per torsion period at most (the modal states' fastest motion).
pub const STEPS_PER_TORSION_PERIOD: f64 = 32.0;

/// `a b` for `STATES × STATES` matrices.
fn product(a: &Jacobian, b: &Monodromy) -> Monodromy {
    let mut out = [[0.0; STATES]; STATES];
    for (row, a_row) in out.iter_mut().zip(a) {
        for (k, a_ik) in a_row.iter().enumerate() {
            if *a_ik != 0.0 {
                for (o, b_kj) in row.iter_mut().zip(&b[k]) {
                    *o += a_ik * b_kj;
                }
            }
        }
    }
    out
}

/// `a + s b`.
fn plus(a: &Monodromy, s: f64, b: &Monodromy) -> Monodromy {
    std::array::from_fn(|i| std::array::from_fn(|j| a[i][j] + s * b[i][j]))
}

/// One classical Runge-Kutta step of `Φ' = J(τ) Φ` from `phi` over `h`, the Jacobians at the
/// step's start, middle and end being `j0, jm, j1`.
fn rk4_step(phi: &Monodromy, h: f64, j0: &Jacobian, jm: &Jacobian, j1: &Jacobian) -> Monodromy {
    let k1 = product(j0, phi);
    let k2 = product(jm, &plus(phi, 0.5 * h, &k1));
    let k3 = product(jm, &plus(phi, 0.5 * h, &k2));
    let k4 = product(j1, &plus(phi, h, &k3));
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            phi[i][j] + h / 6.0 * (k1[i][j] + 2.0 * k2[i][j] + 2.0 * k3[i][j] + k4[i][j])
        })
    })
}

/// The phase `θ` in `(a, b)` where the stall-station angle of `cycle` crosses `angle`, the
/// angle minus `angle` being `ga` and `gb` (of opposite signs) at the ends.
fn crossing(
    model: &TimeDomainModel,
    cycle: &BalanceCycle,
    angle: f64,
    (a, ga): (f64, f64),
    (b, gb): (f64, f64),
) -> f64 {
    let g = |t: f64| model.stall_station_angle(&cycle.state_at(t)) - angle;
    crate::flutter::time_domain::crossing(g, (a, ga), (b, gb))
}

/// The monodromy matrix of `model` (the cycle's own, at its speed) along `cycle`.
pub fn monodromy_along(model: &TimeDomainModel, cycle: &BalanceCycle) -> Result<Monodromy> {
    let k = cycle.reduced_frequency;
    let torsion_period = TAU / model.torsion_reduced_frequency();
    let steps = (cycle.period_tau() / torsion_period * STEPS_PER_TORSION_PERIOD).ceil() as usize;
    let steps = steps.max(2 * cycle.harmonics + 1).max(16);
    let d_theta = TAU / steps as f64;
    // The states at every step's ends and middle, by one inverse transform.
    let nodes = 2 * steps;
    let mut samples = vec![0.0; cycle.states * nodes];
    FourierGrid::new(cycle.harmonics, nodes).to_samples(&cycle.coefficients, &mut samples);
    let node = |j: usize| -> [f64; STATES] {
        let j = j % nodes;
        std::array::from_fn(|i| {
            if i < cycle.states {
                samples[i * nodes + j]
            } else {
                0.0
            }
        })
    };
    let breaks = model.break_angles();
    let angle_at = |theta: f64| model.stall_station_angle(&cycle.state_at(theta));
    let mut phi: Monodromy =
        std::array::from_fn(|i| std::array::from_fn(|j| f64::from(u8::from(i == j))));
    for s in 0..steps {
        let (y0, ym, y1) = (node(2 * s), node(2 * s + 1), node(2 * s + 2));
        let (a0, a1) = (
            model.stall_station_angle(&y0),
            model.stall_station_angle(&y1),
        );
        let (t0, t1) = (s as f64 * d_theta, (s + 1) as f64 * d_theta);
        let mut cuts: Vec<f64> = breaks
            .iter()
            .filter(|&&b| (a0 - b) * (a1 - b) < 0.0)
            .map(|&b| crossing(model, cycle, b, (t0, a0 - b), (t1, a1 - b)))
            .collect();
        if cuts.is_empty() {
            let side = model.stall_station_angle(&ym);
            let jac = |y: &[f64; STATES]| model.jacobian_with_slopes_at(y, side);
            phi = rk4_step(&phi, d_theta / k, &jac(&y0), &jac(&ym), &jac(&y1));
            continue;
        }
        cuts.push(t0);
        cuts.push(t1);
        cuts.sort_by(f64::total_cmp);
        for piece in cuts.windows(2) {
            let (p0, p1) = (piece[0], piece[1]);
            if p1 <= p0 {
                continue;
            }
            let pm = 0.5 * (p0 + p1);
            // The slopes of this piece's side of the break: those at its middle.
            let side = angle_at(pm);
            let jac = |t: f64| model.jacobian_with_slopes_at(&cycle.state_at(t), side);
            phi = rk4_step(&phi, (p1 - p0) / k, &jac(p0), &jac(pm), &jac(p1));
        }
    }
    if phi.iter().flatten().any(|v| !v.is_finite()) {
        return Err(crate::error::failed(
            "monodromy matrix along the balanced cycle",
            "the variational equations overflowed",
        ));
    }
    Ok(phi)
}

/// The stability of `cycle` (a balance of `equations`) from its monodromy matrix along the
/// balance, as the shooting's [`CycleStability`] (`balance_amplitude_deg`: the stall-station
/// amplitude of the thesis cycle it came from).
pub fn monodromy_stability(
    equations: &FlutterModel,
    cycle: &BalanceCycle,
    balance_amplitude_deg: f64,
    settings: &BalanceSettings,
) -> Result<CycleStability> {
    let model = TimeDomainModel::new(
        equations.clone(),
        cycle.speed_mps,
        equations.aero.r_mode,
        settings.mean_filter_periods,
    )?;
    let m = monodromy_along(&model, cycle)?;
    let y0 = cycle.state_at(0.0);
    let flow = model.derivatives(&y0);
    let (trivial, multipliers) = poincare_multipliers(&m, &flow, cycle.states)?;
    Ok(super::hill::balanced_stability(
        cycle,
        balance_amplitude_deg,
        trivial,
        multipliers,
    ))
}
