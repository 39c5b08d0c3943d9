//! Helpers the binary tests share: running the binary and reading what it printed.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the built binary with `args` in `dir`.
pub fn stallfit(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_stallfit"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the binary runs")
}

/// The Table 5 branch at `root_deg` of `family` (0.5 to 16 deg by 0.5), with its model.
pub fn table5_branch(
    root_deg: f64,
    family: stallfit::flutter::branches::BranchFamily,
) -> (
    stallfit::flutter::harmonic_balance::FlutterModel,
    Vec<stallfit::flutter::branches::LimitCyclePoint>,
) {
    let wing = stallfit::structure::Wing::chen1993();
    let aero = stallfit::aero::FitTable::chen1993_table5().model();
    let branch = stallfit::flutter::branches::limit_cycle_branch_ended(
        &wing,
        aero,
        root_deg.to_radians(),
        16f64.to_radians(),
        0.5f64.to_radians(),
        family,
        &Default::default(),
    )
    .unwrap();
    (
        stallfit::flutter::harmonic_balance::FlutterModel::new(&wing, aero, root_deg.to_radians())
            .unwrap(),
        branch.points,
    )
}

/// What a run printed on standard error.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// What a run printed on standard output.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// A file of the bundled loops, `data/synthetic/NAME`.
pub fn bundled(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("data/synthetic")
        .join(name)
}

/// Fit-case rows of the harmonics `stallfit model` gives with the fit file `fit` (in `dir`)
/// for every motion `(alpha0_deg, alphav_deg, k)`: `case,coefficient,alpha0_deg,alphav_deg,k,`
/// then `extra` (a cell of a column of the caller's, e.g. the Mach number, with its comma),
/// then `c0,s1,c1,s2,c2`; cases numbered from `first`.
pub fn model_case_rows(
    dir: &Path,
    fit: &str,
    motions: &[(f64, f64, f64)],
    first: usize,
    extra: &str,
) -> String {
    let mut out = String::new();
    for (i, (a0, av, k)) in motions.iter().enumerate() {
        let (a0, av, k) = (a0.to_string(), av.to_string(), k.to_string());
        let o = stallfit(
            &[
                "model",
                "--fit",
                fit,
                "--alpha0-deg",
                &a0,
                "--alphav-deg",
                &av,
                "--k",
                &k,
            ],
            dir,
        );
        assert!(o.status.success(), "{}", stderr(&o));
        for row in stdout(&o).lines().skip(1) {
            out.push_str(&format!(
                "{},{},{a0},{av},{k},{extra}{}\n",
                first + i,
                &row[..2],
                &row[3..]
            ));
        }
    }
    out
}
