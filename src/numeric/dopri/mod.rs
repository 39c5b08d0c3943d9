//! The Dormand-Prince 5(4) explicit Runge-Kutta method with error control and dense output.
//!
//! The method, its embedded error estimate, the step-size controller (PI control with
//! `β = 0.04`) and the fourth-order continuous extension follow Hairer, Nørsett & Wanner,
//! *Solving Ordinary Differential Equations I*, 2nd ed., section II.5 and II.6 (the `DOPRI5`
//! code). The common crates (`ode_solvers`, `differential-equations`) carry their state in
//! `nalgebra` vectors; this one works on `[f64; N]` so that the crate keeps one
//! linear-algebra library (faer) and the state stays on the stack.
//!
//! [`integrate`] hands every accepted step to an observer, which can sample the dense output
//! anywhere inside it and stop the integration: memory does not grow with the length of
//! the run.

use crate::error::{Error, Result};
use std::ops::ControlFlow;

mod tangent;
pub use tangent::Tangent;

/// A system of first-order ODEs `dy/dt = f(t, y)` with `N` states.
pub trait OdeSystem<const N: usize> {
    /// Writes `f(t, y)` into `dydt`.
    fn rhs(&self, t: f64, y: &[f64; N], dydt: &mut [f64; N]);
}

/// Settings of the integrator.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DormandPrince {
    /// Relative tolerance on each state.
    pub rtol: f64,
    /// Absolute tolerance on each state.
    pub atol: f64,
    /// Largest step allowed (in the time unit of the system).
    pub max_step: f64,
    /// First step to try; `None` picks one from the derivatives (Hairer's `HINIT`).
    pub initial_step: Option<f64>,
    /// Attempted steps after which the integration stops with an error.
    pub max_steps: usize,
}

impl Default for DormandPrince {
    fn default() -> Self {
        Self {
            rtol: 1e-8,
            atol: 1e-10,
            max_step: f64::INFINITY,
            initial_step: None,
            max_steps: 1_000_000,
        }
    }
}

/// Counts of one integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct IntegrationStats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Evaluations of the right-hand side.
    pub evaluations: usize,
    /// Steps cut short to end on a kink of the right-hand side ([`integrate_across_kinks`]).
    pub kinks: usize,
}

/// How an integration ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntegrationEnd<const N: usize> {
    /// Time reached (the end time, or where the observer stopped).
    pub t: f64,
    /// State at that time.
    pub y: [f64; N],
    /// Whether the observer asked to stop before the end time.
    pub stopped_early: bool,
    /// Step counts.
    pub stats: IntegrationStats,
}

/// One accepted step `[t0, t1]` with its continuous extension (order 4), borrowed from the
/// integrator: the extension is formed from the step's stages only where it is asked for, so
/// a system that is never sampled inside its steps does not pay for it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AcceptedStep<'a, const N: usize> {
    /// Start of the step.
    pub t0: f64,
    /// End of the step.
    pub t1: f64,
    /// State at `t0`.
    pub y0: &'a [f64; N],
    /// State at `t1`.
    pub y1: &'a [f64; N],
    /// The step size the stages were taken with.
    h: f64,
    /// The stages `k1, ..., k7` (`k7` is `f(t1, y1)`).
    stages: [&'a [f64; N]; 7],
}

impl<const N: usize> AcceptedStep<'_, N> {
    /// `f(t0, y0)`.
    pub fn rate_at_start(&self) -> &[f64; N] {
        self.stages[0]
    }

    /// `f(t1, y1)`.
    pub fn rate_at_end(&self) -> &[f64; N] {
        self.stages[6]
    }

    /// The dense-output state at `t` in `[t0, t1]` (Hairer's `CONTD5`).
    pub fn state_at(&self, t: f64) -> [f64; N] {
        let span = self.t1 - self.t0;
        let theta = if span > 0.0 {
            (t - self.t0) / span
        } else {
            1.0
        };
        let theta1 = 1.0 - theta;
        let h = self.h;
        let [k1, _, k3, k4, k5, k6, k7] = self.stages;
        std::array::from_fn(|i| {
            let diff = self.y1[i] - self.y0[i];
            let bspl = h * k1[i] - diff;
            let rest = diff - h * k7[i] - bspl;
            let d5 =
                h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
            self.y0[i] + theta * (diff + theta1 * (bspl + theta * (rest + theta1 * d5)))
        })
    }
}

