//! Reading oscillating-airfoil loop files: delimited text with a header, in the forms the
//! dynamic-stall databases use.
//!
//! The format is found from the content (an [`InputFormat`] may force it):
//! - **delimited text**: cells separated by commas, semicolons or runs of spaces and tabs (the
//!   first data line decides); `#` and `%` lines are comments; the header is the first line
//!   that is not a comment, or, when that line is already numbers, the last comment line
//!   before it (`% Time() Angle(deg) Cn Ct Cm`). Column names are read in the databases' forms
//!   ([`header::canonical_name`]: `Angle(deg)` is `alpha_deg`, `Cn` is `cn`);
//! - **a Glasgow run** (`RUN_coeffs.dat`, header `% Time() Angle(deg) Cn Ct Cm`): its first
//!   column is the cycle angle in radians, not a time, and not the pitch phase
//!   ([`Abscissa::CycleAngle`]); the run record `RUN.dat` beside it gives the flow conditions
//!   ([`super::glasgow::RunInfo`]).
//!
//! Columns are found by name (case-insensitive):
//! - the motion's abscissa: `phase_deg` or `phase_rad` (phase of `α = α0 + αv sin phase`),
//!   `cycle_angle_rad` or `cycle_angle_deg` (one cycle, zero anywhere), or `time_s`; none for a
//!   traced loop (points in traversal order);
//! - the angle of attack: `alpha_deg` or `alpha_rad`;
//! - coefficients: `cl`, `cm`, `cn`, `cd`, `cc`, `ct` by default (in file order), or the names
//!   asked for. A file with `cn`, `ct` and α but no `cl` (or `cd`) gets them derived per sample:
//!   `C_L = C_N cos α + C_T sin α`, `C_D = C_N sin α - C_T cos α` (`ct` positive forward, the
//!   chord force's suction convention).
//!
//! Records are streamed: nothing here holds more than one row. A record already in memory
//! ([`LoopTable`]: named columns of numbers) is read through the same reader, as a file with
//! that header and those rows would be ([`LoopReader::from_table`]).

pub mod header;
mod table;

pub use table::LoopTable;

use crate::error::{data_error, Error, Result};
use header::{canonical_name, is_comment, split_header, starts_with_number, Delimiter};
use std::io::{BufRead, Read};
use std::path::{Path, PathBuf};

/// Coefficient column names recognised when none are asked for (the names of
/// [`super::Coefficient::ALL`], in its order).
pub const KNOWN_COEFFICIENTS: [&str; 6] = ["cl", "cm", "cn", "cd", "cc", "ct"];

/// Which reader a file is read with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InputFormat {
    /// Chosen from the content (a Glasgow header makes it [`InputFormat::Glasgow`]).
    #[default]
    Auto,
    /// Delimited text with a header, columns by name.
    Delimited,
    /// A Glasgow dynamic-stall database run: `RUN_coeffs.dat`, `RUN.dat` beside it.
    Glasgow,
}

impl InputFormat {
    /// The format named `auto`, `delimited` or `glasgow`.
    pub fn parse(name: &str) -> Option<Self> {
        match name.trim().to_ascii_lowercase().as_str() {
            "auto" => Some(Self::Auto),
            "delimited" | "csv" => Some(Self::Delimited),
            "glasgow" => Some(Self::Glasgow),
            _ => None,
        }
    }
}

/// The header of a Glasgow run's coefficient file, in canonical names.
const GLASGOW_HEADER: [&str; 5] = ["time_s", "alpha_deg", "cn", "ct", "cm"];

/// What the first column of the motion is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Abscissa {
    /// Phase of the pitch motion (radians after conversion).
    Phase,
    /// An angle through one cycle (radians after conversion) whose zero is not the pitch
    /// phase: the harmonics are turned to the pitch phase that α's first harmonic measures.
    CycleAngle,
    /// Time in seconds.
    Time,
    /// No abscissa: a traced loop, points in traversal order.
    Traced,
}

