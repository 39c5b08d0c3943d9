//! The dynamic fit: the static curve and r-parabolas of one coefficient to the harmonics of
//! several oscillation cases, by bounded weighted least squares (Appendix B).
//!
//! Parameters (order of [`PARAMETER_NAMES`]): `a0` (per rad), `alpha1` (rad inside, degrees in
//! reports), `b1` (per rad), `r10, r12, r20, r22, r30, r32`, then the further hinges of the
//! static curve `alpha2, b2, alpha3, b3, alpha4, b4` (angles as `alpha1`; a hinge of slope 0
//! is not in use and stays fixed), and `cz0`, the curve's value at zero angle (camber). The
//! residuals are
//! `w_j (model_j - data_j)` for the five harmonics `j` of every case, plus, for regularised
//! parameters, `sqrt(λ) (p - p_prior) / scale`. The Jacobian is exact: the model is
//! evaluated with a dual number seeded in each free parameter (forward mode, one pass per
//! column).

use super::cases::FitCase;
use super::lm::LevenbergMarquardt;
use crate::aero::{ForceModel, LinearCoefficients, R3Form, RMode, RParabolas, Scalar, StaticCurve};
use crate::error::{invalid, Result};
use crate::signal::HarmonicSet;
use argmin::core::{Executor, Jacobian, Operator, State};
use faer::Mat;
use num_dual::DualSVec64;
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;

pub use super::outcome::{CaseResidual, DynamicFit, FitVerdict, FittedParameter, ParameterStatus};
pub use super::settings::{
    hinge_angle_index, hinge_slope_index, parameter_index, DynamicFitSettings, FitParameter,
    GaussianPrior, HingeCount, PolarCurve, RSource, DEFAULT_FREE, DEFAULT_POLAR_WEIGHT, PARAMETERS,
    PARAMETER_NAMES, PRIOR_SCALE_FLOOR, ZERO_ANGLE_INDEX,
};

/// The parameters of one coefficient as a vector in the order of [`PARAMETER_NAMES`].
pub fn parameter_vector(
    curve: &StaticCurve,
    r: &RParabolas,
    linear: &LinearCoefficients,
) -> [f64; PARAMETERS] {
    use FitParameter as P;
    let mut v = [0.0; PARAMETERS];
    for (p, value) in [
        (P::A0, curve.slope_per_rad),
        (P::Alpha1, curve.stall_angle_rad),
        (P::B1, curve.post_stall_slope_per_rad),
        (P::R10, r.r10),
        (P::R12, r.r12),
        (P::R20, r.r20),
        (P::R22, r.r22),
        (P::R30, r.r30),
        (P::R32, r.r32),
        (P::S1, linear.s1),
        (P::S2, linear.s2),
        (P::S3, linear.s3),
        (P::Lambda1, linear.lambda1),
        (P::Lambda2, linear.lambda2),
    ] {
        v[p.index()] = value;
    }
    for (j, h) in curve.further_hinges.iter().enumerate() {
        v[hinge_angle_index(j + 1)] = h.angle_rad;
        v[hinge_slope_index(j + 1)] = h.slope_per_rad;
    }
    v[ZERO_ANGLE_INDEX] = curve.zero_angle_coefficient;
    v
}

/// The r-parabolas of a parameter vector (entries `r10 ... r32`), with `r3_form`.
pub fn parabolas_of_vector<T: Scalar>(p: &[T; PARAMETERS], r3_form: R3Form) -> RParabolas<T> {
    use FitParameter as P;
    RParabolas {
        r3_form,
        r10: p[P::R10.index()],
        r12: p[P::R12.index()],
        r20: p[P::R20.index()],
        r22: p[P::R22.index()],
        r30: p[P::R30.index()],
        r32: p[P::R32.index()],
    }
}

/// The linear coefficients of a parameter vector (entries `s1 ... lambda2`).
pub fn linear_of_vector<T: Scalar>(p: &[T; PARAMETERS]) -> LinearCoefficients<T> {
    use FitParameter as P;
    LinearCoefficients {
        s1: p[P::S1.index()],
        s2: p[P::S2.index()],
        s3: p[P::S3.index()],
        lambda1: p[P::Lambda1.index()],
        lambda2: p[P::Lambda2.index()],
    }
}

/// The static curve of a parameter vector with the negative side `negative_stall` (`None`:
/// the mirror of the positive side; see [`DynamicFitSettings::negative_stall`]).
pub fn curve_with_negative_stall<T: Scalar>(
    p: &[T; PARAMETERS],
    negative_stall: Option<&[crate::aero::Hinge; crate::aero::MAX_HINGES]>,
) -> StaticCurve<T> {
    let mut curve = curve_of_vector(p);
    curve.negative_stall = negative_stall.map(|side| {
        side.map(|h| crate::aero::Hinge {
            angle_rad: T::from(h.angle_rad),
            slope_per_rad: T::from(h.slope_per_rad),
        })
    });
    curve
}

