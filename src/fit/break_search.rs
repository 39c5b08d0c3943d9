//! The break angles of a static curve and their search: the linear model at fixed break
//! angles (its design rows, normal equations and the bounded least squares of its slopes), the
//! profile cost of a set of break angles, and the grid scan and golden sections that find the
//! best angles for each hinge count, counted up by BIC.

use super::hinges::HingeTrial;
use crate::aero::MAX_HINGES;
use crate::error::{invalid, Error, Result};
use crate::numeric::small_lu::SmallLu;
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
    pub(super) fn supported(&self, sums: &PolarSums) -> bool {
        let spaced = |v: &[f64]| {
            v.windows(2)
                .all(|w| w[1] - w[0] >= MIN_HINGE_SPACING_DEG.to_radians())
        };
        // Each break angle (increasing outward) with the next one out, or infinity.
        let past_each = |angles: &[f64], count: &dyn Fn(f64, f64) -> usize| {
            angles.iter().enumerate().all(|(j, &a)| {
                let next = angles.get(j + 1).copied().unwrap_or(f64::INFINITY);
                count(a, next) >= POINTS_PAST_EACH_BREAK
            })
        };
        let above = |a: f64, next: f64| sums.above_up_to(a, next);
        let Some(lower) = &self.lower else {
            // The mirrored curve's two sides at once: the points at |α| in (a, next].
            let either = |a: f64, next: f64| above(a, next) + sums.below_down_to(-a, -next);
            return spaced(&self.upper) && past_each(&self.upper, &either);
        };
        // The negative side (increasing): the next break out of `lower[j]` is `lower[j - 1]`.
        let lower_supported = lower.iter().enumerate().all(|(j, &a)| {
            let next = if j == 0 {
                f64::NEG_INFINITY
            } else {
                lower[j - 1]
            };
            sums.below_down_to(a, next) >= POINTS_PAST_EACH_BREAK
        });
        spaced(&self.upper) && spaced(lower) && past_each(&self.upper, &above) && lower_supported
    }

    /// The terms of each column of the design matrix as ramps: `α`, `1`, and each hinge's
    /// `-d_j(α)` (two ramps for a mirrored hinge, one for a side's own).
    fn ramp_columns(&self) -> ([[Ramp; 2]; MAX_TERMS], [usize; MAX_TERMS]) {
        let everywhere = |slope, offset| Ramp {
            lo: f64::NEG_INFINITY,
            hi: f64::INFINITY,
            slope,
            offset,
        };
        let none = everywhere(0.0, 0.0);
        let mut columns = [[none; 2]; MAX_TERMS];
        let mut counts = [0; MAX_TERMS];
        columns[0][0] = everywhere(1.0, 0.0);
        columns[1][0] = everywhere(0.0, 1.0);
        counts[0] = 1;
        counts[1] = 1;
        // -(α - a) past an upper break a; -(α - a) below a lower one.
        let past = |a: f64| Ramp {
            lo: a,
            hi: f64::INFINITY,
            slope: -1.0,
            offset: a,
        };
        let short_of = |a: f64| Ramp {
            lo: f64::NEG_INFINITY,
            hi: a,
            slope: -1.0,
            offset: a,
        };
        for (j, &a) in self.upper.iter().enumerate() {
            columns[2 + j][0] = past(a);
            counts[2 + j] = 1;
            if self.lower.is_none() {
                columns[2 + j][1] = short_of(-a);
                counts[2 + j] = 2;
            }
        }
        for (j, &a) in self.lower.iter().flatten().enumerate() {
            columns[2 + self.upper.len() + j][0] = short_of(a);
            counts[2 + self.upper.len() + j] = 1;
        }
        (columns, counts)
    }
}

/// One term of a design column: `slope α + offset` for `lo < α < hi`, zero elsewhere (a
/// ramp is zero at its finite end, so whether the end counts does not matter).
#[derive(Debug, Clone, Copy)]
struct Ramp {
    lo: f64,
    hi: f64,
    slope: f64,
    offset: f64,
}

/// A polar's points sorted by angle with the running sums of `1, α, α², C, αC`: every entry
/// of the normal equations at any break angles is a difference of two running sums (each
/// column is a sum of ramps, each product of two ramps a quadratic in α on an interval), so
/// the profile cost of a set of break angles costs `O(p log n + p²)`, not `O(n p²)`.
#[derive(Debug, Clone)]
pub(super) struct PolarSums {
    alpha: Vec<f64>,
    /// `running[i]` = the sums of `(1, α, α², C, αC)` over the first `i` points.
    running: Vec<[f64; 5]>,
    /// `Σ C²`.
    squares: f64,
}

