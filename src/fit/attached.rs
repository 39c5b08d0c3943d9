//! The linear coefficients identified where the flow is attached, before the stall parameters
//! (ONERA's practice: small-amplitude oscillations at attached angles give `s1, s2, s3, λ1,
//! λ2`; the stall tests then give the static curve's breaks and the r-parabolas).
//!
//! **The rule.** A case is *attached* when its whole cycle lies between the static curve's
//! first negative and first positive break angles (`α0 - αv` and `α0 + αv` inside them): the
//! stall deviation is zero over the cycle, the stall equation is not driven, and the measured
//! response is eqs 3.2-3.3 alone. When the free parameters name any linear coefficient and
//! the set has attached cases, those cases alone identify the free linear coefficients (with
//! the static slope `a0` and the camber constant `cz0` where those are free, as nuisance
//! parameters of this step); the dynamic fit of every case then takes the estimates as the
//! centres of the linear coefficients' prior, their standard errors as its widths (the
//! attached cases enter as the Gaussian their least-squares fit leaves, as a polar does for
//! the static curve). Without attached cases the linear coefficients are fitted with
//! everything else, held near thin-airfoil theory's values by the relative prior.
//!
//! **The solution.** Given `λ1, λ2` the linear part is linear in `cz0, a0, s1, s2, s3`
//! (`C_Z10 = cz0 + a0 θ0`; `C_Z1s, C_Z1c` are sums of `a0 F`, `a0 G`, `k s1`, `k² s2`, `k s3`
//! times the motion): those are solved by weighted linear least squares (the minimum-norm
//! solution in units of the prior's widths, so that a combination the data do not see, such
//! as `s1 - s3` in pure pitch, stays at the prior), and the free `λ`'s by a Nelder-Mead search
//! (argmin) over the rms left by that solution (variable projection). In pure pitch only
//! `s1 + s3` is seen (`α̇ = θ̇`): free one of them.

use super::cases::FitCase;
use super::dynamic::{curve_of_vector, linear_of_vector};
use super::settings::{DynamicFitSettings, FitParameter, PARAMETERS, PRIOR_SCALE_FLOOR};
use crate::aero::{ForceModel, HarmonicMotion, StaticCurve};
use crate::error::{failed, Result};
use argmin::core::{CostFunction, Executor, State};
use argmin::solver::neldermead::NelderMead;
use faer::Mat;
use num_dual::DualSVec64;

/// The parameters this step may estimate: the five that enter linearly given the lag's `λ`'s,
/// then the two `λ`'s.
const STEP: [FitParameter; 7] = [
    FitParameter::Cz0,
    FitParameter::A0,
    FitParameter::S1,
    FitParameter::S2,
    FitParameter::S3,
    FitParameter::Lambda1,
    FitParameter::Lambda2,
];

/// How many of [`STEP`] enter the linear part linearly.
const LINEAR_IN: usize = 5;

/// Iterations of the search over the `λ`'s.
const LAMBDA_ITERATIONS: u64 = 400;

/// Whether a case's whole cycle lies on the attached part of `curve` (see the module's rule).
pub fn is_attached(case: &FitCase, curve: &StaticCurve) -> bool {
    let (a0, av) = (case.motion.alpha0_rad, case.motion.alphav_rad.abs());
    let positive = curve.hinges().next().map_or(f64::INFINITY, |h| h.0);
    let negative = curve
        .negative_hinges()
        .next()
        .map_or(f64::NEG_INFINITY, |h| h.0);
    a0 + av <= positive && a0 - av >= negative
}

/// The linear coefficients identified from the attached cases.
#[derive(Debug, Clone, PartialEq)]
pub struct AttachedIdentification {
    /// Labels of the attached cases that carried them.
    pub cases: Vec<String>,
    /// Each free parameter of the step: its estimate (the parameter vector's units) and
    /// standard error from those cases' information alone (NaN where they do not determine
    /// it, as `s1` and `s3` apart in pure pitch).
    pub estimates: Vec<(FitParameter, f64, f64)>,
    /// rms of the weighted harmonic residuals of the attached cases.
    pub rms: f64,
}

