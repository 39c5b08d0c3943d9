//! Levenberg-Marquardt with bounds, as an argmin `Solver`.
//!
//! argmin 0.11 has Gauss-Newton (with and without line search) but no Levenberg-Marquardt.
//! Gauss-Newton fails exactly where this fit needs help: the thesis's six cases leave some
//! r-coefficients nearly unidentified, so `JᵀJ` is close to singular and an undamped step
//! is huge. The damped step `(JᵀJ + μ diag(JᵀJ)) δ = -Jᵀ r` stays finite, and bounds are kept
//! by projecting each trial point into the box. The damping follows the gain ratio `ρ` of the
//! actual to the predicted decrease of the cost (Nielsen's rule, in Madsen, Nielsen and
//! Tingleff, *Methods for Non-Linear Least Squares Problems*, 2004, eq 2.21): a step that
//! gains what the linear model promised lowers it, one that overshoots a curved valley raises
//! it, so the solver does not zig-zag across the valley in steps that each gain 1e-9 of the
//! cost.
//!
//! Gauss-Newton's `JᵀJ` leaves out the residuals' curvature `Σ r_i ∇²r_i`, which is not small
//! where the residuals are not (a model fitted to measured loops misses them by 0.02-0.07):
//! near the minimum it then converges only linearly, each step leaving 0.2-0.65 of the
//! distance that was left (the ONERA fit with r at the instantaneous deviation crawled 20-40
//! iterations from a relative cost change of 1e-6 down to `ftol`). As NL2SOL does (Dennis, Gay and Welsch, *ACM
//! TOMS* 7, 1981), a secant estimate `S` of that term is kept from the gradients seen, and
//! each step is taken with `JᵀJ + S` or with `JᵀJ`, whichever model predicted the last step's
//! decrease better; with `S` the convergence is superlinear, and the fits end at the same
//! minima as Gauss-Newton's.
//!
//! The problem (residuals and Jacobian) is an argmin `Operator + Jacobian`; this struct holds
//! the hyper-parameters, the damping and the secant state; argmin's `Executor` owns the loop,
//! the iteration limit and the stopping reason.

use argmin::core::{
    Error, IterState, Jacobian, Operator, Problem, Solver, State, TerminationReason,
    TerminationStatus, KV,
};
use faer::prelude::*;
use faer::Mat;

/// Why a run of the solver stopped.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
#[serde(into = "String")]
pub enum LmStop {
    /// The largest gradient component fell below `gtol`.
    GradientBelowGtol,
    /// Every parameter sits on a bound with its descent pointing out of the box.
    EveryParameterAtBound,
    /// The step fell below `xtol` relative.
    StepBelowXtol,
    /// The relative decrease of the cost fell below `ftol`.
    CostChangeBelowFtol,
    /// No step lowered the cost even with large damping (a minimum to rounding).
    NoDecrease,
    /// The cost reached zero.
    ZeroCost,
    /// argmin's iteration limit.
    IterationLimit,
    /// Anything else argmin reports (its own words).
    Other(String),
}

impl LmStop {
    /// The stop in words, as fit files record it (`cost change below ftol`).
    pub fn name(&self) -> &str {
        match self {
            Self::GradientBelowGtol => "gradient below gtol",
            Self::EveryParameterAtBound => "every parameter held at a bound",
            Self::StepBelowXtol => "step below xtol",
            Self::CostChangeBelowFtol => "cost change below ftol",
            Self::NoDecrease => {
                "no decrease found even with large damping (at a minimum to rounding)"
            }
            Self::ZeroCost => "Target cost value reached",
            Self::IterationLimit => "Maximum number of iterations reached",
            Self::Other(words) => words,
        }
    }

    /// The stop argmin reports at the end of a run.
    pub fn of(status: &TerminationStatus) -> Self {
        let words = status.to_string();
        [
            Self::GradientBelowGtol,
            Self::EveryParameterAtBound,
            Self::StepBelowXtol,
            Self::CostChangeBelowFtol,
            Self::NoDecrease,
            Self::ZeroCost,
            Self::IterationLimit,
        ]
        .into_iter()
        .find(|s| s.name() == words)
        .unwrap_or(Self::Other(words))
    }

    fn exit(self) -> TerminationReason {
        TerminationReason::SolverExit(self.name().to_string())
    }
}

