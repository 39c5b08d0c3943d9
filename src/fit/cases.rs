//! The fit's input: harmonic sets of oscillation cases, read from a harmonics CSV file.

use crate::aero::PitchOscillation;
use crate::error::{data_error, Result};
use crate::signal::HarmonicSet;
use std::path::Path;

/// One measured case: pure pitch `α = α0 + αv sin kτ` and the harmonics of one coefficient.
#[derive(Debug, Clone, PartialEq)]
pub struct FitCase {
    /// Label (the `case` column, else the `file` column, else the line number).
    pub label: String,
    /// `cl` or `cm`.
    pub coefficient: crate::signal::Coefficient,
    /// The pitch motion the case was measured at.
    pub motion: PitchOscillation,
    /// Measured harmonics.
    pub harmonics: HarmonicSet,
    /// Line of the file it came from.
    pub line: u64,
    /// The measured loop's rms about its own harmonic series (the floor of any model with
    /// these harmonics), when known.
    pub loop_floor: Option<f64>,
    /// The measured loop's range (largest minus smallest sample), when known.
    pub loop_range: Option<f64>,
    /// The flow the case was measured in, where known.
    pub flow: crate::signal::extract::FlowConditions,
}

/// The columns a fit case needs, in the order the fit-case table writes them after `case`.
pub const FIT_CASE_COLUMNS: [&str; 9] = [
    "coefficient",
    "alpha0_deg",
    "alphav_deg",
    "k",
    "c0",
    "s1",
    "c1",
    "s2",
    "c2",
];

/// Reads the fit cases of the harmonics table at `path` (see [`parse_fit_cases`]).
pub fn read_fit_cases(path: &Path) -> Result<Vec<FitCase>> {
    parse_fit_cases(&crate::error::read_text(path)?, path)
}

/// Parses fit cases from CSV text with the columns of `stallfit harmonics`
/// (`coefficient,alpha0_deg,alphav_deg,k,c0,s1,c1,s2,c2`, plus optional `case` and `file`,
/// and `rms_residual`, `range`, `mach`, `reynolds` where the table has them).
/// Refuses missing cells, non-finite numbers, `k <= 0`, amplitudes `<= 0`, and two rows of
/// the same coefficient at the same (α0, αv, k) and Mach number with different harmonics.
pub fn parse_fit_cases(text: &str, path: &Path) -> Result<Vec<FitCase>> {
    let (mut reader, headers) = crate::error::csv_with_header(text, path)?;
    let columns = CaseColumns::find(&headers, path)?;
    let mut cases: Vec<FitCase> = Vec::new();
    for rec in reader.records() {
        let (line, rec) = crate::error::csv_record(rec, path, headers.len())?;
        cases.push(columns.row(&rec, line, path)?.to_case(line, path)?);
    }
    collect_fit_cases(cases, path)
}

/// One fit case as values, before its checks: a row of a harmonics table, or the same
/// numbers held in memory. [`FitCaseRow::to_case`] checks it as [`parse_fit_cases`] checks
/// every row it reads.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FitCaseRow {
    /// The case's label (`line N` when `None`).
    pub label: Option<String>,
    /// The coefficient's name (`cl`, `cm`, `cn`, ...).
    pub coefficient: String,
    /// Mean angle α0, degrees.
    pub alpha0_deg: f64,
    /// Amplitude αv, degrees (positive).
    pub alphav_deg: f64,
    /// Reduced frequency k (positive).
    pub k: f64,
    /// The harmonics `c0, s1, c1, s2, c2`.
    pub harmonics: [f64; 5],
    /// The loop's rms about its two-harmonic series, where known.
    pub loop_floor: Option<f64>,
    /// The measured loop's range, where known.
    pub loop_range: Option<f64>,
    /// Mach number, where known.
    pub mach: Option<f64>,
    /// Reynolds number, where known.
    pub reynolds: Option<f64>,
}

impl FitCaseRow {
    /// The fit case, its coefficient, motion and harmonics checked; `line` and `origin` name it
    /// in errors.
    pub fn to_case(&self, line: u64, origin: &Path) -> Result<FitCase> {
        let coefficient = coefficient_of(&self.coefficient, line, origin)?;
        for (name, v) in [
            ("alpha0_deg", self.alpha0_deg),
            ("alphav_deg", self.alphav_deg),
            ("k", self.k),
        ]
        .into_iter()
        .chain(FIT_CASE_COLUMNS[4..].iter().copied().zip(self.harmonics))
        {
            if !v.is_finite() {
                return Err(data_error(
                    origin,
                    line,
                    Some(name),
                    format!("`{v}` is not a finite number"),
                ));
            }
        }
        let motion = motion_of(self.alpha0_deg, self.alphav_deg, self.k, line, origin)?;
        let h = HarmonicSet::from_array(self.harmonics);
        let peak = h.c0.abs() + h.s1.hypot(h.c1) + h.s2.hypot(h.c2);
        crate::signal::plausibility::check_coefficient_peak(
            origin,
            line,
            coefficient.name(),
            peak,
        )?;
        Ok(FitCase {
            label: self
                .label
                .clone()
                .filter(|s| !s.is_empty())
                .unwrap_or_else(|| format!("line {line}")),
            coefficient,
            motion,
            harmonics: h,
            line,
            loop_floor: self.loop_floor,
            loop_range: self.loop_range,
            flow: crate::signal::extract::FlowConditions {
                mach: self.mach,
                reynolds: self.reynolds,
                speed_mps: None,
            },
        })
    }
}