impl std::fmt::Display for AttachedIdentification {
    /// `identified from 4 attached cases (rms 1.2e-3): s2 1.571 ± 0.004, ...`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "identified from {} attached case{} (rms {:.3e}):",
            self.cases.len(),
            if self.cases.len() == 1 { "" } else { "s" },
            self.rms
        )?;
        for (i, (p, v, se)) in self.estimates.iter().enumerate() {
            let sep = if i == 0 { " " } else { ", " };
            write!(f, "{sep}{} {v:.6} ± {se:.2e}", p.name())?;
        }
        Ok(())
    }
}

/// The step's problem: the attached cases, the prior vector, the free parameters of the step
/// and the prior's widths.
struct AttachedProblem<'a> {
    cases: Vec<&'a FitCase>,
    prior: [f64; PARAMETERS],
    /// Free parameters of the step among the linear-in ones, by place in [`STEP`].
    free_linear: Vec<usize>,
    /// Free `λ`'s, by place in [`STEP`].
    free_lambda: Vec<usize>,
    /// The prior's width of each of [`STEP`] (parameter units).
    widths: [f64; 7],
    /// Weight of the prior rows (the expected error of one harmonic; 0: none).
    sigma: f64,
    weights: [f64; 5],
    lower: [f64; PARAMETERS],
    upper: [f64; PARAMETERS],
}

impl AttachedProblem<'_> {
    /// The weighted residuals (model minus data, 5 per case) at `p` and their derivatives with
    /// respect to each of [`STEP`] (exact: dual numbers).
    fn rows(&self, p: &[f64; PARAMETERS]) -> (Vec<f64>, Mat<f64>) {
        let mut x: [DualSVec64<7>; PARAMETERS] = p.map(DualSVec64::from_re);
        for (k, q) in STEP.iter().enumerate() {
            x[q.index()] = DualSVec64::from_re(p[q.index()]).derivative(k);
        }
        let model = ForceModel {
            linear: linear_of_vector(&x),
            static_curve: curve_of_vector(&x),
        };
        let n = 5 * self.cases.len();
        let mut r = Vec::with_capacity(n);
        let mut j = Mat::<f64>::zeros(n, STEP.len());
        for (i, c) in self.cases.iter().enumerate() {
            let motion = HarmonicMotion::pure_pitch(
                DualSVec64::from_re(c.motion.alpha0_rad),
                DualSVec64::from_re(c.motion.alphav_rad),
            );
            let k = DualSVec64::from_re(c.motion.reduced_frequency);
            let m = model.linear_response(&motion, k).to_array();
            let d = c.harmonics.to_array();
            for h in 0..5 {
                let w = self.weights[h];
                r.push((m[h].re - d[h]) * w);
                if let Some(e) = m[h].eps.0.as_ref() {
                    for col in 0..STEP.len() {
                        j[(5 * i + h, col)] = e[col] * w;
                    }
                }
            }
        }
        (r, j)
    }

    /// The prior vector with the `λ`'s of `lambdas` (in the order of `free_lambda`), clamped
    /// to their bounds.
    fn with_lambdas(&self, lambdas: &[f64]) -> [f64; PARAMETERS] {
        let mut p = self.prior;
        for (&s, &l) in self.free_lambda.iter().zip(lambdas) {
            let i = STEP[s].index();
            p[i] = l.clamp(self.lower[i], self.upper[i]);
        }
        p
    }

    /// Solves the linear-in parameters at the `λ`'s of `p` (from the prior's values of the
    /// others): the minimum-norm weighted least-squares solution in units of the prior's
    /// widths, with the prior rows when `sigma > 0`. Returns the solved vector and the
    /// data rows' sum of squares.
    fn solve_linear(&self, p: [f64; PARAMETERS]) -> Result<([f64; PARAMETERS], f64)> {
        let (r0, j) = self.rows(&p);
        let n = r0.len();
        let f = self.free_linear.len();
        if f == 0 {
            return Ok((p, r0.iter().map(|x| x * x).sum()));
        }
        let extra = if self.sigma > 0.0 { f } else { 0 };
        let a = Mat::<f64>::from_fn(n + extra, f, |row, col| {
            let s = self.free_linear[col];
            if row < n {
                j[(row, s)] * self.widths[s]
            } else if row - n == col {
                self.sigma
            } else {
                0.0
            }
        });
        let b: Vec<f64> = (0..n + extra)
            .map(|row| if row < n { -r0[row] } else { 0.0 })
            .collect();
        let z = min_norm_solution(&a, &b)?;
        let mut solved = p;
        for (col, &s) in self.free_linear.iter().enumerate() {
            let i = STEP[s].index();
            solved[i] = (p[i] + self.widths[s] * z[col]).clamp(self.lower[i], self.upper[i]);
        }
        let (r, _) = self.rows(&solved);
        Ok((solved, r.iter().map(|x| x * x).sum()))
    }

    /// The rms (data and prior rows) left by the linear solution at the `λ`'s.
    fn projected_rms(&self, lambdas: &[f64]) -> Result<f64> {
        let p = self.with_lambdas(lambdas);
        let (solved, ssr) = self.solve_linear(p)?;
        let prior_ss: f64 = STEP
            .iter()
            .enumerate()
            .filter(|(s, _)| self.free_linear.contains(s) || self.free_lambda.contains(s))
            .map(|(s, q)| {
                let i = q.index();
                (self.sigma * (solved[i] - self.prior[i]) / self.widths[s]).powi(2)
            })
            .sum();
        Ok(((ssr + prior_ss) / (5 * self.cases.len()) as f64).sqrt())
    }
}

