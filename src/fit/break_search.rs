//! The break angles of a static curve and their search: the linear model at fixed break
//! angles (its design rows, normal equations and the bounded least squares of its slopes), the
//! profile cost of a set of break angles, and the grid scan and golden sections that find the
//! best angles for each hinge count, counted up by BIC.

use super::hinges::HingeTrial;
use crate::aero::MAX_HINGES;
use crate::error::{invalid, Error, Result};
use argmin::core::{CostFunction, Executor, State};
use argmin::solver::goldensectionsearch::GoldenSectionSearch;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
};

/// Fewest points a polar needs past each break angle (the slope change there is determined
/// by the points beyond it).
pub const POINTS_PAST_EACH_BREAK: usize = 3;

/// Smallest spacing of two break angles of a polar's curve, degrees: a measured polar does not
/// resolve features finer than its stall transition (a drop and recovery within a degree is
/// the hysteresis of a slow loop or the tracing, not the static curve), and the residuals of
/// neighbouring points are correlated, so the BIC alone would follow them.
pub const MIN_HINGE_SPACING_DEG: f64 = 2.0;

/// Unit deviation `d(α; a) = (α - a)⁺ + (α + a)⁻` (the stall deviation with `b = 1`).
pub(super) fn unit_deviation(alpha: f64, a: f64) -> f64 {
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
pub(super) struct Breaks {
    pub(super) upper: Vec<f64>,
    pub(super) lower: Option<Vec<f64>>,
}

impl Breaks {
    /// The symmetric curve's break angles.
    pub(super) fn mirrored(upper: &[f64]) -> Self {
        Self {
            upper: upper.to_vec(),
            lower: None,
        }
    }

    /// Number of hinges (slopes) in the linear model.
    pub(super) fn count(&self) -> usize {
        self.upper.len() + self.lower.as_ref().map_or(0, Vec::len)
    }

    /// The unit deviation of each hinge at `alpha`, upper ones first.
    pub(super) fn deviations(&self, alpha: f64) -> Vec<f64> {
        design_row(self, alpha)[2..2 + self.count()]
            .iter()
            .map(|d| -d)
            .collect()
    }

    /// The derivative of each hinge's unit deviation in its break angle, per unit slope, at
    /// `alpha` (upper ones first).
    pub(super) fn angle_derivatives(&self, alpha: f64) -> Vec<f64> {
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
    pub(super) fn nonnegative_slopes(&self) -> Vec<usize> {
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
    pub(super) fn supported(&self, alpha: &[f64]) -> bool {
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
pub(super) struct LinearFit {
    pub(super) x: Vec<f64>,
    pub(super) ssr: f64,
    pub(super) status: String,
}

/// Whether every break angle (increasing) has at least [`POINTS_PAST_EACH_BREAK`] points
/// between it and the next (or beyond the last), each point at the coordinate `along(α)`:
/// `α` for one side, `|α|` for the mirrored curve's two sides at once.
pub(super) fn points_past_each(alpha: &[f64], angles: &[f64], along: impl Fn(f64) -> f64) -> bool {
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

/// Most terms of the linear model: `a0`, `C_Z0` and a slope for each hinge of either side.
const MAX_TERMS: usize = 2 + 2 * MAX_HINGES;

/// The design matrix's row at `alpha`: `(α, 1, -d_1(α), ..., -d_h(α))`, zero past the
/// model's `2 + h` terms. On the stack: the break-angle searches build some hundred thousand.
pub(super) fn design_row(breaks: &Breaks, alpha: f64) -> [f64; MAX_TERMS] {
    let mut r = [0.0; MAX_TERMS];
    r[0] = alpha;
    r[1] = 1.0;
    let slopes = &mut r[2..];
    match &breaks.lower {
        None => {
            for (s, &a) in slopes.iter_mut().zip(&breaks.upper) {
                *s = -unit_deviation(alpha, a);
            }
        }
        Some(lower) => {
            let (up, down) = slopes.split_at_mut(breaks.upper.len());
            for (s, &a) in up.iter_mut().zip(&breaks.upper) {
                *s = -(alpha - a).max(0.0);
            }
            for (s, &a) in down.iter_mut().zip(lower) {
                *s = -(alpha - a).min(0.0);
            }
        }
    }
    r
}

/// The model's value at `alpha` for the parameters `x = (a0, C_Z0, b...)`.
pub(super) fn model_at(breaks: &Breaks, alpha: f64, x: &[f64]) -> f64 {
    design_row(breaks, alpha)
        .iter()
        .zip(x)
        .map(|(r, v)| r * v)
        .sum()
}

/// The sum of squared residuals of the model `x` at fixed break angles.
pub(super) fn ssr_at(alpha: &[f64], c: &[f64], breaks: &Breaks, x: &[f64]) -> f64 {
    alpha
        .iter()
        .zip(c)
        .map(|(&a, &y)| (model_at(breaks, a, x) - y).powi(2))
        .sum()
}

/// `AᵀA` and `Aᵀc` of the linear model at fixed break angles (summed on the stack, one
/// matrix built at the end).
pub(super) fn normal_matrices(
    alpha: &[f64],
    c: &[f64],
    breaks: &Breaks,
) -> (faer::Mat<f64>, faer::Mat<f64>) {
    let p = 2 + breaks.count();
    let mut ata = [[0.0; MAX_TERMS]; MAX_TERMS];
    let mut atc = [0.0; MAX_TERMS];
    for (&a, &y) in alpha.iter().zip(c) {
        let r = design_row(breaks, a);
        for i in 0..p {
            atc[i] += r[i] * y;
            for j in i..p {
                ata[i][j] += r[i] * r[j];
            }
        }
    }
    (
        faer::Mat::from_fn(p, p, |i, j| ata[i.min(j)][i.max(j)]),
        faer::Mat::from_fn(p, 1, |i, _| atc[i]),
    )
}

/// The profile cost (SSR) at fixed break angles, as [`linear_at`] finds it, without the QP
/// where the bounds active at the optimum are the ones the unconstrained solution violates:
/// those parameters are held at their bounds, the rest solved from the reduced normal
/// equations, and the point accepted when it is feasible and every held bound's multiplier
/// has the sign of a minimum (the Karush-Kuhn-Tucker conditions of the convex problem, so the
/// cost is the QP's). Otherwise the QP decides. The break-angle searches evaluate this a few
/// thousand times.
pub(super) fn profile_ssr(
    alpha: &[f64],
    c: &[f64],
    breaks: &Breaks,
    min_slope: Option<f64>,
) -> f64 {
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
pub(super) fn linear_at(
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
pub(super) struct Profile<'a> {
    pub(super) alpha: &'a [f64],
    pub(super) c: &'a [f64],
    pub(super) min_slope: Option<f64>,
}

impl Profile<'_> {
    /// The profile cost of the break angles (each side sorted here).
    pub(super) fn of(&self, breaks: &Breaks) -> f64 {
        let increasing = |v: &[f64]| v.windows(2).all(|w| w[0] <= w[1]);
        let sorted_copy;
        let sorted = if increasing(&breaks.upper) && breaks.lower.as_deref().is_none_or(increasing)
        {
            breaks
        } else {
            let mut s = breaks.clone();
            s.upper.sort_by(f64::total_cmp);
            if let Some(l) = s.lower.as_mut() {
                l.sort_by(f64::total_cmp);
            }
            sorted_copy = s;
            &sorted_copy
        };
        if !sorted.supported(self.alpha) {
            return f64::INFINITY;
        }
        profile_ssr(self.alpha, self.c, sorted, self.min_slope)
    }

    /// The profile cost of the symmetric curve with these break angles.
    pub(super) fn at(&self, angles: &[f64]) -> f64 {
        self.of(&Breaks::mirrored(angles))
    }
}

/// The profile cost as a function of one break angle, the others held.
pub(super) struct OneAngle<'a> {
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
pub(super) fn refine_angle(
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
pub(super) fn search_angles(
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

/// The hinge count of one side by BIC: counts `first..=last` of break angles in `(lo, hi)`
/// searched by [`search_angles`] (each count adding one angle to the best of the count
/// before), counting up and stopping at the first count that does not lower the BIC; `other`
/// hinges of the other side count in the BIC. Returns the chosen (BIC, angles) and the counts
/// tried.
pub(super) fn count_up(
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
