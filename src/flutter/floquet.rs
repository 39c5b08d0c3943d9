//! Which limit cycles are real: the periodic orbit of the time-domain equations near each
//! harmonic-balance cycle, found by shooting, and its Floquet multipliers.
//!
//! The harmonic balance keeps one harmonic and says nothing of stability. Here the cycle is
//! refined into a periodic orbit of [`TimeDomainModel`] (the frozen-r model the harmonic
//! balance solves, with its cycle-mean filters): Newton on the initial state `y0` and the
//! period `T` of `φ(T, y0) = y0`, with the phase fixed by the Poincaré section through the
//! harmonic-balance state orthogonal to the flow there (Seydel, *Practical Bifurcation and
//! Stability Analysis*, 3rd ed., section 7.3). The Jacobian of the flow, the monodromy matrix
//! `M = ∂φ(T, y0)/∂y0`, is the solution of the variational equations `Φ' = J(y(τ)) Φ`,
//! `Φ(0) = I`, integrated beside the orbit by the same Dormand-Prince method; `J` is exact
//! ([`TimeDomainModel::jacobian`]: in closed form, checked against vector dual numbers). The time-domain state's stall
//! parts are written so that the flow is continuously differentiable across the static
//! curve's break points (see [`crate::flutter::time_domain`]), so no jump terms are needed.
//!
//! The eigenvalues of `M` are the Floquet multipliers. One is 1 (the flow's direction along
//! the orbit, the trivial multiplier); the cycle is stable when all the others lie inside the
//! unit circle. Where stability changes along a branch, the multiplier that left the circle
//! says how (Seydel 7.4): through +1 (a fold), through -1 (period doubling), or as a complex
//! pair (a torus, Neimark-Sacker).

use super::branches::{CycleKind, LimitCyclePoint, RootAnglePoint};
use super::harmonic_balance::{FlutterModel, HarmonicBalancePoint};
use super::time_domain::{RMode, TimeDomainModel, STATES};
use crate::aero::AirfoilModel;
use crate::error::{invalid, Error, Result};
use crate::numeric::dopri::{integrate, AcceptedStep, DormandPrince, OdeSystem};
use crate::structure::Wing;
use num_complex::Complex64;
use rayon::prelude::*;
use serde::Serialize;
use std::f64::consts::TAU;
use std::ops::ControlFlow;

/// States of the orbit with its variational equations: `y` and the `STATES × STATES`
/// matrix `Φ` (row-major).
const VARIATIONAL: usize = STATES * (STATES + 1);

/// States the stall-free equations move (modal coordinates, rates and lag states); the stall
/// and filter states stand still without stall and have no multiplier of their own.
const STALL_FREE_STATES: usize = 7;

/// Samples of the stall-station angle per period for the orbit's mean and amplitude.
const ANGLE_SAMPLES: usize = 256;

/// Settings of the shooting and of the multipliers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloquetSettings {
    /// Integrator of the orbit and its variational equations.
    pub integrator: DormandPrince,
    /// Largest `|φ(T, y0) - y0|` (max norm) of a converged orbit, relative to the largest
    /// state (at least 1).
    pub tolerance: f64,
    /// Newton iterations at most.
    pub max_iterations: usize,
    /// Time constant of the cycle-mean filters, torsion periods (2, as `simulate`).
    pub mean_filter_periods: f64,
}

impl Default for FloquetSettings {
    fn default() -> Self {
        Self {
            integrator: DormandPrince {
                rtol: 1e-9,
                atol: 1e-11,
                // A period takes a few hundred steps; far more means a motion gone wild.
                max_steps: 20_000,
                ..DormandPrince::default()
            },
            tolerance: 1e-7,
            max_iterations: 16,
            mean_filter_periods: 2.0,
        }
    }
}

/// How a cycle is unstable: the way its largest nontrivial multiplier left the unit circle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StabilityLoss {
    /// A real multiplier above +1: the branch turns (a fold of cycles).
    Fold,
    /// A real multiplier below -1: period doubling.
    PeriodDoubling,
    /// A complex pair outside the circle: a torus (Neimark-Sacker).
    Torus,
}

