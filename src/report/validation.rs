//! The `validate` command's tables: each held-out case's prediction errors, and the pooled
//! errors beside the training residual.

use super::output::{Cell, Table};
use crate::fit::validate::{PooledError, Validation};
use crate::signal::Coefficient;

/// One row per held-out case and coefficient:
/// `fold,case,coefficient,regime,alpha0_deg,alphav_deg,k,c0_err,s1_err,c1_err,s2_err,c2_err,
/// harmonic_rms,loop_rms,loop_range,loop_rms_norm,floor_norm,loop_rms_norm_without_mean,
/// outside_data` (the loop columns empty where the measured loop's floor or range is unknown;
/// `loop_rms_norm_without_mean` is the normalised loop error with the mean's error left out;
/// `outside_data` names the case's conditions outside the span the predicting fit's data
/// cover, separated by `;`, empty when it lies inside), then `fit`: `refit` for the
/// validation's own predictions, `published` for the rows of `validate --published` (the fit
/// file as it stands on the same cases), and `model`, the rows' model family.
pub fn predictions_table(v: &Validation) -> Table {
    let mut t = Table::new(&[
        "fold",
        "case",
        "coefficient",
        "regime",
        "alpha0_deg",
        "alphav_deg",
        "k",
        "c0_err",
        "s1_err",
        "c1_err",
        "s2_err",
        "c2_err",
        "harmonic_rms",
        "loop_rms",
        "loop_range",
        "loop_rms_norm",
        "floor_norm",
        "loop_rms_norm_without_mean",
        "outside_data",
        "fit",
        "model",
    ]);
    t.digits = 5;
    let published = v.published.iter().flat_map(|p| {
        p.predictions
            .iter()
            .map(move |q| (q, "published", p.family))
    });
    let refit = v.predictions.iter().map(|p| (p, "refit", v.family));
    for (p, fit, family) in refit.chain(published) {
        let c = &p.case;
        let mut row: Vec<Cell> = vec![
            p.fold.into(),
            c.label.clone().into(),
            c.coefficient.name().to_string().into(),
            p.regime.name().to_string().into(),
            c.motion.alpha0_rad.to_degrees().into(),
            c.motion.alphav_rad.to_degrees().into(),
            c.motion.reduced_frequency.into(),
        ];
        row.extend(p.harmonic_errors().map(Cell::from));
        row.push(p.harmonic_rms().into());
        row.push(p.loop_rms().into());
        row.push(c.loop_range.into());
        row.push(p.normalized_loop_rms().into());
        row.push(p.normalized_floor().into());
        row.push(p.normalized_loop_rms_without_mean().into());
        let outside: Vec<&str> = p.outside_data.iter().map(|o| o.condition.name()).collect();
        row.push(outside.join(";").into());
        row.push(fit.to_string().into());
        row.push(family.to_string().into());
        t.push(row);
    }
    t
}

/// One row per coefficient and regime (`all` first):
/// `coefficient,regime,cases,prediction_harmonic_rms,training_harmonic_rms,
/// prediction_loop_rms_norm,training_loop_rms_norm,floor_norm,folds,
/// prediction_loop_rms_norm_without_mean,fit,model` (`fit`: `refit`, or `published` for the
/// rows of `validate --published`, whose training columns are empty; `model` the family).
pub fn pooled_table(v: &Validation) -> Table {
    let mut t = Table::new(&[
        "coefficient",
        "regime",
        "cases",
        "prediction_harmonic_rms",
        "training_harmonic_rms",
        "prediction_loop_rms_norm",
        "training_loop_rms_norm",
        "floor_norm",
        "folds",
        "prediction_loop_rms_norm_without_mean",
        "fit",
        "model",
    ]);
    t.digits = 5;
    let training = v.pooled_training();
    for p in v.pooled() {
        let train = training
            .iter()
            .find(|q| q.coefficient == p.coefficient && q.regime == p.regime);
        t.push(vec![
            p.coefficient.name().to_string().into(),
            p.regime.map_or("all", |r| r.name()).to_string().into(),
            p.cases.into(),
            p.harmonic_rms.into(),
            train.map(|q| q.harmonic_rms).into(),
            p.mean_normalized_loop_rms.into(),
            train.and_then(|q| q.mean_normalized_loop_rms).into(),
            p.mean_normalized_floor.into(),
            v.folds.into(),
            p.mean_normalized_loop_rms_without_mean.into(),
            "refit".to_string().into(),
            v.family.to_string().into(),
        ]);
    }
    for p in v.pooled_published() {
        t.push(vec![
            p.coefficient.name().to_string().into(),
            p.regime.map_or("all", |r| r.name()).to_string().into(),
            p.cases.into(),
            p.harmonic_rms.into(),
            None::<f64>.into(),
            p.mean_normalized_loop_rms.into(),
            None::<f64>.into(),
            p.mean_normalized_floor.into(),
            None::<f64>.into(),
            p.mean_normalized_loop_rms_without_mean.into(),
            "published".to_string().into(),
            v.published
                .as_ref()
                .map_or("", |p| p.family)
                .to_string()
                .into(),
        ]);
    }
    t
}

