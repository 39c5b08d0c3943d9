//! Reading oscillating-airfoil loop files (CSV with a header row).
//!
//! Columns are found by name (case-insensitive):
//! - the motion's abscissa: `phase_deg` or `phase_rad` (phase of `α = α0 + αv sin phase`),
//!   or `time_s`; none for a traced loop (points in traversal order);
//! - the angle of attack: `alpha_deg` or `alpha_rad`;
//! - coefficients: `cl`, `cm`, `cn`, `cd`, `cc`, `ct` by default, or the names asked for.
//!
//! Records are streamed: nothing here holds more than one row.

use crate::error::{data_error, Error, Result};
use std::io::Read;
use std::path::{Path, PathBuf};

/// Coefficient column names recognised when none are asked for (the names of
/// [`super::Coefficient::ALL`], in its order).
pub const KNOWN_COEFFICIENTS: [&str; 6] = ["cl", "cm", "cn", "cd", "cc", "ct"];

/// What the first column of the motion is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Abscissa {
    /// Phase of the pitch motion (radians after conversion).
    Phase,
    /// Time in seconds.
    Time,
    /// No abscissa: a traced loop, points in traversal order.
    Traced,
}

/// Where the columns of a loop file are.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopColumns {
    /// Kind of abscissa.
    pub abscissa: Abscissa,
    /// Index of the abscissa column and the factor to radians (phase) or seconds (time).
    abscissa_col: Option<(usize, f64)>,
    /// Index of the angle-of-attack column and its factor to radians.
    alpha_col: Option<(usize, f64)>,
    /// Names and indices of the coefficient columns.
    pub coefficients: Vec<(String, usize)>,
}

impl LoopColumns {
    /// Names of the coefficient columns, in file order.
    pub fn coefficient_names(&self) -> Vec<String> {
        self.coefficients.iter().map(|(n, _)| n.clone()).collect()
    }

    /// Whether the file has an angle-of-attack column.
    pub fn has_alpha(&self) -> bool {
        self.alpha_col.is_some()
    }
}

/// One row of a loop file, in library units.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Sample {
    /// 1-based line number in the file.
    pub line: u64,
    /// Phase (radians) or time (seconds); unused for traced loops.
    pub abscissa: f64,
    /// Angle of attack in radians, NaN when the file has none.
    pub alpha: f64,
    /// Coefficient values, in the order of [`LoopColumns::coefficients`].
    pub values: Vec<f64>,
}

/// A streaming reader of one loop file.
pub struct LoopReader {
    path: PathBuf,
    reader: csv::Reader<Box<dyn Read>>,
    columns: LoopColumns,
    headers: Vec<String>,
    record: csv::ByteRecord,
}

