//! Fitting the Beddoes-Leishman model to measured harmonics: offsets of a prior fit file's
//! parameters (the published set by default), by bounded Levenberg-Marquardt from several
//! starts.
//!
//! Each free parameter `θ` is fitted as an offset `δ` to the prior's column, `θ(M) =
//! θ_prior(M) + δ`, so the fit keeps the prior's Mach trend and equals the fitted value at the
//! data's Mach numbers; the search runs in `u = δ / s` with the scale `s` of the parameter
//! (its prior magnitude, at least 1 deg for an angle and 0.02 otherwise).
//!
//! Residuals: for each case of `cl`, `cm` or `cn`, the errors of its five harmonics weighted
//! as Parseval weighs them in the loop's rms (`Δc0`, `Δs1/√2`, ...), over the measured loop's
//! range: the sum of squares is the sum of the squared normalised loop errors less their
//! floors, the figure `validate` reports. A Gaussian prior adds `u / w` (`w` the prior's
//! relative width) for each free parameter.
//!
//! Derivatives: the model switches (stall onset, vortex windows, the upstroke and downstroke
//! branches), and its cycle is computed with a finite step, so the harmonics are continuous
//! but only piecewise smooth in the parameters. The Jacobian is taken by forward differences
//! of 1 % of each scale: wide enough to step over the step-size granularity of the switching
//! times (a change of a parameter by 1e-6 moves an event by less than one time step and
//! changes the harmonics by rounding), narrow enough against the parameters' effect.

use super::cases::FitCase;
use super::lm::{LevenbergMarquardt, LmStop};
use crate::aero::beddoes_leishman::{
    BlFit, BlLoads, BlParameters, Column, PitchCycle, PitchRunSettings, Unit,
};
use crate::error::{failed, invalid, Result};
use crate::signal::Coefficient;
use argmin::core::{Error as ArgminError, Executor, Jacobian, Operator, State};
use faer::prelude::*;
use faer::Mat;
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;

/// The parameters fitted by default: the moment's centre of pressure (`c_m0`, `k0`-`k3`),
/// the vortex's (`vm`, `vn1`, `tvl`), the lags (`ta`, `tf0`) and the dynamic stall angle.
pub const DEFAULT_BL_FREE: &str = "c_m0,k0,k1,k2,k3,vm,vn1,tvl,ta,tf0,alpha_ds0";

/// Parameters that must stay positive: bounded to 0.2-5 times their prior value.
const POSITIVE: [&str; 12] = [
    "ta",
    "tf0",
    "tvl",
    "vn1",
    "vn2",
    "vm",
    "alpha_ss",
    "alpha_ds0",
    "s1",
    "s2",
    "r0",
    "nu_1",
];

/// Settings of a Beddoes-Leishman fit.
#[derive(Debug, Clone, PartialEq)]
pub struct BlFitSettings {
    /// The free parameters (field names of [`BlParameters`]).
    pub free: Vec<String>,
    /// Relative width of the Gaussian prior on each offset, in scales (`None`: no prior).
    pub prior_width: Option<f64>,
    /// Starts: the prior, then seeded perturbations of it (each offset uniform within
    /// ±0.3 scale).
    pub starts: usize,
    /// Seed of the perturbations.
    pub seed: u64,
    /// Iterations of each start.
    pub max_iters: u64,
    /// How each case's cycle is computed.
    pub cycle: PitchRunSettings,
}

impl Default for BlFitSettings {
    /// [`DEFAULT_BL_FREE`], a prior of one scale, 3 starts of at most 30 iterations, cycles
    /// with one settling cycle and steps of 0.4 of the fastest lag (within 0.004 of the
    /// reference loops' range).
    fn default() -> Self {
        Self {
            free: DEFAULT_BL_FREE.split(',').map(String::from).collect(),
            prior_width: Some(1.0),
            starts: 3,
            seed: 1,
            max_iters: 30,
            cycle: PitchRunSettings {
                max_step: 0.1,
                settling_cycles: 1,
                lag_step_fraction: 0.4,
            },
        }
    }
}

/// One fitted parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct BlFittedParameter {
    /// Its name.
    pub name: String,
    /// Its value at the cases' mean Mach number, internal units (radians for angles).
    pub value: f64,
    /// The prior's value there.
    pub prior: f64,
    /// Standard error of the offset (from the Gauss-Newton covariance, residual variance
    /// scaled), internal units; `None` where the normal matrix is singular.
    pub standard_error: Option<f64>,
}

