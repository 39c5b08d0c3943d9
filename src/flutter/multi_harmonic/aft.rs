//! The alternating frequency-time scheme: real Fourier coefficients of periodic signals to
//! their samples on a uniform grid of the phase and back (rustfft), and the harmonic blocks of
//! a sampled linear operator (the Jacobian of the right-hand side along the cycle).
//!
//! A signal of `H` harmonics is the `2H + 1` real coefficients
//! `[a0, a1, b1, a2, b2, ...]` of `x(θ) = a0 + Σ_h (a_h cos hθ + b_h sin hθ)`, its samples
//! those at `θ_j = 2π j / N` (`N` samples, `N > 4H`). The blocks are the exact derivative of
//! the discrete scheme, not of its continuous limit: for a sampled coefficient `J(θ_j)`, the
//! map from the coefficients of `x` to those of `J x` is the circular convolution by the
//! discrete spectrum of `J`, exact on the grid whatever the harmonics of `J` above `2H`.

use num_complex::Complex64;
use rustfft::{Fft, FftPlanner};
use std::sync::Arc;

/// The transforms of one harmonic order on one grid, with their work buffers.
pub struct FourierGrid {
    harmonics: usize,
    samples: usize,
    forward: Arc<dyn Fft<f64>>,
    inverse: Arc<dyn Fft<f64>>,
    buffer: Vec<Complex64>,
    scratch: Vec<Complex64>,
    /// The spectra's bins `0..=2H`, signal after signal.
    half: Vec<Complex64>,
}

impl std::fmt::Debug for FourierGrid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FourierGrid")
            .field("harmonics", &self.harmonics)
            .field("samples", &self.samples)
            .finish()
    }
}

impl FourierGrid {
    /// `harmonics` harmonics on `samples` points (more than `4 × harmonics`, so that the
    /// product of two signals of `H` harmonics is not aliased onto them).
    pub fn new(harmonics: usize, samples: usize) -> Self {
        assert!(samples > 4 * harmonics, "too few samples for the harmonics");
        let mut planner = FftPlanner::new();
        let forward = planner.plan_fft_forward(samples);
        let inverse = planner.plan_fft_inverse(samples);
        let scratch_len = forward
            .get_inplace_scratch_len()
            .max(inverse.get_inplace_scratch_len());
        Self {
            harmonics,
            samples,
            forward,
            inverse,
            buffer: Vec::new(),
            scratch: vec![Complex64::new(0.0, 0.0); scratch_len],
            half: Vec::new(),
        }
    }

    /// Harmonics `H`.
    pub fn harmonics(&self) -> usize {
        self.harmonics
    }

    /// Real coefficients per signal, `2H + 1`.
    pub fn width(&self) -> usize {
        2 * self.harmonics + 1
    }

    /// Samples per period `N`.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// The samples of the signals whose coefficients are `coefficients` (signal after signal,
    /// [`FourierGrid::width`] each) into `samples` (signal after signal, `N` each). Two real
    /// signals share one complex transform: the first the real part, the second the
    /// imaginary.
    pub fn to_samples(&mut self, coefficients: &[f64], samples: &mut [f64]) {
        let (w, n) = (self.width(), self.samples);
        let signals = coefficients.len() / w;
        self.buffer.clear();
        self.buffer
            .resize(signals.div_ceil(2) * n, Complex64::new(0.0, 0.0));
        for (s, c) in coefficients.chunks_exact(w).enumerate() {
            let spectrum = &mut self.buffer[(s / 2) * n..(s / 2 + 1) * n];
            // The second of a pair enters times i.
            let turn = |x: Complex64| {
                if s % 2 == 0 {
                    x
                } else {
                    Complex64::new(-x.im, x.re)
                }
            };
            spectrum[0] += turn(Complex64::new(c[0], 0.0));
            for h in 1..=self.harmonics {
                let x = Complex64::new(0.5 * c[2 * h - 1], -0.5 * c[2 * h]);
                spectrum[h] += turn(x);
                spectrum[n - h] += turn(x.conj());
            }
        }
        self.inverse
            .process_with_scratch(&mut self.buffer, &mut self.scratch);
        for (s, out) in samples.chunks_exact_mut(n).take(signals).enumerate() {
            let z = &self.buffer[(s / 2) * n..(s / 2 + 1) * n];
            for (o, v) in out.iter_mut().zip(z) {
                *o = if s % 2 == 0 { v.re } else { v.im };
            }
        }
    }

