//! The uncertainty a fit leaves: the Gaussian of each fitted coefficient's parameters (mean
//! and covariance from the fit's Jacobian, as the fit file's provenance records them), and
//! parameter sets drawn from it to propagate into any result (the flutter boundary's band).
//!
//! A fit file written by `stallfit fit` or the pipeline records, for the lift and the moment
//! (and the normal force), every free parameter's value and standard error (degrees for
//! angles) and the correlation matrix of the free parameters in `correlation_order`. Lift and
//! moment are fitted apart, so they are independent. The published sets record none: they
//! have no uncertainty to propagate.

use super::dynamic::{
    curve_with_negative_stall, linear_of_vector, parabolas_of_vector, parameter_vector,
    FitParameter,
};
use crate::aero::{FitTable, MomentR};
use crate::error::{invalid, Result};
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};

/// Which section of a fit file a Gaussian belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Section {
    /// `[lift]`.
    Lift,
    /// `[moment]`.
    Moment,
}

impl Section {
    /// The section's key in the fit file and its provenance.
    pub fn key(self) -> &'static str {
        match self {
            Section::Lift => "lift",
            Section::Moment => "moment",
        }
    }
}

/// The Gaussian of one section's free parameters, in the fit file's units (degrees for
/// angles).
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterGaussian {
    /// The section.
    pub section: Section,
    /// Parameter names (the fit's `PARAMETER_NAMES`), in the order of the mean.
    pub names: Vec<String>,
    /// Fitted values.
    pub mean: Vec<f64>,
    /// Covariance, row-major `names.len()²`.
    pub covariance: Vec<f64>,
}

/// The Gaussians a fit file records, one per fitted section (empty for a published set).
pub fn parameter_gaussians(fit: &FitTable) -> Result<Vec<ParameterGaussian>> {
    let Some(details) = &fit.provenance.details else {
        return Ok(Vec::new());
    };
    let mut out = Vec::new();
    for section in [Section::Lift, Section::Moment] {
        let Some(t) = details.get(section.key()).and_then(|v| v.as_table()) else {
            continue;
        };
        let (Some(order), Some(corr), Some(params)) = (
            t.get("correlation_order").and_then(|v| v.as_array()),
            t.get("correlation").and_then(|v| v.as_array()),
            t.get("parameters").and_then(|v| v.as_table()),
        ) else {
            continue;
        };
        let names: Vec<String> = order
            .iter()
            .filter_map(|v| v.as_str().map(str::to_string))
            .collect();
        let n = names.len();
        let what = |name: &str| format!("provenance.details.{}.{name}", section.key());
        let mut mean = Vec::with_capacity(n);
        let mut se = Vec::with_capacity(n);
        for name in &names {
            let p = params.get(name).and_then(|v| v.as_table());
            let get = |k: &str| p.and_then(|p| p.get(k)).and_then(|v| v.as_float());
            match (get("value"), get("standard_error")) {
                (Some(v), Some(s)) if v.is_finite() && s.is_finite() && s >= 0.0 => {
                    mean.push(v);
                    se.push(s);
                }
                _ => {
                    return Err(invalid(
                        &what(&format!("parameters.{name}")),
                        f64::NAN,
                        "a free parameter needs a finite value and standard error",
                    ))
                }
            }
        }
        if corr.len() != n {
            return Err(invalid(
                &what("correlation"),
                corr.len() as f64,
                &format!("needs {n} rows, one per entry of correlation_order"),
            ));
        }
        let mut covariance = vec![0.0; n * n];
        for (i, row) in corr.iter().enumerate() {
            let row = row.as_array().filter(|r| r.len() == n).ok_or_else(|| {
                invalid(
                    &what("correlation"),
                    i as f64,
                    &format!("row {i} needs {n} numbers"),
                )
            })?;
            for (j, c) in row.iter().enumerate() {
                let c = c.as_float().filter(|c| c.is_finite()).unwrap_or(0.0);
                covariance[i * n + j] = c * se[i] * se[j];
            }
        }
        out.push(ParameterGaussian {
            section,
            names,
            mean,
            covariance,
        });
    }
    Ok(out)
}

/// Sets parameter `name` (fit-file units: degrees for angles) of `section` in `table`,
/// through the fit's parameter vector (the moment's r values only when it has its own).
fn set_in_table(t: &mut FitTable, section: Section, name: &str, v: f64) {
    let Some(parameter) = FitParameter::from_name(name) else {
        return;
    };
    let i = parameter.index();
    let value = if parameter.is_angle() {
        v.to_radians()
    } else {
        v
    };
    match section {
        Section::Lift => {
            let mut p = parameter_vector(
                &t.lift.static_curve(),
                &t.lift.r_parabolas,
                &t.lift.linear(),
            );
            p[i] = value;
            let side = t.lift.static_curve().negative_stall;
            t.lift
                .set_static_curve(&curve_with_negative_stall(&p, side.as_ref()));
            t.lift.set_linear(&linear_of_vector(&p));
            t.lift.r_parabolas = parabolas_of_vector(&p, t.lift.r_parabolas.r3_form);
        }
        Section::Moment => {
            let r = match t.moment.r_parabolas {
                MomentR::Own(r) => r,
                MomentR::SameAsLift => t.lift.r_parabolas,
            };
            let mut p = parameter_vector(&t.moment.static_curve(), &r, &t.moment.linear());
            p[i] = value;
            let side = t.moment.static_curve().negative_stall;
            t.moment
                .set_static_curve(&curve_with_negative_stall(&p, side.as_ref()));
            t.moment.set_linear(&linear_of_vector(&p));
            if let MomentR::Own(_) = t.moment.r_parabolas {
                t.moment.r_parabolas = MomentR::Own(parabolas_of_vector(&p, r.r3_form));
            }
        }
    }
}

