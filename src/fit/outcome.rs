//! What a dynamic fit found: each parameter with its uncertainty and status, the residuals,
//! and the verdict ([`super::dynamic`] makes them).

use super::settings::PARAMETERS;
use crate::signal::HarmonicSet;
use serde::Serialize;

/// A fitted parameter with its uncertainty.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FittedParameter {
    /// Name (see [`super::settings::PARAMETER_NAMES`]); `alpha1` is reported in degrees.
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

impl FittedParameter {
    /// A parameter held through the fit at `value` (status fixed, no standard error).
    pub fn held(name: &str, value: f64) -> Self {
        Self {
            name: name.into(),
            value,
            free: false,
            standard_error: f64::NAN,
            relative_standard_error: f64::NAN,
            identified: true,
            status: ParameterStatus::Fixed,
        }
    }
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
    /// Correlation matrix of the free parameters, in the order of [`Self::free`].
    pub correlation: Vec<Vec<f64>>,
    /// The free parameters in the order of the correlation matrix (the settings' free list,
    /// with the hinges the hinge search added).
    pub free: Vec<super::settings::FitParameter>,
    /// Condition number of the column-scaled Jacobian at the optimum.
    pub condition_number: f64,
    /// Residuals the data give (five harmonics a case, and a jointly fitted polar's rows),
    /// against which the free parameters are counted.
    pub data_rows: usize,
    /// rms of the (weighted) harmonic residuals at the prior.
    pub rms_before: f64,
    /// rms of the (weighted) harmonic residuals at the optimum.
    pub rms_after: f64,
    /// Per case, per harmonic residuals.
    pub residuals: Vec<CaseResidual>,
    /// argmin's stopping reason for the best start.
    pub stopping_reason: super::lm::LmStop,
    /// Iterations of the best start.
    pub iterations: u64,
    /// Starts that ended with a finite cost, and how many of them reached the best cost
    /// (within 1e-9 relative).
    pub starts: (usize, usize),
    /// Starts that failed: the solver stopped with an error, or its best cost is not finite.
    /// Counted, never dropped: the verdict names them.
    pub failed_starts: usize,
    /// The error of one harmonic that weighs the Gaussian prior against the data (the data's
    /// own when the settings leave it to them: the rms residual of the fit without the prior),
    /// `None` without a prior.
    pub prior_harmonic_error: Option<f64>,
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
    /// prior, the data are fewer than the free parameters, or the data determine none of its
    /// free parameters (every one poorly determined
    /// or on a bound: its values say nothing of the airfoil); `poorly determined` when a free parameter is not identified (relative standard
    /// error above 0.5, or none) or fewer than half of the starts reached the best cost (a
    /// multimodal cost) or a start failed, or the Jacobian is singular; else `good`.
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
                _ if p.relative_standard_error.is_nan() => {
                    format!("{} not identified (no standard error)", p.name)
                }
                _ => format!(
                    "{} not identified (relative standard error {:.2})",
                    p.name, p.relative_standard_error
                ),
            })
            .collect();
        let free: Vec<&FittedParameter> = self.parameters.iter().filter(|p| p.free).collect();
        if self.data_rows < free.len() {
            // Then no parameter has a standard error: the one reason says it all.
            return FitVerdict::Failed(vec![format!(
                "{} data for {} free parameters: the fit is underdetermined (add cases, or free fewer parameters with --free)",
                self.data_rows,
                free.len()
            )]);
        }
        if !self.condition_number.is_finite() {
            reasons.push(format!(
                "the Jacobian is singular (condition number {}): some combination of the free parameters has no effect on the data",
                self.condition_number
            ));
        }
        if !free.is_empty() && free.iter().all(|p| !p.identified) {
            reasons.insert(
                0,
                "the data determine none of its free parameters".to_string(),
            );
            return FitVerdict::Failed(reasons);
        }
        let (tried, best) = self.starts;
        if self.failed_starts > 0 {
            reasons.push(format!(
                "{} of {} starts failed (the solver stopped with an error or a cost that is not finite)",
                self.failed_starts,
                self.failed_starts + tried
            ));
        }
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
