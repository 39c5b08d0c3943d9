//! The Beddoes-Leishman model (issue 42) against its authors' own output: dos Santos and
//! Marques's MATLAB code, run unchanged under Octave, on four Glasgow runs and one McAlister
//! frame (../shared/reference/bl-dsm2021; skipped visibly when absent).

use stallfit::aero::beddoes_leishman::{
    BeddoesLeishman, BlFit, BlParameters, IndicialConstants, PitchRunSettings,
};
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
    // Our default steps (0.01 semichord, less where the fastest lag needs it); theirs are
    // at most 1e-4 s, 0.004-0.015 semichord.
    let ours = model
        .pitch_response(r["a_0"], r["a_1"], r["k"], &PitchRunSettings::default())
        .unwrap();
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