/// One line per fitted coefficient: prediction error beside the training residual.
pub fn summary_lines(v: &Validation) -> Vec<String> {
    let training = v.pooled_training();
    let split = if v.folds > 1 {
        format!("{}-fold", v.folds)
    } else {
        "test-set".to_string()
    };
    v.pooled()
        .iter()
        .filter(|p| p.regime.is_none())
        .map(|p: &PooledError| {
            let train = training
                .iter()
                .find(|q| q.coefficient == p.coefficient && q.regime.is_none());
            let mut line = format!(
                "{}{}: {split} prediction error (c0, s1, c1 rms) {:.4} over {} cases (training residual {})",
                p.coefficient,
                if v.family == "onera" { String::new() } else { format!(" ({})", v.family) },
                p.harmonic_rms,
                p.cases,
                train.map_or("-".into(), |q| format!("{:.4}", q.harmonic_rms))
            );
            if let Some(l) = p.mean_normalized_loop_rms {
                line += &format!(
                    "; loop error / loop range {:.3} (training {}; two-harmonic floor {}; without the mean's error {})",
                    l,
                    train
                        .and_then(|q| q.mean_normalized_loop_rms)
                        .map_or("-".into(), |x| format!("{x:.3}")),
                    p.mean_normalized_floor
                        .map_or("-".into(), |x| format!("{x:.3}")),
                    p.mean_normalized_loop_rms_without_mean
                        .map_or("-".into(), |x| format!("{x:.3}"))
                );
            }
            line
        })
        .chain(outside_data_line(v))
        .chain(published_lines(v))
        .collect()
}

/// One line per coefficient for the published fit's predictions of the same cases.
fn published_lines(v: &Validation) -> Vec<String> {
    let Some(name) = v.published.as_ref().map(|p| &p.name) else {
        return Vec::new();
    };
    v.pooled_published()
        .iter()
        .filter(|p| p.regime.is_none())
        .map(|p| {
            format!(
                "{}: published `{name}` (no refit) on the same cases: error (c0, s1, c1 rms) {:.4} over {} cases; loop error / loop range {}",
                p.coefficient,
                p.harmonic_rms,
                p.cases,
                p.mean_normalized_loop_rms
                    .map_or("-".into(), |x| format!("{x:.3}"))
            )
        })
        .collect()
}

/// How many predictions lie outside the span of their fit's data, by condition: the line
/// that says the model was extrapolated for them; `None` when every one lies inside.
fn outside_data_line(v: &Validation) -> Option<String> {
    use crate::aero::Condition;
    let outside = v.predictions.iter().filter(|p| !p.outside_data.is_empty());
    let n = outside.clone().count();
    if n == 0 {
        return None;
    }
    let by: Vec<String> = [
        Condition::MeanAngle,
        Condition::Amplitude,
        Condition::ReducedFrequency,
        Condition::Mach,
    ]
    .into_iter()
    .filter_map(|c| {
        let m = outside
            .clone()
            .filter(|p| p.outside_data.iter().any(|o| o.condition == c))
            .count();
        (m > 0).then(|| format!("{} {m}", c.name()))
    })
    .collect();
    Some(format!(
        "outside the fitted data: {n} of {} predictions lie outside the span their fit was fitted on, where the model is extrapolated (by condition: {}; column `outside_data`)",
        v.predictions.len(),
        by.join(", ")
    ))
}

