//! The Glasgow dynamic-stall database runs in ../shared/data/glasgow1991, read in their own
//! format by the real binary, against an independent least-squares Fourier fit written here
//! from the raw columns (skipped, visibly, when the data are absent).

use std::path::{Path, PathBuf};
use std::process::Command;

fn glasgow_dir() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/glasgow1991");
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!(
            "SKIPPED: ../shared/data/glasgow1991 is not present; the Glasgow reader checks did not run"
        );
        None
    }
}

fn coefficient_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_string_lossy().ends_with("_coeffs.dat"))
        .collect();
    files.sort();
    files
}

/// Least squares by the normal equations and Gaussian elimination with partial pivoting:
/// the coefficients of `1, sin θ, cos θ, ..., sin Hθ, cos Hθ` (unweighted).
#[allow(clippy::needless_range_loop)] // index arithmetic of the elimination, kept plain
fn fourier_fit(theta: &[f64], y: &[f64], harmonics: usize) -> Vec<f64> {
    let m = 1 + 2 * harmonics;
    let basis = |t: f64| -> Vec<f64> {
        let mut b = vec![1.0];
        for h in 1..=harmonics {
            b.push((h as f64 * t).sin());
            b.push((h as f64 * t).cos());
        }
        b
    };
    let mut a = vec![vec![0.0; m + 1]; m];
    for (t, v) in theta.iter().zip(y) {
        let b = basis(*t);
        for i in 0..m {
            for j in 0..m {
                a[i][j] += b[i] * b[j];
            }
            a[i][m] += b[i] * v;
        }
    }
    for c in 0..m {
        let p = (c..m)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap();
        a.swap(c, p);
        for r in 0..m {
            if r != c {
                let f = a[r][c] / a[c][c];
                for k in c..=m {
                    a[r][k] -= f * a[c][k];
                }
            }
        }
    }
    (0..m).map(|i| a[i][m] / a[i][i]).collect()
}

/// The series written in the pitch phase `ψ = θ + ξ`: harmonic `h` turns by `h ξ`.
fn to_pitch_phase(x: &[f64], xi: f64) -> Vec<f64> {
    let mut out = vec![x[0]];
    for h in 1..=(x.len() - 1) / 2 {
        let (s, c) = (x[2 * h - 1], x[2 * h]);
        let (sn, cs) = (h as f64 * xi).sin_cos();
        out.push(s * cs + c * sn);
        out.push(-s * sn + c * cs);
    }
    out
}

/// The raw columns of a coefficient file: cycle angle (rad), α (deg), C_N, C_T, C_M.
fn raw_columns(path: &Path) -> [Vec<f64>; 5] {
    let mut cols: [Vec<f64>; 5] = Default::default();
    for line in std::fs::read_to_string(path).unwrap().lines() {
        if line.trim_start().starts_with('%') || line.trim().is_empty() {
            continue;
        }
        for (c, v) in cols.iter_mut().zip(line.split_whitespace()) {
            c.push(v.parse().unwrap());
        }
    }
    cols
}

/// The rms of α about its own first harmonic over its amplitude.
fn alpha_residual_share(theta: &[f64], alpha: &[f64]) -> f64 {
    let x = fourier_fit(theta, alpha, 1);
    let ss: f64 = theta
        .iter()
        .zip(alpha)
        .map(|(t, a)| (a - x[0] - x[1] * t.sin() - x[2] * t.cos()).powi(2))
        .sum();
    (ss / theta.len() as f64).sqrt() / x[1].hypot(x[2])
}