// Butcher tableau of Dormand & Prince (1980), as in DOPRI5.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// Error coefficients: fifth- minus fourth-order weights.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Continuous extension (Shampine's fourth-order interpolant, as in DOPRI5).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// `y + h Σ a_j k_j`, the sum taken term by term over all states at once (the loop over the
/// states inside, where it vectorises), in the order of `terms` from `-0.0` as `Sum` does.
fn combine<const N: usize>(y: &[f64; N], h: f64, terms: &[(f64, &[f64; N])]) -> [f64; N] {
    let mut sum = [-0.0; N];
    for (a, k) in terms {
        for (s, ki) in sum.iter_mut().zip(k.iter()) {
            *s += a * ki;
        }
    }
    for (s, yi) in sum.iter_mut().zip(y.iter()) {
        *s = yi + h * *s;
    }
    sum
}

impl DormandPrince {
    /// Refuses tolerances and steps that are not positive.
    pub fn validate(&self) -> Result<()> {
        let positive = |name: &str, v: f64| {
            if v > 0.0 {
                Ok(())
            } else {
                Err(crate::error::invalid(name, v, "must be positive"))
            }
        };
        positive("rtol", self.rtol)?;
        positive("atol", self.atol)?;
        positive("max_step", self.max_step)?;
        if let Some(h) = self.initial_step {
            positive("initial_step", h)?;
        }
        Ok(())
    }

    fn error_norm<const N: usize>(&self, y0: &[f64; N], y1: &[f64; N], err: &[f64; N]) -> f64 {
        let sum: f64 = (0..N)
            .map(|i| {
                let sc = self.atol + self.rtol * y0[i].abs().max(y1[i].abs());
                (err[i] / sc).powi(2)
            })
            .sum();
        (sum / N as f64).sqrt()
    }

    /// Hairer's starting step: `h = 0.01 ‖y‖ / ‖f‖`, checked by one Euler step.
    fn initial_step<const N: usize>(
        &self,
        system: &impl OdeSystem<N>,
        t0: f64,
        y0: &[f64; N],
        f0: &[f64; N],
        span: f64,
    ) -> f64 {
        let norm = |v: &[f64; N]| {
            let s: f64 = (0..N)
                .map(|i| (v[i] / (self.atol + self.rtol * y0[i].abs())).powi(2))
                .sum();
            (s / N as f64).sqrt()
        };
        let (dnf, dny) = (norm(f0), norm(y0));
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
            1e-6
        } else {
            0.01 * dny / dnf
        };
        h = h.min(self.max_step).min(span);
        let y1 = combine(y0, h, &[(1.0, f0)]);
        let mut f1 = [0.0; N];
        system.rhs(t0 + h, &y1, &mut f1);
        let df: [f64; N] = std::array::from_fn(|i| f1[i] - f0[i]);
        let der2 = norm(&df) / h;
        let der12 = der2.max(dnf);
        let h1 = if der12 <= 1e-15 {
            (h * 1e-3).max(1e-6)
        } else {
            (0.01 / der12).powf(0.2)
        };
        (100.0 * h).min(h1).min(self.max_step).min(span)
    }
}

/// Integrates `system` from `(t0, y0)` to `t_end > t0`, calling `observer` after every
/// accepted step; the observer stops the run early by returning `ControlFlow::Break`.
///
/// Errors: invalid settings or times, a non-finite state, a step size that underflows, or
/// more than `settings.max_steps` attempted steps (reported as not converged, with the time
/// reached as the residual).
pub fn integrate<const N: usize>(
    system: &impl OdeSystem<N>,
    settings: &DormandPrince,
    t0: f64,
    y0: [f64; N],
    t_end: f64,
    observer: impl FnMut(&AcceptedStep<N>) -> ControlFlow<()>,
) -> Result<IntegrationEnd<N>> {
    integrate_across_kinks(system, settings, t0, y0, t_end, |_| None, observer)
}

/// Where inside a step a kink may lie and still be stepped onto, as a share of the step: one
/// nearer either end than this is left inside it (its error there is of this share squared).
const KINK_MARGIN: f64 = 1e-9;

