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
//! cost. The problem (residuals and Jacobian) is an
//! argmin `Operator + Jacobian`; this struct holds only hyper-parameters and the damping state;
//! argmin's `Executor` owns the loop, the iteration limit and the stopping reason.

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
        })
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
        // Active set: parameters on a bound whose descent direction points out of the box are
        // held there; the damped system is solved for the others.
        let free: Vec<usize> = (0..n)
            .filter(|&i| {
                let at_lower = p[i] <= self.lower[i] && g[(i, 0)] > 0.0;
                let at_upper = p[i] >= self.upper[i] && g[(i, 0)] < 0.0;
                !(at_lower || at_upper)
            })
            .collect();
        let nf = free.len();
        if nf == 0 {
            return Ok((
                state.terminate_with(LmStop::EveryParameterAtBound.exit()),
                None,
            ));
        }
        for _ in 0..40 {
            let mut damped = Mat::<f64>::from_fn(nf, nf, |i, k| a[(free[i], free[k])]);
            for i in 0..nf {
                let d = a[(free[i], free[i])];
                damped[(i, i)] += self.damping * d.max(1e-12 * dmax);
            }
            let gf = Mat::<f64>::from_fn(nf, 1, |i, _| g[(free[i], 0)]);
            let reduced = match damped.llt(faer::Side::Lower) {
                Ok(llt) => llt.solve(&gf),
                Err(_) => {
                    self.damping *= 10.0;
                    continue;
                }
            };
            let mut step = Mat::<f64>::zeros(n, 1);
            for (i, &fi) in free.iter().enumerate() {
                step[(fi, 0)] = reduced[(i, 0)];
            }
            let mut trial: Vec<f64> = (0..n).map(|i| p[i] - step[(i, 0)]).collect();
            self.project(&mut trial);
            let rt = problem.apply(&trial)?;
            let ct = cost(&rt);
            // The decrease the linear model predicts for the step taken (after projection),
            // `gᵀδ - ½ δᵀAδ` with `δ = p - trial`.
            let taken = Mat::<f64>::from_fn(n, 1, |i, _| p[i] - trial[i]);
            let predicted = (taken.transpose() * &g)[(0, 0)]
                - 0.5 * (taken.transpose() * (&a * &taken))[(0, 0)];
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
}
