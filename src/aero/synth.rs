//! Synthetic loops from a model: the bundled examples and the round-trip tests' data.

use super::beddoes_leishman::PitchCycle;
use super::motion::PitchOscillation;
use super::onera::{AirfoilModel, AirfoilResponse};
use crate::error::{invalid, Result};
use rand::SeedableRng;
use rand_distr::{Distribution, Normal, Uniform};
use std::f64::consts::{FRAC_PI_2, TAU};

/// How synthetic samples are laid out.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SynthLayout {
    /// A phase history (`phase_deg`).
    Phase,
    /// A time history (`time_s`), for a semi-chord `b` (m) and flow speed `U` (m/s):
    /// `t = phase / ω` with `ω = k U / b`.
    Time {
        /// Semi-chord `b`, metres.
        semichord_m: f64,
        /// Flow speed `U`, m/s.
        speed_mps: f64,
    },
    /// A traced loop: one cycle in traversal order from the minimum angle, no abscissa.
    /// Jitter leaves the two turning points in place, as a tracing of a loop's ends would.
    Traced,
}

/// Settings of a synthetic record.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SynthSettings {
    /// Layout of the record.
    pub layout: SynthLayout,
    /// Number of cycles (must be 1 for a traced loop).
    pub cycles: usize,
    /// Samples per cycle.
    pub samples_per_cycle: usize,
    /// Standard deviation of the Gaussian noise added to each coefficient.
    pub noise: f64,
    /// Random jitter of the sample phases, as a fraction of the sample step (0: uniform).
    pub jitter: f64,
    /// Seed of the random numbers (noise and jitter).
    pub seed: u64,
}

impl Default for SynthSettings {
    fn default() -> Self {
        Self {
            layout: SynthLayout::Phase,
            cycles: 3,
            samples_per_cycle: 64,
            noise: 0.0,
            jitter: 0.0,
            seed: 1,
        }
    }
}

impl SynthSettings {
    /// Refuses fewer than 4 samples a cycle, no cycles, a negative noise, a jitter outside
    /// [0, 1), a time layout without a positive semichord and speed, and a traced loop of more
    /// than one cycle.
    pub fn validate(&self) -> Result<()> {
        if self.samples_per_cycle < 4 {
            return Err(invalid(
                "samples_per_cycle",
                self.samples_per_cycle as f64,
                "at least 4 samples per cycle",
            ));
        }
        if self.cycles == 0 {
            return Err(invalid("cycles", 0.0, "at least one cycle"));
        }
        if !(self.noise >= 0.0 && self.noise.is_finite()) {
            return Err(invalid(
                "noise",
                self.noise,
                "must be a non-negative number",
            ));
        }
        if !(0.0..1.0).contains(&self.jitter) {
            return Err(invalid("jitter", self.jitter, "must lie in [0, 1)"));
        }
        if let SynthLayout::Time {
            semichord_m,
            speed_mps,
        } = self.layout
        {
            for (n, v) in [("semichord_m", semichord_m), ("speed_mps", speed_mps)] {
                if !(v.is_finite() && v > 0.0) {
                    return Err(invalid(n, v, "must be a positive number"));
                }
            }
        }
        if self.layout == SynthLayout::Traced && self.cycles != 1 {
            return Err(invalid(
                "cycles",
                self.cycles as f64,
                "a traced loop is one cycle in traversal order (as digitised from a plot): ask for 1",
            ));
        }
        Ok(())
    }
}

/// One synthetic sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SynthSample {
    /// Phase `kτ` of the pitch motion, radians (starting at -π/2, the minimum angle).
    pub phase_rad: f64,
    /// Time, seconds, for the time layout.
    pub time_s: Option<f64>,
    /// Angle of attack, radians.
    pub alpha_rad: f64,
    /// Lift coefficient (with noise).
    pub cl: f64,
    /// Quarter-chord moment coefficient (with noise).
    pub cm: f64,
}

/// Samples the model's loop for `osc` as `settings` asks.
pub fn synthesize(
    model: &AirfoilModel,
    osc: &PitchOscillation,
    settings: &SynthSettings,
) -> Result<Vec<SynthSample>> {
    let r = model.pitch_response(osc.alpha0_rad, osc.alphav_rad, osc.reduced_frequency);
    synthesize_loop(&r, osc, settings)
}