#[test]
fn harmonics_of_every_glasgow_run_match_an_independent_fit_and_the_corrupt_run_is_refused() {
    let Some(dir) = glasgow_dir() else { return };
    let files = coefficient_files(&dir);
    assert!(files.len() >= 70, "{} runs", files.len());
    // The database's README: at least one record is corrupt (its incidence is not one
    // sinusoidal cycle). Sort the runs by that criterion here, independently of the tool.
    let (good, corrupt): (Vec<_>, Vec<_>) = files.iter().partition(|f| {
        let c = raw_columns(f);
        alpha_residual_share(&c[0], &c[1]) < 0.10
    });
    assert!(!corrupt.is_empty(), "the README names a corrupt record");
    for f in &corrupt {
        let o = Command::new(env!("CARGO_BIN_EXE_stallfit"))
            .arg("harmonics")
            .arg(f)
            .output()
            .unwrap();
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{} was accepted", f.display());
        assert!(
            e.contains("not one sinusoidal cycle") && e.contains(&*f.to_string_lossy()),
            "{e}"
        );
    }
    let o = Command::new(env!("CARGO_BIN_EXE_stallfit"))
        .arg("harmonics")
        .args(&good)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    assert_eq!(rows.len(), 5 * good.len());
    for f in &good {
        let [theta, alpha_deg, cn, ct, cm] = raw_columns(f);
        let a = fourier_fit(&theta, &alpha_deg, 2);
        let xi = a[2].atan2(a[1]);
        let alpha: Vec<f64> = alpha_deg.iter().map(|d| d.to_radians()).collect();
        let cl: Vec<f64> = (0..alpha.len())
            .map(|i| cn[i] * alpha[i].cos() + ct[i] * alpha[i].sin())
            .collect();
        let cd: Vec<f64> = (0..alpha.len())
            .map(|i| cn[i] * alpha[i].sin() - ct[i] * alpha[i].cos())
            .collect();
        // The run information block (fields 20-22: Reynolds number, Mach number, k).
        let info =
            std::fs::read_to_string(f.to_string_lossy().replace("_coeffs.dat", ".dat")).unwrap();
        let block: Vec<f64> = info
            .lines()
            .next()
            .unwrap()
            .split_whitespace()
            .map(|v| v.parse().unwrap())
            .collect();
        let name = f.to_string_lossy();
        let mine: Vec<&Vec<String>> = rows.iter().filter(|r| r[col("file")] == name).collect();
        assert_eq!(mine.len(), 5, "{name}");
        for (coefficient, values) in [
            ("cl", &cl),
            ("cd", &cd),
            ("cn", &cn),
            ("ct", &ct),
            ("cm", &cm),
        ] {
            let r = mine
                .iter()
                .find(|r| r[col("coefficient")] == coefficient)
                .unwrap_or_else(|| panic!("{name}: no {coefficient} row"));
            let num = |c: &str| -> f64 { r[col(c)].parse().unwrap() };
            let want = to_pitch_phase(&fourier_fit(&theta, values, 2), xi);
            for (j, c) in ["c0", "s1", "c1", "s2", "c2"].iter().enumerate() {
                assert!(
                    (num(c) - want[j]).abs() < 1e-9,
                    "{name} {coefficient} {c}: {} against {}",
                    num(c),
                    want[j]
                );
            }
            assert!((num("alpha0_deg") - a[0]).abs() < 1e-9, "{name}");
            assert!(
                (num("alphav_deg") - a[1].hypot(a[2])).abs() < 1e-9,
                "{name}"
            );
            assert!((num("k") - block[21]).abs() < 1e-12, "{name}");
            assert!((num("mach") - block[20]).abs() < 1e-12, "{name}");
            assert!((num("reynolds") - block[19]).abs() < 1e-6, "{name}");
            // One phase-averaged cycle: its cycle-to-cycle scatter is unknown, not zero.
            assert_eq!(r[col("c0_se")], "", "{name}");
        }
    }
}

#[test]
fn a_glasgow_run_read_as_plain_phase_is_refused_for_its_phase_offset() {
    // Issue: converted to phase_rad without re-referencing, a run was accepted and wrong (the
    // cycle angle is 2-54 deg from the pitch phase). A phase column that α's own first
    // harmonic contradicts is refused, naming the shift.
    let Some(dir) = glasgow_dir() else { return };
    let raw = std::fs::read_to_string(dir.join("11012212_coeffs.dat")).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let converted: String = raw
        .lines()
        .map(|l| {
            if l.starts_with('%') {
                "phase_rad,alpha_deg,cn,ct,cm".to_string()
            } else {
                l.split_whitespace().collect::<Vec<_>>().join(",")
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(tmp.path().join("run.csv"), converted).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_stallfit"))
        .args(["harmonics", "run.csv"])
        .current_dir(tmp.path())
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(
        e.contains("not the pitch phase") && e.contains("cycle_angle_rad"),
        "{e}"
    );
}
