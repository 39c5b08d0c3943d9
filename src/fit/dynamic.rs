//! The dynamic fit: the static curve and r-parabolas of one coefficient to the harmonics of
//! several oscillation cases, by bounded weighted least squares (Appendix B).
//!
//! Parameters (order of [`PARAMETER_NAMES`]): `a0` (per rad), `alpha1` (rad inside, degrees in
//! reports), `b1` (per rad), `r10, r12, r20, r22, r30, r32`, then the further hinges of the
//! static curve `alpha2, b2, alpha3, b3, alpha4, b4` (angles as `alpha1`; a hinge of slope 0
//! is not in use and stays fixed). The residuals are
//! `w_j (model_j - data_j)` for the five harmonics `j` of every case, plus, for regularised
//! parameters, `sqrt(λ) (p - p_prior) / scale`. The Jacobian is exact: the model is
//! evaluated with a dual number seeded in each free parameter (forward mode, one pass per
//! column).

use super::cases::FitCase;
use super::lm::LevenbergMarquardt;
use crate::aero::{ForceModel, LinearCoefficients, R3Form, RParabolas, Scalar, StaticCurve};
use crate::error::{invalid, Error, Result};
use crate::signal::HarmonicSet;
use argmin::core::{Executor, Jacobian, Operator, State};
use faer::Mat;
use num_dual::Dual64;
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;
use serde::Serialize;

/// Number of fit parameters: the thesis's nine and two per further hinge.
pub const PARAMETERS: usize = 9 + 2 * (crate::aero::MAX_HINGES - 1);

/// Names of the fit parameters, in the order of the parameter vector.
pub const PARAMETER_NAMES: [&str; PARAMETERS] = [
    "a0", "alpha1", "b1", "r10", "r12", "r20", "r22", "r30", "r32", "alpha2", "b2", "alpha3", "b3",
    "alpha4", "b4",
];

/// Whether parameter `i` is an angle (radians inside, degrees in reports).
pub fn is_angle(i: usize) -> bool {
    i == 1 || (i >= 9 && (i - 9) % 2 == 0)
}

/// Index of the angle parameter of hinge `j` (0: the stall angle `alpha1`).
pub fn hinge_angle_index(j: usize) -> usize {
    if j == 0 {
        1
    } else {
        9 + 2 * (j - 1)
    }
}

/// Index of the slope parameter of hinge `j` (0: `b1`).
pub fn hinge_slope_index(j: usize) -> usize {
    if j == 0 {
        2
    } else {
        10 + 2 * (j - 1)
    }
}

/// Index of a parameter by name.
pub fn parameter_index(name: &str) -> Option<usize> {
    PARAMETER_NAMES.iter().position(|n| *n == name)
}

/// Settings of the dynamic fit.
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicFitSettings {
    /// Indices of the free parameters (default: alpha1, b1 and the six r's).
    pub free: Vec<usize>,
    /// Weight of each harmonic (c0, s1, c1, s2, c2); 1 by default.
    pub harmonic_weights: [f64; 5],
    /// Regularisation toward the prior: (parameter index, λ). Each adds the residual
    /// `sqrt(λ) (p - p_prior) / max(|p_prior|, 0.01)`.
    pub regularization: Vec<(usize, f64)>,
    /// Lower bounds of the nine parameters (the physical ranges of a fit file,
    /// [`crate::aero::PARAMETER_RANGES`], by default).
    pub lower: [f64; PARAMETERS],
    /// Upper bounds of the nine parameters.
    pub upper: [f64; PARAMETERS],
    /// Number of starts: the prior, then seeded random perturbations of it (8).
    pub starts: usize,
    /// Seed of the perturbed starts.
    pub seed: u64,
    /// Iteration limit of each start (200).
    pub max_iters: u64,
    /// How many hinges the lift's static curve gets when its static curve is fitted (see
    /// [`super::hinges`]; 1 to 4 by BIC by default); the moment keeps the lift's break
    /// angles.
    pub hinges: HingeCount,
    /// What a refit does with the static curve a polar gave (see [`PolarCurve`]).
    pub polar_curve: PolarCurve,
    /// A Gaussian prior on every free parameter, centred on the prior fit file's value:
    /// `None` for none (plain least squares).
    pub prior: Option<GaussianPrior>,
}

