//! Tabular output in CSV, JSON or Markdown, and atomic file writes.

use crate::error::{Error, Result};
use serde::Serialize;
use std::io::Write;
use std::path::Path;

/// Output format of a data-producing command (`--format`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub enum OutputFormat {
    /// Comma-separated values with a header row (the default).
    #[default]
    Csv,
    /// A JSON array of objects keyed by column name.
    Json,
    /// A Markdown table.
    Md,
}

/// One cell of a [`Table`].
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// Text.
    Text(String),
    /// A number, written in full precision in CSV and JSON and to `digits` decimals in
    /// Markdown.
    Number(f64),
    /// A whole number (a count, a case number), written without a decimal point and as a
    /// JSON number.
    Integer(i64),
    /// A yes/no value: `true`/`false` in CSV and Markdown, a JSON boolean.
    Bool(bool),
    /// No value (an empty CSV cell, JSON `null`).
    Empty,
}

impl From<bool> for Cell {
    fn from(b: bool) -> Self {
        Cell::Bool(b)
    }
}

impl From<f64> for Cell {
    /// A number; NaN (a quantity not computed or not defined) is an empty cell, never the
    /// text `NaN` that a reader could take for a result.
    fn from(x: f64) -> Self {
        if x.is_nan() {
            Cell::Empty
        } else {
            Cell::Number(x)
        }
    }
}

impl From<&str> for Cell {
    fn from(s: &str) -> Self {
        Cell::Text(s.to_string())
    }
}

impl From<String> for Cell {
    fn from(s: String) -> Self {
        Cell::Text(s)
    }
}

impl From<usize> for Cell {
    fn from(x: usize) -> Self {
        Cell::Integer(i64::try_from(x).unwrap_or(i64::MAX))
    }
}

impl<T: Into<Cell>> From<Option<T>> for Cell {
    fn from(x: Option<T>) -> Self {
        x.map_or(Cell::Empty, Into::into)
    }
}

pub use crate::numeric::without_float_noise;

/// A table with named columns: what every data-producing command prints.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Column names (the CSV header).
    pub columns: Vec<String>,
    /// Rows, each as long as `columns`.
    pub rows: Vec<Vec<Cell>>,
    /// Decimals shown for numbers in Markdown.
    pub digits: usize,
}

impl Table {
    /// An empty table with the given columns (4 decimals in Markdown).
    pub fn new(columns: &[&str]) -> Self {
        Self {
            columns: columns.iter().map(|c| c.to_string()).collect(),
            rows: Vec::new(),
            digits: 4,
        }
    }

    /// Appends a row; it must have one cell per column.
    pub fn push(&mut self, row: Vec<Cell>) {
        debug_assert_eq!(row.len(), self.columns.len(), "row width");
        self.rows.push(row);
    }

    /// The table rendered in `format`.
    pub fn render(&self, format: OutputFormat) -> String {
        match format {
            OutputFormat::Csv => self.to_csv(),
            OutputFormat::Json => self.to_json(),
            OutputFormat::Md => self.to_markdown(),
        }
    }

    fn to_csv(&self) -> String {
        let columns: Vec<&str> = self.columns.iter().map(String::as_str).collect();
        let mut w = CsvRows::new(Vec::new(), &columns).expect("write to memory");
        for row in &self.rows {
            w.push(row).expect("write to memory");
        }
        String::from_utf8(w.finish().expect("flush to memory")).expect("CSV of UTF-8 cells")
    }

