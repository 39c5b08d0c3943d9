//! The library's error type.

use std::path::PathBuf;

/// Everything that can go wrong in the library, each naming what is at fault.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter (of a command, a fit file or a wing) has a value the model cannot use.
    #[error("parameter `{name}`{}: {reason}", value.map(|v| format!(" = {}", crate::numeric::without_float_noise(v))).unwrap_or_default())]
    InvalidParameter {
        /// Dotted name of the parameter, as the user wrote it (`lift.stall_angle_deg`, `k`).
        name: String,
        /// The offending value, when the fault is a number.
        value: Option<f64>,
        /// What is wrong with it.
        reason: String,
    },
    /// A TOML file could not be parsed or does not have the expected keys.
    #[error("{}: {message}", path.display())]
    Toml {
        /// The file.
        path: PathBuf,
        /// The parser's message, with line, column and key.
        message: String,
    },
    /// A CSV or tabular data file has a bad cell or structure.
    #[error("{}, line {line}{}: {message}", path.display(), column.as_ref().map(|c| format!(", column `{c}`")).unwrap_or_default())]
    Data {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: u64,
        /// Column name, when the problem is in one cell.
        column: Option<String>,
        /// What is wrong.
        message: String,
    },
    /// Reading or writing a file failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A search found nothing in the range it was given.
    #[error("{what}: nothing found {range}")]
    NotFound {
        /// What was searched for ("linear flutter (U-g, single-lag)").
        what: String,
        /// The range searched, in words ("below 60 m/s").
        range: String,
    },
    /// An iterative solver stopped without converging.
    #[error("{what} did not converge: residual {residual:e} after {iterations} iterations")]
    NotConverged {
        /// Which solve.
        what: String,
        /// Iterations run.
        iterations: u64,
        /// Residual norm at the last iterate.
        residual: f64,
    },
    /// A computation failed for a reason that has no residual to report: an eigensolver or a
    /// root bracket refused, a figure could not be drawn, no start of a fit reached a finite
    /// cost.
    #[error("{what}: {reason}")]
    Failed {
        /// Which computation.
        what: String,
        /// Why, in words.
        reason: String,
    },
    /// A time integration stopped short of the end of its interval.
    #[error("{what}: stopped at t = {time} after {steps} steps ({reason})")]
    IntegrationStopped {
        /// Which integration.
        what: String,
        /// The time reached (the integrator's own variable).
        time: f64,
        /// Steps taken, accepted and rejected.
        steps: u64,
        /// Why it stopped.
        reason: String,
    },
    /// An output path that stallfit refuses to write whatever the flags: not a regular file or
    /// a report folder of its own, or one of the command's inputs.
    #[error("{}: {reason}", path.display())]
    UnsafeOutput {
        /// The output path.
        path: PathBuf,
        /// Why it is refused.
        reason: String,
    },
    /// A fit failed and what was asked would build on it.
    #[error("the fit failed ({reasons}); its flutter analyses were not run (give --accept-poor-fit to run them on it anyway)")]
    FitFailed {
        /// Why, per coefficient.
        reasons: String,
    },
    /// The output file exists and overwriting was not allowed.
    #[error("{} exists; pass --force to overwrite it", path.display())]
    WouldOverwrite {
        /// The file.
        path: PathBuf,
    },
}

/// Result with the library's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Checks that a named parameter is finite, returning it.
pub(crate) fn finite(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::InvalidParameter {
            name: name.to_string(),
            value: Some(value),
            reason: "must be a finite number".into(),
        })
    }
}

/// Builds an [`Error::InvalidParameter`].
pub(crate) fn invalid(name: &str, value: f64, reason: &str) -> Error {
    Error::InvalidParameter {
        name: name.to_string(),
        value: Some(value),
        reason: reason.to_string(),
    }
}

/// A fit file's validation error as an error of the file `origin`: a parameter at fault
/// becomes [`Error::Toml`] naming the file and the parameter; anything else is kept.
pub(crate) fn in_fit_file(e: Error, origin: &std::path::Path) -> Error {
    match e {
        Error::InvalidParameter {
            name,
            value,
            reason,
        } => Error::Toml {
            path: origin.to_path_buf(),
            message: format!(
                "parameter `{name}`{}: {reason}",
                value.map(|v| format!(" = {v}")).unwrap_or_default()
            ),
        },
        other => other,
    }
}

/// Builds an [`Error::Failed`].
pub(crate) fn failed(what: impl Into<String>, reason: impl std::fmt::Display) -> Error {
    Error::Failed {
        what: what.into(),
        reason: reason.to_string(),
    }
}

/// The error of a step named `what` that failed with `e`: a non-convergence keeps its
/// iterations and residual under the new name, anything else becomes [`Error::Failed`] with
/// `e` as its reason.
pub(crate) fn failed_as(what: String, e: Error) -> Error {
    match e {
        Error::NotConverged {
            iterations,
            residual,
            ..
        } => Error::NotConverged {
            what,
            iterations,
            residual,
        },
        other => failed(what, other),
    }
}

/// Builds an [`Error::Data`] for `path`, `line` and an optional column.
pub(crate) fn data_error(
    path: &std::path::Path,
    line: u64,
    column: Option<&str>,
    message: String,
) -> Error {
    Error::Data {
        path: path.to_path_buf(),
        line,
        column: column.map(str::to_string),
        message,
    }
}

