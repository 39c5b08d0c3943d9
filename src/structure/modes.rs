//! Cantilever mode shapes and the modal integrals of Appendix A (Table 3).

use crate::numeric::integrate;
use serde::{Deserialize, Serialize};

/// `ε1`, first root of `cos ε cosh ε = -1` (eq 3.82: 1.87510).
pub const BENDING_EIGENVALUE: f64 = 1.875_104_068_711_961;

/// `σ1 = (sinh ε1 - sin ε1) / (cosh ε1 + cos ε1)` (eq 3.83). The thesis prints 0.72664;
/// 0.734096 is the value that gives Table 3 (docs/ERRATA.md).
pub fn bending_mode_constant() -> f64 {
    let e = BENDING_EIGENVALUE;
    (e.sinh() - e.sin()) / (e.cosh() + e.cos())
}

/// First cantilever bending mode `φh(x̄) = cosh εx̄ - cos εx̄ - σ1 (sinh εx̄ - sin εx̄)`
/// (eq 3.81), `x̄ = x / l` from the root; `∫ φh² = 1` and `φh(1) = 2`.
pub fn bending_mode(x: f64) -> f64 {
    let e = BENDING_EIGENVALUE * x;
    e.cosh() - e.cos() - bending_mode_constant() * (e.sinh() - e.sin())
}

/// First torsion mode `φα(x̄) = sin(π x̄ / 2)` (eq 3.85).
pub fn torsion_mode(x: f64) -> f64 {
    (std::f64::consts::FRAC_PI_2 * x).sin()
}

/// The modal integrals of eqs A.8-A.12 (Table 3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ModalIntegrals {
    /// `I1 = ∫ φh²`.
    pub i1: f64,
    /// `I2 = ∫ φh φα`.
    pub i2: f64,
    /// `I3 = ∫ φα²`.
    pub i3: f64,
    /// `I4 = ∫ φh`.
    pub i4: f64,
    /// `I5 = ∫ φα`.
    pub i5: f64,
}

impl ModalIntegrals {
    /// The integrals of the cantilever modes by composite Gauss-Legendre quadrature over
    /// `[0, 1]` (exact to rounding for these smooth integrands).
    pub fn cantilever() -> Self {
        // Constants of the mode shapes: computed once (every flutter model asks for them).
        static INTEGRALS: std::sync::OnceLock<ModalIntegrals> = std::sync::OnceLock::new();
        *INTEGRALS.get_or_init(|| {
            let q = |f: &dyn Fn(f64) -> f64| integrate(f, 0.0, 1.0, 8);
            Self {
                i1: q(&|x| bending_mode(x).powi(2)),
                i2: q(&|x| bending_mode(x) * torsion_mode(x)),
                i3: q(&|x| torsion_mode(x).powi(2)),
                i4: q(&bending_mode),
                i5: q(&torsion_mode),
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table3_is_reproduced() {
        // Thesis Table 3 (four decimals) with σ1 = 0.734096 (docs/ERRATA.md, eq 3.83).
        assert!((bending_mode_constant() - 0.734096).abs() < 5e-7);
        let i = ModalIntegrals::cantilever();
        for (got, table3) in [
            (i.i1, 1.0000),
            (i.i2, 0.6779),
            (i.i3, 0.5000),
            (i.i4, 0.7830),
            (i.i5, 0.6366),
        ] {
            assert!((got - table3).abs() < 5e-5, "{got} vs Table 3 {table3}");
        }
        // Closed forms: I3 = 1/2, I5 = 2/π; the cantilever mode has tip value 2 and
        // satisfies cos ε cosh ε = -1.
        assert!((i.i3 - 0.5).abs() < 1e-13 && (i.i5 - 2.0 / std::f64::consts::PI).abs() < 1e-13);
        let e = BENDING_EIGENVALUE;
        assert!((e.cos() * e.cosh() + 1.0).abs() < 1e-12);
        assert!((bending_mode(1.0) - 2.0).abs() < 1e-9);
    }
}