/// [`integrate`] for a right-hand side that is continuous but kinks (its derivative jumps)
/// where the state crosses known surfaces: `first_kink(step)` gives the first time inside a
/// step that would be accepted at which its dense output crosses one, and the step is then
/// taken again, cut short to end there, so that no accepted step straddles a kink. The
/// solution is then as accurate across a kink as elsewhere, and so is the derivative of the
/// integrator's map ([`Tangent`]), whose right-hand side `J Φ` jumps there: a step straddling
/// the jump carries an error of the order of the step times the jump, which the step control
/// of the states alone does not see (on the Table 5 flutter cycles it left the monodromy
/// matrix wrong by 2e-4 where the orbit was closed to 1e-8).
pub fn integrate_across_kinks<const N: usize>(
    system: &impl OdeSystem<N>,
    settings: &DormandPrince,
    t0: f64,
    y0: [f64; N],
    t_end: f64,
    mut first_kink: impl FnMut(&AcceptedStep<N>) -> Option<f64>,
    mut observer: impl FnMut(&AcceptedStep<N>) -> ControlFlow<()>,
) -> Result<IntegrationEnd<N>> {
    check_span(settings, t0, &y0, t_end)?;
    let mut stats = IntegrationStats::default();
    let (mut t, mut y) = (t0, y0);
    let mut k1 = [0.0; N];
    system.rhs(t, &y, &mut k1);
    stats.evaluations += 1;
    let mut h = settings
        .initial_step
        .unwrap_or_else(|| settings.initial_step(system, t, &y, &k1, t_end - t0));
    stats.evaluations += 1;
    let mut control = StepControl {
        fac_old: 1e-4,
        last_rejected: false,
        after_kink: None,
    };
    // The stages k2 ... k7 of the step being tried (k1 is the last accepted step's k7).
    let mut k = [[0.0; N]; 6];
    let stopped = |t: f64, stats: &IntegrationStats, reason: String| {
        integration_stopped(t_end, t, stats, reason)
    };
    loop {
        if stats.accepted + stats.rejected >= settings.max_steps {
            let reason = format!("its budget of {} steps spent", settings.max_steps);
            return Err(stopped(t, &stats, reason));
        }
        let last = control.bound(&mut h, t, t_end, settings.max_step);
        if h.abs() <= 10.0 * f64::EPSILON * t.abs().max(1.0) {
            return Err(stopped(
                t,
                &stats,
                format!("step size underflow, h = {h:e}"),
            ));
        }
        let y_new = dopri_stages(system, t, &y, h, &k1, &mut k);
        stats.evaluations += 6;
        let err_norm = step_error(settings, &y, &y_new, h, &k1, &k);
        let [k2, k3, k4, k5, k6, k7] = &k;
        if !err_norm.is_finite() {
            if y_new.iter().all(|v| v.is_finite()) {
                // An overflowing error estimate: retry with a much smaller step.
                h *= FAC_MIN;
                control.rejected(&mut stats);
                continue;
            }
            return Err(stopped(t, &stats, "the state is not finite".into()));
        }
        let fac11 = err_norm.powf(EXPO1);
        if err_norm <= 1.0 {
            let fac =
                (fac11 / control.fac_old.powf(BETA) / SAFETY).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
            let t_new = if last { t_end } else { t + h };
            let step = AcceptedStep {
                t0: t,
                t1: t_new,
                y0: &y,
                y1: &y_new,
                h,
                stages: [&k1, k2, k3, k4, k5, k6, k7],
            };
            if control.after_kink.is_none() {
                if let Some(tk) = kink_inside(&mut first_kink, &step) {
                    // Taken again to end on the kink; the step after it is the one this
                    // step's error asks for.
                    control.after_kink = Some(h / fac);
                    h = tk - t;
                    stats.kinks += 1;
                    continue;
                }
            }
            control.fac_old = err_norm.max(1e-4);
            let flow = observer(&step);
            stats.accepted += 1;
            t = t_new;
            y = y_new;
            k1 = *k7;
            if flow.is_break() || last {
                return Ok(IntegrationEnd {
                    t,
                    y,
                    stopped_early: flow.is_break() && !last,
                    stats,
                });
            }
            h = control.next_step(h, fac);
        } else {
            h /= (fac11 / SAFETY).min(1.0 / FAC_MIN);
            control.rejected(&mut stats);
        }
    }
}

/// Safety factor of the step-size control.
const SAFETY: f64 = 0.9;
/// Exponent of the previous error in the PI control (Hairer's `beta`).
const BETA: f64 = 0.04;
/// Exponent of the current error.
const EXPO1: f64 = 0.2 - BETA * 0.75;
/// Largest decrease of the step, 1/5.
const FAC_MIN: f64 = 0.2;
/// Largest increase of the step, 10.
const FAC_MAX: f64 = 10.0;

/// The step-size control's memory between steps.
struct StepControl {
    /// The last accepted step's error norm (at least 1e-4).
    fac_old: f64,
    /// Whether the last step tried was rejected (the next may not grow).
    last_rejected: bool,
    /// The step size to go on with after a step cut short to end on a kink: the one the
    /// uncut step's error asked for.
    after_kink: Option<f64>,
}

