//! Shooting: the periodic orbit of the time-domain equations from a start near it, with the
//! monodromy matrix as the derivative of the integration's own map.

use super::{FloquetSettings, PeriodicOrbit};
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
///
/// The chord method: an iteration integrates the orbit alone; the monodromy matrix of the
/// Newton matrix is taken at the first iterate (unless a neighbour's is given), and again only
/// when an iteration fails to cut the residual five-fold, from a pass at the Newton matrix's
/// tolerance (it steers the iterates, it does not decide where they end). The multipliers are
/// those of the orbit found, at the integrator's own tolerance: the pass the iterations are
/// expected to close on carries the monodromy matrix with it, and an orbit found otherwise
/// gets a pass of its own. How the orbit was closed is its [`OrbitClosure`].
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
    let mut shooting = Shooting::new(model, y_start, period_guess, newton_matrix, settings);
    for iteration in 1..=settings.max_iterations {
        if let Some((orbit, monodromy)) = shooting.iterate(iteration)? {
            return shooting.finish(orbit, monodromy);
        }
    }
    if let Some((mut b, m)) = shooting.best.take() {
        b.closure = OrbitClosure::IterationLimit;
        return shooting.finish(b, m);
    }
    Err(Error::NotConverged {
        what: format!(
            "periodic orbit by shooting (period {:.4} in τ, {} m/s)",
            shooting.period, model.speed_mps
        ),
        iterations: settings.max_iterations as u64,
        residual: shooting.residual,
    })
}

/// How a periodic orbit was closed by shooting.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OrbitClosure {
    /// Closed to the tolerance of the orbit's own size (or the integration's error).
    Closed,
    /// Accepted (closed to the tolerance of the states), its iterations contracting too
    /// slowly to close it further for the cost.
    ContractionSlowed,
    /// The best accepted iterate, where the closure beyond acceptance stalled (at the
    /// integration's error, or on a family of cycles where the iterates slide).
    Stalled,
    /// The best accepted iterate when the iterations ran out.
    IterationLimit,
    /// Not shot: the cycle of a multi-harmonic balance, converged to its tolerance
    /// ([`crate::flutter::multi_harmonic`]).
    Balanced,
}

impl OrbitClosure {
    /// In words: `closed`, `contraction slowed`, `stalled`, `iteration limit`, `balanced`.
    pub fn name(self) -> &'static str {
        match self {
            OrbitClosure::Closed => "closed",
            OrbitClosure::ContractionSlowed => "contraction slowed",
            OrbitClosure::Stalled => "stalled",
            OrbitClosure::IterationLimit => "iteration limit",
            OrbitClosure::Balanced => "balanced",
        }
    }
}

/// An orbit found, with the monodromy matrix its last pass carried (if it did).
type Found = (PeriodicOrbit, Option<Monodromy>);

/// The shooting solver's problem and state: the model, the integrators, the current start and
/// period with their residual, the Newton matrix and the best accepted iterate.
struct Shooting<'a> {
    model: &'a TimeDomainModel,
    settings: &'a FloquetSettings,
    /// The integrator of the multipliers' tolerance.
    integrator: &'a DormandPrince,
    /// The looser one of the passes that only steer.
    steering: DormandPrince,
    /// The states that move (the others keep their values).
    active: usize,
    y_start: [f64; STATES],
    /// The flow at the start: the phase condition's normal.
    f_ref: [f64; STATES],
    y0: [f64; STATES],
    period: f64,
    residual: f64,
    first_residual: f64,
    jacobian: Option<Monodromy>,
    best: Option<Found>,
    /// Whether the next pass carries the monodromy matrix (expected to close).
    with_monodromy: bool,
}

impl<'a> Shooting<'a> {
    fn new(
        model: &'a TimeDomainModel,
        y_start: [f64; STATES],
        period_guess: f64,
        newton_matrix: Option<&Monodromy>,
        settings: &'a FloquetSettings,
    ) -> Self {
        let mut f_ref = [0.0; STATES];
        model.rhs(0.0, &y_start, &mut f_ref);
        let integrator = &settings.integrator;
        Shooting {
            model,
            settings,
            integrator,
            steering: DormandPrince {
                rtol: integrator.rtol.max(NEWTON_MATRIX_RTOL),
                atol: integrator.atol.max(NEWTON_MATRIX_RTOL * 1e-2),
                ..*integrator
            },
            active: model.moving_states(),
            y_start,
            f_ref,
            y0: y_start,
            period: period_guess,
            residual: f64::INFINITY,
            first_residual: f64::INFINITY,
            jacobian: newton_matrix.copied(),
            best: None,
            with_monodromy: false,
        }
    }