/// A Gaussian prior on the free parameters of a fit: each adds the residual
/// `σ_h (p - p_prior) / (w · max(|p_prior|, floor))`, where `σ_h` is the expected error of one
/// measured harmonic and `w` the prior's relative width. A parameter the data determine moves
/// as the data say; one they do not stays near the prior instead of wandering to a bound.
/// Whether a parameter is identified is judged from the data's information alone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaussianPrior {
    /// Relative width `w` of the prior (1: one standard deviation is the prior's own size).
    pub relative_width: f64,
    /// Expected error of one measured harmonic, `σ_h`; 0 (the default): the data's own, the
    /// rms residual of a fit without the prior (see [`fit_dynamic`]).
    pub harmonic_error: f64,
    /// Absolute widths (standard deviations, in the parameter vector's units) of `a0, alpha1,
    /// b1`, replacing the relative width where given: a static polar's standard errors when
    /// the polar's curve is fitted jointly with the loops ([`PolarCurve::Joint`]).
    pub absolute_widths: [Option<f64>; 3],
}

impl Default for GaussianPrior {
    /// Width 1 (a parameter may move by its own size at the cost of one harmonic's error),
    /// `σ_h` from the data.
    fn default() -> Self {
        Self {
            relative_width: 1.0,
            harmonic_error: 0.0,
            absolute_widths: [None; 3],
        }
    }
}

/// Smallest scale of a parameter in the prior's width (a prior value of 0 still has a width).
pub const PRIOR_SCALE_FLOOR: f64 = 0.1;

/// What a refit with a static polar does with the curve the polar gave.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PolarCurve {
    /// Held: the loops fit the r-parabolas only (as the thesis does).
    Held,
    /// Refitted: the loops refit the static-curve parameters that are free, starting from
    /// the polar's curve (held near it only by the relative Gaussian prior).
    Refitted,
    /// Fitted to the polar and the loops together (the default): as `Refitted`, with the
    /// polar's standard errors on `a0, alpha1, b1` as the widths of their prior, divided by
    /// the square root of `weight` (1: the polar's own statistical weight). The polar enters
    /// as the Gaussian its least-squares fit leaves (a Laplace approximation of its
    /// likelihood).
    Joint {
        /// Weight of the polar against the loops.
        weight: f64,
    },
}

impl Default for PolarCurve {
    fn default() -> Self {
        PolarCurve::Joint { weight: 1.0 }
    }
}

/// The number of hinges of a fitted static curve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HingeCount {
    /// As many as the prior's curve has (the thesis's: one).
    Prior,
    /// Exactly this many (1 to [`crate::aero::MAX_HINGES`]).
    Fixed(usize),
    /// The count from 1 to `max` with the lowest Bayesian information criterion.
    Select {
        /// Largest count tried.
        max: usize,
    },
}

impl Default for DynamicFitSettings {
    fn default() -> Self {
        let ranges = crate::aero::PARAMETER_RANGES;
        Self {
            free: (1..9).collect(),
            harmonic_weights: [1.0; 5],
            regularization: Vec::new(),
            lower: ranges.map(|r| r.0),
            upper: ranges.map(|r| r.1),
            starts: 8,
            seed: 1,
            max_iters: 200,
            hinges: HingeCount::Select {
                max: crate::aero::MAX_HINGES,
            },
            polar_curve: PolarCurve::default(),
            prior: Some(GaussianPrior::default()),
        }
    }
}