/// The minimum-norm least-squares solution of `a z ≈ b` by the SVD (singular values below
/// 1e-12 of the largest are taken as zero).
fn min_norm_solution(a: &Mat<f64>, b: &[f64]) -> Result<Vec<f64>> {
    let svd = a
        .thin_svd()
        .map_err(|e| failed("the attached cases' design matrix", format_args!("{e:?}")))?;
    let (u, s, v) = (svd.U(), svd.S(), svd.V());
    let k = a.ncols();
    let smax = (0..k).map(|i| s[i]).fold(0.0, f64::max);
    let mut z = vec![0.0; k];
    for i in 0..k {
        if s[i] <= 1e-12 * smax || s[i] == 0.0 {
            continue;
        }
        let ub: f64 = (0..a.nrows()).map(|r| u[(r, i)] * b[r]).sum::<f64>() / s[i];
        for (c, zc) in z.iter_mut().enumerate() {
            *zc += v[(c, i)] * ub;
        }
    }
    Ok(z)
}

/// Identifies the free linear coefficients from the attached cases of `cases` (the rule of
/// the module, on the static curve of `prior`); `None` when no linear coefficient is free or
/// no case is attached.
pub fn identify_linear(
    cases: &[FitCase],
    prior: &[f64; PARAMETERS],
    settings: &DynamicFitSettings,
) -> Result<Option<AttachedIdentification>> {
    if !settings.free.iter().any(|p| p.is_linear()) {
        return Ok(None);
    }
    let curve = curve_with_prior_sides(prior, settings);
    let attached: Vec<&FitCase> = cases.iter().filter(|c| is_attached(c, &curve)).collect();
    if attached.is_empty() {
        return Ok(None);
    }
    let free_at = |range: std::ops::Range<usize>| -> Vec<usize> {
        range
            .filter(|&s| settings.free.contains(&STEP[s]))
            .collect()
    };
    // The prior's widths as the dynamic fit takes them: absolute where given (a polar's
    // standard errors), else relative to the prior's value.
    let widths = std::array::from_fn(|s| {
        let i = STEP[s].index();
        let relative = settings.prior.map_or(1.0, |g| g.relative_width);
        settings
            .prior
            .and_then(|g| g.absolute_widths[i])
            .filter(|w| w.is_finite() && *w > 0.0)
            .unwrap_or(relative * prior[i].abs().max(PRIOR_SCALE_FLOOR))
    });
    let mut problem = AttachedProblem {
        cases: attached,
        prior: *prior,
        free_linear: free_at(0..LINEAR_IN),
        free_lambda: free_at(LINEAR_IN..STEP.len()),
        widths,
        sigma: 0.0,
        weights: settings.harmonic_weights,
        lower: settings.lower,
        upper: settings.upper,
    };
    // The prior's weight: the given harmonic error, or the data's own (the rms of the
    // solution without the prior), as the dynamic fit takes it.
    if let Some(g) = settings.prior {
        problem.sigma = if g.harmonic_error > 0.0 {
            g.harmonic_error
        } else {
            let plain = search_lambdas(&problem)?;
            problem.projected_rms(&plain)?
        };
    }
    let lambdas = search_lambdas(&problem)?;
    let (solved, ssr) = problem.solve_linear(problem.with_lambdas(&lambdas))?;
    Ok(Some(statistics(&problem, &solved, ssr)))
}

