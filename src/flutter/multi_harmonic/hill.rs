//! Floquet multipliers from Hill's matrix of the balance.
//!
//! A disturbance `p(τ) = e^{στ} u(θ)` of the cycle, `u` periodic, obeys
//! `σ u + k du/dθ = J(θ) u`: in the coefficients of `u`, `σ` is an eigenvalue of Hill's matrix
//! `Ĵ - k D`, the negative of the balance's Jacobian in the coefficients. Each Floquet
//! exponent appears `2H + 1` times in its spectrum, shifted by `i h k` with an eigenvector
//! shifted by `h` harmonics; the truncation spoils the outer copies. Of each set the copy
//! whose eigenvector's harmonic content is centred on the mean (the smallest centroid of its
//! harmonic energies, Lazarus and Thomas 2010) is kept: `n` exponents for `n` states, whose
//! multipliers `e^{σT}` (`T = 2π/k`) are those of the monodromy matrix. The trivial one (the
//! cycle's own direction, `σ = 0`) is the kept exponent whose eigenvector lies closest to
//! `dy/dθ`.

use super::{BalanceCycle, BalanceSettings};
use crate::error::{failed, Result};
use crate::flutter::floquet::{CycleStability, OrbitClosure, PeriodicOrbit};
use crate::flutter::harmonic_balance::FlutterModel;
use faer::Mat;
use num_complex::Complex64;

/// Largest share of a kept exponent's eigenvector energy in the highest harmonic for the
/// truncation to resolve it. An exponent of a mode several times faster than the cycle (the
/// torsion mode, near 16 Hz, beside the bending family's 3-Hz cycles) has its centred copy
/// several harmonics out; below that order its kept copy is a spurious one of the truncated
/// matrix, whose energy piles up at the edge. On the torsion family's cycles of Table 5 the
/// kept vectors have well under 1 % there.
const UNRESOLVED_EDGE_SHARE: f64 = 0.05;

/// The Floquet exponents of a cycle kept from Hill's matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct HillSpectrum {
    /// The kept exponents `σ` (per unit `τ`), one per moving state.
    pub exponents: Vec<Complex64>,
    /// Index in `exponents` of the trivial one.
    pub trivial: usize,
    /// Period `T` in `τ`.
    pub period_tau: f64,
}

impl HillSpectrum {
    /// The multiplier `e^{σT}` of exponent `i`.
    pub fn multiplier(&self, i: usize) -> Complex64 {
        (self.exponents[i] * self.period_tau).exp()
    }

    /// The nontrivial multipliers, largest modulus first.
    pub fn nontrivial_multipliers(&self) -> Vec<Complex64> {
        let mut m: Vec<Complex64> = (0..self.exponents.len())
            .filter(|&i| i != self.trivial)
            .map(|i| self.multiplier(i))
            .collect();
        m.sort_by(|a, b| b.norm().total_cmp(&a.norm()));
        m
    }
}

/// One eigenpair of Hill's matrix, judged by its eigenvector.
struct Candidate {
    /// `|Σ h E_h / Σ E_h|`: the centroid of the eigenvector's harmonic energies `E_h`.
    centroid: f64,
    /// `|vᴴ t| / (|v| |t|)` for the cycle's tangent `t = dy/dθ`.
    alignment: f64,
    /// The eigenvalue, an exponent per unit `τ`.
    exponent: Complex64,
    /// Share of the eigenvector's energy in the highest harmonic.
    edge_share: f64,
}

/// The eigenvector `v` (a closure of its row) of `cycle`'s Hill's matrix judged against the
/// cycle's tangent `tangent` (of norm `tangent_norm`).
fn judge(
    v: impl Fn(usize) -> Complex64,
    cycle: &BalanceCycle,
    tangent: &[f64],
    tangent_norm: f64,
) -> (f64, f64, f64) {
    let (n, w, hh) = (cycle.states, cycle.width(), cycle.harmonics);
    let i = Complex64::new(0.0, 1.0);
    let (mut energy, mut moment, mut edge) = (0.0, 0.0, 0.0);
    for s in 0..n {
        energy += v(s * w).norm_sqr();
        for h in 1..=hh {
            let (a, b) = (v(s * w + 2 * h - 1), v(s * w + 2 * h));
            let plus = (0.5 * (a - i * b)).norm_sqr();
            let minus = (0.5 * (a + i * b)).norm_sqr();
            energy += plus + minus;
            moment += h as f64 * (plus - minus);
            if h == hh {
                edge += plus + minus;
            }
        }
    }
    let along: Complex64 = tangent
        .iter()
        .enumerate()
        .map(|(r, t)| v(r).conj() * *t)
        .sum();
    let norm = (0..tangent.len())
        .map(|r| v(r).norm_sqr())
        .sum::<f64>()
        .sqrt();
    (
        (moment / energy).abs(),
        along.norm() / (norm * tangent_norm).max(f64::MIN_POSITIVE),
        edge / energy,
    )
}

