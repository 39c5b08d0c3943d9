//! `--r-mode auto` (issue 40, item 4): the fit keeps the r mode of the lower K-fold
//! prediction error. The oracle is `validate` run in each mode on its own: the criterion for
//! a harmonics table (no loop floors) is the rms over the held-out cases of their
//! `harmonic_rms` column, and auto must keep the mode whose value is lower and record both.

mod common;
use common::{stallfit, stderr, stdout};
use std::path::Path;

/// The thesis's twelve measured harmonic sets (Table 7 experimental, six cases).
fn table7() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data/chen1993/table7_experimental.csv")
}

/// rms of the `harmonic_rms` column of a `validate` per-case table.
fn pooled_harmonic_rms(csv: &str) -> f64 {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "harmonic_rms").unwrap();
    let v: Vec<f64> = lines
        .map(|l| l.split(',').nth(col).unwrap().parse().unwrap())
        .collect();
    (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
}

#[test]
fn auto_keeps_the_mode_that_validate_finds_predicts_better() {
    let dir = tempfile::tempdir().unwrap();
    let t7 = table7();
    let t7 = t7.to_str().unwrap();
    let error_of = |mode: &str| {
        let o = stallfit(
            &["validate", t7, "--folds", "5", "--r-mode", mode],
            dir.path(),
        );
        assert!(o.status.success(), "{}", stderr(&o));
        pooled_harmonic_rms(&stdout(&o))
    };
    let (frozen, instantaneous) = (error_of("frozen"), error_of("instantaneous"));
    let o = stallfit(
        &[
            "fit",
            "--harmonics",
            t7,
            "--r-mode",
            "auto",
            "--out",
            "auto.toml",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(dir.path().join("auto.toml")).unwrap();
    let fit: toml::Table = toml::from_str(&text).unwrap();
    let choice = &fit["provenance"]["details"]["r_mode_choice"];
    let want = if instantaneous < frozen {
        "instantaneous"
    } else {
        "frozen"
    };
    assert_eq!(choice["kept"].as_str(), Some(want), "{choice:?}");
    assert_eq!(choice["folds"].as_integer(), Some(5));
    assert_eq!(
        choice["criterion"].as_str(),
        Some("rms harmonic error (c0, s1, c1)")
    );
    for (key, value) in [("frozen", frozen), ("instantaneous", instantaneous)] {
        let recorded = choice[key].as_float().unwrap();
        assert!(
            (recorded - value).abs() < 1e-9,
            "{key}: {recorded} vs {value}"
        );
    }
    // The file's own mode is the kept one (a frozen fit writes no r_mode key).
    let r_mode = fit
        .get("r_mode")
        .and_then(|v| v.as_str())
        .unwrap_or("frozen");
    assert_eq!(r_mode, want);
    assert!(
        stderr(&o).contains(&format!("r_mode auto: kept {want} by 5-fold")),
        "{}",
        stderr(&o)
    );
}

#[test]
fn auto_keeps_the_frozen_model_when_too_few_cases_to_cross_validate() {
    let dir = tempfile::tempdir().unwrap();
    // Cases 1 and 2 of Table 7: two cases, fewer than the three a K-fold choice needs.
    let text = std::fs::read_to_string(table7()).unwrap();
    let rows: String = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .enumerate()
        .filter(|(i, l)| *i == 0 || l.starts_with("1,") || l.starts_with("2,"))
        .map(|(_, l)| format!("{l}\n"))
        .collect();
    std::fs::write(dir.path().join("two.csv"), rows).unwrap();
    let o = stallfit(
        &[
            "fit",
            "--harmonics",
            "two.csv",
            "--r-mode",
            "auto",
            "--accept-poor-fit",
            "--out",
            "two.toml",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("r_mode auto: kept frozen: fewer than 3 cases"),
        "{}",
        stderr(&o)
    );
    let fit: toml::Table =
        toml::from_str(&std::fs::read_to_string(dir.path().join("two.toml")).unwrap()).unwrap();
    assert_eq!(
        fit["provenance"]["details"]["r_mode_choice"]["kept"].as_str(),
        Some("frozen")
    );
}
