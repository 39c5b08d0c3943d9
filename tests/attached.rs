//! The linear coefficients identified from attached loops (issue 40, item 1): synthetic
//! harmonics of the linear ONERA equations (eqs 3.2-3.3) with known coefficients, every cycle
//! below the prior's stall angle (10 deg), come back through `stallfit fit`.

mod common;
use common::{stallfit, stderr};
use std::path::Path;

/// The pitch motions: mean angle, amplitude (deg) and k, every cycle within ±9 deg.
const MOTIONS: [(f64, f64, f64); 8] = [
    (0.0, 2.0, 0.05),
    (2.0, 3.0, 0.1),
    (4.0, 2.0, 0.2),
    (5.0, 4.0, 0.15),
    (6.0, 3.0, 0.3),
    (-2.0, 3.0, 0.08),
    (3.0, 5.0, 0.12),
    (1.0, 1.0, 0.25),
];

/// The truth: Table 5's file with the lift's s2, s3, λ1, λ2, slope and camber constant, and
/// the moment's slope (+0.06 per radian: the aerodynamic centre 0.01 chord ahead of the
/// quarter chord) and s2, s3 changed.
fn truth() -> String {
    let table5 = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("fits/chen1993-table5.toml"),
    )
    .unwrap();
    let (lift, moment) = table5.split_at(table5.find("[moment]").unwrap());
    let lift = lift
        .replace("s2 = 1.571", "s2 = 1.3")
        .replace("s3 = 0.0", "s3 = 0.4")
        .replace("lambda1 = 0.15", "lambda1 = 0.2")
        .replace("lambda2 = 0.55", "lambda2 = 0.6")
        .replace(
            "slope_per_rad = 6.28",
            "slope_per_rad = 5.9\nzero_angle_coefficient = 0.05",
        );
    let moment = moment
        .replace("s2 = -0.589", "s2 = -0.5")
        .replace("s3 = -0.786", "s3 = -0.7")
        .replace("slope_per_rad = 0.0", "slope_per_rad = 0.06");
    format!("{lift}{moment}").replace("schema_version = 1", "schema_version = 2")
}

/// The harmonics of `truth` (a fit file's text) for every motion, as a fit-case table (by
/// `stallfit model`).
fn cases(dir: &Path, truth: &str) -> String {
    std::fs::write(dir.join("truth.toml"), truth).unwrap();
    let header = "case,coefficient,alpha0_deg,alphav_deg,k,c0,s1,c1,s2,c2\n";
    format!(
        "{header}{}",
        common::model_case_rows(dir, "truth.toml", &MOTIONS, 1, "")
    )
}

fn section(fit: &toml::Table, name: &str) -> toml::Table {
    fit[name].as_table().unwrap().clone()
}

fn number(t: &toml::Table, key: &str) -> f64 {
    t.get(key).and_then(|v| v.as_float()).unwrap_or(0.0)
}

#[test]
fn attached_loops_give_back_their_linear_coefficients() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("cases.csv"), cases(dir.path(), &truth())).unwrap();
    let free = "a0,alpha1,b1,r10,r12,r20,r22,r30,r32,cz0,s2,s3,lambda1,lambda2";
    let o = stallfit(
        &[
            "fit",
            "--harmonics",
            "cases.csv",
            "--free",
            free,
            "--out",
            "fit.toml",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let fit: toml::Table =
        toml::from_str(&std::fs::read_to_string(dir.path().join("fit.toml")).unwrap()).unwrap();
    let lift = section(&fit, "lift");
    // The values written into truth.toml, to 1e-6 (noise-free harmonics printed to 15
    // digits). s1 is not free: in pure pitch only s1 + s3 is seen.
    for (key, want) in [
        ("s1", 3.142),
        ("s2", 1.3),
        ("s3", 0.4),
        ("lambda1", 0.2),
        ("lambda2", 0.6),
        ("slope_per_rad", 5.9),
        ("zero_angle_coefficient", 0.05),
    ] {
        let got = number(&lift, key);
        assert!(
            (got - want).abs() < 1e-6,
            "lift {key}: {got} against {want}"
        );
    }
    let moment = section(&fit, "moment");
    for (key, want) in [
        ("s2", -0.5),
        ("s3", -0.7),
        ("slope_per_rad", 0.06),
        ("zero_angle_coefficient", 0.0),
    ] {
        let got = number(&moment, key);
        assert!(
            (got - want).abs() < 1e-6,
            "moment {key}: {got} against {want}"
        );
    }
    // The fit file says which cases carried them.
    let details = fit["provenance"]["details"]["lift"]["linear_coefficients"]
        .as_str()
        .unwrap()
        .to_string();
    assert!(
        details.starts_with("identified from 8 attached cases"),
        "{details}"
    );
}

#[test]
fn an_attached_moment_slope_is_fitted_without_freeing_the_linear_coefficients() {
    // The default free set: the moment's static slope and C_M0 come from the attached loops
    // as they are (+0.06 per radian and 0, the values written into truth.toml; the lift's
    // own truth differs from the prior's linear coefficients, so only the moment is checked).
    let dir = tempfile::tempdir().unwrap();
    let truth = truth()
        .replace("s2 = -0.5", "s2 = -0.589")
        .replace("s3 = -0.7", "s3 = -0.786");
    let cm: String = cases(dir.path(), &truth)
        .lines()
        .enumerate()
        .filter(|(i, l)| *i == 0 || l.contains(",cm,"))
        .map(|(_, l)| format!("{l}\n"))
        .collect();
    std::fs::write(dir.path().join("cm.csv"), cm).unwrap();
    let o = stallfit(
        &["fit", "--harmonics", "cm.csv", "--out", "fit.toml"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let fit: toml::Table =
        toml::from_str(&std::fs::read_to_string(dir.path().join("fit.toml")).unwrap()).unwrap();
    let slope = number(&section(&fit, "moment"), "slope_per_rad");
    assert!((slope - 0.06).abs() < 1e-6, "moment slope {slope}");
}
