//! Which limit cycles are real: the periodic orbit of the time-domain equations near each
//! harmonic-balance cycle, found by shooting, and its Floquet multipliers.
//!
//! The harmonic balance keeps one harmonic and says nothing of stability. Here the cycle is
//! refined into a periodic orbit of [`TimeDomainModel`] (the frozen-r model the harmonic
//! balance solves, with its cycle-mean filters): Newton on the initial state `y0` and the
//! period `T` of `φ(T, y0) = y0`, with the phase fixed by the Poincaré section through the
//! harmonic-balance state orthogonal to the flow there (Seydel, *Practical Bifurcation and
//! Stability Analysis*, 3rd ed., section 7.3). The Jacobian of the flow, the monodromy matrix
//! `M = ∂φ(T, y0)/∂y0`, is the derivative of the orbit's own Dormand-Prince integration with
//! respect to its start ([`crate::numeric::dopri::Tangent`]): the variational equations
//! `Φ' = J(y(τ)) Φ`, `Φ(0) = I`, taken through the orbit's accepted steps with `J` exact at
//! every stage ([`TimeDomainModel::jacobian`]: in closed form, checked against vector dual
//! numbers). The time-domain state's stall parts are written so that the flow is continuously
//! differentiable across the static curve's break points (see
//! [`crate::flutter::time_domain`]), so no jump terms are needed; `J` jumps there, and the
//! steps end on each crossing so that none straddles one.
//!
//! The eigenvalues of `M` are the Floquet multipliers. One is 1 (the flow's direction along
//! the orbit, the trivial multiplier); the cycle is stable when all the others lie inside the
//! unit circle. Where stability changes along a branch, the multiplier that left the circle
//! says how (Seydel 7.4): through +1 (a fold), through -1 (period doubling), or as a complex
//! pair (a torus, Neimark-Sacker).

mod branch;
mod shooting;

pub use branch::{
    boundary_stability, boundary_stability_by, branch_stability, onset_criticality,
    stability_changes, BranchStability,
};
pub use shooting::{periodic_orbit, periodic_orbit_from, Monodromy, OrbitClosure};

use super::harmonic_balance::{FlutterModel, HarmonicBalancePoint};
use super::time_domain::{TimeDomainModel, STATES};
use crate::error::{invalid, Result};
use crate::flutter::harmonic_balance::unknown;
use crate::numeric::dopri::{DormandPrince, OdeSystem};
use num_complex::Complex64;
use serde::Serialize;
use std::f64::consts::TAU;

/// Settings of the shooting and of the multipliers.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FloquetSettings {
    /// Integrator of the orbit and its variational equations.
    pub integrator: DormandPrince,
    /// Largest `|φ(T, y0) - y0|` (max norm) of a converged orbit, relative to the largest
    /// state (at least 1). An orbit accepted so is closed further while the iterations cut
    /// the residual five-fold, to the same tolerance of the orbit's own size
    /// `max |f(y0)| T / 2π` (or to ten times the integrator's relative tolerance).
    pub tolerance: f64,
    /// Newton iterations at most.
    pub max_iterations: usize,
    /// Time constant of the cycle-mean filters, torsion periods (2, as `simulate`).
    pub mean_filter_periods: f64,
}

impl FloquetSettings {
    /// Refuses an integrator whose settings are not positive, a tolerance that is not positive,
    /// no Newton iterations, and a filter time constant that is negative.
    pub fn validate(&self) -> Result<()> {
        self.integrator.validate()?;
        if !(self.tolerance.is_finite() && self.tolerance > 0.0) {
            return Err(invalid("tolerance", self.tolerance, "must be positive"));
        }
        if self.max_iterations == 0 {
            return Err(invalid(
                "max_iterations",
                0.0,
                "at least one Newton iteration",
            ));
        }
        if !(self.mean_filter_periods.is_finite() && self.mean_filter_periods >= 0.0) {
            return Err(invalid(
                "mean_filter_periods",
                self.mean_filter_periods,
                "must be a non-negative number",
            ));
        }
        Ok(())
    }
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
            mean_filter_periods: crate::flutter::simulate::SimulationSettings::default()
                .mean_filter_periods,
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
    /// How the shooting closed it.
    pub closure: shooting::OrbitClosure,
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
    /// The stall-station amplitude of the harmonic-balance cycle the orbit was shot from,
    /// degrees: the orbit's verdict is this cycle's only where the two agree
    /// ([`CycleStability::is_of_the_balance_cycle`]).
    pub balance_amplitude_deg: f64,
}