impl StabilityLoss {
    /// `fold`, `period_doubling` or `torus` (the `stability_change` column).
    pub fn name(self) -> &'static str {
        match self {
            StabilityLoss::Fold => "fold",
            StabilityLoss::PeriodDoubling => "period_doubling",
            StabilityLoss::Torus => "torus",
        }
    }

    /// The kind of a multiplier outside the unit circle.
    fn of(multiplier: Complex64) -> Self {
        if multiplier.im.abs() > 1e-6 * multiplier.norm() {
            StabilityLoss::Torus
        } else if multiplier.re > 0.0 {
            StabilityLoss::Fold
        } else {
            StabilityLoss::PeriodDoubling
        }
    }
}

/// The periodic orbit of the time-domain equations found from a harmonic-balance cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeriodicOrbit {
    /// State at the start of the period (on the Poincaré section).
    pub initial_state: [f64; STATES],
    /// Period in `τ = U t / b`.
    pub period_tau: f64,
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Mean stall-station angle over the period, degrees.
    pub mean_angle_deg: f64,
    /// First-harmonic amplitude of the stall-station angle, degrees: beside the harmonic
    /// balance's own, it measures what the one-harmonic truncation misses.
    pub amplitude_deg: f64,
    /// `|φ(T, y0) - y0|` (max norm) at the orbit.
    pub residual: f64,
    /// Newton iterations used.
    pub iterations: usize,
}

/// A cycle's periodic orbit and Floquet multipliers.
#[derive(Debug, Clone, PartialEq)]
pub struct CycleStability {
    /// The orbit.
    pub orbit: PeriodicOrbit,
    /// The nontrivial multipliers, largest modulus first (the stall and filter states' are
    /// left out of a stall-free model, where they do not move).
    pub multipliers: Vec<Complex64>,
    /// The trivial multiplier, of the flow's own direction (1 on an exact orbit).
    pub trivial_multiplier: Complex64,
    /// The largest nontrivial multiplier (by modulus).
    pub critical_multiplier: Complex64,
}

/// Distance from 1 within which a second multiplier makes a cycle neutral.
pub const NEUTRAL_TOLERANCE: f64 = 1e-5;

impl CycleStability {
    /// The largest modulus of the nontrivial multipliers (`floquet_max_abs`).
    pub fn max_abs(&self) -> f64 {
        self.critical_multiplier.norm()
    }

    /// Whether a second multiplier is 1 (within [`NEUTRAL_TOLERANCE`]): a cycle of a family of
    /// any amplitude at one speed, as where the motion stays inside one straight piece of the
    /// static curves. Neither stable nor unstable: a disturbance moves it to a neighbour.
    pub fn neutral(&self) -> bool {
        !self.unstable()
            && self
                .multipliers
                .iter()
                .any(|m| (m - 1.0).norm() < NEUTRAL_TOLERANCE)
    }

    /// Whether a nontrivial multiplier lies outside the unit circle (beyond the neutral
    /// tolerance).
    pub fn unstable(&self) -> bool {
        self.max_abs() >= 1.0 && (self.critical_multiplier - 1.0).norm() >= NEUTRAL_TOLERANCE
    }

    /// Whether every nontrivial multiplier lies inside the unit circle.
    pub fn stable(&self) -> bool {
        !self.unstable() && !self.neutral()
    }

    /// How the cycle is unstable (`None` when stable or neutral).
    pub fn instability(&self) -> Option<StabilityLoss> {
        self.unstable()
            .then(|| StabilityLoss::of(self.critical_multiplier))
    }

    /// `stable`, `unstable` or `neutral`: the `stability` column.
    pub fn label(&self) -> &'static str {
        if self.unstable() {
            "unstable"
        } else if self.neutral() {
            "neutral"
        } else {
            "stable"
        }
    }
}

/// Whether the flutter onset of a branch is supercritical (small cycles grow out of the
/// steady state and are stable) or subcritical (the small cycles are unstable: a larger
/// disturbance jumps to a large cycle below the linear flutter speed).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum OnsetCriticality {
    /// The smallest cycle is stable.
    Supercritical,
    /// The smallest cycle is unstable.
    Subcritical,
}

impl OnsetCriticality {
    /// `supercritical` or `subcritical`.
    pub fn name(self) -> &'static str {
        match self {
            OnsetCriticality::Supercritical => "supercritical",
            OnsetCriticality::Subcritical => "subcritical",
        }
    }
}

