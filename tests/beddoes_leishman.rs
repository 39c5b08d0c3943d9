//! The Beddoes-Leishman model (issue 42) against its authors' own output: dos Santos and
//! Marques's MATLAB code, run unchanged under Octave, on four Glasgow runs and one McAlister
//! frame (../shared/reference/bl-dsm2021; skipped visibly when absent).

use stallfit::aero::beddoes_leishman::{
    BeddoesLeishman, BlFit, BlParameters, IndicialConstants, PitchRunSettings,
};
use stallfit::numeric::spline::NotAKnotSpline;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

fn reference() -> Option<PathBuf> {
    let d = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/reference/bl-dsm2021");
    if d.is_dir() {
        Some(d)
    } else {
        eprintln!(
            "SKIPPED: {} is absent; the oracle checks did not run",
            d.display()
        );
        None
    }
}

/// The scalar parameters the reference code ran with (`RUN_parameters.csv`).
fn reference_parameters(dir: &Path, case: &str) -> HashMap<String, f64> {
    let text = std::fs::read_to_string(dir.join(format!("{case}_parameters.csv"))).unwrap();
    text.lines()
        .skip(1)
        .filter_map(|l| {
            let (name, value) = l.split_once(',')?;
            Some((name.to_string(), value.trim().parse().ok()?))
        })
        .collect()
}

/// Their parameter structure as ours: their names, seconds turned into semichords.
fn as_ours(r: &HashMap<String, f64>) -> BlParameters {
    let semichords = r["U"] / r["b"];
    let theirs = [
        ("c_n_alpha", "c_n_alpha"),
        ("alpha_zero_lift", "alpha_0L"),
        ("alpha_ss", "alpha_ss"),
        ("alpha_ds0", "alpha_ds0"),
        ("s1", "S1"),
        ("s2", "S2"),
        ("f0", "f0"),
        ("fb", "fb"),
        ("r0", "r0"),
        ("gamma_ls", "gamma_LS"),
        ("delta_alpha_0", "delta_alpha_0"),
        ("delta_alpha_1", "delta_alpha_1"),
        ("d_cm", "d_cm"),
        ("d_cc", "d_cc"),
        ("z_cm", "z_cm"),
        ("z_cc", "z_cc"),
        ("k0", "K0"),
        ("k1", "K1"),
        ("k2", "K2"),
        ("k3", "K3"),
        ("kappa", "kappa"),
        ("c_m0", "c_m0"),
        ("c_d0", "c_d0"),
        ("e0", "E0"),
        ("e1", "E1"),
        ("df0_c", "df0_c"),
        ("gamma_tvl", "gamma_TvL"),
        ("vn1", "Vn1"),
        ("vn2", "Vn2"),
        ("vm", "Vm"),
        ("nu_1", "nu_1"),
        ("nu_2", "nu_2"),
        ("g_v", "g_v"),
        ("fs2_n", "fS2_n"),
        ("fsig_1n", "fSig_1n"),
        ("fsig2_n", "fSig2_n"),
        ("fs2_c_up", "fS2_c_up"),
        ("fs2_c_down", "fS2_c_down"),
        ("fss", "fSS"),
        ("a1", "A1"),
        ("a2", "A2"),
        ("a3", "A3"),
        ("a4", "A4"),
        ("b1", "b1"),
        ("b2", "b2"),
        ("b3", "b3"),
        ("b4", "b4"),
        ("b5", "b5"),
    ];
    let mut p = BlParameters {
        impulsive_moment_factor: 1.0,
        ..Default::default()
    };
    for (ours, name) in theirs {
        assert!(p.set(ours, r[name]), "{ours}");
    }
    p.ta = r["Ta"] * semichords;
    p.tf0 = r["Tf0"] * semichords;
    p.tvl = r["TvL"] * semichords;
    p
}

/// One reference loop: (t_s, alpha_deg, cn, cm, cc) rows.
fn reference_loop(dir: &Path, case: &str) -> Vec<[f64; 5]> {
    let text = std::fs::read_to_string(dir.join(format!("{case}_loop.csv"))).unwrap();
    text.lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|c| c.parse().unwrap()).collect();
            [v[0], v[2], v[3], v[4], v[5]]
        })
        .collect()
}

