//! The whole fit of an airfoil: static curve from a polar (optional), then the dynamic fit of
//! each coefficient present in the harmonics, assembled into a fit file with provenance.

use super::cases::FitCase;
use super::dynamic::{
    fit_dynamic, parameter_vector, DynamicFit, DynamicFitSettings, ZERO_ANGLE_INDEX,
};
use super::polar::Polar;
use super::settings::{FitParameter, HingeCount};
use super::static_fit::{fit_static_curve_with, StaticFit, StaticFitOptions};
use crate::aero::{FitTable, MomentR, Provenance, RMode, StaticCurve};
use crate::error::{Error, Result};
use crate::signal::Coefficient;
use sha2::{Digest, Sha256};

/// An input file named in the provenance, with its SHA-256.
#[derive(Debug, Clone, PartialEq)]
pub struct InputFile {
    /// Path as given.
    pub path: String,
    /// Hex SHA-256 of its bytes.
    pub sha256: String,
}

impl InputFile {
    /// Names `path` and hashes `bytes`.
    pub fn new(path: &str, bytes: &[u8]) -> Self {
        let digest = Sha256::digest(bytes);
        Self {
            path: path.to_string(),
            sha256: digest.iter().map(|b| format!("{b:02x}")).collect(),
        }
    }

    /// The fit file's record of it (`path`, `sha256`).
    fn to_toml(&self) -> toml::Value {
        let mut t = toml::Table::new();
        t.insert("path".into(), self.path.clone().into());
        t.insert("sha256".into(), self.sha256.clone().into());
        t.into()
    }
}

/// Everything a refit produced.
#[derive(Debug, Clone, PartialEq)]
pub struct Refit {
    /// The new fit file.
    pub table: FitTable,
    /// Static fit of the lift curve, when a polar was given.
    pub static_lift: Option<StaticFit>,
    /// Static fit of the moment curve (at the lift's stall angle), when the polar has cm.
    pub static_moment: Option<StaticFit>,
    /// Dynamic fit of the lift, when the harmonics have cl rows.
    pub lift: Option<DynamicFit>,
    /// Dynamic fit of the moment, when the harmonics have cm rows.
    pub moment: Option<DynamicFit>,
    /// Dynamic fit of the normal force, when the harmonics have cn rows.
    pub normal: Option<DynamicFit>,
    /// The hinge counts tried for the lift's static curve, with their BIC (empty when the
    /// count was not chosen: the prior's, or a static curve held).
    pub lift_hinges: Vec<super::hinges::HingeTrial>,
}

/// The span of the cases' conditions (Mach and Reynolds numbers only where every case has
/// them).
pub fn data_range(cases: &[FitCase]) -> Option<crate::aero::DataRange> {
    if cases.is_empty() {
        return None;
    }
    let span = |v: Vec<f64>| -> [f64; 2] {
        v.iter()
            .fold([f64::INFINITY, f64::NEG_INFINITY], |[lo, hi], x| {
                [lo.min(*x), hi.max(*x)]
            })
    };
    let all = |f: &dyn Fn(&FitCase) -> Option<f64>| -> Option<[f64; 2]> {
        let v: Option<Vec<f64>> = cases.iter().map(f).collect();
        v.map(span)
    };
    Some(crate::aero::DataRange {
        reduced_frequency: span(cases.iter().map(|c| c.motion.reduced_frequency).collect()),
        max_angle_deg: span(
            cases
                .iter()
                .map(|c| (c.motion.alpha0_rad + c.motion.alphav_rad).to_degrees())
                .collect(),
        ),
        mach: all(&|c| c.flow.mach),
        reynolds: all(&|c| c.flow.reynolds),
    })
}

fn curve_of<R>(s: &crate::aero::ForceSection<R>) -> StaticCurve {
    s.static_curve()
}

/// Hinge counts tried, as a TOML array of `{hinges, bic, rms}` (absent where not known).
fn trials_toml(trials: &[super::hinges::HingeTrial]) -> toml::Value {
    trials
        .iter()
        .map(|h| {
            let mut e = toml::Table::new();
            e.insert("hinges".into(), (h.hinges as i64).into());
            if let Some(b) = h.bic {
                e.insert("bic".into(), b.into());
            }
            if h.rms.is_finite() {
                e.insert("rms".into(), h.rms.into());
            }
            toml::Value::from(e)
        })
        .collect::<Vec<_>>()
        .into()
}