impl StepControl {
    /// Bounds the step `h` from `t` by the largest step and the end time (stretched to end
    /// exactly there when within 1 % of it); whether it is the last. A step cut to end on a
    /// kink before the end time is not stretched to it.
    fn bound(&self, h: &mut f64, t: f64, t_end: f64, max_step: f64) -> bool {
        if self.after_kink.is_some() {
            return false;
        }
        *h = h.min(max_step);
        let last = t + 1.01 * *h >= t_end;
        if last {
            *h = t_end - t;
        }
        last
    }

    /// A rejected step counted.
    fn rejected(&mut self, stats: &mut IntegrationStats) {
        self.after_kink = None;
        stats.rejected += 1;
        self.last_rejected = true;
    }

    /// The step after an accepted one of size `h` whose error asked for `h / fac` (no larger
    /// than `h` after a rejection; after a kink, the uncut step's).
    fn next_step(&mut self, h: f64, fac: f64) -> f64 {
        let mut h_new = h / fac;
        if self.last_rejected {
            h_new = h_new.min(h);
        }
        self.last_rejected = false;
        self.after_kink.take().unwrap_or(h_new)
    }
}

/// The error norm of a step from its embedded fourth-order estimate.
fn step_error<const N: usize>(
    settings: &DormandPrince,
    y: &[f64; N],
    y_new: &[f64; N],
    h: f64,
    k1: &[f64; N],
    k: &[[f64; N]; 6],
) -> f64 {
    let [_, k3, k4, k5, k6, k7] = k;
    let err: [f64; N] = std::array::from_fn(|i| {
        h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i])
    });
    settings.error_norm(y, y_new, &err)
}

/// The first kink strictly inside a step that would be accepted (nearer neither end than
/// [`KINK_MARGIN`] of it).
fn kink_inside<const N: usize>(
    first_kink: &mut impl FnMut(&AcceptedStep<N>) -> Option<f64>,
    step: &AcceptedStep<N>,
) -> Option<f64> {
    let inside = KINK_MARGIN * (step.t1 - step.t0);
    first_kink(step).filter(|&tk| tk > step.t0 + inside && tk < step.t1 - inside)
}

/// The error of an integration to `t_end` that stopped at `t`, and why.
fn integration_stopped(t_end: f64, t: f64, stats: &IntegrationStats, reason: String) -> Error {
    Error::IntegrationStopped {
        what: format!("Dormand-Prince integration to t = {t_end}"),
        time: t,
        steps: (stats.accepted + stats.rejected) as u64,
        reason,
    }
}

/// The integration span and start checked: finite, forward in time, a finite state.
fn check_span<const N: usize>(
    settings: &DormandPrince,
    t0: f64,
    y0: &[f64; N],
    t_end: f64,
) -> Result<()> {
    settings.validate()?;
    crate::error::finite("t0", t0)?;
    crate::error::finite("t_end", t_end)?;
    if t_end <= t0 {
        return Err(crate::error::invalid(
            "t_end",
            t_end,
            "must be after the start time",
        ));
    }
    if let Some(i) = y0.iter().position(|v| !v.is_finite()) {
        return Err(crate::error::invalid(
            &format!("initial state [{i}]"),
            y0[i],
            "must be finite",
        ));
    }
    Ok(())
}