const CASES: [&str; 5] = ["11013401", "11012232", "11013621", "11012662", "8021"];

#[test]
fn indicial_constants_are_the_reference_codes() {
    let Some(dir) = reference() else { return };
    for case in CASES {
        let r = reference_parameters(&dir, case);
        let c = IndicialConstants::at_mach(r["M"], &as_ours(&r)).unwrap();
        // T_I = 2 b / a in semichords is 2 U / a = 2 M.
        for (ours, theirs) in [
            (c.k_alpha, r["K_a"]),
            (c.k_q, r["K_q"]),
            (c.k_alpha_moment, r["K_aM"]),
            (c.k_q_moment, r["K_qM"]),
            (c.t_i, r["T_I"] * r["U"] / r["b"]),
            (c.beta, r["beta"]),
        ] {
            assert!(
                (ours - theirs).abs() < 1e-8 * theirs.abs(),
                "{case}: {ours} {theirs}"
            );
        }
    }
}

#[test]
fn the_shipped_fit_file_interpolates_in_mach_as_the_authors_code() {
    let Some(dir) = reference() else { return };
    let fit = BlFit::dsm2021_naca0012();
    for case in CASES {
        let r = reference_parameters(&dir, case);
        let (ours, theirs) = (fit.parameters_at(r["M"]), as_ours(&r));
        for &(name, _) in BlParameters::NAMES {
            let (a, b) = (ours.get(name).unwrap(), theirs.get(name).unwrap());
            // Their file prints 10 significant digits.
            assert!(
                (a - b).abs() <= 1e-9 * b.abs().max(1e-3),
                "{case} {name}: {a} {b}"
            );
        }
    }
}

/// rms of (ours - theirs) over their samples, over the range of theirs, for C_N, C_M, C_C,
/// with `model` the model of the case (at its Mach number).
fn loop_errors(dir: &Path, case: &str, model: &BeddoesLeishman) -> [f64; 3] {
    let r = reference_parameters(dir, case);
    let semichords = r["U"] / r["b"];
    // Our default steps (0.1 semichord, less where the fastest lag needs it); theirs are
    // at most 1e-4 s, 0.004-0.015 semichord.
    let ours = model
        .pitch_response(r["a_0"], r["a_1"], r["k"], &PitchRunSettings::default())
        .unwrap()
        .samples;
    let theirs = reference_loop(dir, case);
    let period = 2.0 * std::f64::consts::PI / r["k"];
    let t0 = ours[0].tau;
    let h = ours[1].tau - t0;
    let mut sums = [0.0; 3];
    for row in &theirs {
        // Our cycle at the same phase: τ modulo the period, linear between our samples.
        let tau = (row[0] * semichords - t0).rem_euclid(period);
        let i = ((tau / h).floor() as usize).min(ours.len() - 1);
        let j = (i + 1) % ours.len();
        let w = tau / h - i as f64;
        let at = |f: fn(&stallfit::aero::beddoes_leishman::BlLoads) -> f64| {
            (1.0 - w) * f(&ours[i].loads) + w * f(&ours[j].loads)
        };
        let d = [
            at(|l| l.c_n) - row[2],
            at(|l| l.c_m) - row[3],
            at(|l| l.c_c) - row[4],
        ];
        for c in 0..3 {
            sums[c] += d[c] * d[c];
        }
    }
    std::array::from_fn(|c| {
        let (lo, hi) = theirs.iter().fold((f64::MAX, f64::MIN), |(lo, hi), row| {
            (lo.min(row[2 + c]), hi.max(row[2 + c]))
        });
        (sums[c] / theirs.len() as f64).sqrt() / (hi - lo)
    })
}

#[test]
fn the_reference_loops_are_reproduced_within_two_percent_of_their_range() {
    let Some(dir) = reference() else { return };
    let mut worst = 0.0f64;
    let fit = BlFit::dsm2021_naca0012();
    for case in CASES {
        let mach = reference_parameters(&dir, case)["M"];
        // The shipped fit file at the case's Mach number: the published set end to end.
        let e = loop_errors(&dir, case, &fit.model_at(mach).unwrap());
        eprintln!("{case}: C_N {:.4} C_M {:.4} C_C {:.4}", e[0], e[1], e[2]);
        worst = worst.max(e.into_iter().fold(0.0, f64::max));
    }
    // Issue 42, item 3: within 2 % of each loop's range, rms.
    assert!(worst < 0.02, "worst {worst:.4}");
}

