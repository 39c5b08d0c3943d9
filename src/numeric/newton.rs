//! Damped Newton with the Jacobian kept while it contracts (the chord method): the solver
//! of the harmonic-balance equations in both of their parameterisations.

use super::small_lu::SmallLu;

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
    /// Euclidean norm of the residual there.
    pub norm: f64,
    /// Iterations used.
    pub iterations: usize,
}

/// Solves `residual(y) = 0` from `y0`: Newton steps with backtracking on the residual norm,
/// the factored Jacobian kept while the norm falls at least fourfold per step and refreshed
/// otherwise (a stale one is never damped below 0.2); trial points must be `admissible`.
/// `warm` may hold a nearby solution's factorization to start from and holds the last one
/// used on success. Converged when the norm is below `tol` after at least one step (or when
/// a fresh Jacobian can do no better and the norm is already below `tol`).
pub fn chord_newton<const N: usize>(
    y0: [f64; N],
    residual: impl Fn(&[f64; N]) -> [f64; N],
    jacobian: impl Fn(&[f64; N]) -> [[f64; N]; N],
    admissible: impl Fn(&[f64; N]) -> bool,
    tol: f64,
    max_iters: usize,
    warm: &mut Option<SmallLu<N>>,
) -> Result<NewtonEnd<N>, (NewtonFailure, NewtonEnd<N>)> {
    let norm_of = |f: &[f64; N]| f.iter().map(|v| v * v).sum::<f64>().sqrt();
    let mut y = y0;
    let mut f = residual(&y);
    let mut norm = norm_of(&f);
    let mut lu: Option<Option<SmallLu<N>>> = warm.take().map(Some);
    let end = |y, norm, iterations| NewtonEnd {
        y,
        norm,
        iterations,
    };
    for it in 0..max_iters {
        if norm < tol && it > 0 {
            *warm = lu.flatten();
            return Ok(end(y, norm, it));
        }
        let fresh = lu.is_none();
        let factors = lu.get_or_insert_with(|| SmallLu::new(jacobian(&y)));
        let d = factors
            .as_ref()
            .map_or([f64::NAN; N], |lu| lu.solve(f.map(|v| -v)));
        if d.iter().any(|v| !v.is_finite()) {
            if fresh {
                return stop(NewtonFailure::Singular, end(y, norm, it), tol);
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
                return stop(NewtonFailure::NoDescent, end(y, norm, it), tol);
            }
            lu = None;
            continue;
        }
        if norm > 0.25 * before {
            lu = None;
        }
    }
    if norm < tol {
        *warm = lu.flatten();
        return Ok(end(y, norm, max_iters));
    }
    Err((NewtonFailure::Budget, end(y, norm, max_iters)))
}

fn stop<const N: usize>(
    why: NewtonFailure,
    end: NewtonEnd<N>,
    tol: f64,
) -> Result<NewtonEnd<N>, (NewtonFailure, NewtonEnd<N>)> {
    if end.norm < tol {
        Ok(end)
    } else {
        Err((why, end))
    }
}