    /// The rows as serde_json's pretty printer writes an array of objects with sorted keys
    /// (the layout this output has always had), written straight from the cells: no map of
    /// values built and dropped per row.
    fn to_json(&self) -> String {
        if self.rows.is_empty() {
            return "[]\n".to_string();
        }
        // The keys in order, each once (a repeated name keeps its last column, as a map does).
        let mut keys: Vec<(usize, String)> = Vec::with_capacity(self.columns.len());
        for (i, name) in self.columns.iter().enumerate() {
            let key = serde_json::to_string(name).expect("JSON of a string");
            match keys.iter_mut().find(|(j, _)| self.columns[*j] == *name) {
                Some(entry) => *entry = (i, key),
                None => keys.push((i, key)),
            }
        }
        keys.sort_by(|a, b| self.columns[a.0].cmp(&self.columns[b.0]));
        let mut out = Vec::with_capacity(self.rows.len() * keys.len() * 24);
        out.extend_from_slice(b"[\n");
        for (r, row) in self.rows.iter().enumerate() {
            out.extend_from_slice(b"  {\n");
            for (k, (i, key)) in keys.iter().enumerate() {
                out.extend_from_slice(b"    ");
                out.extend_from_slice(key.as_bytes());
                out.extend_from_slice(b": ");
                push_json_cell(&row[*i], &mut out);
                out.extend_from_slice(if k + 1 < keys.len() { b",\n" } else { b"\n" });
            }
            out.extend_from_slice(if r + 1 < self.rows.len() {
                b"  },\n"
            } else {
                b"  }\n"
            });
        }
        out.extend_from_slice(b"]\n");
        String::from_utf8(out).expect("JSON of UTF-8 cells")
    }

    fn to_markdown(&self) -> String {
        let mut s = format!("| {} |\n", self.columns.join(" | "));
        s += &format!("|{}\n", "---|".repeat(self.columns.len()));
        for row in &self.rows {
            let cells: Vec<String> = row
                .iter()
                .map(|c| match c {
                    Cell::Text(t) => t.clone(),
                    Cell::Number(x) => format!("{:.*}", self.digits, without_float_noise(*x)),
                    Cell::Integer(i) => i.to_string(),
                    Cell::Bool(b) => b.to_string(),
                    Cell::Empty => String::new(),
                })
                .collect();
            s += &format!("| {} |\n", cells.join(" | "));
        }
        s
    }
}

/// Appends the JSON value of a cell to `out`, as serde_json writes it: a number rounded to
/// 15 significant digits ([`without_float_noise`]), `null` for an empty cell or a number that
/// is not finite.
fn push_json_cell(c: &Cell, out: &mut Vec<u8>) {
    let written = match c {
        Cell::Text(s) => serde_json::to_writer(&mut *out, s),
        Cell::Number(x) => match serde_json::Number::from_f64(without_float_noise(*x)) {
            Some(n) => serde_json::to_writer(&mut *out, &n),
            None => serde_json::to_writer(&mut *out, &()),
        },
        Cell::Integer(i) => serde_json::to_writer(&mut *out, i),
        Cell::Bool(b) => serde_json::to_writer(&mut *out, b),
        Cell::Empty => serde_json::to_writer(&mut *out, &()),
    };
    written.expect("JSON to memory");
}

/// Appends the text of a cell in CSV to `out`.
fn push_csv_cell(c: &Cell, out: &mut String) {
    match c {
        Cell::Text(s) => out.push_str(s),
        Cell::Number(x) => crate::numeric::push_without_float_noise(*x, out),
        Cell::Integer(i) => {
            use std::fmt::Write as _;
            let _ = write!(out, "{i}");
        }
        Cell::Bool(b) => out.push_str(if *b { "true" } else { "false" }),
        Cell::Empty => {}
    }
}

/// The I/O error inside a CSV writer's error (a closed pipe stays a closed pipe).
fn io_error(e: csv::Error) -> std::io::Error {
    match e.into_kind() {
        csv::ErrorKind::Io(e) => e,
        other => std::io::Error::other(format!("{other:?}")),
    }
}

/// A CSV table written row by row to any writer, with the same header and cell formatting
/// as [`Table`]'s CSV: for outputs too long to hold in memory (`synth` of 1e7 rows).
pub struct CsvRows<W: Write> {
    writer: csv::Writer<W>,
    width: usize,
    /// Room for one cell's text.
    cell: String,
}

impl<W: Write> CsvRows<W> {
    /// Writes the header row.
    pub fn new(out: W, columns: &[&str]) -> std::io::Result<Self> {
        let mut writer = csv::Writer::from_writer(out);
        writer.write_record(columns).map_err(io_error)?;
        Ok(Self {
            writer,
            width: columns.len(),
            cell: String::new(),
        })
    }