/// What a Beddoes-Leishman fit found.
#[derive(Debug, Clone, PartialEq)]
pub struct BlFitOutcome {
    /// The fitted file (the prior with the offsets applied to its columns).
    pub fit: BlFit,
    /// The free parameters.
    pub parameters: Vec<BlFittedParameter>,
    /// rms of the weighted residuals (without the prior's) at the prior and at the fit.
    pub rms_before: f64,
    /// See `rms_before`.
    pub rms_after: f64,
    /// Iterations of the best start.
    pub iterations: u64,
    /// Why it stopped.
    pub stop: LmStop,
    /// Starts that reached a finite cost, and of those the ones within 1e-6 of the best.
    pub starts_finite: usize,
    /// See `starts_finite`.
    pub starts_at_best: usize,
}

/// The fit problem: cases, prior, free parameters and their scales.
#[derive(Clone)]
struct Problem<'a> {
    prior: &'a BlFit,
    cases: Vec<(&'a FitCase, f64)>,
    /// The distinct motions and Mach numbers of the cases (the coefficients of one case
    /// share one cycle), and each case's index among them.
    motions: Vec<[f64; 4]>,
    motion_of: Vec<usize>,
    free: Vec<(String, Unit)>,
    scales: Vec<f64>,
    prior_width: Option<f64>,
    cycle: PitchRunSettings,
}

impl Problem<'_> {
    /// The prior with the offsets `u` (in scales) applied.
    fn fit_at(&self, u: &[f64]) -> BlFit {
        let mut fit = self.prior.clone();
        for (((name, unit), s), &u) in self.free.iter().zip(&self.scales).zip(u) {
            let key = crate::aero::beddoes_leishman::fit_file::file_key(name, *unit);
            let delta = unit.to_file(u * s);
            if let Some(column) = fit.parameters.columns.get_mut(&key) {
                match column {
                    Column::Constant(v) => *v += delta,
                    Column::ByMach(v) => v.iter_mut().for_each(|x| *x += delta),
                }
            }
        }
        fit
    }

    /// The weighted residuals of the cases (5 a case), `None` where a case's model cannot
    /// be built (parameters out of range).
    fn case_residuals(&self, u: &[f64]) -> Option<Vec<f64>> {
        let fit = self.fit_at(u);
        let cycles: Vec<Option<PitchCycle>> = cycles_of(&fit, &self.motions, &self.cycle)
            .into_iter()
            .map(Result::ok)
            .collect();
        let blocks: Vec<Option<[f64; 5]>> = self
            .cases
            .iter()
            .zip(&self.motion_of)
            .map(|((c, _), &i)| {
                let predicted = cycles[i].as_ref()?.harmonics(load_of(c.coefficient)?);
                let weight = 1.0 / c.loop_range.filter(|r| *r > 0.0).unwrap_or(1.0);
                let (p, m) = (predicted.to_array(), c.harmonics.to_array());
                let half = std::f64::consts::FRAC_1_SQRT_2;
                Some(std::array::from_fn(|i| {
                    (p[i] - m[i]) * weight * if i == 0 { 1.0 } else { half }
                }))
            })
            .collect();
        blocks
            .into_iter()
            .map(|b| b.map(|b| b.to_vec()))
            .collect::<Option<Vec<_>>>()
            .map(|v| v.concat())
    }
}

/// Residuals that a parameter set the model refuses gets: large, so the search backs off.
const REFUSED: f64 = 1e3;

impl Operator for Problem<'_> {
    type Param = Vec<f64>;
    type Output = Vec<f64>;
    fn apply(&self, u: &Vec<f64>) -> std::result::Result<Vec<f64>, ArgminError> {
        let mut r = self
            .case_residuals(u)
            .unwrap_or_else(|| vec![REFUSED; 5 * self.cases.len()]);
        if let Some(w) = self.prior_width {
            r.extend(u.iter().map(|u| u / w));
        }
        Ok(r)
    }
}

impl Jacobian for Problem<'_> {
    type Param = Vec<f64>;
    type Jacobian = Mat<f64>;
    fn jacobian(&self, u: &Vec<f64>) -> std::result::Result<Mat<f64>, ArgminError> {
        /// The forward-difference step, in scales (module doc).
        const STEP: f64 = 0.01;
        let r0 = self.apply(u)?;
        let columns: Vec<Vec<f64>> = (0..u.len())
            .map(|j| {
                let mut v = u.clone();
                v[j] += STEP;
                let r = self.apply(&v)?;
                Ok(r.iter().zip(&r0).map(|(a, b)| (a - b) / STEP).collect())
            })
            .collect::<std::result::Result<_, ArgminError>>()?;
        Ok(Mat::from_fn(r0.len(), u.len(), |i, j| columns[j][i]))
    }
}