impl DynamicFitSettings {
    /// Checks the settings, naming what is wrong.
    pub fn validate(&self) -> Result<()> {
        if self.free.is_empty() {
            return Err(invalid("free", 0.0, "at least one parameter must be free"));
        }
        for &i in &self.free {
            if i >= PARAMETERS {
                return Err(invalid("free", i as f64, "parameter index out of range"));
            }
        }
        for (j, w) in self.harmonic_weights.iter().enumerate() {
            if !(w.is_finite() && *w >= 0.0) {
                return Err(invalid(
                    &format!("weights[{}]", HarmonicSet::NAMES[j]),
                    *w,
                    "weights must be non-negative",
                ));
            }
        }
        for &(i, l) in &self.regularization {
            if i >= 9 || !(l.is_finite() && l >= 0.0) {
                return Err(invalid(
                    "regularization",
                    l,
                    "needs a parameter index and λ >= 0",
                ));
            }
        }
        for (i, name) in PARAMETER_NAMES.iter().enumerate() {
            // NaN bounds count as inverted.
            if self.lower[i].is_nan() || self.upper[i].is_nan() || self.lower[i] > self.upper[i] {
                return Err(invalid(
                    &format!("bounds.{name}"),
                    self.lower[i],
                    "lower bound above upper bound",
                ));
            }
        }
        if self.starts == 0 {
            return Err(invalid("starts", 0.0, "at least one start"));
        }
        for (j, w) in self.harmonic_weights.iter().enumerate() {
            if !(w.is_finite() && *w > 0.0) {
                return Err(invalid(
                    &format!("weights.{}", ["c0", "s1", "c1", "s2", "c2"][j]),
                    *w,
                    "a harmonic's weight must be positive (a zero weight leaves the fit blind to it and reports every parameter as determined with no error)",
                ));
            }
        }
        Ok(())
    }
}

/// The parameters of one coefficient as a vector in the order of [`PARAMETER_NAMES`].
pub fn parameter_vector(curve: &StaticCurve, r: &RParabolas) -> [f64; PARAMETERS] {
    let mut v = [0.0; PARAMETERS];
    v[..9].copy_from_slice(&[
        curve.slope_per_rad,
        curve.stall_angle_rad,
        curve.post_stall_slope_per_rad,
        r.r10,
        r.r12,
        r.r20,
        r.r22,
        r.r30,
        r.r32,
    ]);
    for (j, h) in curve.further_hinges.iter().enumerate() {
        v[hinge_angle_index(j + 1)] = h.angle_rad;
        v[hinge_slope_index(j + 1)] = h.slope_per_rad;
    }
    v
}

/// The static curve of a parameter vector.
pub fn curve_of_vector<T: Scalar>(p: &[T; PARAMETERS]) -> StaticCurve<T> {
    StaticCurve {
        slope_per_rad: p[0],
        stall_angle_rad: p[1],
        post_stall_slope_per_rad: p[2],
        further_hinges: std::array::from_fn(|j| crate::aero::Hinge {
            angle_rad: p[hinge_angle_index(j + 1)],
            slope_per_rad: p[hinge_slope_index(j + 1)],
        }),
    }
}

/// The least-squares problem: cases, fixed linear coefficients and the parameter layout.
pub struct DynamicFitProblem<'a> {
    cases: &'a [FitCase],
    linear: LinearCoefficients,
    r3_form: R3Form,
    prior: [f64; PARAMETERS],
    settings: &'a DynamicFitSettings,
}

