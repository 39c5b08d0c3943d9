//! The static-curve fit to a static polar, by least squares: the curve's value at zero angle
//! `C_Z0`, slope `a0`, and its hinges, the stall angle `α1` with its post-stall slope `b1`
//! (eq 3.32, the symmetric curve of Appendix D) and up to three further break points.
//!
//! For fixed break angles the model `C = C_Z0 + a0 α - Σ b_j d(α; α_j)`, with
//! `d = (α - α_j)⁺ + (α + α_j)⁻`, is linear in `(a0, C_Z0, b_j)`: its normal equations are
//! solved directly, and where the solution leaves the bounds `b1 >= 0` (and `a0 >= a0_min`
//! for lift) the convex QP is solved with clarabel. The break angles are found by an outer
//! search: a grid scan of the profile cost for each added hinge, refined by golden sections
//! (argmin's `GoldenSectionSearch`) of each angle in turn. The number of hinges is chosen by
//! the Bayesian information criterion `n ln(SSR/n) + p ln n` (`p = 2 + 2h`), counting up
//! from one and stopping at the first count that does not lower it.
//!
//! A polar that reaches past a negative stall may show one of its own (a cambered airfoil
//! stalls at other angles and slopes below zero lift): after the symmetric fit, the negative
//! side's hinges `b⁻_j (α - α⁻_j)⁻` are searched the same way with the positive side held,
//! and kept where they lower the BIC below the mirrored curve's.

use super::hinges::HingeTrial;
use super::settings::{hinge_angle_index, hinge_slope_index, HingeCount, ZERO_ANGLE_INDEX};
use crate::aero::{StaticCurve, MAX_HINGES};
use crate::error::{invalid, Error, Result};
use argmin::core::{CostFunction, Executor, State};
use argmin::solver::goldensectionsearch::GoldenSectionSearch;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
};
use serde::Serialize;

/// The outcome of a static fit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StaticFit {
    /// The fitted curve.
    pub curve: StaticCurve,
    /// Standard errors of (a0, α1 in degrees, b1).
    pub standard_errors: [f64; 3],
    /// Standard error of every fitted parameter as `(index in the dynamic fit's parameter
    /// vector, standard error in its units)` (radians for angles): `a0`, `cz0`, and each
    /// hinge's angle (when searched) and slope.
    pub parameter_errors: Vec<(usize, f64)>,
    /// rms residual.
    pub rms_residual: f64,
    /// Number of points.
    pub points: usize,
    /// How the linear problem at the final break angles was solved (`normal equations`, or
    /// clarabel's status where a bound was active).
    pub status: String,
    /// The hinge counts tried with their BIC (one entry when the count was not chosen).
    pub hinge_trials: Vec<HingeTrial>,
    /// The negative side's own hinge counts tried, with the BIC of the whole curve (empty
    /// when the polar does not reach below zero or the angles were held); the mirrored
    /// curve's BIC is the chosen count's in `hinge_trials`.
    pub negative_hinge_trials: Vec<HingeTrial>,
}

/// What a static fit searches.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticFitOptions {
    /// Break angles held, radians, in increasing order (the moment takes the lift's);
    /// `None`: searched.
    pub break_angles: Option<Vec<f64>>,
    /// Number of hinges when the angles are searched ([`HingeCount::Prior`]: the thesis's
    /// one).
    pub hinges: HingeCount,
    /// Lower bound of `a0` (lift: a small positive number; moment: `None`).
    pub min_slope: Option<f64>,
    /// What the curve does below zero.
    pub negative_side: NegativeSide,
}

/// The negative side of a fitted static curve.
#[derive(Debug, Clone, PartialEq)]
pub enum NegativeSide {
    /// The mirror of the positive side (the thesis's symmetric curve, Appendix D).
    Mirrored,
    /// A negative stall of its own where the polar calls for one ([`negative_side`]), else
    /// the mirror; with held positive break angles, the mirror.
    Searched,
    /// A negative stall of its own at these break angles, radians, negative (the moment
    /// takes the lift's).
    Held(Vec<f64>),
}

impl Default for StaticFitOptions {
    /// Searched break angles, 1 to [`MAX_HINGES`] hinges by BIC, `a0 >= 0.01`.
    fn default() -> Self {
        Self {
            break_angles: None,
            hinges: HingeCount::Select { max: MAX_HINGES },
            min_slope: Some(0.01),
            negative_side: NegativeSide::Searched,
        }
    }
}

/// Fewest points a polar needs past each break angle (the slope change there is determined
/// by the points beyond it).
pub const POINTS_PAST_EACH_BREAK: usize = 3;

/// Smallest spacing of two break angles of a polar's curve, degrees: a measured polar does not
/// resolve features finer than its stall transition (a drop and recovery within a degree is
/// the hysteresis of a slow loop or the tracing, not the static curve), and the residuals of
/// neighbouring points are correlated, so the BIC alone would follow them.
pub const MIN_HINGE_SPACING_DEG: f64 = 2.0;

/// Unit deviation `d(α; a) = (α - a)⁺ + (α + a)⁻` (the stall deviation with `b = 1`).
fn unit_deviation(alpha: f64, a: f64) -> f64 {
    if alpha > a {
        alpha - a
    } else if alpha < -a {
        alpha + a
    } else {
        0.0
    }
}

