//! Harmonic extraction: round trips through synthetic loops, bad input, and the traced
//! McAlister et al. (1982) frames when ../shared/data is present.

use stallfit::aero::{synthesize, FitTable, PitchOscillation, SynthLayout, SynthSettings};
use stallfit::report::{harmonics::harmonics_table, model::synth_table, OutputFormat};
use stallfit::signal::extract::{extract_harmonics, ExtractionSettings, LoopHarmonics};
use stallfit::signal::HarmonicSet;
use std::path::{Path, PathBuf};

/// Writes a synthetic record to `dir` and returns its path.
fn write_record(dir: &Path, name: &str, osc: &PitchOscillation, s: &SynthSettings) -> PathBuf {
    let model = FitTable::chen1993_table5().model();
    let samples = synthesize(&model, osc, s).unwrap();
    let path = dir.join(name);
    std::fs::write(
        &path,
        synth_table(&samples, s.layout).render(OutputFormat::Csv),
    )
    .unwrap();
    path
}

/// The model's own harmonics: the truth the extraction must return.
fn truth(osc: &PitchOscillation) -> (HarmonicSet, HarmonicSet) {
    let r = FitTable::chen1993_table5().model().pitch_response(
        osc.alpha0_rad,
        osc.alphav_rad,
        osc.reduced_frequency,
    );
    (r.lift.total, r.moment.total)
}

fn sets(h: &LoopHarmonics) -> (HarmonicSet, HarmonicSet) {
    (
        h.coefficients[0].series.to_harmonic_set(),
        h.coefficients[1].series.to_harmonic_set(),
    )
}

const TIME: SynthLayout = SynthLayout::Time {
    semichord_m: 0.305,
    speed_mps: 12.0,
};

#[test]
fn noise_free_round_trips_return_the_harmonics_to_1e9() {
    // Issue 8: loops synthesised from known harmonics come back to 1e-9 without noise.
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        PitchOscillation::from_degrees(9.8, 9.9, 0.104).unwrap(),
        PitchOscillation::from_degrees(14.7, 14.0, 0.104).unwrap(),
        PitchOscillation::from_degrees(0.0, 20.0, 0.3).unwrap(),
    ];
    let mut n = 0;
    for (ci, osc) in cases.iter().enumerate() {
        let (cl, cm) = truth(osc);
        for layout in [SynthLayout::Phase, TIME, SynthLayout::Traced] {
            for cycles in [1usize, 3, 20] {
                for jitter in [0.0, 0.6] {
                    if layout == SynthLayout::Traced && cycles > 1 {
                        continue;
                    }
                    // A time history needs a crossing at each end of a whole cycle.
                    let cycles = if layout == TIME { cycles + 1 } else { cycles };
                    let s = SynthSettings {
                        layout,
                        cycles,
                        samples_per_cycle: 48,
                        jitter,
                        seed: 7 + n,
                        ..Default::default()
                    };
                    let name = format!("r{ci}_{n}.csv");
                    n += 1;
                    let path = write_record(dir.path(), &name, osc, &s);
                    // A jittered traced loop misses the extremes of α: give the motion, as a
                    // user who knows the test conditions does.
                    let settings = if layout == SynthLayout::Traced && jitter > 0.0 {
                        ExtractionSettings {
                            alpha0_rad: Some(osc.alpha0_rad),
                            alphav_rad: Some(osc.alphav_rad),
                            ..Default::default()
                        }
                    } else {
                        ExtractionSettings {
                            semichord_m: Some(0.305),
                            speed_mps: Some(12.0),
                            ..Default::default()
                        }
                    };
                    let h = extract_harmonics(&path, &settings).unwrap();
                    let (gl, gm) = sets(&h);
                    let what = format!("{name}: {layout:?}, {cycles} cycles, jitter {jitter}");
                    assert!(gl.max_abs_diff(&cl) < 1e-9, "{what}: cl {gl:?} vs {cl:?}");
                    assert!(gm.max_abs_diff(&cm) < 1e-9, "{what}: cm {gm:?} vs {cm:?}");
                    assert!(
                        (h.alpha0_rad.unwrap() - osc.alpha0_rad).abs() < 1e-9,
                        "{what}"
                    );
                    assert!(
                        (h.alphav_rad.unwrap() - osc.alphav_rad).abs() < 1e-9,
                        "{what}"
                    );
                    if layout == TIME {
                        // k = ω b / U recovered from the period.
                        let k = h.reduced_frequency.unwrap();
                        assert!((k - osc.reduced_frequency).abs() < 1e-9, "{what}: k {k}");
                        assert_eq!(h.cycles, cycles - 1, "{what}");
                    }
                }
            }
        }
    }
}