/// The static curve of a parameter vector (its negative side the mirror of the positive).
pub fn curve_of_vector<T: Scalar>(p: &[T; PARAMETERS]) -> StaticCurve<T> {
    StaticCurve {
        slope_per_rad: p[FitParameter::A0.index()],
        stall_angle_rad: p[FitParameter::Alpha1.index()],
        post_stall_slope_per_rad: p[FitParameter::B1.index()],
        further_hinges: std::array::from_fn(|j| crate::aero::Hinge {
            angle_rad: p[hinge_angle_index(j + 1)],
            slope_per_rad: p[hinge_slope_index(j + 1)],
        }),
        zero_angle_coefficient: p[ZERO_ANGLE_INDEX],
        negative_stall: None,
    }
}

/// The least-squares problem: cases, the prior's parameters and the parameter layout.
pub struct DynamicFitProblem<'a> {
    cases: &'a [FitCase],
    r3_form: R3Form,
    prior: [f64; PARAMETERS],
    settings: &'a DynamicFitSettings,
}

impl<'a> DynamicFitProblem<'a> {
    /// A problem for `cases` (all of one coefficient) around the prior parameters.
    pub fn new(
        cases: &'a [FitCase],
        r3_form: R3Form,
        prior: [f64; PARAMETERS],
        settings: &'a DynamicFitSettings,
    ) -> Self {
        Self {
            cases,
            r3_form,
            prior,
            settings,
        }
    }

    /// Number of data residuals (5 per case).
    pub fn data_rows(&self) -> usize {
        5 * self.cases.len()
    }

    fn full<T: Scalar>(&self, free_values: &[T]) -> [T; PARAMETERS] {
        let mut p: [T; PARAMETERS] = self.prior.map(T::from);
        for (k, i) in self.settings.free.iter().map(|p| p.index()).enumerate() {
            p[i] = free_values[k];
        }
        p
    }

    /// The force model and r-parabolas of the full parameter vector `p`.
    fn model_of<T: Scalar>(&self, p: &[T; PARAMETERS]) -> (ForceModel<T>, RParabolas<T>) {
        let model = ForceModel {
            linear: linear_of_vector(p),
            static_curve: curve_with_negative_stall(p, self.settings.negative_stall.as_ref()),
        };
        let r = parabolas_of_vector(p, self.r3_form);
        (model, r)
    }

    /// The model's harmonics of one case.
    fn case_harmonics<T: Scalar>(
        &self,
        c: &FitCase,
        model: &ForceModel<T>,
        r: &RParabolas<T>,
    ) -> HarmonicSet<T> {
        let (a0, av, k) = (
            T::from(c.motion.alpha0_rad),
            T::from(c.motion.alphav_rad),
            T::from(c.motion.reduced_frequency),
        );
        // r at the instantaneous deviation: the force's own parabolas, or another
        // coefficient's at that coefficient's deviation.
        if self.settings.r_mode == RMode::Instantaneous {
            let motion = crate::aero::HarmonicMotion::pure_pitch(a0, av);
            let total = match &self.settings.r_from {
                Some(source) => {
                    let (parabolas, curve) =
                        (source.parabolas.to_scalar(), source.curve.to_scalar());
                    model.total_varying_r(&motion, k, &parabolas, Some(&curve))
                }
                None => model.total_varying_r(&motion, k, r, None),
            };
            return total.unwrap_or_else(|| HarmonicSet::from_array([T::from(f64::NAN); 5]));
        }
        match &self.settings.r_from {
            None => {
                model
                    .pitch_response_in_mode(r, self.settings.r_mode, a0, av, k)
                    .total
            }
            Some(source) => {
                let other = source
                    .curve
                    .deviation_harmonics(c.motion.alpha0_rad, c.motion.alphav_rad);
                let rv = source.parabolas.evaluate(other.mean);
                let r = crate::aero::RValues {
                    r1: T::from(rv.r1),
                    r2: T::from(rv.r2),
                    r3: T::from(rv.r3),
                };
                let motion = crate::aero::HarmonicMotion::pure_pitch(a0, av);
                let deviation = model.static_curve.deviation_harmonics(a0, av);
                model.respond(&motion, k, deviation, r).total
            }
        }
    }

    /// The model's harmonics for every case at the full parameter vector `p`.
    pub fn model_harmonics<T: Scalar>(&self, p: &[T; PARAMETERS]) -> Vec<HarmonicSet<T>> {
        let (model, r) = self.model_of(p);
        self.cases
            .iter()
            .map(|c| self.case_harmonics(c, &model, &r))
            .collect()
    }