/// The break angles of a curve: the positive side's, increasing, and the negative side's
/// own, increasing (most negative first), or `None` for the mirror of the positive side.
#[derive(Debug, Clone, PartialEq)]
struct Breaks {
    upper: Vec<f64>,
    lower: Option<Vec<f64>>,
}

impl Breaks {
    /// The symmetric curve's break angles.
    fn mirrored(upper: &[f64]) -> Self {
        Self {
            upper: upper.to_vec(),
            lower: None,
        }
    }

    /// Number of hinges (slopes) in the linear model.
    fn count(&self) -> usize {
        self.upper.len() + self.lower.as_ref().map_or(0, Vec::len)
    }

    /// The unit deviation of each hinge at `alpha`, upper ones first.
    fn deviations(&self, alpha: f64) -> Vec<f64> {
        match &self.lower {
            None => self
                .upper
                .iter()
                .map(|&a| unit_deviation(alpha, a))
                .collect(),
            Some(lower) => self
                .upper
                .iter()
                .map(|&a| (alpha - a).max(0.0))
                .chain(lower.iter().map(|&a| (alpha - a).min(0.0)))
                .collect(),
        }
    }

    /// The derivative of each hinge's unit deviation in its break angle, per unit slope, at
    /// `alpha` (upper ones first).
    fn angle_derivatives(&self, alpha: f64) -> Vec<f64> {
        match &self.lower {
            None => self
                .upper
                .iter()
                .map(|&a| {
                    if alpha > a {
                        -1.0
                    } else if alpha < -a {
                        1.0
                    } else {
                        0.0
                    }
                })
                .collect(),
            Some(lower) => self
                .upper
                .iter()
                .map(|&a| if alpha > a { -1.0 } else { 0.0 })
                .chain(lower.iter().map(|&a| if alpha < a { -1.0 } else { 0.0 }))
                .collect(),
        }
    }

    /// Indices in `x = (a0, C_Z0, b...)` of the slopes that must not be negative: the first
    /// hinge passed on each side going out from zero.
    fn nonnegative_slopes(&self) -> Vec<usize> {
        let mut v = vec![2];
        // The negative side's first hinge is the one nearest zero (its last, increasing).
        if let Some(l) = self.lower.as_ref().filter(|l| !l.is_empty()) {
            v.push(2 + self.upper.len() + l.len() - 1);
        }
        v
    }

    /// Whether every break angle has at least [`POINTS_PAST_EACH_BREAK`] points between it
    /// and the next one out (or beyond the last), and the angles of each side are at least
    /// [`MIN_HINGE_SPACING_DEG`] apart.
    fn supported(&self, alpha: &[f64]) -> bool {
        let spaced = |v: &[f64]| {
            v.windows(2)
                .all(|w| w[1] - w[0] >= MIN_HINGE_SPACING_DEG.to_radians())
        };
        let Some(lower) = &self.lower else {
            return spaced(&self.upper) && points_past_each(alpha, &self.upper, f64::abs);
        };
        // The negative side counted outward as the positive side is: angles and points
        // negated, the angles then increasing.
        let outward: Vec<f64> = lower.iter().rev().map(|a| -a).collect();
        spaced(&self.upper)
            && spaced(lower)
            && points_past_each(alpha, &self.upper, |x| x)
            && points_past_each(alpha, &outward, |x| -x)
    }
}

/// The linear fit at fixed break angles: `x = (a0, C_Z0, b_1, ..., b_h)`.
#[derive(Debug, Clone)]
struct LinearFit {
    x: Vec<f64>,
    ssr: f64,
    status: String,
}

/// Whether every break angle (increasing) has at least [`POINTS_PAST_EACH_BREAK`] points
/// between it and the next (or beyond the last), each point at the coordinate `along(α)`:
/// `α` for one side, `|α|` for the mirrored curve's two sides at once.
fn points_past_each(alpha: &[f64], angles: &[f64], along: impl Fn(f64) -> f64) -> bool {
    angles.iter().enumerate().all(|(j, &a)| {
        let next = angles.get(j + 1).copied().unwrap_or(f64::INFINITY);
        alpha
            .iter()
            .map(|&x| along(x))
            .filter(|&x| x > a && x <= next)
            .count()
            >= POINTS_PAST_EACH_BREAK
    })
}

/// The design matrix's row at `alpha`: `(α, 1, -d_1(α), ..., -d_h(α))`.
fn design_row(breaks: &Breaks, alpha: f64) -> Vec<f64> {
    let mut r = vec![alpha, 1.0];
    r.extend(breaks.deviations(alpha).into_iter().map(|d| -d));
    r
}

/// The model's value at `alpha` for the parameters `x = (a0, C_Z0, b...)`.
fn model_at(breaks: &Breaks, alpha: f64, x: &[f64]) -> f64 {
    design_row(breaks, alpha)
        .iter()
        .zip(x)
        .map(|(r, v)| r * v)
        .sum()
}

/// The sum of squared residuals of the model `x` at fixed break angles.
fn ssr_at(alpha: &[f64], c: &[f64], breaks: &Breaks, x: &[f64]) -> f64 {
    alpha
        .iter()
        .zip(c)
        .map(|(&a, &y)| (model_at(breaks, a, x) - y).powi(2))
        .sum()
}