/// The load of a Beddoes-Leishman cycle that a coefficient names, if the model has it.
pub fn load_of(c: Coefficient) -> Option<fn(&BlLoads) -> f64> {
    match c {
        Coefficient::Cl => Some(|l| l.c_l),
        Coefficient::Cm => Some(|l| l.c_m),
        Coefficient::Cn => Some(|l| l.c_n),
        Coefficient::Cc => Some(|l| l.c_c),
        _ => None,
    }
}

/// The periodic cycle of `fit` for each motion `[α0, αv, k, M]` (radians, Mach number), in
/// parallel.
pub(super) fn cycles_of(
    fit: &BlFit,
    motions: &[[f64; 4]],
    settings: &PitchRunSettings,
) -> Vec<Result<PitchCycle>> {
    motions
        .par_iter()
        .map(|&[a0, av, k, mach]| fit.model_at(mach)?.pitch_response(a0, av, k, settings))
        .collect()
}

/// The scale of a parameter of prior value `v` (module doc).
fn scale_of(v: f64, unit: Unit) -> f64 {
    match unit {
        Unit::Angle => v.abs().max(1f64.to_radians()),
        _ => v.abs().max(0.02),
    }
}

/// The best of the starts: cost, offsets, stop, iterations.
type StartOutcome = (f64, Vec<f64>, LmStop, u64);

/// The free parameters named in `settings`, with their units.
fn free_parameters(settings: &BlFitSettings) -> Result<Vec<(String, Unit)>> {
    settings
        .free
        .iter()
        .map(|name| {
            BlParameters::NAMES
                .iter()
                .find(|(n, _)| n == name)
                .map(|&(_, u)| (name.clone(), u))
                .ok_or_else(|| {
                    invalid(
                        &format!("free.{name}"),
                        f64::NAN,
                        "is not a Beddoes-Leishman parameter",
                    )
                })
        })
        .collect()
}

/// The cases of `cl`, `cm` and `cn`, each with its Mach number (refused without one).
fn fitted_cases(cases: &[FitCase]) -> Result<Vec<(&FitCase, f64)>> {
    let fitted: Vec<(&FitCase, f64)> = cases
        .iter()
        .filter(|c| {
            matches!(
                c.coefficient,
                Coefficient::Cl | Coefficient::Cm | Coefficient::Cn
            )
        })
        .map(|c| {
            c.flow.mach.map(|m| (c, m)).ok_or_else(|| {
                invalid(
                    "mach",
                    f64::NAN,
                    &format!(
                        "case `{}` ({}) has no Mach number; a Beddoes-Leishman fit needs one",
                        c.label,
                        c.coefficient.name()
                    ),
                )
            })
        })
        .collect::<Result<_>>()?;
    if fitted.is_empty() {
        return Err(invalid("cases", 0.0, "no cl, cm or cn case to fit"));
    }
    Ok(fitted)
}

/// The distinct motions and Mach numbers of the cases (exact bits), and each case's index.
pub(super) fn distinct_motions(fitted: &[(&FitCase, f64)]) -> (Vec<[f64; 4]>, Vec<usize>) {
    let mut keys: Vec<[u64; 4]> = Vec::new();
    let motion_of = fitted
        .iter()
        .map(|(c, mach)| {
            let m = &c.motion;
            let key = [m.alpha0_rad, m.alphav_rad, m.reduced_frequency, *mach].map(f64::to_bits);
            keys.iter().position(|k| *k == key).unwrap_or_else(|| {
                keys.push(key);
                keys.len() - 1
            })
        })
        .collect();
    (
        keys.into_iter().map(|k| k.map(f64::from_bits)).collect(),
        motion_of,
    )
}

/// Bounds of the offsets in scales: 0.2-5 times the prior value for a parameter that must
/// stay positive, ±3 scales otherwise.
fn offset_bounds(
    free: &[(String, Unit)],
    scales: &[f64],
    at: &BlParameters,
) -> (Vec<f64>, Vec<f64>) {
    free.iter()
        .zip(scales)
        .map(|((n, _), s)| {
            let v = at.get(n).unwrap_or(0.0);
            if POSITIVE.contains(&n.as_str()) {
                ((0.2 * v - v) / s, (5.0 * v - v) / s)
            } else {
                (-3.0, 3.0)
            }
        })
        .unzip()
}