    /// The least-squares objective (the sum of squared residuals, prior and regularisation
    /// rows included) at the full parameter vector `p`.
    pub fn objective(&self, p: &[f64; PARAMETERS]) -> f64 {
        let free: Vec<f64> = self.settings.free.iter().map(|q| p[q.index()]).collect();
        self.residuals_of(&free).iter().map(|r| r * r).sum()
    }

    /// rms of the weighted harmonic residuals of `models` (one per case) against the data.
    pub fn weighted_rms(&self, models: &[HarmonicSet]) -> f64 {
        let w = self.settings.harmonic_weights;
        let mut s = 0.0;
        for (c, m) in self.cases.iter().zip(models) {
            for (j, (a, b)) in m.to_array().iter().zip(c.harmonics.to_array()).enumerate() {
                s += ((a - b) * w[j]).powi(2);
            }
        }
        (s / self.data_rows() as f64).sqrt()
    }

    fn residuals_of<T: Scalar + Send + Sync>(&self, free_values: &[T]) -> Vec<T> {
        let p = self.full(free_values);
        let w = self.settings.harmonic_weights;
        let mut out = Vec::with_capacity(self.data_rows() + self.settings.regularization.len());
        let (model, r) = self.model_of(&p);
        let rows = |c: &FitCase| {
            let model = self.case_harmonics(c, &model, &r).to_array();
            let data = c.harmonics.to_array();
            std::array::from_fn::<T, 5, _>(|j| (model[j] - data[j]) * w[j])
        };
        // Hill's method costs tens of microseconds a case (the closed form a fraction of
        // one): the cases in parallel then, in their order.
        let per_case: Vec<[T; 5]> = if self.settings.r_mode == RMode::Instantaneous {
            self.cases.par_iter().map(rows).collect()
        } else {
            self.cases.iter().map(rows).collect()
        };
        out.extend(per_case.into_iter().flatten());
        for (i, lambda) in self
            .settings
            .regularization
            .iter()
            .map(|&(p, l)| (p.index(), l))
        {
            let scale = self.prior[i].abs().max(0.01);
            out.push((p[i] - self.prior[i]) * (lambda.sqrt() / scale));
        }
        if let Some(g) = &self.settings.prior {
            for i in self.settings.free.iter().map(|p| p.index()) {
                let width = g
                    .absolute_widths
                    .get(i)
                    .copied()
                    .flatten()
                    .filter(|w| w.is_finite() && *w > 0.0)
                    .unwrap_or(g.relative_width * self.prior[i].abs().max(PRIOR_SCALE_FLOOR));
                out.push((p[i] - self.prior[i]) * (g.harmonic_error / width));
            }
        }
        out
    }
}

impl Operator for DynamicFitProblem<'_> {
    type Param = Vec<f64>;
    type Output = Vec<f64>;
    fn apply(&self, p: &Vec<f64>) -> std::result::Result<Vec<f64>, argmin::core::Error> {
        Ok(self.residuals_of(p))
    }
}

impl Jacobian for DynamicFitProblem<'_> {
    type Param = Vec<f64>;
    type Jacobian = Mat<f64>;
    /// The exact Jacobian in one pass: a vector dual number carries the derivatives with
    /// respect to every free parameter at once (the values and the transcendental functions
    /// of the model are evaluated once, not once per column).
    ///
    /// The dual numbers are as wide as the free parameters need (rounded up to an even
    /// width), not [`PARAMETERS`]: every arithmetic operation costs in proportion to the width.
    fn jacobian(&self, p: &Vec<f64>) -> std::result::Result<Mat<f64>, argmin::core::Error> {
        Ok(match p.len() {
            0..=8 => self.jacobian_of_width::<8>(p),
            9..=10 => self.jacobian_of_width::<10>(p),
            11..=12 => self.jacobian_of_width::<12>(p),
            13..=14 => self.jacobian_of_width::<14>(p),
            15..=16 => self.jacobian_of_width::<16>(p),
            _ => self.jacobian_of_width::<PARAMETERS>(p),
        })
    }
}

impl DynamicFitProblem<'_> {
    /// The Jacobian with dual numbers of `W ≥ p.len()` derivative components.
    fn jacobian_of_width<const W: usize>(&self, p: &[f64]) -> Mat<f64> {
        let x: Vec<DualSVec64<W>> = p
            .iter()
            .enumerate()
            .map(|(i, &v)| DualSVec64::from_re(v).derivative(i))
            .collect();
        let r = self.residuals_of(&x);
        Mat::from_fn(r.len(), p.len(), |i, k| {
            r[i].eps.0.as_ref().map_or(0.0, |e| e[k])
        })
    }
}