/// The measured (two-harmonic series) and predicted loops against α of the best and the worst
/// predicted case of every coefficient validated (by the rms of the c0, s1, c1 errors).
/// The measured loop is drawn from its harmonics; its rms about them is the floor the tables
/// report.
pub fn prediction_loops_figure(v: &Validation) -> crate::error::Result<String> {
    use super::figures::{render_panels, Panel, Series, SeriesStyle};
    use plotters::prelude::SeriesLabelPosition;
    let mut panels = Vec::new();
    for c in [
        crate::signal::Coefficient::Cl,
        crate::signal::Coefficient::Cm,
        crate::signal::Coefficient::Cn,
    ] {
        let mut of: Vec<&crate::fit::validate::CasePrediction> = v
            .predictions
            .iter()
            .filter(|p| p.case.coefficient == c)
            .collect();
        if of.is_empty() {
            continue;
        }
        of.sort_by(|a, b| a.harmonic_rms().total_cmp(&b.harmonic_rms()));
        let picks = if of.len() == 1 {
            vec![("only", of[0])]
        } else {
            vec![("best", of[0]), ("worst", of[of.len() - 1])]
        };
        for (which, p) in picks {
            let case = &p.case;
            let curve = |h: &crate::signal::HarmonicSet| -> Vec<(f64, f64)> {
                (0..=180)
                    .map(|j| {
                        let phi = std::f64::consts::TAU * j as f64 / 180.0;
                        (
                            (case.motion.alpha0_rad + case.motion.alphav_rad * phi.sin())
                                .to_degrees(),
                            h.evaluate(phi),
                        )
                    })
                    .collect()
            };
            panels.push(Panel {
                title: format!(
                    "{which} {c}: case {}, alpha = {:.1} + {:.1} sin, k = {:.3} (error {:.4})",
                    case.label,
                    case.motion.alpha0_rad.to_degrees(),
                    case.motion.alphav_rad.to_degrees(),
                    case.motion.reduced_frequency,
                    p.harmonic_rms()
                ),
                x_label: "angle of attack (deg)".into(),
                y_label: c.name().into(),
                series: vec![
                    Series {
                        name: "measured (two harmonics)".into(),
                        points: curve(&case.harmonics),
                        style: SeriesStyle::Line,
                    },
                    Series {
                        name: "predicted by a fit without it".into(),
                        points: curve(&p.predicted),
                        style: SeriesStyle::Line,
                    },
                ],
                legend: SeriesLabelPosition::UpperLeft,
            });
        }
    }
    render_panels(&panels, 900, 380)
}

/// The prediction error (rms of the c0, s1, c1 errors) of every held-out case against its
/// mean angle and against its reduced frequency, one series per coefficient.
pub fn prediction_errors_figure(v: &Validation) -> crate::error::Result<String> {
    use super::figures::{render_panels, Panel, Series, SeriesStyle};
    use plotters::prelude::SeriesLabelPosition;
    let series = |x: fn(&crate::fit::cases::FitCase) -> f64| -> Vec<Series> {
        [
            crate::signal::Coefficient::Cl,
            crate::signal::Coefficient::Cm,
            crate::signal::Coefficient::Cn,
        ]
        .into_iter()
        .filter_map(|c| {
            let points: Vec<(f64, f64)> = v
                .predictions
                .iter()
                .filter(|p| p.case.coefficient == c)
                .map(|p| (x(&p.case), p.harmonic_rms()))
                .collect();
            (!points.is_empty()).then(|| Series {
                name: c.name().into(),
                points,
                style: SeriesStyle::Markers,
            })
        })
        .collect()
    };
    render_panels(
        &[
            Panel {
                title: "prediction error against mean angle".into(),
                x_label: "mean angle alpha0 (deg)".into(),
                y_label: "rms error of c0, s1, c1".into(),
                series: series(|c| c.motion.alpha0_rad.to_degrees()),
                legend: SeriesLabelPosition::UpperLeft,
            },
            Panel {
                title: "prediction error against reduced frequency".into(),
                x_label: "reduced frequency k".into(),
                y_label: "rms error of c0, s1, c1".into(),
                series: series(|c| c.motion.reduced_frequency),
                legend: SeriesLabelPosition::UpperLeft,
            },
        ],
        900,
        380,
    )
}