impl PolarSums {
    /// The sums of a polar's points.
    pub(super) fn new(alpha: &[f64], c: &[f64]) -> Self {
        let mut points: Vec<(f64, f64)> = alpha.iter().copied().zip(c.iter().copied()).collect();
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut running = Vec::with_capacity(points.len() + 1);
        let mut sum = [0.0; 5];
        running.push(sum);
        for &(a, y) in &points {
            for (s, v) in sum.iter_mut().zip([1.0, a, a * a, y, a * y]) {
                *s += v;
            }
            running.push(sum);
        }
        Self {
            alpha: points.iter().map(|p| p.0).collect(),
            running,
            squares: c.iter().map(|y| y * y).sum(),
        }
    }

    /// Number of points with `a < α <= next`.
    fn above_up_to(&self, a: f64, next: f64) -> usize {
        let end = self.alpha.partition_point(|&x| x <= next);
        end.saturating_sub(self.alpha.partition_point(|&x| x <= a))
    }

    /// Number of points with `next <= α < a`.
    fn below_down_to(&self, a: f64, next: f64) -> usize {
        let end = self.alpha.partition_point(|&x| x < a);
        end.saturating_sub(self.alpha.partition_point(|&x| x < next))
    }

    /// The sums of `(1, α, α², C, αC)` over the sorted points `first..end`.
    fn between(&self, first: usize, end: usize) -> [f64; 5] {
        if end <= first {
            return [0.0; 5];
        }
        let (e, f) = (&self.running[end], &self.running[first]);
        std::array::from_fn(|k| e[k] - f[k])
    }

    /// `AᵀA` (upper triangle) and `Aᵀc` of the linear model at `breaks`.
    fn normal_equations(
        &self,
        breaks: &Breaks,
    ) -> ([[f64; MAX_TERMS]; MAX_TERMS], [f64; MAX_TERMS]) {
        let p = 2 + breaks.count();
        let (columns, counts) = breaks.ramp_columns();
        // Each ramp's points as the index range `first..end` of the sorted angles (the
        // intersection of two ramps is then the later first and the earlier end).
        let range = |u: &Ramp| {
            (
                self.alpha.partition_point(|&x| x <= u.lo),
                self.alpha.partition_point(|&x| x < u.hi),
            )
        };
        let ranges: [[(usize, usize); 2]; MAX_TERMS] =
            std::array::from_fn(|i| std::array::from_fn(|k| range(&columns[i][k])));
        let mut ata = [[0.0; MAX_TERMS]; MAX_TERMS];
        let mut atc = [0.0; MAX_TERMS];
        for i in 0..p {
            for (u, &(uf, ue)) in columns[i][..counts[i]].iter().zip(&ranges[i]) {
                let m = self.between(uf, ue);
                atc[i] += u.slope * m[4] + u.offset * m[3];
                for j in i..p {
                    for (v, &(vf, ve)) in columns[j][..counts[j]].iter().zip(&ranges[j]) {
                        let m = self.between(uf.max(vf), ue.min(ve));
                        ata[i][j] += u.slope * v.slope * m[2]
                            + (u.slope * v.offset + u.offset * v.slope) * m[1]
                            + u.offset * v.offset * m[0];
                    }
                }
            }
        }
        (ata, atc)
    }
}

/// The linear fit at fixed break angles: `x = (a0, C_Z0, b_1, ..., b_h)`.
#[derive(Debug, Clone)]
pub(super) struct LinearFit {
    pub(super) x: Vec<f64>,
    pub(super) ssr: f64,
    pub(super) status: super::static_fit::LinearSolve,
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
                status: super::static_fit::LinearSolve::NormalEquations,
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
        .map_err(|e| crate::error::failed("clarabel settings", format_args!("{e:?}")))?;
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
        status: super::static_fit::LinearSolve::QuadraticProgram {
            almost_solved: status == SolverStatus::AlmostSolved,
        },
    })
}

/// The resolution of the searches' profile cost relative to `Σ C²`: the rounding of its
/// quadratic form ([`Profile::of`], about `p² ε Σ C²` with `p <= 10` terms) with a margin. As
/// an rms residual it is 1e-6 of the data's rms, below the resolution of any measured polar
/// (three or four digits).
pub(super) const COST_RESOLUTION: f64 = 1e-12;

