//! Fourier series of one cycle: least-squares fit for arbitrary phases, FFT for uniform ones.
//!
//! Basis and normalisation (docs/DESIGN.md): `x(φ) = a0 + Σ_{m=1..H} (s_m sin mφ + c_m cos mφ)`.
//! The least-squares fit weights each sample by its share of the cycle (trapezoid weights in
//! phase), so unevenly spaced points approximate the Fourier integrals rather than
//! over-weighting dense stretches; any weights reproduce a signal that lies in the basis exactly.

use super::HarmonicSet;
use faer::prelude::*;
use faer::Mat;
use rustfft::num_complex::Complex;
use rustfft::FftPlanner;
use std::f64::consts::TAU;
use std::sync::Arc;

/// A truncated Fourier series `a0 + Σ (s_m sin mφ + c_m cos mφ)`, `m = 1..=H`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FourierSeries {
    /// Mean value `a0`.
    pub mean: f64,
    /// `s_m`, coefficient of `sin mφ`, index `m - 1`.
    pub sin: Vec<f64>,
    /// `c_m`, coefficient of `cos mφ`, index `m - 1`.
    pub cos: Vec<f64>,
}

impl FourierSeries {
    /// A zero series with `harmonics` harmonics.
    pub fn zeros(harmonics: usize) -> Self {
        Self {
            mean: 0.0,
            sin: vec![0.0; harmonics],
            cos: vec![0.0; harmonics],
        }
    }

    /// Number of harmonics `H`.
    pub fn harmonics(&self) -> usize {
        self.sin.len()
    }

    /// Coefficients in the order `a0, s1, c1, s2, c2, ...`.
    pub fn to_vec(&self) -> Vec<f64> {
        let mut v = vec![self.mean];
        for (s, c) in self.sin.iter().zip(&self.cos) {
            v.push(*s);
            v.push(*c);
        }
        v
    }

    /// Builds a series from coefficients in the order `a0, s1, c1, s2, c2, ...`.
    pub fn from_slice(v: &[f64]) -> Self {
        let h = (v.len().saturating_sub(1)) / 2;
        Self {
            mean: v[0],
            sin: (0..h).map(|m| v[1 + 2 * m]).collect(),
            cos: (0..h).map(|m| v[2 + 2 * m]).collect(),
        }
    }

    /// Value at phase `phi` (radians).
    pub fn evaluate(&self, phi: f64) -> f64 {
        let mut x = self.mean;
        for m in 0..self.harmonics() {
            let (s, c) = ((m + 1) as f64 * phi).sin_cos();
            x += self.sin[m] * s + self.cos[m] * c;
        }
        x
    }

    /// The first two harmonics as a [`HarmonicSet`] (missing ones are zero).
    pub fn to_harmonic_set(&self) -> HarmonicSet {
        let get = |v: &Vec<f64>, m: usize| v.get(m).copied().unwrap_or(0.0);
        HarmonicSet {
            c0: self.mean,
            s1: get(&self.sin, 0),
            c1: get(&self.cos, 0),
            s2: get(&self.sin, 1),
            c2: get(&self.cos, 1),
        }
    }

    /// The same signal written in the phase `ψ = φ - ξ` (so that `φ = ψ + ξ`):
    /// harmonic `m` turns by `m ξ`.
    pub fn shifted(&self, xi: f64) -> Self {
        let mut out = self.clone();
        for m in 0..self.harmonics() {
            let (s, c) = ((m + 1) as f64 * xi).sin_cos();
            // s sin(m(ψ+ξ)) + c cos(m(ψ+ξ)) = (s cos mξ - c sin mξ) sin mψ + (s sin mξ + c cos mξ) cos mψ
            out.sin[m] = self.sin[m] * c - self.cos[m] * s;
            out.cos[m] = self.sin[m] * s + self.cos[m] * c;
        }
        out
    }
}

/// A fitted cycle: the series, the weighted rms residual and the covariance diagonal of the
/// coefficients (standard errors squared, from the residual).
#[derive(Debug, Clone, PartialEq)]
pub struct CycleFit {
    /// The fitted series.
    pub series: FourierSeries,
    /// Weighted rms of data minus series.
    pub rms_residual: f64,
    /// Standard error of each coefficient (order `a0, s1, c1, ...`) from the residual.
    pub standard_error: Vec<f64>,
    /// Number of samples.
    pub samples: usize,
}

