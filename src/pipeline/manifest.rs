//! The pipeline's list of loops: which file holds which oscillation.
//!
//! A manifest is a CSV file with one row per loop file:
//!
//! ```text
//! case,file,alpha0_deg,alphav_deg,k
//! 1,table6_case1.csv,9.8,9.9,0.104
//! ```
//!
//! `file` is relative to the manifest's folder (or absolute). Rows of the same `case` may
//! name several files (McAlister's frames keep C_L and C_M in separate files); they must
//! agree on the motion. `k` may be left empty for a time history when the optional columns
//! `semichord_m` and `speed_mps` are given. The optional columns `mach` and `reynolds` give
//! the flow of each run. Lines starting with `#` are comments.

use crate::error::{data_error, Result};
use std::path::{Path, PathBuf};

/// One loop file and the oscillation it was measured at.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopSpec {
    /// Case label (cases group files).
    pub case: String,
    /// The loop file.
    pub file: PathBuf,
    /// Mean angle of the pitch motion, degrees.
    pub alpha0_deg: f64,
    /// Amplitude of the pitch motion, degrees.
    pub alphav_deg: f64,
    /// Reduced frequency `k = ω b / U`, when given.
    pub reduced_frequency: Option<f64>,
    /// Semi-chord, m (for a time history without `k`).
    pub semichord_m: Option<f64>,
    /// Flow speed, m/s (for a time history without `k`).
    pub speed_mps: Option<f64>,
    /// Free-stream Mach number of the run, when given (optional column `mach`).
    pub mach: Option<f64>,
    /// Reynolds number of the run, when given (optional column `reynolds`).
    pub reynolds: Option<f64>,
    /// The manifest the row is in.
    pub manifest: PathBuf,
    /// Line of the manifest the row is on.
    pub line: u64,
}

