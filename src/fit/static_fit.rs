//! The static-curve fit: slope `a0`, stall angle `α1` and post-stall slope `b1` of eq 3.32
//! (symmetric curve of Appendix D) to a static polar, by least squares.
//!
//! For a fixed break point the model `C = a0 α - b1 d(α; α1)`, with
//! `d = (α - α1)⁺ + (α + α1)⁻`, is linear in `(a0, b1)`: a convex QP with the bounds
//! `b1 >= 0` (and `a0 >= a0_min` for lift), solved with clarabel. The break point is found by
//! an outer one-dimensional search: a grid scan of the profile cost, refined by golden
//! section (argmin's `GoldenSectionSearch`) around the best grid point.

use crate::aero::StaticCurve;
use crate::error::{invalid, Error, Result};
use crate::signal::ingest::{LoopReader, Sample};
use argmin::core::{CostFunction, Executor, State};
use argmin::solver::goldensectionsearch::GoldenSectionSearch;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
};
use serde::Serialize;
use std::path::Path;

/// A static polar: angles (radians) and coefficient values.
#[derive(Debug, Clone, PartialEq)]
pub struct Polar {
    /// The file it was read from (named in errors).
    pub path: std::path::PathBuf,
    /// Angles of attack, radians.
    pub alpha_rad: Vec<f64>,
    /// Coefficient columns by name (`cl`, `cm`).
    pub coefficients: Vec<(String, Vec<f64>)>,
}

/// Reads a polar (CSV with `alpha_deg` or `alpha_rad` and coefficient columns; a quasi-static
/// loop such as McAlister's frame 13205 works as is: every point is used).
pub fn read_polar(path: &Path) -> Result<Polar> {
    let mut reader = LoopReader::open(path, &[])?;
    if !reader.columns().has_alpha() {
        return Err(Error::Data {
            path: path.to_path_buf(),
            line: 1,
            column: Some("alpha_deg".into()),
            message: "a polar needs an alpha_deg (or alpha_rad) column".into(),
        });
    }
    let names = reader.columns().coefficient_names();
    let mut alpha = Vec::new();
    let mut values = vec![Vec::new(); names.len()];
    let mut s = Sample::default();
    while reader.next_sample(&mut s)? {
        alpha.push(s.alpha);
        for (v, x) in values.iter_mut().zip(&s.values) {
            v.push(*x);
        }
    }
    Ok(Polar {
        path: path.to_path_buf(),
        alpha_rad: alpha,
        coefficients: names.into_iter().zip(values).collect(),
    })
}

/// The range of lift slopes a static fit may return, /rad: thin-airfoil theory's 2π with the
/// spread of real airfoils and compressibility at low Mach numbers (measured NACA 0012
/// slopes are 5.7-6.9 /rad); outside it the polar does not determine the slope.
pub const LIFT_SLOPE_RANGE_PER_RAD: (f64, f64) = (3.0, 8.0);

/// Points a polar needs on each side of the stall angle, and the attached span, degrees.
pub const POLAR_POINTS_EACH_SIDE: usize = 3;

/// Smallest span of attached angles (below the stall angle) a polar must cover, degrees.
pub const POLAR_ATTACHED_SPAN_DEG: f64 = 4.0;