/// The kept exponents of Hill's matrix `hill` of `cycle`.
pub fn hill_spectrum(hill: &Mat<f64>, cycle: &BalanceCycle) -> Result<HillSpectrum> {
    let (n, w, hh) = (cycle.states, cycle.width(), cycle.harmonics);
    let eigen = hill
        .eigen()
        .map_err(|e| failed("eigenvalues of Hill's matrix", format_args!("{e:?}")))?;
    let (values, vectors) = (eigen.S(), eigen.U());
    let mut tangent = vec![0.0; n * w];
    for (c, out) in cycle
        .coefficients
        .chunks_exact(w)
        .zip(tangent.chunks_exact_mut(w))
    {
        super::aft::add_phase_derivative(c, 1.0, out);
    }
    let tangent_norm = tangent.iter().map(|v| v * v).sum::<f64>().sqrt();
    let mut candidates: Vec<Candidate> = (0..n * w)
        .map(|col| {
            let v = |r: usize| {
                let x = vectors[(r, col)];
                Complex64::new(x.re, x.im)
            };
            let (centroid, alignment, edge_share) = judge(v, cycle, &tangent, tangent_norm);
            let value = values[col];
            Candidate {
                centroid,
                alignment,
                exponent: Complex64::new(value.re, value.im),
                edge_share,
            }
        })
        .collect();
    candidates.sort_by(|a, b| a.centroid.total_cmp(&b.centroid));
    candidates.truncate(n);
    if let Some(worst) = candidates
        .iter()
        .map(|c| c.edge_share)
        .max_by(f64::total_cmp)
    {
        if worst > UNRESOLVED_EDGE_SHARE {
            return Err(failed(
                "Floquet multipliers from Hill's matrix",
                format_args!(
                    "an exponent's eigenvector has {:.0} % of its energy in the highest of {hh} \
                     harmonics (a mode far faster than the cycle): the truncation does not \
                     resolve it; more harmonics, or shooting",
                    100.0 * worst
                ),
            ));
        }
    }
    let trivial = (0..n)
        .max_by(|&a, &b| candidates[a].alignment.total_cmp(&candidates[b].alignment))
        .unwrap_or(0);
    Ok(HillSpectrum {
        exponents: candidates.iter().map(|c| c.exponent).collect(),
        trivial,
        period_tau: cycle.period_tau(),
    })
}

/// The stability of `cycle` (a balance of `equations`) from its Hill's matrix, as the
/// shooting's [`CycleStability`]: the orbit is the balance's cycle, the multipliers Hill's,
/// `balance_amplitude_deg` the stall-station amplitude of the thesis cycle it came from.
pub fn hill_stability(
    equations: &FlutterModel,
    cycle: &BalanceCycle,
    balance_amplitude_deg: f64,
    settings: &BalanceSettings,
) -> Result<CycleStability> {
    let mut balance = super::Balance::new(equations, cycle.speed_mps, settings)?;
    let hill = balance.hill_matrix(cycle)?;
    let spectrum = hill_spectrum(&hill, cycle)?;
    let multipliers = spectrum.nontrivial_multipliers();
    Ok(balanced_stability(
        cycle,
        balance_amplitude_deg,
        spectrum.multiplier(spectrum.trivial),
        multipliers,
    ))
}

/// A balanced cycle's [`CycleStability`]: its orbit the cycle itself, with the trivial
/// multiplier and the others (largest modulus first) however found.
pub(crate) fn balanced_stability(
    cycle: &BalanceCycle,
    balance_amplitude_deg: f64,
    trivial: Complex64,
    multipliers: Vec<Complex64>,
) -> CycleStability {
    CycleStability {
        orbit: PeriodicOrbit {
            initial_state: cycle.state_at(0.0),
            period_tau: cycle.period_tau(),
            frequency_hz: cycle.frequency_hz,
            mean_angle_deg: cycle.mean_angle_deg,
            amplitude_deg: cycle.amplitude_deg,
            residual: cycle.residual,
            iterations: cycle.iterations,
            closure: OrbitClosure::Balanced,
        },
        critical_multiplier: multipliers
            .first()
            .copied()
            .unwrap_or(Complex64::new(0.0, 0.0)),
        multipliers,
        trivial_multiplier: trivial,
        balance_amplitude_deg,
    }
}
