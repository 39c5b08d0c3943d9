//! `stallfit simulate`.

use super::io::*;
use anyhow::Result;
use clap::Args;
use stallfit::report::{self, check_file_target, write_atomically};
use std::path::{Path, PathBuf};

/// Arguments of `stallfit simulate`.
#[derive(Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub model: WingAndFit,
    /// Root angle of attack, degrees.
    #[arg(long, allow_hyphen_values = true)]
    pub root_angle_deg: f64,
    /// Flow speed, m/s.
    #[arg(long, allow_negative_numbers = true)]
    pub speed_mps: f64,
    /// Length of the run at most, in torsion periods (stops earlier once settled).
    #[arg(long, allow_negative_numbers = true, default_value_t = 400.0)]
    pub cycles: f64,
    /// Where the r-coefficients are evaluated: at the cycle-mean deviation (the model
    /// the harmonic balance solves) or at the instantaneous deviation (default: the fit
    /// file's `r_mode`, frozen for the thesis's sets).
    #[arg(long, value_enum)]
    pub r_mode: Option<RModeArg>,
    /// Start at rest on the static equilibrium (disturbed), or on the harmonic-balance
    /// limit cycle at this speed.
    #[arg(long, value_enum, default_value = "rest")]
    pub start: StartArg,
    /// Disturbance of the stall-station angle for `--start rest`, degrees (1 by default).
    #[arg(long, allow_hyphen_values = true)]
    pub disturbance_deg: Option<f64>,
    /// Write the time history (CSV) to this file.
    #[arg(long)]
    pub history: Option<PathBuf>,
    /// Write the history and phase portrait (SVG) to this file.
    #[arg(long)]
    pub figure: Option<PathBuf>,
    #[command(flatten)]
    pub output: Output,
}

/// Each output file checked as a target: none is an input, none is named twice.
fn check_targets(
    targets: &[&Option<PathBuf>],
    force: bool,
    inputs: &[&std::path::Path],
) -> Result<()> {
    let targets: Vec<&PathBuf> = targets.iter().filter_map(|t| t.as_ref()).collect();
    for (i, p) in targets.iter().enumerate() {
        check_file_target(p, force, inputs)?;
        if targets[..i].iter().any(|q| same_file(q, p)) {
            anyhow::bail!(
                "{} is named for two outputs (--history, --figure, --out): each needs a file of its own",
                p.display()
            );
        }
    }
    Ok(())
}

/// The simulation's start: at rest on the static equilibrium, disturbed, or on the
/// harmonic-balance cycle at this speed.
fn start_of(
    start: StartArg,
    disturbance_deg: Option<f64>,
    wing: &stallfit::structure::Wing,
    fit: &stallfit::aero::FitTable,
    root_rad: f64,
    speed_mps: f64,
) -> Result<stallfit::flutter::simulate::Start> {
    use stallfit::flutter::simulate::Start;
    Ok(match start {
        StartArg::Rest => Start::Rest {
            disturbance_rad: disturbance_deg.unwrap_or(1.0).to_radians(),
        },
        StartArg::Balance if disturbance_deg.is_some() => anyhow::bail!(
            "--disturbance-deg disturbs the static equilibrium of --start rest; --start balance starts on the limit cycle and takes none"
        ),
        StartArg::Balance => Start::Balance(
            stallfit::flutter::branches::limit_cycle_at_speed(
                wing,
                fit.model(),
                root_rad,
                speed_mps,
                20f64.to_radians(),
                &Default::default(),
            )?
            .point,
        ),
    })
}

/// How the run ended, on stderr: the settled state, and why there is no amplitude when the
/// motion left the amplitude limit.
fn say_how_it_ended(
    result: &stallfit::flutter::simulate::SimulationResult,
    settings: &stallfit::flutter::simulate::SimulationSettings,
) {
    if result.settlement == stallfit::flutter::simulate::Settlement::Diverged {
        eprintln!(
            "{}: the stall-station angle left the {} deg amplitude limit after {:.3} s, before a cycle could be measured (static divergence, or flutter far past its onset): no amplitude or frequency",
            result.start,
            settings.max_amplitude_deg,
            result.time_end_s
        );
    }
    eprintln!(
        "{}: {} after {:.3} s ({} cycles, {} steps)",
        result.start,
        result.settlement.name(),
        result.time_end_s,
        result.cycles,
        result.stats.accepted
    );
}

/// Runs `stallfit simulate`.
pub fn run(args: SimulateArgs) -> Result<()> {
    let SimulateArgs {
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
    } = args;
    use stallfit::flutter::simulate::{simulate_wing, SimulationSettings};
    let (wing, fit) =
        model.load("the run's air loads are those at the Mach number of --speed-mps")?;
    let fit = fit.at_mach(speed_mps / wing.speed_of_sound());
    let inputs = model.paths();
    check_targets(&[&history, &figure, &output.out], output.force, &inputs)?;
    let root = root_angle_deg.to_radians();
    let start = start_of(start, disturbance_deg, &wing, &fit, root, speed_mps)?;
    let settings = SimulationSettings {
        r_mode: r_mode.map_or(fit.r_mode, Into::into),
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
    say_how_it_ended(&result, &settings);
    emit(
        &report::simulation::simulation_table(&[result]),
        &output,
        &inputs,
    )
}

/// Whether two output paths name the same file: the same file name in the same folder
/// (`h.csv` and `./h.csv` alike), whether or not it exists yet.
fn same_file(a: &Path, b: &Path) -> bool {
    let resolved = |p: &Path| {
        let folder = p
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        std::fs::canonicalize(folder)
            .ok()
            .map(|d| d.join(p.file_name().unwrap_or_default()))
    };
    a == b || resolved(a).is_some_and(|x| Some(x) == resolved(b))
}