/// One start's result: cost, parameters, stopping reason, iterations.
type StartOutcome = (f64, Vec<f64>, super::lm::LmStop, u64);

/// Fits one coefficient's parameters to its cases, starting from `prior`.
///
/// With a [`GaussianPrior`] whose harmonic error is not given (`harmonic_error` 0), the error
/// is the data's own: the rms residual of a first fit without the prior (an empirical-Bayes
/// estimate: noise and model error together), so the prior weighs the same against data of
/// any quality. That fit is a local search: where the fit with the prior then matches the data
/// better than it did, it had stopped short of the data's best, and it is continued from the
/// fit with the prior, whose fit is redone with the lower error (on the 72 Glasgow runs with r
/// at the instantaneous deviation the moment's fit without the prior had stopped at rms
/// 0.038, the fit with the prior reached 0.020, continued 0.016).
pub fn fit_dynamic(
    cases: &[FitCase],
    r3_form: R3Form,
    prior: [f64; PARAMETERS],
    settings: &DynamicFitSettings,
) -> Result<DynamicFit> {
    fit_dynamic_from(cases, r3_form, prior, prior, settings)
}

/// [`fit_dynamic`] with its first start at `start` (the perturbed starts around it) instead of
/// the prior, which still fills the fixed parameters and centres the Gaussian prior.
pub fn fit_dynamic_from(
    cases: &[FitCase],
    r3_form: R3Form,
    prior: [f64; PARAMETERS],
    start: [f64; PARAMETERS],
    settings: &DynamicFitSettings,
) -> Result<DynamicFit> {
    if let Some(g) = settings.prior {
        if g.harmonic_error <= 0.0 {
            let (error, first) = data_harmonic_error(cases, r3_form, prior, start, settings)?;
            let with_error = |error: f64, starts: usize| {
                let mut s = settings.clone();
                s.starts = starts;
                if let Some(gp) = s.prior.as_mut() {
                    gp.harmonic_error = error;
                }
                s
            };
            // The second fit starts where the first ended.
            let fit = fit_dynamic_once(
                cases,
                r3_form,
                prior,
                first.unwrap_or(start),
                &with_error(error, settings.starts),
            )?;
            // The fit without the prior is a local search: where the fit with it matches the
            // data better, the first stopped in a minimum that is not the data's best, and its
            // rms overstates the data's error (and so the prior's strength). It is then
            // continued from the fit with the prior (its cost only falls from there, so its rms
            // ends below the first's), and that fit redone with the lower error, each from one
            // start (the search's start counts are kept).
            if first.is_some() && fit.rms_after < error * (1.0 - 1e-9) {
                let plain = DynamicFitSettings {
                    prior: None,
                    starts: 1,
                    ..settings.clone()
                };
                let again = fit_dynamic_once(cases, r3_form, prior, fit.vector, &plain)?;
                let mut refit = fit_dynamic_once(
                    cases,
                    r3_form,
                    prior,
                    fit.vector,
                    &with_error(again.rms_after.max(1e-6), 1),
                )?;
                refit.starts = fit.starts;
                refit.failed_starts = fit.failed_starts;
                return Ok(refit);
            }
            return Ok(fit);
        }
    }
    fit_dynamic_once(cases, r3_form, prior, start, settings)
}

/// The data's own error of one harmonic, for a Gaussian prior that takes it from the data:
/// the rms residual of a fit without the prior (returned with its optimum), or, where the
/// harmonics are too few for that fit (fewer than the free parameters), the rms misfit of the
/// prior itself (an upper bound: the data cannot measure their own noise then).
pub fn data_harmonic_error(
    cases: &[FitCase],
    r3_form: R3Form,
    prior: [f64; PARAMETERS],
    start: [f64; PARAMETERS],
    settings: &DynamicFitSettings,
) -> Result<(f64, Option<[f64; PARAMETERS]>)> {
    let plain = DynamicFitSettings {
        prior: None,
        ..settings.clone()
    };
    if 5 * cases.len() + plain.regularization.len() >= plain.free.len() {
        let first = fit_dynamic_once(cases, r3_form, prior, start, &plain)?;
        return Ok((first.rms_after.max(1e-6), Some(first.vector)));
    }
    let problem = DynamicFitProblem::new(cases, r3_form, prior, &plain);
    let misfit = problem.weighted_rms(&problem.model_harmonics(&prior));
    Ok((misfit.max(1e-6), None))
}

