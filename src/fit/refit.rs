//! The whole fit of an airfoil: static curve from a polar (optional), then the dynamic fit of
//! each coefficient present in the harmonics, assembled into a fit file with provenance.

use super::cases::FitCase;
use super::dynamic::{
    fit_dynamic, parameter_vector, DynamicFit, DynamicFitSettings, ZERO_ANGLE_INDEX,
};
use super::polar::Polar;
use super::provenance::refit_details;
pub use super::provenance::{data_range, InputFile};
use super::settings::{FitParameter, HingeCount};
use super::static_fit::{fit_static_curve_with, StaticFit, StaticFitOptions};
use crate::aero::{FitTable, MomentR, Provenance, StaticCurve};
use crate::error::{Error, Result};
use crate::signal::Coefficient;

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
    /// The K-fold choice of the moment's stall angle, where the settings ask for it
    /// ([`super::moment_form`]).
    pub moment_stall: Option<super::moment_form::MomentStallChoice>,
    /// The linear coefficients each section's attached cases identified, where the free
    /// parameters name any and the section has attached cases ([`super::attached`]).
    pub attached: Vec<(Coefficient, super::attached::AttachedIdentification)>,
}

fn curve_of<R>(s: &crate::aero::ForceSection<R>) -> StaticCurve {
    s.static_curve()
}

/// Name of a refitted table until [`Refit::with_provenance`] names it.
pub const REFIT_NAME: &str = "refit";

/// Refits `prior` to the cases (and the polar, if given). The lift's free parameters are
/// `settings.free`. When a polar is given its static curve is fitted first, then held,
/// refitted from, or fitted to the polar and the loops together, as `settings.static_curve`
/// says (joint by default). Each section frees its static slope with its camber constant
/// where the cases span mean angles and no polar gives the lift's curve. The moment breaks at
/// the lift's stall angle (docs/ERRATA.md) and
/// takes the lift's r values or its own r-parabolas, with or without further breaks of its
/// own, whichever form has the lowest BIC; with `settings.moment_stall` cross-validated, a
/// stall angle of its own is kept where it lowers the moment's K-fold prediction error
/// ([`super::moment_form`]). A normal-force section is fitted like the lift when the cases
/// have `cn` rows. With `settings.mach_nodes`, that fit of all the cases is the table's
/// single-Mach sections and the prior of its Mach nodes ([`super::mach_nodes`]).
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
    // A Mach-dependent prior lends its sections of all Mach numbers; its nodes are not this
    // fit's.
    table.mach_nodes.clear();
    let (static_lift, static_moment) = match polar {
        Some(polar) => fit_polar(&mut table, polar, settings)?,
        None => (None, None),
    };
    let [cl_cases, cm_cases, cn_cases] = cases_by_section(cases)?;
    let held = settings.polar_curve == super::dynamic::PolarCurve::Held;
    let lift_settings = lift_settings_of(settings, static_lift.as_ref(), &table, &cl_cases);
    let mut attached = Vec::new();
    let (lift, lift_hinges) = match fit_lift(&mut table, &cl_cases, &lift_settings, &mut attached)?
    {
        Some((f, trials)) => (Some(f), trials),
        None => (None, Vec::new()),
    };
    let normal = fit_normal(&mut table, prior, &cn_cases, settings, &mut attached)?;
    // The moment keeps the lift's stall angle.
    table.moment.stall_angle_deg = table.lift.stall_angle_deg;
    let moment_held = static_moment.is_some() && held;
    let (moment, moment_stall) =
        match fit_moment(&mut table, &cm_cases, settings, moment_held, &mut attached)? {
            Some((f, choice)) => (Some(f), choice),
            None => (None, None),
        };
    let mut details = refit_details(
        &table,
        prior,
        settings,
        static_lift.as_ref(),
        [lift.as_ref(), moment.as_ref(), normal.as_ref()],
        &lift_hinges,
    );
    if let Some(c) = &moment_stall {
        if let Some(toml::Value::Table(m)) = details.get_mut("moment") {
            m.insert("stall_angle".into(), c.to_string().into());
        }
    }
    for (c, found) in &attached {
        let section = match c {
            Coefficient::Cm => "moment",
            Coefficient::Cn => "normal",
            _ => "lift",
        };
        if let Some(toml::Value::Table(m)) = details.get_mut(section) {
            m.insert("linear_coefficients".into(), found.to_string().into());
        }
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
    let pooled = Refit {
        table,
        static_lift,
        static_moment,
        lift,
        moment,
        normal,
        lift_hinges,
        moment_stall,
        attached,
    };
    if settings.mach_nodes.is_empty() {
        Ok(pooled)
    } else {
        super::mach_nodes::with_mach_nodes(pooled, cases, settings)
    }
}

