//! The `fit` command's summary: every parameter with its uncertainty, per coefficient.

use super::output::{Cell, Table};
use crate::fit::refit::Refit;

/// `coefficient,parameter,value,standard_error,relative_standard_error,free,identified,status`
/// (status: fixed, identified, poorly determined, at a bound),
/// then the rms residuals before and after and the Jacobian's condition number as rows with
/// parameter `rms_before`, `rms_after`, `condition_number`, and, for a fit with a Gaussian
/// prior, the harmonic error it was weighed by (`prior_harmonic_error`).
pub fn fit_summary_table(r: &Refit) -> Table {
    let mut t = Table::new(&[
        "coefficient",
        "parameter",
        "value",
        "standard_error",
        "relative_standard_error",
        "free",
        "identified",
        "status",
    ]);
    let no_breaks = Vec::new();
    let negative = [
        &r.table.lift.negative_break_points,
        &r.table.moment.negative_break_points,
        r.table
            .normal
            .as_ref()
            .map_or(&no_breaks, |n| &n.negative_break_points),
    ];
    for (f, negative) in [&r.lift, &r.moment, &r.normal].into_iter().zip(negative) {
        let Some(f) = f else { continue };
        // A negative stall of its own (from the polar or the prior) is held through the
        // dynamic fit: listed as fixed, angles in degrees like alpha1.
        let held = negative.iter().enumerate().flat_map(|(j, b)| {
            [
                (format!("negative_alpha{}", j + 1), b.angle_deg),
                (format!("negative_b{}", j + 1), b.slope_per_rad),
            ]
        });
        let held: Vec<crate::fit::outcome::FittedParameter> = held
            .map(|(name, value)| crate::fit::outcome::FittedParameter::held(&name, value))
            .collect();
        for p in f.parameters.iter().chain(&held) {
            t.push(vec![
                f.coefficient.name().into(),
                p.name.clone().into(),
                p.value.into(),
                if p.free {
                    p.standard_error.into()
                } else {
                    Cell::Empty
                },
                if p.free {
                    p.relative_standard_error.into()
                } else {
                    Cell::Empty
                },
                p.free.to_string().into(),
                p.identified.to_string().into(),
                p.status.name().into(),
            ]);
        }
        let prior = f.prior_harmonic_error.map(|e| ("prior_harmonic_error", e));
        for (name, v) in [
            ("rms_before", f.rms_before),
            ("rms_after", f.rms_after),
            ("condition_number", f.condition_number),
        ]
        .into_iter()
        .chain(prior)
        {
            t.push(vec![
                f.coefficient.name().into(),
                name.into(),
                v.into(),
                Cell::Empty,
                Cell::Empty,
                Cell::Empty,
                Cell::Empty,
                Cell::Empty,
            ]);
        }
    }
    t
}

/// The fit's verdict per coefficient in words, one line each (`cl: good`, `cm: poorly
/// determined: r12 not identified (relative standard error 3.20); ...`).
pub fn verdict_lines(r: &crate::fit::refit::Refit) -> Vec<String> {
    [&r.lift, &r.moment, &r.normal]
        .into_iter()
        .flatten()
        .map(|f| {
            let v = f.verdict();
            if v.reasons().is_empty() {
                format!("{}: {}", f.coefficient, v.name())
            } else {
                format!(
                    "{}: {}: {}",
                    f.coefficient,
                    v.name(),
                    v.reasons().join("; ")
                )
            }
        })
        .collect()
}

/// The coefficients (`cl`, `cm`, `cn`) whose fit's verdict is failed.
pub fn failed_sections(r: &crate::fit::refit::Refit) -> Vec<String> {
    [&r.lift, &r.moment, &r.normal]
        .into_iter()
        .flatten()
        .filter(|f| matches!(f.verdict(), crate::fit::outcome::FitVerdict::Failed(_)))
        .map(|f| f.coefficient.to_string())
        .collect()
}

/// The fit cases as the fit command reads them back (`case,coefficient,alpha0_deg,...`).
pub fn fit_cases_table(cases: &[crate::fit::cases::FitCase]) -> Table {
    let mut columns = vec!["case"];
    columns.extend(crate::fit::cases::FIT_CASE_COLUMNS);
    let mut t = Table::new(&columns);
    for c in cases {
        let mut row = vec![
            c.label.clone().into(),
            c.coefficient.name().into(),
            c.motion.alpha0_rad.to_degrees().into(),
            c.motion.alphav_rad.to_degrees().into(),
            c.motion.reduced_frequency.into(),
        ];
        row.extend(c.harmonics.to_array().map(Into::into));
        t.push(row);
    }
    t
}

/// A Beddoes-Leishman fit's free parameters
/// (`parameter,value,standard_error,relative_standard_error,prior`, angles in degrees), then
/// the rows `rms_before` and `rms_after` of the weighted residuals.
pub fn bl_fit_summary_table(o: &crate::fit::beddoes_leishman::BlFitOutcome) -> Table {
    use crate::aero::beddoes_leishman::{fit_file::file_key, BlParameters, Unit};
    let mut t = Table::new(&[
        "parameter",
        "value",
        "standard_error",
        "relative_standard_error",
        "prior",
    ]);
    for p in &o.parameters {
        let unit = BlParameters::unit_of(&p.name).unwrap_or(Unit::Plain);
        let show = |v: f64| unit.to_file(v);
        t.push(vec![
            file_key(&p.name, unit).into(),
            show(p.value).into(),
            p.standard_error.map(|e| show(e).abs()).into(),
            p.standard_error
                .map(|e| (e / p.value).abs())
                .filter(|r| r.is_finite())
                .into(),
            show(p.prior).into(),
        ]);
    }
    for (name, v) in [("rms_before", o.rms_before), ("rms_after", o.rms_after)] {
        t.push(vec![
            name.to_string().into(),
            v.into(),
            None::<f64>.into(),
            None::<f64>.into(),
            None::<f64>.into(),
        ]);
    }
    t
}
