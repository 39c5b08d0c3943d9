//! `stallfit model` and `stallfit synth`: the 2-D ONERA model in pure pitch.

use super::io::*;
use anyhow::{bail, Result};
use clap::{Args, ValueEnum};
use stallfit::aero::beddoes_leishman::{BlFit, PitchCycle, PitchRunSettings};
use stallfit::aero::{
    synthesize_loop, synthesize_loop_into, PitchLoop, PitchOscillation, StallModelFit, SynthLayout,
    SynthSettings,
};
use stallfit::report::{self, check_file_target};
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
    /// Mach number: a fit with Mach nodes is evaluated there (without it, its fit of all
    /// Mach numbers together); any fit warns when it lies outside the fitted Mach span.
    #[arg(long, allow_hyphen_values = true)]
    pub mach: Option<f64>,
    /// Print N reconstructed loop points (phase, alpha, cl, cm) instead of harmonics.
    #[arg(long = "loop", value_name = "N")]
    pub loop_points: Option<usize>,
    #[command(flatten)]
    pub output: Output,
}

/// Runs `stallfit model`.
pub fn run(args: ModelArgs) -> Result<()> {
    let osc = PitchOscillation::from_degrees(args.alpha0_deg, args.alphav_deg, args.k)?;
    let loop_points = match args.loop_points {
        Some(0) => bail!("--loop must be at least 1"),
        Some(n) if n > report::model::MAX_LOOP_POINTS => bail!(
            "--loop {n}: at most {} points",
            report::model::MAX_LOOP_POINTS
        ),
        n => n,
    };
    let table = match load_any_fit(args.fit.as_deref())? {
        StallModelFit::Onera(fit) => {
            let fit = at_mach(*fit, args.mach)?;
            for w in fit.extrapolation_warnings(&osc, args.mach) {
                eprintln!("warning: {w}");
            }
            match loop_points {
                Some(n) => report::model::model_loop_table(&fit, &osc, n),
                None => report::model::model_harmonics_table(&fit, &osc),
            }
        }
        StallModelFit::BeddoesLeishman(fit) => {
            let cycle = bl_cycle(&fit, &osc, args.mach)?;
            match loop_points {
                Some(n) => report::model::bl_loop_table(&cycle, n),
                None => report::model::bl_harmonics_table(&cycle),
            }
        }
    };
    emit(&table, &args.output, &paths([&args.fit]))
}

/// The periodic cycle of a Beddoes-Leishman fit at `mach` (which it needs: its parameters
/// and indicial constants depend on it), warning outside the fit's Mach span.
fn bl_cycle(fit: &BlFit, osc: &PitchOscillation, mach: Option<f64>) -> Result<PitchCycle> {
    let [lo, hi] = fit.mach_span();
    let Some(mach) = mach else {
        bail!(
            "--mach is needed for the Beddoes-Leishman fit `{}` (its parameters and indicial constants depend on the Mach number; it spans M {lo} to {hi})",
            fit.name
        );
    };
    if let Some(w) = fit.mach_warning(mach) {
        eprintln!("warning: {w}");
    }
    let model = fit.model_at(mach)?;
    Ok(model.pitch_response(
        osc.alpha0_rad,
        osc.alphav_rad,
        osc.reduced_frequency,
        &PitchRunSettings::default(),
    )?)
}

