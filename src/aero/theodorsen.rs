//! The Theodorsen function in its single-lag approximation (thesis eqs 3.25-3.26).
//!
//! The ONERA lift lag of eq 3.3, `dC/dτ + λ1 C = λ1 a0 w + λ2 a0 dw/dτ`, is a single-pole
//! approximation of the Theodorsen function, `C(p) = (λ2 p + λ1) / (p + λ1)`. For harmonic
//! motion `p = i k` and `C(ik) = F(k) + i G(k)`.

use super::scalar::Scalar;
use num_complex::Complex64;
use serde::{Deserialize, Serialize};

/// Which Theodorsen function a linear analysis uses.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TheodorsenModel {
    /// `C(p) = (λ2 p + λ1) / (p + λ1)`, the thesis's choice (λ1 = 0.15, λ2 = 0.55).
    SingleLag {
        /// Pole `λ1`.
        lambda1: f64,
        /// High-frequency value `λ2`.
        lambda2: f64,
    },
    /// `C(k) = H1(k) / (H1(k) + i H0(k))` with Hankel functions of the second kind.
    Exact,
}

impl TheodorsenModel {
    /// The thesis's single-lag approximation, λ1 = 0.15, λ2 = 0.55 (eq 2.19).
    pub const THESIS_SINGLE_LAG: TheodorsenModel = TheodorsenModel::SingleLag {
        lambda1: 0.15,
        lambda2: 0.55,
    };

    /// `C(ik)` at reduced frequency `k > 0`.
    pub fn at(&self, k: f64) -> Complex64 {
        match *self {
            TheodorsenModel::SingleLag { lambda1, lambda2 } => {
                let (f, g) = single_lag(k, lambda1, lambda2);
                Complex64::new(f, g)
            }
            TheodorsenModel::Exact => exact(k),
        }
    }

    /// Short name: `single-lag` or `exact`.
    pub fn name(&self) -> &'static str {
        match self {
            TheodorsenModel::SingleLag { .. } => "single-lag",
            TheodorsenModel::Exact => "exact",
        }
    }
}

/// The exact Theodorsen function `C(k) = H1⁽²⁾(k) / (H1⁽²⁾(k) + i H0⁽²⁾(k))`, with
/// `Hn⁽²⁾ = Jn - i Yn` (Bessel functions from `puruspe`), for `k > 0`.
pub fn exact(k: f64) -> Complex64 {
    let h0 = Complex64::new(puruspe::Jn(0, k), -puruspe::Yn(0, k));
    let h1 = Complex64::new(puruspe::Jn(1, k), -puruspe::Yn(1, k));
    h1 / (h1 + Complex64::i() * h0)
}

/// Real and imaginary parts `(F(k), G(k))` of the single-lag Theodorsen approximation
/// `C(ik) = (λ2 i k + λ1) / (i k + λ1)` at reduced frequency `k` (eqs 3.25-3.26):
///
/// `F = (k² λ2 + λ1²) / (λ1² + k²)`, `G = k λ1 (λ2 - 1) / (λ1² + k²)`.
///
/// With the thesis's λ1 = 0.15, λ2 = 0.55 this is the approximation used for Table 1.
#[inline]
pub fn single_lag<T: Scalar>(k: T, lambda1: T, lambda2: T) -> (T, T) {
    let den = lambda1 * lambda1 + k * k;
    let f = (k * k * lambda2 + lambda1 * lambda1) / den;
    let g = k * lambda1 * (lambda2 - 1.0) / den;
    (f, g)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Complex division `(a + ib) / (c + id)`, written out so that the check does not share
    /// any algebra with eqs 3.25-3.26.
    fn cdiv(a: f64, b: f64, c: f64, d: f64) -> (f64, f64) {
        let den = c * c + d * d;
        ((a * c + b * d) / den, (b * c - a * d) / den)
    }

    #[test]
    fn matches_the_complex_single_lag_pole() {
        // Oracle: C(p) = (λ2 p + λ1) / (p + λ1) evaluated at p = ik in complex arithmetic.
        for &(l1, l2) in &[(0.15, 0.55), (0.3, 0.5), (0.05, 0.9)] {
            for i in 0..200 {
                let k = 0.001 + 0.01 * i as f64;
                let (f, g): (f64, f64) = single_lag(k, l1, l2);
                let (re, im) = cdiv(l1, l2 * k, l1, k);
                assert!((f - re).abs() < 1e-14, "F({k}) = {f}, C(ik) real part {re}");
                assert!(
                    (g - im).abs() < 1e-14,
                    "G({k}) = {g}, C(ik) imaginary part {im}"
                );
            }
        }
    }

    #[test]
    fn exact_function_matches_the_tabulated_values() {
        // Theodorsen function as tabulated by Bisplinghoff, Ashley & Halfman,
        // Aeroelasticity (1955), Table 5-1 (four decimals): k, F, G.
        let table = [
            (0.1, 0.8319, -0.1723),
            (0.2, 0.7276, -0.1886),
            (0.3, 0.6650, -0.1793),
            (0.5, 0.5979, -0.1507),
            (1.0, 0.5394, -0.1003),
        ];
        for (k, f, g) in table {
            let c = exact(k);
            assert!(
                (c.re - f).abs() < 1e-4 && (c.im - g).abs() < 1e-4,
                "C({k}) = {c}"
            );
        }
        // C → 1 as k → 0 and → 1/2 as k → ∞.
        assert!((exact(1e-4).re - 1.0).abs() < 2e-3);
        assert!((exact(200.0).re - 0.5).abs() < 1e-3);
    }

    #[test]
    fn limits_are_quasi_steady_and_apparent_mass() {
        // C(0) = 1 (quasi-steady); C(i∞) = λ2 (eq 3.25 as k → ∞); G → 0 at both ends.
        let (f0, g0): (f64, f64) = single_lag(0.0, 0.15, 0.55);
        assert!((f0 - 1.0).abs() < 1e-15 && g0.abs() < 1e-15);
        let (fi, gi): (f64, f64) = single_lag(1e6, 0.15, 0.55);
        assert!((fi - 0.55).abs() < 1e-9 && gi.abs() < 1e-6);
    }
}