    /// The orbit with the multipliers' matrix of the orbit found, not of an earlier iterate.
    fn finish(
        &self,
        orbit: PeriodicOrbit,
        monodromy: Option<Monodromy>,
    ) -> Result<(PeriodicOrbit, Monodromy)> {
        match monodromy {
            Some(m) => Ok((orbit, m)),
            None => one_period(
                self.model,
                &orbit.initial_state,
                orbit.period_tau,
                self.integrator,
                true,
            )
            .map(|end| (orbit, end.monodromy.unwrap_or_default())),
        }
    }

    /// One iteration: a pass over the period, the residual judged, the Newton matrix kept
    /// current and the damped Newton step taken. `Some` when the orbit is found.
    fn iterate(&mut self, iteration: usize) -> Result<Option<Found>> {
        let (end, loose) = self.pass(iteration)?;
        let scale = self.y0[..self.active]
            .iter()
            .fold(1.0, |a: f64, v| a.max(v.abs()));
        let y_end = end.state;
        let r: [f64; STATES] = std::array::from_fn(|i| y_end[i] - self.y0[i]);
        let previous = self.residual;
        let residual = gap(&y_end, &self.y0, self.active);
        self.residual = residual;
        if iteration == 1 {
            self.first_residual = residual;
        } else if residual > DIVERGED * self.first_residual {
            // Single shooting cannot follow a strongly unstable orbit from a poor start.
            return Err(Error::NotConverged {
                what: format!(
                    "periodic orbit by shooting (the iterates diverge from the harmonic-balance \
                     start, period {:.4} in τ, {} m/s)",
                    self.period, self.model.speed_mps
                ),
                iterations: iteration as u64,
                residual,
            });
        }
        let here = PeriodicOrbit {
            initial_state: self.y0,
            period_tau: self.period,
            frequency_hz: 1.0 / (self.period * self.model.seconds_per_tau()),
            mean_angle_deg: end.mean_rad.to_degrees(),
            amplitude_deg: end.amplitude_rad.to_degrees(),
            residual,
            iterations: iteration,
            closure: OrbitClosure::Closed,
        };
        if let Some((mut b, m)) = self
            .best
            .filter(|(b, _)| residual.is_nan() || residual > 0.2 * b.residual)
            .filter(|_| !loose)
        {
            b.closure = OrbitClosure::Stalled;
            return Ok(Some((b, m)));
        }
        let (accepted, closed) = self.tolerances(scale);
        if residual <= closed && !loose {
            return Ok(Some((here, end.monodromy)));
        }
        if residual <= accepted && !loose {
            if residual > 0.2 * previous {
                let slowed = PeriodicOrbit {
                    closure: OrbitClosure::ContractionSlowed,
                    ..here
                };
                return Ok(Some((slowed, end.monodromy)));
            }
            self.best = Some((here, end.monodromy));
        }
        self.update_newton_matrix(end.monodromy, previous, accepted)?;
        self.with_monodromy = previous.is_finite() && residual * (residual / previous) <= closed;
        self.newton_step(&y_end, &r, scale, iteration)?;
        Ok(None)
    }

    /// One period from the current start: the first at the steering tolerance (with the first
    /// Newton matrix when there is none yet), not taken as closed, unless the start is as
    /// close to its orbit as the loose pass can tell (the balance of a linear cycle is its
    /// orbit): then again at the integrator's own tolerance. Returns the pass and whether it
    /// is loose.
    fn pass(&mut self, iteration: usize) -> Result<(PeriodEnd, bool)> {
        let (model, y0, period) = (self.model, self.y0, self.period);
        if iteration != 1 {
            let end = one_period(model, &y0, period, self.integrator, self.with_monodromy)?;
            return Ok((end, false));
        }
        let end = one_period(model, &y0, period, &self.steering, self.jacobian.is_none())?;
        let scale = y0[..self.active]
            .iter()
            .fold(1.0, |a: f64, v| a.max(v.abs()));
        if gap(&end.state, &y0, self.active) <= LOOSE_TRUST * self.steering.rtol * scale {
            if end.monodromy.is_some() {
                self.jacobian = end.monodromy;
            }
            let end = one_period(model, &y0, period, self.integrator, false)?;
            return Ok((end, false));
        }
        Ok((end, true))
    }