/// The periodic loop a record is sampled from, of either model family.
fn pitch_loop(args: &SynthArgs, osc: &PitchOscillation) -> Result<Box<dyn PitchLoop>> {
    Ok(match load_any_fit(args.fit.as_deref())? {
        StallModelFit::Onera(fit) => {
            let fit = at_mach(*fit, args.mach)?;
            for w in fit.extrapolation_warnings(osc, args.mach) {
                eprintln!("warning: {w}");
            }
            let model = fit.model();
            Box::new(model.pitch_response(osc.alpha0_rad, osc.alphav_rad, osc.reduced_frequency))
        }
        StallModelFit::BeddoesLeishman(fit) => Box::new(bl_cycle(&fit, osc, args.mach)?),
    })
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
    /// Mach number: a fit with Mach nodes is evaluated there (without it, its fit of all
    /// Mach numbers together); any fit warns when it lies outside the fitted Mach span.
    #[arg(long, allow_hyphen_values = true)]
    pub mach: Option<f64>,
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
    let osc = PitchOscillation::from_degrees(args.alpha0_deg, args.alphav_deg, args.k)?;
    let settings = synth_settings(&args)?;
    let source = pitch_loop(&args, &osc)?;
    let layout = settings.layout;
    let inputs = paths([&args.fit]);
    if !matches!(args.output.format, Format::Csv) {
        let samples = synthesize_loop(source.as_ref(), &osc, &settings)?;
        return emit(
            &report::model::synth_table(&samples, layout),
            &args.output,
            &inputs,
        );
    }
    // CSV is streamed, a row at a time: memory stays flat however many cycles are asked for.
    // A write error stops the synthesis through a placeholder library error and is kept in
    // `failure`, to be reported as the output's own error (quietly for a closed pipe).
    let columns = report::model::synth_columns(layout);
    let mut failure: Option<std::io::Error> = None;
    let stream = |out: &mut dyn std::io::Write, failure: &mut Option<std::io::Error>| {
        let mut rows = match report::CsvRows::new(out, columns) {
            Ok(r) => r,
            Err(e) => {
                *failure = Some(e);
                return Ok(());
            }
        };
        synthesize_loop_into(source.as_ref(), &osc, &settings, &mut |s| {
            rows.push(&report::model::synth_row(&s, layout))
                .map_err(|e| {
                    *failure = Some(e);
                    stallfit::Error::NotFound {
                        what: "the output".into(),
                        range: "(a write failed)".into(),
                    }
                })
        })
        .or_else(|e| if failure.is_some() { Ok(()) } else { Err(e) })?;
        if let Err(e) = rows.finish() {
            *failure = Some(e);
        }
        Ok::<(), stallfit::Error>(())
    };
    match &args.output.out {
        Some(path) => {
            check_file_target(path, args.output.force, &inputs)?;
            let mut file = report::AtomicFile::create(path, args.output.force)?;
            stream(&mut file, &mut failure)?;
            if let Some(source) = failure {
                return Err(stallfit::Error::Io {
                    path: path.clone(),
                    source,
                }
                .into());
            }
            file.commit()?;
        }
        None => {
            let stdout = std::io::stdout();
            let mut out = std::io::BufWriter::with_capacity(1 << 16, stdout.lock());
            stream(&mut out, &mut failure)?;
            if failure.is_none() {
                if let Err(e) = std::io::Write::flush(&mut out) {
                    failure = Some(e);
                }
            }
            if let Some(e) = failure {
                return Err(stdout_error(e));
            }
        }
    }
    Ok(())
}

/// The synthesis settings the arguments ask for, checked before anything is written (the
/// time axis's flags only with the time layout).
fn synth_settings(args: &SynthArgs) -> Result<SynthSettings> {
    if !matches!(args.layout, Layout::Time)
        && (args.semichord_m.is_some() || args.speed_mps.is_some())
    {
        bail!(
            "--semichord-m and --speed-mps set the time axis of --layout time; a phase history or traced loop has none"
        );
    }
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
    // Every setting is checked before the first row (the header included) is written.
    settings.validate()?;
    Ok(settings)
}

/// The fit at `mach` (a fit with Mach nodes interpolated there; see
/// [`stallfit::aero::FitTable::at_mach`]); without a Mach number, a fit with nodes is used
/// as its fit of all Mach numbers together, and said so.
fn at_mach(fit: stallfit::aero::FitTable, mach: Option<f64>) -> Result<stallfit::aero::FitTable> {
    match (mach, fit.mach_node_span()) {
        (Some(m), _) if !(m.is_finite() && (0.0..1.0).contains(&m)) => {
            bail!("--mach {m}: a Mach number in [0, 1)")
        }
        (Some(m), _) => Ok(fit.at_mach(m)),
        (None, Some([lo, hi])) => {
            eprintln!(
                "note: the fit `{}` has Mach nodes from M {lo:.3} to {hi:.3}; without --mach its fit of all Mach numbers together is used",
                fit.name
            );
            Ok(fit)
        }
        (None, None) => Ok(fit),
    }
}
