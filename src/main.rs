//! The `stallfit` command line: parses arguments, calls the library, prints.

use anyhow::{bail, Context, Result};
use clap::{Args, Parser, Subcommand, ValueEnum};
use stallfit::aero::theodorsen::TheodorsenModel;
use stallfit::aero::{synthesize, FitTable, PitchOscillation, SynthLayout, SynthSettings};
use stallfit::fit::cases::read_fit_cases;
use stallfit::fit::dynamic::{parameter_index, DynamicFitSettings, PARAMETER_NAMES};
use stallfit::fit::refit::{refit, InputFile};
use stallfit::fit::static_fit::read_polar;
use stallfit::flutter::{linear_flutter_table, LinearSettings, SectionModel};
use stallfit::report::{self, write_atomically, OutputFormat, Table};
use stallfit::signal::extract::{extract_harmonics, ExtractionSettings};
use stallfit::structure::Wing;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "stallfit",
    version,
    about = "ONERA dynamic-stall fits and stall flutter"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
enum Format {
    Csv,
    Json,
    Md,
}

/// Where and how a data-producing command writes.
#[derive(Args)]
struct Output {
    /// Output format.
    #[arg(long, value_enum, default_value = "csv")]
    format: Format,
    /// Write to this file (atomically) instead of standard output.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Allow `--out` to replace an existing file.
    #[arg(long)]
    force: bool,
}

#[derive(Clone, Copy, ValueEnum)]
enum Layout {
    /// phase_deg, alpha_deg, cl, cm
    Phase,
    /// time_s, alpha_deg, cl, cm (needs --semichord-m and --speed-mps)
    Time,
    /// alpha_deg, cl, cm for one cycle in traversal order
    Traced,
}

/// The wing and the airfoil model of a flutter analysis.
#[derive(Args)]
struct WingAndFit {
    /// Wing file (TOML); the thesis wing of Table 4 when omitted.
    #[arg(long)]
    wing: Option<PathBuf>,
    /// Fit file (TOML); the published Table 5 set when omitted.
    #[arg(long)]
    fit: Option<PathBuf>,
}

impl WingAndFit {
    fn load(&self) -> Result<(Wing, FitTable)> {
        Ok((
            load_wing(self.wing.as_deref())?,
            load_fit(self.fit.as_deref())?,
        ))
    }
}

#[derive(Clone, Copy, ValueEnum)]
enum RModeArg {
    Frozen,
    Instantaneous,
}

#[derive(Clone, Copy, ValueEnum)]
enum StartArg {
    Rest,
    Balance,
}

#[derive(Clone, Copy, ValueEnum)]
enum Theodorsen {
    /// C(p) = (0.55 p + 0.15) / (p + 0.15), as the thesis used
    SingleLag,
    /// C(k) = H1(k) / (H1(k) + i H0(k))
    Exact,
}

impl Theodorsen {
    fn model(self) -> TheodorsenModel {
        match self {
            Theodorsen::SingleLag => TheodorsenModel::THESIS_SINGLE_LAG,
            Theodorsen::Exact => TheodorsenModel::Exact,
        }
    }
}