/// The measured Glasgow loop of `run`: (cycle angle rad, alpha deg, cn, ct, cm) rows.
fn glasgow_loop(run: &str) -> Option<Vec<[f64; 5]>> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(format!("../shared/data/glasgow1991/{run}_coeffs.dat"));
    let text = std::fs::read_to_string(path).ok()?;
    Some(
        text.lines()
            .filter(|l| !l.starts_with('%') && !l.trim().is_empty())
            .map(|l| {
                let v: Vec<f64> = l.split_whitespace().map(|c| c.parse().unwrap()).collect();
                [v[0], v[1], v[2], v[3], v[4]]
            })
            .collect(),
    )
}

#[test]
fn the_published_set_misses_the_measured_glasgow_loops_by_what_its_authors_printed() {
    let Some(dir) = reference() else { return };
    // Their code's normalised errors against the measurements (bl-dsm2021/README.md), C_N
    // then C_M, and their procedure (interp_data.m, interp_coefs_GUD.m): the measured cycle
    // splined (not-a-knot) onto N uniform points of its cycle angle from 0 to 2π, the model
    // over one cycle from the phase asin((α(0) - α0) / αv) on, rms of the difference over
    // the splined data's range.
    let printed = [
        ("11013401", 0.050, 0.080),
        ("11012232", 0.088, 0.261),
        ("11013621", 0.059, 0.080),
        ("11012662", 0.103, 0.099),
    ];
    let cases = std::fs::read_to_string(dir.join("cases.csv")).unwrap();
    let fit = BlFit::dsm2021_naca0012();
    for (run, cn_printed, cm_printed) in printed {
        let Some(measured) = glasgow_loop(run) else {
            eprintln!("SKIPPED: ../shared/data/glasgow1991/{run}_coeffs.dat is absent");
            continue;
        };
        // The motion they drove the model with: mid value and half range of the measured
        // incidence, the run's k and Mach number (cases.csv); N their window's samples.
        let row: Vec<f64> = cases
            .lines()
            .find(|l| l.starts_with(run))
            .unwrap()
            .split(',')
            .skip(2)
            .map(|c| c.parse().unwrap())
            .collect();
        let (mach, k, a0, av, n) = (row[0], row[1], row[4], row[5], row[6] as usize);
        let cycle = fit
            .model_at(mach)
            .unwrap()
            .pitch_response(
                a0.to_radians(),
                av.to_radians(),
                k,
                &PitchRunSettings::default(),
            )
            .unwrap();
        // Their window: N steps of their integrator from the phase asin((α(0) - α0) / αv) on,
        // at the phases its loop file records.
        let phases: Vec<f64> = reference_loop(&dir, run)
            .iter()
            .map(|r| (r[0] * row[2] / row[3] * k).rem_euclid(std::f64::consts::TAU))
            .collect();
        assert_eq!(phases.len(), n);
        let theta: Vec<f64> = measured.iter().map(|m| m[0]).collect();
        let error = |col: usize, load: fn(&stallfit::aero::beddoes_leishman::BlLoads) -> f64| {
            let values: Vec<f64> = measured.iter().map(|m| m[col]).collect();
            let spline = NotAKnotSpline::new(&theta, &values).unwrap();
            let (mut sum, mut lo, mut hi) = (0.0, f64::MAX, f64::MIN);
            for (i, &phase) in phases.iter().enumerate() {
                let u = std::f64::consts::TAU * i as f64 / (n - 1) as f64;
                let m = spline.value(u);
                sum += (load(&cycle.at_phase(phase).loads) - m).powi(2);
                lo = lo.min(m);
                hi = hi.max(m);
            }
            (sum / n as f64).sqrt() / (hi - lo)
        };
        let (cn, cm) = (error(2, |l| l.c_n), error(4, |l| l.c_m));
        eprintln!("{run}: C_N {cn:.4} (printed {cn_printed}), C_M {cm:.4} (printed {cm_printed})");
        // Printed to three decimals. (Their range is the splined data's: past the last
        // sample, at 357 deg, the spline extrapolates, and for 11013401 its C_M range is 0.085
        // against the samples' 0.048; the rms over the samples' range is 0.131, not 0.080.)
        assert!((cn - cn_printed).abs() < 0.001, "{run} C_N {cn}");
        assert!((cm - cm_printed).abs() < 0.001, "{run} C_M {cm}");
    }
}