/// Largest relative difference between a shooting orbit's stall-station amplitude and its
/// harmonic-balance cycle's for the orbit's verdict to be the cycle's (the one-harmonic
/// truncation puts the orbit 0.06-0.2 deg from a 1-deg balance; an orbit off by more has
/// converged to another cycle).
pub const ORBIT_MATCH_SHARE: f64 = 0.3;

/// Distance from 1 within which a second multiplier makes a cycle neutral.
pub const NEUTRAL_TOLERANCE: f64 = 1e-5;

/// [`NEUTRAL_TOLERANCE`] of a cycle of the multi-harmonic balance, whose multipliers carry
/// its truncation (4.3e-4 at most against shooting on the Table 5 branches): a neutral
/// bending cycle that shooting puts 1.2e-6 from 1 the balance puts 1.9e-4 from it.
pub const BALANCED_NEUTRAL_TOLERANCE: f64 = 1e-3;

impl CycleStability {
    /// The largest modulus of the nontrivial multipliers (`floquet_max_abs`).
    pub fn max_abs(&self) -> f64 {
        self.critical_multiplier.norm()
    }

    /// How near 1 a second multiplier makes the cycle neutral: [`NEUTRAL_TOLERANCE`] for an
    /// orbit shot, [`BALANCED_NEUTRAL_TOLERANCE`] for a cycle balanced.
    pub fn neutral_tolerance(&self) -> f64 {
        if self.orbit.closure == OrbitClosure::Balanced {
            BALANCED_NEUTRAL_TOLERANCE
        } else {
            NEUTRAL_TOLERANCE
        }
    }

    /// Whether a second multiplier is 1 (within [`CycleStability::neutral_tolerance`]): a cycle of a family of
    /// any amplitude at one speed, as where the motion stays inside one straight piece of the
    /// static curves. Neither stable nor unstable: a disturbance moves it to a neighbour.
    pub fn neutral(&self) -> bool {
        !self.unstable()
            && self
                .multipliers
                .iter()
                .any(|m| (m - 1.0).norm() < self.neutral_tolerance())
    }