#[derive(Subcommand)]
enum FlutterCommand {
    /// Limit-cycle branch (harmonic balance + Newton, continuation in amplitude).
    Lco {
        /// Wing file (TOML); the thesis wing of Table 4 when omitted.
        #[arg(long)]
        wing: Option<PathBuf>,
        /// Fit file (TOML); the published Table 5 set when omitted.
        #[arg(long)]
        fit: Option<PathBuf>,
        /// Root angle of attack, degrees.
        #[arg(long, allow_hyphen_values = true)]
        root_angle_deg: f64,
        /// Largest stall-station amplitude, degrees.
        #[arg(long, default_value_t = 16.0)]
        max_amplitude_deg: f64,
        /// Amplitude step, degrees.
        #[arg(long, default_value_t = 0.5)]
        step_deg: f64,
        #[command(flatten)]
        output: Output,
    },
    /// Flutter boundary against root angle at a small amplitude.
    Boundary {
        /// Wing file (TOML); the thesis wing of Table 4 when omitted.
        #[arg(long)]
        wing: Option<PathBuf>,
        /// Fit file (TOML); the published Table 5 set when omitted.
        #[arg(long)]
        fit: Option<PathBuf>,
        /// Root angles A:B:STEP in degrees.
        #[arg(long, default_value = "0:15:1")]
        root_angles_deg: String,
        /// Stall-station amplitude that defines the boundary, degrees.
        #[arg(long, default_value_t = 1.0)]
        amplitude_deg: f64,
        #[command(flatten)]
        output: Output,
    },
    /// Static aeroelastic equilibrium: mean angle at the stall station against speed.
    Statics {
        /// Wing file (TOML); the thesis wing of Table 4 when omitted.
        #[arg(long)]
        wing: Option<PathBuf>,
        /// Fit file (TOML); the published Table 5 set when omitted.
        #[arg(long)]
        fit: Option<PathBuf>,
        /// Root angle of attack, degrees.
        #[arg(long, allow_hyphen_values = true)]
        root_angle_deg: f64,
        /// Speeds A:B:STEP in m/s.
        #[arg(long, default_value = "1:30:0.5")]
        speeds_mps: String,
        #[command(flatten)]
        output: Output,
    },
    /// Linear flutter and divergence: Padé state space and U-g (Table 1 layout).
    Linear {
        /// Wing file (TOML); the thesis wing of Table 4 when omitted.
        #[arg(long)]
        wing: Option<PathBuf>,
        /// Theodorsen function of the U-g rows (the Padé row is single-lag by construction).
        #[arg(long, value_enum, default_value = "single-lag")]
        theodorsen: Theodorsen,
        /// Highest speed searched, m/s.
        #[arg(long, default_value_t = 60.0)]
        max_speed_mps: f64,
        #[command(flatten)]
        output: Output,
    },
}