/// `AᵀA` and `Aᵀc` of the linear model at fixed break angles.
fn normal_matrices(alpha: &[f64], c: &[f64], breaks: &Breaks) -> (faer::Mat<f64>, faer::Mat<f64>) {
    let p = 2 + breaks.count();
    let mut ata = faer::Mat::<f64>::zeros(p, p);
    let mut atc = faer::Mat::<f64>::zeros(p, 1);
    for (&a, &y) in alpha.iter().zip(c) {
        let r = design_row(breaks, a);
        for i in 0..p {
            atc[(i, 0)] += r[i] * y;
            for j in 0..p {
                ata[(i, j)] += r[i] * r[j];
            }
        }
    }
    (ata, atc)
}

/// The profile cost (SSR) at fixed break angles, as [`linear_at`] finds it, without the QP
/// where the bounds active at the optimum are the ones the unconstrained solution violates:
/// those parameters are held at their bounds, the rest solved from the reduced normal
/// equations, and the point accepted when it is feasible and every held bound's multiplier
/// has the sign of a minimum (the Karush-Kuhn-Tucker conditions of the convex problem, so the
/// cost is the QP's). Otherwise the QP decides. The break-angle searches evaluate this a few
/// thousand times.
fn profile_ssr(alpha: &[f64], c: &[f64], breaks: &Breaks, min_slope: Option<f64>) -> f64 {
    use faer::prelude::*;
    let p = 2 + breaks.count();
    let (ata, atc) = normal_matrices(alpha, c, breaks);
    let mut bounds: Vec<(usize, f64)> = breaks
        .nonnegative_slopes()
        .into_iter()
        .map(|i| (i, 0.0))
        .collect();
    if let Some(lo) = min_slope {
        bounds.push((0, lo));
    }
    // The residuals summed directly (the quadratic form in AᵀA would lose the digits of a
    // near-exact fit to cancellation).
    let ssr = |x: &[f64]| ssr_at(alpha, c, breaks, x);
    let solve_with = |held: &[(usize, f64)]| -> Option<Vec<f64>> {
        let free: Vec<usize> = (0..p).filter(|i| held.iter().all(|h| h.0 != *i)).collect();
        let m = faer::Mat::<f64>::from_fn(free.len(), free.len(), |i, j| ata[(free[i], free[j])]);
        let rhs = faer::Mat::<f64>::from_fn(free.len(), 1, |i, _| {
            atc[(free[i], 0)]
                - held
                    .iter()
                    .map(|&(k, v)| ata[(free[i], k)] * v)
                    .sum::<f64>()
        });
        let sol = m.llt(faer::Side::Lower).ok()?.solve(&rhs);
        let mut x = vec![0.0; p];
        for &(k, v) in held {
            x[k] = v;
        }
        for (i, &f) in free.iter().enumerate() {
            x[f] = sol[(i, 0)];
        }
        x.iter().all(|v| v.is_finite()).then_some(x)
    };
    let feasible = |x: &[f64]| bounds.iter().all(|&(i, l)| x[i] >= l);
    if let Some(x) = solve_with(&[]) {
        if feasible(&x) {
            return ssr(&x);
        }
        let held: Vec<(usize, f64)> = bounds.iter().copied().filter(|&(i, l)| x[i] < l).collect();
        if let Some(y) = solve_with(&held) {
            // ∂(½ SSR)/∂x_k = (AᵀA x - Aᵀc)_k ≥ 0 at a lower bound held.
            let kkt = held.iter().all(|&(k, _)| {
                (0..p).map(|j| ata[(k, j)] * y[j]).sum::<f64>() - atc[(k, 0)] >= 0.0
            });
            if feasible(&y) && kkt {
                return ssr(&y);
            }
        }
    }
    linear_at(alpha, c, breaks, min_slope).map_or(f64::INFINITY, |f| f.ssr)
}

