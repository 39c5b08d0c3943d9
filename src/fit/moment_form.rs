//! The moment's stall angle of its own (issue 40, item 2): kept only where it lowers the
//! moment's K-fold prediction error against the moment breaking at the lift's stall angle
//! (Appendix B's reading, docs/ERRATA.md).
//!
//! Each form (the best by BIC among the lift's stall angle forms, and among the own stall
//! angle forms) is refitted on the moment cases of each training fold, the lift held as the
//! full fit left it, and predicts the held-out cases. The criterion is the rms over the
//! held-out cases of their `c0, s1, c1` errors (the `harmonic_rms` of `validate`); the lift's
//! stall angle is kept on a tie.

use super::cases::FitCase;
use super::dynamic::{fit_dynamic, DynamicFitProblem, DynamicFitSettings, PARAMETERS};
use crate::aero::R3Form;
use crate::error::Result;

/// Most folds of the choice (fewer where the moment cases are fewer).
pub const MOMENT_FORM_FOLDS: usize = 5;

/// Fewest distinct moment cases for which the choice is made.
pub const MOMENT_FORM_MIN_CASES: usize = 3;

/// Whether the moment breaks at the lift's stall angle or its own (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MomentStall {
    /// At the lift's stall angle (Appendix B; the default).
    #[default]
    Lift,
    /// At its own where that lowers the K-fold prediction error.
    CrossValidated,
}

/// The choice between the moment's stall angle forms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MomentStallChoice {
    /// Whether the moment's own stall angle was kept.
    pub own: bool,
    /// Folds of the cross-validation.
    pub folds: usize,
    /// K-fold rms `c0, s1, c1` error with the lift's stall angle.
    pub lift_error: f64,
    /// The same with the moment's own stall angle.
    pub own_error: f64,
}

impl std::fmt::Display for MomentStallChoice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "moment stall angle: {} by {}-fold rms harmonic error (c0, s1, c1): the lift's {:.5}, its own {:.5}",
            if self.own { "its own" } else { "the lift's" },
            self.folds,
            self.lift_error,
            self.own_error
        )
    }
}

/// One form of the moment: its start (and prior) vector and settings.
pub(super) type MomentForm = ([f64; PARAMETERS], DynamicFitSettings);

/// The K-fold choice between the moment breaking at the lift's stall angle (`lift`) and at
/// its own (`own`); `None` with fewer than [`MOMENT_FORM_MIN_CASES`] distinct cases.
pub(super) fn choose_moment_stall(
    cases: &[FitCase],
    r3_form: R3Form,
    lift: &MomentForm,
    own: &MomentForm,
) -> Result<Option<MomentStallChoice>> {
    // The folds as `validate` makes them: sorted labels (numbers by value), round-robin.
    let labels = super::validate::sorted_labels(cases);
    if labels.len() < MOMENT_FORM_MIN_CASES {
        return Ok(None);
    }
    let folds = MOMENT_FORM_FOLDS.min(labels.len());
    let fold_of = |c: &FitCase| {
        labels
            .iter()
            .position(|l| *l == c.label)
            .expect("a label of the set")
            % folds
    };
    let error = |form: &MomentForm| -> Result<f64> {
        let (v, s) = form;
        let (mut sum, mut n) = (0.0, 0usize);
        for fold in 0..folds {
            let (test, train): (Vec<FitCase>, Vec<FitCase>) =
                cases.iter().cloned().partition(|c| fold_of(c) == fold);
            let fit = fit_dynamic(&train, r3_form, *v, s)?;
            let predicted =
                DynamicFitProblem::new(&test, r3_form, *v, s).model_harmonics(&fit.vector);
            for (c, p) in test.iter().zip(predicted) {
                let (p, m) = (p.to_array(), c.harmonics.to_array());
                sum += (0..3).map(|j| (p[j] - m[j]).powi(2)).sum::<f64>() / 3.0;
                n += 1;
            }
        }
        Ok((sum / n.max(1) as f64).sqrt())
    };
    let (lift_error, own_error) = (error(lift)?, error(own)?);
    Ok(Some(MomentStallChoice {
        own: own_error < lift_error,
        folds,
        lift_error,
        own_error,
    }))
}