/// `fit` with parameter `name` of `section` set to `value` (fit-file units: degrees for
/// angles), for derivatives of a result with respect to one parameter.
pub fn with_parameter(fit: &FitTable, section: Section, name: &str, value: f64) -> FitTable {
    let mut t = fit.clone();
    set_in_table(&mut t, section, name, value);
    if section == Section::Lift && moment_breaks_with_lift(fit) {
        t.moment.stall_angle_deg = t.lift.stall_angle_deg;
    }
    t
}

/// Whether the fit's moment breaks at the lift's stall angle (Appendix B), so that a change
/// of the lift's stall angle moves the moment's: not where the moment has one of its own
/// (`fit --moment-stall auto`).
fn moment_breaks_with_lift(fit: &FitTable) -> bool {
    // To rounding: a refit carries the lift's angle to the moment through radians and back.
    (fit.moment.stall_angle_deg - fit.lift.stall_angle_deg).abs() < 1e-9
}

/// Why the covariance a fit file records measures nothing, where it does not: a section
/// whose recorded verdict is failed, or whose Jacobian was singular. `None` for a fit whose
/// covariance can be sampled (or that records none).
pub fn covariance_refusal(fit: &FitTable) -> Option<String> {
    let (section, verdict, reasons) = fit
        .recorded_verdicts()
        .into_iter()
        .find(|(_, v, r)| v == "failed" || r.iter().any(|r| r.contains("singular")))?;
    Some(format!(
        "the fit `{}` records its {section} verdict as {verdict} ({}): its covariance is no \
         measure of the parameters' uncertainty, so there is nothing to sample (refit with more \
         cases, or fewer free parameters)",
        fit.name,
        reasons.join("; ")
    ))
}

/// `n` fit tables drawn from the fit's Gaussians (seeded: the same seed gives the same draws),
/// without the fit's provenance details.
/// A draw outside the fit file's physical ranges is drawn again (at most 20 times, then the
/// mean is kept), so every table is a valid model. Errors when the fit records no covariance.
pub fn draw_fit_tables(fit: &FitTable, n: usize, seed: u64) -> Result<Vec<FitTable>> {
    if let Some(reason) = covariance_refusal(fit) {
        return Err(invalid("samples", n as f64, &reason));
    }
    let gaussians = parameter_gaussians(fit)?;
    if gaussians.is_empty() {
        return Err(invalid(
            "samples",
            n as f64,
            &format!(
                "the fit `{}` records no covariance (a published set): there is no uncertainty to propagate",
                fit.name
            ),
        ));
    }
    // Cholesky factors of each covariance (a semi-definite one gets a tiny diagonal).
    let factors: Vec<faer::Mat<f64>> = gaussians
        .iter()
        .map(|g| {
            let k = g.names.len();
            let scale = (0..k).map(|i| g.covariance[i * k + i]).fold(0.0, f64::max);
            let m = faer::Mat::<f64>::from_fn(k, k, |i, j| {
                g.covariance[i * k + j] + if i == j { 1e-12 * scale } else { 0.0 }
            });
            m.llt(faer::Side::Lower)
                .map(|l| l.L().to_owned())
                .map_err(|_| {
                    invalid(
                        &format!("provenance.details.{}.correlation", g.section.key()),
                        f64::NAN,
                        "the covariance is not positive semi-definite",
                    )
                })
        })
        .collect::<Result<_>>()?;
    let tied = moment_breaks_with_lift(fit);
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    // The draws carry the parameters, not the fit's provenance details (the memory of a
    // thousand draws is then a thousand parameter tables).
    let mut base = fit.clone();
    base.provenance.details = None;
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        let mut table = base.clone();
        for _ in 0..=20 {
            let mut t = base.clone();
            for (g, l) in gaussians.iter().zip(&factors) {
                let k = g.names.len();
                let z: Vec<f64> = (0..k).map(|_| StandardNormal.sample(&mut rng)).collect();
                let values: Vec<f64> = (0..k)
                    .map(|i| g.mean[i] + (0..=i).map(|j| l[(i, j)] * z[j]).sum::<f64>())
                    .collect();
                for (name, v) in g.names.iter().zip(values) {
                    set_in_table(&mut t, g.section, name, v);
                }
            }
            // The moment breaks where the lift does, unless it has a stall angle of its own.
            if tied {
                t.moment.stall_angle_deg = t.lift.stall_angle_deg;
            }
            for (m, l) in t
                .moment
                .further_break_points
                .iter_mut()
                .zip(&t.lift.further_break_points)
            {
                m.angle_deg = l.angle_deg;
            }
            if t.validate().is_ok() {
                table = t;
                break;
            }
        }
        out.push(table);
    }
    Ok(out)
}

/// The `q`-quantile (0 to 1) of `values` by linear interpolation between order statistics
/// (NaN for none).
pub fn quantile(values: &[f64], q: f64) -> f64 {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let pos = q.clamp(0.0, 1.0) * (v.len() - 1) as f64;
    let (lo, hi) = (pos.floor() as usize, pos.ceil() as usize);
    v[lo] + (v[hi] - v[lo]) * (pos - lo as f64)
}