/// Trapezoid weights in phase for samples sorted by phase within one cycle: each sample
/// carries half the gap to each neighbour, the gap across the cycle end wrapping around.
/// Normalised to a mean of 1.
pub fn phase_weights(phases: &[f64]) -> Vec<f64> {
    let n = phases.len();
    if n < 2 {
        return vec![1.0; n];
    }
    let mut w: Vec<f64> = (0..n)
        .map(|i| {
            let prev = if i == 0 {
                phases[n - 1] - TAU
            } else {
                phases[i - 1]
            };
            let next = if i + 1 == n {
                phases[0] + TAU
            } else {
                phases[i + 1]
            };
            // A wrap-around gap larger than the cycle (partial coverage) is not data.
            0.5 * (next - prev).clamp(0.0, TAU)
        })
        .collect();
    let mean = w.iter().sum::<f64>() / n as f64;
    if mean > 0.0 {
        w.iter_mut().for_each(|x| *x /= mean);
    } else {
        w.iter_mut().for_each(|x| *x = 1.0);
    }
    w
}

/// The Fourier basis `1, sin φ, cos φ, ..., sin Hφ, cos Hφ` at one phase, by the angle-addition
/// recurrence (one `sin_cos` per phase).
pub(crate) fn basis_row(phi: f64, harmonics: usize, out: &mut [f64]) {
    let (s1, c1) = phi.sin_cos();
    out[0] = 1.0;
    let (mut s, mut c) = (s1, c1);
    for m in 0..harmonics {
        out[1 + 2 * m] = s;
        out[2 + 2 * m] = c;
        (s, c) = (s * c1 + c * s1, c * c1 - s * s1);
    }
}

/// The weighted least-squares problem of one cycle, factored once and solved for any number
/// of signals sampled at the same phases.
pub struct CycleDesign {
    /// Design matrix scaled by the square roots of the weights (n × (2H+1)).
    a: Mat<f64>,
    solver: CycleSolver,
    /// Diagonal of `(Aᵀ W A)⁻¹`.
    inverse_diagonal: Vec<f64>,
    sqrt_w: Vec<f64>,
    weights: Vec<f64>,
    harmonics: usize,
}

/// How a cycle's least squares are solved.
enum CycleSolver {
    /// By the normal equations, `x = (AᵀA)⁻¹ Aᵀb`, where `AᵀA` is well conditioned: its
    /// Cholesky pivots within a factor [`NORMAL_EQUATIONS_PIVOT_RATIO`] of each other, so
    /// that it loses at most two digits against a QR (a whole cycle's Fourier basis is nearly
    /// orthogonal: the ratio is about 0.7).
    Normal(Mat<f64>),
    /// By the QR factors of `A`, where the phases leave the basis far from orthogonal.
    Qr(faer::linalg::solvers::Qr<f64>),
}

/// Smallest ratio of the Cholesky pivots of `AᵀA` at which the normal equations solve it.
const NORMAL_EQUATIONS_PIVOT_RATIO: f64 = 0.1;