/// The polar's static curves into `table`: the lift's (its hinge count chosen on the polar,
/// which the loops then keep) and the moment's, breaking where the lift does on both sides.
fn fit_polar(
    table: &mut FitTable,
    polar: &Polar,
    settings: &DynamicFitSettings,
) -> Result<(Option<StaticFit>, Option<StaticFit>)> {
    let col = |coefficient: Coefficient| {
        polar
            .coefficients
            .iter()
            .find(|(c, _)| c == coefficient.name())
            .map(|(_, v)| v)
    };
    let mut static_lift = None;
    if let Some(cl) = col(Coefficient::Cl) {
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
    let mut static_moment = None;
    if let Some(cm) = col(Coefficient::Cm) {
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
    Ok((static_lift, static_moment))
}

/// The cases of each fitted section: lift, moment, normal force. A row of a coefficient the
/// fit has no section for is refused.
fn cases_by_section(cases: &[FitCase]) -> Result<[Vec<FitCase>; 3]> {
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
    let of = |c: Coefficient| -> Vec<FitCase> {
        cases
            .iter()
            .filter(|x| x.coefficient == c)
            .cloned()
            .collect()
    };
    Ok([
        of(Coefficient::Cl),
        of(Coefficient::Cm),
        of(Coefficient::Cn),
    ])
}

/// The lift's fit settings: with a polar, its static curve held (`--static-curve held`) or
/// weighed jointly by the polar's standard errors, and its hinge count kept; its slope free
/// with its camber constant where the cases span mean angles ([`free_slope_with_camber`]);
/// a negative stall of its own (from the prior or the polar)
/// held through the fit.
fn lift_settings_of(
    settings: &DynamicFitSettings,
    static_lift: Option<&StaticFit>,
    table: &FitTable,
    cases: &[FitCase],
) -> DynamicFitSettings {
    let mut lift_settings = settings.clone();
    // With a polar fitted jointly its slope is the centre of the loops' prior (the polar's
    // standard error its width), as the polar's other parameters are; held, nothing of the
    // curve is free.
    free_slope_with_camber(&mut lift_settings, cases);
    let held = settings.polar_curve == super::dynamic::PolarCurve::Held;
    if static_lift.is_some() && held {
        lift_settings.free.retain(|p| p.is_r());
    }
    // Jointly: the polar's standard errors are the widths of the lift curve's prior (each in
    // the parameter vector's units), so the polar weighs as its data do.
    if static_lift.is_some() {
        lift_settings.hinges = HingeCount::Prior;
    }
    if let (Some(f), super::dynamic::PolarCurve::Joint { weight }) =
        (static_lift, settings.polar_curve)
    {
        if let Some(g) = lift_settings.prior.as_mut() {
            let scale = 1.0 / weight.max(1e-12).sqrt();
            for &(i, se) in &f.parameter_errors {
                g.absolute_widths[i] = Some(se * scale);
            }
        }
    }
    lift_settings.negative_stall = curve_of(&table.lift).negative_stall;
    lift_settings
}

/// The lift's dynamic fit (its hinge count by BIC where the settings choose it) into
/// `table`, with the hinge counts tried; `None` without lift cases.
fn fit_lift(
    table: &mut FitTable,
    cases: &[FitCase],
    settings: &DynamicFitSettings,
    attached: &mut Vec<(Coefficient, super::attached::AttachedIdentification)>,
) -> Result<Option<(DynamicFit, Vec<super::hinges::HingeTrial>)>> {
    if cases.is_empty() {
        return Ok(None);
    }
    let prior_v = parameter_vector(
        &curve_of(&table.lift),
        &table.lift.r_parabolas,
        &table.lift.linear(),
    );
    let (prior_v, settings) = attached_first(Coefficient::Cl, cases, prior_v, settings, attached)?;
    let settings = &settings;
    let (f, trials) =
        super::hinges::fit_with_hinges(cases, table.lift.r_parabolas.r3_form, prior_v, settings)?;
    table
        .lift
        .set_static_curve(&super::dynamic::curve_with_negative_stall(
            &f.vector,
            settings.negative_stall.as_ref(),
        ));
    table.lift.r_parabolas =
        super::dynamic::parabolas_of_vector(&f.vector, table.lift.r_parabolas.r3_form);
    table
        .lift
        .set_linear(&super::dynamic::linear_of_vector(&f.vector));
    Ok(Some((f, trials)))
}

/// The section's linear coefficients identified from its attached cases first, where the
/// settings free any and there are attached cases ([`super::attached`]): the prior vector
/// and settings the fit of every case then takes, the identification recorded in `attached`.
fn attached_first(
    coefficient: Coefficient,
    cases: &[FitCase],
    prior_v: [f64; super::dynamic::PARAMETERS],
    settings: &DynamicFitSettings,
    attached: &mut Vec<(Coefficient, super::attached::AttachedIdentification)>,
) -> Result<([f64; super::dynamic::PARAMETERS], DynamicFitSettings)> {
    match super::attached::identify_linear(cases, &prior_v, settings)? {
        Some(found) => {
            let (v, s) = super::attached::with_identification(prior_v, settings, &found);
            attached.push((coefficient, found));
            Ok((v, s))
        }
        None => Ok((prior_v, settings.clone())),
    }
}

/// The normal force's fit into `table`: the lift's equations and linear coefficients, its
/// own static curve and r-parabolas, started from the prior's normal section or else the
/// lift's; `None` without normal-force cases.
fn fit_normal(
    table: &mut FitTable,
    prior: &FitTable,
    cases: &[FitCase],
    settings: &DynamicFitSettings,
    attached: &mut Vec<(Coefficient, super::attached::AttachedIdentification)>,
) -> Result<Option<DynamicFit>> {
    if cases.is_empty() {
        return Ok(None);
    }
    let mut section = prior.normal.clone().unwrap_or_else(|| prior.lift.clone());
    let prior_v = parameter_vector(
        &section.static_curve(),
        &section.r_parabolas,
        &section.linear(),
    );
    let mut ns = settings.clone();
    ns.negative_stall = section.static_curve().negative_stall;
    // Its static curve is not the polar's lift curve: refitted whenever the loops can.
    ns.free.retain(|p| !p.is_further_hinge());
    free_slope_with_camber(&mut ns, cases);
    let (prior_v, ns) = attached_first(Coefficient::Cn, cases, prior_v, &ns, attached)?;
    let (f, _) = super::hinges::fit_with_hinges(cases, section.r_parabolas.r3_form, prior_v, &ns)?;
    section.set_static_curve(&super::dynamic::curve_with_negative_stall(
        &f.vector,
        ns.negative_stall.as_ref(),
    ));
    section.r_parabolas =
        super::dynamic::parabolas_of_vector(&f.vector, section.r_parabolas.r3_form);
    section.set_linear(&super::dynamic::linear_of_vector(&f.vector));
    table.normal = Some(section);
    Ok(Some(f))
}

/// The moment's fit into `table`: of its candidate forms ([`moment_candidates`]) the one of
/// lowest BIC (`n ln(rms²) + p ln n`, n the cases' harmonics), with, where the settings ask
/// for it, the K-fold choice of a stall angle of its own ([`super::moment_form`]); `None`
/// without moment cases. `held`: a polar's moment curve is held, only the r-parabolas are
/// free.
fn fit_moment(
    table: &mut FitTable,
    cases: &[FitCase],
    settings: &DynamicFitSettings,
    held: bool,
    attached: &mut Vec<(Coefficient, super::attached::AttachedIdentification)>,
) -> Result<Option<(DynamicFit, Option<super::moment_form::MomentStallChoice>)>> {
    if cases.is_empty() {
        return Ok(None);
    }
    let r_start = match table.moment.r_parabolas {
        MomentR::SameAsLift => table.lift.r_parabolas,
        MomentR::Own(p) => p,
    };
    let moment_curve = moment_start_curve(table);
    let prior_v = parameter_vector(&moment_curve, &r_start, &table.moment.linear());
    let ms = moment_settings(table, &moment_curve, cases, settings, held);
    let (prior_v, ms) = attached_first(Coefficient::Cm, cases, prior_v, &ms, attached)?;
    let lowest_bic = |candidates: Vec<MomentCandidate>| -> Result<Option<FittedMoment>> {
        let n = 5.0 * cases.len() as f64;
        let mut best: Option<(f64, FittedMoment)> = None;
        for (own_r, v, s) in candidates {
            let f = fit_dynamic(cases, r_start.r3_form, v, &s)?;
            let b = n * (f.rms_after.powi(2).max(1e-300)).ln() + s.free.len() as f64 * n.ln();
            if best.as_ref().is_none_or(|(bb, _)| b < *bb) {
                best = Some((b, (own_r, v, f, s)));
            }
        }
        Ok(best.map(|(_, m)| m))
    };
    let Some(mut chosen) = lowest_bic(moment_candidates(table, prior_v, &ms, false))? else {
        return Err(crate::error::invalid(
            "free",
            0.0,
            "the moment has no free parameter",
        ));
    };
    let mut choice = None;
    let own_stall_wanted = settings.moment_stall == super::moment_form::MomentStall::CrossValidated
        && settings.free.contains(&FitParameter::Alpha1)
        && !held;
    if own_stall_wanted {
        if let Some(own) = lowest_bic(moment_candidates(table, prior_v, &ms, true))? {
            choice = super::moment_form::choose_moment_stall(
                cases,
                r_start.r3_form,
                &(chosen.1, chosen.3.clone()),
                &(own.1, own.3.clone()),
            )?;
            if choice.is_some_and(|c| c.own) {
                chosen = own;
            }
        }
    }
    let (use_own, _, f, used) = chosen;
    table
        .moment
        .set_linear(&super::dynamic::linear_of_vector(&f.vector));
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
    Ok(Some((f, choice)))
}

/// A candidate form of the moment: own r-parabolas or not, its start and its settings.
type MomentCandidate = (bool, [f64; super::dynamic::PARAMETERS], DynamicFitSettings);

/// A fitted candidate: own r-parabolas or not, its start, its fit and its settings.
type FittedMoment = (
    bool,
    [f64; super::dynamic::PARAMETERS],
    DynamicFit,
    DynamicFitSettings,
);

/// The moment's curve to start from: it breaks where the lift's does, its further hinges at
/// the lift's angles (held) with slopes of their own (fitted with its curve).
fn moment_start_curve(table: &FitTable) -> StaticCurve {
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
    moment_curve
}

/// The moment's fit settings: never its stall angle or the break angles (the lift's); its
/// static slope free with its camber constant where the cases have two mean angles at least
/// 1 deg apart; its further breaks' slopes free with b1.
fn moment_settings(
    table: &FitTable,
    moment_curve: &StaticCurve,
    cases: &[FitCase],
    settings: &DynamicFitSettings,
    held: bool,
) -> DynamicFitSettings {
    let lift_curve = curve_of(&table.lift);
    let mut ms = settings.clone();
    ms.negative_stall = moment_curve.negative_stall;
    ms.free
        .retain(|&p| p != FitParameter::Alpha1 && !p.is_further_hinge());
    // The moment's static slope (the aerodynamic centre's offset from the quarter chord)
    // goes with its camber constant: at one mean angle a slope and a constant are one number;
    // where the data do not determine them the Gaussian prior holds them at the prior's.
    free_slope_with_camber(&mut ms, cases);
    ms.lower[ZERO_ANGLE_INDEX] = -crate::aero::ZERO_ANGLE_MOMENT_LIMIT;
    ms.upper[ZERO_ANGLE_INDEX] = crate::aero::ZERO_ANGLE_MOMENT_LIMIT;
    if ms.free.contains(&FitParameter::B1) {
        for j in 1..lift_curve.hinge_count() {
            ms.free.push(FitParameter::hinge_slope(j));
        }
    }
    if held {
        ms.free.retain(|p| p.is_r());
    }
    // The moment's slope may be of either sign and small.
    ms.lower[FitParameter::A0.index()] = -20.0;
    ms
}

/// Whether the cases have two mean angles at least 1 deg apart: then a static slope and a
/// value at zero angle are two numbers the loops can tell apart (at one mean angle they are
/// one).
fn spans_mean_angles(cases: &[FitCase]) -> bool {
    let (lo, hi) = cases
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), c| {
            (l.min(c.motion.alpha0_rad), h.max(c.motion.alpha0_rad))
        });
    (hi - lo).to_degrees() >= 1.0
}

