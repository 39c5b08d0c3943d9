//! `stallfit manifest`: the manifest of a set of database runs.

use super::io::*;
use anyhow::Result;
use clap::Args;
use stallfit::pipeline::scan::{manifest_table, scan_runs};
use std::path::{Path, PathBuf};

/// Arguments of `stallfit manifest`.
#[derive(Args)]
pub struct ManifestArgs {
    /// Folders of runs (their `*_coeffs.dat` Glasgow runs, else their `.csv` files) or run
    /// files.
    #[arg(required = true)]
    pub inputs: Vec<PathBuf>,
    #[command(flatten)]
    pub output: Output,
}

/// Runs `stallfit manifest`: one row per run with its measured motion, k, Mach and Reynolds
/// numbers; runs the readers refuse are named on stderr and left out.
pub fn run(args: ManifestArgs) -> Result<()> {
    let scan = scan_runs(&args.inputs)?;
    let total = scan.rows.len() + scan.refused.len();
    for (file, e) in &scan.refused {
        eprintln!("left out {}: {e}", file.display());
    }
    if scan.rows.is_empty() {
        anyhow::bail!("no run of the {total} file(s) could be read as a pitch oscillation");
    }
    if !scan.refused.is_empty() {
        eprintln!(
            "manifest: {} of {total} runs; {} left out (above)",
            scan.rows.len(),
            scan.refused.len()
        );
    }
    let folder = args.output.out.as_deref().map(|p| {
        p.parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."))
    });
    let inputs: Vec<&Path> = scan.rows.iter().map(|r| r.file.as_path()).collect();
    emit(&manifest_table(&scan.rows, folder), &args.output, &inputs)
}
