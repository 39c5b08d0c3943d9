//! Extrapolation said out loud (issue 40, item 5): a fit file records the span of mean angle
//! and amplitude it was fitted on, and `validate`, `model` and the flutter commands say when
//! they predict outside it. The spans are those of the bundled manifest
//! (`data/synthetic/cases.csv`): cases 1-3 at α0 = 9.8, αv = 9.9 deg, k 0.104-0.253; cases
//! 4-5 at α0 = 14.9, αv = 9.9 deg, case 6 at α0 = 14.7, αv = 14.0 deg.

mod common;
use common::{bundled, stallfit, stderr, stdout};
use std::path::Path;

/// Writes a manifest of the bundled cases whose labels are in `cases`, with absolute paths.
fn manifest(dir: &Path, name: &str, cases: &[&str]) {
    let text = std::fs::read_to_string(bundled("cases.csv")).unwrap();
    let mut out = String::from("case,file,alpha0_deg,alphav_deg,k\n");
    for line in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let cells: Vec<&str> = line.split(',').collect();
        if cases.contains(&cells[0]) {
            let file = bundled(cells[1]);
            out += &format!("{},{},{}\n", cells[0], file.display(), cells[2..].join(","));
        }
    }
    std::fs::write(dir.join(name), out).unwrap();
}

#[test]
fn predictions_outside_the_fitted_span_are_flagged() {
    let dir = tempfile::tempdir().unwrap();
    manifest(dir.path(), "low.csv", &["1", "2", "3"]);
    manifest(dir.path(), "high.csv", &["4", "5", "6"]);
    let o = stallfit(
        &["validate", "--train", "low.csv", "--test", "high.csv"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    // Trained at α0 = 9.8 deg only: every prediction at 14.7-14.9 deg is outside in mean
    // angle, case 6 (αv = 14 deg against 9.9) in amplitude too; their k (0.104, 0.153) lie
    // within the training span 0.104-0.253.
    let text = stdout(&o);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let (case, outside) = (
        header.iter().position(|h| *h == "case").unwrap(),
        header.iter().position(|h| *h == "outside_data").unwrap(),
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 6, "{text}");
    for r in &rows {
        let want = if r[case] == "6" {
            "mean_angle_deg;amplitude_deg"
        } else {
            "mean_angle_deg"
        };
        assert_eq!(r[outside], want, "{r:?}");
    }
    assert!(
        stderr(&o).contains("6 of 6 predictions lie outside the span")
            && stderr(&o).contains("mean_angle_deg 6, amplitude_deg 2"),
        "{}",
        stderr(&o)
    );
    // The same fit predicting its own training cases says nothing of the kind.
    let o = stallfit(
        &["validate", "--train", "low.csv", "--test", "low.csv"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        !stderr(&o).contains("outside the fitted data"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn model_and_flutter_say_when_they_leave_the_fitted_span() {
    let dir = tempfile::tempdir().unwrap();
    manifest(dir.path(), "low.csv", &["1", "2", "3"]);
    let o = stallfit(
        &["fit", "--harmonics", "low.csv", "--out", "low.toml"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let fit = std::fs::read_to_string(dir.path().join("low.toml")).unwrap();
    let spans: toml::Table = toml::from_str(&fit).unwrap();
    let range = &spans["provenance"]["data_range"];
    let span = |key: &str| -> Vec<f64> {
        range[key]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_float().unwrap())
            .collect()
    };
    assert_eq!(span("mean_angle_deg"), [9.8, 9.8]);
    assert_eq!(span("amplitude_deg"), [9.9, 9.9]);

    let model = |a0: &str, av: &str, k: &str| {
        let o = stallfit(
            &[
                "model",
                "--fit",
                "low.toml",
                "--alpha0-deg",
                a0,
                "--alphav-deg",
                av,
                "--k",
                k,
            ],
            dir.path(),
        );
        assert!(o.status.success(), "{}", stderr(&o));
        stderr(&o)
    };
    let e = model("14.9", "9.9", "0.104");
    assert!(
        e.contains("the motion's mean_angle_deg 14.900 outside the fit's data (mean_angle_deg 9.800-9.800)"),
        "{e}"
    );
    let e = model("9.8", "9.9", "0.4");
    assert!(e.contains("the motion's k 0.400 outside"), "{e}");
    assert!(
        !e.contains("mean_angle_deg") && !e.contains("amplitude_deg"),
        "{e}"
    );
    // At a training case's own motion nothing is outside.
    assert!(!model("9.8", "9.9", "0.151").contains("outside"));

    // The thesis wing's linear flutter lies above the fitted k: Table 1's rows, 12.95 Hz at
    // 21.7 m/s and the like, are at k = ω b / U near 0.27, past the data's 0.253.
    let o = stallfit(&["flutter", "linear", "--fit", "low.toml"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("linear flutter: ")
            && stderr(&o).contains("outside the fit's data (k 0.104-0.253)"),
        "{}",
        stderr(&o)
    );
    // The static path from wind-off at 5 deg root angle starts at a 5-deg stall-station
    // angle, outside the one mean angle (9.8 deg) the fit saw; a steady state has no k.
    let o = stallfit(
        &[
            "flutter",
            "statics",
            "--fit",
            "low.toml",
            "--root-angle-deg",
            "5",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("static path: ") && e.contains("(mean_angle_deg 9.800-9.800)"),
        "{e}"
    );
    assert!(!e.contains("static path: ") || !e.contains("at k "), "{e}");

    // A limit-cycle branch starts at 0.5 deg stall-station amplitude, far below the 9.9 deg
    // the fit saw.
    let o = stallfit(
        &[
            "flutter",
            "lco",
            "--fit",
            "low.toml",
            "--root-angle-deg",
            "5",
            "--max-amplitude-deg",
            "4",
            "--no-stability",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("solution(s) at amplitude_deg 0.500-4.000, outside the fit's data (amplitude_deg 9.900-9.900)"),
        "{}",
        stderr(&o)
    );
}
