//! Shooting: the periodic orbit of the time-domain equations from a start near it, with the
//! monodromy matrix as the derivative of the integration's own map.

use super::{active_states, FloquetSettings, PeriodicOrbit};
use crate::error::{invalid, Error, Result};
use crate::flutter::time_domain::{TimeDomainModel, STATES};
use crate::numeric::dopri::{
    integrate_across_kinks, AcceptedStep, DormandPrince, OdeSystem, Tangent,
};
use std::f64::consts::TAU;
use std::ops::ControlFlow;

/// Samples of the stall-station angle per period for the orbit's mean and amplitude.
const ANGLE_SAMPLES: usize = 256;

/// The monodromy matrix `∂φ(T, y0)/∂y0` (rows: states at the end).
pub type Monodromy = [[f64; STATES]; STATES];

/// What one period of the orbit gives.
struct PeriodEnd {
    /// The state after the period.
    state: [f64; STATES],
    /// Mean of the stall-station angle, radians.
    mean_rad: f64,
    /// Its first-harmonic amplitude, radians.
    amplitude_rad: f64,
    /// `∂y(T)/∂y(0)` of the integration, when asked for.
    monodromy: Option<Monodromy>,
}

/// The stall-station angle sampled at [`ANGLE_SAMPLES`] equal steps of one period from the
/// dense output, summed into its mean and first harmonic.
struct AngleSampler {
    next: usize,
    dt: f64,
    sums: [f64; 3],
}

impl AngleSampler {
    fn new(period: f64) -> Self {
        Self {
            next: 0,
            dt: period / ANGLE_SAMPLES as f64,
            sums: [0.0; 3],
        }
    }

    /// Takes the samples inside an accepted step (the orbit is its first [`STATES`] states).
    fn take<const N: usize>(&mut self, model: &TimeDomainModel, step: &AcceptedStep<N>) {
        while self.next < ANGLE_SAMPLES && self.next as f64 * self.dt <= step.t1 {
            let s = step.state_at(self.next as f64 * self.dt);
            let y: [f64; STATES] = std::array::from_fn(|i| s[i]);
            let a = model.stall_station_angle(&y);
            let phase = TAU * self.next as f64 / ANGLE_SAMPLES as f64;
            self.sums[0] += a;
            self.sums[1] += a * phase.sin();
            self.sums[2] += a * phase.cos();
            self.next += 1;
        }
    }

    /// Mean and first-harmonic amplitude.
    fn mean_and_amplitude(&self) -> (f64, f64) {
        let n = ANGLE_SAMPLES as f64;
        (self.sums[0] / n, 2.0 / n * self.sums[1].hypot(self.sums[2]))
    }
}

/// One period of the orbit from `y0`, with its stall-station angle's mean and amplitude, and
/// with the monodromy matrix when `with_monodromy`: the derivative of the integration's map
/// ([`Tangent`], Bock's internal numerical differentiation), the Jacobians taken at every
/// stage of every accepted step. The steps end on each crossing of a break point of the
/// static curves, where the Jacobian jumps; the matrix is then as accurate as the orbit (on
/// the Table 5 cycle of 6 deg at root angle 5 deg, within 3.5e-9 of the variational equations
/// integrated to 1e-11 and of central differences of the flow, at the default tolerance 1e-9;
/// within 2e-4 when the steps straddle the crossings).
fn one_period(
    model: &TimeDomainModel,
    y0: &[f64; STATES],
    period: f64,
    integrator: &DormandPrince,
    with_monodromy: bool,
) -> Result<PeriodEnd> {
    let mut sampler = AngleSampler::new(period);
    let mut tangent = with_monodromy.then(Tangent::<STATES>::identity);
    let end = integrate_across_kinks(
        model,
        integrator,
        0.0,
        *y0,
        period,
        |step| model.first_kink(step),
        |step| {
            sampler.take(model, step);
            if let Some(t) = tangent.as_mut() {
                t.advance(step, |_, y, direction| model.jacobian_along(y, direction));
            }
            ControlFlow::Continue(())
        },
    )?;
    let (mean_rad, amplitude_rad) = sampler.mean_and_amplitude();
    Ok(PeriodEnd {
        state: end.y,
        mean_rad,
        amplitude_rad,
        monodromy: tangent.map(|t| *t.matrix()),
    })
}

