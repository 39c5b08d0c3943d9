//! Reconstructed hysteresis loops: the harmonic response sampled over one cycle.

use super::onera::AirfoilResponse;
use serde::{Deserialize, Serialize};

/// One point of a reconstructed loop.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LoopPoint {
    /// Phase `kτ` of the pitch motion, degrees in `[0, 360)`.
    pub phase_deg: f64,
    /// Angle of attack, degrees.
    pub alpha_deg: f64,
    /// Lift coefficient.
    pub cl: f64,
    /// Quarter-chord moment coefficient.
    pub cm: f64,
}

impl AirfoilResponse<f64> {
    /// `n` loop points at the uniform phases `360 j / n` degrees, `j = 0..n`, from the
    /// harmonic sets of lift and moment (eq 3.7).
    pub fn loop_points(&self, n: usize) -> Vec<LoopPoint> {
        (0..n)
            .map(|j| {
                let phase = std::f64::consts::TAU * j as f64 / n as f64;
                LoopPoint {
                    phase_deg: phase.to_degrees(),
                    alpha_deg: self.alpha.at_phase(phase).to_degrees(),
                    cl: self.lift.total.evaluate(phase),
                    cm: self.moment.total.evaluate(phase),
                }
            })
            .collect()
    }
}