impl<'a> DynamicFitProblem<'a> {
    /// A problem for `cases` (all of one coefficient) around the prior parameters.
    pub fn new(
        cases: &'a [FitCase],
        linear: LinearCoefficients,
        r3_form: R3Form,
        prior: [f64; PARAMETERS],
        settings: &'a DynamicFitSettings,
    ) -> Self {
        Self {
            cases,
            linear,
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
        for (k, &i) in self.settings.free.iter().enumerate() {
            p[i] = free_values[k];
        }
        p
    }

    /// The model's harmonics for every case at the full parameter vector `p`.
    pub fn model_harmonics<T: Scalar>(&self, p: &[T; PARAMETERS]) -> Vec<HarmonicSet<T>> {
        let linear = LinearCoefficients {
            s1: T::from(self.linear.s1),
            s2: T::from(self.linear.s2),
            s3: T::from(self.linear.s3),
            lambda1: T::from(self.linear.lambda1),
            lambda2: T::from(self.linear.lambda2),
        };
        let model = ForceModel {
            linear,
            static_curve: curve_of_vector(p),
        };
        let r = RParabolas {
            r3_form: self.r3_form,
            r10: p[3],
            r12: p[4],
            r20: p[5],
            r22: p[6],
            r30: p[7],
            r32: p[8],
        };
        self.cases
            .iter()
            .map(|c| {
                model
                    .pitch_response_own_r(
                        &r,
                        T::from(c.alpha0_rad),
                        T::from(c.alphav_rad),
                        T::from(c.reduced_frequency),
                    )
                    .total
            })
            .collect()
    }

    fn residuals_of<T: Scalar>(&self, free_values: &[T]) -> Vec<T> {
        let p = self.full(free_values);
        let w = self.settings.harmonic_weights;
        let mut out = Vec::with_capacity(self.data_rows() + self.settings.regularization.len());
        for (c, m) in self.cases.iter().zip(self.model_harmonics(&p)) {
            let model = m.to_array();
            let data = c.harmonics.to_array();
            for j in 0..5 {
                out.push((model[j] - data[j]) * w[j]);
            }
        }
        for &(i, lambda) in &self.settings.regularization {
            let scale = self.prior[i].abs().max(0.01);
            out.push((p[i] - self.prior[i]) * (lambda.sqrt() / scale));
        }
        if let Some(g) = &self.settings.prior {
            for &i in &self.settings.free {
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
    type Jacobian = Vec<Vec<f64>>;
    fn jacobian(&self, p: &Vec<f64>) -> std::result::Result<Vec<Vec<f64>>, argmin::core::Error> {
        let n = p.len();
        let mut rows: Vec<Vec<f64>> = Vec::new();
        for col in 0..n {
            let x: Vec<Dual64> = p
                .iter()
                .enumerate()
                .map(|(i, &v)| {
                    if i == col {
                        Dual64::from(v).derivative()
                    } else {
                        Dual64::from(v)
                    }
                })
                .collect();
            let r = self.residuals_of(&x);
            if rows.is_empty() {
                rows = vec![vec![0.0; n]; r.len()];
            }
            for (row, d) in rows.iter_mut().zip(&r) {
                row[col] = d.eps;
            }
        }
        Ok(rows)
    }
}

/// A fitted parameter with its uncertainty.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FittedParameter {
    /// Name (see [`PARAMETER_NAMES`]); `alpha1` is reported in degrees.
    pub name: String,
    /// Value (degrees for `alpha1`).
    pub value: f64,
    /// Whether it was free in the fit.
    pub free: bool,
    /// Standard error from the Jacobian at the optimum (same units; NaN when fixed or when
    /// the data do not determine it).
    pub standard_error: f64,
    /// `standard_error / |value|`.
    pub relative_standard_error: f64,
    /// False when the data leave the parameter poorly determined (relative standard error
    /// above 0.5) or it ended on a bound: treat its value as a guess, fix it, or regularise
    /// it.
    pub identified: bool,
    /// What the data say of it.
    pub status: ParameterStatus,
}

/// What a fit's data say of one parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ParameterStatus {
    /// Not free: held at its prior value.
    Fixed,
    /// Free and determined (relative standard error at most 0.5).
    Identified,
    /// Free but the data leave it undetermined (relative standard error above 0.5, or none).
    PoorlyDetermined,
    /// Free and ended on a bound of its range: the data push it out of the physical range,
    /// so its value says nothing of the airfoil.
    AtBound,
}

impl ParameterStatus {
    /// `fixed`, `identified`, `poorly determined` or `at a bound`.
    pub fn name(self) -> &'static str {
        match self {
            ParameterStatus::Fixed => "fixed",
            ParameterStatus::Identified => "identified",
            ParameterStatus::PoorlyDetermined => "poorly determined",
            ParameterStatus::AtBound => "at a bound",
        }
    }
}

/// The residual of one case before and after the fit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseResidual {
    /// Case label.
    pub label: String,
    /// Model minus data at the prior parameters.
    pub before: HarmonicSet,
    /// Model minus data at the fitted parameters.
    pub after: HarmonicSet,
}