/// One fit of `cases` from `start`: the input checked, the multi-start search, then the
/// statistics at the optimum. With r at the instantaneous deviation the frozen model runs the
/// search and the instantaneous fit continues from its optimum.
fn fit_dynamic_once(
    cases: &[FitCase],
    r3_form: R3Form,
    prior: [f64; PARAMETERS],
    start: [f64; PARAMETERS],
    settings: &DynamicFitSettings,
) -> Result<DynamicFit> {
    settings.validate()?;
    let coefficient = one_coefficient(cases)?;
    // The varying-r model costs a few hundred times the frozen one per evaluation (Hill's
    // method in dual numbers): its starts are the frozen model's. The start count reported is
    // the frozen search's.
    if settings.r_mode == RMode::Instantaneous && settings.starts > 1 {
        return fit_instantaneous_from_frozen_minima(cases, r3_form, prior, start, settings);
    }
    check_enough_data(cases, settings)?;
    let problem = DynamicFitProblem::new(cases, r3_form, prior, settings);
    let search = search_starts(cases, r3_form, prior, start, settings)?;
    let p = &search.parameters;
    let full = problem.full(p);
    let statistics = FitStatistics::at(&problem, p, settings)?;
    let parameters = fitted_parameters(settings, &full, &statistics.covariance);
    let before_model = problem.model_harmonics(&prior);
    let after_model = problem.model_harmonics(&full);
    let residuals = cases
        .iter()
        .zip(before_model.iter().zip(&after_model))
        .map(|(c, (b, a))| CaseResidual {
            label: c.label.clone(),
            before: *b - c.harmonics,
            after: *a - c.harmonics,
        })
        .collect();
    Ok(DynamicFit {
        coefficient,
        parameters,
        correlation: statistics.correlation,
        free: settings.free.clone(),
        condition_number: statistics.condition_number,
        data_rows: statistics.data_rows,
        rms_before: problem.weighted_rms(&before_model),
        rms_after: problem.weighted_rms(&after_model),
        residuals,
        stopping_reason: search.stop,
        iterations: search.iterations,
        starts: (search.finite_costs, search.agreeing),
        failed_starts: settings.starts.saturating_sub(search.finite_costs),
        prior_harmonic_error: settings
            .prior
            .map(|g| g.harmonic_error)
            .filter(|&e| e > 0.0),
        vector: full,
    })
}

/// Distinct minima of the frozen search the instantaneous fit is continued from.
pub const INSTANTANEOUS_CONTINUATIONS: usize = 3;

/// The instantaneous-r fit: the frozen model's multi-start search, then the instantaneous
/// fit continued from each of its best [`INSTANTANEOUS_CONTINUATIONS`] distinct minima (costs
/// more than 1e-6 apart, relatively), the lowest objective kept (the best frozen minimum's on
/// a tie). Continued from the best frozen minimum alone, which instantaneous minimum the fit
/// ends in can turn on rounding where two frozen minima lie close in cost.
fn fit_instantaneous_from_frozen_minima(
    cases: &[FitCase],
    r3_form: R3Form,
    prior: [f64; PARAMETERS],
    start: [f64; PARAMETERS],
    settings: &DynamicFitSettings,
) -> Result<DynamicFit> {
    check_enough_data(cases, settings)?;
    let frozen_settings = DynamicFitSettings {
        r_mode: RMode::Frozen,
        ..settings.clone()
    };
    let search = search_starts(cases, r3_form, prior, start, &frozen_settings)?;
    let frozen = DynamicFitProblem::new(cases, r3_form, prior, &frozen_settings);
    let warm = DynamicFitSettings {
        starts: 1,
        ..settings.clone()
    };
    let problem = DynamicFitProblem::new(cases, r3_form, prior, &warm);
    let mut best: Option<(f64, DynamicFit)> = None;
    let mut last_error = None;
    for minimum in &search.minima {
        match fit_dynamic_once(cases, r3_form, prior, frozen.full(minimum), &warm) {
            Ok(fit) => {
                let cost = problem.objective(&fit.vector);
                if best.as_ref().is_none_or(|(b, _)| cost < *b) {
                    best = Some((cost, fit));
                }
            }
            Err(e) => last_error = Some(e),
        }
    }
    let Some((_, mut fit)) = best else {
        return Err(last_error.unwrap_or_else(|| {
            crate::error::failed("instantaneous fit", "the frozen search found no minimum")
        }));
    };
    fit.starts = (search.finite_costs, search.agreeing);
    fit.failed_starts = settings.starts.saturating_sub(search.finite_costs);
    Ok(fit)
}

/// The parameters of the lowest-cost runs whose costs lie more than 1e-6 apart (relatively),
/// lowest first, at most [`INSTANTANEOUS_CONTINUATIONS`]; among runs of one cost the earliest
/// start's.
fn distinct_minima(runs: &[Option<StartOutcome>]) -> Vec<Vec<f64>> {
    let mut sorted: Vec<&StartOutcome> = runs.iter().flatten().collect();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut kept: Vec<&StartOutcome> = Vec::new();
    for r in sorted {
        if kept.len() == INSTANTANEOUS_CONTINUATIONS {
            break;
        }
        if kept
            .iter()
            .all(|k| (r.0 - k.0).abs() > 1e-6 * k.0.abs().max(1e-300))
        {
            kept.push(r);
        }
    }
    kept.into_iter().map(|r| r.1.clone()).collect()
}