/// The cases of a set, as [`parse_fit_cases`] keeps them: a case repeated with the same
/// harmonics is one case; the same coefficient at the same motion and Mach number with other
/// harmonics is an error naming both lines. `origin` names the set in errors.
pub fn collect_fit_cases(rows: Vec<FitCase>, origin: &Path) -> Result<Vec<FitCase>> {
    let mut cases: Vec<FitCase> = Vec::new();
    for case in rows {
        if let Some(other) = cases.iter().find(|c| {
            c.coefficient == case.coefficient
                && (c.motion.alpha0_rad - case.motion.alpha0_rad).abs() < 1e-12
                && (c.motion.alphav_rad - case.motion.alphav_rad).abs() < 1e-12
                && (c.motion.reduced_frequency - case.motion.reduced_frequency).abs() < 1e-12
                && c.flow.mach == case.flow.mach
        }) {
            if other.harmonics.max_abs_diff(&case.harmonics) > 1e-12 {
                return Err(data_error(
                    origin,
                    case.line,
                    None,
                    format!("inconsistent cases: line {} has the same coefficient, α0, αv, k and Mach number with different harmonics", other.line),
                ));
            }
            continue;
        }
        cases.push(case);
    }
    if cases.is_empty() {
        return Err(data_error(origin, 1, None, "no cases".into()));
    }
    Ok(cases)
}

/// Where a harmonics table holds each column of a fit case.
struct CaseColumns {
    /// The [`FIT_CASE_COLUMNS`], in their order.
    required: Vec<usize>,
    /// `case`, else `file`: the case's label.
    label: Option<usize>,
    rms_residual: Option<usize>,
    range: Option<usize>,
    mach: Option<usize>,
    reynolds: Option<usize>,
}

impl CaseColumns {
    /// The columns of `headers`; a missing required column is an error naming it.
    fn find(headers: &[String], path: &Path) -> Result<Self> {
        let col = |name: &str| headers.iter().position(|h| h == name);
        let required = FIT_CASE_COLUMNS
            .iter()
            .map(|name| {
                col(name).ok_or_else(|| {
                    data_error(
                        path,
                        1,
                        Some(name),
                        format!("missing column (the header has: {})", headers.join(", ")),
                    )
                })
            })
            .collect::<Result<_>>()?;
        Ok(CaseColumns {
            required,
            label: col("case").or_else(|| col("file")),
            rms_residual: col("rms_residual"),
            range: col("range"),
            mach: col("mach"),
            reynolds: col("reynolds"),
        })
    }

    /// The values of one row (numbers parsed; an empty required cell is an error naming it).
    fn row(&self, rec: &csv::StringRecord, line: u64, path: &Path) -> Result<FitCaseRow> {
        let cell = |i: usize| -> Result<f64> {
            let name = FIT_CASE_COLUMNS[i];
            let text = rec.get(self.required[i]).unwrap_or("");
            crate::error::csv_number(text, path, line, name)?.ok_or_else(|| {
                data_error(
                    path,
                    line,
                    Some(name),
                    "empty cell: every case needs all of α0, αv, k and the five harmonics".into(),
                )
            })
        };
        let number = |c: Option<usize>, name: &str| -> Result<Option<f64>> {
            match c {
                Some(i) => crate::error::csv_number(rec.get(i).unwrap_or(""), path, line, name),
                None => Ok(None),
            }
        };
        let coefficient = rec.get(self.required[0]).unwrap_or("").to_string();
        // The coefficient is checked first, as a row is read left to right.
        coefficient_of(&coefficient, line, path)?;
        Ok(FitCaseRow {
            label: self.label.and_then(|c| rec.get(c)).map(str::to_string),
            coefficient,
            alpha0_deg: cell(1)?,
            alphav_deg: cell(2)?,
            k: cell(3)?,
            harmonics: [cell(4)?, cell(5)?, cell(6)?, cell(7)?, cell(8)?],
            loop_floor: number(self.rms_residual, "rms_residual")?,
            loop_range: number(self.range, "range")?,
            mach: number(self.mach, "mach")?,
            reynolds: number(self.reynolds, "reynolds")?,
        })
    }
}

/// The coefficient a row names.
fn coefficient_of(name: &str, line: u64, path: &Path) -> Result<crate::signal::Coefficient> {
    if name.is_empty() {
        return Err(data_error(
            path,
            line,
            Some("coefficient"),
            "empty cell".into(),
        ));
    }
    crate::signal::Coefficient::parse(name).ok_or_else(|| {
        data_error(
            path,
            line,
            Some("coefficient"),
            format!(
                "`{name}` is no coefficient stallfit knows ({})",
                crate::signal::ingest::KNOWN_COEFFICIENTS.join(", ")
            ),
        )
    })
}

/// A row's pitch oscillation (degrees in), with k and the amplitude checked.
fn motion_of(a0: f64, av: f64, k: f64, line: u64, path: &Path) -> Result<PitchOscillation> {
    if k <= 0.0 {
        return Err(data_error(
            path,
            line,
            Some("k"),
            format!("k = {k}: the reduced frequency must be positive"),
        ));
    }
    if let Some(reason) = crate::signal::plausibility::reduced_frequency_problem(k) {
        return Err(data_error(
            path,
            line,
            Some("k"),
            format!("k = {k}: {reason}"),
        ));
    }
    if av <= 0.0 {
        return Err(data_error(
            path,
            line,
            Some("alphav_deg"),
            format!("αv = {av}: the amplitude must be positive"),
        ));
    }
    PitchOscillation::from_degrees(a0, av, k)
        .map_err(|e| data_error(path, line, Some("alphav_deg"), e.to_string()))
}