/// The outcome of a dynamic fit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DynamicFit {
    /// `cl` or `cm`.
    pub coefficient: crate::signal::Coefficient,
    /// The parameters: the thesis's nine, then the further hinges in use (fixed ones at their
    /// prior values).
    pub parameters: Vec<FittedParameter>,
    /// Correlation matrix of the free parameters (order of `settings.free`).
    pub correlation: Vec<Vec<f64>>,
    /// Condition number of the column-scaled Jacobian at the optimum.
    pub condition_number: f64,
    /// rms of the (weighted) harmonic residuals at the prior.
    pub rms_before: f64,
    /// rms of the (weighted) harmonic residuals at the optimum.
    pub rms_after: f64,
    /// Per case, per harmonic residuals.
    pub residuals: Vec<CaseResidual>,
    /// argmin's stopping reason for the best start.
    pub stopping_reason: String,
    /// Iterations of the best start.
    pub iterations: u64,
    /// Starts tried, and how many reached the best cost (within 1e-9 relative).
    pub starts: (usize, usize),
    /// The fitted parameter vector (radians for the angles).
    pub vector: [f64; PARAMETERS],
}

/// The verdict on one coefficient's fit, with its reasons.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub enum FitVerdict {
    /// Every free parameter is identified and most starts agree.
    Good,
    /// The fit converged but leaves something undetermined (the reasons say what).
    PoorlyDetermined(Vec<String>),
    /// The fit produced no usable optimum (the reasons say why).
    Failed(Vec<String>),
}

impl FitVerdict {
    /// `good`, `poorly determined` or `failed`.
    pub fn name(&self) -> &'static str {
        match self {
            FitVerdict::Good => "good",
            FitVerdict::PoorlyDetermined(_) => "poorly determined",
            FitVerdict::Failed(_) => "failed",
        }
    }

    /// Why it is not good (empty when it is).
    pub fn reasons(&self) -> &[String] {
        match self {
            FitVerdict::Good => &[],
            FitVerdict::PoorlyDetermined(r) | FitVerdict::Failed(r) => r,
        }
    }
}

impl DynamicFit {
    /// The verdict: `failed` when the residual is not finite, the fit ended worse than its
    /// prior, or the data determine none of its free parameters (every one poorly determined
    /// or on a bound: its values say nothing of the airfoil); `poorly determined` when a free parameter is not identified (relative standard
    /// error above 0.5, or none) or fewer than half of the starts reached the best cost (a
    /// multimodal cost); else `good`.
    pub fn verdict(&self) -> FitVerdict {
        if !self.rms_after.is_finite() {
            return FitVerdict::Failed(vec!["the residual is not finite".into()]);
        }
        if self.rms_after > self.rms_before * (1.0 + 1e-9) + 1e-15 {
            return FitVerdict::Failed(vec![format!(
                "the fit ended worse than its prior (rms {:.4} -> {:.4})",
                self.rms_before, self.rms_after
            )]);
        }
        let mut reasons: Vec<String> = self
            .parameters
            .iter()
            .filter(|p| p.free && !p.identified)
            .map(|p| match p.status {
                ParameterStatus::AtBound => format!(
                    "{} on a bound of its range ({:.4}): the data push it out of the physical range",
                    p.name, p.value
                ),
                _ => format!(
                    "{} not identified (relative standard error {:.2})",
                    p.name, p.relative_standard_error
                ),
            })
            .collect();
        let free: Vec<&FittedParameter> = self.parameters.iter().filter(|p| p.free).collect();
        if !free.is_empty() && free.iter().all(|p| !p.identified) {
            reasons.insert(
                0,
                "the data determine none of its free parameters".to_string(),
            );
            return FitVerdict::Failed(reasons);
        }
        let (tried, best) = self.starts;
        if 2 * best < tried {
            reasons.push(format!(
                "only {best} of {tried} starts reached the best cost (the cost has several minima)"
            ));
        }
        if reasons.is_empty() {
            FitVerdict::Good
        } else {
            FitVerdict::PoorlyDetermined(reasons)
        }
    }
}

/// One start's result: cost, parameters, stopping reason, iterations.
type StartOutcome = (f64, Vec<f64>, String, u64);

