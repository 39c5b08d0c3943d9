//! `stallfit model` and `stallfit synth`: the 2-D ONERA model in pure pitch.

use super::io::*;
use anyhow::{bail, Result};
use clap::{Args, ValueEnum};
use stallfit::aero::{synthesize, PitchOscillation, SynthLayout, SynthSettings};
use stallfit::report;
use std::path::PathBuf;

/// Arguments of `stallfit model`.
#[derive(Args)]
pub struct ModelArgs {
    /// Fit file (TOML); the published Table 5 set when omitted.
    #[arg(long)]
    pub fit: Option<PathBuf>,
    /// Mean angle of attack, degrees.
    #[arg(long, allow_hyphen_values = true)]
    pub alpha0_deg: f64,
    /// Pitch amplitude, degrees (>= 0).
    #[arg(long, allow_hyphen_values = true)]
    pub alphav_deg: f64,
    /// Reduced frequency k = ω b / U (> 0).
    #[arg(long, allow_hyphen_values = true)]
    pub k: f64,
    /// Print N reconstructed loop points (phase, alpha, cl, cm) instead of harmonics.
    #[arg(long = "loop", value_name = "N")]
    pub loop_points: Option<usize>,
    #[command(flatten)]
    pub output: Output,
}

/// Runs `stallfit model`.
pub fn run(args: ModelArgs) -> Result<()> {
    let fit = load_fit(args.fit.as_deref())?;
    let osc = PitchOscillation::from_degrees(args.alpha0_deg, args.alphav_deg, args.k)?;
    let table = match args.loop_points {
        Some(0) => bail!("--loop must be at least 1"),
        Some(n) if n > report::model::MAX_LOOP_POINTS => bail!(
            "--loop {n}: at most {} points",
            report::model::MAX_LOOP_POINTS
        ),
        Some(n) => report::model::model_loop_table(&fit, &osc, n),
        None => report::model::model_harmonics_table(&fit, &osc),
    };
    emit(&table, &args.output, &paths([&args.fit]))
}

/// Layout of a synthetic record.
#[derive(Clone, Copy, ValueEnum)]
pub enum Layout {
    /// phase_deg, alpha_deg, cl, cm
    Phase,
    /// time_s, alpha_deg, cl, cm (needs --semichord-m and --speed-mps)
    Time,
    /// alpha_deg, cl, cm for one cycle in traversal order
    Traced,
}

/// Arguments of `stallfit synth`.
#[derive(Args)]
pub struct SynthArgs {
    /// Fit file (TOML); the published Table 5 set when omitted.
    #[arg(long)]
    pub fit: Option<PathBuf>,
    /// Mean angle of attack, degrees.
    #[arg(long, allow_hyphen_values = true)]
    pub alpha0_deg: f64,
    /// Pitch amplitude, degrees.
    #[arg(long, allow_hyphen_values = true)]
    pub alphav_deg: f64,
    /// Reduced frequency.
    #[arg(long, allow_hyphen_values = true)]
    pub k: f64,
    /// Number of cycles (3; a traced loop is one).
    #[arg(long)]
    pub cycles: Option<usize>,
    /// Samples per cycle.
    #[arg(long, default_value_t = 64)]
    pub samples_per_cycle: usize,
    /// Standard deviation of Gaussian noise on cl and cm.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
    pub noise: f64,
    /// Random jitter of the sample phases, as a fraction of the step (0 = uniform).
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
    pub jitter: f64,
    /// Seed of the random numbers.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Layout of the record.
    #[arg(long, value_enum, default_value = "phase")]
    pub layout: Layout,
    /// Semi-chord b in metres (time layout).
    #[arg(long, allow_negative_numbers = true)]
    pub semichord_m: Option<f64>,
    /// Flow speed U in m/s (time layout).
    #[arg(long, allow_negative_numbers = true)]
    pub speed_mps: Option<f64>,
    #[command(flatten)]
    pub output: Output,
}

/// Runs `stallfit synth`.
pub fn run_synth(args: SynthArgs) -> Result<()> {
    let fit = load_fit(args.fit.as_deref())?;
    let osc = PitchOscillation::from_degrees(args.alpha0_deg, args.alphav_deg, args.k)?;
    let layout = match args.layout {
        Layout::Phase => SynthLayout::Phase,
        Layout::Traced => SynthLayout::Traced,
        Layout::Time => match (args.semichord_m, args.speed_mps) {
            (Some(semichord_m), Some(speed_mps)) => SynthLayout::Time {
                semichord_m,
                speed_mps,
            },
            _ => bail!("--layout time needs --semichord-m and --speed-mps"),
        },
    };
    let settings = SynthSettings {
        layout,
        cycles: args
            .cycles
            .unwrap_or(if layout == SynthLayout::Traced { 1 } else { 3 }),
        samples_per_cycle: args.samples_per_cycle,
        noise: args.noise,
        jitter: args.jitter,
        seed: args.seed,
    };
    let samples = synthesize(&fit.model(), &osc, &settings)?;
    emit(
        &report::model::synth_table(&samples, layout),
        &args.output,
        &paths([&args.fit]),
    )
}