mod cli {
    use super::*;

    fn stallfit(args: &[&str]) -> std::process::Output {
        std::process::Command::new(env!("CARGO_BIN_EXE_stallfit"))
            .args(args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .unwrap()
    }

    pub const FIT: &str = "fits/naca0012-bl-dsm2021.toml";

    #[test]
    fn model_gives_the_reference_loop_of_frame_8021() {
        let Some(dir) = reference() else { return };
        let o = stallfit(&[
            "model",
            "--fit",
            FIT,
            "--mach",
            "0.035",
            "--alpha0-deg",
            "10",
            "--alphav-deg",
            "10",
            "--k",
            "0.151",
            "--loop",
            "4",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = String::from_utf8(o.stdout).unwrap();
        assert_eq!(
            text.lines().next().unwrap(),
            "phase_deg,alpha_deg,cl,cm,cn,cc"
        );
        // Phase 270 deg (the motion's minimum): their code's loop at phase -90 deg.
        let ours: Vec<f64> = text
            .lines()
            .nth(4)
            .unwrap()
            .split(',')
            .map(|c| c.parse().unwrap())
            .collect();
        let theirs = reference_loop(&dir, "8021")[0];
        for (o, t) in [
            (ours[4], theirs[2]),
            (ours[3], theirs[3]),
            (ours[5], theirs[4]),
        ] {
            assert!((o - t).abs() < 1e-4, "{ours:?} {theirs:?}");
        }
    }

    #[test]
    fn a_beddoes_leishman_fit_without_a_mach_number_or_in_an_onera_command_is_refused() {
        let motion = ["--alpha0-deg", "10", "--alphav-deg", "10", "--k", "0.1"];
        let o = stallfit(&[&["model", "--fit", FIT][..], &motion].concat());
        assert!(!o.status.success());
        assert!(String::from_utf8_lossy(&o.stderr).contains("--mach is needed"));
        let o = stallfit(&["flutter", "lco", "--fit", FIT, "--root-angle-deg", "5"]);
        assert!(!o.status.success());
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("is a Beddoes-Leishman fit"), "{err}");
        // A Mach number outside the table is held at its end, and said so.
        let o = stallfit(&[&["model", "--fit", FIT, "--mach", "0.5"][..], &motion].concat());
        assert!(o.status.success());
        assert!(String::from_utf8_lossy(&o.stderr).contains("outside the fit"));
    }

    #[test]
    fn tables_7_of_a_beddoes_leishman_fit_is_its_model_at_the_frames_mach_number() {
        let o = stallfit(&["tables", "7", "--fit", FIT]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = String::from_utf8(o.stdout).unwrap();
        // Six cases: experimental, thesis and model C_L rows, experimental and model C_M.
        assert_eq!(text.lines().count(), 1 + 6 * 5, "{text}");
        let row = text
            .lines()
            .find(|l| l.starts_with("2,cm,") && l.contains(",model,"))
            .unwrap();
        let o = stallfit(&[
            "model",
            "--fit",
            FIT,
            "--mach",
            "0.035",
            "--alpha0-deg",
            "9.8",
            "--alphav-deg",
            "9.9",
            "--k",
            "0.151",
        ]);
        let model = String::from_utf8(o.stdout).unwrap();
        let cm: Vec<f64> = model
            .lines()
            .nth(2)
            .unwrap()
            .split(',')
            .skip(1)
            .map(|c| c.parse().unwrap())
            .collect();
        let table: Vec<f64> = row.split(',').skip(6).map(|c| c.parse().unwrap()).collect();
        for (a, b) in cm.iter().zip(&table) {
            assert!((a - b).abs() < 1e-9, "{cm:?} {table:?}");
        }
    }

    #[test]
    fn a_bad_beddoes_leishman_file_names_its_key() {
        let dir = tempfile::tempdir().unwrap();
        let text =
            std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(FIT)).unwrap();
        for (from, to, says) in [
            ("vm = [", "vortex_m = [", "parameters.vortex_m"),
            ("tvl = [3.3, ", "tvl = [", "parameters.tvl"),
            ("fb = 0.7", "fb = 0.001", "fb"),
            (
                "model = \"beddoes-leishman\"",
                "model = \"indicial\"",
                "model",
            ),
        ] {
            let path = dir.path().join("bad.toml");
            std::fs::write(&path, text.replace(from, to)).unwrap();
            let o = stallfit(&[
                "model",
                "--fit",
                path.to_str().unwrap(),
                "--mach",
                "0.1",
                "--alpha0-deg",
                "5",
                "--alphav-deg",
                "5",
                "--k",
                "0.1",
            ]);
            assert!(!o.status.success(), "{to}");
            let err = String::from_utf8_lossy(&o.stderr);
            assert!(
                err.contains(says) && err.contains("bad.toml"),
                "{to}: {err}"
            );
        }
    }

    #[test]
    fn validate_adds_the_published_rows_beside_the_refit() {
        let dir = tempfile::tempdir().unwrap();
        let Some(manifest) = glasgow_manifest(dir.path()) else {
            return;
        };
        let o = stallfit(&[
            "validate",
            manifest.to_str().unwrap(),
            "--folds",
            "3",
            "--pooled",
            "--r-mode",
            "frozen",
            "--published",
            FIT,
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = String::from_utf8(o.stdout).unwrap();
        let rows: Vec<&str> = text.lines().filter(|l| l.starts_with("cm,all,")).collect();
        assert_eq!(rows.len(), 2, "{text}");
        assert!(
            rows[0].ends_with(",refit,onera") && rows[1].ends_with(",published,beddoes-leishman"),
            "{rows:?}"
        );
        // The synthetic cases have no Mach number: refused by name.
        let o = stallfit(&[
            "validate",
            "data/synthetic/cases.csv",
            "--folds",
            "3",
            "--published",
            FIT,
        ]);
        assert!(!o.status.success());
        assert!(String::from_utf8_lossy(&o.stderr).contains("has no Mach number"));
    }
}

/// A Beddoes-Leishman fit recovers parameters it did not start from: harmonics made by the
/// published set with the centre-of-pressure shift `K1` and the vortex's `Vm` changed, fitted
/// from the published set with those two free.
#[test]
fn a_fit_recovers_the_parameters_that_made_its_cases() {
    use stallfit::fit::beddoes_leishman::{fit_beddoes_leishman, BlFitSettings};
    use stallfit::fit::cases::parse_fit_cases;
    let published = BlFit::dsm2021_naca0012();
    let mut truth = published.clone();
    for (key, value) in [("k1", -0.09), ("vm", 0.30)] {
        truth.parameters.columns.insert(
            key.into(),
            stallfit::aero::beddoes_leishman::Column::Constant(value),
        );
    }
    let settings = BlFitSettings {
        free: vec!["k1".into(), "vm".into()],
        prior_width: None,
        starts: 1,
        ..Default::default()
    };
    let mut csv =
        String::from("case,coefficient,alpha0_deg,alphav_deg,k,c0,s1,c1,s2,c2,mach,range\n");
    for (i, (a0, av, k)) in [
        (8.0, 8.0, 0.05),
        (12.0, 8.0, 0.1),
        (15.0, 10.0, 0.08),
        (10.0, 10.0, 0.15),
    ]
    .into_iter()
    .enumerate()
    {
        let cycle = truth
            .model_at(0.12)
            .unwrap()
            .pitch_response(f64::to_radians(a0), f64::to_radians(av), k, &settings.cycle)
            .unwrap();
        for (name, load) in [
            (
                "cn",
                (|l| l.c_n) as fn(&stallfit::aero::beddoes_leishman::BlLoads) -> f64,
            ),
            ("cm", |l| l.c_m),
        ] {
            let h = cycle.harmonics(load).to_array();
            csv += &format!(
                "{i},{name},{a0},{av},{k},{},{},{},{},{},0.12,0.1\n",
                h[0], h[1], h[2], h[3], h[4]
            );
        }
    }
    let cases = parse_fit_cases(&csv, Path::new("made.csv")).unwrap();
    let outcome = fit_beddoes_leishman(&published, &cases, &settings).unwrap();
    let value = |n: &str| {
        outcome
            .parameters
            .iter()
            .find(|p| p.name == n)
            .unwrap()
            .value
    };
    // Exact data from the same cycle settings: the minimum is the truth.
    assert!((value("k1") + 0.09).abs() < 2e-3, "k1 {}", value("k1"));
    assert!((value("vm") - 0.30).abs() < 1e-2, "vm {}", value("vm"));
    assert!(outcome.rms_after < 0.05 * outcome.rms_before, "{outcome:?}");
}

#[test]
fn fit_model_beddoes_leishman_converges_from_the_published_set_on_glasgow_runs() {
    let dir = tempfile::tempdir().unwrap();
    let Some(manifest) = glasgow_manifest(dir.path()) else {
        return;
    };
    // Eight runs from light to deep stall: every ninth of the manifest.
    let text = std::fs::read_to_string(&manifest).unwrap();
    let few: Vec<&str> = text
        .lines()
        .take(1)
        .chain(text.lines().skip(1).step_by(9))
        .collect();
    std::fs::write(&manifest, few.join("\n") + "\n").unwrap();
    let out = dir.path().join("bl.toml");
    let o = cli_run(&[
        "fit",
        "--model",
        "beddoes-leishman",
        "--harmonics",
        manifest.to_str().unwrap(),
        "--free",
        "c_m0,k1,k2,vm",
        "--starts",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    let summary = String::from_utf8_lossy(&o.stdout);
    let rms = |name: &str| -> f64 {
        let row = summary.lines().find(|l| l.starts_with(name)).unwrap();
        row.split(',').nth(1).unwrap().parse().unwrap()
    };
    assert!(rms("rms_after") < rms("rms_before"), "{summary}");
    // Both starts end at the same minimum, and the written file is a Beddoes-Leishman fit.
    assert!(err.contains("2 of 2 starts at the best"), "{err}");
    let o = cli_run(&[
        "model",
        "--fit",
        out.to_str().unwrap(),
        "--mach",
        "0.117",
        "--alpha0-deg",
        "10",
        "--alphav-deg",
        "8",
        "--k",
        "0.1",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // Both families on the same folds, with the published set beside them.
    let o = cli_run(&[
        "validate",
        manifest.to_str().unwrap(),
        "--folds",
        "2",
        "--model",
        "onera,beddoes-leishman",
        "--r-mode",
        "frozen",
        "--free",
        "c_m0,k1",
        "--starts",
        "1",
        "--published",
        FIT,
        "--pooled",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success(),
        "--free names one family's parameters: {err}"
    );
    let o = cli_run(&[
        "validate",
        manifest.to_str().unwrap(),
        "--folds",
        "2",
        "--model",
        "onera,beddoes-leishman",
        "--r-mode",
        "frozen",
        "--starts",
        "1",
        "--published",
        FIT,
        "--pooled",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    let text = String::from_utf8(o.stdout).unwrap();
    for tail in [
        ",refit,onera",
        ",refit,beddoes-leishman",
        ",published,beddoes-leishman",
    ] {
        assert!(
            text.lines()
                .any(|l| l.starts_with("cm,all,") && l.ends_with(tail)),
            "{tail}: {text}"
        );
    }
    assert!(err.contains("cm (beddoes-leishman): 2-fold"), "{err}");
}

use cli::FIT;

/// The manifest of the shared Glasgow runs, written into `dir` by `stallfit manifest`
/// (`None`, said so, when the runs are absent).
fn glasgow_manifest(dir: &Path) -> Option<PathBuf> {
    let glasgow = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/glasgow1991");
    if !glasgow.is_dir() {
        eprintln!("SKIPPED: {} is absent", glasgow.display());
        return None;
    }
    let manifest = dir.join("g.csv");
    let o = cli_run(&[
        "manifest",
        glasgow.to_str().unwrap(),
        "--out",
        manifest.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    Some(manifest)
}

fn cli_run(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_stallfit"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap()
}