/// Least squares in `(a0, C_Z0, b_j)` at fixed break angles, with `b1 >= 0` and
/// `a0 >= min_slope`: the normal equations, or clarabel's QP where a bound is active.
fn linear_at(
    alpha: &[f64],
    c: &[f64],
    breaks: &Breaks,
    min_slope: Option<f64>,
) -> Result<LinearFit> {
    let p = 2 + breaks.count();
    let nonnegative = breaks.nonnegative_slopes();
    let (ata, atc) = normal_matrices(alpha, c, breaks);
    let ssr_of = |x: &[f64]| ssr_at(alpha, c, breaks, x);
    let lo = min_slope.unwrap_or(f64::NEG_INFINITY);
    if let Ok(llt) = ata.llt(faer::Side::Lower) {
        use faer::prelude::*;
        let sol = llt.solve(&atc);
        let x: Vec<f64> = (0..p).map(|i| sol[(i, 0)]).collect();
        if x.iter().all(|v| v.is_finite()) && nonnegative.iter().all(|&i| x[i] >= 0.0) && x[0] >= lo
        {
            let ssr = ssr_of(&x);
            return Ok(LinearFit {
                x,
                ssr,
                status: "normal equations".into(),
            });
        }
    }
    // A bound is active (or the normal equations are singular): the convex QP
    // ½ xᵀ(AᵀA)x - (Aᵀc)ᵀx with -b1 <= 0 (and -b⁻1 <= 0) and -a0 <= -min_slope.
    let upper: Vec<Vec<f64>> = (0..p)
        .map(|i| {
            (0..p)
                .map(|j| if j >= i { ata[(i, j)] } else { 0.0 })
                .collect()
        })
        .collect();
    let pm = CscMatrix::from(&upper);
    let q: Vec<f64> = (0..p).map(|i| -atc[(i, 0)]).collect();
    let mut rows: Vec<Vec<f64>> = nonnegative
        .iter()
        .map(|&i| {
            let mut r = vec![0.0; p];
            r[i] = -1.0;
            r
        })
        .collect();
    let mut b = vec![0.0; rows.len()];
    if let Some(lo) = min_slope {
        let mut r = vec![0.0; p];
        r[0] = -1.0;
        rows.push(r);
        b.push(-lo);
    }
    let a = CscMatrix::from(&rows);
    let cones = [NonnegativeConeT(b.len())];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-12)
        .tol_gap_rel(1e-12)
        .tol_feas(1e-12)
        .build()
        .map_err(|e| invalid("clarabel settings", f64::NAN, &format!("{e:?}")))?;
    let first = breaks.upper.first().copied().unwrap_or(f64::NAN);
    let mut solver = DefaultSolver::new(&pm, &q, &a, &b, &cones, settings).map_err(|e| {
        invalid(
            "static fit",
            first,
            &format!("clarabel refused the problem: {e:?}"),
        )
    })?;
    solver.solve();
    let status = solver.solution.status;
    if !matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved) {
        return Err(Error::NotConverged {
            what: format!(
                "static-curve QP at α1 = {:.3} deg (clarabel status {status:?})",
                first.to_degrees()
            ),
            iterations: solver.solution.iterations as u64,
            residual: solver.solution.r_prim.max(solver.solution.r_dual),
        });
    }
    let mut x = solver.solution.x.clone();
    for &i in &nonnegative {
        x[i] = x[i].max(0.0);
    }
    let ssr = ssr_of(&x);
    Ok(LinearFit {
        x,
        ssr,
        status: format!("{status:?}"),
    })
}

/// The profile cost of a set of break angles (infinite where unsupported or unsolvable).
struct Profile<'a> {
    alpha: &'a [f64],
    c: &'a [f64],
    min_slope: Option<f64>,
}

impl Profile<'_> {
    /// The profile cost of the break angles (each side sorted here).
    fn of(&self, breaks: &Breaks) -> f64 {
        let mut sorted = breaks.clone();
        sorted.upper.sort_by(f64::total_cmp);
        if let Some(l) = sorted.lower.as_mut() {
            l.sort_by(f64::total_cmp);
        }
        if !sorted.supported(self.alpha) {
            return f64::INFINITY;
        }
        profile_ssr(self.alpha, self.c, &sorted, self.min_slope)
    }

    /// The profile cost of the symmetric curve with these break angles.
    fn at(&self, angles: &[f64]) -> f64 {
        self.of(&Breaks::mirrored(angles))
    }
}

/// The profile cost as a function of one break angle, the others held.
struct OneAngle<'a> {
    cost: &'a dyn Fn(&[f64]) -> f64,
    angles: Vec<f64>,
    index: usize,
}

impl CostFunction for OneAngle<'_> {
    type Param = f64;
    type Output = f64;
    fn cost(&self, a: &f64) -> std::result::Result<f64, argmin::core::Error> {
        let mut angles = self.angles.clone();
        angles[self.index] = *a;
        Ok((self.cost)(&angles))
    }
}

/// Golden-section refinement of angle `index` within `(lo, hi)` from `start`; returns the
/// better of the refined and the starting angle.
fn refine_angle(
    profile: &dyn Fn(&[f64]) -> f64,
    angles: &[f64],
    index: usize,
    lo: f64,
    hi: f64,
) -> f64 {
    let start = angles[index];
    if hi - lo <= 1e-9 {
        return start;
    }
    let f = OneAngle {
        cost: profile,
        angles: angles.to_vec(),
        index,
    };
    let base = f.cost(&start).unwrap_or(f64::INFINITY);
    let refined = GoldenSectionSearch::new(lo, hi)
        .and_then(|g| g.with_tolerance(1e-10))
        .ok()
        .and_then(|gss| {
            Executor::new(
                OneAngle {
                    cost: profile,
                    angles: angles.to_vec(),
                    index,
                },
                gss,
            )
            .configure(|s| s.param(start.clamp(lo, hi)).max_iters(200))
            .run()
            .ok()
        })
        .and_then(|r| r.state().get_best_param().copied());
    match refined {
        Some(a) if f.cost(&a).unwrap_or(f64::INFINITY) <= base => a,
        _ => start,
    }
}

/// Grid points of the break-angle search.
const GRID: usize = 60;

