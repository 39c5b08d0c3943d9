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

use crate::aero::PitchOscillation;
use crate::error::{data_error, Error, Result};
use std::path::{Path, PathBuf};

/// One loop file and the oscillation it was measured at.
///
/// The row's motion becomes a [`PitchOscillation`] once its reduced frequency is known:
/// given in the row, or measured from a time history with the row's semi-chord and speed
/// ([`LoopSpec::motion`]). Until then the row holds the pitch angles and the `k` it gives.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopSpec {
    /// Case label (cases group files).
    pub case: String,
    /// The loop file.
    pub file: PathBuf,
    /// Mean angle of the pitch motion, radians (the `alpha0_deg` column).
    pub alpha0_rad: f64,
    /// Amplitude of the pitch motion, radians (the `alphav_deg` column).
    pub alphav_rad: f64,
    /// Reduced frequency `k = ω b / U`, when the row gives it.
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
        let (alpha0_deg, alphav_deg) =
            (required(c_a0, "alpha0_deg")?, required(c_av, "alphav_deg")?);
        for (column, v) in [("alpha0_deg", alpha0_deg), ("alphav_deg", alphav_deg)] {
            crate::aero::check_angle_deg(column, v)
                .map_err(|e| data_error(path, line, Some(column), e.to_string()))?;
        }
        if alphav_deg <= 0.0 {
            return Err(data_error(
                path,
                line,
                Some("alphav_deg"),
                format!("{alphav_deg}: the amplitude must be positive"),
            ));
        }
        let spec = LoopSpec {
            case,
            file: base.join(file),
            alpha0_rad: alpha0_deg.to_radians(),
            alphav_rad: alphav_deg.to_radians(),
            reduced_frequency: number(c_k, "k")?,
            semichord_m: number(c_b, "semichord_m")?,
            speed_mps: number(c_u, "speed_mps")?,
            mach: number(c_mach, "mach")?,
            reynolds: number(c_re, "reynolds")?,
            manifest: path.to_path_buf(),
            line,
        };
        check_flow_and_k(&spec, path, line)?;
        check_same_motion(&out, &spec, path, line)?;
        out.push(spec);
    }
    if out.is_empty() {
        return Err(data_error(path, 1, None, "no loops listed".into()));
    }
    Ok(out)
}

/// A row's Mach and Reynolds numbers in range, and its k positive (or, for a time history,
/// its semi-chord and speed given instead).
fn check_flow_and_k(spec: &LoopSpec, path: &Path, line: u64) -> Result<()> {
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
    Ok(())
}

/// The rows of one case agree on its motion.
fn check_same_motion(out: &[LoopSpec], spec: &LoopSpec, path: &Path, line: u64) -> Result<()> {
    let differs = |a: f64, b: f64| (a - b).abs() > 1e-9 * a.abs().max(1.0);
    let k_differs = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(a), Some(b)) => differs(a, b),
        (None, None) => false,
        _ => true,
    };
    if let Some(other) = out.iter().find(|o| {
        o.case == spec.case
            && (differs(o.alpha0_rad.to_degrees(), spec.alpha0_rad.to_degrees())
                || differs(o.alphav_rad.to_degrees(), spec.alphav_rad.to_degrees())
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
    Ok(())
}

impl LoopSpec {
    /// The row's pitch motion at its own `k`, else at `measured_k` (a time history's, from
    /// the row's semi-chord and speed); an error naming the loop file when neither is known.
    pub fn motion(&self, measured_k: Option<f64>) -> Result<PitchOscillation> {
        let k = self
            .reduced_frequency
            .or(measured_k)
            .ok_or_else(|| Error::Data {
                path: self.file.clone(),
                line: 1,
                column: Some("k".into()),
                message: "no reduced frequency: give k in the manifest".into(),
            })?;
        PitchOscillation::from_radians(self.alpha0_rad, self.alphav_rad, k)
    }
}

/// Whether the CSV file at `path` is a manifest (its header names a `file` column and no
/// coefficient column) rather than a loop file or a harmonics table. An unreadable file is
/// none: its reader says why.
pub fn is_manifest(path: &Path) -> bool {
    let Ok(text) = crate::error::read_text(path) else {
        return false;
    };
    let Ok((_, headers)) = crate::error::csv_with_header(&text, path) else {
        return false;
    };
    headers.iter().any(|h| h == "file")
        && !headers.iter().any(|h| h == "coefficient")
        && !headers
            .iter()
            .any(|h| crate::signal::ingest::KNOWN_COEFFICIENTS.contains(&h.as_str()))
}

/// Reads the manifest at `path`.
///
/// ```
/// // The bundled manifest of the six Table 6 loops.
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/data/synthetic/cases.csv");
/// let rows = stallfit::prelude::read_manifest(path.as_ref())?;
/// assert_eq!(rows.len(), 6);
/// // Table 6, case 1: α0 = 9.8 deg, αv = 9.9 deg, k = 0.104.
/// let motion = rows[0].motion(None)?;
/// assert!((motion.alpha0_rad.to_degrees() - 9.8).abs() < 1e-12);
/// assert!((motion.reduced_frequency - 0.104).abs() < 1e-12);
/// # Ok::<(), stallfit::Error>(())
/// ```
pub fn read_manifest(path: &Path) -> Result<Vec<LoopSpec>> {
    let text = crate::error::read_text(path)?;
    parse_manifest(&text, path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_row_becomes_a_pitch_oscillation_once_its_k_is_known() {
        // A time-history row without k (its semi-chord and speed give k from the measured
        // frequency): no motion until a k is measured; the row's own k wins over a measured
        // one; the angles are the columns' degrees in radians, exactly.
        let p = Path::new("/data/loops/cases.csv");
        let specs = parse_manifest(
            "case,file,alpha0_deg,alphav_deg,k,semichord_m,speed_mps\n1,a.csv,14.9,9.9,,0.305,41.2\n2,b.csv,10,5,0.1,,\n",
            p,
        )
        .unwrap();
        let e = specs[0].motion(None).unwrap_err().to_string();
        assert!(e.contains("a.csv") && e.contains("`k`"), "{e}");
        let m = specs[0].motion(Some(0.02)).unwrap();
        let bits = |x: f64| x.to_bits();
        assert_eq!(bits(m.alpha0_rad), bits(14.9f64.to_radians()));
        assert_eq!(bits(m.alphav_rad), bits(9.9f64.to_radians()));
        assert_eq!(bits(m.reduced_frequency), bits(0.02));
        let given = specs[1].motion(Some(0.3)).unwrap().reduced_frequency;
        assert_eq!(bits(given), bits(0.1));
    }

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