/// Fits one coefficient's parameters to its cases, starting from `prior`.
///
/// With a [`GaussianPrior`] whose harmonic error is not given (`harmonic_error` 0), the error
/// is the data's own: the rms residual of a first fit without the prior (an empirical-Bayes
/// estimate: noise and model error together), so the prior weighs the same against data of
/// any quality.
pub fn fit_dynamic(
    cases: &[FitCase],
    linear: LinearCoefficients,
    r3_form: R3Form,
    prior: [f64; PARAMETERS],
    settings: &DynamicFitSettings,
) -> Result<DynamicFit> {
    fit_dynamic_from(cases, linear, r3_form, prior, prior, settings)
}

/// [`fit_dynamic`] with its first start at `start` (the perturbed starts around it) instead of
/// the prior, which still fills the fixed parameters and centres the Gaussian prior.
pub fn fit_dynamic_from(
    cases: &[FitCase],
    linear: LinearCoefficients,
    r3_form: R3Form,
    prior: [f64; PARAMETERS],
    start: [f64; PARAMETERS],
    settings: &DynamicFitSettings,
) -> Result<DynamicFit> {
    if let Some(g) = settings.prior {
        if g.harmonic_error <= 0.0 {
            let plain = DynamicFitSettings {
                prior: None,
                ..settings.clone()
            };
            let first = fit_dynamic_once(cases, linear, r3_form, prior, start, &plain)?;
            let with = DynamicFitSettings {
                prior: Some(GaussianPrior {
                    harmonic_error: first.rms_after.max(1e-6),
                    ..g
                }),
                ..settings.clone()
            };
            // The second fit starts where the first ended.
            return fit_dynamic_once(cases, linear, r3_form, prior, first.vector, &with);
        }
    }
    fit_dynamic_once(cases, linear, r3_form, prior, start, settings)
}

