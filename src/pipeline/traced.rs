//! Folders of traced frames (the layout of McAlister et al.'s oscillating-airfoil reports as
//! traced: `frames.csv` with each frame's motion, Mach number and k, beside
//! `frame_N_cl_phase.csv` and `frame_N_cm_phase.csv`, one cycle each against the pitch phase):
//! the manifest rows of such a folder, with no hand-written manifest.

use super::manifest::LoopSpec;
use crate::error::{Error, Result};
use crate::signal::Coefficient;
use std::path::{Path, PathBuf};

/// The name of a traced folder's frame table.
pub const FRAMES_FILE: &str = "frames.csv";

/// The manifest rows of a traced folder: one per frame and coefficient whose phase file
/// (`frame_N_C_phase.csv`) is in the folder, with the frame's nominal motion, k and Mach
/// number from `frames.csv` (the report's own, as the traced plots carry no time). `None`
/// when the folder has no `frames.csv`. A frame without a phase file is left out; a row of
/// `frames.csv` that cannot be read is an error naming its line and column.
pub fn traced_rows(dir: &Path) -> Result<Option<Vec<LoopSpec>>> {
    let table = dir.join(FRAMES_FILE);
    if !table.is_file() {
        return Ok(None);
    }
    let text = std::fs::read_to_string(&table).map_err(|source| Error::Io {
        path: table.clone(),
        source,
    })?;
    let (mut reader, headers) = crate::error::csv_with_header(&text, &table)?;
    let column = |name: &str| -> Result<usize> {
        headers
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| Error::Data {
                path: table.clone(),
                line: 1,
                column: Some(name.into()),
                message: format!(
                "a traced folder's frame table needs the columns frame, mach, k, alpha0_deg and \
                 alphav_deg (the header has: {})",
                headers.join(", ")
            ),
            })
    };
    let (frame, mach, k, a0, av) = (
        column("frame")?,
        column("mach")?,
        column("k")?,
        column("alpha0_deg")?,
        column("alphav_deg")?,
    );
    let mut rows = Vec::new();
    for (i, record) in reader.records().enumerate() {
        let line = i as u64 + 2;
        let record =
            record.map_err(|e| crate::error::data_error(&table, line, None, e.to_string()))?;
        let number = |c: usize, name: &str| -> Result<f64> {
            let cell = record.get(c).unwrap_or("").trim();
            cell.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| Error::Data {
                    path: table.clone(),
                    line,
                    column: Some(name.into()),
                    message: format!("`{cell}` is not a number"),
                })
        };
        let name = record.get(frame).unwrap_or("").trim().to_string();
        let motion = (
            number(a0, "alpha0_deg")?.to_radians(),
            number(av, "alphav_deg")?.to_radians(),
            number(k, "k")?,
            number(mach, "mach")?,
        );
        for c in [Coefficient::Cl, Coefficient::Cm] {
            let file = dir.join(format!("frame_{name}_{}_phase.csv", c.name()));
            if file.is_file() {
                rows.push(row(&name, file, motion, &table, line));
            }
        }
    }
    Ok(Some(rows))
}

/// One manifest row of a frame's phase file.
fn row(
    frame: &str,
    file: PathBuf,
    (alpha0_rad, alphav_rad, k, mach): (f64, f64, f64, f64),
    table: &Path,
    line: u64,
) -> LoopSpec {
    LoopSpec {
        case: frame.to_string(),
        file,
        alpha0_rad,
        alphav_rad,
        reduced_frequency: Some(k),
        semichord_m: None,
        speed_mps: None,
        mach: Some(mach),
        reynolds: None,
        manifest: table.to_path_buf(),
        line,
    }
}
