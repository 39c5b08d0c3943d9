//! The harmonic set of a periodic signal: mean, first and second sine/cosine.

use serde::{Deserialize, Serialize};
use std::ops::{Add, Sub};

/// A periodic signal truncated to two harmonics (docs/DESIGN.md "Conventions", thesis eq 3.7):
///
/// `x(τ) = c0 + s1 sin kτ + c1 cos kτ + s2 sin 2kτ + c2 cos 2kτ`,
///
/// with the phase `kτ` referenced to the pitch motion `α = α0 + αv sin kτ`.
/// The coefficients have the units of the signal (C_L, C_M: dimensionless; α: radians).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HarmonicSet<T = f64> {
    /// Mean value.
    pub c0: T,
    /// Coefficient of `sin kτ`.
    pub s1: T,
    /// Coefficient of `cos kτ`.
    pub c1: T,
    /// Coefficient of `sin 2kτ`.
    pub s2: T,
    /// Coefficient of `cos 2kτ`.
    pub c2: T,
}

impl<T: Copy> HarmonicSet<T> {
    /// The coefficients in the order (c0, s1, c1, s2, c2) used by every table and CSV file.
    pub fn to_array(&self) -> [T; 5] {
        [self.c0, self.s1, self.c1, self.s2, self.c2]
    }

    /// Builds a set from coefficients in the order (c0, s1, c1, s2, c2).
    pub fn from_array(a: [T; 5]) -> Self {
        Self {
            c0: a[0],
            s1: a[1],
            c1: a[2],
            s2: a[3],
            c2: a[4],
        }
    }
}

impl HarmonicSet<f64> {
    /// Names of the coefficients, in the order of [`HarmonicSet::to_array`].
    pub const NAMES: [&'static str; 5] = ["c0", "s1", "c1", "s2", "c2"];

    /// Value of the signal at phase `phase_rad = kτ`.
    pub fn evaluate(&self, phase_rad: f64) -> f64 {
        let (s, c) = phase_rad.sin_cos();
        let (s2, c2) = (2.0 * phase_rad).sin_cos();
        self.c0 + self.s1 * s + self.c1 * c + self.s2 * s2 + self.c2 * c2
    }

    /// Fourier coefficients of `n` samples taken at the uniform phases `2π j / n`,
    /// `j = 0..n`, over exactly one period (the discrete analogue of FOURI in Appendix G):
    /// `c0 = Σ x / n`, `s_m = 2 Σ x sin(m φ_j) / n`, `c_m = 2 Σ x cos(m φ_j) / n`.
    ///
    /// Exact for a signal with no harmonic above the second when `n >= 5` (and `n != 4`
    /// for `c2`, which aliases with the mean); returns `None` for fewer than 5 samples.
    pub fn from_uniform_period(samples: &[f64]) -> Option<Self> {
        let n = samples.len();
        if n < 5 {
            return None;
        }
        let mut acc = [0.0; 5];
        for (j, &x) in samples.iter().enumerate() {
            let phi = std::f64::consts::TAU * j as f64 / n as f64;
            acc[0] += x;
            acc[1] += x * phi.sin();
            acc[2] += x * phi.cos();
            acc[3] += x * (2.0 * phi).sin();
            acc[4] += x * (2.0 * phi).cos();
        }
        let nf = n as f64;
        Some(Self {
            c0: acc[0] / nf,
            s1: 2.0 * acc[1] / nf,
            c1: 2.0 * acc[2] / nf,
            s2: 2.0 * acc[3] / nf,
            c2: 2.0 * acc[4] / nf,
        })
    }

    /// Largest absolute difference between corresponding coefficients.
    pub fn max_abs_diff(&self, other: &Self) -> f64 {
        self.to_array()
            .iter()
            .zip(other.to_array())
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    }
}

impl<T: Add<Output = T>> Add for HarmonicSet<T> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self {
            c0: self.c0 + o.c0,
            s1: self.s1 + o.s1,
            c1: self.c1 + o.c1,
            s2: self.s2 + o.s2,
            c2: self.c2 + o.c2,
        }
    }
}

impl<T: Sub<Output = T>> Sub for HarmonicSet<T> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Self {
            c0: self.c0 - o.c0,
            s1: self.s1 - o.s1,
            c1: self.c1 - o.c1,
            s2: self.s2 - o.s2,
            c2: self.c2 - o.c2,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_samples_return_the_set() {
        // Oracle: discrete orthogonality of sin/cos on n >= 5 uniform points.
        let h = HarmonicSet {
            c0: 0.6,
            s1: -0.3,
            c1: 0.25,
            s2: 0.07,
            c2: -0.11,
        };
        for n in [5usize, 6, 7, 16, 100] {
            let samples: Vec<f64> = (0..n)
                .map(|j| h.evaluate(std::f64::consts::TAU * j as f64 / n as f64))
                .collect();
            let back = HarmonicSet::from_uniform_period(&samples).unwrap();
            assert!(back.max_abs_diff(&h) < 1e-13, "n = {n}: {back:?}");
        }
        assert!(HarmonicSet::from_uniform_period(&[1.0; 4]).is_none());
    }
}
