//! The `stallfit` binary run for real, in a temporary folder.

mod common;
use common::{stallfit, stderr, stdout};

use std::path::Path;

const TABLE5: &str = include_str!("../fits/chen1993-table5.toml");

#[test]
fn tables_7_has_the_contract_columns_and_every_row() {
    let dir = tempfile::tempdir().unwrap();
    let o = stallfit(&["tables", "7"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let mut lines = text.lines();
    // Columns from docs/DESIGN.md, "The command line".
    assert_eq!(
        lines.next().unwrap(),
        "case,coefficient,alpha0_deg,alphav_deg,k,source,c0,s1,c1,s2,c2"
    );
    // Six cases: C_L experimental, thesis, model; C_M experimental, model.
    assert_eq!(lines.count(), 30);
    for format in ["json", "md"] {
        let o = stallfit(&["tables", "7", "--format", format], dir.path());
        assert!(o.status.success(), "{}", stderr(&o));
    }
}

#[test]
fn model_prints_both_coefficients_and_loops() {
    let dir = tempfile::tempdir().unwrap();
    let args = [
        "model",
        "--alpha0-deg",
        "9.8",
        "--alphav-deg",
        "9.9",
        "--k",
        "0.104",
    ];
    let o = stallfit(&args, dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "coefficient,c0,s1,c1,s2,c2");
    assert!(lines[1].starts_with("cl,") && lines[2].starts_with("cm,"));
    // Case 1 of Table 7, analytical C0 = 0.632 (thesis Appendix B).
    let c0: f64 = lines[1].split(',').nth(1).unwrap().parse().unwrap();
    assert!((c0 - 0.632).abs() < 0.0025, "{c0}");

    let mut with_loop = args.to_vec();
    with_loop.extend(["--loop", "24"]);
    let o = stallfit(&with_loop, dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.starts_with("phase_deg,alpha_deg,cl,cm\n"));
    assert_eq!(text.lines().count(), 25);
    // The first point is at phase 0, where α = α0 = 9.8°.
    let first: Vec<f64> = text
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert!(first[0].abs() < 1e-12 && (first[1] - 9.8).abs() < 1e-9);
}

#[test]
fn bad_numbers_are_refused_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    for (alpha0, alphav, k, named) in [
        ("9.8", "9.9", "0", "`k`"),
        ("9.8", "9.9", "-0.1", "`k`"),
        ("9.8", "-1", "0.1", "`alphav_deg`"),
        ("nan", "9.9", "0.1", "`alpha0_deg`"),
        ("9.8", "inf", "0.1", "`alphav_deg`"),
    ] {
        let o = stallfit(
            &[
                "model",
                "--alpha0-deg",
                alpha0,
                "--alphav-deg",
                alphav,
                "--k",
                k,
                "--out",
                "out.csv",
            ],
            dir.path(),
        );
        assert!(!o.status.success());
        assert!(stderr(&o).contains(named), "{}", stderr(&o));
        assert!(!dir.path().join("out.csv").exists());
    }
}

#[test]
fn a_broken_fit_file_is_named_with_its_key() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (TABLE5.replace("r12 =", "r21 ="), "r21"),
        (TABLE5.replace("s3 = 0.0\n", ""), "s3"),
        (
            TABLE5.replace("stall_angle_deg = 10.0", "stall_angle_deg = -5"),
            "lift.stall_angle_deg",
        ),
        (
            TABLE5.replace("r_parabolas = \"lift\"", "r_parabolas = \"lfit\""),
            "lfit",
        ),
    ];
    for (i, (text, named)) in cases.iter().enumerate() {
        let name = format!("bad{i}.toml");
        std::fs::write(dir.path().join(&name), text).unwrap();
        let o = stallfit(
            &["tables", "7", "--fit", &name, "--out", "t7.csv"],
            dir.path(),
        );
        assert!(!o.status.success(), "case {i} accepted");
        let e = stderr(&o);
        assert!(e.contains(named) && e.contains(&name), "case {i}: {e}");
        assert!(!dir.path().join("t7.csv").exists());
    }
}

