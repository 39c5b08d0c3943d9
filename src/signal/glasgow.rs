//! The run record of a University of Glasgow dynamic-stall database run (`RUN.dat`).
//!
//! Its first line is the run information block: 32 whitespace-separated numbers, of which
//! stallfit reads (1-based) 1 the run number, 2-4 the date (day, month, two-digit year),
//! 7 the motion type (1 = sinusoidal pitch), 8-9 the nominal mean and amplitude (deg),
//! 10 the pitch frequency (Hz), 19 the dynamic pressure (Pa), 20 the Reynolds number,
//! 21 the Mach number, 22 the reduced frequency `k = ω b / U` and 23 the free-stream speed
//! (m/s) (R. B. Green and M. Giuni, "Dynamic stall database R and D 1570-AM-01", University of
//! Glasgow 2017; ../shared/data/glasgow1991/README.md). The lines after it (phase-averaged
//! surface pressures) are not read.

use crate::error::{data_error, Result};
use std::path::{Path, PathBuf};

/// The flow conditions and nominal motion of one Glasgow run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunInfo {
    /// The run record's file.
    pub path: PathBuf,
    /// Run number (field 1).
    pub run: String,
    /// Date of the run, `YYYY-MM-DD` (fields 2-4; two-digit years are 19xx).
    pub date: String,
    /// Nominal mean angle, degrees (field 8; the measured one differs by about 0.4 deg).
    pub nominal_mean_deg: f64,
    /// Nominal amplitude, degrees (field 9).
    pub nominal_amplitude_deg: f64,
    /// Pitch frequency, Hz (field 10).
    pub frequency_hz: f64,
    /// Reynolds number (field 20).
    pub reynolds: f64,
    /// Mach number (field 21).
    pub mach: f64,
    /// Reduced frequency `k = ω b / U` (field 22).
    pub reduced_frequency: f64,
    /// Free-stream speed, m/s (field 23).
    pub speed_mps: f64,
}

/// Fields the run information block must have (the last one read is field 23).
const MIN_FIELDS: usize = 23;

impl RunInfo {
    /// Reads the run record that belongs to a coefficient file `RUN_coeffs.dat`: `RUN.dat`
    /// in the same folder. `None` when the file is not named so; an error naming the record
    /// when it is absent.
    pub fn beside(coefficients: &Path) -> Result<Option<Self>> {
        let Some(name) = coefficients.file_name().and_then(|n| n.to_str()) else {
            return Ok(None);
        };
        let Some(stem) = name.strip_suffix("_coeffs.dat") else {
            return Ok(None);
        };
        let record = coefficients.with_file_name(format!("{stem}.dat"));
        if !record.is_file() {
            return Err(data_error(
                coefficients,
                1,
                None,
                format!(
                    "the run record {} is not beside it: a Glasgow run's coefficient file needs \
                     its record for the oscillation frequency, speed, Mach and Reynolds numbers \
                     (without them its k is unknown); copy the record beside it",
                    record.display()
                ),
            ));
        }
        Self::read(&record).map(Some)
    }

    /// Reads a run record's first line.
    pub fn read(path: &Path) -> Result<Self> {
        use std::io::BufRead;
        let file = std::fs::File::open(path).map_err(|source| crate::error::Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let mut first = String::new();
        std::io::BufReader::new(file)
            .read_line(&mut first)
            .map_err(|_| {
                data_error(
                    path,
                    1,
                    None,
                    "the run information block is not text".into(),
                )
            })?;
        Self::parse(&first, path)
    }

    /// Parses the run information block (the record's first line); `path` names it in errors.
    pub fn parse(line: &str, path: &Path) -> Result<Self> {
        let cells: Vec<&str> = line.split_whitespace().collect();
        if cells.len() < MIN_FIELDS {
            return Err(data_error(
                path,
                1,
                None,
                format!(
                    "the run information block has {} fields; a Glasgow run record has 32 (stallfit reads the first {MIN_FIELDS})",
                    cells.len()
                ),
            ));
        }
        let field = |n: usize| -> Result<f64> {
            let text = cells[n - 1];
            text.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    data_error(
                        path,
                        1,
                        Some(&format!("field {n}")),
                        format!("`{text}` is not a number"),
                    )
                })
        };
        let positive = |n: usize, what: &str| -> Result<f64> {
            let x = field(n)?;
            if x > 0.0 {
                Ok(x)
            } else {
                Err(data_error(
                    path,
                    1,
                    Some(&format!("field {n}")),
                    format!("{what} = {x}: must be positive"),
                ))
            }
        };
        let motion = field(7)?;
        if (motion - 1.0).abs() > 1e-9 {
            return Err(data_error(
                path,
                1,
                Some("field 7"),
                format!("motion type {motion}: only sinusoidal pitch (1) is a pitch oscillation stallfit can fit"),
            ));
        }
        let mach = positive(21, "the Mach number")?;
        if mach >= 1.0 {
            return Err(data_error(
                path,
                1,
                Some("field 21"),
                format!("the Mach number {mach} is not subsonic"),
            ));
        }
        let (day, month, year) = (field(2)?, field(3)?, field(4)?);
        let year = if year < 100.0 { 1900.0 + year } else { year };
        Ok(Self {
            path: path.to_path_buf(),
            run: cells[0].to_string(),
            date: format!("{year:04}-{month:02}-{day:02}"),
            nominal_mean_deg: field(8)?,
            nominal_amplitude_deg: positive(9, "the nominal amplitude")?,
            frequency_hz: positive(10, "the pitch frequency")?,
            reynolds: positive(20, "the Reynolds number")?,
            mach,
            reduced_frequency: positive(22, "the reduced frequency")?,
            speed_mps: positive(23, "the free-stream speed")?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_run_information_block() {
        // The first line of run 11011962 (../shared/data/glasgow1991/11011962.dat).
        let line = "11962\t1\t3\t91\t24\t757\t1\t10\t4\t0.233\t128\t4096\t10\t0\t0\t0\t0\t29.824\t1003.5\t1.4883e+006\t0.11919\t0.0097753\t41.185\t0\t0\t1\t0\t0\t0\t11\t0\t0";
        let r = RunInfo::parse(line, Path::new("11011962.dat")).unwrap();
        assert_eq!(r.run, "11962");
        assert_eq!(r.date, "1991-03-01");
        // The block's own numbers, read as written.
        let same = |a: f64, b: f64| (a - b).abs() <= 1e-15 * b.abs();
        assert!(same(r.nominal_mean_deg, 10.0) && same(r.nominal_amplitude_deg, 4.0));
        assert!(same(r.reynolds, 1.4883e6) && same(r.mach, 0.11919));
        assert!(same(r.reduced_frequency, 0.0097753) && same(r.speed_mps, 41.185));
        // k = 2 π f b / U with the run's own frequency and speed and b = 0.275 m (README).
        let k = std::f64::consts::TAU * r.frequency_hz * 0.275 / r.speed_mps;
        assert!((k - r.reduced_frequency).abs() < 1e-6, "{k}");
        let e = RunInfo::parse("1 2 3", Path::new("r.dat"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("r.dat") && e.contains("3 fields"), "{e}");
        let ramp = line.replacen("\t1\t10\t4", "\t2\t10\t4", 1);
        let e = RunInfo::parse(&ramp, Path::new("r.dat"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("field 7") && e.contains("motion type 2"), "{e}");
    }
}
