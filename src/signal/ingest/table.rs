//! A loop record held in memory: named columns of numbers.

use super::header::canonical_name;
use crate::error::{data_error, Result};
use std::path::PathBuf;

/// A loop record in memory: columns named as a loop file's header names them (`phase_deg`,
/// `time_s` or `cycle_angle_rad`, or none for a traced loop; `alpha_deg` or `alpha_rad`; `cl`,
/// `cm`, ...), each with one value per sample. [`super::LoopReader::from_table`] reads it
/// exactly as the file with that header and those rows.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopTable {
    /// What names the record in errors (a file name, or for example `<arrays>`).
    pub name: PathBuf,
    /// The columns, each a name and its values, all of one length.
    pub columns: Vec<(String, Vec<f64>)>,
}

impl LoopTable {
    /// A table of `columns`, named `name` in errors.
    pub fn new(name: impl Into<PathBuf>, columns: Vec<(String, Vec<f64>)>) -> Self {
        Self {
            name: name.into(),
            columns,
        }
    }

    /// Samples (rows): the length of the columns.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, |c| c.1.len())
    }

    /// The canonical header of the table after checking it: a column at least, names unique,
    /// every column as long as the first.
    pub(super) fn check(&self) -> Result<Vec<String>> {
        if self.columns.is_empty() {
            return Err(data_error(
                &self.name,
                1,
                None,
                "the table has no columns".into(),
            ));
        }
        let headers: Vec<String> = self.columns.iter().map(|c| canonical_name(&c.0)).collect();
        crate::error::unique_columns(&headers, &self.name)?;
        let rows = self.rows();
        if let Some((name, v)) = self.columns.iter().find(|c| c.1.len() != rows) {
            return Err(data_error(
                &self.name,
                1,
                Some(name),
                format!(
                    "the column has {} values where `{}` has {rows}",
                    v.len(),
                    self.columns[0].0
                ),
            ));
        }
        Ok(headers)
    }
}
