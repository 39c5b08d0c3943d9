//! The `harmonics` command's output: one row per file and coefficient.

use super::output::{Cell, Table};
use crate::signal::extract::LoopHarmonics;

/// Harmonics of loop files as a table:
/// `file,coefficient,alpha0_deg,alphav_deg,k,c0,s1,c1,s2,c2` (docs/DESIGN.md), then `s3,c3,...`
/// for more harmonics, `cycles`, `rms_residual` (the loop's rms about its series), `range`
/// (largest minus smallest sample), and the standard error of every coefficient
/// (`c0_se,s1_se,...`; empty where the scatter is unknown, as for one phase-averaged cycle),
/// and, when any record says its flow (a database run), `mach,reynolds`. `k` is the given
/// value, else the measured one (or the run record's), else empty.
pub fn harmonics_table(results: &[LoopHarmonics], k: Option<f64>) -> Table {
    let harmonics = results
        .iter()
        .flat_map(|r| r.coefficients.iter().map(|c| c.series.harmonics()))
        .max()
        .unwrap_or(2)
        .max(2);
    let mut coeff_names = vec!["c0".to_string()];
    for m in 1..=harmonics {
        coeff_names.push(format!("s{m}"));
        coeff_names.push(format!("c{m}"));
    }
    let mut columns: Vec<String> = ["file", "coefficient", "alpha0_deg", "alphav_deg", "k"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    columns.extend(coeff_names.iter().cloned());
    columns.push("cycles".into());
    columns.push("rms_residual".into());
    columns.push("range".into());
    columns.extend(coeff_names.iter().map(|c| format!("{c}_se")));
    let flow = results
        .iter()
        .any(|r| r.flow.mach.is_some() || r.flow.reynolds.is_some());
    if flow {
        columns.push("mach".into());
        columns.push("reynolds".into());
    }
    let mut t = Table {
        columns,
        rows: Vec::new(),
        digits: 4,
    };
    for r in results {
        for c in &r.coefficients {
            let mut row: Vec<Cell> = vec![
                r.path.display().to_string().into(),
                c.name.clone().into(),
                r.alpha0_rad.map(f64::to_degrees).into(),
                r.alphav_rad.map(f64::to_degrees).into(),
                k.or(r.reduced_frequency).into(),
            ];
            let pad = |v: Vec<f64>| -> Vec<Cell> {
                (0..coeff_names.len())
                    .map(|j| v.get(j).copied().into())
                    .collect()
            };
            row.extend(pad(c.series.to_vec()));
            row.push(r.cycles.into());
            row.push(c.rms_residual.into());
            row.push(c.range.into());
            row.extend(pad(c.standard_error.clone()));
            if flow {
                row.push(r.flow.mach.into());
                row.push(r.flow.reynolds.into());
            }
            t.push(row);
        }
    }
    t
}