/// Where a coefficient's value comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Channel {
    /// A column of the file (index).
    Column(usize),
    /// Lift from the normal and chord-force columns: `C_N cos α + C_T sin α`.
    Lift {
        /// Index of `cn`.
        normal: usize,
        /// Index of `ct`.
        chord: usize,
    },
    /// Drag from the normal and chord-force columns: `C_N sin α - C_T cos α`.
    Drag {
        /// Index of `cn`.
        normal: usize,
        /// Index of `ct`.
        chord: usize,
    },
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
    /// Names of the coefficients and where each value comes from.
    pub coefficients: Vec<(String, Channel)>,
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

    /// The unit of the file's angle-of-attack column, if it has one.
    pub fn alpha_unit(&self) -> Option<AngleUnit> {
        // The factor to radians: π/180 for degrees, 1 for radians.
        self.alpha_col.map(|(_, factor)| {
            if factor < 0.5 {
                AngleUnit::Degrees
            } else {
                AngleUnit::Radians
            }
        })
    }
}

/// The unit an angle column is written in (from its name: `alpha_deg`, `alpha_rad`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AngleUnit {
    /// Degrees.
    Degrees,
    /// Radians.
    Radians,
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

/// The source of records: a CSV reader, lines split at runs of whitespace, or a table in
/// memory.
enum Records {
    Table {
        data: std::sync::Arc<LoopTable>,
        /// Rows read so far.
        row: usize,
    },
    Csv {
        reader: csv::Reader<Box<dyn Read>>,
        /// Lines before the first one the CSV reader sees.
        line_offset: u64,
        /// Semicolons separate the cells, so a comma is the decimal separator.
        decimal_comma: bool,
    },
    Whitespace {
        reader: Box<dyn BufRead>,
        /// The first data line, read while looking for the header.
        pending: Option<String>,
        /// Line number of the last line read.
        line: u64,
        buf: String,
    },
}

/// A streaming reader of one loop file.
pub struct LoopReader {
    path: PathBuf,
    records: Records,
    columns: LoopColumns,
    headers: Vec<String>,
    record: csv::ByteRecord,
    line: u64,
    format: InputFormat,
    run: Option<super::glasgow::RunInfo>,
    /// The coefficients asked for, and the format asked for: what [`LoopReader::reopen`]
    /// opens the record with again.
    wanted: Vec<String>,
    requested: InputFormat,
}

/// Reads one line into `buf` (cleared first); `false` at the end. Non-UTF-8 is an error
/// naming the line.
fn read_line(reader: &mut dyn BufRead, buf: &mut String, path: &Path, line: u64) -> Result<bool> {
    buf.clear();
    match reader.read_line(buf) {
        Ok(0) => Ok(false),
        Ok(_) => Ok(true),
        Err(e) if e.kind() == std::io::ErrorKind::InvalidData => Err(data_error(
            path,
            line,
            None,
            "the line is not UTF-8 text".into(),
        )),
        Err(source) => Err(Error::Io {
            path: path.to_path_buf(),
            source,
        }),
    }
}

impl LoopReader {
    /// Opens a file; `wanted` names the coefficient columns to read (all known ones if empty).
    /// The format is found from the content.
    pub fn open(path: &Path, wanted: &[String]) -> Result<Self> {
        Self::open_as(path, wanted, InputFormat::Auto)
    }

