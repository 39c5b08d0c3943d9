//! The `stallfit` command line: parses arguments, calls the library, prints.

use anyhow::{bail, Context, Result};
use clap::{Args, Parser, Subcommand, ValueEnum};
use stallfit::aero::{FitTable, PitchOscillation};
use stallfit::report::{self, write_atomically, OutputFormat, Table};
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

#[derive(Subcommand)]
enum Command {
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
        #[arg(value_parser = ["5", "6", "7"])]
        number: String,
        /// Fit file (TOML) for Tables 5 and 7; the published Table 5 set when omitted.
        #[arg(long)]
        fit: Option<PathBuf>,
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
        Command::Tables {
            number,
            fit,
            output,
        } => {
            let fit = load_fit(fit.as_deref())?;
            let table = match number.as_str() {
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
