//! `--r-mode auto`: the r-coefficients frozen at the cycle-mean deviation (the thesis's
//! harmonic balance) or at the instantaneous deviation, whichever predicts cases the fit did
//! not see better, by K-fold cross-validation on the fit's own cases.
//!
//! The criterion is the mean, over every held-out case and fitted coefficient, of the loop
//! error over the loop's range ([`super::validate::CasePrediction::normalized_loop_rms`])
//! where every case's loop floor and range are known (loops read from records), else the rms
//! of the `c0, s1, c1` errors (a harmonics table). The frozen model is kept on a tie: it is
//! the simpler and the thesis's.

use super::cases::FitCase;
use super::polar::Polar;
use super::refit::{refit, Refit};
use super::settings::DynamicFitSettings;
use super::validate::{validate_with, Split, Validation};
use crate::aero::{FitTable, RMode};
use crate::error::Result;

/// Most folds of the choice (fewer where the cases are fewer).
pub const AUTO_FOLDS: usize = 5;

/// Fewest distinct cases for which the choice is made by K-fold; with fewer the frozen
/// model is kept, and the choice says so.
pub const AUTO_MIN_CASES: usize = 3;

/// What the criterion measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChoiceCriterion {
    /// Mean normalised loop error of the held-out predictions.
    LoopError,
    /// rms of the held-out `c0, s1, c1` errors.
    HarmonicError,
}

impl ChoiceCriterion {
    /// In words, for the fit file and the summary.
    pub fn name(self) -> &'static str {
        match self {
            ChoiceCriterion::LoopError => "mean loop error / loop range",
            ChoiceCriterion::HarmonicError => "rms harmonic error (c0, s1, c1)",
        }
    }
}

/// The r mode kept and why.
#[derive(Debug, Clone, PartialEq)]
pub struct RModeChoice {
    /// The mode kept.
    pub kept: RMode,
    /// Folds of the cross-validation (`None`: too few cases, the frozen model kept).
    pub folds: Option<usize>,
    /// What decided.
    pub criterion: ChoiceCriterion,
    /// The criterion's value for the frozen and the instantaneous model (`NaN` when not
    /// computed).
    pub frozen_error: f64,
    /// See [`RModeChoice::frozen_error`].
    pub instantaneous_error: f64,
}

impl std::fmt::Display for RModeChoice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let kept = mode_name(self.kept);
        match self.folds {
            None => write!(
                f,
                "r_mode auto: kept {kept}: fewer than {AUTO_MIN_CASES} cases, too few to cross-validate"
            ),
            Some(k) => write!(
                f,
                "r_mode auto: kept {kept} by {k}-fold {}: frozen {:.4}, instantaneous {:.4}",
                self.criterion.name(),
                self.frozen_error,
                self.instantaneous_error
            ),
        }
    }
}

impl RModeChoice {
    /// The choice by `folds`-fold `criterion` values: instantaneous where its error is lower,
    /// frozen otherwise (on a tie too).
    fn of(
        folds: usize,
        criterion: ChoiceCriterion,
        frozen_error: f64,
        instantaneous_error: f64,
    ) -> Self {
        Self {
            kept: if instantaneous_error < frozen_error {
                RMode::Instantaneous
            } else {
                RMode::Frozen
            },
            folds: Some(folds),
            criterion,
            frozen_error,
            instantaneous_error,
        }
    }
}

fn mode_name(m: RMode) -> &'static str {
    match m {
        RMode::Frozen => "frozen",
        RMode::Instantaneous => "instantaneous",
    }
}

/// The criterion's value on a validation, and which criterion it is.
pub fn choice_criterion(v: &Validation) -> (f64, ChoiceCriterion) {
    let loops: Option<Vec<f64>> = v
        .predictions
        .iter()
        .map(|p| p.normalized_loop_rms())
        .collect();
    match loops {
        Some(l) if !l.is_empty() => (
            l.iter().sum::<f64>() / l.len() as f64,
            ChoiceCriterion::LoopError,
        ),
        _ => {
            let n = v.predictions.len().max(1) as f64;
            let s: f64 = v.predictions.iter().map(|p| p.harmonic_rms().powi(2)).sum();
            ((s / n).sqrt(), ChoiceCriterion::HarmonicError)
        }
    }
}