impl From<LmStop> for String {
    fn from(s: LmStop) -> String {
        s.name().to_string()
    }
}

impl std::fmt::Display for LmStop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The state argmin keeps for this solver: parameters, Jacobian rows and residuals.
pub type LmState = IterState<Vec<f64>, (), Mat<f64>, (), Vec<f64>, f64>;

/// Settings of the solver.
#[derive(Debug, Clone, PartialEq)]
pub struct LevenbergMarquardt {
    /// Lower bound of each parameter.
    pub lower: Vec<f64>,
    /// Upper bound of each parameter.
    pub upper: Vec<f64>,
    /// Initial damping `μ` relative to `diag(JᵀJ)` (1e-3).
    pub initial_damping: f64,
    /// Stop when the step is below `xtol (|p| + xtol)` (1e-12).
    pub xtol: f64,
    /// Stop when the relative decrease of the cost is below `ftol` (1e-10). Near the optimum
    /// a relative change `δ` of the sum of squares moves the parameters by about
    /// `sqrt(δ (n - p))` standard errors (`n` residuals, `p` parameters): 1e-10 is 2e-4 of a
    /// standard error at 400 residuals, while a flat valley crawled in steps of that size
    /// took hundreds of iterations more (MINPACK and scipy stop at 1.5e-8).
    pub ftol: f64,
    /// Stop when `|Jᵀ r|∞` is below `gtol` (1e-14).
    pub gtol: f64,
    damping: f64,
    /// Growth factor of the damping after a rejected step (Nielsen's `ν`).
    growth: f64,
    /// The secant estimate of the residuals' curvature term and what it is updated from.
    secant: Option<Secant>,
    /// Whether the next step uses the augmented model (the last step's prediction by it was
    /// closer to the actual decrease than the Gauss-Newton model's).
    augmented: bool,
}

/// Dennis, Gay and Welsch's (1981, NL2SOL) secant estimate `S` of `Σ r_i ∇²r_i`, the part of
/// the cost's Hessian that `JᵀJ` leaves out, with the point, Jacobian and gradient it was
/// last updated at.
#[derive(Debug, Clone, PartialEq)]
struct Secant {
    p: Vec<f64>,
    j: Mat<f64>,
    g: Mat<f64>,
    s: Mat<f64>,
}

impl LevenbergMarquardt {
    /// A solver for parameters within `[lower, upper]` (use infinities for no bound).
    pub fn new(lower: Vec<f64>, upper: Vec<f64>) -> Result<Self, Error> {
        if lower.len() != upper.len() {
            return Err(argmin::core::ArgminError::InvalidParameter {
                text: "LevenbergMarquardt: lower and upper bounds differ in length".into(),
            }
            .into());
        }
        if lower
            .iter()
            .zip(&upper)
            .any(|(l, u)| l.is_nan() || u.is_nan() || l > u)
        {
            return Err(argmin::core::ArgminError::InvalidParameter {
                text: "LevenbergMarquardt: every lower bound must be at most its upper bound"
                    .into(),
            }
            .into());
        }
        Ok(Self {
            lower,
            upper,
            initial_damping: 1e-3,
            xtol: 1e-12,
            ftol: 1e-10,
            gtol: 1e-14,
            damping: 1e-3,
            growth: 2.0,
            secant: None,
            augmented: false,
        })
    }