impl LoopReader {
    /// Opens a file; `wanted` names the coefficient columns to read (all known ones if empty).
    pub fn open(path: &Path, wanted: &[String]) -> Result<Self> {
        let file = std::fs::File::open(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_reader(
            Box::new(std::io::BufReader::with_capacity(1 << 16, file)),
            path,
            wanted,
        )
    }

    /// Reads from any byte source; `path` names it in errors.
    pub fn from_reader(source: Box<dyn Read>, path: &Path, wanted: &[String]) -> Result<Self> {
        let mut reader = csv::ReaderBuilder::new()
            .comment(Some(b'#'))
            .trim(csv::Trim::All)
            .flexible(true)
            .from_reader(source);
        let headers: Vec<String> = reader
            .byte_headers()
            .map_err(|e| data_error(path, 1, None, format!("cannot read the header row: {e}")))?
            .iter()
            .map(|h| String::from_utf8_lossy(h).trim().to_ascii_lowercase())
            .collect();
        crate::error::unique_columns(&headers, path)?;
        let find = |name: &str| headers.iter().position(|h| h == name);
        let abscissa_col;
        let abscissa = if let Some(i) = find("phase_deg") {
            abscissa_col = Some((i, 1f64.to_radians()));
            Abscissa::Phase
        } else if let Some(i) = find("phase_rad") {
            abscissa_col = Some((i, 1.0));
            Abscissa::Phase
        } else if let Some(i) = find("time_s") {
            abscissa_col = Some((i, 1.0));
            Abscissa::Time
        } else {
            abscissa_col = None;
            Abscissa::Traced
        };
        let alpha_col = find("alpha_deg")
            .map(|i| (i, 1f64.to_radians()))
            .or_else(|| find("alpha_rad").map(|i| (i, 1.0)));
        let coefficients: Vec<(String, usize)> = if wanted.is_empty() {
            KNOWN_COEFFICIENTS
                .iter()
                .filter_map(|c| find(c).map(|i| (c.to_string(), i)))
                .collect()
        } else {
            wanted
                .iter()
                .map(|w| {
                    let w = w.trim().to_ascii_lowercase();
                    find(&w).map(|i| (w.clone(), i)).ok_or_else(|| {
                        data_error(
                            path,
                            1,
                            Some(&w),
                            format!("no such column (the header has: {})", headers.join(", ")),
                        )
                    })
                })
                .collect::<Result<_>>()?
        };
        if coefficients.is_empty() {
            return Err(data_error(
                path,
                1,
                None,
                format!(
                    "no coefficient column: expected one of {} (the header has: {})",
                    KNOWN_COEFFICIENTS.join(", "),
                    headers.join(", ")
                ),
            ));
        }
        if abscissa != Abscissa::Phase && alpha_col.is_none() {
            return Err(data_error(
                path,
                1,
                None,
                format!(
                    "no motion column: a file needs phase_deg (or phase_rad), or alpha_deg \
                     (or alpha_rad) with time_s or in traversal order (the header has: {})",
                    headers.join(", ")
                ),
            ));
        }
        Ok(Self {
            path: path.to_path_buf(),
            reader,
            columns: LoopColumns {
                abscissa,
                abscissa_col,
                alpha_col,
                coefficients,
            },
            headers,
            record: csv::ByteRecord::new(),
        })
    }

    /// The columns found.
    pub fn columns(&self) -> &LoopColumns {
        &self.columns
    }

    /// The file being read.
    pub fn path(&self) -> &Path {
        &self.path
    }

    fn cell(&self, index: usize, line: u64) -> Result<f64> {
        let name = &self.headers[index];
        let raw = self.record.get(index).ok_or_else(|| {
            data_error(
                &self.path,
                line,
                Some(name),
                "the row has no cell here".into(),
            )
        })?;
        let text = std::str::from_utf8(raw).map_err(|_| {
            data_error(
                &self.path,
                line,
                Some(name),
                "the cell is not UTF-8 text".into(),
            )
        })?;
        let x: f64 = text.trim().parse().map_err(|_| {
            data_error(
                &self.path,
                line,
                Some(name),
                format!("`{text}` is not a number"),
            )
        })?;
        if !x.is_finite() {
            return Err(data_error(
                &self.path,
                line,
                Some(name),
                format!("`{text}` is not a finite number"),
            ));
        }
        Ok(x)
    }

    /// Reads the next row into `out`; `false` at the end of the file.
    pub fn next_sample(&mut self, out: &mut Sample) -> Result<bool> {
        self.read(out, true)
    }

    /// Reads the next row's abscissa and angle of attack only (`out.values` is left empty):
    /// the cheap first pass over a time history.
    pub fn next_motion(&mut self, out: &mut Sample) -> Result<bool> {
        self.read(out, false)
    }

    fn read(&mut self, out: &mut Sample, with_values: bool) -> Result<bool> {
        let more = self
            .reader
            .read_byte_record(&mut self.record)
            .map_err(|e| {
                let line = e.position().map_or(1, |p| p.line().max(1));
                data_error(&self.path, line, None, e.to_string())
            })?;
        if !more {
            return Ok(false);
        }
        let line = self.record.position().map_or(1, |p| p.line().max(1));
        crate::error::row_width(self.record.len(), self.headers.len(), &self.path, line)?;
        out.line = line;
        out.abscissa = match self.columns.abscissa_col {
            Some((i, f)) => self.cell(i, line)? * f,
            None => 0.0,
        };
        out.alpha = match self.columns.alpha_col {
            Some((i, f)) => self.cell(i, line)? * f,
            None => f64::NAN,
        };
        out.values.clear();
        if !with_values {
            return Ok(true);
        }
        for k in 0..self.columns.coefficients.len() {
            let i = self.columns.coefficients[k].1;
            let v = self.cell(i, line)?;
            out.values.push(v);
        }
        Ok(true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reader(text: &str, wanted: &[&str]) -> Result<LoopReader> {
        let wanted: Vec<String> = wanted.iter().map(|s| s.to_string()).collect();
        LoopReader::from_reader(
            Box::new(std::io::Cursor::new(text.as_bytes().to_vec())),
            Path::new("t.csv"),
            &wanted,
        )
    }

    #[test]
    fn finds_columns_and_converts_units() {
        let mut r = reader("Phase_deg, alpha_deg ,cl,cm\n90,10,1.0,-0.1\n", &[]).unwrap();
        assert_eq!(r.columns().abscissa, Abscissa::Phase);
        let mut s = Sample::default();
        assert!(r.next_sample(&mut s).unwrap());
        assert!((s.abscissa - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert!((s.alpha - 10f64.to_radians()).abs() < 1e-15);
        assert_eq!(s.values.len(), 2);
        assert_eq!(s.line, 2);
        assert!(!r.next_sample(&mut s).unwrap());
    }

    #[test]
    fn bad_cells_name_line_and_column() {
        let mut r = reader("time_s,alpha_deg,cl\n0,1,0.1\n0.1,2,abc\n", &[]).unwrap();
        let mut s = Sample::default();
        r.next_sample(&mut s).unwrap();
        let e = r.next_sample(&mut s).unwrap_err().to_string();
        assert!(
            e.contains("t.csv") && e.contains("line 3") && e.contains("`cl`") && e.contains("abc"),
            "{e}"
        );
        let mut r = reader("time_s,alpha_deg,cl\n0,NaN,0.1\n", &[]).unwrap();
        let e = r.next_sample(&mut s).unwrap_err().to_string();
        assert!(e.contains("line 2") && e.contains("alpha_deg"), "{e}");
    }

    #[test]
    fn missing_columns_are_named() {
        let e = reader("time_s,cl\n", &[]).err().unwrap().to_string();
        assert!(e.contains("no motion column"), "{e}");
        let e = reader("phase_deg,alpha_deg\n", &[])
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("no coefficient column"), "{e}");
        let e = reader("phase_deg,cl\n", &["cm"]).err().unwrap().to_string();
        assert!(e.contains("`cm`"), "{e}");
    }
}