/// The stages `k2 ... k7` of one Dormand-Prince 5(4) step of size `h` from `(t, y)` (`k1` the
/// right-hand side there) into `k`; returns the fifth-order solution at `t + h`.
fn dopri_stages<const N: usize>(
    system: &impl OdeSystem<N>,
    t: f64,
    y: &[f64; N],
    h: f64,
    k1: &[f64; N],
    k: &mut [[f64; N]; 6],
) -> [f64; N] {
    let [k2, k3, k4, k5, k6, k7] = k;
    system.rhs(t + C2 * h, &combine(y, h, &[(A21, k1)]), k2);
    system.rhs(t + C3 * h, &combine(y, h, &[(A31, k1), (A32, k2)]), k3);
    system.rhs(
        t + C4 * h,
        &combine(y, h, &[(A41, k1), (A42, k2), (A43, k3)]),
        k4,
    );
    system.rhs(
        t + C5 * h,
        &combine(y, h, &[(A51, k1), (A52, k2), (A53, k3), (A54, k4)]),
        k5,
    );
    let y6 = combine(
        y,
        h,
        &[(A61, k1), (A62, k2), (A63, k3), (A64, k4), (A65, k5)],
    );
    system.rhs(t + h, &y6, k6);
    let y_new = combine(
        y,
        h,
        &[(A71, k1), (A73, k3), (A74, k4), (A75, k5), (A76, k6)],
    );
    system.rhs(t + h, &y_new, k7);
    y_new
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `x'' + 2ζω x' + ω² x = 0` as a first-order system.
    pub(super) struct Oscillator {
        pub(super) omega: f64,
        pub(super) zeta: f64,
    }

    impl OdeSystem<2> for Oscillator {
        fn rhs(&self, _t: f64, y: &[f64; 2], d: &mut [f64; 2]) {
            d[0] = y[1];
            d[1] = -2.0 * self.zeta * self.omega * y[1] - self.omega * self.omega * y[0];
        }
    }

    /// x(t) of the damped oscillator started at x = 1, x' = 0 (closed form).
    fn exact(o: &Oscillator, t: f64) -> f64 {
        let wd = o.omega * (1.0 - o.zeta * o.zeta).sqrt();
        let s = o.zeta * o.omega;
        (-s * t).exp() * ((wd * t).cos() + s / wd * (wd * t).sin())
    }

    #[test]
    fn damped_oscillator_matches_closed_form_at_steps_and_in_between() {
        let o = Oscillator {
            omega: 2.0,
            zeta: 0.05,
        };
        let settings = DormandPrince {
            rtol: 1e-10,
            atol: 1e-12,
            ..Default::default()
        };
        let mut worst: f64 = 0.0;
        let end = integrate(&o, &settings, 0.0, [1.0, 0.0], 30.0, |step| {
            for j in 0..=4 {
                let t = step.t0 + (step.t1 - step.t0) * j as f64 / 4.0;
                worst = worst.max((step.state_at(t)[0] - exact(&o, t)).abs());
            }
            ControlFlow::Continue(())
        })
        .unwrap();
        assert!((end.t - 30.0).abs() < 1e-12);
        assert!((end.y[0] - exact(&o, 30.0)).abs() < 1e-8);
        // The continuous extension is of order 4: within 1e-7 at this tolerance.
        assert!(worst < 1e-7, "dense output error {worst}");
    }

    #[test]
    fn global_error_follows_the_tolerance() {
        // Tightening rtol by 1e3 must reduce the error by at least ~1e2 (order 5 method
        // with tolerance proportionality; Hairer et al. II.4).
        let o = Oscillator {
            omega: 1.0,
            zeta: 0.0,
        };
        let run = |rtol: f64| {
            let s = DormandPrince {
                rtol,
                atol: rtol * 1e-2,
                ..Default::default()
            };
            let end =
                integrate(&o, &s, 0.0, [1.0, 0.0], 20.0, |_| ControlFlow::Continue(())).unwrap();
            ((end.y[0] - 20f64.cos()).abs(), end.stats)
        };
        let (e1, s1) = run(1e-5);
        let (e2, s2) = run(1e-8);
        assert!(e2 < e1 / 100.0, "errors {e1} {e2}");
        assert!(e2 < 1e-6);
        assert!(s2.accepted > s1.accepted);
    }

    #[test]
    fn exponential_growth_and_early_stop() {
        struct Growth;
        impl OdeSystem<1> for Growth {
            fn rhs(&self, _t: f64, y: &[f64; 1], d: &mut [f64; 1]) {
                d[0] = y[0];
            }
        }
        let end = integrate(&Growth, &DormandPrince::default(), 0.0, [1.0], 5.0, |s| {
            if s.y1[0] > 10.0 {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        })
        .unwrap();
        assert!(end.stopped_early);
        assert!((end.y[0] - end.t.exp()).abs() < 1e-6 * end.y[0]);
        assert!(end.t < 5.0 && end.y[0] > 10.0);
    }

    #[test]
    fn bad_settings_and_step_budget_are_errors() {
        let o = Oscillator {
            omega: 1.0,
            zeta: 0.0,
        };
        let bad = DormandPrince {
            rtol: 0.0,
            ..Default::default()
        };
        assert!(integrate(
            &o,
            &bad,
            0.0,
            [1.0, 0.0],
            1.0,
            |_| ControlFlow::Continue(())
        )
        .is_err());
        let short = DormandPrince {
            max_steps: 5,
            ..Default::default()
        };
        let e = integrate(&o, &short, 0.0, [1.0, 0.0], 1000.0, |_| {
            ControlFlow::Continue(())
        })
        .unwrap_err();
        // The budget's end is a stop at a time, not a residual (issue 14 item 5).
        assert!(
            matches!(e, Error::IntegrationStopped { steps: 5, .. })
                && e.to_string().contains("budget of 5 steps"),
            "{e}"
        );
    }
}