/// The profile cost of a set of break angles (infinite where unsupported or unsolvable).
pub(super) struct Profile<'a> {
    pub(super) alpha: &'a [f64],
    pub(super) c: &'a [f64],
    pub(super) min_slope: Option<f64>,
    sums: PolarSums,
}

impl<'a> Profile<'a> {
    /// The profile cost of the polar `(alpha, c)` with `a0 >= min_slope`.
    pub(super) fn new(alpha: &'a [f64], c: &'a [f64], min_slope: Option<f64>) -> Self {
        Self {
            alpha,
            c,
            min_slope,
            sums: PolarSums::new(alpha, c),
        }
    }

    /// The profile cost (SSR) of the break angles (each side sorted here) for the searches:
    /// the quadratic form `Σ C² - 2 xᵀAᵀc + xᵀAᵀA x` of the running sums, good to
    /// [`COST_RESOLUTION`] of `Σ C²`.
    pub(super) fn of(&self, breaks: &Breaks) -> f64 {
        self.solved(breaks, |x, ata, atc| {
            let p = x.len();
            let mut ssr = self.sums.squares;
            for i in 0..p {
                ssr -= 2.0 * x[i] * atc[i];
                for j in 0..p {
                    ssr += x[i] * ata[i.min(j)][i.max(j)] * x[j];
                }
            }
            ssr.max(0.0)
        })
    }

    /// The profile cost with the residuals summed directly, to the last digit of a
    /// near-exact fit: the cost the hinge counts are judged by.
    pub(super) fn exact(&self, breaks: &Breaks) -> f64 {
        self.solved(breaks, |x, _, _| ssr_at(self.alpha, self.c, breaks, x))
    }

    /// The profile cost of the symmetric curve with these break angles, for the searches.
    pub(super) fn at(&self, angles: &[f64]) -> f64 {
        self.of(&Breaks::mirrored(angles))
    }

    /// The profile cost of the symmetric curve with these break angles, judged.
    pub(super) fn exact_at(&self, angles: &[f64]) -> f64 {
        self.exact(&Breaks::mirrored(angles))
    }