/// Reads a text file, naming it in the error. A leading byte-order mark (a spreadsheet's
/// "CSV UTF-8") is dropped: it is no part of the first line's text.
pub(crate) fn read_text(path: &std::path::Path) -> Result<String> {
    let mut text = std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    if text.starts_with(BYTE_ORDER_MARK) {
        text.drain(..BYTE_ORDER_MARK.len_utf8());
    }
    Ok(text)
}

/// The byte-order mark some editors and spreadsheets write at the start of UTF-8 text.
pub(crate) const BYTE_ORDER_MARK: char = '\u{feff}';

/// Parses TOML text into `T`, naming `origin` in the error (the parser's message carries the
/// line, column and key).
pub(crate) fn parse_toml<T: serde::de::DeserializeOwned>(
    text: &str,
    origin: &std::path::Path,
) -> Result<T> {
    toml::from_str(text).map_err(|e| Error::Toml {
        path: origin.to_path_buf(),
        message: e.to_string().trim_end().to_string(),
    })
}

/// A CSV reader over `text` (comments `#`, cells trimmed) and its header in lower case,
/// naming `path` when the header cannot be read or names a column twice. Rows are checked
/// against the header's width by [`csv_record`].
pub(crate) fn csv_with_header<'a>(
    text: &'a str,
    path: &std::path::Path,
) -> Result<(csv::Reader<&'a [u8]>, Vec<String>)> {
    let text = text.strip_prefix(BYTE_ORDER_MARK).unwrap_or(text);
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(text.as_bytes());
    let headers = reader
        .headers()
        .map_err(|e| data_error(path, 1, None, format!("cannot read the header: {e}")))?
        .iter()
        .map(|h| h.to_ascii_lowercase())
        .collect::<Vec<_>>();
    unique_columns(&headers, path)?;
    Ok((reader, headers))
}

/// Refuses a header that names a column twice, naming both columns (1-based).
pub(crate) fn unique_columns(headers: &[String], path: &std::path::Path) -> Result<()> {
    for (j, h) in headers.iter().enumerate() {
        if h.is_empty() {
            continue;
        }
        if let Some(i) = headers[..j].iter().position(|g| g == h) {
            return Err(data_error(
                path,
                1,
                Some(h),
                format!(
                    "columns {} and {} are both named `{h}`: which one is meant is not clear",
                    i + 1,
                    j + 1
                ),
            ));
        }
    }
    Ok(())
}

/// Refuses a row whose number of cells is not the header's, naming the line. A decimal comma
/// (`0,25` for 0.25) is the usual cause of extra cells, so the message says so.
pub(crate) fn row_width(
    cells: usize,
    header: usize,
    path: &std::path::Path,
    line: u64,
) -> Result<()> {
    if cells == header {
        return Ok(());
    }
    Err(data_error(
        path,
        line,
        None,
        format!(
            "the row has {cells} cells but the header names {header} columns{}",
            if cells > header {
                " (numbers written with a decimal comma?)"
            } else {
                ""
            }
        ),
    ))
}

/// The record of a CSV row and its line, the row's read error naming `path` and the line;
/// a row of another width than the header's (`width` columns) is refused.
pub(crate) fn csv_record(
    rec: std::result::Result<csv::StringRecord, csv::Error>,
    path: &std::path::Path,
    width: usize,
) -> Result<(u64, csv::StringRecord)> {
    let rec = rec.map_err(|e| {
        data_error(
            path,
            e.position().map_or(1, |p| p.line().max(1)),
            None,
            e.to_string(),
        )
    })?;
    let line = rec.position().map_or(1, |p| p.line().max(1));
    row_width(rec.len(), width, path, line)?;
    Ok((line, rec))
}

/// A numeric cell: `None` when empty, an error naming the file, line and column when it is
/// not a finite number.
pub(crate) fn csv_number(
    text: &str,
    path: &std::path::Path,
    line: u64,
    column: &str,
) -> Result<Option<f64>> {
    if text.is_empty() {
        return Ok(None);
    }
    let x: f64 = text.parse().map_err(|_| {
        data_error(
            path,
            line,
            Some(column),
            format!("`{text}` is not a number"),
        )
    })?;
    if !x.is_finite() {
        return Err(data_error(
            path,
            line,
            Some(column),
            format!("`{text}` is not a finite number"),
        ));
    }
    Ok(Some(x))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fault with no number says so rather than printing an invented one; a fault with a
    /// number prints it.
    #[test]
    fn faults_without_a_number_print_none() {
        let e = Error::InvalidParameter {
            name: "wing".into(),
            value: None,
            reason: "no modes".into(),
        };
        assert_eq!(e.to_string(), "parameter `wing`: no modes");
        assert_eq!(
            invalid("k", 0.5, "too large").to_string(),
            "parameter `k` = 0.5: too large"
        );
        let f = failed("eigenvalues of the Padé state matrix", "no convergence");
        assert_eq!(
            f.to_string(),
            "eigenvalues of the Padé state matrix: no convergence"
        );
        assert!(!f.to_string().contains("NaN"));
    }
}