/// The one coefficient of a dynamic fit's cases.
fn one_coefficient(cases: &[FitCase]) -> Result<crate::signal::Coefficient> {
    let Some(coefficient) = cases.first().map(|c| c.coefficient) else {
        return Err(invalid(
            "cases",
            0.0,
            "a dynamic fit needs at least one case",
        ));
    };
    if cases.iter().any(|c| c.coefficient != coefficient) {
        return Err(invalid(
            "cases",
            0.0,
            "a dynamic fit takes the cases of one coefficient",
        ));
    }
    Ok(coefficient)
}

/// A Gaussian prior on every free parameter makes the problem well posed whatever the number
/// of cases; without it the harmonics (and regularisation rows) must outnumber the free
/// parameters.
fn check_enough_data(cases: &[FitCase], settings: &DynamicFitSettings) -> Result<()> {
    let nfree = settings.free.len();
    if settings.prior.is_none() && 5 * cases.len() + settings.regularization.len() < nfree {
        return Err(invalid(
            "free",
            nfree as f64,
            &format!(
                "{} cases give {} harmonics, fewer than the {nfree} free parameters",
                cases.len(),
                5 * cases.len()
            ),
        ));
    }
    Ok(())
}

/// The best of a multi-start search.
struct StartSearch {
    /// The free parameters at the lowest cost.
    parameters: Vec<f64>,
    /// Why its run stopped.
    stop: super::lm::LmStop,
    /// Its iterations.
    iterations: u64,
    /// Starts that reached a finite cost.
    finite_costs: usize,
    /// Of those, the ones within 1e-9 of the best cost.
    agreeing: usize,
    /// The free parameters of the best distinct minima, lowest cost first (the first is
    /// `parameters`'s cost; at most [`INSTANTANEOUS_CONTINUATIONS`]).
    minima: Vec<Vec<f64>>,
}

/// The multi-start search: the start, then seeded perturbations of it within the bounds, each
/// run by bounded Levenberg-Marquardt in parallel (rayon); the best chosen by cost and then
/// by start index, so the result does not depend on threads.
fn search_starts(
    cases: &[FitCase],
    r3_form: R3Form,
    prior: [f64; PARAMETERS],
    start: [f64; PARAMETERS],
    settings: &DynamicFitSettings,
) -> Result<StartSearch> {
    let SearchSpace {
        lower,
        upper,
        starts,
    } = starts_within_bounds(start, settings)?;
    let runs: Vec<Option<StartOutcome>> = starts
        .into_par_iter()
        .map(|start| {
            let solver = LevenbergMarquardt::new(lower.clone(), upper.clone()).ok()?;
            let problem = DynamicFitProblem::new(cases, r3_form, prior, settings);
            let result = Executor::new(problem, solver)
                .configure(|st| st.param(start).max_iters(settings.max_iters))
                .run()
                .ok()?;
            let state = result.state();
            let p = state.get_best_param().cloned()?;
            let cost = state.get_best_cost();
            cost.is_finite().then(|| {
                (
                    cost,
                    p,
                    super::lm::LmStop::of(state.get_termination_status()),
                    state.get_iter(),
                )
            })
        })
        .collect();
    let costs: Vec<f64> = runs.iter().flatten().map(|r| r.0).collect();
    let minima = distinct_minima(&runs);
    let best = runs
        .into_iter()
        .flatten()
        .fold(None, |best: Option<StartOutcome>, r| match best {
            Some(b) if b.0 <= r.0 => Some(b),
            _ => Some(r),
        });
    let (best_cost, parameters, stop, iterations) = best.ok_or_else(|| {
        crate::error::failed(
            format!("dynamic fit of {}", cases[0].coefficient),
            format_args!(
                "none of its {} starts reached a finite cost within {} iterations",
                settings.starts, settings.max_iters
            ),
        )
    })?;
    let agreeing = costs
        .iter()
        .filter(|c| (*c - best_cost).abs() <= 1e-9 * best_cost.max(1e-300) + 1e-300)
        .count();
    Ok(StartSearch {
        parameters,
        stop,
        iterations,
        finite_costs: costs.len(),
        agreeing,
        minima,
    })
}

/// The free parameters' bounds and the search's starts.
struct SearchSpace {
    lower: Vec<f64>,
    upper: Vec<f64>,
    starts: Vec<Vec<f64>>,
}