    /// The cost `ssr(x, AᵀA, Aᵀc)` of the least-squares slopes at the break angles (sorted
    /// here), as [`linear_at`] finds them, without the QP where the bounds active at the
    /// optimum are the ones the unconstrained solution violates: those parameters are held at
    /// their bounds, the rest solved from the reduced normal equations, and the point
    /// accepted when it is feasible and every held bound's multiplier has the sign of a
    /// minimum (the Karush-Kuhn-Tucker conditions of the convex problem, so the cost is the
    /// QP's). Otherwise the QP decides, its SSR summed directly.
    fn solved(
        &self,
        breaks: &Breaks,
        ssr: impl Fn(&[f64], &[[f64; MAX_TERMS]; MAX_TERMS], &[f64; MAX_TERMS]) -> f64,
    ) -> f64 {
        let increasing = |v: &[f64]| v.windows(2).all(|w| w[0] <= w[1]);
        let sorted_copy;
        let breaks = if increasing(&breaks.upper) && breaks.lower.as_deref().is_none_or(increasing)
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
        if !breaks.supported(&self.sums) {
            return f64::INFINITY;
        }
        let p = 2 + breaks.count();
        let (ata, atc) = self.sums.normal_equations(breaks);
        let a = |i: usize, j: usize| ata[i.min(j)][i.max(j)];
        let mut bounds: Vec<(usize, f64)> = breaks
            .nonnegative_slopes()
            .into_iter()
            .map(|i| (i, 0.0))
            .collect();
        if let Some(lo) = self.min_slope {
            bounds.push((0, lo));
        }
        // The reduced normal equations of the free parameters on the stack, padded to
        // MAX_TERMS with the identity (held and absent parameters solve to their values).
        let solve_with = |held: &[(usize, f64)]| -> Option<Vec<f64>> {
            let is_free = |i: usize| i < p && held.iter().all(|h| h.0 != i);
            let m: [[f64; MAX_TERMS]; MAX_TERMS] = std::array::from_fn(|i| {
                std::array::from_fn(|j| match (is_free(i), is_free(j)) {
                    (true, true) => a(i, j),
                    _ => f64::from(i == j),
                })
            });
            let rhs: [f64; MAX_TERMS] = std::array::from_fn(|i| {
                if is_free(i) {
                    atc[i] - held.iter().map(|&(k, v)| a(i, k) * v).sum::<f64>()
                } else {
                    0.0
                }
            });
            let mut x = SmallLu::new(m)?.solve(rhs)[..p].to_vec();
            for &(k, v) in held {
                x[k] = v;
            }
            x.iter().all(|v| v.is_finite()).then_some(x)
        };
        let feasible = |x: &[f64]| bounds.iter().all(|&(i, l)| x[i] >= l);
        if let Some(x) = solve_with(&[]) {
            if feasible(&x) {
                return ssr(&x, &ata, &atc);
            }
            let held: Vec<(usize, f64)> =
                bounds.iter().copied().filter(|&(i, l)| x[i] < l).collect();
            if let Some(y) = solve_with(&held) {
                // ∂(½ SSR)/∂x_k = (AᵀA x - Aᵀc)_k ≥ 0 at a lower bound held.
                let kkt = held
                    .iter()
                    .all(|&(k, _)| (0..p).map(|j| a(k, j) * y[j]).sum::<f64>() - atc[k] >= 0.0);
                if feasible(&y) && kkt {
                    return ssr(&y, &ata, &atc);
                }
            }
        }
        linear_at(self.alpha, self.c, breaks, self.min_slope).map_or(f64::INFINITY, |f| f.ssr)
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
/// searched by [`search_angles`] on `cost` (each count adding one angle to the best of the
/// count before) and judged by their `judged` cost, counting up and stopping at the first
/// count that does not lower the BIC; `other` hinges of the other side count in the BIC. Returns the chosen (BIC, angles) and the counts
/// tried.
pub(super) fn count_up(
    cost: &dyn Fn(&[f64]) -> f64,
    judged: &dyn Fn(&[f64]) -> f64,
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
        let ssr = judged(&angles);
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A polar of unevenly spaced points, some exactly at break angles.
    fn polar() -> (Vec<f64>, Vec<f64>) {
        let alpha: Vec<f64> = (0..83)
            .map(|i| (-19.0 + 0.5 * i as f64 + 0.1 * (i as f64 * 1.7).sin()).to_radians())
            .collect();
        let c = alpha
            .iter()
            .map(|a| 0.1 + 6.0 * a - (3.0 * a).powi(3))
            .collect();
        (alpha, c)
    }

    #[test]
    fn running_sums_give_the_normal_equations_summed_point_by_point() {
        // The normal equations from the running sums against the same sums taken over the
        // design rows point by point (`normal_matrices`), for a mirrored curve and for a curve
        // with a negative side of its own: equal to rounding (1e-12 of the largest entry).
        let (alpha, c) = polar();
        let sums = PolarSums::new(&alpha, &c);
        let deg = f64::to_radians;
        let cases = [
            Breaks::mirrored(&[deg(9.0), deg(13.5), deg(17.0)]),
            Breaks {
                upper: vec![deg(11.0), deg(16.0)],
                lower: Some(vec![deg(-15.0), deg(-8.75)]),
            },
            Breaks {
                upper: vec![deg(0.6)],
                lower: Some(vec![deg(-0.6)]),
            },
        ];
        for breaks in &cases {
            let p = 2 + breaks.count();
            let (ata, atc) = sums.normal_equations(breaks);
            let (direct, direct_c) = normal_matrices(&alpha, &c, breaks);
            let scale = (0..p).map(|i| direct[(i, i)]).fold(0.0, f64::max);
            for i in 0..p {
                assert!(
                    (atc[i] - direct_c[(i, 0)]).abs() < 1e-12 * scale,
                    "{breaks:?} c {i}"
                );
                for j in i..p {
                    assert!(
                        (ata[i][j] - direct[(i, j)]).abs() < 1e-12 * scale,
                        "{breaks:?} ({i}, {j}): {} vs {}",
                        ata[i][j],
                        direct[(i, j)]
                    );
                }
            }
        }
    }

    #[test]
    fn the_searches_cost_agrees_with_the_directly_summed_one() {
        // The quadratic form of the running sums against the residuals summed directly: the
        // same SSR to 1e-10 of Σ C² on a curve that does not fit the polar exactly.
        let (alpha, c) = polar();
        let profile = Profile::new(&alpha, &c, Some(0.01));
        let squares: f64 = c.iter().map(|y| y * y).sum();
        for breaks in [
            Breaks::mirrored(&[10f64.to_radians()]),
            Breaks {
                upper: vec![12f64.to_radians()],
                lower: Some(vec![(-7f64).to_radians()]),
            },
        ] {
            let (fast, exact) = (profile.of(&breaks), profile.exact(&breaks));
            assert!(exact > 1e-6 * squares, "the curve should not fit exactly");
            assert!((fast - exact).abs() < 1e-10 * squares, "{fast} vs {exact}");
        }
    }
}