    /// The secant estimate `S` at `p` (Jacobian `j`, residuals `r`, gradient `g = jᵀ r`),
    /// updated from the last accepted step by Dennis, Gay and Welsch's (1981) rule with
    /// NL2SOL's sizing: with the step `s`, `y = g - g_prev` and `y# = (j - j_prev)ᵀ r` (the
    /// change of the gradient that `JᵀJ` does not explain), `S` is first scaled by
    /// `τ = min(1, |sᵀy#| / |sᵀSs|)`, then `S + (w yᵀ + y wᵀ)/(yᵀs) - (wᵀs) y yᵀ/(yᵀs)²` with
    /// `w = y# - Ss` (skipped when `yᵀs` is not positive). Zero at the first iteration.
    fn update_secant(&mut self, p: &[f64], j: &Mat<f64>, r: &Mat<f64>, g: &Mat<f64>) -> Mat<f64> {
        let n = p.len();
        let mut s = Mat::<f64>::zeros(n, n);
        if let Some(prev) = &self.secant {
            s = prev.s.clone();
            let step = Mat::<f64>::from_fn(n, 1, |i, _| p[i] - prev.p[i]);
            let ysharp = (j - &prev.j).transpose() * r;
            let y = g - &prev.g;
            let curvature = (step.transpose() * (&s * &step))[(0, 0)];
            let seen = (step.transpose() * &ysharp)[(0, 0)];
            if curvature.abs() > 0.0 {
                s = &s * faer::Scale((seen.abs() / curvature.abs()).min(1.0));
            }
            let w = &ysharp - &s * &step;
            let ys = (y.transpose() * &step)[(0, 0)];
            if ys > 0.0 {
                let ws = (w.transpose() * &step)[(0, 0)];
                s = &s + (&w * y.transpose() + &y * w.transpose()) * faer::Scale(1.0 / ys)
                    - (&y * y.transpose()) * faer::Scale(ws / (ys * ys));
            }
        }
        self.secant = Some(Secant {
            p: p.to_vec(),
            j: j.clone(),
            g: g.clone(),
            s: s.clone(),
        });
        s
    }

    /// The active set's complement: the parameters not held on a bound (a parameter on a
    /// bound whose descent direction points out of the box is held there).
    fn free_set(&self, p: &[f64], g: &Mat<f64>) -> Vec<usize> {
        (0..p.len())
            .filter(|&i| {
                let at_lower = p[i] <= self.lower[i] && g[(i, 0)] > 0.0;
                let at_upper = p[i] >= self.upper[i] && g[(i, 0)] < 0.0;
                !(at_lower || at_upper)
            })
            .collect()
    }

    /// The damped step of the free parameters, `(A [+ S] + μ diag A)⁻¹ g` on them (zero for
    /// the held ones); `None` when the damped matrix is not positive definite.
    fn damped_step(
        &self,
        a: &Mat<f64>,
        s_mat: &Mat<f64>,
        g: &Mat<f64>,
        free: &[usize],
        dmax: f64,
    ) -> Option<Mat<f64>> {
        let nf = free.len();
        let augmented = self.augmented;
        let mut damped = Mat::<f64>::from_fn(nf, nf, |i, k| {
            let (fi, fk) = (free[i], free[k]);
            a[(fi, fk)] + if augmented { s_mat[(fi, fk)] } else { 0.0 }
        });
        for i in 0..nf {
            let d = a[(free[i], free[i])];
            damped[(i, i)] += self.damping * d.max(1e-12 * dmax);
        }
        let gf = Mat::<f64>::from_fn(nf, 1, |i, _| g[(free[i], 0)]);
        let reduced = damped.llt(faer::Side::Lower).ok()?.solve(&gf);
        let mut step = Mat::<f64>::zeros(a.nrows(), 1);
        for (i, &fi) in free.iter().enumerate() {
            step[(fi, 0)] = reduced[(i, 0)];
        }
        Some(step)
    }

    fn project(&self, p: &mut [f64]) {
        for ((x, l), u) in p.iter_mut().zip(&self.lower).zip(&self.upper) {
            *x = x.clamp(*l, *u);
        }
    }
}

fn cost(r: &[f64]) -> f64 {
    0.5 * r.iter().map(|x| x * x).sum::<f64>()
}