/// Frees the static slope `a0` with the camber constant `cz0` where the cases span mean
/// angles ([`spans_mean_angles`]) and `cz0` is free: a slope held at the prior's while the
/// data's differs would otherwise go into `cz0` (on the 72 Glasgow runs of the symmetric NACA
/// 0012, a held 2π put the zero-lift angle at 0.69 deg; freed, the slope is 5.79 /rad and the
/// zero-lift angle 0.34 deg, and every coefficient predicts held-out runs better).
fn free_slope_with_camber(s: &mut DynamicFitSettings, cases: &[FitCase]) {
    if spans_mean_angles(cases)
        && s.free.contains(&FitParameter::Cz0)
        && !s.free.contains(&FitParameter::A0)
    {
        s.free.insert(0, FitParameter::A0);
    }
}

/// The moment's candidate forms (Appendix B: the lift's r values at the lift's mean
/// deviation unless the data determine its own; a slope change of its own at each further
/// break unless the data do not call for one): own or lift's r values, with or without the
/// further breaks' slopes, each with its start and settings; forms with nothing free are
/// left out.
fn moment_candidates(
    table: &FitTable,
    prior_v: [f64; super::dynamic::PARAMETERS],
    ms: &DynamicFitSettings,
    own_stall: bool,
) -> Vec<MomentCandidate> {
    let further: Vec<FitParameter> = (1..curve_of(&table.lift).hinge_count())
        .map(FitParameter::hinge_slope)
        .collect();
    let mut candidates = Vec::new();
    for own_r in [true, false] {
        for breaks in [true, false] {
            // A stall angle of its own goes without the lift's further breaks (they lie above
            // the lift's stall angle, which its own may pass).
            let skipped =
                (!breaks && further.is_empty()) || (own_stall && breaks && !further.is_empty());
            if skipped {
                continue;
            }
            let mut s = ms.clone();
            let mut v = prior_v;
            if own_stall {
                s.free.insert(0, FitParameter::Alpha1);
            }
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
    candidates
}