/// The periodic orbit of `model` from the start `y_start` and period guess `period_guess`
/// (in `τ`), with its monodromy matrix.
///
/// Errors: the integration fails, the Newton matrix is singular, or the orbit does not close
/// to `settings.tolerance` within `settings.max_iterations` (reported with its residual).
pub fn periodic_orbit(
    model: &TimeDomainModel,
    y_start: [f64; STATES],
    period_guess: f64,
    settings: &FloquetSettings,
) -> Result<(PeriodicOrbit, Monodromy)> {
    periodic_orbit_from(model, y_start, period_guess, None, settings)
}

/// [`periodic_orbit`] with a first Newton matrix: the monodromy matrix of a nearby orbit (a
/// neighbour's on a branch), used until an iteration fails to cut the residual five-fold, so
/// that a start already close to its orbit needs no monodromy matrix of its own but the last.
pub fn periodic_orbit_from(
    model: &TimeDomainModel,
    y_start: [f64; STATES],
    period_guess: f64,
    newton_matrix: Option<&Monodromy>,
    settings: &FloquetSettings,
) -> Result<(PeriodicOrbit, Monodromy)> {
    if !(period_guess.is_finite() && period_guess > 0.0) {
        return Err(invalid("period_tau", period_guess, "must be positive"));
    }
    let active = active_states(model);
    let mut f_ref = [0.0; STATES];
    model.rhs(0.0, &y_start, &mut f_ref);
    let (mut y0, mut period) = (y_start, period_guess);
    let mut residual = f64::INFINITY;
    // The chord method: an iteration integrates the orbit alone; the monodromy matrix of
    // the Newton matrix is taken at the first iterate (unless a neighbour's is given), and
    // again only when an iteration fails to cut the residual five-fold, from a pass at the
    // Newton matrix's tolerance (it steers the iterates, it does not decide where they end).
    // The multipliers are those of the orbit found, at the integrator's own tolerance: the
    // pass the iterations are expected to close on (the residual cut as much as by the last
    // iteration) carries the monodromy matrix with it, and an orbit found otherwise gets a
    // pass of its own.
    let mut jacobian: Option<Monodromy> = newton_matrix.copied();
    let mut first_residual = f64::INFINITY;
    let mut best: Option<(PeriodicOrbit, Option<Monodromy>)> = None;
    let mut with_monodromy = false;
    let integrator = &settings.integrator;
    let steering = DormandPrince {
        rtol: integrator.rtol.max(NEWTON_MATRIX_RTOL),
        atol: integrator.atol.max(NEWTON_MATRIX_RTOL * 1e-2),
        ..*integrator
    };
    // The multipliers are those of the orbit found, not of an earlier iterate.
    let finish = |orbit: PeriodicOrbit, monodromy: Option<Monodromy>| match monodromy {
        Some(m) => Ok((orbit, m)),
        None => one_period(
            model,
            &orbit.initial_state,
            orbit.period_tau,
            integrator,
            true,
        )
        .map(|end| (orbit, end.monodromy.unwrap_or_default())),
    };
    for iteration in 1..=settings.max_iterations {
        // The first pass runs at the steering tolerance (with the first Newton matrix when
        // there is none yet): from a start off its orbit the residual needs no more, and it
        // is not taken as closed.
        let mut loose = iteration == 1;
        let mut end = if loose {
            one_period(model, &y0, period, &steering, jacobian.is_none())?
        } else {
            one_period(model, &y0, period, integrator, with_monodromy)?
        };
        let scale = y0[..active].iter().fold(1.0, |a: f64, v| a.max(v.abs()));
        if loose && gap(&end.state, &y0, active) <= LOOSE_TRUST * steering.rtol * scale {
            // A start as close to its orbit as the loose pass can tell (the balance of a
            // linear cycle is its orbit): the residual of the integrator's own tolerance.
            if end.monodromy.is_some() {
                jacobian = end.monodromy;
            }
            end = one_period(model, &y0, period, integrator, false)?;
            loose = false;
        }
        let y_end = end.state;
        let r: [f64; STATES] = std::array::from_fn(|i| y_end[i] - y0[i]);
        let previous = residual;
        residual = gap(&y_end, &y0, active);
        if iteration == 1 {
            first_residual = residual;
        } else if residual > DIVERGED * first_residual {
            // Single shooting cannot follow a strongly unstable orbit from a poor start.
            return Err(Error::NotConverged {
                what: format!(
                    "periodic orbit by shooting (the iterates diverge from the harmonic-balance \
                     start, period {period:.4} in τ, {} m/s)",
                    model.speed_mps
                ),
                iterations: iteration as u64,
                residual,
            });
        }
        let here = PeriodicOrbit {
            initial_state: y0,
            period_tau: period,
            frequency_hz: 1.0 / (period * model.seconds_per_tau()),
            mean_angle_deg: end.mean_rad.to_degrees(),
            amplitude_deg: end.amplitude_rad.to_degrees(),
            residual,
            iterations: iteration,
        };
        if let Some((b, m)) = best
            .filter(|(b, _)| residual.is_nan() || residual > 0.2 * b.residual)
            .filter(|_| !loose)
        {
            // The closure beyond acceptance stalled (at the integration's error, or on a
            // family of cycles where the iterates slide): the best accepted iterate.
            return finish(b, m);
        }
        // Accepted when closed to the tolerance of the states (at least 1: their static part
        // is near 1 on every cycle), and finished when closed to the tolerance of the orbit's
        // own size too, `max |f(y0)| T / 2π` (the amplitude of a harmonic motion in the
        // residual's norm): a 0.2-deg cycle closed to 1e-7 of the states alone is open by
        // 3e-5 of itself, and its trivial multiplier is 2e-6 from 1. Between the two the
        // iterations go on while each cuts the residual five-fold, down to `CLOSURE_FLOOR`
        // times the integrator's relative tolerance, its own error.
        let mut f_start = [0.0; STATES];
        model.rhs(0.0, &y0, &mut f_start);
        let size = f_start[..active]
            .iter()
            .fold(0.0, |a: f64, v| a.max(v.abs()))
            * period
            / TAU;
        let accepted = settings.tolerance * scale;
        let closed = (settings.tolerance * size)
            .max(CLOSURE_FLOOR * integrator.rtol * scale)
            .min(accepted);
        if residual <= closed && !loose {
            return finish(here, end.monodromy);
        }
        if residual <= accepted && !loose {
            if residual > 0.2 * previous {
                // The iterations contract too slowly to close it further for the cost.
                return finish(here, end.monodromy);
            }
            best = Some((here, end.monodromy));
        }
        if let Some(m) = end.monodromy {
            // A pass that carried its matrix: the best Newton matrix there is.
            jacobian = Some(m);
        } else if jacobian.is_none() || residual > 0.2 * previous {
            // Near the orbit a matrix of the steering tolerance limits the iterations
            // (where a second multiplier is near 1, `M - I` is nearly singular and its
            // error is amplified): there the matrix is of the multipliers' own tolerance.
            let tolerance = if residual <= FINE_MATRIX_RESIDUAL * accepted {
                integrator
            } else {
                &steering
            };
            jacobian = one_period(model, &y0, period, tolerance, true)?.monodromy;
        }
        // The next pass carries the monodromy matrix when it is expected to close.
        with_monodromy = previous.is_finite() && residual * (residual / previous) <= closed;
        // [M - I, f(y(T)); f(y_ref)ᵀ, 0] [Δy; ΔT] = -[r; f(y_ref)·(y0 - y_ref)].
        let m = jacobian.unwrap_or_default();
        let mut f_end = [0.0; STATES];
        model.rhs(0.0, &y_end, &mut f_end);
        let mut a = [[0.0; STATES + 1]; STATES + 1];
        let mut b = [0.0; STATES + 1];
        for i in 0..STATES {
            if i < active {
                a[i][..STATES].copy_from_slice(&m[i]);
                a[i][i] -= 1.0;
                a[i][STATES] = f_end[i];
                b[i] = -r[i];
                a[STATES][i] = f_ref[i];
                b[STATES] -= f_ref[i] * (y0[i] - y_start[i]);
            } else {
                // A state that does not move keeps its value.
                a[i][i] = 1.0;
            }
        }
        let step = least_norm_step(&a, &b).ok_or_else(|| Error::NotConverged {
            what: "periodic orbit by shooting (singular Newton matrix)".into(),
            iterations: iteration as u64,
            residual,
        })?;
        // Damped: no state moves by more than half the orbit's size and the period by no
        // more than a quarter in one step (a full step from a poor start can throw the orbit
        // into a motion so large that the stall lag becomes too stiff to integrate).
        let largest = step[..active].iter().fold(0.0, |a: f64, v| a.max(v.abs()));
        let damping = (MAX_STATE_STEP * scale / largest.max(f64::MIN_POSITIVE))
            .min(MAX_PERIOD_STEP * period / step[STATES].abs().max(f64::MIN_POSITIVE))
            .min(1.0);
        for (yi, s) in y0.iter_mut().zip(&step) {
            *yi += damping * s;
        }
        period += damping * step[STATES];
    }
    if let Some((b, m)) = best {
        return finish(b, m);
    }
    Err(Error::NotConverged {
        what: format!(
            "periodic orbit by shooting (period {period:.4} in τ, {} m/s)",
            model.speed_mps
        ),
        iterations: settings.max_iterations as u64,
        residual,
    })
}