    /// The coefficients of the first `H` harmonics of the sampled signals `samples` (signal
    /// after signal, `N` each) into `coefficients`.
    pub fn to_coefficients(&mut self, samples: &[f64], coefficients: &mut [f64]) {
        let w = self.width();
        let bins = 2 * self.harmonics + 1;
        self.spectra(samples);
        for (s, c) in coefficients.chunks_exact_mut(w).enumerate() {
            let spectrum = &self.half[s * bins..(s + 1) * bins];
            c[0] = spectrum[0].re;
            for h in 1..=self.harmonics {
                c[2 * h - 1] = 2.0 * spectrum[h].re;
                c[2 * h] = -2.0 * spectrum[h].im;
            }
        }
    }

    /// The discrete spectra `Ĵ_m = (1/N) Σ_j J(θ_j) e^{-i m θ_j}`, `m = 0..=2H`, of the
    /// sampled real signals, into `half` (signal after signal, `2H + 1` each; the negative
    /// bins are their conjugates). Two signals share one complex transform `x + i y`, split
    /// by `X_m = (Z_m + conj Z_{N-m}) / 2` and `Y_m = (Z_m - conj Z_{N-m}) / 2i`.
    fn spectra(&mut self, samples: &[f64]) {
        let n = self.samples;
        let scale = 1.0 / n as f64;
        let signals = samples.len() / n;
        let bins = 2 * self.harmonics + 1;
        self.buffer.clear();
        self.buffer
            .resize(signals.div_ceil(2) * n, Complex64::new(0.0, 0.0));
        for (s, x) in samples.chunks_exact(n).enumerate() {
            let z = &mut self.buffer[(s / 2) * n..(s / 2 + 1) * n];
            for (v, x) in z.iter_mut().zip(x) {
                if s % 2 == 0 {
                    v.re = x * scale;
                } else {
                    v.im = x * scale;
                }
            }
        }
        self.forward
            .process_with_scratch(&mut self.buffer, &mut self.scratch);
        self.half.clear();
        self.half.resize(signals * bins, Complex64::new(0.0, 0.0));
        for s in 0..signals {
            let z = &self.buffer[(s / 2) * n..(s / 2 + 1) * n];
            for m in 0..bins {
                let (zm, zc) = (z[m], z[(n - m) % n].conj());
                self.half[s * bins + m] = if s % 2 == 0 {
                    0.5 * (zm + zc)
                } else {
                    let d = 0.5 * (zm - zc);
                    Complex64::new(d.im, -d.re)
                };
            }
        }
    }

    /// The harmonic blocks of the sampled operators `series` (operator after operator, `N`
    /// samples each): `blocks[s]` is the `width × width` matrix (row-major, output
    /// coefficient by input coefficient) mapping the coefficients of `x` to those of
    /// `J_s(θ) x(θ)`.
    pub fn operator_blocks(&mut self, series: &[f64], blocks: &mut [f64]) {
        let (w, hh) = (self.width(), self.harmonics as isize);
        let bins = 2 * self.harmonics + 1;
        self.spectra(series);
        for (s, block) in blocks.chunks_exact_mut(w * w).enumerate() {
            let spectrum = &self.half[s * bins..(s + 1) * bins];
            let c = |h: isize, m: isize| {
                let d = h - m;
                if d >= 0 {
                    spectrum[d as usize]
                } else {
                    spectrum[(-d) as usize].conj()
                }
            };
            let i = Complex64::new(0.0, 1.0);
            for h in 0..=hh {
                // Derivatives of the complex output coefficient Y_h by each real input.
                let mut row = |input: usize, d: Complex64| {
                    if h == 0 {
                        block[input] = d.re;
                    } else {
                        let r = 2 * h as usize - 1;
                        block[r * w + input] = 2.0 * d.re;
                        block[(r + 1) * w + input] = -2.0 * d.im;
                    }
                };
                row(0, c(h, 0));
                for m in 1..=hh {
                    let (plus, minus) = (c(h, m), c(h, -m));
                    let col = 2 * m as usize - 1;
                    row(col, 0.5 * (plus + minus));
                    row(col + 1, 0.5 * i * (minus - plus));
                }
            }
        }
    }
}