/// The best break angles for `h` hinges, adding one to `previous` (the best `h - 1`): a grid
/// scan of the added angle, then golden sections of each angle in turn, twice.
fn search_angles(
    profile: &dyn Fn(&[f64]) -> f64,
    previous: &[f64],
    lo: f64,
    hi: f64,
) -> Option<Vec<f64>> {
    let step = (hi - lo) / GRID as f64;
    let mut best: Option<(f64, Vec<f64>)> = None;
    for g in 0..=GRID {
        let a = lo + step * g as f64;
        let mut angles = previous.to_vec();
        angles.push(a);
        angles.sort_by(f64::total_cmp);
        let cost = profile(&angles);
        if cost.is_finite() && best.as_ref().is_none_or(|(b, _)| cost < *b) {
            best = Some((cost, angles));
        }
    }
    let (_, mut angles) = best?;
    for _ in 0..2 {
        for j in 0..angles.len() {
            let below = if j == 0 { lo } else { angles[j - 1] };
            let above = angles.get(j + 1).copied().unwrap_or(hi);
            let l = (angles[j] - step).max(below);
            let h = (angles[j] + step).min(above);
            angles[j] = refine_angle(profile, &angles, j, l, h);
        }
    }
    Some(angles)
}

/// Standard errors of the fitted parameters from the Jacobian of the model in
/// `(a0, C_Z0, [α_j,] b_j)`, `σ² = SSR/(n - p)`, as `(parameter index, error)`. A negative
/// side of its own enters the Jacobian (its parameters are estimated with the others) but is
/// not in the dynamic fit's parameter vector, so its errors are not returned.
fn parameter_errors(
    alpha: &[f64],
    breaks: &Breaks,
    x: &[f64],
    ssr: f64,
    angles_fitted: bool,
) -> Vec<(usize, f64)> {
    let mut index = vec![Some(0), Some(ZERO_ANGLE_INDEX)];
    for j in 0..breaks.count() {
        let upper = j < breaks.upper.len();
        if angles_fitted {
            index.push(upper.then(|| hinge_angle_index(j)));
        }
        index.push(upper.then(|| hinge_slope_index(j)));
    }
    let p = index.len();
    let mut jtj = faer::Mat::<f64>::zeros(p, p);
    for &a in alpha {
        let mut r = vec![a, 1.0];
        let (d, dd) = (breaks.deviations(a), breaks.angle_derivatives(a));
        for j in 0..breaks.count() {
            let b = x[2 + j];
            if angles_fitted {
                r.push(-b * dd[j]);
            }
            r.push(-d[j]);
        }
        for i in 0..p {
            for k in 0..p {
                jtj[(i, k)] += r[i] * r[k];
            }
        }
    }
    let sigma2 = ssr / (alpha.len() as f64 - p as f64).max(1.0);
    let diag: Vec<f64> = match jtj.llt(faer::Side::Lower) {
        Ok(llt) => {
            use faer::prelude::*;
            let inv = llt.solve(faer::Mat::<f64>::identity(p, p));
            (0..p).map(|i| (sigma2 * inv[(i, i)]).sqrt()).collect()
        }
        Err(_) => vec![f64::NAN; p],
    };
    index
        .into_iter()
        .zip(diag)
        .filter_map(|(i, e)| i.map(|i| (i, e)))
        .collect()
}

/// Fits `a0, α1, b1` (and the value at zero angle) to `(α, C)` points: the thesis's
/// one-hinge curve. `stall_angle_rad`: fixed break point (the moment uses the lift's), or
/// `None` to search it in `(0.5°, max|α|)`. `min_slope`: lower bound of `a0` (lift: a small
/// positive number; moment: `None`). [`fit_static_curve_with`] chooses further hinges.
pub fn fit_static_curve(
    alpha: &[f64],
    c: &[f64],
    stall_angle_rad: Option<f64>,
    min_slope: Option<f64>,
) -> Result<StaticFit> {
    fit_static_curve_with(
        alpha,
        c,
        &StaticFitOptions {
            break_angles: stall_angle_rad.map(|a| vec![a]),
            hinges: HingeCount::Fixed(1),
            min_slope,
            negative_side: NegativeSide::Mirrored,
        },
    )
}