    /// Opens a file read as `format` (or as its content says, for [`InputFormat::Auto`]).
    pub fn open_as(path: &Path, wanted: &[String], format: InputFormat) -> Result<Self> {
        let file = std::fs::File::open(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let mut reader = Self::from_reader_as(Box::new(file), path, wanted, format)?;
        reader.requested = format;
        if reader.format == InputFormat::Glasgow {
            reader.run = super::glasgow::RunInfo::beside(path)?;
        }
        Ok(reader)
    }

    /// Reads from any byte source; `path` names it in errors.
    pub fn from_reader(source: Box<dyn Read>, path: &Path, wanted: &[String]) -> Result<Self> {
        Self::from_reader_as(source, path, wanted, InputFormat::Auto)
    }

    /// Reads from any byte source as `format`; `path` names it in errors. (A Glasgow run's
    /// record beside the file is read by [`LoopReader::open_as`] only.)
    pub fn from_reader_as(
        source: Box<dyn Read>,
        path: &Path,
        wanted: &[String],
        format: InputFormat,
    ) -> Result<Self> {
        let mut lines: Box<dyn BufRead> =
            Box::new(std::io::BufReader::with_capacity(1 << 16, source));
        let HeaderLine {
            header_line,
            pending,
            last_comment,
            line,
            buf,
        } = header_line(lines.as_mut(), path)?;
        let delimiter = Delimiter::of_line(pending.as_deref().unwrap_or(&header_line));
        let raw = split_header(&header_line, delimiter);
        let mut headers: Vec<String> = raw.iter().map(|h| canonical_name(h)).collect();
        let glasgow = match format {
            InputFormat::Glasgow => true,
            InputFormat::Delimited => false,
            InputFormat::Auto => {
                last_comment.as_deref() == Some(header_line.as_str()) && headers == GLASGOW_HEADER
            }
        };
        if glasgow {
            if headers != GLASGOW_HEADER {
                return Err(data_error(
                    path,
                    line,
                    None,
                    format!(
                        "not a Glasgow run's coefficient file: the header should be `% Time() Angle(deg) Cn Ct Cm` (it has: {})",
                        raw.join(" ")
                    ),
                ));
            }
            // The database's `Time()` is the cycle angle in radians.
            headers[0] = "cycle_angle_rad".into();
        }
        crate::error::unique_columns(&headers, path)?;
        let records = records_after_header(lines, delimiter, pending, line, buf);
        let columns = find_columns(&headers, wanted, path)?;
        Ok(Self {
            path: path.to_path_buf(),
            records,
            columns,
            headers,
            record: csv::ByteRecord::new(),
            line: 0,
            format: if glasgow {
                InputFormat::Glasgow
            } else {
                InputFormat::Delimited
            },
            run: None,
            wanted: wanted.to_vec(),
            requested: format,
        })
    }

    /// Reads a record held in memory as a file with its column names for a header and its
    /// rows (line 2 on) would be read: the same columns found, the same units, the same
    /// checks. `wanted` as for [`LoopReader::open`].
    pub fn from_table(table: LoopTable, wanted: &[String]) -> Result<Self> {
        Self::from_shared_table(std::sync::Arc::new(table), wanted)
    }

    fn from_shared_table(data: std::sync::Arc<LoopTable>, wanted: &[String]) -> Result<Self> {
        let path = data.name.clone();
        let headers = data.check()?;
        let columns = find_columns(&headers, wanted, &path)?;
        Ok(Self {
            path,
            records: Records::Table { data, row: 0 },
            columns,
            headers,
            record: csv::ByteRecord::new(),
            line: 0,
            format: InputFormat::Delimited,
            run: None,
            wanted: wanted.to_vec(),
            requested: InputFormat::Delimited,
        })
    }

    /// The same record from its start: the file opened again, or the table read again.
    pub fn reopen(&self) -> Result<Self> {
        match &self.records {
            Records::Table { data, .. } => Self::from_shared_table(data.clone(), &self.wanted),
            _ => Self::open_as(&self.path, &self.wanted, self.requested),
        }
    }

    /// The columns found.
    pub fn columns(&self) -> &LoopColumns {
        &self.columns
    }

    /// The file being read.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The format the file is read as ([`InputFormat::Delimited`] or [`InputFormat::Glasgow`]).
    pub fn format(&self) -> InputFormat {
        self.format
    }

    /// The run record of a Glasgow run, when it lies beside the file.
    pub fn run_info(&self) -> Option<&super::glasgow::RunInfo> {
        self.run.as_ref()
    }

    fn cell(&self, index: usize, line: u64) -> Result<f64> {
        let name = &self.headers[index];
        if let Records::Table { data, row } = &self.records {
            let x = data.columns[index].1[row - 1];
            if !x.is_finite() {
                return Err(data_error(
                    &self.path,
                    line,
                    Some(name),
                    format!("`{x}` is not a finite number"),
                ));
            }
            return Ok(x);
        }
        let raw = self.record.get(index).ok_or_else(|| {
            data_error(
                &self.path,
                line,
                Some(name),
                "the row has no cell here".into(),
            )
        })?;
        // The cells are trimmed here, not by the CSV reader (which would trim every cell of
        // the row, read or not), and parsed from their bytes: a number is ASCII, so a cell
        // that is not UTF-8 text is no number either.
        let bytes = raw.trim_ascii();
        let parsed = match &self.records {
            // Where semicolons separate the cells, a comma is the decimal separator.
            Records::Csv {
                decimal_comma: true,
                ..
            } if bytes.contains(&b',') => {
                let dotted: Vec<u8> = bytes
                    .iter()
                    .map(|&b| if b == b',' { b'.' } else { b })
                    .collect();
                fast_float2::parse::<f64, _>(&dotted)
            }
            _ => fast_float2::parse::<f64, _>(bytes),
        };
        let text = || String::from_utf8_lossy(bytes).trim().to_string();
        let x = parsed.map_err(|_| {
            data_error(
                &self.path,
                line,
                Some(name),
                format!("`{}` is not a number", text()),
            )
        })?;
        if !x.is_finite() {
            return Err(data_error(
                &self.path,
                line,
                Some(name),
                format!("`{}` is not a finite number", text()),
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

    /// Reads the next record into `self.record` and `self.line`; `false` at the end.
    fn next_record(&mut self) -> Result<bool> {
        match &mut self.records {
            Records::Table { data, row } => {
                if *row >= data.rows() {
                    return Ok(false);
                }
                *row += 1;
                // Line 1 is the header's.
                self.line = *row as u64 + 1;
                Ok(true)
            }
            Records::Csv {
                reader,
                line_offset,
                ..
            } => {
                let more = reader.read_byte_record(&mut self.record).map_err(|e| {
                    let line = e.position().map_or(1, |p| p.line().max(1)) + *line_offset;
                    data_error(&self.path, line, None, e.to_string())
                })?;
                if more {
                    self.line =
                        self.record.position().map_or(1, |p| p.line().max(1)) + *line_offset;
                }
                Ok(more)
            }
            Records::Whitespace {
                reader,
                pending,
                line,
                buf,
            } => {
                if let Some(p) = pending.take() {
                    self.record.clear();
                    p.split_ascii_whitespace()
                        .for_each(|c| self.record.push_field(c.as_bytes()));
                    self.line = *line;
                    return Ok(true);
                }
                loop {
                    if !read_line(reader.as_mut(), buf, &self.path, *line + 1)? {
                        return Ok(false);
                    }
                    *line += 1;
                    let t = buf.trim();
                    if t.is_empty() || is_comment(t) {
                        continue;
                    }
                    self.record.clear();
                    t.split_ascii_whitespace()
                        .for_each(|c| self.record.push_field(c.as_bytes()));
                    self.line = *line;
                    return Ok(true);
                }
            }
        }
    }

    fn read(&mut self, out: &mut Sample, with_values: bool) -> Result<bool> {
        if !self.next_record()? {
            return Ok(false);
        }
        let line = self.line;
        if !matches!(self.records, Records::Table { .. }) {
            crate::error::row_width(self.record.len(), self.headers.len(), &self.path, line)?;
        }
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
            let v = match self.columns.coefficients[k].1 {
                Channel::Column(i) => self.cell(i, line)?,
                Channel::Lift { normal, chord } => {
                    let (n, t) = (self.cell(normal, line)?, self.cell(chord, line)?);
                    let (s, c) = out.alpha.sin_cos();
                    n * c + t * s
                }
                Channel::Drag { normal, chord } => {
                    let (n, t) = (self.cell(normal, line)?, self.cell(chord, line)?);
                    let (s, c) = out.alpha.sin_cos();
                    n * s - t * c
                }
            };
            out.values.push(v);
        }
        Ok(true)
    }
}

/// Finds the motion and coefficient columns of a header (canonical names).
fn find_columns(headers: &[String], wanted: &[String], path: &Path) -> Result<LoopColumns> {
    let find = |name: &str| headers.iter().position(|h| h == name);
    let deg = 1f64.to_radians();
    let (abscissa, abscissa_col) = if let Some(i) = find("phase_deg") {
        (Abscissa::Phase, Some((i, deg)))
    } else if let Some(i) = find("phase_rad") {
        (Abscissa::Phase, Some((i, 1.0)))
    } else if let Some(i) = find("cycle_angle_rad") {
        (Abscissa::CycleAngle, Some((i, 1.0)))
    } else if let Some(i) = find("cycle_angle_deg") {
        (Abscissa::CycleAngle, Some((i, deg)))
    } else if let Some(i) = find("time_s") {
        (Abscissa::Time, Some((i, 1.0)))
    } else {
        (Abscissa::Traced, None)
    };
    let alpha_col = find("alpha_deg")
        .map(|i| (i, deg))
        .or_else(|| find("alpha_rad").map(|i| (i, 1.0)));
    // cl and cd from cn and ct where the file has α but not them.
    let derived = |name: &str| -> Option<Channel> {
        let (normal, chord) = (find("cn")?, find("ct")?);
        alpha_col?;
        match name {
            "cl" => Some(Channel::Lift { normal, chord }),
            "cd" => Some(Channel::Drag { normal, chord }),
            _ => None,
        }
    };
    let channel = |name: &str| find(name).map(Channel::Column).or_else(|| derived(name));
    let coefficients: Vec<(String, Channel)> = if wanted.is_empty() {
        let mut found: Vec<(String, Channel)> = ["cl", "cd"]
            .into_iter()
            .filter(|n| find(n).is_none())
            .filter_map(|n| derived(n).map(|c| (n.to_string(), c)))
            .collect();
        found.extend(
            headers
                .iter()
                .enumerate()
                .filter(|(_, h)| KNOWN_COEFFICIENTS.contains(&h.as_str()))
                .map(|(i, h)| (h.clone(), Channel::Column(i))),
        );
        found
    } else {
        wanted
            .iter()
            .map(|w| {
                let w = canonical_name(w);
                channel(&w).map(|c| (w.clone(), c)).ok_or_else(|| {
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
                 (or alpha_rad) with time_s, a cycle angle or in traversal order (the header has: {})",
                headers.join(", ")
            ),
        ));
    }
    Ok(LoopColumns {
        abscissa,
        abscissa_col,
        alpha_col,
        coefficients,
    })
}

/// What precedes a file's data: its header (the first line that is not a comment, or the last
/// comment before a first line of numbers), the first data line when it was read to tell,
/// the last comment, the lines read and the reader's line buffer.
struct HeaderLine {
    header_line: String,
    pending: Option<String>,
    last_comment: Option<String>,
    line: u64,
    buf: String,
}

/// Reads up to the header of a loop file (a byte-order mark dropped); no header before a
/// first line of numbers is an error.
fn header_line(lines: &mut dyn BufRead, path: &Path) -> Result<HeaderLine> {
    let mut buf = String::new();
    let mut line = 0u64;
    let mut last_comment: Option<String> = None;
    let mut first: Option<String> = None;
    while read_line(lines, &mut buf, path, line + 1)? {
        line += 1;
        // A spreadsheet's "CSV UTF-8" opens with a byte-order mark, which would otherwise
        // become part of the first column's name (`\u{feff}phase_deg`, not recognised).
        if line == 1 && buf.starts_with(crate::error::BYTE_ORDER_MARK) {
            buf.drain(..crate::error::BYTE_ORDER_MARK.len_utf8());
        }
        let t = buf.trim();
        if t.is_empty() {
            continue;
        }
        if is_comment(t) {
            last_comment = Some(t.to_string());
            continue;
        }
        first = Some(buf.trim_end_matches(['\n', '\r']).to_string());
        break;
    }
    let (header_line, pending) = match first {
            Some(f) if starts_with_number(&f) => match last_comment.clone() {
                Some(c) => (c, Some(f)),
                None => {
                    return Err(data_error(
                        path,
                        line,
                        None,
                        "no header row: the first line is already numbers (name the columns, e.g. `phase_deg,alpha_deg,cl,cm`)".into(),
                    ))
                }
            },
            Some(f) => (f, None),
            None => (last_comment.clone().unwrap_or_default(), None),
        };
    Ok(HeaderLine {
        header_line,
        pending,
        last_comment,
        line,
        buf,
    })
}

/// The data records after the header at `line` (`pending`: a first data line already read),
/// split at whitespace or by the csv crate at commas or semicolons (then with decimal commas).
fn records_after_header(
    lines: Box<dyn BufRead>,
    delimiter: Delimiter,
    pending: Option<String>,
    line: u64,
    buf: String,
) -> Records {
    let data_start = if pending.is_some() { line } else { line + 1 };
    match delimiter {
        Delimiter::Whitespace => Records::Whitespace {
            reader: lines,
            pending,
            line,
            buf,
        },
        Delimiter::Comma | Delimiter::Semicolon => {
            let rest: Box<dyn Read> = match pending {
                Some(p) => Box::new(std::io::Cursor::new(p + "\n").chain(lines)),
                None => Box::new(lines),
            };
            let reader = csv::ReaderBuilder::new()
                .comment(Some(b'#'))
                .flexible(true)
                .has_headers(false)
                .delimiter(if delimiter == Delimiter::Comma {
                    b','
                } else {
                    b';'
                })
                .from_reader(rest);
            Records::Csv {
                reader,
                line_offset: data_start - 1,
                decimal_comma: delimiter == Delimiter::Semicolon,
            }
        }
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
    fn cells_are_numbers_in_every_form_rust_reads_and_nothing_else() {
        // The forms `str::parse::<f64>` accepts, padded as written by hand: each must read
        // as the value Rust's own parser gives, to the bit.
        let cells = [
            "  1.5 ", "-.25", "+3", "1e-3", "2.E+2", "7.", "-0.0", "\t4.2e1",
        ];
        let text: String = std::iter::once("phase_deg,alpha_deg,cl\n".to_string())
            .chain(cells.iter().map(|c| format!("0,1,{c}\n")))
            .collect();
        let mut r = reader(&text, &[]).unwrap();
        let mut s = Sample::default();
        for c in cells {
            assert!(r.next_sample(&mut s).unwrap());
            let expected: f64 = c.trim().parse().unwrap();
            assert_eq!(s.values[0].to_bits(), expected.to_bits(), "{c:?}");
        }
        // A cell that is not UTF-8 is no number, named by its text.
        let mut bytes = b"phase_deg,alpha_deg,cl\n0,1,1".to_vec();
        bytes.extend([0xff, b'\n']);
        let mut r = LoopReader::from_reader(
            Box::new(std::io::Cursor::new(bytes)),
            Path::new("t.csv"),
            &[],
        )
        .unwrap();
        let e = r.next_sample(&mut s).unwrap_err().to_string();
        assert!(e.contains("line 2") && e.contains("is not a number"), "{e}");
        // Half a number is none.
        for bad in ["1.5e", "1.5.2", "--1", "1,5"] {
            let mut r = reader(&format!("phase_deg,alpha_deg,cl\n0,1,\"{bad}\"\n"), &[]).unwrap();
            let e = r.next_sample(&mut s).unwrap_err().to_string();
            assert!(e.contains(bad), "{bad}: {e}");
        }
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