/// The closest an accepted orbit is closed further, in units of the integrator's relative
/// tolerance of the states (the error of one period's integration is a few of them).
const CLOSURE_FLOOR: f64 = 10.0;

/// `max |a - b|` over the first `active` states.
fn gap(a: &[f64; STATES], b: &[f64; STATES], active: usize) -> f64 {
    a[..active]
        .iter()
        .zip(&b[..active])
        .fold(0.0, |m: f64, (x, y)| m.max((x - y).abs()))
}

/// The residual of a pass at the steering tolerance, in units of that tolerance times the
/// states' scale, below which it is not trusted to steer (the pass's own error is some ten of
/// them) and the iteration's pass is taken again at the integrator's tolerance.
const LOOSE_TRUST: f64 = 100.0;

/// The residual, in units of the accepted one, below which a Newton matrix taken afresh is
/// integrated to the multipliers' tolerance rather than the steering one.
const FINE_MATRIX_RESIDUAL: f64 = 100.0;

/// Relative tolerance of the monodromy matrices that only steer the Newton iterates.
const NEWTON_MATRIX_RTOL: f64 = 1e-6;

/// Growth of the shooting residual over its first value at which the iterates are judged
/// to diverge.
const DIVERGED: f64 = 100.0;

/// Largest change of a state in one Newton step, relative to the largest state (at least 1).
const MAX_STATE_STEP: f64 = 0.5;