#[test]
fn noisy_round_trip_is_within_the_statistical_error() {
    // Gaussian noise σ on N samples per cycle over C cycles: the least-squares (or FFT)
    // coefficients scatter with standard error σ/sqrt(NC) (mean) and σ sqrt(2/(NC)) (sine
    // and cosine terms): the discrete orthogonality of the basis on a uniform grid.
    let dir = tempfile::tempdir().unwrap();
    let osc = PitchOscillation::from_degrees(9.8, 9.9, 0.151).unwrap();
    let (cl, _) = truth(&osc);
    let (sigma, n, c) = (0.02, 64usize, 20usize);
    for (layout, name) in [(SynthLayout::Phase, "p.csv"), (TIME, "t.csv")] {
        let s = SynthSettings {
            layout,
            cycles: c + 1,
            samples_per_cycle: n,
            noise: sigma,
            seed: 2024,
            ..Default::default()
        };
        let path = write_record(dir.path(), name, &osc, &s);
        let h = extract_harmonics(&path, &ExtractionSettings::default()).unwrap();
        let used = h.cycles as f64;
        let got = h.coefficients[0].series.to_harmonic_set().to_array();
        let se = &h.coefficients[0].standard_error;
        for j in 0..5 {
            let theory = sigma * if j == 0 { 1.0 } else { 2f64.sqrt() } / (n as f64 * used).sqrt();
            let err = (got[j] - cl.to_array()[j]).abs();
            assert!(
                err < 4.0 * theory,
                "{name} coefficient {j}: error {err:e}, σ_theory {theory:e}"
            );
            // The cycle-to-cycle scatter estimates the same error (20 cycles: within ±50 %).
            assert!(
                se[j] > 0.5 * theory && se[j] < 1.5 * theory,
                "{name} coefficient {j}: reported {:e}, theory {theory:e}",
                se[j]
            );
        }
        // The residual rms is the noise level.
        let rms = h.coefficients[0].rms_residual;
        assert!((rms / sigma - 1.0).abs() < 0.1, "{name}: rms {rms}");
    }
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn bad_records_are_refused_with_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let s = ExtractionSettings::default();
    let err = |name: &str, text: &str| {
        let p = write(dir.path(), name, text);
        extract_harmonics(&p, &s).unwrap_err().to_string()
    };
    let e = err("back.csv", "time_s,alpha_deg,cl\n0,1,0\n0.2,2,0\n0.1,3,0\n");
    assert!(
        e.contains("back.csv") && e.contains("line 4") && e.contains("time"),
        "{e}"
    );
    let e = err(
        "const.csv",
        "time_s,alpha_deg,cl\n0,5,0\n0.1,5,1\n0.2,5,0\n",
    );
    assert!(e.contains("constant"), "{e}");
    let e = err("cell.csv", "phase_deg,cl\n0,0.1\n10,x\n");
    assert!(e.contains("line 3") && e.contains("`cl`"), "{e}");
    let e = err("few.csv", "alpha_deg,cl\n0,0\n5,1\n10,2\n");
    assert!(e.contains("3 points"), "{e}");
    // Half a cycle of phase history is no whole cycle.
    let half: String = (0..20).map(|i| format!("{},{}\n", i * 9, i)).collect();
    let e = err("half.csv", &format!("phase_deg,cl\n{half}"));
    assert!(e.contains("no whole cycle"), "{e}");
    // A traced loop that stops on the way down does not close.
    let open: String = (0..=20)
        .map(|i| format!("{},{}\n", i, i as f64 * 0.1))
        .chain((0..10).map(|i| format!("{},{}\n", 19 - i, 1.9 - i as f64 * 0.05)))
        .collect();
    let e = err("open.csv", &format!("alpha_deg,cl\n{open}"));
    assert!(e.contains("does not close"), "{e}");
    // A time history with a drifting period is not periodic.
    let chirp: String = (0..4000)
        .map(|i| {
            let t = i as f64 * 0.001;
            format!(
                "{t},{},{}\n",
                10.0 * (2.0 * std::f64::consts::PI * (t + 0.3 * t * t)).sin(),
                t
            )
        })
        .collect();
    let e = err("chirp.csv", &format!("time_s,alpha_deg,cl\n{chirp}"));
    assert!(e.contains("not periodic"), "{e}");
}