/// `d/dθ` of the coefficients `c` of one signal, added times `scale` to `out`.
pub fn add_phase_derivative(c: &[f64], scale: f64, out: &mut [f64]) {
    for h in 1..=(c.len() - 1) / 2 {
        let hf = h as f64 * scale;
        out[2 * h - 1] += hf * c[2 * h];
        out[2 * h] -= hf * c[2 * h - 1];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_and_coefficients_are_inverse() {
        // x(θ) = 0.3 + 0.5 cos θ - 0.2 sin θ + 0.1 sin 3θ, sampled by hand.
        let mut g = FourierGrid::new(3, 16);
        let c = [0.3, 0.5, -0.2, 0.0, 0.0, 0.0, 0.1];
        let mut s = vec![0.0; 16];
        g.to_samples(&c, &mut s);
        for (j, v) in s.iter().enumerate() {
            let t = std::f64::consts::TAU * j as f64 / 16.0;
            let x = 0.3 + 0.5 * t.cos() - 0.2 * t.sin() + 0.1 * (3.0 * t).sin();
            assert!((v - x).abs() < 1e-14);
        }
        let mut back = [0.0; 7];
        g.to_coefficients(&s, &mut back);
        for (a, b) in back.iter().zip(&c) {
            assert!((a - b).abs() < 1e-14);
        }
    }

    #[test]
    fn paired_signals_transform_as_single_ones() {
        // Three signals (a pair sharing one complex transform, and one alone) against each
        // transformed by itself.
        let mut g = FourierGrid::new(2, 16);
        let c = [
            0.3, 0.5, -0.2, 0.1, 0.0, //
            -1.0, 0.0, 0.7, -0.3, 0.2, //
            0.05, -0.4, 0.0, 0.0, 0.9,
        ];
        let mut all = vec![0.0; 48];
        g.to_samples(&c, &mut all);
        let mut back = [0.0; 15];
        g.to_coefficients(&all, &mut back);
        for s in 0..3 {
            let mut one = vec![0.0; 16];
            g.to_samples(&c[5 * s..5 * s + 5], &mut one);
            for (a, b) in one.iter().zip(&all[16 * s..16 * s + 16]) {
                assert!((a - b).abs() < 1e-14);
            }
        }
        for (a, b) in back.iter().zip(&c) {
            assert!((a - b).abs() < 1e-14);
        }
        let mut blocks = vec![0.0; 75];
        g.operator_blocks(&all, &mut blocks);
        for s in 0..3 {
            let mut one = vec![0.0; 25];
            g.operator_blocks(&all[16 * s..16 * s + 16], &mut one);
            for (a, b) in one.iter().zip(&blocks[25 * s..25 * s + 25]) {
                assert!((a - b).abs() < 1e-14);
            }
        }
    }

    #[test]
    fn operator_blocks_are_the_sampled_product() {
        // J(θ) = |sin θ| + 0.4 cos 2θ (all harmonics, aliased on the grid): the block applied
        // to x must equal the coefficients of the sampled product J x.
        let (h, n) = (2, 16);
        let mut g = FourierGrid::new(h, n);
        let j: Vec<f64> = (0..n)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / n as f64;
                t.sin().abs() + 0.4 * (2.0 * t).cos()
            })
            .collect();
        let x = [0.2, -0.7, 0.3, 0.15, 0.5];
        let mut xs = vec![0.0; n];
        g.to_samples(&x, &mut xs);
        let product: Vec<f64> = xs.iter().zip(&j).map(|(a, b)| a * b).collect();
        let mut want = [0.0; 5];
        g.to_coefficients(&product, &mut want);
        let mut block = vec![0.0; 25];
        g.operator_blocks(&j, &mut block);
        for r in 0..5 {
            let got: f64 = (0..5).map(|c| block[r * 5 + c] * x[c]).sum();
            assert!(
                (got - want[r]).abs() < 1e-14,
                "row {r}: {got} vs {}",
                want[r]
            );
        }
    }
}