impl<O> Solver<O, LmState> for LevenbergMarquardt
where
    O: Operator<Param = Vec<f64>, Output = Vec<f64>>
        + Jacobian<Param = Vec<f64>, Jacobian = Mat<f64>>,
{
    fn name(&self) -> &str {
        "Levenberg-Marquardt (bounded)"
    }

    fn init(
        &mut self,
        problem: &mut Problem<O>,
        mut state: LmState,
    ) -> Result<(LmState, Option<KV>), Error> {
        let p = state
            .take_param()
            .ok_or_else(|| argmin::core::ArgminError::NotInitialized {
                text: "LevenbergMarquardt needs a start; set it with `configure(|s| s.param(..))`"
                    .into(),
            })?;
        if p.len() != self.lower.len() {
            return Err(argmin::core::ArgminError::InvalidParameter {
                text: format!(
                    "LevenbergMarquardt: {} parameters but {} bounds",
                    p.len(),
                    self.lower.len()
                ),
            }
            .into());
        }
        if let Some(i) = (0..p.len())
            .find(|&i| p[i] < self.lower[i] || p[i] > self.upper[i] || !p[i].is_finite())
        {
            return Err(argmin::core::ArgminError::InvalidParameter {
                text: format!(
                    "LevenbergMarquardt: the start of parameter {i} ({}) lies outside its bounds [{}, {}]",
                    p[i], self.lower[i], self.upper[i]
                ),
            }
            .into());
        }
        self.damping = self.initial_damping;
        self.growth = 2.0;
        self.secant = None;
        self.augmented = false;
        let r = problem.apply(&p)?;
        let c = cost(&r);
        Ok((state.param(p).residuals(r).cost(c), None))
    }

    fn next_iter(
        &mut self,
        problem: &mut Problem<O>,
        state: LmState,
    ) -> Result<(LmState, Option<KV>), Error> {
        let p = state.get_param().cloned().expect("set in init");
        let r = state.get_residuals().cloned().expect("set in init");
        let c0 = state.get_cost();
        let j = problem.jacobian(&p)?;
        let n = p.len();
        let m = j.nrows();
        let rv = Mat::<f64>::from_fn(m, 1, |i, _| r[i]);
        let a = j.transpose() * &j;
        let g = j.transpose() * &rv;
        let gmax = (0..n).map(|i| g[(i, 0)].abs()).fold(0.0, f64::max);
        if gmax < self.gtol {
            return Ok((state.terminate_with(LmStop::GradientBelowGtol.exit()), None));
        }
        let dmax = (0..n).map(|i| a[(i, i)]).fold(0.0, f64::max).max(1e-300);
        let s_mat = self.update_secant(&p, &j, &rv, &g);
        // Active set: parameters on a bound whose descent direction points out of the box are
        // held there; the damped system is solved for the others.
        let free = self.free_set(&p, &g);
        if free.is_empty() {
            return Ok((
                state.terminate_with(LmStop::EveryParameterAtBound.exit()),
                None,
            ));
        }
        for _ in 0..40 {
            let Some(step) = self.damped_step(&a, &s_mat, &g, &free, dmax) else {
                // An augmented matrix that is not positive definite: the Gauss-Newton one.
                if self.augmented {
                    self.augmented = false;
                } else {
                    self.damping *= 10.0;
                }
                continue;
            };
            let mut trial: Vec<f64> = (0..n).map(|i| p[i] - step[(i, 0)]).collect();
            self.project(&mut trial);
            let rt = problem.apply(&trial)?;
            let ct = cost(&rt);
            // The decrease the linear model predicts for the step taken (after projection),
            // `gᵀδ - ½ δᵀAδ` with `δ = p - trial`.
            let taken = Mat::<f64>::from_fn(n, 1, |i, _| p[i] - trial[i]);
            // Both models' predictions; the next step takes the one closer to the decrease
            // found (NL2SOL's model switch).
            let linear = (taken.transpose() * &g)[(0, 0)];
            let gn = linear - 0.5 * (taken.transpose() * (&a * &taken))[(0, 0)];
            let full = gn - 0.5 * (taken.transpose() * (&s_mat * &taken))[(0, 0)];
            let predicted = if self.augmented { full } else { gn };
            if ct.is_finite() && full.is_finite() {
                self.augmented = ((c0 - ct) - full).abs() < ((c0 - ct) - gn).abs();
            }
            if ct.is_finite() && ct <= c0 {
                let dx = trial
                    .iter()
                    .zip(&p)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                let px = p.iter().map(|x| x.abs()).fold(0.0, f64::max);
                let rho = if predicted > 0.0 {
                    (c0 - ct) / predicted
                } else {
                    1.0
                };
                self.damping =
                    (self.damping * (1.0 / 3.0f64).max(1.0 - (2.0 * rho - 1.0).powi(3))).max(1e-15);
                self.growth = 2.0;
                let mut next = state.param(trial).residuals(rt).cost(ct);
                if dx <= self.xtol * (px + self.xtol) {
                    next = next.terminate_with(LmStop::StepBelowXtol.exit());
                } else if c0 - ct <= self.ftol * c0 {
                    next = next.terminate_with(LmStop::CostChangeBelowFtol.exit());
                }
                return Ok((next, None));
            }
            self.damping *= self.growth;
            self.growth *= 2.0;
        }
        Ok((state.terminate_with(LmStop::NoDecrease.exit()), None))
    }

    fn terminate(&mut self, state: &LmState) -> TerminationStatus {
        if state.get_cost() == 0.0 {
            return TerminationStatus::Terminated(TerminationReason::TargetCostReached);
        }
        TerminationStatus::NotTerminated
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use argmin::core::Executor;

    /// Rosenbrock as least squares: r = (10 (y - x²), 1 - x), minimum at (1, 1).
    struct Rosenbrock;
    impl Operator for Rosenbrock {
        type Param = Vec<f64>;
        type Output = Vec<f64>;
        fn apply(&self, p: &Vec<f64>) -> Result<Vec<f64>, Error> {
            Ok(vec![10.0 * (p[1] - p[0] * p[0]), 1.0 - p[0]])
        }
    }
    impl Jacobian for Rosenbrock {
        type Param = Vec<f64>;
        type Jacobian = Mat<f64>;
        fn jacobian(&self, p: &Vec<f64>) -> Result<Mat<f64>, Error> {
            let rows = [[-20.0 * p[0], 10.0], [-1.0, 0.0]];
            Ok(Mat::from_fn(2, 2, |i, k| rows[i][k]))
        }
    }

    #[test]
    fn solves_rosenbrock_and_respects_bounds() {
        let inf = f64::INFINITY;
        let lm = LevenbergMarquardt::new(vec![-inf, -inf], vec![inf, inf]).unwrap();
        let res = Executor::new(Rosenbrock, lm)
            .configure(|s| s.param(vec![-1.2, 1.0]).max_iters(200))
            .run()
            .unwrap();
        let p = res.state().get_best_param().unwrap();
        assert!(
            (p[0] - 1.0).abs() < 1e-8 && (p[1] - 1.0).abs() < 1e-8,
            "{p:?}"
        );
        // With x ≤ 0.5 the constrained minimum lies on the bound.
        let lm = LevenbergMarquardt::new(vec![-inf, -inf], vec![0.5, inf]).unwrap();
        let res = Executor::new(Rosenbrock, lm)
            .configure(|s| s.param(vec![-1.2, 1.0]).max_iters(500))
            .run()
            .unwrap();
        let p = res.state().get_best_param().unwrap();
        assert!(
            (p[0] - 0.5).abs() < 1e-12 && (p[1] - 0.25).abs() < 1e-6,
            "{p:?}"
        );
        // A start outside the bounds is refused.
        let lm = LevenbergMarquardt::new(vec![0.0, 0.0], vec![1.0, 1.0]).unwrap();
        assert!(Executor::new(Rosenbrock, lm)
            .configure(|s| s.param(vec![2.0, 0.5]))
            .run()
            .is_err());
    }

    /// Jennrich and Sampson's problem (Moré, Garbow and Hillstrom 1981, problem 6, m = 10):
    /// `r_i = 2 + 2i - (e^{i x1} + e^{i x2})`.
    struct JennrichSampson;
    impl Operator for JennrichSampson {
        type Param = Vec<f64>;
        type Output = Vec<f64>;
        fn apply(&self, p: &Vec<f64>) -> Result<Vec<f64>, Error> {
            Ok((1..=10)
                .map(|i| {
                    let t = i as f64;
                    2.0 + 2.0 * t - ((t * p[0]).exp() + (t * p[1]).exp())
                })
                .collect())
        }
    }
    impl Jacobian for JennrichSampson {
        type Param = Vec<f64>;
        type Jacobian = Mat<f64>;
        fn jacobian(&self, p: &Vec<f64>) -> Result<Mat<f64>, Error> {
            Ok(Mat::from_fn(10, 2, |i, k| {
                let t = (i + 1) as f64;
                -t * (t * p[k]).exp()
            }))
        }
    }

    /// Freudenstein and Roth's problem (Moré, Garbow and Hillstrom 1981, problem 2).
    struct FreudensteinRoth;
    impl Operator for FreudensteinRoth {
        type Param = Vec<f64>;
        type Output = Vec<f64>;
        fn apply(&self, p: &Vec<f64>) -> Result<Vec<f64>, Error> {
            let (x1, x2) = (p[0], p[1]);
            Ok(vec![
                -13.0 + x1 + ((5.0 - x2) * x2 - 2.0) * x2,
                -29.0 + x1 + ((x2 + 1.0) * x2 - 14.0) * x2,
            ])
        }
    }
    impl Jacobian for FreudensteinRoth {
        type Param = Vec<f64>;
        type Jacobian = Mat<f64>;
        fn jacobian(&self, p: &Vec<f64>) -> Result<Mat<f64>, Error> {
            let x2 = p[1];
            let rows = [
                [1.0, 10.0 * x2 - 3.0 * x2 * x2 - 2.0],
                [1.0, 3.0 * x2 * x2 + 2.0 * x2 - 14.0],
            ];
            Ok(Mat::from_fn(2, 2, |i, k| rows[i][k]))
        }
    }

    /// The local minimiser of Freudenstein and Roth's problem, by Newton's method on the
    /// exact gradient with the exact Hessian (the residuals are cubics in `x2`), from MGH's
    /// four-digit value: an independent solution to compare the solver's with.
    fn freudenstein_roth_minimiser() -> (f64, f64) {
        let (mut x1, mut x2) = (11.41, -0.897);
        for _ in 0..30 {
            let r = [
                -13.0 + x1 + ((5.0 - x2) * x2 - 2.0) * x2,
                -29.0 + x1 + ((x2 + 1.0) * x2 - 14.0) * x2,
            ];
            let d = [
                10.0 * x2 - 3.0 * x2 * x2 - 2.0,
                3.0 * x2 * x2 + 2.0 * x2 - 14.0,
            ];
            let g = [r[0] + r[1], d[0] * r[0] + d[1] * r[1]];
            let (h11, h12) = (2.0, d[0] + d[1]);
            let h22 =
                d[0] * d[0] + d[1] * d[1] + r[0] * (10.0 - 6.0 * x2) + r[1] * (6.0 * x2 + 2.0);
            let det = h11 * h22 - h12 * h12;
            x1 -= (h22 * g[0] - h12 * g[1]) / det;
            x2 -= (h11 * g[1] - h12 * g[0]) / det;
        }
        (x1, x2)
    }

    fn solve<O>(problem: O, start: Vec<f64>) -> (Vec<f64>, f64, u64)
    where
        O: Operator<Param = Vec<f64>, Output = Vec<f64>>
            + Jacobian<Param = Vec<f64>, Jacobian = Mat<f64>>,
    {
        let inf = f64::INFINITY;
        let lm = LevenbergMarquardt::new(vec![-inf, -inf], vec![inf, inf]).unwrap();
        let res = Executor::new(problem, lm)
            .configure(|s| s.param(start).max_iters(500))
            .run()
            .unwrap();
        let st = res.state();
        let p = st.get_best_param().unwrap().clone();
        (p, 2.0 * st.get_best_cost(), st.get_iter())
    }

    #[test]
    fn large_residual_minima_are_reached_superlinearly() {
        // Freudenstein and Roth from MGH's start (0.5, -2) stops at the local minimum, where the
        // residuals stay large: sum of squares 48.9842 (MGH 1981, table of problem 2). The
        // Gauss-Newton model alone converges linearly there (14 iterations, stopping 6e-6 from
        // the minimiser); with the secant term in 6.
        let (p, ssr, iterations) = solve(FreudensteinRoth, vec![0.5, -2.0]);
        let (x1, x2) = freudenstein_roth_minimiser();
        assert!((ssr - 48.9842).abs() < 1e-4, "sum of squares {ssr}");
        assert!(
            (p[0] - x1).abs() < 1e-6 && (p[1] - x2).abs() < 1e-7,
            "{p:?} against the minimiser ({x1}, {x2})"
        );
        assert!(iterations <= 8, "{iterations} iterations");
        // Jennrich and Sampson from (0.3, 0.4): 124.362 at x1 = x2 = 0.2578 (MGH 1981, problem
        // 6 with m = 10; the minimiser lies on the diagonal by the problem's symmetry).
        let (p, ssr, _) = solve(JennrichSampson, vec![0.3, 0.4]);
        assert!((ssr - 124.362).abs() < 1e-3, "sum of squares {ssr}");
        assert!(
            (p[0] - 0.2578).abs() < 1e-4 && (p[0] - p[1]).abs() < 1e-6,
            "{p:?}"
        );
    }
}