    /// Writes one row; it must have one cell per column.
    pub fn push(&mut self, row: &[Cell]) -> std::io::Result<()> {
        debug_assert_eq!(row.len(), self.width, "row width");
        for c in row {
            self.cell.clear();
            push_csv_cell(c, &mut self.cell);
            self.writer.write_field(&self.cell).map_err(io_error)?;
        }
        self.writer.write_record(None::<&[u8]>).map_err(io_error)
    }

    /// Flushes and returns the writer.
    pub fn finish(self) -> std::io::Result<W> {
        self.writer.into_inner().map_err(|e| e.into_error())
    }
}

/// An output file written through a temporary file in the same folder and renamed into
/// place by [`AtomicFile::commit`]: an interrupted run leaves no half-written file. Dropping
/// it without committing removes the temporary file.
pub struct AtomicFile {
    path: std::path::PathBuf,
    tmp: std::io::BufWriter<tempfile::NamedTempFile>,
    force: bool,
}

impl AtomicFile {
    /// Starts writing `path`; refuses an existing file unless `force`, and anything that is
    /// not a regular file whatever `force` says (see [`check_file_target`]).
    pub fn create(path: &Path, force: bool) -> Result<Self> {
        check_file_target(path, force, &[])?;
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        let tmp = tempfile::NamedTempFile::new_in(dir).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Ok(Self {
            path: path.to_path_buf(),
            tmp: std::io::BufWriter::new(tmp),
            force,
        })
    }

    /// Where the file goes.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Appends bytes.
    pub fn write(&mut self, bytes: &[u8]) -> Result<()> {
        self.tmp.write_all(bytes).map_err(|source| Error::Io {
            path: self.path.clone(),
            source,
        })
    }

    /// Flushes, syncs and renames the file into place.
    pub fn commit(self) -> Result<()> {
        let path = self.path;
        let io = |source| Error::Io {
            path: path.clone(),
            source,
        };
        let tmp = self.tmp.into_inner().map_err(|e| io(e.into_error()))?;
        // A temporary file is private (0600); the output gets the usual mode, or keeps the
        // mode of the file it replaces.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = std::fs::metadata(&path).map_or(0o644, |m| m.permissions().mode() & 0o7777);
            tmp.as_file()
                .set_permissions(std::fs::Permissions::from_mode(mode))
                .map_err(io)?;
        }
        tmp.as_file().sync_all().map_err(io)?;
        if self.force {
            tmp.persist(&path).map_err(|e| io(e.error))?;
        } else {
            tmp.persist_noclobber(&path).map_err(|e| io(e.error))?;
        }
        Ok(())
    }
}

/// Whether `a` and `b` name the same existing file (the same resolved path, or on Unix the
/// same device and inode: a hard link).
fn same_file(a: &Path, b: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if let (Ok(x), Ok(y)) = (std::fs::metadata(a), std::fs::metadata(b)) {
            return x.dev() == y.dev() && x.ino() == y.ino();
        }
    }
    crate::report::folder::resolved(a) == crate::report::folder::resolved(b)
}

/// Checks that `path` may be written as an output file: a missing path, or (with `force`) a
/// regular file that is none of `inputs`. Symbolic links, FIFOs, device nodes and folders are
/// refused whatever `force` says, and so is an output that is one of the command's inputs.
pub fn check_file_target(path: &Path, force: bool, inputs: &[&Path]) -> Result<()> {
    let meta = match std::fs::symlink_metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(source) => {
            return Err(Error::Io {
                path: path.to_path_buf(),
                source,
            })
        }
    };
    let unsafe_output = |reason: &str| Error::UnsafeOutput {
        path: path.to_path_buf(),
        reason: reason.to_string(),
    };
    let kind = meta.file_type();
    if kind.is_symlink() {
        return Err(unsafe_output(
            "is a symbolic link; stallfit writes only regular files (give the link's target)",
        ));
    }
    if kind.is_dir() {
        return Err(unsafe_output("is a folder, not a file"));
    }
    if !kind.is_file() {
        return Err(unsafe_output(
            "is not a regular file (a FIFO, socket or device); stallfit writes only regular files",
        ));
    }
    if inputs.iter().any(|i| same_file(path, i)) {
        return Err(unsafe_output(
            "is one of this command's inputs; write the output elsewhere",
        ));
    }
    if !force {
        return Err(Error::WouldOverwrite {
            path: path.to_path_buf(),
        });
    }
    Ok(())
}