/// Fits a static curve to `(α, C)` points as `options` say: the break angles held or
/// searched, the number of hinges fixed or chosen by BIC.
pub fn fit_static_curve_with(
    alpha: &[f64],
    c: &[f64],
    options: &StaticFitOptions,
) -> Result<StaticFit> {
    let n = alpha.len();
    if n < 4 || c.len() != n {
        return Err(invalid(
            "polar",
            n as f64,
            "a static fit needs at least 4 points",
        ));
    }
    let profile = Profile {
        alpha,
        c,
        min_slope: options.min_slope,
    };
    // `h` hinges in all (both sides), each with an angle and a slope.
    let bic = |ssr: f64, h: usize| {
        let nf = n as f64;
        nf * (ssr.max(1e-300) / nf).ln() + (2 + 2 * h) as f64 * nf.ln()
    };
    let at = |angles: &[f64]| profile.at(angles);
    let (angles, trials) = match &options.break_angles {
        Some(angles) => (angles.clone(), Vec::new()),
        None => {
            let lo = 0.5f64.to_radians();
            let hi = alpha.iter().map(|a| a.abs()).fold(0.0, f64::max);
            if hi <= lo {
                return Err(invalid(
                    "polar",
                    hi.to_degrees(),
                    "the angles do not reach past 0.5 deg: no stall to fit",
                ));
            }
            let (first, last) = hinge_counts(options.hinges);
            let (chosen, trials) = count_up(&at, (lo, hi), (first, last), 0, &bic, n);
            let Some((_, angles)) = chosen else {
                return Err(invalid(
                    "polar",
                    n as f64,
                    &format!(
                        "no break angle has {POINTS_PAST_EACH_BREAK} points past it: the polar does not reach past stall"
                    ),
                ));
            };
            (angles, trials)
        }
    };
    let (breaks, negative_hinge_trials) = match &options.negative_side {
        NegativeSide::Held(lower) => {
            let mut lower = lower.clone();
            lower.sort_by(f64::total_cmp);
            (
                Breaks {
                    upper: angles,
                    lower: Some(lower),
                },
                Vec::new(),
            )
        }
        NegativeSide::Searched if options.break_angles.is_none() => {
            negative_side(&profile, &angles, hinge_counts(options.hinges), &bic)
        }
        NegativeSide::Searched | NegativeSide::Mirrored => (Breaks::mirrored(&angles), Vec::new()),
    };
    let fit = linear_at(alpha, c, &breaks, options.min_slope)?;
    let angles = &breaks.upper;
    let mut curve = StaticCurve::single_break(fit.x[0], angles[0], fit.x[2]);
    curve.zero_angle_coefficient = fit.x[1];
    for (j, h) in curve.further_hinges.iter_mut().enumerate() {
        if let Some(&a) = angles.get(j + 1) {
            h.angle_rad = a;
            h.slope_per_rad = fit.x[3 + j];
        }
    }
    if let Some(lower) = &breaks.lower {
        let mut side = [crate::aero::Hinge {
            angle_rad: 0.0,
            slope_per_rad: 0.0,
        }; MAX_HINGES];
        // Fit files list them outward from zero (decreasing angle).
        for (k, (j, &a)) in lower.iter().enumerate().rev().enumerate() {
            side[k] = crate::aero::Hinge {
                angle_rad: a,
                slope_per_rad: fit.x[2 + angles.len() + j],
            };
        }
        curve.negative_stall = Some(side);
    }
    let errors = parameter_errors(
        alpha,
        &breaks,
        &fit.x,
        fit.ssr,
        options.break_angles.is_none(),
    );
    let se = |i: usize| {
        errors
            .iter()
            .find(|(k, _)| *k == i)
            .map_or(f64::NAN, |e| e.1)
    };
    let trials = if trials.is_empty() {
        vec![HingeTrial {
            hinges: angles.len(),
            bic: Some(bic(fit.ssr, breaks.count())),
            rms: (fit.ssr / n as f64).sqrt(),
        }]
    } else {
        trials
    };
    Ok(StaticFit {
        curve,
        standard_errors: [se(0), se(1).to_degrees(), se(2)],
        parameter_errors: errors,
        rms_residual: (fit.ssr / n as f64).sqrt(),
        points: n,
        status: fit.status,
        hinge_trials: trials,
        negative_hinge_trials,
    })
}

/// The counts of hinges a search tries, `(first, last)`.
fn hinge_counts(hinges: HingeCount) -> (usize, usize) {
    match hinges {
        HingeCount::Prior => (1, 1),
        HingeCount::Fixed(h) => (h.clamp(1, MAX_HINGES), h.clamp(1, MAX_HINGES)),
        HingeCount::Select { max } => (1, max.clamp(1, MAX_HINGES)),
    }
}

/// The hinge count of one side by BIC: counts `first..=last` of break angles in `(lo, hi)`
/// searched by [`search_angles`] (each count adding one angle to the best of the count
/// before), counting up and stopping at the first count that does not lower the BIC; `other`
/// hinges of the other side count in the BIC. Returns the chosen (BIC, angles) and the counts
/// tried.
fn count_up(
    cost: &dyn Fn(&[f64]) -> f64,
    (lo, hi): (f64, f64),
    (first, last): (usize, usize),
    other: usize,
    bic: &dyn Fn(f64, usize) -> f64,
    n: usize,
) -> (Option<(f64, Vec<f64>)>, Vec<HingeTrial>) {
    let mut trials = Vec::new();
    let mut chosen: Option<(f64, Vec<f64>)> = None;
    let mut previous: Vec<f64> = Vec::new();
    for h in 1..=last {
        let Some(angles) = search_angles(cost, &previous, lo, hi) else {
            break;
        };
        let ssr = cost(&angles);
        previous = angles.clone();
        if h < first {
            continue;
        }
        let b = bic(ssr, other + h);
        trials.push(HingeTrial {
            hinges: h,
            bic: Some(b),
            rms: (ssr / n as f64).sqrt(),
        });
        if chosen.as_ref().is_some_and(|(best, _)| b >= *best) {
            break;
        }
        chosen = Some((b, angles));
    }
    (chosen, trials)
}

/// Significance below which the mirrored curve's misfit below zero calls for a negative side
/// of its own (the F test of [`mirror_misfits_below_zero`]).
pub const NEGATIVE_SIDE_SIGNIFICANCE: f64 = 0.01;

