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
    /// alpha_deg; cl, cm, cn...), Glasgow database runs (RUN_coeffs.dat, RUN.dat beside), or
    /// manifests (case,file,alpha0_deg,alphav_deg,k: each row's loop with the row's motion).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Leave out a file that cannot be read, naming it and the reason on stderr, instead of
    /// stopping at it.
    #[arg(long)]
    pub keep_going: bool,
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
        coefficients: args.column.clone(),
        alpha0_rad: args.alpha0_deg.map(f64::to_radians),
        alphav_rad: args.alphav_deg.map(f64::to_radians),
        semichord_m: args.semichord_m,
        speed_mps: args.speed_mps,
        input_format: args.input_format,
        ..Default::default()
    };
    let mut results = Vec::new();
    let mut left_out = 0usize;
    for file in &args.files {
        match harmonics_of_input(file, &settings, &args) {
            Ok(found) => results.extend(found),
            Err(e) if args.keep_going => {
                eprintln!("left out {}: {e}", file.display());
                left_out += 1;
            }
            Err(e) => return Err(e),
        }
    }
    if left_out > 0 {
        if results.is_empty() {
            anyhow::bail!("none of the {left_out} input(s) could be read (above)");
        }
        eprintln!(
            "harmonics: {} record(s); {left_out} input(s) left out (above)",
            results.len()
        );
    }
    let inputs: Vec<&Path> = args.files.iter().map(PathBuf::as_path).collect();
    emit(
        &report::harmonics::harmonics_table(&results, args.k),
        &args.output,
        &inputs,
    )
}

/// The harmonics of one input: a loop file (with the command line's motion and `k`), or every
/// loop of a manifest (each with its row's motion and `k`; the motion flags then conflict).
fn harmonics_of_input(
    file: &Path,
    settings: &ExtractionSettings,
    args: &HarmonicsArgs,
) -> Result<Vec<stallfit::signal::extract::LoopHarmonics>> {
    if !stallfit::pipeline::manifest::is_manifest(file) {
        let h = extract_harmonics(file, settings)?;
        if let Some(k) = args.k {
            h.check_reduced_frequency(k)?;
        }
        return Ok(vec![h]);
    }
    let given = [
        ("--alpha0-deg", args.alpha0_deg.is_some()),
        ("--alphav-deg", args.alphav_deg.is_some()),
        ("--k", args.k.is_some()),
        ("--semichord-m", args.semichord_m.is_some()),
        ("--speed-mps", args.speed_mps.is_some()),
    ];
    if let Some((flag, _)) = given.iter().find(|(_, g)| *g) {
        anyhow::bail!(
            "{flag}: {} is a manifest, whose rows give each loop's motion; the flag would have no effect",
            file.display()
        );
    }
    let specs = stallfit::pipeline::read_manifest(file)?;
    let mut out = Vec::with_capacity(specs.len());
    for spec in &specs {
        match stallfit::pipeline::loop_harmonics_of(spec, settings) {
            Ok(h) => out.push(h),
            Err(e) if args.keep_going => eprintln!("left out {}: {e}", spec.file.display()),
            Err(e) => return Err(e.into()),
        }
    }
    Ok(out)
}