/// Writing through [`AtomicFile::write`]; errors name no path (the caller's does).
impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.tmp.write(buf)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.tmp.flush()
    }
}

/// Writes `contents` to `path` atomically (see [`AtomicFile`]). Refuses to replace an
/// existing file unless `force`.
pub fn write_atomically(path: &Path, contents: &[u8], force: bool) -> Result<()> {
    let mut f = AtomicFile::create(path, force)?;
    f.write(contents)?;
    f.commit()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Table {
        let mut t = Table::new(&["case", "c0", "k"]);
        t.push(vec!["1".into(), 0.25.into(), Cell::Empty]);
        t.push(vec!["a,b".into(), (-1.5).into(), 0.1.into()]);
        t
    }

    #[test]
    fn json_is_serde_json_s_pretty_array_of_sorted_objects() {
        // The direct writer against serde_json's own rendering of the same rows as maps: keys
        // sorted, a repeated column keeping its last cell, escapes, integers, booleans, nulls,
        // numbers rounded to 15 digits, and the empty table.
        let mut t = Table::new(&["zeta", "alpha", "note", "alpha", "n", "ok"]);
        t.push(vec![
            (0.1 + 0.2).into(),
            1.0.into(),
            "say \"hi\"\n\tµ".into(),
            2.5e-7.into(),
            Cell::Integer(-3),
            true.into(),
        ]);
        t.push(vec![
            f64::INFINITY.into(),
            Cell::Empty,
            "".into(),
            1500.0.into(),
            Cell::Integer(7),
            false.into(),
        ]);
        let maps: Vec<serde_json::Map<String, serde_json::Value>> = t
            .rows
            .iter()
            .map(|row| {
                t.columns
                    .iter()
                    .zip(row)
                    .map(|(k, c)| {
                        let v = match c {
                            Cell::Text(s) => serde_json::Value::String(s.clone()),
                            Cell::Number(x) => {
                                serde_json::Number::from_f64(without_float_noise(*x))
                                    .map_or(serde_json::Value::Null, serde_json::Value::Number)
                            }
                            Cell::Integer(i) => serde_json::Value::Number((*i).into()),
                            Cell::Bool(b) => serde_json::Value::Bool(*b),
                            Cell::Empty => serde_json::Value::Null,
                        };
                        (k.clone(), v)
                    })
                    .collect()
            })
            .collect();
        let want = serde_json::to_string_pretty(&maps).unwrap() + "\n";
        assert_eq!(t.render(OutputFormat::Json), want);
        let empty = Table::new(&["a"]);
        assert_eq!(
            empty.render(OutputFormat::Json),
            serde_json::to_string_pretty(&Vec::<serde_json::Value>::new()).unwrap() + "\n"
        );
    }

    #[test]
    fn renders_every_format() {
        let t = sample();
        assert_eq!(
            t.render(OutputFormat::Csv),
            "case,c0,k\n1,0.25,\n\"a,b\",-1.5,0.1\n"
        );
        let j: serde_json::Value = serde_json::from_str(&t.render(OutputFormat::Json)).unwrap();
        assert_eq!(j[1]["case"], "a,b");
        assert!(j[0]["k"].is_null());
        let md = t.render(OutputFormat::Md);
        assert!(md.starts_with("| case | c0 | k |\n|---|---|---|\n| 1 | 0.2500 |  |"));
    }

    #[test]
    fn atomic_write_refuses_to_overwrite() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.csv");
        write_atomically(&p, b"one", false).unwrap();
        let e = write_atomically(&p, b"two", false).unwrap_err();
        assert!(matches!(e, Error::WouldOverwrite { .. }));
        assert_eq!(std::fs::read(&p).unwrap(), b"one");
        write_atomically(&p, b"two", true).unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        // Only the target is left behind: no temporary files.
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }
}