/// Whether the mirror of the curve fitted to the points at or above zero (the symmetric fit's
/// break angles, its slopes refitted to those points) fails to predict the points below zero,
/// by the F test of the mean squared residuals (`F = (SSR₋/n₋) / (SSR₊/(n₊ - p))`, `p` the
/// curve's parameters, one-sided at [`NEGATIVE_SIDE_SIGNIFICANCE`]): a polar whose negative
/// side the mirror predicts (a symmetric airfoil, or one that does not reach its negative
/// stall) is not searched for one of its own.
fn mirror_misfits_below_zero(profile: &Profile, mirrored: &Breaks) -> bool {
    let (alpha, c): (Vec<f64>, Vec<f64>) = profile
        .alpha
        .iter()
        .zip(profile.c)
        .filter(|(a, _)| **a >= 0.0)
        .map(|(a, y)| (*a, *y))
        .unzip();
    let Ok(fit) = linear_at(&alpha, &c, mirrored, profile.min_slope) else {
        return false;
    };
    let (mut below, mut above) = ((0.0, 0usize), (0.0, 0usize));
    for (&a, &y) in profile.alpha.iter().zip(profile.c) {
        let side = if a < 0.0 { &mut below } else { &mut above };
        side.0 += (model_at(mirrored, a, &fit.x) - y).powi(2);
        side.1 += 1;
    }
    let p = 2 + 2 * mirrored.count();
    if below.1 < POINTS_PAST_EACH_BREAK || above.1 <= p || above.0 <= 0.0 {
        return below.0 > 0.0 && above.0 <= 0.0;
    }
    let (d1, d2) = (below.1 as f64, (above.1 - p) as f64);
    let f = (below.0 / d1) / (above.0 / d2);
    // P(F > f) for F(d1, d2): the regularised incomplete beta I_{d2/(d2 + d1 f)}(d2/2, d1/2).
    let p_value = puruspe::betai(d2 / 2.0, d1 / 2.0, d2 / (d2 + d1 * f));
    p_value < NEGATIVE_SIDE_SIGNIFICANCE
}