/// The orbit with its variational equations, in the state layout of [`VARIATIONAL`].
struct Variational<'a>(&'a TimeDomainModel);

impl OdeSystem<VARIATIONAL> for Variational<'_> {
    fn rhs(&self, _tau: f64, x: &[f64; VARIATIONAL], d: &mut [f64; VARIATIONAL]) {
        let y: [f64; STATES] = std::array::from_fn(|i| x[i]);
        let f = self.0.derivatives(&y);
        d[..STATES].copy_from_slice(&f);
        let jacobian = self.0.jacobian(&y);
        let phi = &x[STATES..];
        let (_, rates) = d.split_at_mut(STATES);
        for (row, out) in jacobian.iter().zip(rates.chunks_exact_mut(STATES)) {
            out.fill(0.0);
            for (k, &jk) in row.iter().enumerate() {
                if jk != 0.0 {
                    for (o, p) in out.iter_mut().zip(&phi[k * STATES..(k + 1) * STATES]) {
                        *o += jk * p;
                    }
                }
            }
        }
    }
}

/// The monodromy matrix `∂φ(T, y0)/∂y0` (rows: states at the end).
pub type Monodromy = [[f64; STATES]; STATES];

/// What one period of the orbit gives.
struct PeriodEnd {
    /// The state after the period.
    state: [f64; STATES],
    /// The Jacobian of the flow over the period, when the variational equations were
    /// integrated.
    monodromy: Option<Monodromy>,
    /// Mean of the stall-station angle, radians.
    mean_rad: f64,
    /// Its first-harmonic amplitude, radians.
    amplitude_rad: f64,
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

/// One period from `y0`, with the variational equations when `with_monodromy`.
fn one_period(
    model: &TimeDomainModel,
    y0: &[f64; STATES],
    period: f64,
    integrator: &DormandPrince,
    with_monodromy: bool,
) -> Result<PeriodEnd> {
    let mut sampler = AngleSampler::new(period);
    let (state, monodromy) = if with_monodromy {
        let mut x = [0.0; VARIATIONAL];
        x[..STATES].copy_from_slice(y0);
        for i in 0..STATES {
            x[STATES + i * STATES + i] = 1.0;
        }
        let end = integrate(&Variational(model), integrator, 0.0, x, period, |step| {
            sampler.take(model, step);
            ControlFlow::Continue(())
        })?;
        (
            std::array::from_fn(|i| end.y[i]),
            Some(std::array::from_fn(|i| {
                std::array::from_fn(|j| end.y[STATES + i * STATES + j])
            })),
        )
    } else {
        let end = integrate(model, integrator, 0.0, *y0, period, |step| {
            sampler.take(model, step);
            ControlFlow::Continue(())
        })?;
        (end.y, None)
    };
    let (mean_rad, amplitude_rad) = sampler.mean_and_amplitude();
    Ok(PeriodEnd {
        state,
        monodromy,
        mean_rad,
        amplitude_rad,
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
    if !(period_guess.is_finite() && period_guess > 0.0) {
        return Err(invalid("period_tau", period_guess, "must be positive"));
    }
    let active = active_states(model);
    let mut f_ref = [0.0; STATES];
    model.rhs(0.0, &y_start, &mut f_ref);
    let (mut y0, mut period) = (y_start, period_guess);
    let mut residual = f64::INFINITY;
    // The chord method: every iteration integrates the orbit alone; the monodromy matrix of
    // the Newton matrix is integrated at the first iterate, and again only when an iteration
    // fails to cut the residual five-fold, at the Newton matrix's tolerance (it steers the
    // iterates, it does not decide where they end); the multipliers come from one last pass
    // at the orbit found, at the integrator's own tolerance.
    let mut jacobian: Option<Monodromy> = None;
    let mut first_residual = f64::INFINITY;
    let integrator = &settings.integrator;
    let steering = DormandPrince {
        rtol: integrator.rtol.max(NEWTON_MATRIX_RTOL),
        atol: integrator.atol.max(NEWTON_MATRIX_RTOL * 1e-2),
        ..*integrator
    };
    for iteration in 1..=settings.max_iterations {
        let end = one_period(model, &y0, period, integrator, false)?;
        let y_end = end.state;
        let r: [f64; STATES] = std::array::from_fn(|i| y_end[i] - y0[i]);
        let previous = residual;
        residual = r[..active].iter().fold(0.0, |a: f64, v| a.max(v.abs()));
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
        let (mean, amplitude) = (end.mean_rad, end.amplitude_rad);
        let scale = y0[..active].iter().fold(1.0, |a: f64, v| a.max(v.abs()));
        if residual <= settings.tolerance * scale {
            // The multipliers are those of the orbit found, not of an earlier iterate.
            let m = one_period(model, &y0, period, integrator, true)?
                .monodromy
                .unwrap_or_default();
            let orbit = PeriodicOrbit {
                initial_state: y0,
                period_tau: period,
                frequency_hz: 1.0 / (period * model.seconds_per_tau()),
                mean_angle_deg: mean.to_degrees(),
                amplitude_deg: amplitude.to_degrees(),
                residual,
                iterations: iteration,
            };
            return Ok((orbit, m));
        }
        if jacobian.is_none() || residual > 0.2 * previous {
            jacobian = one_period(model, &y0, period, &steering, true)?.monodromy;
        }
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
    Err(Error::NotConverged {
        what: format!(
            "periodic orbit by shooting (period {period:.4} in τ, {} m/s)",
            model.speed_mps
        ),
        iterations: settings.max_iterations as u64,
        residual,
    })
}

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

/// The states that move: all of them with stall, the stall-free ones without.
fn active_states(model: &TimeDomainModel) -> usize {
    if model.equations.stall {
        STATES
    } else {
        STALL_FREE_STATES
    }
}

/// The Floquet multipliers of a monodromy matrix (its active block), largest modulus first.
pub fn multipliers(monodromy: &Monodromy, active: usize) -> Result<Vec<Complex64>> {
    let m = faer::Mat::<f64>::from_fn(active, active, |i, j| monodromy[i][j]);
    let mut ev: Vec<Complex64> = m
        .eigenvalues()
        .map_err(|e| Error::NotConverged {
            what: format!("eigenvalues of the monodromy matrix ({e:?})"),
            iterations: 0,
            residual: f64::NAN,
        })?
        .into_iter()
        .map(|c| Complex64::new(c.re, c.im))
        .collect();
    ev.sort_by(|a, b| b.norm().total_cmp(&a.norm()));
    Ok(ev)
}

/// The periodic orbit near the harmonic-balance cycle `point` of `equations` (at the point's
/// speed) and its Floquet multipliers.
///
/// Errors: the point is a static divergence (no cycle), the shooting does not converge, or
/// the eigenvalues fail.
pub fn cycle_stability(
    equations: &FlutterModel,
    point: &HarmonicBalancePoint,
    settings: &FloquetSettings,
) -> Result<CycleStability> {
    let k = point.x[5];
    if !(k.is_finite() && k > 0.0)
        || point.frequency_hz.abs() < super::branches::DIVERGENCE_FREQUENCY_HZ
    {
        return Err(invalid(
            "frequency_hz",
            point.frequency_hz,
            "a static divergence is not a cycle: it has no Floquet multipliers",
        ));
    }
    let model = TimeDomainModel::new(
        equations.clone(),
        point.speed_mps,
        RMode::Frozen,
        settings.mean_filter_periods,
    )?;
    let y_start = model.balance_state(point)?;
    let (orbit, monodromy) = periodic_orbit(&model, y_start, TAU / k, settings)?;
    let mut flow = [0.0; STATES];
    model.rhs(0.0, &orbit.initial_state, &mut flow);
    let (trivial, nontrivial) = poincare_multipliers(&monodromy, &flow, active_states(&model))?;
    let critical = nontrivial
        .first()
        .copied()
        .unwrap_or(Complex64::new(0.0, 0.0));
    Ok(CycleStability {
        orbit,
        trivial_multiplier: trivial,
        critical_multiplier: critical,
        multipliers: nontrivial,
    })
}

/// The trivial multiplier and the others (largest modulus first) of a monodromy matrix `M`
/// whose orbit has the flow direction `f` at its start, from the first `active` states.
///
/// `M f = f` on an exact orbit, so the trivial multiplier is the Rayleigh quotient
/// `fᵀ M f / fᵀ f`, and the others are the eigenvalues of the Jacobian of the Poincaré map on
/// the section orthogonal to `f`, `Bᵀ M B` for an orthonormal basis `B` of `f⊥` (the columns
/// of the Householder reflector that maps `f` to the first axis, but the first; Seydel 7.3).
/// Taking the flow direction out this way keeps the multipliers apart from the trivial one
/// when a second multiplier is near 1: the eigenvalues of a double root of `M` itself would
/// split as the square root of the integration error.
pub fn poincare_multipliers(
    monodromy: &Monodromy,
    flow: &[f64; STATES],
    active: usize,
) -> Result<(Complex64, Vec<Complex64>)> {
    let n = active;
    let norm = flow[..n].iter().map(|v| v * v).sum::<f64>().sqrt();
    if !(norm.is_finite() && norm > 0.0) {
        return Err(invalid(
            "flow",
            norm,
            "the orbit's start is an equilibrium: no flow direction to take out",
        ));
    }
    let u: Vec<f64> = flow[..n].iter().map(|v| v / norm).collect();
    let mf: Vec<f64> = (0..n)
        .map(|i| (0..n).map(|j| monodromy[i][j] * u[j]).sum())
        .collect();
    let trivial = Complex64::new(u.iter().zip(&mf).map(|(a, b)| a * b).sum(), 0.0);
    // H = I - 2 v vᵀ / vᵀv with v = u + sign(u0) e1 maps u to -sign(u0) e1.
    let mut v = u.clone();
    v[0] += if u[0] >= 0.0 { 1.0 } else { -1.0 };
    let vv: f64 = v.iter().map(|x| x * x).sum();
    let h = |i: usize, j: usize| f64::from(u8::from(i == j)) - 2.0 * v[i] * v[j] / vv;
    let basis = faer::Mat::<f64>::from_fn(n, n - 1, |i, j| h(i, j + 1));
    let m = faer::Mat::<f64>::from_fn(n, n, |i, j| monodromy[i][j]);
    let reduced = basis.transpose() * &m * &basis;
    let mut ev: Vec<Complex64> = reduced
        .eigenvalues()
        .map_err(|e| Error::NotConverged {
            what: format!("eigenvalues of the Poincaré map's Jacobian ({e:?})"),
            iterations: 0,
            residual: f64::NAN,
        })?
        .into_iter()
        .map(|c| Complex64::new(c.re, c.im))
        .collect();
    ev.sort_by(|a, b| b.norm().total_cmp(&a.norm()));
    Ok((trivial, ev))
}

/// The stability of every point of a branch (or of a boundary), with where it changes.
#[derive(Debug, Default)]
pub struct BranchStability {
    /// Per point: the cycle's orbit and multipliers, `None` where they were not found.
    pub cycles: Vec<Option<CycleStability>>,
    /// Per point: the kind of loss between the point before and this one
    /// ([`stability_changes`]).
    pub changes: Vec<Option<StabilityLoss>>,
    /// The points without a result (index, why): counted and reported, never dropped.
    pub failures: Vec<(usize, Error)>,
}

impl BranchStability {
    /// Gathers per-point results.
    pub fn of(results: Vec<Result<CycleStability>>) -> Self {
        let mut cycles = Vec::with_capacity(results.len());
        let mut failures = Vec::new();
        for (i, r) in results.into_iter().enumerate() {
            match r {
                Ok(s) => cycles.push(Some(s)),
                Err(e) => {
                    cycles.push(None);
                    failures.push((i, e));
                }
            }
        }
        let changes = stability_changes(&cycles.iter().map(Option::as_ref).collect::<Vec<_>>());
        Self {
            cycles,
            changes,
            failures,
        }
    }

    /// Point `i`'s stability, if found.
    pub fn at(&self, i: usize) -> Option<&CycleStability> {
        self.cycles.get(i).and_then(Option::as_ref)
    }

    /// The first cycle that is not neutral: a branch that starts inside one straight piece of
    /// the static curves rises vertically at the linear flutter speed through neutral cycles
    /// until the motion reaches a break point, and its onset is judged where it leaves them.
    fn first_decided(&self) -> Option<usize> {
        (0..self.cycles.len()).find(|&i| self.at(i).is_some_and(|s| !s.neutral()))
    }

    /// The onset's kind, from the branch's first cycle that is not neutral.
    pub fn onset(&self) -> Option<OnsetCriticality> {
        onset_criticality(self.first_decided().and_then(|i| self.at(i)))
    }

    /// One paragraph for a person: the onset's kind, the stretches of the branch by stability
    /// (amplitudes and speeds of `points`, the branch the results are of) and the points
    /// without a result.
    pub fn describe(&self, points: &[LimitCyclePoint]) -> String {
        let mut s = String::from("stability (Floquet multipliers of the time-domain orbit):");
        if let (Some(kind), Some(i)) = (self.onset(), self.first_decided()) {
            let p = &points[i].point;
            s += &format!(
                " the onset is {} (the {:.2}-deg cycle at {:.2} m/s is {}{});",
                kind.name(),
                p.amplitude_deg,
                p.speed_mps,
                self.at(i).map_or("unknown", CycleStability::label),
                if i > 0 {
                    ", the smaller ones being neutral or without an orbit"
                } else {
                    ""
                }
            );
        }
        let mut i = 0;
        let mut stretches = Vec::new();
        while i < points.len() {
            let label = self.at(i).map_or("unknown", CycleStability::label);
            let mut j = i;
            while j + 1 < points.len()
                && self.at(j + 1).map_or("unknown", CycleStability::label) == label
            {
                j += 1;
            }
            let (a, b) = (&points[i].point, &points[j].point);
            stretches.push(format!(
                "{label} from {:.2} to {:.2} deg ({:.2}-{:.2} m/s)",
                a.amplitude_deg, b.amplitude_deg, a.speed_mps, b.speed_mps
            ));
            i = j + 1;
        }
        s += &format!(" {}", stretches.join("; "));
        if let Some((i, e)) = self.failures.first() {
            s += &format!(
                "; {} of {} cycles without an orbit (first, point {}: {e})",
                self.failures.len(),
                points.len(),
                i + 1
            );
        }
        s
    }
}

/// A cycle's stability, or why it has none.
fn stability_of_point(
    equations: &FlutterModel,
    p: &LimitCyclePoint,
    settings: &FloquetSettings,
) -> Result<CycleStability> {
    if p.family == CycleKind::Divergence {
        return Err(invalid(
            "frequency_hz",
            p.point.frequency_hz,
            "a static divergence is not a cycle: it has no Floquet multipliers",
        ));
    }
    cycle_stability(equations, &p.point, settings)
}

/// [`cycle_stability`] of every point of a branch of `equations` (in parallel).
pub fn branch_stability(
    equations: &FlutterModel,
    points: &[LimitCyclePoint],
    settings: &FloquetSettings,
) -> BranchStability {
    BranchStability::of(
        points
            .par_iter()
            .map(|p| stability_of_point(equations, p, settings))
            .collect(),
    )
}

/// [`cycle_stability`] of every point of a flutter boundary (each at its own root angle), in
/// parallel.
pub fn boundary_stability(
    wing: &Wing,
    aero: AirfoilModel,
    points: &[RootAnglePoint],
    settings: &FloquetSettings,
) -> BranchStability {
    BranchStability::of(
        points
            .par_iter()
            .map(|p| {
                let equations = FlutterModel::new(wing, aero, p.root_angle_rad)?;
                stability_of_point(&equations, &p.cycle, settings)
            })
            .collect(),
    )
}

/// Where stability changes along a branch: entry `i` is the kind of loss between point
/// `i - 1` and point `i` (read from the unstable side's critical multiplier), `None` where
/// nothing changes or either side is unknown.
pub fn stability_changes(stabilities: &[Option<&CycleStability>]) -> Vec<Option<StabilityLoss>> {
    let mut out = vec![None; stabilities.len()];
    for i in 1..stabilities.len() {
        if let (Some(a), Some(b)) = (stabilities[i - 1], stabilities[i]) {
            if a.stable() != b.stable() {
                let unstable = if a.stable() { b } else { a };
                out[i] = unstable.instability();
            }
        }
    }
    out
}

/// Whether the branch's onset is sub- or supercritical, from its first (smallest) cycle's
/// stability; `None` when that is unknown.
pub fn onset_criticality(first: Option<&CycleStability>) -> Option<OnsetCriticality> {
    first.map(|s| {
        if s.stable() {
            OnsetCriticality::Supercritical
        } else {
            OnsetCriticality::Subcritical
        }
    })
}