fn fit_dynamic_once(
    cases: &[FitCase],
    linear: LinearCoefficients,
    r3_form: R3Form,
    prior: [f64; PARAMETERS],
    start: [f64; PARAMETERS],
    settings: &DynamicFitSettings,
) -> Result<DynamicFit> {
    settings.validate()?;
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
    let nfree = settings.free.len();
    if 5 * cases.len() + settings.regularization.len() < nfree {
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
    let problem = DynamicFitProblem::new(cases, linear, r3_form, prior, settings);
    let lower: Vec<f64> = settings.free.iter().map(|&i| settings.lower[i]).collect();
    let upper: Vec<f64> = settings.free.iter().map(|&i| settings.upper[i]).collect();
    let start0: Vec<f64> = settings.free.iter().map(|&i| start[i]).collect();
    if let Some(k) = (0..nfree).find(|&k| start0[k] < lower[k] || start0[k] > upper[k]) {
        let i = settings.free[k];
        return Err(invalid(
            &format!("bounds.{}", PARAMETER_NAMES[i]),
            start0[k],
            &format!(
                "the start lies outside the bounds [{}, {}]",
                lower[k], upper[k]
            ),
        ));
    }
    // The starts: the prior, then seeded perturbations of it; run in parallel (rayon), the
    // best chosen by cost and then by start index, so the result does not depend on threads.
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
    let runs: Vec<Option<StartOutcome>> = starts
        .into_par_iter()
        .map(|start| {
            let solver = LevenbergMarquardt::new(lower.clone(), upper.clone()).ok()?;
            let problem = DynamicFitProblem::new(cases, linear, r3_form, prior, settings);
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
                    state.get_termination_status().to_string(),
                    state.get_iter(),
                )
            })
        })
        .collect();
    let costs: Vec<f64> = runs.iter().flatten().map(|r| r.0).collect();
    let best =
        runs.into_iter()
            .flatten()
            .fold(
                None,
                |best: Option<(f64, Vec<f64>, String, u64)>, r| match best {
                    Some(b) if b.0 <= r.0 => Some(b),
                    _ => Some(r),
                },
            );
    let (best_cost, p, reason, iterations) = best.ok_or_else(|| Error::NotConverged {
        what: format!("dynamic fit of {coefficient}"),
        iterations: settings.max_iters,
        residual: f64::NAN,
    })?;
    let agreeing = costs
        .iter()
        .filter(|c| (*c - best_cost).abs() <= 1e-9 * best_cost.max(1e-300) + 1e-300)
        .count();
    let full = problem.full(&p);

    // Statistics at the optimum.
    let rows = problem
        .jacobian(&p)
        .map_err(|e| invalid("jacobian", f64::NAN, &e.to_string()))?;
    let r = problem.residuals_of(&p);
    let m_data = problem.data_rows();
    let ssr_data: f64 = r[..m_data].iter().map(|x| x * x).sum();
    let dof = m_data as f64 - nfree as f64;
    let sigma2 = if dof > 0.0 { ssr_data / dof } else { f64::NAN };
    // Identifiability from the data (and any explicit regularisation), not from the
    // Gaussian prior's rows, which come last: a parameter only the prior holds is not
    // identified.
    // A polar's rows (absolute widths, jointly fitted) are data and count.
    let prior_rows = if settings.prior.is_some() { nfree } else { 0 };
    let first_prior_row = rows.len() - prior_rows;
    let mut kept: Vec<usize> = (0..first_prior_row).collect();
    if let Some(g) = &settings.prior {
        for (k, &i) in settings.free.iter().enumerate() {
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
    let m = kept.len();
    let j = Mat::<f64>::from_fn(m, nfree, |i, k| rows[kept[i]][k]);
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
    let svd = js
        .thin_svd()
        .map_err(|e| invalid("jacobian", f64::NAN, &format!("SVD failed: {e:?}")))?;
    let sv: Vec<f64> = (0..nfree).map(|k| svd.S()[k]).collect();
    let smax = sv.iter().copied().fold(0.0, f64::max);
    let smin = sv.iter().copied().fold(f64::INFINITY, f64::min);
    let condition_number = smax / smin;
    // Covariance of the scaled parameters V Σ⁻² Vᵀ, unscaled by the column norms.
    let v = svd.V();
    let mut cov = vec![vec![0.0; nfree]; nfree];
    for a in 0..nfree {
        for b in 0..nfree {
            let mut s = 0.0;
            for k in 0..nfree {
                s += v[(a, k)] * v[(b, k)] / (sv[k] * sv[k]).max(1e-300);
            }
            cov[a][b] = sigma2 * s / (norms[a] * norms[b]);
        }
    }
    let correlation: Vec<Vec<f64>> = (0..nfree)
        .map(|a| {
            (0..nfree)
                .map(|b| cov[a][b] / (cov[a][a] * cov[b][b]).sqrt())
                .collect()
        })
        .collect();
    // The thesis's nine, then the further hinges in use (free, or of non-zero slope).
    let in_use = |i: usize| {
        i < 9 || settings.free.contains(&i) || {
            let j = 1 + (i - 9) / 2;
            full[hinge_slope_index(j)] != 0.0
        }
    };
    let parameters = (0..PARAMETERS)
        .filter(|&i| in_use(i))
        .map(|i| {
            let k = settings.free.iter().position(|&f| f == i);
            let deg = if is_angle(i) { 1f64.to_degrees() } else { 1.0 };
            let value = full[i] * deg;
            let se = k.map_or(f64::NAN, |k| cov[k][k].max(0.0).sqrt() * deg);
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
                name: PARAMETER_NAMES[i].to_string(),
                value,
                free: k.is_some(),
                standard_error: se,
                relative_standard_error: rel,
                identified: matches!(status, ParameterStatus::Fixed | ParameterStatus::Identified),
                status,
            }
        })
        .collect();
    let before_model = problem.model_harmonics(&prior);
    let after_model = problem.model_harmonics(&full);
    let w = settings.harmonic_weights;
    let weighted_rms = |models: &[HarmonicSet]| {
        let mut s = 0.0;
        for (c, mdl) in cases.iter().zip(models) {
            for (j, (a, b)) in mdl
                .to_array()
                .iter()
                .zip(c.harmonics.to_array())
                .enumerate()
            {
                s += ((a - b) * w[j]).powi(2);
            }
        }
        (s / m_data as f64).sqrt()
    };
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
        correlation,
        condition_number,
        rms_before: weighted_rms(&before_model),
        rms_after: weighted_rms(&after_model),
        residuals,
        stopping_reason: reason,
        iterations,
        starts: (costs.len(), agreeing),
        vector: full,
    })
}