fn fit_details(f: &DynamicFit) -> toml::Table {
    let mut t = toml::Table::new();
    let mut params = toml::Table::new();
    for p in &f.parameters {
        let mut e = toml::Table::new();
        e.insert("value".into(), p.value.into());
        e.insert("free".into(), p.free.into());
        if p.free {
            e.insert("standard_error".into(), p.standard_error.into());
            e.insert(
                "relative_standard_error".into(),
                p.relative_standard_error.into(),
            );
            e.insert("identified".into(), p.identified.into());
            e.insert("status".into(), p.status.name().into());
        }
        params.insert(p.name.clone(), e.into());
    }
    t.insert("parameters".into(), params.into());
    let verdict = f.verdict();
    t.insert("verdict".into(), verdict.name().into());
    if !verdict.reasons().is_empty() {
        t.insert("verdict_reasons".into(), verdict.reasons().to_vec().into());
    }
    t.insert("condition_number".into(), f.condition_number.into());
    t.insert("rms_residual_before".into(), f.rms_before.into());
    t.insert("rms_residual_after".into(), f.rms_after.into());
    t.insert("stopping_reason".into(), f.stopping_reason.name().into());
    t.insert("iterations".into(), (f.iterations as i64).into());
    t.insert("starts_run".into(), (f.starts.0 as i64).into());
    t.insert("starts_reaching_best".into(), (f.starts.1 as i64).into());
    if f.failed_starts > 0 {
        t.insert("starts_failed".into(), (f.failed_starts as i64).into());
    }
    if let Some(e) = f.prior_harmonic_error {
        t.insert("prior_harmonic_error".into(), e.into());
    }
    let free: Vec<toml::Value> = f.free.iter().map(|p| p.name().into()).collect();
    t.insert("correlation_order".into(), free.into());
    let corr: Vec<toml::Value> = f
        .correlation
        .iter()
        .map(|row| toml::Value::Array(row.iter().map(|x| (*x).into()).collect()))
        .collect();
    t.insert("correlation".into(), corr.into());
    let mut res = toml::Table::new();
    for c in &f.residuals {
        let mut e = toml::Table::new();
        e.insert(
            "before".into(),
            c.before
                .to_array()
                .iter()
                .map(|x| toml::Value::from(*x))
                .collect::<Vec<_>>()
                .into(),
        );
        e.insert(
            "after".into(),
            c.after
                .to_array()
                .iter()
                .map(|x| toml::Value::from(*x))
                .collect::<Vec<_>>()
                .into(),
        );
        res.insert(c.label.clone(), e.into());
    }
    t.insert("residuals_c0_s1_c1_s2_c2".into(), res.into());
    t
}

/// Name of a refitted table until [`Refit::with_provenance`] names it.
pub const REFIT_NAME: &str = "refit";