/// The static curve of `prior` with the negative side the settings hold.
fn curve_with_prior_sides(prior: &[f64; PARAMETERS], settings: &DynamicFitSettings) -> StaticCurve {
    super::dynamic::curve_with_negative_stall(prior, settings.negative_stall.as_ref())
}

/// The free `λ`'s minimising the projected rms (the prior's when none is free).
fn search_lambdas(problem: &AttachedProblem) -> Result<Vec<f64>> {
    let start: Vec<f64> = problem
        .free_lambda
        .iter()
        .map(|&s| problem.prior[STEP[s].index()])
        .collect();
    if start.is_empty() {
        return Ok(start);
    }
    // The simplex: the start and a step of a quarter of each λ's own size along each axis.
    let mut simplex = vec![start.clone()];
    for d in 0..start.len() {
        let mut v = start.clone();
        v[d] += 0.25 * start[d].abs().max(0.05);
        simplex.push(v);
    }
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(0.0)
        .map_err(|e| failed("the λ search", e))?;
    let result = Executor::new(ProblemRef(problem), solver)
        .configure(|s| s.max_iters(LAMBDA_ITERATIONS))
        .run()
        .map_err(|e| failed("the λ search", e))?;
    let best = result.state().get_best_param().cloned().unwrap_or(start);
    Ok(best)
}

/// A borrowed problem as argmin's cost function (the executor owns what it is given).
struct ProblemRef<'a, 'b>(&'a AttachedProblem<'b>);

impl CostFunction for ProblemRef<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;
    /// The projected rms; a solution that fails costs infinity (the simplex moves away).
    fn cost(&self, lambdas: &Vec<f64>) -> std::result::Result<f64, argmin::core::Error> {
        Ok(self.0.projected_rms(lambdas).unwrap_or(f64::INFINITY))
    }
}

/// The estimates and their standard errors from the attached cases' information alone
/// (`s² (JᵀJ)⁺` of the data rows, `s²` the residual variance), as the dynamic fit judges
/// every parameter.
fn statistics(
    problem: &AttachedProblem,
    solved: &[f64; PARAMETERS],
    ssr: f64,
) -> AttachedIdentification {
    let (_, j) = problem.rows(solved);
    let free: Vec<usize> = problem
        .free_linear
        .iter()
        .chain(&problem.free_lambda)
        .copied()
        .collect();
    let n = j.nrows();
    let dof = n as f64 - free.len() as f64;
    let s2 = if dof > 0.0 { ssr / dof } else { f64::NAN };
    let jf = Mat::<f64>::from_fn(n.max(free.len()), free.len(), |r, c| {
        if r < n {
            j[(r, free[c])]
        } else {
            0.0
        }
    });
    let covariance = super::dynamic::scaled_covariance(&jf, s2)
        .map(|(cov, _)| cov)
        .unwrap_or_else(|_| vec![vec![f64::NAN; free.len()]; free.len()]);
    let estimates = free
        .iter()
        .enumerate()
        .filter(|(_, &s)| STEP[s].is_linear())
        .map(|(c, &s)| {
            let var = covariance[c][c];
            let se = if var.is_finite() && var < 1e200 {
                var.max(0.0).sqrt()
            } else {
                f64::NAN
            };
            (STEP[s], solved[STEP[s].index()], se)
        })
        .collect();
    AttachedIdentification {
        cases: problem.cases.iter().map(|c| c.label.clone()).collect(),
        estimates,
        rms: (ssr / n as f64).sqrt(),
    }
}

