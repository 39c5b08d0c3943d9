//! A manifest from database runs: the measured motion, reduced frequency and flow of every
//! run in some folders or files, as the rows `stallfit pipeline` reads (`stallfit manifest`).

use super::manifest::LoopSpec;
use crate::error::{Error, Result};
use crate::report::{Cell, Table};
use crate::signal::extract::{extract_harmonics, ExtractionSettings};
use std::path::{Path, PathBuf};

/// What a scan found: a manifest row per accepted run, and the runs refused with the reason.
#[derive(Debug)]
pub struct ManifestScan {
    /// One row per accepted file (its case label the run's name).
    pub rows: Vec<LoopSpec>,
    /// Files refused, each with the error that refused it.
    pub refused: Vec<(PathBuf, Error)>,
}

/// The loop files of a folder: its Glasgow coefficient files (`*_coeffs.dat`) when it has
/// any, else its `.csv` files; sorted by name.
pub fn loop_files_in(dir: &Path) -> Result<Vec<PathBuf>> {
    let entries = std::fs::read_dir(dir).map_err(|source| Error::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut files: Vec<PathBuf> = Vec::new();
    for e in entries {
        let e = e.map_err(|source| Error::Io {
            path: dir.to_path_buf(),
            source,
        })?;
        if e.path().is_file() {
            files.push(e.path());
        }
    }
    files.sort();
    let named = |suffix: &str| -> Vec<PathBuf> {
        files
            .iter()
            .filter(|p| p.to_string_lossy().ends_with(suffix))
            .cloned()
            .collect()
    };
    let glasgow = named("_coeffs.dat");
    Ok(if glasgow.is_empty() {
        named(".csv")
    } else {
        glasgow
    })
}

/// The case label of a run file: a Glasgow run's number (`11012212_coeffs.dat` is
/// `11012212`), else the file's stem.
pub fn case_label(path: &Path) -> String {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    if let Some(run) = name.strip_suffix("_coeffs.dat") {
        return run.to_string();
    }
    path.file_stem()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or(name)
}

/// Reads every run of `inputs` (folders are searched with [`loop_files_in`]) and measures its
/// motion from its α column, its reduced frequency and flow from its record (a Glasgow run's
/// `RUN.dat`); a folder of traced frames (with a `frames.csv`) gives its frames' phase files
/// with the motion, k and Mach number of its frame table ([`super::traced`]). A file without an α column or a reduced frequency, or one the readers refuse
/// (a corrupt record), is listed in [`ManifestScan::refused`] with the reason.
pub fn scan_runs(inputs: &[PathBuf]) -> Result<ManifestScan> {
    let mut scan = ManifestScan {
        rows: Vec::new(),
        refused: Vec::new(),
    };
    let mut files = Vec::new();
    for input in inputs {
        if input.is_dir() {
            match super::traced::traced_rows(input)? {
                Some(rows) => scan.rows.extend(rows),
                None => files.extend(loop_files_in(input)?),
            }
        } else {
            files.push(input.clone());
        }
    }
    let settings = ExtractionSettings::default();
    for file in files {
        let h = match extract_harmonics(&file, &settings) {
            Ok(h) => h,
            Err(e) => {
                scan.refused.push((file, e));
                continue;
            }
        };
        let missing = |what: &str| Error::Data {
            path: file.clone(),
            line: 1,
            column: None,
            message: format!("{what}: write its manifest row by hand"),
        };
        let (Some(a0), Some(av)) = (h.alpha0_rad, h.alphav_rad) else {
            scan.refused.push((
                file.clone(),
                missing("no alpha column, so the motion cannot be measured"),
            ));
            continue;
        };
        let Some(k) = h.reduced_frequency else {
            scan.refused.push((
                file.clone(),
                missing("no reduced frequency (no run record beside it)"),
            ));
            continue;
        };
        scan.rows.push(LoopSpec {
            case: case_label(&file),
            file: file.clone(),
            alpha0_rad: a0,
            alphav_rad: av,
            reduced_frequency: Some(k),
            semichord_m: None,
            speed_mps: None,
            mach: h.flow.mach,
            reynolds: h.flow.reynolds,
            manifest: PathBuf::new(),
            line: 0,
        });
    }
    Ok(scan)
}

/// The file as a manifest in `folder` names it: relative to the folder (with `..` where it
/// lies outside it), so that the manifest and its runs can be moved together; absolute only
/// where no relative path exists (an unresolvable folder).
fn as_named_from(file: &Path, folder: Option<&Path>) -> String {
    let Some(folder) = folder else {
        return file.display().to_string();
    };
    let canon = |p: &Path| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
    let (f, d) = (canon(file), canon(folder));
    match pathdiff::diff_paths(&f, &d) {
        Some(rel) if f.is_absolute() == d.is_absolute() => rel.display().to_string(),
        _ => f.display().to_string(),
    }
}

/// The rows as a manifest table: `case,file,alpha0_deg,alphav_deg,k,mach,reynolds`, with
/// file names relative to `folder` (the manifest's own folder); as given when `folder` is
/// `None` (a manifest printed to standard output, read from the working folder).
pub fn manifest_table(rows: &[LoopSpec], folder: Option<&Path>) -> Table {
    let mut t = Table::new(&[
        "case",
        "file",
        "alpha0_deg",
        "alphav_deg",
        "k",
        "mach",
        "reynolds",
    ]);
    t.digits = 6;
    for r in rows {
        t.push(vec![
            Cell::from(r.case.clone()),
            Cell::from(as_named_from(&r.file, folder)),
            r.alpha0_rad.to_degrees().into(),
            r.alphav_rad.to_degrees().into(),
            r.reduced_frequency.into(),
            r.mach.into(),
            r.reynolds.into(),
        ]);
    }
    t
}
