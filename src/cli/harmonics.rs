//! `stallfit harmonics`: Fourier harmonics of measured loops.

use super::io::*;
use anyhow::Result;
use clap::Args;
use stallfit::report;
use stallfit::signal::extract::{extract_harmonics, ExtractionSettings};
use stallfit::signal::ingest::InputFormat;
use std::path::{Path, PathBuf};

/// Arguments of `stallfit harmonics`.
#[derive(Args)]
pub struct HarmonicsArgs {
    /// Loop files: delimited text with a header (phase_deg, cycle_angle_rad, time_s or none;
    /// alpha_deg; cl, cm, cn...), or Glasgow database runs (RUN_coeffs.dat, RUN.dat beside).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Mean angle of the motion, degrees (else from the alpha column).
    #[arg(long, allow_hyphen_values = true)]
    pub alpha0_deg: Option<f64>,
    /// Amplitude of the motion, degrees (else from the alpha column).
    #[arg(long, allow_hyphen_values = true)]
    pub alphav_deg: Option<f64>,
    /// Coefficient columns to analyse, comma-separated (default: all of cl, cm, cn, cd, cc, ct).
    #[arg(long, value_delimiter = ',')]
    pub column: Vec<String>,
    /// Number of harmonics.
    #[arg(long, default_value_t = 2)]
    pub harmonics: usize,
    /// Reduced frequency of the records, when known.
    #[arg(long, allow_negative_numbers = true)]
    pub k: Option<f64>,
    /// Semi-chord b in metres (with --speed-mps: k from a time history's frequency).
    #[arg(long, allow_negative_numbers = true)]
    pub semichord_m: Option<f64>,
    /// Flow speed U in m/s.
    #[arg(long, allow_negative_numbers = true)]
    pub speed_mps: Option<f64>,
    /// Reader of the files: auto (from the content), delimited, or glasgow.
    #[arg(long, default_value = "auto", value_parser = parse_input_format)]
    pub input_format: InputFormat,
    #[command(flatten)]
    pub output: Output,
}

/// Parses `--input-format`.
pub fn parse_input_format(s: &str) -> Result<InputFormat, String> {
    InputFormat::parse(s).ok_or_else(|| format!("`{s}`: expected auto, delimited or glasgow"))
}

/// Runs `stallfit harmonics`.
pub fn run(args: HarmonicsArgs) -> Result<()> {
    if let Some(k) = args.k {
        if !(k.is_finite() && k > 0.0) {
            anyhow::bail!("parameter `k` = {k}: the reduced frequency must be positive");
        }
    }
    let settings = ExtractionSettings {
        harmonics: args.harmonics,
        coefficients: args.column,
        alpha0_rad: args.alpha0_deg.map(f64::to_radians),
        alphav_rad: args.alphav_deg.map(f64::to_radians),
        semichord_m: args.semichord_m,
        speed_mps: args.speed_mps,
        input_format: args.input_format,
        ..Default::default()
    };
    let results = args
        .files
        .iter()
        .map(|f| extract_harmonics(f, &settings))
        .collect::<Result<Vec<_>, _>>()?;
    if let Some(k) = args.k {
        for r in &results {
            r.check_reduced_frequency(k)?;
        }
    }
    let inputs: Vec<&Path> = args.files.iter().map(PathBuf::as_path).collect();
    emit(
        &report::harmonics::harmonics_table(&results, args.k),
        &args.output,
        &inputs,
    )
}