/// The prior vector and settings for the dynamic fit of every case after the attached cases
/// identified the linear coefficients: each estimate the centre of its prior, its standard
/// error (floored at 1e-9 of its scale, capped at the relative prior's width) the prior's
/// width; in plain least squares (no prior) the estimates are held.
pub(super) fn with_identification(
    prior: [f64; PARAMETERS],
    settings: &DynamicFitSettings,
    found: &AttachedIdentification,
) -> ([f64; PARAMETERS], DynamicFitSettings) {
    let mut v = prior;
    let mut s = settings.clone();
    for &(p, value, se) in &found.estimates {
        let i = p.index();
        let scale = prior[i].abs().max(PRIOR_SCALE_FLOOR);
        v[i] = value;
        match s.prior.as_mut() {
            Some(g) => {
                let relative = g.relative_width * scale;
                let width = if se.is_finite() {
                    se.clamp(1e-9 * scale, relative)
                } else {
                    relative
                };
                g.absolute_widths[i] = Some(width);
            }
            None => s.free.retain(|&f| f != p),
        }
    }
    (v, s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::{FitTable, PitchOscillation};
    use crate::signal::Coefficient;

    /// Harmonics of the linear part of `model` for pure-pitch motions `(α0, αv deg, k)`.
    fn cases_of(model: &ForceModel, motions: &[(f64, f64, f64)]) -> Vec<FitCase> {
        motions
            .iter()
            .enumerate()
            .map(|(i, &(a0, av, k))| {
                let motion = HarmonicMotion::pure_pitch(a0.to_radians(), av.to_radians());
                FitCase {
                    label: format!("{}", i + 1),
                    coefficient: Coefficient::Cl,
                    motion: PitchOscillation {
                        alpha0_rad: a0.to_radians(),
                        alphav_rad: av.to_radians(),
                        reduced_frequency: k,
                    },
                    harmonics: model.linear_response(&motion, k),
                    line: i as u64 + 2,
                    loop_floor: None,
                    loop_range: None,
                    flow: Default::default(),
                }
            })
            .collect()
    }

    #[test]
    fn pure_pitch_sees_the_sum_of_s1_and_s3_and_leaves_their_split_to_the_prior() {
        // Table 5's lift (s1 = 3.142, s3 = 0) made with s3 = 0.358: the sum 3.5 is what pure
        // pitch shows (α̇ = θ̇ in eq 3.2). Freed together, the two come back with that sum
        // and the split of least change in units of the prior's widths (3.142 and the floor
        // 0.1 relative): s1 takes 3.142² / (3.142² + 0.1²) of the change.
        let table = FitTable::chen1993_table5();
        let mut truth = table.model().lift;
        truth.linear.s3 = 0.358;
        let cases = cases_of(
            &truth,
            &[(0.0, 2.0, 0.05), (3.0, 4.0, 0.1), (5.0, 3.0, 0.2)],
        );
        let prior = super::super::dynamic::parameter_vector(
            &table.lift.static_curve(),
            &table.lift.r_parabolas,
            &table.lift.linear(),
        );
        let settings = DynamicFitSettings {
            free: vec![FitParameter::S1, FitParameter::S3],
            prior: None,
            ..Default::default()
        };
        let found = identify_linear(&cases, &prior, &settings)
            .unwrap()
            .expect("every case is attached");
        assert_eq!(found.cases.len(), 3);
        let (s1, s3) = (found.estimates[0].1, found.estimates[1].1);
        assert!((s1 + s3 - 3.5).abs() < 1e-9, "s1 + s3 = {}", s1 + s3);
        let share = 3.142f64.powi(2) / (3.142f64.powi(2) + 0.01);
        assert!((s1 - (3.142 + share * 0.358)).abs() < 1e-9, "s1 = {s1}");
        // Apart, neither is determined.
        assert!(found.estimates.iter().all(|e| e.2.is_nan()), "{found}");
    }

    #[test]
    fn a_case_reaching_the_stall_angle_is_not_attached() {
        // Table 5's curve breaks at ±10 deg.
        let curve = FitTable::chen1993_table5().lift.static_curve();
        let model = FitTable::chen1993_table5().model().lift;
        let cases = cases_of(
            &model,
            &[(5.0, 5.0, 0.1), (5.0, 5.1, 0.1), (-6.0, 4.5, 0.1)],
        );
        let attached: Vec<bool> = cases.iter().map(|c| is_attached(c, &curve)).collect();
        assert_eq!(attached, [true, false, false]);
    }
}