/// `validate --mach-groups`: one row per held-out Mach group, coefficient and fit
/// (`single-mach`, then `mach-nodes`): `held_out_mach,mach_min,mach_max,fit,coefficient,
/// cases,prediction_harmonic_rms,prediction_loop_rms_norm,floor_norm`. A group's Mach span is
/// that of its cases.
pub fn mach_group_table(groups: &[f64], fits: [(&str, &Validation); 2]) -> Table {
    let mut t = Table::new(&[
        "held_out_mach",
        "mach_min",
        "mach_max",
        "fit",
        "coefficient",
        "cases",
        "prediction_harmonic_rms",
        "prediction_loop_rms_norm",
        "floor_norm",
    ]);
    t.digits = 5;
    for (g, name, lo, hi, p) in mach_group_errors(groups, fits) {
        t.push(vec![
            groups[g].into(),
            lo.into(),
            hi.into(),
            name.to_string().into(),
            p.coefficient.name().to_string().into(),
            p.cases.into(),
            p.harmonic_rms.into(),
            p.mean_normalized_loop_rms.into(),
            p.mean_normalized_floor.into(),
        ]);
    }
    t
}

/// One line per held-out Mach group and coefficient: both fits' errors side by side.
pub fn mach_group_lines(groups: &[f64], fits: [(&str, &Validation); 2]) -> Vec<String> {
    let rows = mach_group_errors(groups, fits);
    let mut out = Vec::new();
    for (g, name, lo, hi, p) in &rows {
        if *name != fits[0].0 {
            continue;
        }
        let other = rows
            .iter()
            .find(|r| r.0 == *g && r.1 == fits[1].0 && r.4.coefficient == p.coefficient);
        let loops = |e: &PooledError| {
            e.mean_normalized_loop_rms
                .map_or("-".into(), |x| format!("{x:.3}"))
        };
        out.push(format!(
            "held-out Mach group {} (M {lo:.3}-{hi:.3}), {}: {} cases; harmonic error {} {:.4}, {} {}; loop error / range {} {}, {} {}",
            groups[*g],
            p.coefficient.name(),
            p.cases,
            name,
            p.harmonic_rms,
            fits[1].0,
            other.map_or("-".into(), |o| format!("{:.4}", o.4.harmonic_rms)),
            name,
            loops(p),
            fits[1].0,
            other.map_or("-".into(), |o| loops(&o.4)),
        ));
    }
    out
}

/// The pooled prediction errors of each held-out group (its index the fold), fit and
/// coefficient, with the group's Mach span.
fn mach_group_errors<'a>(
    groups: &[f64],
    fits: [(&'a str, &Validation); 2],
) -> Vec<(usize, &'a str, f64, f64, PooledError)> {
    let mut out = Vec::new();
    for g in 0..groups.len() {
        for (name, v) in fits {
            let held: Vec<_> = v
                .predictions
                .iter()
                .filter(|p| p.fold == g)
                .cloned()
                .collect();
            let (lo, hi) = held
                .iter()
                .filter_map(|p| p.case.flow.mach)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), m| {
                    (lo.min(m), hi.max(m))
                });
            for c in [Coefficient::Cl, Coefficient::Cm, Coefficient::Cn] {
                if let Some(p) = crate::fit::validate::pool(&held, c, None) {
                    out.push((g, name, lo, hi, p));
                }
            }
        }
    }
    out
}