/// The traced frames of McAlister et al. (1982) beside the project (never copied into it).
fn mcalister() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/mcalister1982");
    if dir.join("frames.csv").exists() {
        Some(dir)
    } else {
        eprintln!("SKIPPED: ../shared/data/mcalister1982 is not present; the McAlister frame checks did not run");
        None
    }
}

#[test]
fn mcalister_frames_match_table7_experimental_within_the_traced_accuracy() {
    let Some(dir) = mcalister() else { return };
    // Table 7 "experimental" rows (thesis Appendix B), cases 1-3 = frames 8019, 8021, 8023.
    // The thesis read 16 points per loop by hand; the traced frames are the measurement here,
    // and the honest distance is 0.05-0.09 in C_L (README of the data) and about 0.02 in C_M.
    let table7 = stallfit::reference::table7();
    let row = |case: u32, coefficient: &str| {
        table7
            .iter()
            .find(|r| {
                r.case == case
                    && r.coefficient.name() == coefficient
                    && r.source == stallfit::reference::Table7Source::Experimental
            })
            .unwrap()
            .harmonics
    };
    // Motion of each frame from frames.csv (alpha0 = 10 deg, alphav as listed).
    for (case, frame, alphav) in [(1u32, 8019, 9.9), (2, 8021, 10.0), (3, 8023, 9.9)] {
        let settings = ExtractionSettings {
            alpha0_rad: Some(10f64.to_radians()),
            alphav_rad: Some(f64::to_radians(alphav)),
            ..Default::default()
        };
        for coefficient in ["cl", "cm"] {
            let tol = if coefficient == "cl" { 0.10 } else { 0.02 };
            let mut kinds = Vec::new();
            for kind in ["phase", "alpha"] {
                let p = dir.join(format!("frame_{frame}_{coefficient}_{kind}.csv"));
                let h = extract_harmonics(&p, &settings).unwrap();
                let got = h.coefficients[0].series.to_harmonic_set();
                let gap = got.max_abs_diff(&row(case, coefficient));
                eprintln!(
                    "frame {frame} {coefficient} {kind}: {:?}, largest gap to Table 7 {gap:.3}",
                    got.to_array()
                );
                assert!(
                    gap < tol,
                    "frame {frame} {coefficient} from the {kind} file: gap {gap:.3} to Table 7"
                );
                kinds.push(got);
            }
            // The phase history and the traced loop of the same frame agree within 0.04.
            let d = kinds[0].max_abs_diff(&kinds[1]);
            assert!(
                d < 0.04,
                "frame {frame} {coefficient}: phase and traced files differ by {d:.3}"
            );
        }
    }
}

#[test]
fn the_harmonics_table_has_the_contract_columns() {
    let dir = tempfile::tempdir().unwrap();
    let osc = PitchOscillation::from_degrees(9.8, 9.9, 0.104).unwrap();
    let p = write_record(dir.path(), "a.csv", &osc, &SynthSettings::default());
    let h = extract_harmonics(&p, &ExtractionSettings::default()).unwrap();
    let t = harmonics_table(&[h], Some(0.104));
    // docs/DESIGN.md: file,coefficient,alpha0_deg,alphav_deg,k,c0,s1,c1,s2,c2 first.
    assert_eq!(
        t.columns[..10].join(","),
        "file,coefficient,alpha0_deg,alphav_deg,k,c0,s1,c1,s2,c2"
    );
    assert_eq!(t.rows.len(), 2);
}