#[derive(Subcommand)]
enum Command {
    /// From measured loops to a flutter boundary: harmonics, fit, linear flutter, limit
    /// cycles and boundary with the fitted model, and a report folder (tables, figures,
    /// index.md). With no loops it runs on the bundled synthetic Table 6 loops.
    Pipeline {
        /// Manifests (CSV: case,file,alpha0_deg,alphav_deg,k) of the loops to fit.
        loops: Vec<PathBuf>,
        /// Static polar (CSV with alpha_deg and cl/cm) for the static curve.
        #[arg(long = "static")]
        polar: Option<PathBuf>,
        /// Wing file (TOML); the thesis wing of Table 4 when omitted.
        #[arg(long)]
        wing: Option<PathBuf>,
        /// Fit file to start from (linear coefficients and prior); Table 5 when omitted.
        #[arg(long)]
        prior: Option<PathBuf>,
        /// The report folder.
        #[arg(long)]
        out_dir: PathBuf,
        /// Replace an existing report folder.
        #[arg(long)]
        force: bool,
    },
    /// Time-domain simulation of the wing (ONERA + modal structure, Dormand-Prince 5(4)).
    Simulate {
        #[command(flatten)]
        model: WingAndFit,
        /// Root angle of attack, degrees.
        #[arg(long, allow_hyphen_values = true)]
        root_angle_deg: f64,
        /// Flow speed, m/s.
        #[arg(long)]
        speed_mps: f64,
        /// Length of the run at most, in torsion periods (stops earlier once settled).
        #[arg(long, default_value_t = 400.0)]
        cycles: f64,
        /// Where the r-coefficients are evaluated: at the cycle-mean deviation (the model
        /// the harmonic balance solves) or at the instantaneous deviation.
        #[arg(long, value_enum, default_value = "frozen")]
        r_mode: RModeArg,
        /// Start at rest on the static equilibrium (disturbed), or on the harmonic-balance
        /// limit cycle at this speed.
        #[arg(long, value_enum, default_value = "rest")]
        start: StartArg,
        /// Disturbance of the stall-station angle for `--start rest`, degrees.
        #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
        disturbance_deg: f64,
        /// Write the time history (CSV) to this file.
        #[arg(long)]
        history: Option<PathBuf>,
        /// Write the history and phase portrait (SVG) to this file.
        #[arg(long)]
        figure: Option<PathBuf>,
        #[command(flatten)]
        output: Output,
    },
    /// Flutter analyses of a wing.
    Flutter {
        #[command(subcommand)]
        analysis: FlutterCommand,
    },
    /// Write the thesis's figures as SVG (7-9: root locus and U-g; 10-12: statics, limit
    /// cycles, flutter boundary).
    Figures {
        /// Output folder (created if missing).
        #[arg(long, default_value = "figures")]
        out: PathBuf,
        /// Wing file (TOML); the thesis wing of Table 4 when omitted.
        #[arg(long)]
        wing: Option<PathBuf>,
        /// Fit file (TOML) for Figures 10-12; the published Table 5 set when omitted.
        #[arg(long)]
        fit: Option<PathBuf>,
        /// Replace existing figure files.
        #[arg(long)]
        force: bool,
    },
    /// Fourier harmonics (mean, sine and cosine) of measured loops, referenced to the pitch.
    Harmonics {
        /// Loop files (CSV with a header: phase_deg or time_s or neither, alpha_deg, cl, cm...).
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Mean angle of the motion, degrees (else from the alpha column).
        #[arg(long, allow_hyphen_values = true)]
        alpha0_deg: Option<f64>,
        /// Amplitude of the motion, degrees (else from the alpha column).
        #[arg(long, allow_hyphen_values = true)]
        alphav_deg: Option<f64>,
        /// Coefficient columns to analyse, comma-separated (default: all of cl, cm, cn, cd, cc, ct).
        #[arg(long, value_delimiter = ',')]
        column: Vec<String>,
        /// Number of harmonics.
        #[arg(long, default_value_t = 2)]
        harmonics: usize,
        /// Reduced frequency of the records, when known.
        #[arg(long)]
        k: Option<f64>,
        /// Semi-chord b in metres (with --speed-mps: k from a time history's frequency).
        #[arg(long)]
        semichord_m: Option<f64>,
        /// Flow speed U in m/s.
        #[arg(long)]
        speed_mps: Option<f64>,
        #[command(flatten)]
        output: Output,
    },
    /// Fit the ONERA model to harmonics (and a static polar) and write a fit file.
    Fit {
        /// Harmonics CSV (the output of `stallfit harmonics`, with an optional `case` column).
        #[arg(long)]
        harmonics: PathBuf,
        /// Static polar CSV (alpha_deg with cl and/or cm) for the static curve.
        #[arg(long = "static")]
        polar: Option<PathBuf>,
        /// Free parameters, comma-separated subset of a0,alpha1,b1,r10,r12,r20,r22,r30,r32.
        #[arg(
            long,
            value_delimiter = ',',
            default_value = "alpha1,b1,r10,r12,r20,r22,r30,r32"
        )]
        free: Vec<String>,
        /// Prior fit file: linear coefficients, start and regularisation target (Table 5 set
        /// when omitted).
        #[arg(long)]
        prior: Option<PathBuf>,
        /// Weights of the harmonics c0,s1,c1,s2,c2.
        #[arg(long, value_delimiter = ',', num_args = 5)]
        weights: Option<Vec<f64>>,
        /// Regularise toward the prior: NAME=LAMBDA pairs, comma-separated (e.g. r12=1,r22=1).
        #[arg(long, value_delimiter = ',')]
        regularize: Vec<String>,
        /// Number of starts.
        #[arg(long, default_value_t = 8)]
        starts: usize,
        /// Seed of the perturbed starts.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Name written into the fit file (default: the output file's stem).
        #[arg(long)]
        name: Option<String>,
        /// The fit file to write.
        #[arg(long)]
        out: PathBuf,
        /// Replace an existing fit file.
        #[arg(long)]
        force: bool,
        /// Format of the summary printed on standard output.
        #[arg(long, value_enum, default_value = "csv")]
        format: Format,
    },
    /// Synthetic loops from a fit file (phase or time history, or a traced loop).
    Synth {
        /// Fit file (TOML); the published Table 5 set when omitted.
        #[arg(long)]
        fit: Option<PathBuf>,
        /// Mean angle of attack, degrees.
        #[arg(long, allow_hyphen_values = true)]
        alpha0_deg: f64,
        /// Pitch amplitude, degrees.
        #[arg(long, allow_hyphen_values = true)]
        alphav_deg: f64,
        /// Reduced frequency.
        #[arg(long, allow_hyphen_values = true)]
        k: f64,
        /// Number of cycles.
        #[arg(long, default_value_t = 3)]
        cycles: usize,
        /// Samples per cycle.
        #[arg(long, default_value_t = 64)]
        samples_per_cycle: usize,
        /// Standard deviation of Gaussian noise on cl and cm.
        #[arg(long, default_value_t = 0.0)]
        noise: f64,
        /// Random jitter of the sample phases, as a fraction of the step (0 = uniform).
        #[arg(long, default_value_t = 0.0)]
        jitter: f64,
        /// Seed of the random numbers.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Layout of the record.
        #[arg(long, value_enum, default_value = "phase")]
        layout: Layout,
        /// Semi-chord b in metres (time layout).
        #[arg(long)]
        semichord_m: Option<f64>,
        /// Flow speed U in m/s (time layout).
        #[arg(long)]
        speed_mps: Option<f64>,
        #[command(flatten)]
        output: Output,
    },
    /// C_L and C_M harmonics (or a reconstructed loop) of the 2-D ONERA model in pure pitch.
    Model {
        /// Fit file (TOML); the published Table 5 set when omitted.
        #[arg(long)]
        fit: Option<PathBuf>,
        /// Mean angle of attack, degrees.
        #[arg(long, allow_hyphen_values = true)]
        alpha0_deg: f64,
        /// Pitch amplitude, degrees (>= 0).
        #[arg(long, allow_hyphen_values = true)]
        alphav_deg: f64,
        /// Reduced frequency k = ω b / U (> 0).
        #[arg(long, allow_hyphen_values = true)]
        k: f64,
        /// Print N reconstructed loop points (phase, alpha, cl, cm) instead of harmonics.
        #[arg(long = "loop", value_name = "N")]
        loop_points: Option<usize>,
        #[command(flatten)]
        output: Output,
    },
    /// Regenerate a table of the thesis: 5 (parameters), 6 (cases), 7 (harmonics).
    Tables {
        /// Table number.
        #[arg(value_parser = ["1", "3", "5", "6", "7"])]
        number: String,
        /// Fit file (TOML) for Tables 5 and 7; the published Table 5 set when omitted.
        #[arg(long)]
        fit: Option<PathBuf>,
        /// Wing file (TOML) for Table 1; the thesis wing of Table 4 when omitted.
        #[arg(long)]
        wing: Option<PathBuf>,
        #[command(flatten)]
        output: Output,
    },
}