/// Samples the periodic loop `r` of the motion `osc` as `settings` asks.
pub fn synthesize_loop(
    r: &dyn PitchLoop,
    osc: &PitchOscillation,
    settings: &SynthSettings,
) -> Result<Vec<SynthSample>> {
    let mut out = Vec::with_capacity(settings.cycles.saturating_mul(settings.samples_per_cycle));
    synthesize_loop_into(r, osc, settings, &mut |s| {
        out.push(s);
        Ok(())
    })?;
    Ok(out)
}

/// A periodic pitch loop that a record can be sampled from, of either model family.
pub trait PitchLoop {
    /// Incidence (radians), lift and moment at phase `phase_rad` of the motion.
    fn at_phase(&self, phase_rad: f64) -> [f64; 3];
}

impl PitchLoop for AirfoilResponse<f64> {
    fn at_phase(&self, phase_rad: f64) -> [f64; 3] {
        [
            self.alpha.at_phase(phase_rad),
            self.lift.total.evaluate(phase_rad),
            self.moment.total.evaluate(phase_rad),
        ]
    }
}

impl PitchLoop for PitchCycle {
    fn at_phase(&self, phase_rad: f64) -> [f64; 3] {
        let s = PitchCycle::at_phase(self, phase_rad);
        [s.alpha, s.loads.c_l, s.loads.c_m]
    }
}

/// Samples the model's loop for `osc` as `settings` asks, handing each sample to `sink` as it
/// is made (memory flat in the number of samples); a `sink` error stops the run.
pub fn synthesize_into(
    model: &AirfoilModel,
    osc: &PitchOscillation,
    settings: &SynthSettings,
    sink: &mut dyn FnMut(SynthSample) -> Result<()>,
) -> Result<()> {
    let r = model.pitch_response(osc.alpha0_rad, osc.alphav_rad, osc.reduced_frequency);
    synthesize_loop_into(&r, osc, settings, sink)
}

/// Samples the periodic loop `r` of the motion `osc` as `settings` asks, handing each
/// sample to `sink` as it is made; a `sink` error stops the run.
pub fn synthesize_loop_into(
    r: &dyn PitchLoop,
    osc: &PitchOscillation,
    settings: &SynthSettings,
    sink: &mut dyn FnMut(SynthSample) -> Result<()>,
) -> Result<()> {
    settings.validate()?;
    let omega = match settings.layout {
        SynthLayout::Time {
            semichord_m,
            speed_mps,
        } => Some(osc.reduced_frequency * speed_mps / semichord_m),
        _ => None,
    };
    let cycles = settings.cycles;
    let mut rng = rand::rngs::StdRng::seed_from_u64(settings.seed);
    let noise = Normal::new(0.0, settings.noise.max(f64::MIN_POSITIVE)).expect("valid normal");
    let jitter = Uniform::new(-0.5, 0.5).expect("valid range");
    let n = settings.samples_per_cycle;
    let step = TAU / n as f64;
    for j in 0..cycles.saturating_mul(n) {
        // A traced loop always has its two turning points (where α alone cannot tell the
        // upstroke from the downstroke); the points between them are jittered.
        let turning = settings.layout == SynthLayout::Traced && (j == 0 || 2 * j == n);
        let u = if settings.jitter > 0.0 && !turning {
            jitter.sample(&mut rng)
        } else {
            0.0
        };
        let phase = -FRAC_PI_2 + step * (j as f64 + settings.jitter * u);
        let (e1, e2) = if settings.noise > 0.0 {
            (noise.sample(&mut rng), noise.sample(&mut rng))
        } else {
            (0.0, 0.0)
        };
        let [alpha, cl, cm] = r.at_phase(phase);
        sink(SynthSample {
            phase_rad: phase,
            time_s: omega.map(|w| (phase + FRAC_PI_2) / w),
            alpha_rad: alpha,
            cl: cl + e1,
            cm: cm + e2,
        })?;
    }
    Ok(())
}