/// One period of a record sampled uniformly, its pitch phase at `offset` from the abscissa's
/// zero: α = 10 + 5 sin φ deg, C_L = 0.5 + 0.3 sin φ + 0.1 cos φ + 0.05 sin 2φ - 0.02 cos 2φ
/// (the truth), written in delimited form `sep` under `header`.
fn one_cycle_file(
    dir: &Path,
    name: &str,
    header: &str,
    sep: &str,
    abscissa: impl Fn(f64) -> f64,
) -> PathBuf {
    let offset = 0.7;
    let mut text = format!("{header}\n");
    for j in 0..64 {
        let theta = std::f64::consts::TAU * j as f64 / 64.0;
        let phi = theta + offset;
        let alpha = 10.0 + 5.0 * phi.sin();
        let cl = 0.5 + 0.3 * phi.sin() + 0.1 * phi.cos() + 0.05 * (2.0 * phi).sin()
            - 0.02 * (2.0 * phi).cos();
        text += &format!("{}{sep}{alpha}{sep}{cl}\n", abscissa(theta));
    }
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn one_phase_averaged_cycle_is_referenced_to_the_pitch_phase() {
    // A time column spanning exactly one period (0.5 s), and a cycle-angle column in the
    // databases' header forms with whitespace cells: both read as one cycle, turned to the
    // pitch phase that α measures, the scatter unknown (no standard errors).
    let dir = tempfile::tempdir().unwrap();
    let time = one_cycle_file(dir.path(), "t.csv", "time_s,alpha_deg,cl", ",", |t| {
        0.5 * t / std::f64::consts::TAU
    });
    let angle = one_cycle_file(
        dir.path(),
        "a.dat",
        "% Cycle_angle(rad)  Angle(deg)  Cl",
        "\t",
        |t| t,
    );
    for path in [time, angle] {
        let h = extract_harmonics(&path, &ExtractionSettings::default()).unwrap();
        let c = &h.coefficients[0];
        let got = c.series.to_vec();
        for (g, w) in got.iter().zip([0.5, 0.3, 0.1, 0.05, -0.02]) {
            assert!((g - w).abs() < 1e-12, "{}: {got:?}", path.display());
        }
        assert!((h.alpha0_rad.unwrap().to_degrees() - 10.0).abs() < 1e-12);
        assert!((h.alphav_rad.unwrap().to_degrees() - 5.0).abs() < 1e-12);
        assert!(c.standard_error.is_empty());
        assert_eq!(h.cycles, 1);
    }
    let h = extract_harmonics(&dir.path().join("t.csv"), &ExtractionSettings::default()).unwrap();
    assert!((h.frequency_hz.unwrap() - 2.0).abs() < 1e-12);
}

/// A time history's cycles are fitted on a thread of their own while the next are read: the
/// error reported is still the first in the file. Here a cycle sampled at four points (too
/// few for five coefficients) lies before a coefficient cell that is not a number (which
/// the first pass, reading time and α only, does not see).
#[test]
fn a_time_history_reports_its_first_error_in_file_order() {
    let dir = tempfile::tempdir().unwrap();
    // α = 10 sin(2π t) deg, period 1 s: cycles of 40 samples, one of 4, then 40 again.
    let mut rows = vec!["time_s,alpha_deg,cl".to_string()];
    let mut t = 0.0;
    let push = |t: f64, cl: &str, rows: &mut Vec<String>| {
        let a = 10.0 * (std::f64::consts::TAU * t).sin();
        rows.push(format!("{t:.6},{a:.9},{cl}"));
    };
    for (cycles, per_cycle) in [(3, 40), (1, 4), (3, 40)] {
        for _ in 0..cycles * per_cycle {
            push(t, "0.5", &mut rows);
            t += 1.0 / per_cycle as f64;
        }
    }
    let clean = rows.clone();
    push(t, "abc", &mut rows);
    let write = |name: &str, rows: &[String]| {
        let path = dir.path().join(name);
        std::fs::write(&path, rows.join("\n") + "\n").unwrap();
        path
    };
    let e = extract_harmonics(&write("both.csv", &rows), &ExtractionSettings::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("a cycle has 4 points"), "{e}");
    // Without the short cycle the bad cell is the first error.
    let mut late: Vec<String> = clean[..1].to_vec();
    late.extend(clean[1..121].iter().cloned());
    late.push(rows.last().unwrap().replace(&format!("{t:.6}"), "3.000000"));
    let e = extract_harmonics(&write("cell.csv", &late), &ExtractionSettings::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("abc") && e.contains("line 122"), "{e}");
}