    /// Whether a nontrivial multiplier lies outside the unit circle (beyond the neutral
    /// tolerance).
    pub fn unstable(&self) -> bool {
        self.max_abs() >= 1.0 && (self.critical_multiplier - 1.0).norm() >= self.neutral_tolerance()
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

    /// Whether the orbit is the harmonic-balance cycle's: its amplitude within
    /// [`ORBIT_MATCH_SHARE`] of the balance's, or the cycle neutral (one of a family of any
    /// amplitude, where the shooting may land on any member).
    pub fn is_of_the_balance_cycle(&self) -> bool {
        self.neutral()
            || (self.orbit.amplitude_deg - self.balance_amplitude_deg).abs()
                <= ORBIT_MATCH_SHARE * self.balance_amplitude_deg.abs()
    }

    /// `stable`, `unstable` or `neutral`: the `stability` column; `other orbit` where the
    /// shooting converged to an orbit that is not the balance cycle's, whose verdict then
    /// says nothing of the cycle.
    pub fn label(&self) -> &'static str {
        if !self.is_of_the_balance_cycle() {
            "other orbit"
        } else if self.unstable() {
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

/// The Floquet multipliers of a monodromy matrix (its active block), largest modulus first.
pub fn multipliers(monodromy: &Monodromy, active: usize) -> Result<Vec<Complex64>> {
    let m = faer::Mat::<f64>::from_fn(active, active, |i, j| monodromy[i][j]);
    eigenvalues_largest_first(&m, "the monodromy matrix")
}

/// The eigenvalues of `m` (faer's dense eigensolver), largest modulus first.
fn eigenvalues_largest_first(m: &faer::Mat<f64>, what: &str) -> Result<Vec<Complex64>> {
    let mut ev: Vec<Complex64> = m
        .eigenvalues()
        .map_err(|e| crate::error::failed(format!("eigenvalues of {what}"), format_args!("{e:?}")))?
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
    cycle_stability_near(equations, point, settings, None).map(|(s, _)| s)
}

/// What a cycle hands on to its neighbour on a branch: how far its orbit lay from its
/// harmonic-balance start, in state and period, and its monodromy matrix.
///
/// The one-harmonic truncation changes slowly along a branch, so a neighbour's balance moved
/// by this correction starts the shooting closer to its orbit than the balance alone, and
/// the neighbour's monodromy matrix steers the Newton iterations in place of one taken at
/// the start: the monodromy matrix is then taken once, with the pass that closes the orbit
/// (on the Table 5 branches at 1, 5, 10 and 15 deg by 0.1 deg, when the matrices came from
/// the variational equations integrated beside the orbit, 11-23 % fewer evaluations of them
/// than each cycle shot alone, 0.8-0.9 times the Newton iterations). A neutral cycle
/// hands on nothing: its orbit is one member of a family of any amplitude, where the
/// shooting lands anywhere along it, and its matrix is singular along that family, so
/// neither says anything of its neighbour's.
#[derive(Debug, Clone)]
pub(crate) struct ShootingHint {
    /// Orbit's initial state minus the balance state it was shot from.
    state_correction: [f64; STATES],
    /// Orbit's period over the balance's, `T k / 2π`.
    period_ratio: f64,
    /// `|orbit amplitude / balance amplitude - 1|`: how far the orbit lay from its balance.
    truncation: f64,
    /// The orbit's monodromy matrix: the neighbour's first Newton matrix.
    monodromy: Monodromy,
}

/// How much farther from its balance than its neighbour's a cycle's orbit may lie when it
/// was shot from the neighbour's hint (relative amplitude). The truncation changes slowly
/// along a branch; a hinted orbit beyond this has slid to another orbit than the balance's
/// own (on the HARM7d1 branch at 1 deg, from the 13.5-deg cycle's orbit to one of 11.5 deg
/// for the 14-deg cycle, and further at each step after), and the cycle is shot again
/// from its balance alone.
const HINT_TRUNCATION_SLACK: f64 = 0.01;

/// `|orbit amplitude / balance amplitude - 1|`.
fn truncation(orbit: &PeriodicOrbit, point: &HarmonicBalancePoint) -> f64 {
    (orbit.amplitude_deg / point.amplitude_deg - 1.0).abs()
}

/// [`cycle_stability`] started from a neighbour's [`ShootingHint`] when there is one, with the
/// hint this cycle hands on (`None` from a neutral cycle).
pub(crate) fn cycle_stability_near(
    equations: &FlutterModel,
    point: &HarmonicBalancePoint,
    settings: &FloquetSettings,
    hint: Option<&ShootingHint>,
) -> Result<(CycleStability, Option<ShootingHint>)> {
    settings.validate()?;
    let k = point.x[unknown::REDUCED_FREQUENCY];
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
        // The model the balance solved: the fit's r mode. With r at the instantaneous
        // deviation the right-hand side jumps where the angle crosses a further break (its
        // `ΔC dr3/dτ` term), and the variational equations carry no jump terms there: the
        // multipliers are then those of the flow between the crossings.
        equations.aero.r_mode,
        settings.mean_filter_periods,
    )?;
    let balance = model.balance_state(point)?;
    let (y_start, period_guess) = match hint {
        Some(h) => (
            std::array::from_fn(|i| balance[i] + h.state_correction[i]),
            TAU / k * h.period_ratio,
        ),
        None => (balance, TAU / k),
    };
    let matrix = hint.map(|h| &h.monodromy);
    let (orbit, monodromy) = periodic_orbit_from(&model, y_start, period_guess, matrix, settings)?;
    let handed_on = ShootingHint {
        state_correction: std::array::from_fn(|i| orbit.initial_state[i] - balance[i]),
        period_ratio: orbit.period_tau * k / TAU,
        truncation: truncation(&orbit, point),
        monodromy,
    };
    if let Some(h) = hint {
        if handed_on.truncation > h.truncation + HINT_TRUNCATION_SLACK {
            return Err(invalid(
                "orbit_amplitude_deg",
                orbit.amplitude_deg,
                "the orbit shot from the neighbour's has slid away from the balance's",
            ));
        }
    }
    let mut flow = [0.0; STATES];
    model.rhs(0.0, &orbit.initial_state, &mut flow);
    let (trivial, nontrivial) =
        poincare_multipliers(&handed_on.monodromy, &flow, model.moving_states())?;
    let critical = nontrivial
        .first()
        .copied()
        .unwrap_or(Complex64::new(0.0, 0.0));
    let stability = CycleStability {
        balance_amplitude_deg: point.amplitude_deg,
        orbit,
        trivial_multiplier: trivial,
        critical_multiplier: critical,
        multipliers: nontrivial,
    };
    let handed_on = (!stability.neutral()).then_some(handed_on);
    Ok((stability, handed_on))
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
    let ev = eigenvalues_largest_first(&reduced, "the Poincaré map's Jacobian")?;
    Ok((trivial, ev))
}