/// Refits `prior` to the cases (and the polar, if given). The lift's free parameters are
/// `settings.free`. When a polar is given its static curve is fitted first, then held,
/// refitted from, or fitted to the polar and the loops together, as `settings.static_curve`
/// says (joint by default). The moment breaks at the lift's stall angle (docs/ERRATA.md),
/// `alpha1` never free for it, and takes the lift's r values or its own r-parabolas, with or
/// without further breaks of its own, whichever form has the lowest BIC; a normal-force
/// section is fitted like the lift when the cases have `cn` rows.
///
/// The table is named [`REFIT_NAME`] and records no input files; a fit file that is to say
/// where it came from takes [`Refit::with_provenance`].
///
/// ```
/// use stallfit::prelude::*;
///
/// // The thesis's twelve measured harmonic sets (Table 7, experimental rows).
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/data/chen1993/table7_experimental.csv");
/// let cases = stallfit::fit::cases::read_fit_cases(path.as_ref())?;
/// let prior = FitTable::chen1993_table5();
/// let fitted = refit(&prior, &cases, None, &DynamicFitSettings::default())?;
/// let lift = fitted.lift.as_ref().expect("the cases have C_L rows");
/// // The fit starts from the published set and cannot end worse than it.
/// assert!(lift.rms_after <= lift.rms_before);
/// # Ok::<(), stallfit::Error>(())
/// ```
pub fn refit(
    prior: &FitTable,
    cases: &[FitCase],
    polar: Option<&Polar>,
    settings: &DynamicFitSettings,
) -> Result<Refit> {
    let mut table = prior.clone();
    let (mut static_lift, mut static_moment) = (None, None);
    if let Some(polar) = polar {
        let col = |coefficient: Coefficient| {
            polar
                .coefficients
                .iter()
                .find(|(c, _)| c == coefficient.name())
                .map(|(_, v)| v)
        };
        if let Some(cl) = col(Coefficient::Cl) {
            // The polar chooses the lift curve's hinges (the loops then keep its count).
            let hinges = match settings.hinges {
                HingeCount::Prior => HingeCount::Fixed(table.lift.static_curve().hinge_count()),
                h => h,
            };
            let f = fit_static_curve_with(
                &polar.alpha_rad,
                cl,
                &StaticFitOptions {
                    break_angles: None,
                    hinges,
                    min_slope: Some(0.01),
                    negative_side: super::static_fit::NegativeSide::Searched,
                },
            )?;
            super::polar::check_lift_polar(polar, &f)?;
            table.lift.set_static_curve(&f.curve);
            static_lift = Some(f);
        }
        if let Some(cm) = col(Coefficient::Cm) {
            // The moment breaks where the lift does, on both sides.
            let lift_curve = table.lift.static_curve();
            let angles: Vec<f64> = lift_curve.hinges().map(|h| h.0).collect();
            let negative_side = if lift_curve.negative_stall.is_some() {
                super::static_fit::NegativeSide::Held(
                    lift_curve.negative_hinges().map(|h| h.0).collect(),
                )
            } else {
                super::static_fit::NegativeSide::Mirrored
            };
            let f = fit_static_curve_with(
                &polar.alpha_rad,
                cm,
                &StaticFitOptions {
                    break_angles: Some(angles),
                    hinges: HingeCount::Prior,
                    min_slope: None,
                    negative_side,
                },
            )?;
            table.moment.set_static_curve(&f.curve);
            static_moment = Some(f);
        }
    }
    let of = |c: Coefficient| -> Vec<FitCase> {
        cases
            .iter()
            .filter(|x| x.coefficient == c)
            .cloned()
            .collect()
    };
    let (cl_cases, cm_cases, cn_cases) = (
        of(Coefficient::Cl),
        of(Coefficient::Cm),
        of(Coefficient::Cn),
    );
    if let Some(other) = cases.iter().find(|c| !c.coefficient.is_fitted()) {
        return Err(Error::Data {
            path: "the fit input".into(),
            line: other.line,
            column: Some("coefficient".into()),
            message: format!(
                "`{}` rows cannot be fitted: the ONERA fit has lift (cl), moment (cm) and \
                 normal-force (cn) sections; leave the {} rows out of the fit input",
                other.coefficient, other.coefficient
            ),
        });
    }
    let mut lift_settings = settings.clone();
    // One rule for every caller: a polar's static curve is held unless the settings ask for
    // it to be refitted.
    let held = settings.polar_curve == super::dynamic::PolarCurve::Held;
    if static_lift.is_some() && held {
        lift_settings.free.retain(|p| p.is_r());
    }
    // Jointly: the polar's standard errors are the widths of the lift curve's prior (each in
    // the parameter vector's units), so the polar weighs as its data do. The loops keep the
    // polar's hinge count.
    if static_lift.is_some() {
        lift_settings.hinges = HingeCount::Prior;
    }
    if let (Some(f), super::dynamic::PolarCurve::Joint { weight }) =
        (&static_lift, settings.polar_curve)
    {
        if let Some(g) = lift_settings.prior.as_mut() {
            let scale = 1.0 / weight.max(1e-12).sqrt();
            for &(i, se) in &f.parameter_errors {
                g.absolute_widths[i] = Some(se * scale);
            }
        }
    }
    // A negative stall of its own (from the prior or the polar) is held through the fit.
    lift_settings.negative_stall = curve_of(&table.lift).negative_stall;
    let mut lift_hinges = Vec::new();
    let lift = if cl_cases.is_empty() {
        None
    } else {
        let prior_v = parameter_vector(&curve_of(&table.lift), &table.lift.r_parabolas);
        let (f, trials) = super::hinges::fit_with_hinges(
            &cl_cases,
            prior.model().lift.linear,
            table.lift.r_parabolas.r3_form,
            prior_v,
            &lift_settings,
        )?;
        lift_hinges = trials;
        table
            .lift
            .set_static_curve(&super::dynamic::curve_with_negative_stall(
                &f.vector,
                lift_settings.negative_stall.as_ref(),
            ));
        table.lift.r_parabolas =
            super::dynamic::parabolas_of_vector(&f.vector, table.lift.r_parabolas.r3_form);
        Some(f)
    };
    // The normal force: the lift's equations and linear coefficients, its own static curve
    // and r-parabolas, started from the prior's normal section or else the lift's.
    let normal = if cn_cases.is_empty() {
        None
    } else {
        let mut section = prior.normal.clone().unwrap_or_else(|| prior.lift.clone());
        let prior_v = parameter_vector(&section.static_curve(), &section.r_parabolas);
        let mut ns = settings.clone();
        ns.negative_stall = section.static_curve().negative_stall;
        // Its static curve is not the polar's lift curve: refitted whenever the loops can.
        ns.free.retain(|p| !p.is_further_hinge());
        let (f, _) = super::hinges::fit_with_hinges(
            &cn_cases,
            prior.model().lift.linear,
            section.r_parabolas.r3_form,
            prior_v,
            &ns,
        )?;
        section.set_static_curve(&super::dynamic::curve_with_negative_stall(
            &f.vector,
            ns.negative_stall.as_ref(),
        ));
        section.r_parabolas =
            super::dynamic::parabolas_of_vector(&f.vector, section.r_parabolas.r3_form);
        table.normal = Some(section);
        Some((f, ns))
    };
    // The moment keeps the lift's stall angle.
    table.moment.stall_angle_deg = table.lift.stall_angle_deg;
    let moment = if cm_cases.is_empty() {
        None
    } else {
        let r_start = match table.moment.r_parabolas {
            MomentR::SameAsLift => table.lift.r_parabolas,
            MomentR::Own(p) => p,
        };
        // The moment's curve breaks where the lift's does: its further hinges take the lift's
        // angles (held) with slopes of their own (fitted with its curve).
        let mut moment_curve = curve_of(&table.moment);
        let lift_curve = curve_of(&table.lift);
        for (m, l) in moment_curve
            .further_hinges
            .iter_mut()
            .zip(&lift_curve.further_hinges)
        {
            m.angle_rad = l.angle_rad;
            if l.slope_per_rad == 0.0 {
                m.slope_per_rad = 0.0;
            } else if m.slope_per_rad == 0.0 {
                m.slope_per_rad = -moment_curve.post_stall_slope_per_rad.abs().max(0.01) / 3.0;
            }
        }
        let prior_v = parameter_vector(&moment_curve, &r_start);
        let mut ms = settings.clone();
        ms.negative_stall = moment_curve.negative_stall;
        ms.free
            .retain(|&p| p != FitParameter::Alpha1 && !p.is_further_hinge());
        // The moment's static slope (the aerodynamic centre's offset from the quarter chord)
        // goes with its camber constant: both free by default where the cases have two mean
        // angles at least 1 deg apart (at one mean angle a slope and a constant are one
        // number), held at the prior's by the Gaussian prior where the data do not determine
        // them.
        let (lo, hi) = cm_cases
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), c| {
                (l.min(c.motion.alpha0_rad), h.max(c.motion.alpha0_rad))
            });
        let two_angles = (hi - lo).to_degrees() >= 1.0;
        if two_angles
            && ms.free.contains(&FitParameter::Cz0)
            && !ms.free.contains(&FitParameter::A0)
        {
            ms.free.insert(0, FitParameter::A0);
        }
        ms.lower[ZERO_ANGLE_INDEX] = -crate::aero::ZERO_ANGLE_MOMENT_LIMIT;
        ms.upper[ZERO_ANGLE_INDEX] = crate::aero::ZERO_ANGLE_MOMENT_LIMIT;
        if ms.free.contains(&FitParameter::B1) {
            for j in 1..lift_curve.hinge_count() {
                ms.free.push(FitParameter::hinge_slope(j));
            }
        }
        if static_moment.is_some() && held {
            ms.free.retain(|p| p.is_r());
        }
        // The moment's slope may be of either sign and small.
        ms.lower[FitParameter::A0.index()] = -20.0;
        let linear = prior.model().moment.linear;
        // Appendix B: the moment takes the lift's r values (at the lift's mean deviation)
        // unless the data determine its own, and it breaks where the lift does, with a slope
        // change of its own at each further break unless the data do not call for one: of the
        // four fits (own or lift's r values, with or without the further breaks' slopes) the
        // one of lowest BIC is kept.
        let mut candidates: Vec<(bool, [f64; super::dynamic::PARAMETERS], DynamicFitSettings)> =
            Vec::new();
        let further: Vec<FitParameter> = (1..lift_curve.hinge_count())
            .map(FitParameter::hinge_slope)
            .collect();
        for own_r in [true, false] {
            for breaks in [true, false] {
                if !breaks && further.is_empty() {
                    continue;
                }
                let mut s = ms.clone();
                let mut v = prior_v;
                if !own_r {
                    s.free.retain(|p| !p.is_r());
                    s.r_from = Some(super::settings::RSource {
                        parabolas: table.lift.r_parabolas,
                        curve: table.lift.static_curve(),
                    });
                }
                if !breaks {
                    s.free.retain(|i| !further.contains(i));
                    for p in &further {
                        v[p.index()] = 0.0;
                    }
                }
                if !s.free.is_empty() {
                    candidates.push((own_r, v, s));
                }
            }
        }
        let bic = |f: &DynamicFit, p: usize| {
            let n = 5.0 * cm_cases.len() as f64;
            n * (f.rms_after.powi(2).max(1e-300)).ln() + p as f64 * n.ln()
        };
        let mut best: Option<(f64, bool, DynamicFit, DynamicFitSettings)> = None;
        for (own_r, v, s) in candidates {
            let f = fit_dynamic(&cm_cases, linear, r_start.r3_form, v, &s)?;
            let b = bic(&f, s.free.len());
            if best.as_ref().is_none_or(|(bb, ..)| b < *bb) {
                best = Some((b, own_r, f, s));
            }
        }
        let Some((_, use_own, f, used)) = best else {
            return Err(crate::error::invalid(
                "free",
                0.0,
                "the moment has no free parameter",
            ));
        };
        table
            .moment
            .set_static_curve(&super::dynamic::curve_with_negative_stall(
                &f.vector,
                used.negative_stall.as_ref(),
            ));
        table.moment.r_parabolas = if use_own {
            MomentR::Own(super::dynamic::parabolas_of_vector(
                &f.vector,
                r_start.r3_form,
            ))
        } else {
            MomentR::SameAsLift
        };
        Some((f, used))
    };
    let mut details = toml::Table::new();
    // The input files are recorded by `Refit::with_provenance`.
    details.insert("inputs".into(), toml::Value::Array(Vec::new()));
    let mut set = toml::Table::new();
    set.insert(
        "free".into(),
        settings
            .free
            .iter()
            .map(|p| toml::Value::from(p.name()))
            .collect::<Vec<_>>()
            .into(),
    );
    set.insert(
        "harmonic_weights".into(),
        settings
            .harmonic_weights
            .iter()
            .map(|w| toml::Value::from(*w))
            .collect::<Vec<_>>()
            .into(),
    );
    set.insert(
        "regularization".into(),
        settings
            .regularization
            .iter()
            .map(|(p, l)| toml::Value::from(format!("{}={l}", p.name())))
            .collect::<Vec<_>>()
            .into(),
    );
    set.insert("starts".into(), (settings.starts as i64).into());
    set.insert("seed".into(), (settings.seed as i64).into());
    set.insert("prior".into(), prior.name.clone().into());
    details.insert("settings".into(), set.into());
    if let Some(f) = &static_lift {
        let mut t = toml::Table::new();
        t.insert("points".into(), (f.points as i64).into());
        t.insert("rms_residual".into(), f.rms_residual.into());
        t.insert(
            "standard_errors_a0_alpha1deg_b1".into(),
            f.standard_errors
                .iter()
                .map(|x| toml::Value::from(*x))
                .collect::<Vec<_>>()
                .into(),
        );
        t.insert(
            "hinge_criterion".into(),
            "BIC = n ln(SSR/n) + (2 + 2h) ln n on the polar's points, breaks at least 2 deg apart"
                .into(),
        );
        t.insert("hinges".into(), (f.curve.hinge_count() as i64).into());
        t.insert("hinges_tried".into(), trials_toml(&f.hinge_trials));
        details.insert("static_lift".into(), t.into());
    }
    if let Some(f) = &lift {
        details.insert("lift".into(), fit_details(f).into());
    }
    if !lift_hinges.is_empty() {
        let mut t = toml::Table::new();
        t.insert(
            "criterion".into(),
            match settings.r_mode {
                RMode::Frozen => "BIC = n ln(SSR/n) + p ln n on the harmonic residuals",
                RMode::Instantaneous => {
                    "BIC = n ln(SSR/n) + p ln n on the harmonic residuals of the frozen model \
                     (r at the cycle-mean deviation); the chosen count refitted with r at the \
                     instantaneous deviation"
                }
            }
            .into(),
        );
        t.insert(
            "chosen".into(),
            (table.lift.further_break_points.len() as i64 + 1).into(),
        );
        t.insert("tried".into(), trials_toml(&lift_hinges));
        details.insert("lift_hinges".into(), t.into());
    }
    if let Some((f, _)) = &moment {
        let mut t = fit_details(f);
        t.insert(
            "r_values".into(),
            match table.moment.r_parabolas {
                MomentR::SameAsLift => {
                    "the lift's (Appendix B): the data do not determine the moment's own"
                }
                MomentR::Own(_) => "the moment's own: they lower the BIC against the lift's",
            }
            .into(),
        );
        details.insert("moment".into(), t.into());
    }
    if let Some((f, _)) = &normal {
        details.insert("normal".into(), fit_details(f).into());
    }
    table.name = REFIT_NAME.to_string();
    table.provenance = Provenance {
        source: String::new(),
        method: "least squares: static curve by clarabel QP with golden-section break point (when a polar is given); r-parabolas by bounded Levenberg-Marquardt (argmin) with exact dual-number Jacobians and several starts".into(),
        tool_version: format!("stallfit {}", env!("CARGO_PKG_VERSION")),
        notes: Some(format!(
            "Prior: {}. Parameters flagged identified = false have relative standard errors above 0.5: the data do not determine them.",
            prior.name
        )),
        details: Some(details),
        data_range: data_range(cases),
    };
    // Version 2 only for a curve that needs it: a fit without further break points reads
    // the same in every build.
    table.r_mode = settings.r_mode;
    table.schema_version = table.minimum_schema_version();
    table.validate()?;
    Ok(Refit {
        table,
        static_lift,
        static_moment,
        lift,
        moment: moment.map(|(f, _)| f),
        normal: normal.map(|(f, _)| f),
        lift_hinges,
    })
}

impl Refit {
    /// Names the fitted table and records in its provenance the input files it was fitted
    /// from (their paths as its `source`, with their SHA-256 in its details); refuses a name
    /// the fit file cannot hold.
    pub fn with_provenance(mut self, name: &str, inputs: &[InputFile]) -> Result<Self> {
        let files: Vec<toml::Value> = inputs.iter().map(InputFile::to_toml).collect();
        let p = &mut self.table.provenance;
        p.source = inputs
            .iter()
            .map(|i| i.path.as_str())
            .collect::<Vec<_>>()
            .join(", ");
        if let Some(details) = p.details.as_mut() {
            details.insert("inputs".into(), files.into());
        }
        self.table.name = name.to_string();
        self.table.validate()?;
        Ok(self)
    }
}