/// Runs bounded Levenberg-Marquardt from the prior and from seeded perturbations of it.
fn search(
    problem: &Problem,
    lower: &[f64],
    upper: &[f64],
    settings: &BlFitSettings,
) -> Vec<StartOutcome> {
    let p = problem.free.len();
    let mut rng = rand::rngs::StdRng::seed_from_u64(settings.seed);
    let mut starts = vec![vec![0.0; p]];
    for _ in 1..settings.starts.max(1) {
        starts.push(
            (0..p)
                .map(|j| rng.random_range(-0.3..0.3f64).clamp(lower[j], upper[j]))
                .collect(),
        );
    }
    starts
        .into_iter()
        .filter_map(|start| {
            let solver = LevenbergMarquardt::new(lower.to_vec(), upper.to_vec()).ok()?;
            let result = Executor::new(problem.clone(), solver)
                .configure(|st| st.param(start).max_iters(settings.max_iters))
                .run()
                .ok()?;
            let st = result.state();
            let best = st.get_best_param().cloned()?;
            let cost = st.get_best_cost();
            cost.is_finite().then(|| {
                (
                    cost,
                    best,
                    LmStop::of(st.get_termination_status()),
                    st.get_iter(),
                )
            })
        })
        .collect()
}

/// Fits the free parameters of `prior` to `cases` (those of `cl`, `cm` and `cn`, each with
/// its Mach number).
pub fn fit_beddoes_leishman(
    prior: &BlFit,
    cases: &[FitCase],
    settings: &BlFitSettings,
) -> Result<BlFitOutcome> {
    let fitted = fitted_cases(cases)?;
    let mean_mach = fitted.iter().map(|(_, m)| m).sum::<f64>() / fitted.len() as f64;
    let at_mean = prior.parameters_at(mean_mach);
    let free = free_parameters(settings)?;
    let scales: Vec<f64> = free
        .iter()
        .map(|(n, u)| scale_of(at_mean.get(n).unwrap_or(0.0), *u))
        .collect();
    let (lower, upper) = offset_bounds(&free, &scales, &at_mean);
    let (motions, motion_of) = distinct_motions(&fitted);
    let problem = Problem {
        prior,
        cases: fitted,
        motions,
        motion_of,
        free,
        scales,
        prior_width: settings.prior_width,
        cycle: settings.cycle,
    };
    let built = |u: &[f64], what: &str| {
        problem.case_residuals(u).ok_or_else(|| {
            failed(
                "Beddoes-Leishman fit",
                format_args!("the {what} model cannot be built"),
            )
        })
    };
    let before = built(&vec![0.0; problem.free.len()], "prior's")?;
    let runs = search(&problem, &lower, &upper, settings);
    let best = runs
        .iter()
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .cloned()
        .ok_or_else(|| {
            failed(
                "Beddoes-Leishman fit",
                format_args!(
                    "none of its {} starts reached a finite cost",
                    settings.starts
                ),
            )
        })?;
    let at_best = runs
        .iter()
        .filter(|r| (r.0 - best.0).abs() <= 1e-6 * best.0.max(1e-300))
        .count();
    let after = built(&best.1, "fitted")?;
    let errors = standard_errors(&problem, &best.1, &after);
    let fit = problem.fit_at(&best.1);
    let fitted_at_mean = fit.parameters_at(mean_mach);
    let parameters = problem
        .free
        .iter()
        .zip(&problem.scales)
        .zip(&errors)
        .map(|(((name, _), s), se)| BlFittedParameter {
            name: name.clone(),
            value: fitted_at_mean.get(name).unwrap_or(f64::NAN),
            prior: at_mean.get(name).unwrap_or(f64::NAN),
            standard_error: se.map(|e| e * s),
        })
        .collect();
    let rms = |r: &[f64]| (r.iter().map(|x| x * x).sum::<f64>() / r.len() as f64).sqrt();
    Ok(BlFitOutcome {
        fit,
        parameters,
        rms_before: rms(&before),
        rms_after: rms(&after),
        iterations: best.3,
        stop: best.2,
        starts_finite: runs.len(),
        starts_at_best: at_best,
    })
}

/// Standard errors of the offsets (in scales) from `σ² (JᵀJ)⁻¹` with the case residuals'
/// Jacobian at `u` and `σ²` their sum of squares over the degrees of freedom.
fn standard_errors(problem: &Problem, u: &[f64], residuals: &[f64]) -> Vec<Option<f64>> {
    let p = u.len();
    let none = vec![None; p];
    let Ok(j) = problem.jacobian(&u.to_vec()) else {
        return none;
    };
    let n = residuals.len();
    if n <= p {
        return none;
    }
    let sigma2 = residuals.iter().map(|r| r * r).sum::<f64>() / (n - p) as f64;
    let jc = j.subrows(0, n);
    let normal = jc.transpose() * jc;
    let Ok(llt) = normal.llt(faer::Side::Lower) else {
        return none;
    };
    let inv = llt.solve(Mat::<f64>::identity(p, p));
    (0..p)
        .map(|i| {
            let v = inv[(i, i)] * sigma2;
            (v.is_finite() && v >= 0.0).then(|| v.sqrt())
        })
        .collect()
}

