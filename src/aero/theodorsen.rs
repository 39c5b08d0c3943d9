//! The Theodorsen function in its single-lag approximation (thesis eqs 3.25-3.26).
//!
//! The ONERA lift lag of eq 3.3, `dC/dτ + λ1 C = λ1 a0 w + λ2 a0 dw/dτ`, is a single-pole
//! approximation of the Theodorsen function, `C(p) = (λ2 p + λ1) / (p + λ1)`. For harmonic
//! motion `p = i k` and `C(ik) = F(k) + i G(k)`.

use super::scalar::Scalar;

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
    fn limits_are_quasi_steady_and_apparent_mass() {
        // C(0) = 1 (quasi-steady); C(i∞) = λ2 (eq 3.25 as k → ∞); G → 0 at both ends.
        let (f0, g0): (f64, f64) = single_lag(0.0, 0.15, 0.55);
        assert!((f0 - 1.0).abs() < 1e-15 && g0.abs() < 1e-15);
        let (fi, gi): (f64, f64) = single_lag(1e6, 0.15, 0.55);
        assert!((fi - 0.55).abs() < 1e-9 && gi.abs() < 1e-6);
    }
}