/// Refuses a lift polar that does not cover what its static fit needs, or a fit whose lift
/// slope is not an airfoil's: at least [`POLAR_POINTS_EACH_SIDE`] points below the fitted stall
/// angle spanning [`POLAR_ATTACHED_SPAN_DEG`], as many past it, and a slope within
/// [`LIFT_SLOPE_RANGE_PER_RAD`]. The error names the angle range found and what is missing.
pub fn check_lift_polar(polar: &Polar, fit: &StaticFit) -> Result<()> {
    let a1 = fit.curve.stall_angle_rad;
    let (lo, hi) = polar
        .alpha_rad
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), a| {
            (l.min(*a), h.max(*a))
        });
    let attached: Vec<f64> = polar
        .alpha_rad
        .iter()
        .copied()
        .filter(|a| a.abs() < a1)
        .collect();
    let stalled = polar.alpha_rad.iter().filter(|a| **a > a1).count();
    let span = attached
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), a| {
            (l.min(*a), h.max(*a))
        });
    let span_deg = if attached.is_empty() {
        0.0
    } else {
        (span.1 - span.0).to_degrees()
    };
    let found = format!(
        "the polar covers {:.1} to {:.1} deg, {} point(s) below the fitted stall angle {:.1} deg (spanning {:.1} deg) and {} past it",
        lo.to_degrees(),
        hi.to_degrees(),
        attached.len(),
        a1.to_degrees(),
        span_deg,
        stalled
    );
    let fault = |what: String| {
        crate::error::data_error(
            &polar.path,
            1,
            Some("alpha_deg"),
            format!("{found}: {what}"),
        )
    };
    if attached.len() < POLAR_POINTS_EACH_SIDE || span_deg < POLAR_ATTACHED_SPAN_DEG {
        return Err(fault(format!(
            "the attached range is missing: at least {POLAR_POINTS_EACH_SIDE} points below stall spanning {POLAR_ATTACHED_SPAN_DEG} deg are needed to determine the lift slope"
        )));
    }
    if stalled < POLAR_POINTS_EACH_SIDE {
        return Err(fault(format!(
            "the post-stall range is missing: at least {POLAR_POINTS_EACH_SIDE} points past stall are needed to determine the post-stall slope"
        )));
    }
    let (smin, smax) = LIFT_SLOPE_RANGE_PER_RAD;
    let a0 = fit.curve.slope_per_rad;
    if !(smin..=smax).contains(&a0) {
        return Err(fault(format!(
            "the fitted lift slope {a0:.2} /rad is outside {smin}-{smax} /rad: no airfoil's"
        )));
    }
    Ok(())
}

/// The outcome of a static fit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StaticFit {
    /// The fitted curve.
    pub curve: StaticCurve,
    /// Standard errors of (a0, α1 in degrees, b1).
    pub standard_errors: [f64; 3],
    /// rms residual.
    pub rms_residual: f64,
    /// Number of points.
    pub points: usize,
    /// clarabel's status at the final break point.
    pub status: String,
}

/// Unit deviation `d(α; α1) = (α - α1)⁺ + (α + α1)⁻` (the stall deviation with `b1 = 1`).
fn unit_deviation(alpha: f64, alpha1: f64) -> f64 {
    if alpha > alpha1 {
        alpha - alpha1
    } else if alpha < -alpha1 {
        alpha + alpha1
    } else {
        0.0
    }
}

/// Bounded least squares in `(a0, b1)` for a fixed break point: returns `(a0, b1, ssr, status)`.
fn qp_at(
    alpha: &[f64],
    c: &[f64],
    alpha1: f64,
    min_slope: Option<f64>,
) -> Result<(f64, f64, f64, SolverStatus)> {
    // ½‖A x - c‖² = ½ xᵀ (AᵀA) x - (Aᵀc)ᵀ x + const, A = [α, -d].
    let (mut aa, mut ab, mut bb, mut ac, mut bc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (&a, &y) in alpha.iter().zip(c) {
        let d = -unit_deviation(a, alpha1);
        aa += a * a;
        ab += a * d;
        bb += d * d;
        ac += a * y;
        bc += d * y;
    }
    let p = CscMatrix::from(&[[aa, ab], [0.0, bb]]);
    let q = vec![-ac, -bc];
    // Constraints A x + s = b, s >= 0: -b1 <= 0, and -a0 <= -min_slope.
    let (a, b) = match min_slope {
        Some(lo) => (CscMatrix::from(&[[0.0, -1.0], [-1.0, 0.0]]), vec![0.0, -lo]),
        None => (CscMatrix::from(&[[0.0, -1.0]]), vec![0.0]),
    };
    let cones = [NonnegativeConeT(b.len())];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-12)
        .tol_gap_rel(1e-12)
        .tol_feas(1e-12)
        .build()
        .map_err(|e| invalid("clarabel settings", f64::NAN, &format!("{e:?}")))?;
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings).map_err(|e| {
        invalid(
            "static fit",
            alpha1,
            &format!("clarabel refused the problem: {e:?}"),
        )
    })?;
    solver.solve();
    let status = solver.solution.status;
    if !matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved) {
        return Err(Error::NotConverged {
            what: format!(
                "static-curve QP at α1 = {:.3} deg (clarabel status {status:?})",
                alpha1.to_degrees()
            ),
            iterations: solver.solution.iterations as u64,
            residual: solver.solution.r_prim.max(solver.solution.r_dual),
        });
    }
    let (a0, b1) = (solver.solution.x[0], solver.solution.x[1].max(0.0));
    let ssr: f64 = alpha
        .iter()
        .zip(c)
        .map(|(&al, &y)| (a0 * al - b1 * unit_deviation(al, alpha1) - y).powi(2))
        .sum();
    Ok((a0, b1, ssr, status))
}

