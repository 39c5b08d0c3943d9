//! Coefficients of the ONERA model for one force: linear part and r-parabolas.

use super::scalar::{constant, Scalar};
use serde::{Deserialize, Serialize};

/// Linear ONERA coefficients of eqs 3.2-3.3 for one force coefficient (thesis Table 2,
/// Appendix A). All are dimensionless (time is `τ = U t / b`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearCoefficients<T = f64> {
    /// `s1`, apparent-mass coefficient of `dα/dτ` (Table 2: 3.142 lift, -0.786 moment).
    pub s1: T,
    /// `s2`, coefficient of `d²θ/dτ²` (Table 2: 1.571 lift, -0.589 moment).
    pub s2: T,
    /// `s3`, coefficient of `dθ/dτ` (Table 2: 0 lift, -0.786 moment).
    pub s3: T,
    /// `λ1`, pole of the single-lag Theodorsen approximation (0.15).
    pub lambda1: T,
    /// `λ2`, high-frequency value of the single-lag approximation (0.55).
    pub lambda2: T,
}

impl LinearCoefficients<f64> {
    /// The same coefficients in another scalar type.
    pub fn to_scalar<T: Scalar>(&self) -> LinearCoefficients<T> {
        LinearCoefficients {
            s1: constant(self.s1),
            s2: constant(self.s2),
            s3: constant(self.s3),
            lambda1: constant(self.lambda1),
            lambda2: constant(self.lambda2),
        }
    }
}

/// How `r3` is formed from its parabola.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum R3Form {
    /// `r3 = r30 + r32 ΔC0²` (Appendix B eq B.3, Table 5).
    Absolute,
    /// `r3 = (r30 + r32 ΔC0²) r2`, the form of the HARM7d1 listing (docs/ERRATA.md).
    ScaledByR2,
}

/// The r-coefficient parabolas of Appendix B (eqs B.1-B.3) in the mean stall deviation
/// `ΔC0`:
///
/// `r1 = r10 + r12 ΔC0²`, `r2 = (r20 + r22 ΔC0²)²`, and `r3` per [`R3Form`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RParabolas<T = f64> {
    /// Which form `r3` takes.
    pub r3_form: R3Form,
    /// `r10`, damping of the stall lag at zero deviation.
    pub r10: T,
    /// `r12`, growth of `r1` with `ΔC0²`.
    pub r12: T,
    /// `r20`, square root of the stall-lag stiffness at zero deviation.
    pub r20: T,
    /// `r22`, growth of `sqrt(r2)` with `ΔC0²`.
    pub r22: T,
    /// `r30`, phase-lead coefficient at zero deviation.
    pub r30: T,
    /// `r32`, growth of the `r3` parabola with `ΔC0²`.
    pub r32: T,
}

/// The values `r1, r2, r3` of eq 3.4 for one oscillation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RValues<T = f64> {
    /// `r1`, damping of the stall lag.
    pub r1: T,
    /// `r2`, stiffness of the stall lag.
    pub r2: T,
    /// `r3`, phase lead on the rate of the deviation.
    pub r3: T,
}

impl RParabolas<f64> {
    /// The same parabolas in another scalar type.
    pub fn to_scalar<T: Scalar>(&self) -> RParabolas<T> {
        RParabolas {
            r3_form: self.r3_form,
            r10: constant(self.r10),
            r12: constant(self.r12),
            r20: constant(self.r20),
            r22: constant(self.r22),
            r30: constant(self.r30),
            r32: constant(self.r32),
        }
    }
}

impl<T: Scalar> RParabolas<T> {
    /// The parabolas' values (the real parts, without derivatives).
    pub fn values(&self) -> RParabolas<f64> {
        RParabolas {
            r3_form: self.r3_form,
            r10: self.r10.re(),
            r12: self.r12.re(),
            r20: self.r20.re(),
            r22: self.r22.re(),
            r30: self.r30.re(),
            r32: self.r32.re(),
        }
    }

    /// `r1, r2, r3` at the mean stall deviation `ΔC0` (eqs B.1-B.3).
    pub fn evaluate(&self, mean_deviation: T) -> RValues<T> {
        let d2 = mean_deviation * mean_deviation;
        let r1 = self.r10 + self.r12 * d2;
        let sqrt_r2 = self.r20 + self.r22 * d2;
        let r2 = sqrt_r2 * sqrt_r2;
        let p3 = self.r30 + self.r32 * d2;
        let r3 = match self.r3_form {
            R3Form::Absolute => p3,
            R3Form::ScaledByR2 => p3 * r2,
        };
        RValues { r1, r2, r3 }
    }

    /// `dr3/dΔC0`, the slope of `r3` in the mean stall deviation (of either [`R3Form`]).
    pub fn r3_slope(&self, mean_deviation: T) -> T {
        let d = mean_deviation;
        let d2 = d * d;
        let p3_slope = d * self.r32 * 2.0;
        match self.r3_form {
            R3Form::Absolute => p3_slope,
            R3Form::ScaledByR2 => {
                let sqrt_r2 = self.r20 + self.r22 * d2;
                let p3 = self.r30 + self.r32 * d2;
                // r3 = p3 s², s = r20 + r22 ΔC0²: r3' = p3' s² + p3 2 s s'.
                p3_slope * sqrt_r2 * sqrt_r2 + p3 * sqrt_r2 * d * self.r22 * 4.0
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table5_and_aerol4_forms_agree() {
        // AEROL4 (Appendix G) writes r3 = (-0.4 + 1.91 ΔC0²) 0.2465², which Table 5 rounds to
        // r30 = -0.024, r32 = 0.116; both forms must give the same r3 to that rounding.
        let table5 = RParabolas {
            r3_form: R3Form::Absolute,
            r10: 0.7,
            r12: 0.15,
            r20: 0.246,
            r22: 0.005,
            r30: -0.024,
            r32: 0.116,
        };
        for d in [0.0, 0.3, 0.6] {
            let r = table5.evaluate(d);
            let aerol4 = (-0.4 + 1.91 * d * d) * 0.2465f64.powi(2);
            assert!((r.r3 - aerol4).abs() < 1e-3 * (1.0 + d * d));
            assert!((r.r1 - (0.7 + 0.15 * d * d)).abs() < 1e-15);
            assert!((r.r2 - (0.246 + 0.005 * d * d).powi(2)).abs() < 1e-15);
        }
        let scaled = RParabolas {
            r3_form: R3Form::ScaledByR2,
            ..table5
        };
        let r = scaled.evaluate(0.5);
        assert!((r.r3 - (-0.024 + 0.116 * 0.25) * r.r2).abs() < 1e-15);
    }
}