    /// The residuals at which an iterate is accepted and at which it is closed.
    ///
    /// Accepted when closed to the tolerance of the states (at least 1: their static part is
    /// near 1 on every cycle), and closed when closed to the tolerance of the orbit's own size
    /// too, `max |f(y0)| T / 2π` (the amplitude of a harmonic motion in the residual's norm):
    /// a 0.2-deg cycle closed to 1e-7 of the states alone is open by 3e-5 of itself, and its
    /// trivial multiplier is 2e-6 from 1. Between the two the iterations go on while each
    /// cuts the residual five-fold, down to [`CLOSURE_FLOOR`] times the integrator's relative
    /// tolerance, its own error.
    fn tolerances(&self, scale: f64) -> (f64, f64) {
        let mut f_start = [0.0; STATES];
        self.model.rhs(0.0, &self.y0, &mut f_start);
        let size = f_start[..self.active]
            .iter()
            .fold(0.0, |a: f64, v| a.max(v.abs()))
            * self.period
            / TAU;
        let accepted = self.settings.tolerance * scale;
        let closed = (self.settings.tolerance * size)
            .max(CLOSURE_FLOOR * self.integrator.rtol * scale)
            .min(accepted);
        (accepted, closed)
    }

    /// Keeps the Newton matrix current: a pass that carried its matrix gives the best there
    /// is; without one, or when the last iteration did not cut the residual five-fold, a
    /// matrix is taken afresh (near the orbit at the multipliers' own tolerance: where a
    /// second multiplier is near 1, `M - I` is nearly singular and a matrix of the steering
    /// tolerance's error is amplified).
    fn update_newton_matrix(
        &mut self,
        carried: Option<Monodromy>,
        previous: f64,
        accepted: f64,
    ) -> Result<()> {
        if let Some(m) = carried {
            self.jacobian = Some(m);
        } else if self.jacobian.is_none() || self.residual > 0.2 * previous {
            let tolerance = if self.residual <= FINE_MATRIX_RESIDUAL * accepted {
                self.integrator
            } else {
                &self.steering
            };
            self.jacobian =
                one_period(self.model, &self.y0, self.period, tolerance, true)?.monodromy;
        }
        Ok(())
    }

    /// The damped Newton step of the start and period:
    /// `[M - I, f(y(T)); f(y_ref)ᵀ, 0] [Δy; ΔT] = -[r; f(y_ref)·(y0 - y_ref)]`, no state moved
    /// by more than half the orbit's size and the period by no more than a quarter (a full
    /// step from a poor start can throw the orbit into a motion so large that the stall lag
    /// becomes too stiff to integrate).
    fn newton_step(
        &mut self,
        y_end: &[f64; STATES],
        r: &[f64; STATES],
        scale: f64,
        iteration: usize,
    ) -> Result<()> {
        let m = self.jacobian.unwrap_or_default();
        let mut f_end = [0.0; STATES];
        self.model.rhs(0.0, y_end, &mut f_end);
        let mut a = [[0.0; STATES + 1]; STATES + 1];
        let mut b = [0.0; STATES + 1];
        for i in 0..STATES {
            if i < self.active {
                a[i][..STATES].copy_from_slice(&m[i]);
                a[i][i] -= 1.0;
                a[i][STATES] = f_end[i];
                b[i] = -r[i];
                a[STATES][i] = self.f_ref[i];
                b[STATES] -= self.f_ref[i] * (self.y0[i] - self.y_start[i]);
            } else {
                // A state that does not move keeps its value.
                a[i][i] = 1.0;
            }
        }
        let step = least_norm_step(&a, &b).ok_or_else(|| Error::NotConverged {
            what: "periodic orbit by shooting (singular Newton matrix)".into(),
            iterations: iteration as u64,
            residual: self.residual,
        })?;
        let largest = step[..self.active]
            .iter()
            .fold(0.0, |a: f64, v| a.max(v.abs()));
        let damping = (MAX_STATE_STEP * scale / largest.max(f64::MIN_POSITIVE))
            .min(MAX_PERIOD_STEP * self.period / step[STATES].abs().max(f64::MIN_POSITIVE))
            .min(1.0);
        for (yi, s) in self.y0.iter_mut().zip(&step) {
            *yi += damping * s;
        }
        self.period += damping * step[STATES];
        Ok(())
    }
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
