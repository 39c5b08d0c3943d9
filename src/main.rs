//! The `stallfit` command line: parses arguments, calls the library, prints.

use anyhow::{bail, Result};
use clap::Parser;
use stallfit::aero::theodorsen::TheodorsenModel;
use stallfit::aero::{synthesize, PitchOscillation, SynthLayout, SynthSettings};
use stallfit::flutter::{linear_flutter_table, LinearSettings, SectionModel};
use stallfit::report;
use stallfit::signal::extract::{extract_harmonics, ExtractionSettings};
use std::process::ExitCode;

mod cli;
use cli::args::*;
use cli::io::*;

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
            let fit_path = fit;
            let fit = load_fit(fit_path.as_deref())?;
            let osc = PitchOscillation::from_degrees(alpha0_deg, alphav_deg, k)?;
            let table = match loop_points {
                Some(0) => bail!("--loop must be at least 1"),
                Some(n) if n > report::model::MAX_LOOP_POINTS => bail!(
                    "--loop {n}: at most {} points",
                    report::model::MAX_LOOP_POINTS
                ),
                Some(n) => report::model::model_loop_table(&fit, &osc, n),
                None => report::model::model_harmonics_table(&fit, &osc),
            };
            emit(&table, &output, &paths([&fit_path]))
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
            if let Some(k) = k {
                for r in &results {
                    r.check_reduced_frequency(k)?;
                }
            }
            let inputs: Vec<&std::path::Path> = files.iter().map(|f| f.as_path()).collect();
            emit(
                &report::harmonics::harmonics_table(&results, k),
                &output,
                &inputs,
            )
        }
        Command::Fit(args) => cli::fit::run(args),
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
            let fit_path = fit;
            let fit = load_fit(fit_path.as_deref())?;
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
                cycles: cycles.unwrap_or(if layout == SynthLayout::Traced { 1 } else { 3 }),
                samples_per_cycle,
                noise,
                jitter,
                seed,
            };
            let samples = synthesize(&fit.model(), &osc, &settings)?;
            emit(
                &report::model::synth_table(&samples, layout),
                &output,
                &paths([&fit_path]),
            )
        }
        Command::Pipeline(args) => cli::pipeline::run(args),
        Command::Simulate(args) => cli::simulate::run(args),
        Command::Flutter {
            analysis:
                FlutterCommand::Lco {
                    wing,
                    fit,
                    root_angle_deg,
                    max_amplitude_deg,
                    step_deg,
                    family,
                    output,
                },
        } => {
            let (wing_path, fit_path) = (wing, fit);
            let wing = load_wing(wing_path.as_deref())?;
            let fit = load_fit(fit_path.as_deref())?;
            let points = stallfit::flutter::branches::limit_cycle_branch_of(
                &wing,
                fit.model(),
                root_angle_deg.to_radians(),
                max_amplitude_deg,
                step_deg,
                family.family(),
                &Default::default(),
            )?;
            emit(
                &report::tables::lco_table(&points),
                &output,
                &paths([&wing_path, &fit_path]),
            )
        }
        Command::Flutter {
            analysis:
                FlutterCommand::Boundary {
                    wing,
                    fit,
                    root_angles_deg,
                    amplitude_deg,
                    family,
                    continuation,
                    output,
                },
        } => {
            let (wing_path, fit_path) = (wing, fit);
            let wing = load_wing(wing_path.as_deref())?;
            let fit = load_fit(fit_path.as_deref())?;
            // Checked once here, not once per root angle.
            stallfit::aero::check_amplitude_deg("amplitude_deg", amplitude_deg)?;
            let angles: Vec<f64> = parse_range(&root_angles_deg, "--root-angles-deg")?
                .into_iter()
                .map(|d| stallfit::aero::check_angle_deg("root_angles_deg", d).map(f64::to_radians))
                .collect::<Result<_, _>>()?;
            let mut points = Vec::new();
            if continuation {
                let (from, to) = (angles[0], angles[angles.len() - 1]);
                let step = if angles.len() > 1 {
                    angles[1] - angles[0]
                } else {
                    1f64.to_radians()
                };
                for family in family.families() {
                    let (branch, end) = stallfit::flutter::branches::root_angle_branch(
                        &wing,
                        fit.model(),
                        amplitude_deg,
                        stallfit::flutter::branches::RootAngleGrid {
                            from_rad: from,
                            to_rad: to,
                            step_rad: step,
                        },
                        family,
                        &Default::default(),
                    )?;
                    if let Some(e) = end {
                        eprintln!("{} family: {e}", family.name());
                    }
                    points.extend(branch.into_iter().map(|p| (p.root_angle_rad, p.cycle)));
                }
                return emit(
                    &report::tables::boundary_table(&points),
                    &output,
                    &paths([&wing_path, &fit_path]),
                );
            }
            let families = family.families();
            let bar =
                cli::progress::Progress::new((angles.len() * families.len()) as u64, "root angles");
            for family in families {
                let results = stallfit::flutter::branches::flutter_boundary_observed(
                    &wing,
                    fit.model(),
                    &angles,
                    amplitude_deg,
                    family,
                    &Default::default(),
                    &|_, _| bar.tick(),
                );
                for (r, p) in results {
                    match p {
                        Ok(p) => points.push((r, p)),
                        Err(e) => {
                            bar.println(&format!("root angle {:.2} deg: {e}", r.to_degrees()))
                        }
                    }
                }
            }
            bar.finish();
            if points.is_empty() {
                bail!("no boundary point was found");
            }
            emit(
                &report::tables::boundary_table(&points),
                &output,
                &paths([&wing_path, &fit_path]),
            )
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
            let (wing_path, fit_path) = (wing, fit);
            let wing = load_wing(wing_path.as_deref())?;
            let fit = load_fit(fit_path.as_deref())?;
            let speeds = parse_range(&speeds_mps, "--speeds-mps")?;
            let points = stallfit::flutter::branches::statics(
                &wing,
                fit.model(),
                root_angle_deg.to_radians(),
                &speeds,
            )?;
            emit(
                &report::tables::statics_table(&points),
                &output,
                &paths([&wing_path, &fit_path]),
            )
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
            let wing_path = wing;
            let wing = load_wing(wing_path.as_deref())?;
            let settings = LinearSettings {
                max_speed_mps,
                ..Default::default()
            };
            let rows = linear_flutter_table(&wing, theodorsen.model(), &settings)?;
            emit(
                &report::tables::table1_table(&rows, wing.is_chen1993()),
                &output,
                &paths([&wing_path]),
            )
        }
        Command::Figures {
            out,
            wing,
            fit,
            force,
        } => {
            let (wing_path, fit_path) = (wing, fit);
            let wing = load_wing(wing_path.as_deref())?;
            let fit = load_fit(fit_path.as_deref())?;
            let inputs: Vec<std::path::PathBuf> = paths([&wing_path, &fit_path])
                .into_iter()
                .map(|p| p.to_path_buf())
                .collect();
            let mut folder = report::folder::Staging::begin(&out, force, &inputs)?;
            for p in folder.stale_removed() {
                eprintln!(
                    "removed {}, the staging folder of an earlier run that was killed",
                    p.display()
                );
            }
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
            for (name, svg) in &figures {
                folder.write(name, svg.as_bytes())?;
            }
            let written = folder.finish(&out, force, &inputs)?;
            eprintln!("wrote {} figures to {}", written.len(), out.display());
            Ok(())
        }
        Command::Tables {
            number,
            fit,
            wing,
            output,
        } => {
            let (wing_path, fit_path) = (wing, fit);
            let fit = load_fit(fit_path.as_deref())?;
            let table = match number.as_str() {
                "1" => {
                    let wing = load_wing(wing_path.as_deref())?;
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
                    report::tables::table1_table(&rows, wing.is_chen1993())
                }
                "3" => report::tables::table3_table(),
                "5" => report::tables::table5_table(&fit),
                "6" => report::tables::table6_table(),
                _ => report::tables::table7_table(&fit),
            };
            emit(&table, &output, &paths([&wing_path, &fit_path]))
        }
    }
}

/// The error and its causes, once each: a cause whose text its parent already shows (the OS
/// error inside an error that names the file) is not repeated.
fn error_chain(e: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in e.chain() {
        let c = cause.to_string();
        if !text.contains(&c) {
            if !text.is_empty() {
                text += ": ";
            }
            text += &c;
        }
    }
    text
}

/// The paths among optional command inputs.
fn paths<const N: usize>(given: [&Option<std::path::PathBuf>; N]) -> Vec<&std::path::Path> {
    given.into_iter().flatten().map(|p| p.as_path()).collect()
}

fn main() -> ExitCode {
    // SIGINT, SIGTERM and SIGHUP remove the output folders being staged, then end the run as
    // the signal would (128 + SIGINT).
    let _ = ctrlc::set_handler(|| {
        stallfit::report::folder::remove_active_staging();
        std::process::exit(130);
    });
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            if e.downcast_ref::<StdoutError>()
                .is_some_and(StdoutError::is_closed_pipe)
            {
                // The reader went away (`| head`): end quietly, as Unix tools do.
                return ExitCode::SUCCESS;
            }
            eprintln!("error: {}", error_chain(&e));
            ExitCode::FAILURE
        }
    }
}
