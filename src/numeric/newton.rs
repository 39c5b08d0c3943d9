//! Damped Newton with the Jacobian kept while it contracts (the chord method): the solver
//! of the harmonic-balance equations in both of their parameterisations.

use super::small_lu::SmallLu;
use crate::error::{invalid, Result};
use serde::{Deserialize, Serialize};

/// When a Newton solve has converged, and how many iterations it may take.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NewtonSettings {
    /// Converged when the residual's Euclidean norm is below this and the last step moved
    /// no component by more than `1e3` times this, relative (`|Δy_i| <= 1e3 tol (1 + |y_i|)`).
    pub tolerance: f64,
    /// Iteration budget.
    pub max_iterations: usize,
}

impl Default for NewtonSettings {
    /// A residual norm of 1e-10 (the branch searches' tolerance) within 30 iterations.
    fn default() -> Self {
        Self::new(1e-10, 30)
    }
}

impl NewtonSettings {
    /// Settings of a given tolerance and iteration budget.
    pub const fn new(tolerance: f64, max_iterations: usize) -> Self {
        Self {
            tolerance,
            max_iterations,
        }
    }

    /// Refuses a tolerance that is not positive and finite, or a budget of no iterations.
    pub fn validate(&self) -> Result<()> {
        if !(self.tolerance.is_finite() && self.tolerance > 0.0) {
            return Err(invalid(
                "tolerance",
                self.tolerance,
                "must be positive and finite",
            ));
        }
        if self.max_iterations == 0 {
            return Err(invalid(
                "max_iterations",
                0.0,
                "must be at least one iteration",
            ));
        }
        Ok(())
    }
}

/// Why a Newton solve stopped without converging.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NewtonFailure {
    /// A fresh Jacobian was singular.
    Singular,
    /// No step along a fresh Newton direction reduced the residual.
    NoDescent,
    /// The iteration budget ran out.
    Budget,
}

/// The end of a Newton solve: the last iterate, its residual norm and the iterations used.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonEnd<const N: usize> {
    /// Last iterate.
    pub y: [f64; N],
    /// The residual there (what a caller would otherwise evaluate again).
    pub residual: [f64; N],
    /// Euclidean norm of the residual there.
    pub norm: f64,
    /// Iterations used.
    pub iterations: usize,
}

/// Solves `residual(y) = 0` from `y0`: Newton steps with backtracking on the residual norm,
/// the factored Jacobian kept while the norm falls at least fourfold per step and refreshed
/// otherwise (a stale one is never damped below 0.2); trial points must be `admissible`.
/// `warm` may hold a nearby solution's factorization to start from and holds the last one
/// used on success. Converged as [`NewtonSettings::tolerance`] says, after at least one step
/// (or when a fresh Jacobian can do no better and the norm is already below the tolerance),
/// within [`NewtonSettings::max_iterations`].
pub fn chord_newton<const N: usize>(
    y0: [f64; N],
    residual: impl Fn(&[f64; N]) -> [f64; N],
    jacobian: impl Fn(&[f64; N]) -> [[f64; N]; N],
    admissible: impl Fn(&[f64; N]) -> bool,
    settings: NewtonSettings,
    warm: &mut Option<SmallLu<N>>,
) -> std::result::Result<NewtonEnd<N>, (NewtonFailure, NewtonEnd<N>)> {
    let NewtonSettings {
        tolerance: tol,
        max_iterations: max_iters,
    } = settings;
    let norm_of = |f: &[f64; N]| f.iter().map(|v| v * v).sum::<f64>().sqrt();
    let mut y = y0;
    let mut f = residual(&y);
    let mut norm = norm_of(&f);
    let mut lu: Option<Option<SmallLu<N>>> = warm.take().map(Some);
    let end = |y, residual, norm, iterations| NewtonEnd {
        y,
        residual,
        norm,
        iterations,
    };
    let step_tol = 1e3 * tol;
    let mut last_step_small = false;
    for it in 0..max_iters {
        if norm < tol && it > 0 && last_step_small {
            *warm = lu.flatten();
            return Ok(end(y, f, norm, it));
        }
        let fresh = lu.is_none();
        let factors = lu.get_or_insert_with(|| SmallLu::new(jacobian(&y)));
        let d = factors
            .as_ref()
            .map_or([f64::NAN; N], |lu| lu.solve(f.map(|v| -v)));
        if d.iter().any(|v| !v.is_finite()) {
            if fresh {
                return stop(NewtonFailure::Singular, end(y, f, norm, it), tol);
            }
            lu = None;
            continue;
        }
        let before = norm;
        let mut t = 1.0;
        let mut accepted = false;
        for _ in 0..30 {
            let trial: [f64; N] = std::array::from_fn(|i| y[i] + t * d[i]);
            if admissible(&trial) {
                let ft = residual(&trial);
                let n = norm_of(&ft);
                if n.is_finite() && n < norm * (1.0 - 1e-4 * t) {
                    last_step_small = (0..N)
                        .all(|i| (trial[i] - y[i]).abs() <= step_tol * (1.0 + trial[i].abs()));
                    y = trial;
                    f = ft;
                    norm = n;
                    accepted = true;
                    break;
                }
            }
            t *= 0.5;
            if !fresh && t < 0.2 {
                // An old Jacobian that needs damping: refresh it instead.
                break;
            }
        }
        if !accepted {
            if fresh {
                return stop(NewtonFailure::NoDescent, end(y, f, norm, it), tol);
            }
            lu = None;
            continue;
        }
        if norm > 0.25 * before {
            lu = None;
        }
    }
    if norm < tol && last_step_small {
        *warm = lu.flatten();
        return Ok(end(y, f, norm, max_iters));
    }
    Err((NewtonFailure::Budget, end(y, f, norm, max_iters)))
}

fn stop<const N: usize>(
    why: NewtonFailure,
    end: NewtonEnd<N>,
    tol: f64,
) -> std::result::Result<NewtonEnd<N>, (NewtonFailure, NewtonEnd<N>)> {
    if end.norm < tol {
        Ok(end)
    } else {
        Err((why, end))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A residual that is already below the tolerance far from its root (a badly scaled
    /// equation, `1e-12 (y - 1)`), started from a wrong kept Jacobian that halves the step:
    /// the residual test alone would stop at `y = 0.5`; the step test must carry Newton on
    /// to the root `y = 1`.
    #[test]
    fn a_small_residual_with_a_large_step_is_not_converged() {
        let mut warm = SmallLu::new([[2e-12]]);
        let end = chord_newton(
            [0.0],
            |y| [1e-12 * (y[0] - 1.0)],
            |_| [[1e-12]],
            |_| true,
            NewtonSettings::new(1e-10, 20),
            &mut warm,
        )
        .unwrap();
        assert!((end.y[0] - 1.0).abs() < 1e-6, "{end:?}");
    }

    /// Plain Newton on a smooth system converges to the known root with a step below the
    /// test's threshold.
    #[test]
    fn converges_to_the_root_of_a_smooth_system() {
        // x^2 + y^2 = 2, x = y: root (1, 1).
        let end = chord_newton(
            [2.0, 0.5],
            |v| [v[0] * v[0] + v[1] * v[1] - 2.0, v[0] - v[1]],
            |v| [[2.0 * v[0], 2.0 * v[1]], [1.0, -1.0]],
            |_| true,
            NewtonSettings::new(1e-12, 50),
            &mut None,
        )
        .unwrap();
        assert!(
            (end.y[0] - 1.0).abs() < 1e-9 && (end.y[1] - 1.0).abs() < 1e-9,
            "{end:?}"
        );
    }
}