/// Refits `prior` to the cases with the r mode that predicts better (module doc): both
/// modes fitted on all the cases and cross-validated in `min(AUTO_FOLDS, cases)` folds, the
/// kept mode's fit returned with the choice, which is also recorded in its provenance details
/// (`r_mode_choice`). `settings.r_mode` is ignored. With Mach nodes, the mode is chosen on
/// the fit of all the cases and the nodes are fitted once, in the kept mode.
pub fn refit_choosing_r_mode(
    prior: &FitTable,
    cases: &[FitCase],
    polar: Option<&Polar>,
    settings: &DynamicFitSettings,
) -> Result<(Refit, RModeChoice)> {
    let (fit, choice) = refit_choosing_pooled_r_mode(prior, cases, polar, settings)?;
    if settings.mach_nodes.is_empty() {
        return Ok((fit, choice));
    }
    let kept = DynamicFitSettings {
        r_mode: choice.kept,
        ..settings.clone()
    };
    Ok((
        super::mach_nodes::with_mach_nodes(fit, cases, &kept)?,
        choice,
    ))
}

/// [`refit_choosing_r_mode`] without Mach nodes.
fn refit_choosing_pooled_r_mode(
    prior: &FitTable,
    cases: &[FitCase],
    polar: Option<&Polar>,
    settings: &DynamicFitSettings,
) -> Result<(Refit, RModeChoice)> {
    let in_mode = |r_mode| DynamicFitSettings {
        r_mode,
        mach_nodes: Vec::new(),
        ..settings.clone()
    };
    let frozen_settings = in_mode(RMode::Frozen);
    let frozen = refit(prior, cases, polar, &frozen_settings)?;
    let labels = super::validate::sorted_labels(cases);
    if labels.len() < AUTO_MIN_CASES {
        let choice = RModeChoice {
            kept: RMode::Frozen,
            folds: None,
            criterion: ChoiceCriterion::HarmonicError,
            frozen_error: f64::NAN,
            instantaneous_error: f64::NAN,
        };
        return Ok((recorded(frozen, &choice), choice));
    }
    let split = Split::Folds(AUTO_FOLDS.min(labels.len()));
    let cross = |full: &Refit, s: &DynamicFitSettings| {
        validate_with(full, prior, cases, polar, s, &split, None).map(|v| choice_criterion(&v))
    };
    let (frozen_error, criterion) = cross(&frozen, &frozen_settings)?;
    let instantaneous_settings = in_mode(RMode::Instantaneous);
    let instantaneous = refit(prior, cases, polar, &instantaneous_settings)?;
    let (instantaneous_error, _) = cross(&instantaneous, &instantaneous_settings)?;
    let choice = RModeChoice::of(
        AUTO_FOLDS.min(labels.len()),
        criterion,
        frozen_error,
        instantaneous_error,
    );
    let kept = match choice.kept {
        RMode::Instantaneous => instantaneous,
        RMode::Frozen => frozen,
    };
    Ok((recorded(kept, &choice), choice))
}

/// The fit with the choice in its provenance details (`r_mode_choice`).
fn recorded(mut fit: Refit, choice: &RModeChoice) -> Refit {
    let mut t = toml::Table::new();
    t.insert("kept".into(), mode_name(choice.kept).into());
    t.insert("criterion".into(), choice.criterion.name().into());
    if let Some(k) = choice.folds {
        t.insert("folds".into(), (k as i64).into());
        t.insert("frozen".into(), choice.frozen_error.into());
        t.insert("instantaneous".into(), choice.instantaneous_error.into());
    } else {
        t.insert("reason".into(), choice.to_string().into());
    }
    fit.table
        .provenance
        .details
        .get_or_insert_with(toml::Table::new)
        .insert("r_mode_choice".into(), t.into());
    fit
}

/// `validate --r-mode auto`: both modes validated on `split`, the one of the lower criterion
/// (module doc) kept, with the choice. The kept mode's error is the lower of two on the same
/// folds, so it is a little optimistic; the choice gives both.
pub fn validate_choosing_r_mode(
    prior: &FitTable,
    cases: &[FitCase],
    polar: Option<&Polar>,
    settings: &DynamicFitSettings,
    split: &Split,
    stall_angle_rad: Option<f64>,
) -> Result<(Validation, RModeChoice)> {
    let run = |r_mode| {
        let s = DynamicFitSettings {
            r_mode,
            ..settings.clone()
        };
        super::validate::validate(prior, cases, polar, &s, split, stall_angle_rad)
    };
    let frozen = run(RMode::Frozen)?;
    let instantaneous = run(RMode::Instantaneous)?;
    let (frozen_error, criterion) = choice_criterion(&frozen);
    let (instantaneous_error, _) = choice_criterion(&instantaneous);
    let choice = RModeChoice::of(frozen.folds, criterion, frozen_error, instantaneous_error);
    let kept = match choice.kept {
        RMode::Instantaneous => instantaneous,
        RMode::Frozen => frozen,
    };
    Ok((kept, choice))
}