/// The free parameters' bounds and the search's starts: `start` itself (refused outside the
/// bounds), then seeded perturbations of it clamped to them.
fn starts_within_bounds(
    start: [f64; PARAMETERS],
    settings: &DynamicFitSettings,
) -> Result<SearchSpace> {
    let free = &settings.free;
    let lower: Vec<f64> = free.iter().map(|p| settings.lower[p.index()]).collect();
    let upper: Vec<f64> = free.iter().map(|p| settings.upper[p.index()]).collect();
    let start0: Vec<f64> = free.iter().map(|p| start[p.index()]).collect();
    if let Some(k) = (0..free.len()).find(|&k| start0[k] < lower[k] || start0[k] > upper[k]) {
        return Err(invalid(
            &format!("bounds.{}", free[k].name()),
            start0[k],
            &format!(
                "the start lies outside the bounds [{}, {}]",
                lower[k], upper[k]
            ),
        ));
    }
    let mut rng = rand::rngs::StdRng::seed_from_u64(settings.seed);
    let starts: Vec<Vec<f64>> = (0..settings.starts)
        .map(|s| {
            if s == 0 {
                return start0.clone();
            }
            start0
                .iter()
                .enumerate()
                .map(|(k, &v)| {
                    let u: f64 = rng.random_range(-1.0..1.0);
                    let w: f64 = rng.random_range(-1.0..1.0);
                    (v * (1.0 + 0.3 * u) + 0.02 * w).clamp(lower[k], upper[k])
                })
                .collect()
        })
        .collect();
    Ok(SearchSpace {
        lower,
        upper,
        starts,
    })
}

/// The statistics of a fit at its optimum, from the data's rows of the Jacobian.
struct FitStatistics {
    /// Covariance of the free parameters (in the parameter vector's units).
    covariance: Vec<Vec<f64>>,
    /// Their correlation matrix.
    correlation: Vec<Vec<f64>>,
    /// Condition number of the column-scaled Jacobian.
    condition_number: f64,
    /// Rows of data (harmonics, regularisation, a polar's absolute widths), not the prior's.
    data_rows: usize,
}

impl FitStatistics {
    /// At the free parameters `p`. Identifiability comes from the data (and any explicit
    /// regularisation), not from the Gaussian prior's rows, which come last: a parameter only
    /// the prior holds is not identified; a polar's rows (absolute widths, jointly fitted) are
    /// data and count.
    fn at(
        problem: &DynamicFitProblem,
        p: &Vec<f64>,
        settings: &DynamicFitSettings,
    ) -> Result<Self> {
        let nfree = settings.free.len();
        let rows = problem
            .jacobian(p)
            .map_err(|e| crate::error::failed("the fit's Jacobian", e))?;
        let r = problem.residuals_of(p);
        let m_data = problem.data_rows();
        let ssr_data: f64 = r[..m_data].iter().map(|x| x * x).sum();
        let dof = m_data as f64 - nfree as f64;
        let sigma2 = if dof > 0.0 { ssr_data / dof } else { f64::NAN };
        let prior_rows = if settings.prior.is_some() { nfree } else { 0 };
        let first_prior_row = rows.nrows() - prior_rows;
        let mut kept: Vec<usize> = (0..first_prior_row).collect();
        if let Some(g) = &settings.prior {
            for (k, i) in settings.free.iter().map(|p| p.index()).enumerate() {
                let absolute = g
                    .absolute_widths
                    .get(i)
                    .copied()
                    .flatten()
                    .is_some_and(|w| w.is_finite() && w > 0.0);
                if absolute {
                    kept.push(first_prior_row + k);
                }
            }
        }
        // Fewer data rows than free parameters (a prior makes that fit posed): zero rows pad
        // the Jacobian so that the undetermined directions show as zero singular values.
        let m = kept.len().max(nfree);
        let j = Mat::<f64>::from_fn(m, nfree, |i, k| kept.get(i).map_or(0.0, |&r| rows[(r, k)]));
        let (covariance, condition_number) = scaled_covariance(&j, sigma2)?;
        let correlation: Vec<Vec<f64>> = (0..nfree)
            .map(|a| {
                (0..nfree)
                    .map(|b| covariance[a][b] / (covariance[a][a] * covariance[b][b]).sqrt())
                    .collect()
            })
            .collect();
        Ok(FitStatistics {
            covariance,
            correlation,
            condition_number,
            data_rows: first_prior_row,
        })
    }
}