impl BlFitOutcome {
    /// The fitted file named `name`, its provenance the inputs, the method and the fit's
    /// figures (every free parameter with its prior and standard error, in the file's
    /// units; the rms before and after; the search).
    pub fn to_fit_file(&self, name: &str, inputs: &[super::refit::InputFile]) -> BlFit {
        let mut fit = self.fit.clone();
        fit.name = name.to_string();
        let mut details = toml::Table::new();
        let files: Vec<toml::Value> = inputs.iter().map(|i| i.to_toml()).collect();
        details.insert("inputs".into(), files.into());
        let mut parameters = toml::Table::new();
        for p in &self.parameters {
            let unit = BlParameters::unit_of(&p.name).unwrap_or(Unit::Plain);
            let show = |v: f64| unit.to_file(v);
            let mut row = toml::Table::new();
            row.insert("value".into(), show(p.value).into());
            row.insert("prior".into(), show(p.prior).into());
            if let Some(se) = p.standard_error {
                row.insert("standard_error".into(), show(se).abs().into());
            }
            parameters.insert(
                crate::aero::beddoes_leishman::fit_file::file_key(&p.name, unit),
                row.into(),
            );
        }
        details.insert("parameters".into(), parameters.into());
        details.insert("rms_before".into(), self.rms_before.into());
        details.insert("rms_after".into(), self.rms_after.into());
        details.insert("iterations".into(), (self.iterations as i64).into());
        details.insert("stop".into(), self.stop.name().into());
        details.insert("starts_finite".into(), (self.starts_finite as i64).into());
        details.insert("starts_at_best".into(), (self.starts_at_best as i64).into());
        fit.provenance = crate::aero::Provenance {
            source: inputs
                .iter()
                .map(|i| i.path.clone())
                .collect::<Vec<_>>()
                .join(", "),
            method: "least squares: offsets of the prior's parameters by bounded Levenberg-Marquardt (argmin) with forward-difference Jacobians, several starts; residuals the harmonics' errors weighted as the loop's rms weighs them, over the loop's range".into(),
            tool_version: format!("stallfit {}", env!("CARGO_PKG_VERSION")),
            notes: Some(format!(
                "Prior: {}. The free parameters are offsets added to the prior's columns at every Mach number.",
                self.fit.name
            )),
            details: Some(details),
            data_range: None,
        };
        fit
    }
}

/// K-fold cross-validation of Beddoes-Leishman fits: each fold's held-out cases predicted
/// by a fit of `prior` to the others (folds as [`super::validate::validate`] makes them),
/// and the fit of all the cases on those cases as the training residual; the regimes by the
/// static stall angle `stall_rad`.
pub fn validate_beddoes_leishman(
    prior: &BlFit,
    cases: &[FitCase],
    folds: usize,
    settings: &BlFitSettings,
    stall_rad: f64,
) -> Result<super::validate::Validation> {
    use super::published::predict_as_published;
    use crate::aero::StallModelFit;
    let fitted: Vec<FitCase> = cases
        .iter()
        .filter(|c| {
            matches!(
                c.coefficient,
                Coefficient::Cl | Coefficient::Cm | Coefficient::Cn
            )
        })
        .cloned()
        .collect();
    let mut predictions = Vec::new();
    for (fold, (test, train)) in super::validate::folds_of(&fitted, folds)?
        .into_iter()
        .enumerate()
    {
        let fit = fit_beddoes_leishman(prior, &train, settings)?.fit;
        let mut p = predict_as_published(
            &StallModelFit::BeddoesLeishman(Box::new(fit)),
            &test,
            stall_rad,
        )?;
        p.iter_mut().for_each(|p| p.fold = fold);
        predictions.extend(p);
    }
    let full = fit_beddoes_leishman(prior, &fitted, settings)?.fit;
    let training = predict_as_published(
        &StallModelFit::BeddoesLeishman(Box::new(full)),
        &fitted,
        stall_rad,
    )?;
    Ok(super::validate::Validation {
        predictions,
        training,
        folds,
        stall_angle_rad: stall_rad,
        published: None,
        family: crate::aero::beddoes_leishman::MODEL_TAG,
    })
}
