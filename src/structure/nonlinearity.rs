//! Structural nonlinearities of the torsion mode (thesis Appendix F).
//!
//! The torsion equation 3.104 with a nonlinear restoring moment reads
//! `μ (π/4) rα² I3 (q̃2'' + kα² q̃2 + kα² F_N(q̃2, q̃2')) = ∫ φα C_M1/2 dx̃`, so that the cubic
//! stiffness of eq F.5 is `F_N = C_N q̃2³ / 4` (the wing file's `cubic_torsion_stiffness`,
//! which the solvers also handle in closed form, eqs F.7-F.9). Any other `F_N` enters the
//! harmonic balance through its Fourier coefficients over the cycle (eqs F.10-F.16) and the
//! time integration directly.

use std::fmt::Debug;
use std::sync::Arc;

/// A nonlinear restoring moment of the torsion mode, `F_N(q̃2, dq̃2/dτ)`, relative to the
/// linear stiffness (see the module documentation). Implement it to add your own.
pub trait TorsionNonlinearity: Debug + Send + Sync {
    /// `F_N` at the torsion coordinate `q2` and its rate `q2_rate = dq̃2/dτ`.
    fn value(&self, q2: f64, q2_rate: f64) -> f64;
    /// `(∂F_N/∂q̃2, ∂F_N/∂q̃2')`: the harmonic balance's exact Jacobian needs them.
    fn gradient(&self, q2: f64, q2_rate: f64) -> (f64, f64);
}

/// The cubic stiffening of eq F.5 as a [`TorsionNonlinearity`]: `F_N = C_N q̃2³ / 4`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CubicTorsion {
    /// `C_N` (about 20 for the thesis wing, Appendix F).
    pub c_n: f64,
}

impl TorsionNonlinearity for CubicTorsion {
    fn value(&self, q2: f64, _q2_rate: f64) -> f64 {
        0.25 * self.c_n * q2 * q2 * q2
    }

    fn gradient(&self, q2: f64, _q2_rate: f64) -> (f64, f64) {
        (0.75 * self.c_n * q2 * q2, 0.0)
    }
}

/// A shared, optional [`TorsionNonlinearity`] carried by a wing (not part of the wing file:
/// set it in code). Two handles are equal when they hold the same object.
#[derive(Debug, Clone, Default)]
pub struct NonlinearityHandle(pub Option<Arc<dyn TorsionNonlinearity>>);

impl NonlinearityHandle {
    /// A handle holding `n`.
    pub fn new(n: impl TorsionNonlinearity + 'static) -> Self {
        Self(Some(Arc::new(n)))
    }

    /// The nonlinearity, if any.
    pub fn get(&self) -> Option<&dyn TorsionNonlinearity> {
        self.0.as_deref()
    }
}

impl PartialEq for NonlinearityHandle {
    fn eq(&self, other: &Self) -> bool {
        match (&self.0, &other.0) {
            (None, None) => true,
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            _ => false,
        }
    }
}
