//! Reference values from the thesis (Tables 1, 3, 5, 6 and 7), shipped in `data/chen1993/`
//! with their source and built into the binary: facts the tables and tests compare with.

use crate::aero::PitchOscillation;
use crate::error::{Error, Result};
pub use crate::signal::Coefficient;
use crate::signal::HarmonicSet;
use serde::Deserialize;
use std::path::Path;

/// Text of `data/chen1993/table6.csv` (thesis Table 6).
pub const TABLE6_CSV: &str = include_str!("../data/chen1993/table6.csv");
/// Text of `data/chen1993/table7.csv` (thesis Table 7).
pub const TABLE7_CSV: &str = include_str!("../data/chen1993/table7.csv");

/// One oscillation case of Table 6: its number and its pure pitch `α = α0 + αv sin kτ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PitchCase {
    /// Case number (1-6).
    pub case: u32,
    /// The pitch motion (printed in degrees, held in radians).
    pub motion: PitchOscillation,
}

/// One row of `data/chen1993/table6.csv` as printed (degrees).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Table6Record {
    case: u32,
    alpha0_deg: f64,
    alphav_deg: f64,
    k: f64,
}

/// Which kind of row of Table 7 a harmonic set is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Table7Source {
    /// Fourier analysis of the measured loops (McAlister et al. 1982).
    Experimental,
    /// The thesis's analytical ONERA result.
    Thesis,
}

/// One row of Table 7.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Table7Row {
    /// Case number of Table 6.
    pub case: u32,
    /// C_L or C_M.
    pub coefficient: Coefficient,
    /// Experimental or analytical.
    pub source: Table7Source,
    /// The printed harmonics.
    pub harmonics: HarmonicSet,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Table7Record {
    case: u32,
    coefficient: Coefficient,
    source: Table7Source,
    c0: f64,
    s1: f64,
    c1: f64,
    s2: f64,
    c2: f64,
}

/// Parses a CSV text with `#` comment lines into records, naming `path` and the line of a
/// bad record.
fn parse_csv<R: serde::de::DeserializeOwned>(text: &str, path: &Path) -> Result<Vec<R>> {
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    reader
        .deserialize()
        .map(|r| {
            r.map_err(|e| Error::Data {
                path: path.to_path_buf(),
                line: e.position().map_or(0, |p| p.line()),
                column: None,
                message: e.to_string(),
            })
        })
        .collect()
}

/// The six cases of Table 6, from `data/chen1993/table6.csv`.
pub fn table6() -> Vec<PitchCase> {
    let records: Vec<Table6Record> = parse_csv(TABLE6_CSV, Path::new("data/chen1993/table6.csv"))
        .expect("the bundled data/chen1993/table6.csv is valid");
    records
        .into_iter()
        .map(|r| PitchCase {
            case: r.case,
            motion: PitchOscillation::from_degrees(r.alpha0_deg, r.alphav_deg, r.k)
                .expect("the bundled Table 6 motions are valid"),
        })
        .collect()
}

/// The printed rows of Table 7, from `data/chen1993/table7.csv`.
pub fn table7() -> Vec<Table7Row> {
    let records: Vec<Table7Record> = parse_csv(TABLE7_CSV, Path::new("data/chen1993/table7.csv"))
        .expect("the bundled data/chen1993/table7.csv is valid");
    records
        .into_iter()
        .map(|r| Table7Row {
            case: r.case,
            coefficient: r.coefficient,
            source: r.source,
            harmonics: HarmonicSet {
                c0: r.c0,
                s1: r.s1,
                c1: r.c1,
                s2: r.s2,
                c2: r.c2,
            },
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bundled_tables_are_complete() {
        // Table 6 has six cases; Table 7 has C_L experimental and analytical rows and C_M
        // experimental rows for each.
        assert_eq!(table6().len(), 6);
        assert_eq!(table3().len(), 5);
        assert_eq!(table5().len(), 9);
        let t7 = table7();
        assert_eq!(t7.len(), 18);
        for case in 1..=6 {
            let n = t7.iter().filter(|r| r.case == case).count();
            assert_eq!(n, 3, "case {case}");
        }
    }
}

/// Text of `data/chen1993/table3.csv` (thesis Table 3).
pub const TABLE3_CSV: &str = include_str!("../data/chen1993/table3.csv");
/// Text of `data/chen1993/table5.csv` (thesis Table 5).
pub const TABLE5_CSV: &str = include_str!("../data/chen1993/table5.csv");

/// One printed value of Table 3 (a modal integral) or Table 5 (a fitting parameter).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PrintedValue {
    /// Table 5's section (`lift`, `moment`); absent for Table 3.
    #[serde(default)]
    pub section: Option<String>,
    /// `I1`..`I5` (Table 3) or the fit file's parameter name (Table 5).
    #[serde(alias = "integral")]
    pub parameter: String,
    /// The printed value.
    pub value: f64,
}

/// The printed modal integrals of Table 3, from `data/chen1993/table3.csv`.
pub fn table3() -> Vec<PrintedValue> {
    parse_csv(TABLE3_CSV, Path::new("data/chen1993/table3.csv"))
        .expect("the bundled data/chen1993/table3.csv is valid")
}

/// The printed fitting parameters of Table 5, from `data/chen1993/table5.csv`.
pub fn table5() -> Vec<PrintedValue> {
    parse_csv(TABLE5_CSV, Path::new("data/chen1993/table5.csv"))
        .expect("the bundled data/chen1993/table5.csv is valid")
}

/// Text of `data/chen1993/table1.csv` (thesis Table 1).
pub const TABLE1_CSV: &str = include_str!("../data/chen1993/table1.csv");

/// One printed row of Table 1.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Table1Row {
    /// The method.
    pub method: crate::flutter::linear::LinearMethod,
    /// Reduced frequency at flutter.
    pub k: f64,
    /// Flutter speed, m/s.
    pub flutter_speed_mps: f64,
    /// Flutter frequency, Hz.
    pub flutter_frequency_hz: f64,
    /// Divergence speed, m/s.
    pub divergence_speed_mps: f64,
}

/// The printed rows of Table 1, from `data/chen1993/table1.csv`.
pub fn table1() -> Vec<Table1Row> {
    parse_csv(TABLE1_CSV, Path::new("data/chen1993/table1.csv"))
        .expect("the bundled data/chen1993/table1.csv is valid")
}