struct Profile<'a> {
    alpha: &'a [f64],
    c: &'a [f64],
    min_slope: Option<f64>,
}

impl CostFunction for Profile<'_> {
    type Param = f64;
    type Output = f64;
    fn cost(&self, a1: &f64) -> std::result::Result<f64, argmin::core::Error> {
        Ok(qp_at(self.alpha, self.c, *a1, self.min_slope).map_or(f64::INFINITY, |r| r.2))
    }
}

/// Fits `a0, α1, b1` to `(α, C)` points. `stall_angle_rad`: fixed break point (the moment
/// uses the lift's), or `None` to search it in `(0.5°, max|α|)`. `min_slope`: lower bound of
/// `a0` (lift: a small positive number; moment: `None`).
pub fn fit_static_curve(
    alpha: &[f64],
    c: &[f64],
    stall_angle_rad: Option<f64>,
    min_slope: Option<f64>,
) -> Result<StaticFit> {
    let n = alpha.len();
    if n < 4 || c.len() != n {
        return Err(invalid(
            "polar",
            n as f64,
            "a static fit needs at least 4 points",
        ));
    }
    let amax = alpha.iter().map(|a| a.abs()).fold(0.0, f64::max);
    let alpha1 = match stall_angle_rad {
        Some(a1) => a1,
        None => {
            let lo = 0.5f64.to_radians();
            let hi = amax;
            if hi <= lo {
                return Err(invalid(
                    "polar",
                    amax.to_degrees(),
                    "the angles do not reach past 0.5 deg: no stall to fit",
                ));
            }
            let profile = Profile {
                alpha,
                c,
                min_slope,
            };
            let grid = 60;
            let (mut best, mut best_cost) = (lo, f64::INFINITY);
            for g in 0..=grid {
                let a1 = lo + (hi - lo) * g as f64 / grid as f64;
                let cost = profile.cost(&a1).unwrap_or(f64::INFINITY);
                if cost < best_cost {
                    best = a1;
                    best_cost = cost;
                }
            }
            let step = (hi - lo) / grid as f64;
            let (l, h) = ((best - step).max(lo), (best + step).min(hi));
            let gss = GoldenSectionSearch::new(l, h)
                .and_then(|g| g.with_tolerance(1e-10))
                .map_err(|e| invalid("stall search", best, &e.to_string()))?;
            let refined = Executor::new(profile, gss)
                .configure(|s| s.param(best).max_iters(200))
                .run()
                .ok()
                .and_then(|r| r.state().get_best_param().copied())
                .unwrap_or(best);
            let check = Profile {
                alpha,
                c,
                min_slope,
            };
            if check.cost(&refined).unwrap_or(f64::INFINITY) <= best_cost {
                refined
            } else {
                best
            }
        }
    };
    let (a0, b1, ssr, status) = qp_at(alpha, c, alpha1, min_slope)?;
    // Standard errors from the Jacobian of C = a0 α - b1 d(α; α1) in (a0, α1, b1).
    let mut jtj = [[0.0; 3]; 3];
    for &a in alpha {
        let da1 = if a > alpha1 {
            b1
        } else if a < -alpha1 {
            -b1
        } else {
            0.0
        };
        let row = [a, da1, -unit_deviation(a, alpha1)];
        for i in 0..3 {
            for j in 0..3 {
                jtj[i][j] += row[i] * row[j];
            }
        }
    }
    let m = faer::Mat::<f64>::from_fn(3, 3, |i, j| jtj[i][j]);
    let sigma2 = ssr / (n as f64 - 3.0).max(1.0);
    let standard_errors = match m.llt(faer::Side::Lower) {
        Ok(llt) => {
            use faer::prelude::*;
            let inv = llt.solve(faer::Mat::<f64>::identity(3, 3));
            [
                (sigma2 * inv[(0, 0)]).sqrt(),
                (sigma2 * inv[(1, 1)]).sqrt().to_degrees(),
                (sigma2 * inv[(2, 2)]).sqrt(),
            ]
        }
        Err(_) => [f64::NAN; 3],
    };
    Ok(StaticFit {
        curve: StaticCurve::single_break(a0, alpha1, b1),
        standard_errors,
        rms_residual: (ssr / n as f64).sqrt(),
        points: n,
        status: format!("{status:?}"),
    })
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
}
