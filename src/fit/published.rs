//! Predictions of a fit file as it stands, without a refit: the published set's row beside
//! a refit's in `validate --published`, of either model family.

use super::beddoes_leishman::{cycles_of, distinct_motions, load_of};
use super::cases::FitCase;
use super::validate::{CasePrediction, Regime};
use crate::aero::beddoes_leishman::{BlFit, PitchCycle, PitchRunSettings};
use crate::aero::StallModelFit;
use crate::error::{Error, Result};
use crate::signal::{Coefficient, HarmonicSet};
use rayon::prelude::*;

/// Every case of `cases` whose coefficient the fit predicts, predicted by `fit` at the
/// case's own motion and Mach number (a Beddoes-Leishman fit needs each case's Mach number),
/// its regime judged by the static stall angle `stall_rad`. Fold 0 throughout.
pub fn predict_as_published(
    fit: &StallModelFit,
    cases: &[FitCase],
    stall_rad: f64,
) -> Result<Vec<CasePrediction>> {
    let predicted: Vec<Option<HarmonicSet>> = match fit {
        StallModelFit::Onera(table) => cases.par_iter().map(|c| onera(table, c)).collect(),
        StallModelFit::BeddoesLeishman(bl) => beddoes_leishman(bl, cases)?,
    };
    Ok(cases
        .iter()
        .zip(predicted)
        .filter_map(|(c, p)| {
            Some(CasePrediction {
                fold: 0,
                case: c.clone(),
                predicted: p?,
                regime: Regime::of(c.motion.alpha0_rad + c.motion.alphav_rad, stall_rad),
                outside_data: Vec::new(),
            })
        })
        .collect())
}

fn onera(table: &crate::aero::FitTable, c: &FitCase) -> Option<HarmonicSet> {
    let table = match c.flow.mach {
        Some(m) if !table.mach_nodes.is_empty() => std::borrow::Cow::Owned(table.at_mach(m)),
        _ => std::borrow::Cow::Borrowed(table),
    };
    let m = &c.motion;
    let (a0, av, k) = (m.alpha0_rad, m.alphav_rad, m.reduced_frequency);
    match c.coefficient {
        Coefficient::Cl => Some(table.model().pitch_response(a0, av, k).lift.total),
        Coefficient::Cm => Some(table.model().pitch_response(a0, av, k).moment.total),
        Coefficient::Cn => {
            let (force, r) = table.normal_model()?;
            Some(
                force
                    .pitch_response_in_mode(&r, table.r_mode, a0, av, k)
                    .total,
            )
        }
        _ => None,
    }
}

/// One periodic cycle per distinct motion and Mach number (the coefficients of a case share
/// it), in parallel; each case's harmonics from its cycle.
fn beddoes_leishman(fit: &BlFit, cases: &[FitCase]) -> Result<Vec<Option<HarmonicSet>>> {
    let with_mach: Vec<(&FitCase, f64)> = cases
        .iter()
        .map(|c| {
            c.flow.mach.map(|m| (c, m)).ok_or_else(|| Error::InvalidParameter {
                name: "mach".into(),
                value: None,
                reason: format!(
                    "case `{}` ({}, line {}) has no Mach number; the Beddoes-Leishman fit `{}` needs one",
                    c.label,
                    c.coefficient.name(),
                    c.line,
                    fit.name
                ),
            })
        })
        .collect::<Result<_>>()?;
    let (motions, motion_of) = distinct_motions(&with_mach);
    let cycles: Vec<PitchCycle> = cycles_of(fit, &motions, &PitchRunSettings::default())
        .into_iter()
        .collect::<Result<_>>()?;
    Ok(cases
        .iter()
        .zip(motion_of)
        .map(|(c, i)| load_of(c.coefficient).map(|load| cycles[i].harmonics(load)))
        .collect())
}