fn load_fit(path: Option<&Path>) -> Result<FitTable> {
    Ok(match path {
        Some(p) => FitTable::from_path(p)?,
        None => FitTable::chen1993_table5(),
    })
}

/// Parses `A:B:STEP` into the values A, A + STEP, ... up to B.
fn parse_range(text: &str, flag: &str) -> Result<Vec<f64>> {
    let parts: Vec<&str> = text.split(':').collect();
    if parts.len() != 3 {
        bail!("{flag}: `{text}` is not A:B:STEP");
    }
    let num = |s: &str| -> Result<f64> {
        let x: f64 = s
            .trim()
            .parse()
            .with_context(|| format!("{flag}: `{s}` is not a number"))?;
        if !x.is_finite() {
            bail!("{flag}: `{s}` is not finite");
        }
        Ok(x)
    };
    let (a, b, step) = (num(parts[0])?, num(parts[1])?, num(parts[2])?);
    if step <= 0.0 || b < a {
        bail!("{flag}: `{text}` needs A <= B and STEP > 0");
    }
    let n = ((b - a) / step + 1e-9).floor() as usize + 1;
    if n > 1_000_000 {
        bail!("{flag}: `{text}` asks for {n} points");
    }
    Ok((0..n).map(|i| a + step * i as f64).collect())
}