#[test]
fn out_never_overwrites_without_force() {
    let dir = tempfile::tempdir().unwrap();
    let o = stallfit(&["tables", "6", "--out", "t6.csv"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let first = std::fs::read_to_string(dir.path().join("t6.csv")).unwrap();
    assert!(first.starts_with("case,alpha0_deg,alphav_deg,k\n1,9.8,9.9,0.104\n"));
    let o = stallfit(
        &["tables", "6", "--out", "t6.csv", "--format", "md"],
        dir.path(),
    );
    assert!(!o.status.success());
    assert!(stderr(&o).contains("--force"));
    assert_eq!(
        std::fs::read_to_string(dir.path().join("t6.csv")).unwrap(),
        first
    );
    let o = stallfit(
        &[
            "tables", "6", "--out", "t6.csv", "--format", "md", "--force",
        ],
        dir.path(),
    );
    assert!(o.status.success());
    assert!(std::fs::read_to_string(dir.path().join("t6.csv"))
        .unwrap()
        .starts_with("| case |"));
}

#[test]
fn synth_then_harmonics_round_trips_through_the_binary() {
    let dir = tempfile::tempdir().unwrap();
    let o = stallfit(
        &[
            "synth",
            "--alpha0-deg",
            "14.9",
            "--alphav-deg",
            "9.9",
            "--k",
            "0.153",
            "--layout",
            "time",
            "--semichord-m",
            "0.305",
            "--speed-mps",
            "12",
            "--cycles",
            "4",
            "--out",
            "loop.csv",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = stallfit(
        &[
            "harmonics",
            "loop.csv",
            "--semichord-m",
            "0.305",
            "--speed-mps",
            "12",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].starts_with("file,coefficient,alpha0_deg,alphav_deg,k,c0,s1,c1,s2,c2"));
    let cells: Vec<&str> = lines[1].split(',').collect();
    assert_eq!(cells[1], "cl");
    // Case 5 of Table 6 (α0 14.9°, αv 9.9°, k 0.153); thesis Table 7 analytical
    // C_L: 0.764 0.620 0.468 0.051 0.009 (within the 0.0025 of the model's reproduction).
    let num = |i: usize| cells[i].parse::<f64>().unwrap();
    assert!(
        (num(2) - 14.9).abs() < 1e-9
            && (num(3) - 9.9).abs() < 1e-9
            && (num(4) - 0.153).abs() < 1e-9
    );
    for (i, thesis) in [0.764, 0.620, 0.468, 0.051, 0.009].iter().enumerate() {
        assert!(
            (num(5 + i) - thesis).abs() < 0.0025,
            "coefficient {i}: {}",
            num(5 + i)
        );
    }
}

#[test]
fn harmonics_refuses_a_bad_file_and_names_it() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("bad.csv"), "phase_deg,cl\n0,1\n10,zz\n").unwrap();
    let o = stallfit(&["harmonics", "bad.csv", "--out", "h.csv"], dir.path());
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("bad.csv") && e.contains("line 3") && e.contains("`cl`"),
        "{e}"
    );
    assert!(!dir.path().join("h.csv").exists());
}

#[test]
fn bundled_synthetic_examples_are_what_synth_makes() {
    // data/synthetic/case1_phase_exact.csv is `stallfit synth` output (data/synthetic/make.sh):
    // regenerating it gives the same bytes.
    let dir = tempfile::tempdir().unwrap();
    let o = stallfit(
        &[
            "synth",
            "--alpha0-deg",
            "9.8",
            "--alphav-deg",
            "9.9",
            "--k",
            "0.104",
            "--cycles",
            "3",
            "--samples-per-cycle",
            "64",
        ],
        dir.path(),
    );
    assert!(o.status.success());
    let bundled = include_str!("../data/synthetic/case1_phase_exact.csv");
    assert_eq!(stdout(&o), bundled);
}

#[test]
fn flutter_linear_and_tables_1_3_follow_the_contract() {
    let dir = tempfile::tempdir().unwrap();
    let o = stallfit(&["flutter", "linear"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    // docs/DESIGN.md columns first.
    assert!(text.starts_with(
        "method,theodorsen,k,flutter_speed_mps,flutter_frequency_hz,divergence_speed_mps"
    ));
    assert_eq!(text.lines().count(), 4);
    let o = stallfit(&["flutter", "linear", "--theodorsen", "exact"], dir.path());
    assert!(o.status.success());
    assert!(stdout(&o).contains("ug-spanwise,exact"));
    let o = stallfit(&["tables", "3"], dir.path());
    assert!(o.status.success());
    assert!(stdout(&o).starts_with("integral,value,table3\nI1,"));
    let o = stallfit(&["tables", "1", "--format", "md"], dir.path());
    assert!(o.status.success());
    // Header, separator, Padé, U-g typical, U-g spanwise, HBM and the two exact rows.
    assert_eq!(stdout(&o).lines().count(), 8);
}

#[test]
fn a_non_physical_wing_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let wing = include_str!("../data/wings/chen1993.toml")
        .replace("mass_per_length_kg_m = 0.283", "mass_per_length_kg_m = -1");
    std::fs::write(dir.path().join("w.toml"), wing).unwrap();
    let o = stallfit(&["flutter", "linear", "--wing", "w.toml"], dir.path());
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("mass_per_length_kg_m") && e.contains("w.toml"),
        "{e}"
    );
    let o = stallfit(&["flutter", "linear", "--max-speed-mps", "10"], dir.path());
    assert!(!o.status.success());
    assert!(stderr(&o).contains("below 10 m/s"), "{}", stderr(&o));
}

#[test]
fn figures_are_written_as_svg() {
    let dir = tempfile::tempdir().unwrap();
    let o = stallfit(&["figures", "--out", "figs"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    for name in [
        "fig07_pade_root_locus.svg",
        "fig08_ug_typical.svg",
        "fig09_ug_spanwise.svg",
    ] {
        let svg = std::fs::read_to_string(dir.path().join("figs").join(name)).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("</svg>"), "{name}");
        assert!(
            svg.contains("(m/s)") || svg.contains("(1/s)"),
            "{name} has unit labels"
        );
    }
    // A second run without --force refuses to replace them.
    let o = stallfit(&["figures", "--out", "figs"], dir.path());
    assert!(!o.status.success());
}

#[test]
fn fit_writes_a_fit_file_that_the_other_commands_read() {
    let dir = tempfile::tempdir().unwrap();
    let h = include_str!("../data/chen1993/table7_experimental.csv");
    std::fs::write(dir.path().join("h.csv"), h).unwrap();
    let o = stallfit(
        &["fit", "--harmonics", "h.csv", "--out", "f.toml"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = stdout(&o);
    assert!(summary.starts_with("coefficient,parameter,value,standard_error"));
    assert!(summary.contains("cl,r12,") && summary.contains("cm,b1,"));
    let text = std::fs::read_to_string(dir.path().join("f.toml")).unwrap();
    assert!(text.contains("sha256") && text.contains("identified"));
    // The refitted model feeds Tables 5 and 7.
    for t in ["5", "7"] {
        let o = stallfit(&["tables", t, "--fit", "f.toml"], dir.path());
        assert!(o.status.success(), "{}", stderr(&o));
    }
    // Never overwrites without --force; unknown parameters are named.
    let o = stallfit(
        &["fit", "--harmonics", "h.csv", "--out", "f.toml"],
        dir.path(),
    );
    assert!(!o.status.success() && stderr(&o).contains("--force"));
    let o = stallfit(
        &[
            "fit",
            "--harmonics",
            "h.csv",
            "--free",
            "r10,r99",
            "--out",
            "g.toml",
        ],
        dir.path(),
    );
    assert!(!o.status.success() && stderr(&o).contains("r99"));
    assert!(!dir.path().join("g.toml").exists());
}

#[test]
fn simulate_follows_the_contract_and_streams_its_history() {
    // docs/DESIGN.md: `amplitude_deg,frequency_hz,mean_angle_deg,settled` first, plus `r_mode`
    // (issue 6). At θR = 10 deg and 15.4 m/s the Table 5 set has a stable torsion cycle of
    // about 9 deg (the harmonic balance gives 8.95 deg near 19.68 Hz at 15.39 m/s), so the
    // run must settle there.
    let dir = tempfile::tempdir().unwrap();
    let args = [
        "simulate",
        "--root-angle-deg",
        "10",
        "--speed-mps",
        "15.4",
        "--history",
        "h.csv",
        "--figure",
        "h.svg",
    ];
    let o = stallfit(&args, dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    assert!(
        header.starts_with("amplitude_deg,frequency_hz,mean_angle_deg,settled,r_mode,"),
        "{header}"
    );
    let row: Vec<&str> = lines.next().unwrap().split(',').collect();
    let amplitude: f64 = row[0].parse().unwrap();
    let frequency: f64 = row[1].parse().unwrap();
    assert!((amplitude - 8.95).abs() < 0.02 * 8.95, "{text}");
    assert!((frequency - 19.68).abs() < 0.005 * 19.68, "{text}");
    assert_eq!((row[3], row[4]), ("settled", "frozen"));
    let history = std::fs::read_to_string(dir.path().join("h.csv")).unwrap();
    assert!(history.starts_with("tau,time_s,q1,q2,q1_rate,q2_rate,alpha_deg,cl2,cm2\n"));
    assert!(history.lines().count() > 1000);
    assert!(std::fs::read_to_string(dir.path().join("h.svg"))
        .unwrap()
        .starts_with("<svg"));
    // A second run refuses to replace the history without --force and leaves it whole.
    let again = stallfit(&args, dir.path());
    assert!(!again.status.success());
    assert!(stderr(&again).contains("h.csv"), "{}", stderr(&again));
    assert_eq!(
        std::fs::read_to_string(dir.path().join("h.csv")).unwrap(),
        history
    );
    // Instantaneous r is labelled as such; a bad r mode is refused by name.
    let o = stallfit(
        &[
            "simulate",
            "--root-angle-deg",
            "10",
            "--speed-mps",
            "15.4",
            "--r-mode",
            "instantaneous",
            "--cycles",
            "50",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o)
        .lines()
        .nth(1)
        .unwrap()
        .contains(",instantaneous,"));
    let o = stallfit(
        &[
            "simulate",
            "--root-angle-deg",
            "10",
            "--speed-mps",
            "15.4",
            "--r-mode",
            "mean",
        ],
        dir.path(),
    );
    assert!(!o.status.success());
    assert!(stderr(&o).contains("r-mode"), "{}", stderr(&o));
}

#[test]
fn the_bundled_refit_finds_the_moment_takes_the_lifts_r_values() {
    // The bundled loops were made from the published set, whose moment takes the lift's r
    // values (Appendix B, fits/chen1993-table5.toml): the refit's choice between the lift's r
    // values and the moment's own (by BIC) must find that, and the symmetric airfoil's camber
    // constants near zero (within 0.01).
    let dir = tempfile::tempdir().unwrap();
    let o = stallfit(&["pipeline", "--out-dir", "rep"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let fit: toml::Table = std::fs::read_to_string(dir.path().join("rep/fit.toml"))
        .unwrap()
        .parse()
        .unwrap();
    assert_eq!(
        fit["moment"]["r_parabolas"].as_str(),
        Some("lift"),
        "{fit:?}"
    );
    for s in ["lift", "moment"] {
        let c0 = fit[s]
            .get("zero_angle_coefficient")
            .and_then(|v| v.as_float())
            .unwrap_or(0.0);
        assert!(c0.abs() < 0.01, "{s}: {c0}");
    }
}

#[test]
fn pipeline_runs_on_the_bundled_loops_and_keeps_an_earlier_report() {
    // The README's main command: no loops means the bundled synthetic Table 6 loops, whose
    // refit must give the published flutter speed at 0 deg (Table 1 HBM row: 21.70 m/s).
    let dir = tempfile::tempdir().unwrap();
    let o = stallfit(&["pipeline", "--out-dir", "report"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("report/index.md"), "{out}");
    let hbm = out
        .lines()
        .find(|l| l.starts_with("linear flutter (hbm)"))
        .unwrap();
    let speed: f64 = hbm.split_whitespace().nth(3).unwrap().parse().unwrap();
    assert!((speed - 21.70).abs() < 0.05, "{hbm}");
    // Progress goes to stderr, stage by stage.
    assert!(stderr(&o).contains("[8/8]"), "{}", stderr(&o));
    assert!(dir
        .path()
        .join("report/figures/fit_loop_case_6.svg")
        .exists());
    // A second run keeps the report unless --force.
    let again = stallfit(&["pipeline", "--out-dir", "report"], dir.path());
    assert!(!again.status.success());
    assert!(stderr(&again).contains("report"), "{}", stderr(&again));
    let forced = stallfit(&["pipeline", "--out-dir", "report", "--force"], dir.path());
    assert!(forced.status.success(), "{}", stderr(&forced));
}

#[test]
fn boundary_by_search_and_by_continuation_agree_through_the_binary() {
    // The contract columns, and the same cycles at 1, 8 and 15 deg whether each angle is
    // searched on its own or the 1-deg cycle is followed in root angle (within 1e-6).
    let dir = tempfile::tempdir().unwrap();
    let rows = |extra: &[&str]| -> Vec<Vec<String>> {
        let mut args = vec!["flutter", "boundary", "--root-angles-deg", "1:15:7"];
        args.extend_from_slice(extra);
        let o = stallfit(&args, dir.path());
        assert!(o.status.success(), "{}", stderr(&o));
        let text = stdout(&o);
        let mut lines = text.lines();
        // The contract's columns, then each cycle's stability (docs/DESIGN.md).
        assert_eq!(
            lines.next().unwrap(),
            "root_angle_deg,branch,speed_mps,frequency_hz,mean_angle_deg,\
             stable,floquet_max_abs,stability,stability_change,orbit_amplitude_deg,note"
        );
        lines
            .map(|l| l.split(',').map(str::to_string).collect())
            .collect()
    };
    let search = rows(&[]);
    let followed = rows(&["--continuation"]);
    assert_eq!(search.len(), 3);
    assert_eq!(followed.len(), 3);
    for (a, b) in search.iter().zip(&followed) {
        assert_eq!(a[1], "torsion");
        assert_eq!(a[1], b[1]);
        for c in [0, 2, 3, 4] {
            let (x, y): (f64, f64) = (a[c].parse().unwrap(), b[c].parse().unwrap());
            assert!((x - y).abs() <= 1e-6 * x.abs().max(1.0), "{a:?} {b:?}");
        }
    }
}

#[test]
fn flutter_boundary_samples_adds_the_band_columns() {
    // docs/DESIGN.md: `--samples N [--seed S]` adds speed_p05_mps ... no_onset_share; the percentiles
    // are ordered and the nominal boundary lies inside its band; the published set (no
    // covariance) is refused with the reason.
    let dir = tempfile::tempdir().unwrap();
    let o = stallfit(&["pipeline", "--out-dir", "rep"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let args = [
        "flutter",
        "boundary",
        "--fit",
        "rep/fit.toml",
        "--root-angles-deg",
        "0:10:5",
        "--samples",
        "60",
        "--seed",
        "3",
    ];
    let o = stallfit(&args, dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "root_angle_deg,branch,speed_mps,frequency_hz,mean_angle_deg,speed_p05_mps,speed_p50_mps,speed_p95_mps,frequency_p05_hz,frequency_p50_hz,frequency_p95_hz,no_onset_share,\
         family_share,stable,floquet_max_abs,stability,stability_change,orbit_amplitude_deg,note"
    );
    let mut rows = 0;
    for l in lines {
        // At 0 deg the refit's small camber (cz0 < 0) takes the static path from wind-off into
        // negative stall past divergence (20.8 m/s), where no torsion cycle sets in below 40
        // m/s: that angle's row has no numbers, only its reason in `note`.
        if l.split(',').nth(2) == Some("") {
            assert!(l.contains("no boundary point"), "{l}");
            continue;
        }
        // The numbers of the contract and band columns (the stability columns follow).
        let v: Vec<f64> = l
            .split(',')
            .take(12)
            .enumerate()
            .filter(|(i, _)| *i != 1)
            .map(|(_, x)| x.parse().unwrap())
            .collect();
        let (speed, p05, p50, p95) = (v[1], v[4], v[5], v[6]);
        assert!(p05 <= p50 && p50 <= p95, "{l}");
        assert!(p05 <= speed && speed <= p95, "{l}");
        rows += 1;
    }
    assert!(rows >= 2, "{text}");
    // The same seed gives the same band.
    assert_eq!(stdout(&stallfit(&args, dir.path())), text);
    let o = stallfit(
        &[
            "flutter",
            "boundary",
            "--root-angles-deg",
            "0:10:5",
            "--samples",
            "5",
        ],
        dir.path(),
    );
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("no uncertainty to propagate"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn flutter_lco_says_which_cycles_are_stable_and_how_the_onset_is() {
    // Issue 17 through the binary: at root angle 10 deg the 8-deg cycle is stable (the time
    // domain settles back onto it), at 1 deg the 6-deg cycle is not (it grows away); the onset
    // at 5 deg is supercritical, at 1 deg subcritical (stderr); JSON carries `stable` as a
    // boolean.
    let dir = tempfile::tempdir().unwrap();
    let lco = |root: &str, format: &str| {
        let o = stallfit(
            &[
                "flutter",
                "lco",
                "--root-angle-deg",
                root,
                "--max-amplitude-deg",
                "8",
                "--format",
                format,
            ],
            dir.path(),
        );
        assert!(o.status.success(), "{}", stderr(&o));
        o
    };
    let ten: serde_json::Value = serde_json::from_str(&stdout(&lco("10", "json"))).unwrap();
    let rows = ten.as_array().unwrap();
    let eight = rows
        .iter()
        .find(|r| (r["amplitude_deg"].as_f64().unwrap() - 8.0).abs() < 1e-9)
        .unwrap();
    assert_eq!(eight["stable"], serde_json::Value::Bool(true), "{eight}");
    assert!(eight["floquet_max_abs"].as_f64().unwrap() < 1.0);
    let one = lco("1", "csv");
    assert!(
        stderr(&one).contains("the onset is subcritical"),
        "{}",
        stderr(&one)
    );
    let text = stdout(&one);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let (amp, stable) = (
        header.iter().position(|c| *c == "amplitude_deg").unwrap(),
        header.iter().position(|c| *c == "stable").unwrap(),
    );
    let six: Vec<&str> = lines
        .map(|l| l.split(',').collect::<Vec<_>>())
        .find(|r| (r[amp].parse::<f64>().unwrap() - 6.0).abs() < 1e-9)
        .unwrap();
    assert_eq!(six[stable], "false");
    assert!(stderr(&lco("5", "csv")).contains("the onset is supercritical"));
}

#[test]
fn cells_padded_with_spaces_read_as_the_bare_numbers() {
    // The CSV reader no longer trims every cell of a row (issue 15: it was a sixth of the
    // read time); the cells read are trimmed one by one. A loop file with spaces around
    // every cell must give the same harmonics as the bundled file it was made from.
    let dir = tempfile::tempdir().unwrap();
    let bare = include_str!("../data/synthetic/case1_phase_exact.csv");
    let padded: String = bare
        .lines()
        .map(|l| format!("  {}  \n", l.replace(',', " ,\t ")))
        .collect();
    std::fs::write(dir.path().join("bare.csv"), bare).unwrap();
    std::fs::write(dir.path().join("padded.csv"), padded).unwrap();
    let run = |name: &str| {
        let o = stallfit(&["harmonics", name], dir.path());
        assert!(o.status.success(), "{}", stderr(&o));
        // Without the file column, which names the file.
        stdout(&o)
            .lines()
            .map(|l| l.split_once(',').unwrap().1.to_string())
            .collect::<Vec<_>>()
    };
    assert_eq!(run("bare.csv"), run("padded.csv"));
}

#[test]
fn fit_static_with_a_polar_past_both_stalls_writes_a_negative_stall_of_its_own() {
    // A cambered airfoil's lift polar from -20 to 22 deg (independently written here:
    // C_L = 0.15 + 6 α - 9 (α - 13°)⁺ below -9 deg stalling with slope 6, noise-free) with
    // the thesis's Table 7 harmonics: `fit --static` finds the negative stall at -9 deg and
    // writes it into a schema-4 fit file that `model` reads; the summary lists it as held.
    let dir = tempfile::tempdir().unwrap();
    let mut polar = String::from("alpha_deg,cl\n");
    for i in 0..=168 {
        let a: f64 = -20.0 + 0.25 * i as f64;
        let r = a.to_radians();
        let up = (r - 13f64.to_radians()).max(0.0);
        let down = (r + 9f64.to_radians()).min(0.0);
        let cl = 0.15 + 6.0 * r - 9.0 * up - 6.0 * down;
        polar.push_str(&format!("{a},{cl}\n"));
    }
    std::fs::write(dir.path().join("polar.csv"), polar).unwrap();
    let harmonics =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("data/chen1993/table7_experimental.csv");
    let o = stallfit(
        &[
            "fit",
            "--harmonics",
            harmonics.to_str().unwrap(),
            "--static",
            "polar.csv",
            "--out",
            "fit.toml",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(dir.path().join("fit.toml")).unwrap();
    assert!(text.contains("schema_version = 4"), "{text}");
    let table = stallfit::aero::FitTable::from_toml_str(&text, Path::new("fit.toml")).unwrap();
    let negative = &table.lift.negative_break_points;
    assert_eq!(negative.len(), 1, "{negative:?}");
    assert!((negative[0].angle_deg + 9.0).abs() < 0.3, "{negative:?}");
    assert!(
        (negative[0].slope_per_rad - 6.0).abs() < 0.3,
        "{negative:?}"
    );
    let summary = stdout(&o);
    assert!(
        summary
            .lines()
            .any(|l| l.starts_with("cl,negative_alpha1,") && l.ends_with(",fixed")),
        "{summary}"
    );
    let o = stallfit(
        &[
            "model",
            "--fit",
            "fit.toml",
            "--alpha0-deg",
            "-4",
            "--alphav-deg",
            "10",
            "--k",
            "0.1",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn each_command_s_help_shows_its_own_description_and_flags() {
    // The arguments of a command are defined only when it is parsed (src/cli/deferred.rs);
    // its help must still open with the command's description from src/cli/args.rs and
    // src/cli/flutter.rs, not with the doc comment of its arguments' type.
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&[&str], &str, &str); 5] = [
        (
            &["flutter", "lco", "--help"],
            "Limit-cycle branch (harmonic balance + Newton, continuation in amplitude)",
            "--root-angle-deg",
        ),
        (
            &["help", "flutter", "boundary"],
            "Flutter boundary against root angle at a small amplitude",
            "--samples",
        ),
        (
            &["pipeline", "--help"],
            "From measured loops to a flutter boundary, with a report folder",
            "--out-dir",
        ),
        (
            &["fit", "-h"],
            "Fit the ONERA model to harmonics (and a static polar) and write a fit file",
            "--out",
        ),
        (&["flutter", "--help"], "Flutter analyses of a wing", "lco"),
    ];
    for (args, description, flag) in cases {
        let o = stallfit(args, dir.path());
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        let text = stdout(&o);
        assert_eq!(text.lines().next(), Some(description), "{args:?}");
        assert!(text.contains(flag), "{args:?} lists {flag}: {text}");
    }
    // A flag the command does not have is still refused with the command's usage.
    let o = stallfit(&["flutter", "lco", "--root-angle", "5"], dir.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--root-angle-deg"), "{}", stderr(&o));
}