/// `sigma2 (JᵀJ)⁻¹` by the SVD of `J` with its columns scaled to unit norm (the covariance of
/// the scaled parameters `V Σ⁻² Vᵀ`, unscaled by the column norms), and the scaled
/// Jacobian's condition number.
pub(super) fn scaled_covariance(j: &Mat<f64>, sigma2: f64) -> Result<(Vec<Vec<f64>>, f64)> {
    let (m, nfree) = (j.nrows(), j.ncols());
    let norms: Vec<f64> = (0..nfree)
        .map(|k| {
            (0..m)
                .map(|i| j[(i, k)].powi(2))
                .sum::<f64>()
                .sqrt()
                .max(1e-300)
        })
        .collect();
    let js = Mat::<f64>::from_fn(m, nfree, |i, k| j[(i, k)] / norms[k]);
    let svd = js.thin_svd().map_err(|e| {
        crate::error::failed("the fit's Jacobian", format_args!("SVD failed: {e:?}"))
    })?;
    let sv: Vec<f64> = (0..nfree).map(|k| svd.S()[k]).collect();
    let smax = sv.iter().copied().fold(0.0, f64::max);
    let smin = sv.iter().copied().fold(f64::INFINITY, f64::min);
    let v = svd.V();
    // A direction of no information (a singular value at rounding, below 1e-13 of the
    // largest: a parameter that does not touch the data) has infinite variance, and so has
    // every parameter with a part in it; a parameter whose part in it is rounding (below
    // 1e-6) is not made infinite by that rounding.
    let null = |k: usize| sv[k] <= NULL_SINGULAR_VALUE * smax;
    let in_null = |a: usize| (0..nfree).any(|k| null(k) && v[(a, k)].abs() > NULL_COMPONENT);
    let mut cov = vec![vec![0.0; nfree]; nfree];
    for a in 0..nfree {
        for b in 0..nfree {
            if in_null(a) || in_null(b) {
                cov[a][b] = if a == b { f64::INFINITY } else { f64::NAN };
                continue;
            }
            let mut s = 0.0;
            for k in (0..nfree).filter(|&k| !null(k)) {
                s += v[(a, k)] * v[(b, k)] / (sv[k] * sv[k]).max(1e-300);
            }
            cov[a][b] = sigma2 * s / (norms[a] * norms[b]);
        }
    }
    Ok((cov, smax / smin))
}

/// Singular values of the column-scaled Jacobian at or below this fraction of the largest are
/// directions of no information ([`scaled_covariance`]).
const NULL_SINGULAR_VALUE: f64 = 1e-13;

/// A parameter's component in a direction of no information above this is its own lack of
/// information, not rounding ([`scaled_covariance`]).
const NULL_COMPONENT: f64 = 1e-6;

/// The fit's parameters as reported: the thesis's nine, then the further hinges in use (free,
/// or of non-zero slope), then the camber constant when free or not zero, then the linear
/// coefficients that are free; each with its value
/// (degrees for angles), standard error and status.
fn fitted_parameters(
    settings: &DynamicFitSettings,
    full: &[f64; PARAMETERS],
    cov: &[Vec<f64>],
) -> Vec<FittedParameter> {
    let in_use = |p: FitParameter| {
        p < FitParameter::Alpha2
            || settings.free.contains(&p)
            || match p.hinge() {
                Some(j) => full[FitParameter::hinge_slope(j).index()] != 0.0,
                // Fixed linear coefficients are the section's, not the fit's.
                None => !p.is_linear() && full[p.index()] != 0.0,
            }
    };
    FitParameter::ALL
        .into_iter()
        .filter(|&p| in_use(p))
        .map(|p| {
            let i = p.index();
            let k = settings.free.iter().position(|&f| f == p);
            let deg = if p.is_angle() { 1f64.to_degrees() } else { 1.0 };
            let value = full[i] * deg;
            // An undefined variance (fewer data than free parameters leave no residual
            // variance to scale it by) stays undefined: `NaN.max(0.0)` would make it 0.
            let se = k.map_or(f64::NAN, |k| {
                let var = cov[k][k];
                if var.is_nan() {
                    f64::NAN
                } else {
                    var.max(0.0).sqrt() * deg
                }
            });
            let rel = se / value.abs();
            // On a bound: within a millionth of the range's width.
            let width = (settings.upper[i] - settings.lower[i]).abs().max(1e-12);
            let on_bound = (full[i] - settings.lower[i]).abs() <= 1e-6 * width
                || (full[i] - settings.upper[i]).abs() <= 1e-6 * width;
            let status = match k {
                None => ParameterStatus::Fixed,
                Some(_) if on_bound => ParameterStatus::AtBound,
                Some(_) if rel.is_finite() && rel <= 0.5 => ParameterStatus::Identified,
                Some(_) => ParameterStatus::PoorlyDetermined,
            };
            FittedParameter {
                name: p.name().to_string(),
                value,
                free: k.is_some(),
                standard_error: se,
                relative_standard_error: rel,
                identified: matches!(status, ParameterStatus::Fixed | ParameterStatus::Identified),
                status,
            }
        })
        .collect()
}