/// A negative side of its own for a polar that reaches below zero, against the mirrored curve
/// of break angles `symmetric` (the symmetric fit): the positive side searched (its count as
/// `counts` says) with the negative side held, then the negative side's hinges (as many as
/// `counts` allows) with the positive side held, starting from a straight line below zero, in
/// turn twice, where the mirror misfits the points below zero
/// ([`mirror_misfits_below_zero`]). Kept where its BIC is below the mirrored curve's.
/// Returns the break angles and the negative side's counts tried.
fn negative_side(
    profile: &Profile,
    symmetric: &[f64],
    counts: (usize, usize),
    bic: &dyn Fn(f64, usize) -> f64,
) -> (Breaks, Vec<HingeTrial>) {
    let mirrored = Breaks::mirrored(symmetric);
    let n = profile.alpha.len();
    let lowest = profile.alpha.iter().copied().fold(0.0, f64::min);
    let highest = profile.alpha.iter().copied().fold(0.0, f64::max);
    let floor = 0.5f64.to_radians();
    if lowest >= -floor || highest <= floor {
        return (mirrored, Vec::new());
    }
    if !mirror_misfits_below_zero(profile, &mirrored) {
        return (mirrored, Vec::new());
    }
    let with = |upper: &[f64], lower: &[f64]| Breaks {
        upper: upper.to_vec(),
        lower: Some(lower.to_vec()),
    };
    // Each side's count is judged with the other side's misfit in the residual: the sides
    // are searched in turn, twice, each with the other's latest angles held.
    let (mut upper, mut lower, mut trials) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..2 {
        let upper_cost = |u: &[f64]| profile.of(&with(u, &lower));
        let (Some((_, u)), _) =
            count_up(&upper_cost, (floor, highest), counts, lower.len(), bic, n)
        else {
            return (mirrored, trials);
        };
        upper = u;
        let lower_cost = |l: &[f64]| profile.of(&with(&upper, l));
        let (chosen, t) = count_up(&lower_cost, (lowest, -floor), counts, upper.len(), bic, n);
        trials = t;
        let Some((_, l)) = chosen else {
            return (mirrored, trials);
        };
        lower = l;
    }
    let own = with(&upper, &lower);
    let own_bic = bic(profile.of(&own), own.count());
    if own_bic < bic(profile.of(&mirrored), mirrored.count()) {
        (own, trials)
    } else {
        (mirrored, trials)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};

    #[test]
    fn recovers_a_synthetic_polar() {
        // Points from the Table 5 lift curve (a0 6.28, α1 10°, b1 8.3) from -5° to 20°, with
        // noise 0.01: the fit returns the curve within a few standard errors.
        let truth = StaticCurve::single_break(6.28, 10f64.to_radians(), 8.3);
        let mut rng = rand::rngs::StdRng::seed_from_u64(5);
        let noise = Normal::new(0.0, 0.01).unwrap();
        let alpha: Vec<f64> = (0..=100)
            .map(|i| (-5.0 + 0.25 * i as f64).to_radians())
            .collect();
        let c: Vec<f64> = alpha
            .iter()
            .map(|&a| truth.value(a) + noise.sample(&mut rng))
            .collect();
        let f = fit_static_curve(&alpha, &c, None, Some(0.01)).unwrap();
        let se = f.standard_errors;
        assert!((f.curve.slope_per_rad - 6.28).abs() < 4.0 * se[0], "{f:?}");
        assert!(
            (f.curve.stall_angle_rad.to_degrees() - 10.0).abs() < 4.0 * se[1] + 0.05,
            "{f:?}"
        );
        assert!(
            (f.curve.post_stall_slope_per_rad - 8.3).abs() < 4.0 * se[2],
            "{f:?}"
        );
        assert!((f.rms_residual - 0.01).abs() < 0.003);
        // Without noise the fit is exact.
        let c: Vec<f64> = alpha.iter().map(|&a| truth.value(a)).collect();
        let f = fit_static_curve(&alpha, &c, None, Some(0.01)).unwrap();
        assert!(
            (f.curve.stall_angle_rad - truth.stall_angle_rad).abs() < 1e-6,
            "{f:?}"
        );
        assert!((f.curve.post_stall_slope_per_rad - 8.3).abs() < 1e-5);
    }

    #[test]
    fn a_polar_past_both_stalls_gets_a_negative_stall_of_its_own_only_where_it_has_one() {
        // A cambered airfoil's polar from -20 to 22 deg, noise 0.005: C_L0 0.15, a0 6.0, stall
        // at 13 deg (b1 9) levelling at 18 deg (-5), and a negative stall of its own at -9 deg
        // (slope 6). The fit finds both sides (break angles to 0.3 deg, slopes within 4
        // standard errors of a refit at the found angles or 5 %), and the BIC prefers it to
        // the mirror. The same points of a symmetric curve keep the mirror.
        use crate::aero::Hinge;
        let mut truth = StaticCurve::single_break(6.0, 13f64.to_radians(), 9.0);
        truth.zero_angle_coefficient = 0.15;
        truth.further_hinges[0] = Hinge {
            angle_rad: 18f64.to_radians(),
            slope_per_rad: -5.0,
        };
        let mut side = [Hinge {
            angle_rad: 0.0,
            slope_per_rad: 0.0,
        }; MAX_HINGES];
        side[0] = Hinge {
            angle_rad: (-9f64).to_radians(),
            slope_per_rad: 6.0,
        };
        let symmetric = truth;
        truth.negative_stall = Some(side);
        let alpha: Vec<f64> = (0..=168)
            .map(|i| (-20.0 + 0.25 * i as f64).to_radians())
            .collect();
        let mut rng = rand::rngs::StdRng::seed_from_u64(11);
        let noise = Normal::new(0.0, 0.005).unwrap();
        let c: Vec<f64> = alpha
            .iter()
            .map(|&a| truth.value(a) + noise.sample(&mut rng))
            .collect();
        let f = fit_static_curve_with(&alpha, &c, &StaticFitOptions::default()).unwrap();
        let negative: Vec<(f64, f64)> = f.curve.negative_hinges().collect();
        assert!(f.curve.negative_stall.is_some(), "{f:?}");
        assert_eq!(negative.len(), 1, "{f:?}");
        assert!((negative[0].0.to_degrees() + 9.0).abs() < 0.3, "{f:?}");
        assert!((negative[0].1 - 6.0).abs() < 0.05 * 6.0, "{f:?}");
        let upper: Vec<(f64, f64)> = f.curve.hinges().collect();
        assert_eq!(upper.len(), 2, "{f:?}");
        assert!((upper[0].0.to_degrees() - 13.0).abs() < 0.3, "{f:?}");
        assert!((upper[1].0.to_degrees() - 18.0).abs() < 0.3, "{f:?}");
        assert!((f.curve.slope_per_rad - 6.0).abs() < 0.05 * 6.0, "{f:?}");
        assert!(
            (f.curve.zero_angle_coefficient - 0.15).abs() < 0.01,
            "{f:?}"
        );
        assert!((f.rms_residual - 0.005).abs() < 0.001, "{f:?}");
        let mirrored_bic = f.hinge_trials.last().unwrap().bic.unwrap();
        let own_bic = f.negative_hinge_trials[0].bic.unwrap();
        assert!(own_bic < mirrored_bic, "{f:?}");
        // The symmetric curve's points: the mirror is kept.
        let c: Vec<f64> = alpha
            .iter()
            .map(|&a| symmetric.value(a) + noise.sample(&mut rng))
            .collect();
        let f = fit_static_curve_with(&alpha, &c, &StaticFitOptions::default()).unwrap();
        assert!(f.curve.negative_stall.is_none(), "{f:?}");
        assert!(
            (f.curve.stall_angle_rad.to_degrees() - 13.0).abs() < 0.3,
            "{f:?}"
        );
        // Held angles (the moment takes the lift's) are used as given.
        let held = StaticFitOptions {
            break_angles: Some(vec![13f64.to_radians(), 18f64.to_radians()]),
            hinges: HingeCount::Prior,
            min_slope: None,
            negative_side: NegativeSide::Held(vec![(-9f64).to_radians()]),
        };
        let c: Vec<f64> = alpha.iter().map(|&a| truth.value(a)).collect();
        let f = fit_static_curve_with(&alpha, &c, &held).unwrap();
        assert!(f.rms_residual < 1e-12, "{f:?}");
        assert!(
            (f.curve.negative_hinges().next().unwrap().1 - 6.0).abs() < 1e-9,
            "{f:?}"
        );
    }
}