/// Largest relative change of the period in one Newton step.
const MAX_PERIOD_STEP: f64 = 0.25;

/// Relative size below which a singular value of the shooting's Newton matrix counts as zero.
const SINGULAR_CUTOFF: f64 = 1e-7;

/// The Newton step of least norm, `Σ v_i (u_iᵀ b) / σ_i` over the singular values above
/// [`SINGULAR_CUTOFF`] of the largest. A cycle inside one straight piece of the static curves
/// belongs to a family of any amplitude (the equations are linear there, the branch is
/// vertical and a second multiplier is 1): the matrix is then singular along the family, and
/// a plain solve would slide the orbit along it on integration error alone.
fn least_norm_step(
    a: &[[f64; STATES + 1]; STATES + 1],
    b: &[f64; STATES + 1],
) -> Option<[f64; STATES + 1]> {
    const N: usize = STATES + 1;
    let m = faer::Mat::<f64>::from_fn(N, N, |i, j| a[i][j]);
    let svd = m.svd().ok()?;
    let (u, v, sigma) = (svd.U(), svd.V(), svd.S().column_vector());
    let largest = (0..N).map(|i| sigma[i]).fold(0.0, f64::max);
    if !(largest.is_finite() && largest > 0.0) {
        return None;
    }
    let mut x = [0.0; N];
    for i in 0..N {
        if sigma[i] > SINGULAR_CUTOFF * largest {
            let c = (0..N).map(|r| u[(r, i)] * b[r]).sum::<f64>() / sigma[i];
            for (j, xj) in x.iter_mut().enumerate() {
                *xj += c * v[(j, i)];
            }
        }
    }
    Some(x)
}
