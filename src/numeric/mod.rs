//! Small numerical building blocks shared by the modules: quadrature, bracketed roots, an
//! adaptive Runge-Kutta integrator, Newton and pseudo-arclength continuation, the
//! not-a-knot cubic spline.

pub mod arclength;
pub mod dopri;
pub mod newton;
mod significant;
pub mod small_lu;
pub mod spline;

pub use significant::{push_without_float_noise, without_float_noise};

use argmin::core::{CostFunction, Executor, State, TerminationReason, TerminationStatus};
use argmin::solver::brent::BrentRoot;
use std::f64::consts::PI;

/// Gauss-Legendre nodes and weights on `[-1, 1]` for `n` points, by Newton iteration on the
/// Legendre polynomial `P_n` from the Chebyshev-like start `cos(π (i - 1/4) / (n + 1/2))`
/// (Abramowitz & Stegun 25.4.29-30). Exact for polynomials of degree `2n - 1`.
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (1..=n)
        .map(|i| {
            let mut x = (PI * (i as f64 - 0.25) / (n as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for m in 2..=n {
                    let p2 = ((2 * m - 1) as f64 * x * p1 - (m - 1) as f64 * p0) / m as f64;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            (x, 2.0 / ((1.0 - x * x) * dp * dp))
        })
        .collect()
}

/// `∫_a^b f(x) dx` by composite Gauss-Legendre quadrature: `panels` equal panels of 20
/// points each.
pub fn integrate(f: impl Fn(f64) -> f64, a: f64, b: f64, panels: usize) -> f64 {
    let gl = gauss_legendre(20);
    let h = (b - a) / panels as f64;
    let mut sum = 0.0;
    for p in 0..panels {
        let (lo, hi) = (a + h * p as f64, a + h * (p + 1) as f64);
        for &(x, w) in &gl {
            sum += w * 0.5 * (hi - lo) * f(0.5 * (hi - lo) * x + 0.5 * (hi + lo));
        }
    }
    sum
}

/// Why a bracketed root search failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RootError {
    /// `f(lo)` and `f(hi)` have the same sign.
    #[error("no sign change between {lo} ({f_lo}) and {hi} ({f_hi})")]
    NotBracketed {
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
        /// Function value there.
        f_lo: f64,
        /// Function value there.
        f_hi: f64,
    },
    /// The solver stopped without converging.
    #[error("root search did not converge after {iterations} iterations (|f| = {residual:e})")]
    NotConverged {
        /// Iterations run.
        iterations: u64,
        /// Last |f|.
        residual: f64,
    },
}

struct Scalar1D<F: Fn(f64) -> f64>(F);

impl<F: Fn(f64) -> f64> CostFunction for Scalar1D<F> {
    type Param = f64;
    type Output = f64;
    fn cost(&self, x: &f64) -> Result<f64, argmin::core::Error> {
        Ok((self.0)(*x))
    }
}

/// A root of `f` in `[lo, hi]`, where `f` changes sign, by Brent's method (argmin's
/// `BrentRoot`) to the absolute tolerance `tol` in `x`.
pub fn find_root(f: impl Fn(f64) -> f64, lo: f64, hi: f64, tol: f64) -> Result<f64, RootError> {
    let (f_lo, f_hi) = (f(lo), f(hi));
    if f_lo == 0.0 {
        return Ok(lo);
    }
    if f_hi == 0.0 {
        return Ok(hi);
    }
    if f_lo.is_nan() || f_hi.is_nan() || f_lo * f_hi > 0.0 {
        return Err(RootError::NotBracketed { lo, hi, f_lo, f_hi });
    }
    let result = Executor::new(Scalar1D(f), BrentRoot::new(lo, hi, tol))
        .configure(|s| s.max_iters(200))
        .run()
        .map_err(|_| RootError::NotBracketed { lo, hi, f_lo, f_hi })?;
    let state = result.state();
    let converged = matches!(
        state.get_termination_status(),
        TerminationStatus::Terminated(TerminationReason::SolverConverged)
    );
    match (converged, state.get_best_param()) {
        (true, Some(&x)) => Ok(x),
        _ => Err(RootError::NotConverged {
            iterations: state.get_iter(),
            residual: state.get_best_cost(),
        }),
    }
}

/// The derivative parts of `M` vector dual numbers as the rows of an `M × N` Jacobian (a
/// number with no derivative part gives a zero row): the read-out of a one-pass forward-mode
/// Jacobian.
pub fn dual_rows<const M: usize, const N: usize>(
    f: &[num_dual::DualSVec64<N>; M],
) -> [[f64; N]; M] {
    std::array::from_fn(|i| match f[i].eps.0.as_ref() {
        Some(e) => std::array::from_fn(|k| e[k]),
        None => [0.0; N],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quadrature_is_exact_for_polynomials_and_accurate_for_smooth_functions() {
        // ∫_0^1 x^39 dx = 1/40 (degree 2n - 1 = 39 with 20 points); ∫_0^π sin = 2.
        assert!((integrate(|x| x.powi(39), 0.0, 1.0, 1) - 1.0 / 40.0).abs() < 1e-14);
        assert!((integrate(f64::sin, 0.0, PI, 4) - 2.0).abs() < 1e-14);
    }

    #[test]
    fn brent_finds_roots_and_reports_bad_brackets() {
        let r = find_root(|x| x * x - 2.0, 0.0, 2.0, 1e-14).unwrap();
        assert!((r - 2f64.sqrt()).abs() < 1e-12);
        assert!(matches!(
            find_root(|x| x * x + 1.0, -1.0, 1.0, 1e-12),
            Err(RootError::NotBracketed { .. })
        ));
    }
}