fn load_wing(path: Option<&Path>) -> Result<Wing> {
    Ok(match path {
        Some(p) => Wing::from_path(p)?,
        None => Wing::chen1993(),
    })
}

fn emit(table: &Table, output: &Output) -> Result<()> {
    let format = match output.format {
        Format::Csv => OutputFormat::Csv,
        Format::Json => OutputFormat::Json,
        Format::Md => OutputFormat::Md,
    };
    let text = table.render(format);
    match &output.out {
        Some(path) => write_atomically(path, text.as_bytes(), output.force)
            .with_context(|| format!("writing {}", path.display()))?,
        None => print!("{text}"),
    }
    Ok(())
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Model {
            fit,
            alpha0_deg,
            alphav_deg,
            k,
            loop_points,
            output,
        } => {
            let fit = load_fit(fit.as_deref())?;
            let osc = PitchOscillation::from_degrees(alpha0_deg, alphav_deg, k)?;
            let table = match loop_points {
                Some(0) => bail!("--loop must be at least 1"),
                Some(n) => report::model::model_loop_table(&fit, &osc, n),
                None => report::model::model_harmonics_table(&fit, &osc),
            };
            emit(&table, &output)
        }
        Command::Harmonics {
            files,
            alpha0_deg,
            alphav_deg,
            column,
            harmonics,
            k,
            semichord_m,
            speed_mps,
            output,
        } => {
            if let Some(k) = k {
                if !(k.is_finite() && k > 0.0) {
                    bail!("parameter `k` = {k}: the reduced frequency must be positive");
                }
            }
            let settings = ExtractionSettings {
                harmonics,
                coefficients: column,
                alpha0_rad: alpha0_deg.map(f64::to_radians),
                alphav_rad: alphav_deg.map(f64::to_radians),
                semichord_m,
                speed_mps,
                ..Default::default()
            };
            let results = files
                .iter()
                .map(|f| extract_harmonics(f, &settings))
                .collect::<Result<Vec<_>, _>>()?;
            emit(&report::harmonics::harmonics_table(&results, k), &output)
        }
        Command::Fit {
            harmonics,
            polar,
            free,
            prior,
            weights,
            regularize,
            starts,
            seed,
            name,
            out,
            force,
            format,
        } => {
            let prior = load_fit(prior.as_deref())?;
            let bytes = std::fs::read(&harmonics)
                .with_context(|| format!("reading {}", harmonics.display()))?;
            let text = String::from_utf8_lossy(&bytes);
            let cases = read_fit_cases(&text, &harmonics)?;
            let mut inputs = vec![InputFile::new(&harmonics.display().to_string(), &bytes)];
            let polar = match &polar {
                Some(p) => {
                    let b = std::fs::read(p).with_context(|| format!("reading {}", p.display()))?;
                    inputs.push(InputFile::new(&p.display().to_string(), &b));
                    Some(read_polar(p)?)
                }
                None => None,
            };
            let mut settings = DynamicFitSettings {
                starts,
                seed,
                ..Default::default()
            };
            settings.free = free
                .iter()
                .map(|n| {
                    parameter_index(n.trim()).with_context(|| {
                        format!(
                            "--free: unknown parameter `{n}` (known: {})",
                            PARAMETER_NAMES.join(", ")
                        )
                    })
                })
                .collect::<Result<_>>()?;
            if let Some(w) = weights {
                settings.harmonic_weights = [w[0], w[1], w[2], w[3], w[4]];
            }
            for item in &regularize {
                let (n, l) = item
                    .split_once('=')
                    .with_context(|| format!("--regularize: `{item}` is not NAME=LAMBDA"))?;
                let i = parameter_index(n.trim())
                    .with_context(|| format!("--regularize: unknown parameter `{n}`"))?;
                let l: f64 = l
                    .trim()
                    .parse()
                    .with_context(|| format!("--regularize: `{l}` is not a number"))?;
                settings.regularization.push((i, l));
            }
            let name = name.unwrap_or_else(|| {
                out.file_stem()
                    .map_or("refit".into(), |s| s.to_string_lossy().into_owned())
            });
            let result = refit(&prior, &cases, polar.as_ref(), &settings, &name, &inputs)?;
            write_atomically(&out, result.table.to_toml_string().as_bytes(), force)
                .with_context(|| format!("writing {}", out.display()))?;
            eprintln!("wrote {}", out.display());
            emit(
                &report::fit::fit_summary_table(&result),
                &Output {
                    format,
                    out: None,
                    force: false,
                },
            )
        }
        Command::Synth {
            fit,
            alpha0_deg,
            alphav_deg,
            k,
            cycles,
            samples_per_cycle,
            noise,
            jitter,
            seed,
            layout,
            semichord_m,
            speed_mps,
            output,
        } => {
            let fit = load_fit(fit.as_deref())?;
            let osc = PitchOscillation::from_degrees(alpha0_deg, alphav_deg, k)?;
            let layout = match layout {
                Layout::Phase => SynthLayout::Phase,
                Layout::Traced => SynthLayout::Traced,
                Layout::Time => match (semichord_m, speed_mps) {
                    (Some(semichord_m), Some(speed_mps)) => SynthLayout::Time {
                        semichord_m,
                        speed_mps,
                    },
                    _ => bail!("--layout time needs --semichord-m and --speed-mps"),
                },
            };
            let settings = SynthSettings {
                layout,
                cycles,
                samples_per_cycle,
                noise,
                jitter,
                seed,
            };
            let samples = synthesize(&fit.model(), &osc, &settings)?;
            emit(&report::model::synth_table(&samples, layout), &output)
        }
        Command::Pipeline {
            loops,
            polar,
            wing,
            prior,
            out_dir,
            force,
        } => {
            use stallfit::pipeline::{bundled_manifest, run, PipelineSettings};
            let started = std::time::Instant::now();
            let loops = if loops.is_empty() {
                vec![bundled_manifest()]
            } else {
                loops
            };
            let mut settings = PipelineSettings {
                polar,
                ..PipelineSettings::default()
            };
            if let Some(p) = &wing {
                settings.wing = Wing::from_path(p)?;
                settings.wing_source = p.display().to_string();
            }
            if let Some(p) = &prior {
                settings.prior = FitTable::from_path(p)?;
                settings.prior_source = p.display().to_string();
            }
            let total = 7;
            let mut stage = 0;
            let mut progress = |what: &str| {
                stage += 1;
                eprintln!("[{stage}/{total}] {what}");
            };
            let report = run(&loops, &settings, &out_dir, force, &mut progress)?;
            let fit = report.refit.table.model();
            let cases = {
                let mut l: Vec<&str> = report.cases.iter().map(|c| c.label.as_str()).collect();
                l.dedup();
                l.len()
            };
            println!("report: {}", out_dir.join("index.md").display());
            println!(
                "fit: {} cases; lift stall angle {:.2} deg, post-stall slope {:.3} /rad",
                cases,
                fit.lift.static_curve.stall_angle_rad.to_degrees(),
                fit.lift.static_curve.post_stall_slope_per_rad
            );
            for f in [&report.refit.lift, &report.refit.moment]
                .into_iter()
                .flatten()
            {
                println!(
                    "  {}: rms residual {:.4} -> {:.4}",
                    f.coefficient, f.rms_before, f.rms_after
                );
            }
            for l in &report.linear {
                println!(
                    "linear flutter ({}): {:.2} m/s, {:.2} Hz; divergence {:.2} m/s",
                    l.method, l.flutter.speed_mps, l.flutter.frequency_hz, l.divergence_speed_mps
                );
            }
            if let (Some(first), Some(last)) = (report.boundary.first(), report.boundary.last()) {
                println!(
                    "stall-flutter boundary: {:.2} m/s {:.2} Hz at {:.0} deg ... {:.2} m/s {:.2} Hz at {:.0} deg",
                    first.1.point.speed_mps,
                    first.1.point.frequency_hz,
                    first.0.to_degrees(),
                    last.1.point.speed_mps,
                    last.1.point.frequency_hz,
                    last.0.to_degrees()
                );
            }
            for n in &report.notes {
                println!("not computed: {n}");
            }
            println!(
                "{} files in {:.2} s",
                report.files.len(),
                started.elapsed().as_secs_f64()
            );
            Ok(())
        }
        Command::Simulate {
            model,
            root_angle_deg,
            speed_mps,
            cycles,
            r_mode,
            start,
            disturbance_deg,
            history,
            figure,
            output,
        } => {
            use stallfit::flutter::simulate::{simulate_wing, SimulationSettings, Start};
            use stallfit::flutter::time_domain::RMode;
            let (wing, fit) = model.load()?;
            let root = root_angle_deg.to_radians();
            let start = match start {
                StartArg::Rest => Start::Rest { disturbance_deg },
                StartArg::Balance => Start::Balance(
                    stallfit::flutter::branches::limit_cycle_at_speed(
                        &wing,
                        fit.model(),
                        root,
                        speed_mps,
                        20.0,
                        &Default::default(),
                    )?
                    .point,
                ),
            };
            let settings = SimulationSettings {
                r_mode: match r_mode {
                    RModeArg::Frozen => RMode::Frozen,
                    RModeArg::Instantaneous => RMode::Instantaneous,
                },
                max_cycles: cycles,
                ..SimulationSettings::default()
            };
            let mut writer = history
                .as_deref()
                .map(|p| report::simulation::HistoryWriter::create(p, output.force))
                .transpose()?;
            let mut kept = Vec::new();
            let keep = figure.is_some();
            let mut sink = |h: &stallfit::flutter::simulate::HistorySample| {
                if let Some(w) = writer.as_mut() {
                    w.push(h);
                }
                if keep {
                    kept.push(*h);
                }
            };
            let wants_history = history.is_some() || keep;
            let result = simulate_wing(
                &wing,
                fit.model(),
                root,
                speed_mps,
                start,
                &settings,
                if wants_history { Some(&mut sink) } else { None },
            )?;
            if let Some(w) = writer {
                w.finish()?;
            }
            if let Some(path) = &figure {
                let svg = report::simulation::simulation_figure(&kept, &result)?;
                write_atomically(path, svg.as_bytes(), output.force)?;
            }
            eprintln!(
                "{}: {} after {:.3} s ({} cycles, {} steps)",
                result.start,
                result.settlement.name(),
                result.time_end_s,
                result.cycles,
                result.stats.accepted
            );
            emit(&report::simulation::simulation_table(&[result]), &output)
        }
        Command::Flutter {
            analysis:
                FlutterCommand::Lco {
                    wing,
                    fit,
                    root_angle_deg,
                    max_amplitude_deg,
                    step_deg,
                    output,
                },
        } => {
            let wing = load_wing(wing.as_deref())?;
            let fit = load_fit(fit.as_deref())?;
            let points = stallfit::flutter::branches::limit_cycle_branch(
                &wing,
                fit.model(),
                root_angle_deg.to_radians(),
                max_amplitude_deg,
                step_deg,
                &Default::default(),
            )?;
            emit(&report::tables::lco_table(&points), &output)
        }
        Command::Flutter {
            analysis:
                FlutterCommand::Boundary {
                    wing,
                    fit,
                    root_angles_deg,
                    amplitude_deg,
                    output,
                },
        } => {
            let wing = load_wing(wing.as_deref())?;
            let fit = load_fit(fit.as_deref())?;
            let angles: Vec<f64> = parse_range(&root_angles_deg, "--root-angles-deg")?
                .into_iter()
                .map(f64::to_radians)
                .collect();
            let results = stallfit::flutter::branches::flutter_boundary(
                &wing,
                fit.model(),
                &angles,
                amplitude_deg,
                &Default::default(),
            );
            let mut points = Vec::new();
            for (r, p) in results {
                match p {
                    Ok(p) => points.push((r, p)),
                    Err(e) => eprintln!("root angle {:.2} deg: {e}", r.to_degrees()),
                }
            }
            if points.is_empty() {
                bail!("no boundary point was found");
            }
            emit(&report::tables::boundary_table(&points), &output)
        }
        Command::Flutter {
            analysis:
                FlutterCommand::Statics {
                    wing,
                    fit,
                    root_angle_deg,
                    speeds_mps,
                    output,
                },
        } => {
            let wing = load_wing(wing.as_deref())?;
            let fit = load_fit(fit.as_deref())?;
            let speeds = parse_range(&speeds_mps, "--speeds-mps")?;
            let points = stallfit::flutter::branches::statics(
                &wing,
                fit.model(),
                root_angle_deg.to_radians(),
                &speeds,
            )?;
            emit(&report::tables::statics_table(&points), &output)
        }
        Command::Flutter {
            analysis:
                FlutterCommand::Linear {
                    wing,
                    theodorsen,
                    max_speed_mps,
                    output,
                },
        } => {
            let wing = load_wing(wing.as_deref())?;
            let settings = LinearSettings {
                max_speed_mps,
                ..Default::default()
            };
            let rows = linear_flutter_table(&wing, theodorsen.model(), &settings)?;
            emit(&report::tables::table1_table(&rows), &output)
        }
        Command::Figures {
            out,
            wing,
            fit,
            force,
        } => {
            let wing = load_wing(wing.as_deref())?;
            let fit = load_fit(fit.as_deref())?;
            std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
            let single = TheodorsenModel::THESIS_SINGLE_LAG;
            let figures = [
                (
                    "fig07_pade_root_locus.svg",
                    report::figures::figure7_root_locus(&wing, 30.0)?,
                ),
                (
                    "fig08_ug_typical.svg",
                    report::figures::figure_ug(&wing, SectionModel::Typical, single, 30.0)?,
                ),
                (
                    "fig09_ug_spanwise.svg",
                    report::figures::figure_ug(&wing, SectionModel::Spanwise, single, 30.0)?,
                ),
            ];
            let mut figures: Vec<(String, String)> = figures
                .into_iter()
                .map(|(n, s)| (n.to_string(), s))
                .collect();
            figures.extend(report::figures::figures_10_to_12(&wing, fit.model())?);
            for (name, svg) in figures {
                let path = out.join(name);
                write_atomically(&path, svg.as_bytes(), force)
                    .with_context(|| format!("writing {}", path.display()))?;
                eprintln!("wrote {}", path.display());
            }
            Ok(())
        }
        Command::Tables {
            number,
            fit,
            wing,
            output,
        } => {
            let fit = load_fit(fit.as_deref())?;
            let table = match number.as_str() {
                "1" => {
                    let wing = load_wing(wing.as_deref())?;
                    let settings = LinearSettings::default();
                    let mut rows =
                        linear_flutter_table(&wing, TheodorsenModel::THESIS_SINGLE_LAG, &settings)?;
                    // The HBM row: eqs 3.144-3.149 with no stall at θR = 0, with the fit's
                    // linear coefficients.
                    rows.push(stallfit::flutter::harmonic_balance::hbm_table1_row(
                        &wing,
                        fit.model(),
                    )?);
                    rows.extend(linear_flutter_table(
                        &wing,
                        TheodorsenModel::Exact,
                        &settings,
                    )?);
                    report::tables::table1_table(&rows)
                }
                "3" => report::tables::table3_table(),
                "5" => report::tables::table5_table(&fit),
                "6" => report::tables::table6_table(),
                _ => report::tables::table7_table(&fit),
            };
            emit(&table, &output)
        }
    }
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