impl CycleDesign {
    /// Builds and factors the problem; `None` when there are no more samples than
    /// coefficients or the phases do not determine them (rank deficient).
    pub fn new(phases: &[f64], weights: &[f64], harmonics: usize) -> Option<Self> {
        let n = phases.len();
        let m = 1 + 2 * harmonics;
        if n <= m || weights.len() != n {
            return None;
        }
        let sqrt_w: Vec<f64> = weights.iter().map(|w| w.sqrt()).collect();
        let mut a = Mat::<f64>::zeros(n, m);
        let mut row = vec![0.0; m];
        for i in 0..n {
            basis_row(phases[i], harmonics, &mut row);
            for j in 0..m {
                a[(i, j)] = sqrt_w[i] * row[j];
            }
        }
        let normal = a.transpose() * &a;
        let llt = normal.llt(faer::Side::Lower).ok()?;
        // Rank check: a well-posed fit has a normal matrix whose Cholesky factor has no tiny
        // pivot relative to the largest.
        let l = llt.L();
        let (mut dmin, mut dmax) = (f64::INFINITY, 0.0f64);
        for j in 0..m {
            let d = l[(j, j)].abs();
            dmin = dmin.min(d);
            dmax = dmax.max(d);
        }
        // Written so that a NaN pivot also counts as rank deficient.
        if dmin.is_nan() || dmin <= 1e-7 * dmax {
            return None;
        }
        let inv = llt.solve(Mat::<f64>::identity(m, m));
        let inverse_diagonal = (0..m).map(|j| inv[(j, j)]).collect();
        let solver = if dmin >= NORMAL_EQUATIONS_PIVOT_RATIO * dmax {
            CycleSolver::Normal(inv)
        } else {
            CycleSolver::Qr(a.qr())
        };
        Some(Self {
            a,
            solver,
            inverse_diagonal,
            sqrt_w,
            weights: weights.to_vec(),
            harmonics,
        })
    }

    /// Fits one signal sampled at the design's phases.
    pub fn fit(&self, values: &[f64]) -> CycleFit {
        let n = self.sqrt_w.len();
        let m = 1 + 2 * self.harmonics;
        let b = Mat::<f64>::from_fn(n, 1, |i, _| self.sqrt_w[i] * values[i]);
        let x = match &self.solver {
            CycleSolver::Normal(inverse) => inverse * (self.a.transpose() * &b),
            CycleSolver::Qr(qr) => qr.solve_lstsq(&b),
        };
        let coeffs: Vec<f64> = (0..m).map(|j| x[(j, 0)]).collect();
        let fitted = &self.a * &x;
        let mut ssr = 0.0;
        for i in 0..n {
            let r = b[(i, 0)] - fitted[(i, 0)];
            ssr += r * r;
        }
        let wsum: f64 = self.weights.iter().sum();
        let sigma2 = ssr / (n - m) as f64;
        CycleFit {
            series: FourierSeries::from_slice(&coeffs),
            rms_residual: (ssr / wsum).sqrt(),
            standard_error: self
                .inverse_diagonal
                .iter()
                .map(|d| (sigma2 * d).max(0.0).sqrt())
                .collect(),
            samples: n,
        }
    }
}

/// Weighted least-squares Fourier fit of `values` at `phases` (radians, any order) with
/// `harmonics` harmonics. Needs more samples than coefficients; returns `None` when the
/// design is rank deficient (too few distinct phases).
pub fn fit_cycle(
    phases: &[f64],
    values: &[f64],
    weights: &[f64],
    harmonics: usize,
) -> Option<CycleFit> {
    if values.len() != phases.len() {
        return None;
    }
    CycleDesign::new(phases, weights, harmonics).map(|d| d.fit(values))
}

/// FFT of samples at the uniform phases `phase0 + 2π j / n` over exactly one cycle.
pub struct UniformCycleFft {
    fft: Arc<dyn rustfft::Fft<f64>>,
    buffer: Vec<Complex<f64>>,
}

impl UniformCycleFft {
    /// Plans an FFT of length `n`.
    pub fn new(n: usize) -> Self {
        let fft = FftPlanner::new().plan_fft_forward(n);
        Self {
            fft,
            buffer: vec![Complex::new(0.0, 0.0); n],
        }
    }