/// Reads a manifest's text; `path` names it in errors and anchors relative file names.
pub fn parse_manifest(text: &str, path: &Path) -> Result<Vec<LoopSpec>> {
    let (mut reader, headers) = crate::error::csv_with_header(text, path)?;
    let col = |name: &str| headers.iter().position(|h| h == name);
    let need = |name: &str| {
        col(name).ok_or_else(|| {
            data_error(
                path,
                1,
                Some(name),
                format!(
                    "missing column (a manifest needs case,file,alpha0_deg,alphav_deg,k; the header has: {})",
                    headers.join(", ")
                ),
            )
        })
    };
    let (c_case, c_file, c_a0, c_av) = (
        need("case")?,
        need("file")?,
        need("alpha0_deg")?,
        need("alphav_deg")?,
    );
    let (c_k, c_b, c_u) = (col("k"), col("semichord_m"), col("speed_mps"));
    let (c_mach, c_re) = (col("mach"), col("reynolds"));
    let base = path.parent().unwrap_or(Path::new("."));
    let mut out: Vec<LoopSpec> = Vec::new();
    for rec in reader.records() {
        let (line, rec) = crate::error::csv_record(rec, path, headers.len())?;
        let text = |i: usize| rec.get(i).unwrap_or("");
        let number = |i: Option<usize>, name: &str| -> Result<Option<f64>> {
            match i {
                Some(i) => crate::error::csv_number(text(i), path, line, name),
                None => Ok(None),
            }
        };
        let required = |i: usize, name: &str| -> Result<f64> {
            number(Some(i), name)?
                .ok_or_else(|| data_error(path, line, Some(name), "empty cell".into()))
        };
        let case = text(c_case).to_string();
        if case.is_empty() {
            return Err(data_error(path, line, Some("case"), "empty cell".into()));
        }
        let file = text(c_file);
        if file.is_empty() {
            return Err(data_error(path, line, Some("file"), "empty cell".into()));
        }
        let spec = LoopSpec {
            case,
            file: base.join(file),
            alpha0_deg: required(c_a0, "alpha0_deg")?,
            alphav_deg: required(c_av, "alphav_deg")?,
            reduced_frequency: number(c_k, "k")?,
            semichord_m: number(c_b, "semichord_m")?,
            speed_mps: number(c_u, "speed_mps")?,
            mach: number(c_mach, "mach")?,
            reynolds: number(c_re, "reynolds")?,
            manifest: path.to_path_buf(),
            line,
        };
        for (column, v) in [
            ("alpha0_deg", spec.alpha0_deg),
            ("alphav_deg", spec.alphav_deg),
        ] {
            crate::aero::check_angle_deg(column, v)
                .map_err(|e| data_error(path, line, Some(column), e.to_string()))?;
        }
        if spec.alphav_deg <= 0.0 {
            return Err(data_error(
                path,
                line,
                Some("alphav_deg"),
                format!("{}: the amplitude must be positive", spec.alphav_deg),
            ));
        }
        if let Some(m) = spec.mach {
            if !(0.0..1.0).contains(&m) {
                return Err(data_error(
                    path,
                    line,
                    Some("mach"),
                    format!("{m}: the Mach number must be in [0, 1)"),
                ));
            }
        }
        if let Some(re) = spec.reynolds {
            if re <= 0.0 {
                return Err(data_error(
                    path,
                    line,
                    Some("reynolds"),
                    format!("{re}: the Reynolds number must be positive"),
                ));
            }
        }
        match spec.reduced_frequency {
            Some(k) if k <= 0.0 => {
                return Err(data_error(
                    path,
                    line,
                    Some("k"),
                    format!("{k}: the reduced frequency must be positive"),
                ))
            }
            None if spec.semichord_m.is_none() || spec.speed_mps.is_none() => {
                return Err(data_error(
                    path,
                    line,
                    Some("k"),
                    "empty: give k, or semichord_m and speed_mps for a time history".into(),
                ))
            }
            _ => {}
        }
        let differs = |a: f64, b: f64| (a - b).abs() > 1e-9 * a.abs().max(1.0);
        let k_differs = |a: Option<f64>, b: Option<f64>| match (a, b) {
            (Some(a), Some(b)) => differs(a, b),
            (None, None) => false,
            _ => true,
        };
        if let Some(other) = out.iter().find(|o| {
            o.case == spec.case
                && (differs(o.alpha0_deg, spec.alpha0_deg)
                    || differs(o.alphav_deg, spec.alphav_deg)
                    || k_differs(o.reduced_frequency, spec.reduced_frequency))
        }) {
            return Err(data_error(
                path,
                line,
                Some("case"),
                format!(
                    "case `{}` has another motion on line {} (rows of one case must agree)",
                    spec.case, other.line
                ),
            ));
        }
        out.push(spec);
    }
    if out.is_empty() {
        return Err(data_error(path, 1, None, "no loops listed".into()));
    }
    Ok(out)
}

/// Reads the manifest at `path`.
pub fn read_manifest(path: &Path) -> Result<Vec<LoopSpec>> {
    let text = crate::error::read_text(path)?;
    parse_manifest(&text, path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_resolve_against_the_manifest_folder_and_bad_rows_are_named() {
        let p = Path::new("/data/loops/cases.csv");
        let specs = parse_manifest(
            "# two files of one case\ncase,file,alpha0_deg,alphav_deg,k\n8019,cl.csv,10,9.9,0.104\n8019,/abs/cm.csv,10,9.9,0.104\n",
            p,
        )
        .unwrap();
        assert_eq!(specs.len(), 2);
        assert_eq!(specs[0].file, Path::new("/data/loops/cl.csv"));
        assert_eq!(specs[1].file, Path::new("/abs/cm.csv"));
        let bad = [
            ("case,file,alpha0_deg,alphav_deg\n1,a.csv,1,2\n", "`k`"),
            (
                "case,file,alpha0_deg,alphav_deg,k\n1,a.csv,1,x,0.1\n",
                "alphav_deg",
            ),
            (
                "case,file,alpha0_deg,alphav_deg,k\n1,a.csv,1,2,-0.1\n",
                "`k`",
            ),
            (
                "case,file,alpha0_deg,alphav_deg,k\n1,a.csv,1,2,0.1\n1,b.csv,1,3,0.1\n",
                "line 3",
            ),
            ("case,alpha0_deg,alphav_deg,k\n", "`file`"),
        ];
        for (text, what) in bad {
            let e = parse_manifest(text, p).unwrap_err().to_string();
            assert!(e.contains("cases.csv") && e.contains(what), "{e}");
        }
    }
}
