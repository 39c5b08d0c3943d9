//! The number type the model is written in.
//!
//! Every formula of the ONERA harmonic balance is generic over [`Scalar`], so the same code
//! evaluates with `f64` and with forward-mode dual numbers from `num-dual` (exact Jacobians for
//! the fit and the flutter solver, docs/DESIGN.md "Numerics").

use num_dual::DualNum;

/// A real number type the model can be evaluated in: `f64` or a `num-dual` dual number over
/// `f64`. Branch decisions (is the oscillation past the stall angle?) are taken on the real part.
pub trait Scalar: DualNum<Primitive = f64> + Copy {}

impl<T: DualNum<Primitive = f64> + Copy> Scalar for T {}

/// Lifts a constant into the scalar type (zero derivative part).
#[inline]
pub fn constant<T: Scalar>(x: f64) -> T {
    T::from(x)
}