    /// Fourier series of `values` taken at phases `phase0 + 2π j / n`, with `harmonics`
    /// harmonics (`2 harmonics < n`). With `X_m = Σ x_j e^{-2πi mj/n}`, the complex amplitude
    /// `c_m - i s_m = 2 X_m e^{-i m phase0} / n` and `a0 = X_0 / n`.
    pub fn series(&mut self, values: &[f64], phase0: f64, harmonics: usize) -> FourierSeries {
        let n = values.len();
        debug_assert_eq!(n, self.buffer.len());
        for (b, v) in self.buffer.iter_mut().zip(values) {
            *b = Complex::new(*v, 0.0);
        }
        self.fft.process(&mut self.buffer);
        let nf = n as f64;
        let mut out = FourierSeries::zeros(harmonics);
        out.mean = self.buffer[0].re / nf;
        for m in 1..=harmonics {
            let rot = Complex::from_polar(1.0, -(m as f64) * phase0);
            let a = self.buffer[m] * rot * (2.0 / nf);
            out.cos[m - 1] = a.re;
            out.sin[m - 1] = -a.im;
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn series() -> FourierSeries {
        FourierSeries::from_slice(&[0.8, 0.7, 0.4, 0.15, -0.1, 0.03, 0.02])
    }

    #[test]
    fn least_squares_recovers_a_series_from_uneven_phases() {
        let s = series();
        // Uneven, unsorted phases over one cycle.
        let phases: Vec<f64> = (0..40)
            .map(|i| (i as f64 * 0.61803398875 * TAU) % TAU)
            .collect();
        let values: Vec<f64> = phases.iter().map(|&p| s.evaluate(p)).collect();
        let fit = fit_cycle(&phases, &values, &vec![1.0; 40], 3).unwrap();
        for (a, b) in fit.series.to_vec().iter().zip(s.to_vec()) {
            assert!((a - b).abs() < 1e-12);
        }
        assert!(fit.rms_residual < 1e-12);
        // Too few points for the coefficients asked.
        assert!(fit_cycle(&phases[..7], &values[..7], &[1.0; 7], 3).is_none());
        // All points at one phase: rank deficient.
        assert!(fit_cycle(&[0.5; 20], &[1.0; 20], &[1.0; 20], 2).is_none());
    }

    #[test]
    fn both_solvers_recover_a_series_and_each_is_taken_where_it_belongs() {
        // Oracle: the series itself, sampled without noise; weights of the harmonics' own
        // order of magnitude so that the well-posed case is not trivially diagonal.
        let s = series();
        let fit = |phases: &[f64]| {
            let values: Vec<f64> = phases.iter().map(|&p| s.evaluate(p)).collect();
            let design = CycleDesign::new(phases, &phase_weights(phases), 3).unwrap();
            let normal = matches!(design.solver, CycleSolver::Normal(_));
            (design.fit(&values), normal)
        };
        // A whole cycle: the normal equations.
        let whole: Vec<f64> = (0..200).map(|i| TAU * (i as f64 + 0.3) / 200.0).collect();
        let (f, normal) = fit(&whole);
        assert!(normal);
        for (a, b) in f.series.to_vec().iter().zip(s.to_vec()) {
            assert!((a - b).abs() < 1e-13, "{a} {b}");
        }
        // A third of a cycle: the basis is far from orthogonal (the pivot ratio is well below
        // 0.1), and the QR keeps the series to 1e-8.
        let third: Vec<f64> = (0..200).map(|i| TAU / 3.0 * i as f64 / 199.0).collect();
        let (f, normal) = fit(&third);
        assert!(!normal);
        for (a, b) in f.series.to_vec().iter().zip(s.to_vec()) {
            assert!((a - b).abs() < 1e-8, "{a} {b}");
        }
    }

    #[test]
    fn fft_matches_the_analytic_series() {
        // Oracle: the series evaluated at uniform phases starting at an arbitrary phase0.
        let s = series();
        for n in [8usize, 16, 45] {
            let phase0 = -1.3;
            let values: Vec<f64> = (0..n)
                .map(|j| s.evaluate(phase0 + TAU * j as f64 / n as f64))
                .collect();
            let got = UniformCycleFft::new(n).series(&values, phase0, 3);
            for (a, b) in got.to_vec().iter().zip(s.to_vec()) {
                assert!((a - b).abs() < 1e-12, "n = {n}");
            }
        }
    }

    #[test]
    fn shifting_the_phase_reference() {
        let s = series();
        let xi = 0.37;
        let t = s.shifted(xi);
        for psi in [0.0, 1.0, 2.5, 4.0] {
            assert!((t.evaluate(psi) - s.evaluate(psi + xi)).abs() < 1e-13);
        }
    }

    #[test]
    fn weights_share_the_cycle() {
        let w = phase_weights(&[0.0, 0.1, 0.2, 3.0]);
        assert!((w.iter().sum::<f64>() - 4.0).abs() < 1e-12);
        assert!(w[3] > w[1]);
    }
}
