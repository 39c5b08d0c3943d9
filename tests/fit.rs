//! The ONERA fit: synthetic round trips, uncertainty, the thesis's data, bad input.
#![allow(clippy::needless_range_loop)]

use argmin::core::Jacobian;
use stallfit::aero::{FitTable, R3Form};
use stallfit::fit::cases::{parse_fit_cases, FitCase};
use stallfit::fit::dynamic::{
    fit_dynamic, parameter_vector, DynamicFitProblem, DynamicFitSettings, FitParameter,
};
use stallfit::fit::refit::{refit, InputFile};
use stallfit::signal::HarmonicSet;
use std::path::Path;

fn table5() -> (
    stallfit::aero::AirfoilModel,
    [f64; stallfit::fit::dynamic::PARAMETERS],
) {
    let m = FitTable::chen1993_table5().model();
    let p = parameter_vector(&m.lift.static_curve, &m.lift_r, &m.lift.linear);
    (m, p)
}

/// Lift cases at the given (α0°, αv°, k) with the harmonics of the Table 5 model.
fn synthetic_cases(conditions: &[(f64, f64, f64)]) -> Vec<FitCase> {
    let (m, _) = table5();
    cases_of(&m, conditions, stallfit::signal::Coefficient::Cl)
}

/// Cases of `coefficient` at the given (α0°, αv°, k) with the harmonics of `m`'s lift
/// equations (its lift static curve and r-parabolas).
fn cases_of(
    m: &stallfit::aero::AirfoilModel,
    conditions: &[(f64, f64, f64)],
    coefficient: stallfit::signal::Coefficient,
) -> Vec<FitCase> {
    conditions
        .iter()
        .enumerate()
        .map(|(i, &(a0, av, k))| {
            let (a0, av) = (a0.to_radians(), av.to_radians());
            FitCase {
                label: format!("{}", i + 1),
                coefficient,
                motion: stallfit::aero::PitchOscillation {
                    alpha0_rad: a0,
                    alphav_rad: av,
                    reduced_frequency: k,
                },
                harmonics: m.lift.pitch_response_own_r(&m.lift_r, a0, av, k).total,
                line: i as u64 + 2,
                loop_floor: None,
                loop_range: None,
                flow: Default::default(),
            }
        })
        .collect()
}

/// The six Table 6 conditions (thesis Appendix B).
const TABLE6: [(f64, f64, f64); 6] = [
    (9.8, 9.9, 0.104),
    (9.8, 9.9, 0.151),
    (9.8, 9.9, 0.253),
    (14.9, 9.9, 0.104),
    (14.9, 9.9, 0.153),
    (14.7, 14.0, 0.104),
];

/// A wider design of 20 cases: mean angles 4-20°, amplitudes 4-14°, k 0.05-0.3.
fn design20() -> Vec<(f64, f64, f64)> {
    (0..20)
        .map(|i| {
            let f = i as f64;
            (
                4.0 + (f * 7.3) % 16.0,
                4.0 + (f * 3.7) % 10.0,
                0.05 + (f * 0.061) % 0.25,
            )
        })
        .collect()
}

#[test]
fn noise_free_round_trips_recover_the_parameters() {
    // Harmonics made by the Table 5 model come back with its parameters to 1e-8 from a start
    // 15-25 % away (issue 3), for the six Table 6 cases and for a 20-case design.
    let (_, truth) = table5();
    for design in [TABLE6.to_vec(), design20()] {
        let cases = synthetic_cases(&design);
        let mut start = truth;
        for (i, f) in [
            (1, 1.15),
            (2, 0.8),
            (3, 1.2),
            (4, 0.8),
            (5, 1.2),
            (6, 1.25),
            (7, 0.8),
            (8, 1.2),
        ] {
            start[i] *= f;
        }
        // Plain least squares: the round trip tests the optimiser, not a prior.
        let settings = DynamicFitSettings {
            prior: None,
            ..Default::default()
        };
        let fit = fit_dynamic(&cases, R3Form::Absolute, start, &settings).unwrap();
        for i in 1..9 {
            assert!(
                (fit.vector[i] - truth[i]).abs() < 1e-8 * (1.0 + truth[i].abs()),
                "{} cases, parameter {i}: {} vs {}",
                design.len(),
                fit.vector[i],
                truth[i]
            );
        }
        assert!(fit.rms_after < 1e-10);
    }
}

#[test]
fn standard_errors_match_the_monte_carlo_scatter() {
    // 1 % noise (σ = 0.01 on every harmonic) on the 20-case design, 40 noisy data sets with a
    // fixed seed: the spread of the fitted values agrees with the mean reported standard error
    // (ratio within 0.6-1.6 for 40 samples) for every free parameter.
    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};
    let (_, truth) = table5();
    let clean = synthetic_cases(&design20());
    let mut rng = rand::rngs::StdRng::seed_from_u64(11);
    let noise = Normal::new(0.0, 0.01).unwrap();
    let settings = DynamicFitSettings {
        free: vec![
            FitParameter::Alpha1,
            FitParameter::B1,
            FitParameter::R10,
            FitParameter::R20,
            FitParameter::R32,
        ],
        starts: 1,
        ..Default::default()
    };
    let reps = 40;
    let mut values = vec![Vec::new(); stallfit::fit::dynamic::PARAMETERS];
    let mut ses = [0.0; stallfit::fit::dynamic::PARAMETERS];
    for _ in 0..reps {
        let cases: Vec<FitCase> = clean
            .iter()
            .map(|c| {
                let mut c = c.clone();
                let a = c.harmonics.to_array().map(|x| x + noise.sample(&mut rng));
                c.harmonics = HarmonicSet::from_array(a);
                c
            })
            .collect();
        let fit = fit_dynamic(&cases, R3Form::Absolute, truth, &settings).unwrap();
        for i in settings.free.iter().map(|p| p.index()) {
            values[i].push(fit.vector[i]);
            let deg = if i == 1 { 1f64.to_radians() } else { 1.0 };
            ses[i] += fit.parameters[i].standard_error * deg / reps as f64;
        }
    }
    for i in settings.free.iter().map(|p| p.index()) {
        let mean = values[i].iter().sum::<f64>() / reps as f64;
        let sd =
            (values[i].iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (reps - 1) as f64).sqrt();
        let ratio = sd / ses[i];
        assert!(
            (0.6..1.6).contains(&ratio),
            "parameter {i}: scatter {sd:e}, reported {:e}",
            ses[i]
        );
    }
}

#[test]
fn exact_jacobian_matches_central_differences() {
    // Property: at random points around the Table 5 parameters the dual-number Jacobian equals
    // central differences (h = 1e-6) to 1e-6 relative.
    use argmin::core::Operator;
    use rand::{RngExt, SeedableRng};
    let (_, truth) = table5();
    let cases = synthetic_cases(&TABLE6);
    let settings = DynamicFitSettings::default();
    let problem = DynamicFitProblem::new(&cases, R3Form::Absolute, truth, &settings);
    let mut rng = rand::rngs::StdRng::seed_from_u64(3);
    for _ in 0..20 {
        let p: Vec<f64> = settings
            .free
            .iter()
            .map(|p| truth[p.index()] * (1.0 + rng.random_range(-0.3..0.3)))
            .collect();
        let exact = problem.jacobian(&p).unwrap();
        for k in 0..p.len() {
            let h = 1e-6 * (1.0 + p[k].abs());
            let (mut up, mut dn) = (p.clone(), p.clone());
            up[k] += h;
            dn[k] -= h;
            let (ru, rd) = (problem.apply(&up).unwrap(), problem.apply(&dn).unwrap());
            for row in 0..ru.len() {
                let fd = (ru[row] - rd[row]) / (2.0 * h);
                assert!(
                    (exact[(row, k)] - fd).abs() < 1e-6 * (1.0 + fd.abs()),
                    "row {row} col {k}: {} vs {fd}",
                    exact[(row, k)]
                );
            }
        }
    }
}

fn thesis_cases() -> Vec<FitCase> {
    let text = include_str!("../data/chen1993/table7_experimental.csv");
    parse_fit_cases(text, Path::new("data/chen1993/table7_experimental.csv")).unwrap()
}

#[test]
fn the_fit_input_file_is_table6_joined_with_table7() {
    let cases = thesis_cases();
    let t6 = stallfit::reference::table6();
    let t7 = stallfit::reference::table7();
    assert_eq!(cases.len(), 12);
    for c in &cases {
        let n: u32 = c.label.parse().unwrap();
        let cond = t6.iter().find(|x| x.case == n).unwrap();
        assert!(
            (c.motion.alpha0_rad - cond.motion.alpha0_rad).abs() < 1e-12
                && (c.motion.reduced_frequency - cond.motion.reduced_frequency).abs() < 1e-12
        );
        let row = t7
            .iter()
            .find(|r| {
                r.case == n
                    && r.coefficient.name() == c.coefficient
                    && r.source == stallfit::reference::Table7Source::Experimental
            })
            .unwrap();
        assert!(row.harmonics.max_abs_diff(&c.harmonics) < 1e-12);
    }
}

#[test]
fn fitting_table7_reduces_the_residual_and_flags_the_unidentifiable() {
    // docs/ERRATA.md: from the six cases r12, r22 and r30 are not identifiable, and the stall angle
    // moves to about 12 deg when fitted with the r's.
    let (_, prior) = table5();
    let cl: Vec<FitCase> = thesis_cases()
        .into_iter()
        .filter(|c| c.coefficient == "cl")
        .collect();
    // ERRATA's statement is about the thesis's plain least-squares problem: its eight free
    // parameters (alpha1, b1, the r's; no camber constant) and no Gaussian prior.
    let fit = fit_dynamic(
        &cl,
        R3Form::Absolute,
        prior,
        &DynamicFitSettings {
            prior: None,
            free: FitParameter::ALL[1..9].to_vec(),
            ..Default::default()
        },
    )
    .unwrap();
    assert!(
        fit.rms_after < 0.8 * fit.rms_before,
        "{} -> {}",
        fit.rms_before,
        fit.rms_after
    );
    for name in ["r12", "r22", "r30"] {
        let p = fit.parameters.iter().find(|p| p.name == name).unwrap();
        assert!(!p.identified, "{name} reported as identified: {p:?}");
    }
    let a1 = fit.parameters.iter().find(|p| p.name == "alpha1").unwrap();
    assert!(a1.identified && (a1.value - 12.0).abs() < 1.0, "{a1:?}");
    assert!(fit.condition_number.is_finite() && fit.condition_number > 1.0);
}

#[test]
fn the_shipped_refit_is_what_the_command_makes() {
    // fits/naca0012-chen1993-refit.toml was written by
    //   stallfit fit --harmonics data/chen1993/table7_experimental.csv \
    //     --regularize r12=0.01,r22=0.01,r30=0.01 --prior-width none --hinges prior \
    //     --free alpha1,b1,r10,r12,r20,r22,r30,r32 --r-mode frozen --out fits/naca0012-chen1993-refit.toml
    // (plain regularised least squares with the thesis's one-hinge curve and free set, as it
    // was made before the Gaussian prior, the hinge choice and the camber constant became the
    // defaults).
    let shipped = FitTable::from_toml_str(
        include_str!("../fits/naca0012-chen1993-refit.toml"),
        Path::new("refit"),
    )
    .unwrap();
    let settings = DynamicFitSettings {
        regularization: vec![
            (FitParameter::R12, 0.01),
            (FitParameter::R22, 0.01),
            (FitParameter::R30, 0.01),
        ],
        prior: None,
        free: FitParameter::ALL[1..9].to_vec(),
        hinges: stallfit::fit::dynamic::HingeCount::Prior,
        ..Default::default()
    };
    let bytes = include_bytes!("../data/chen1993/table7_experimental.csv");
    let inputs = [InputFile::new(
        "data/chen1993/table7_experimental.csv",
        bytes,
    )];
    let again = refit(
        &FitTable::chen1993_table5(),
        &thesis_cases(),
        None,
        &settings,
    )
    .and_then(|r| r.with_provenance("naca0012-chen1993-refit", &inputs))
    .unwrap();
    let (a, b) = (again.table.model(), shipped.model());
    let pa = parameter_vector(&a.lift.static_curve, &a.lift_r, &a.lift.linear);
    let pb = parameter_vector(&b.lift.static_curve, &b.lift_r, &b.lift.linear);
    for i in 0..9 {
        assert!(
            (pa[i] - pb[i]).abs() < 1e-9 * (1.0 + pb[i].abs()),
            "lift parameter {i}: {} vs {}",
            pa[i],
            pb[i]
        );
    }
    assert_eq!(again.table.moment.r_parabolas, shipped.moment.r_parabolas);
    assert_eq!(
        again.table.provenance.details.as_ref().unwrap()["inputs"],
        shipped.provenance.details.as_ref().unwrap()["inputs"]
    );
}

#[test]
fn bad_fit_input_is_refused() {
    let (_, prior) = table5();
    let one = synthetic_cases(&TABLE6[..1]);
    // One case has 5 harmonics: too few for the 9 free parameters of the default set by plain
    // least squares (with the Gaussian prior every parameter has a prior row and the
    // problem is posed).
    let e = fit_dynamic(
        &one,
        R3Form::Absolute,
        prior,
        &DynamicFitSettings {
            prior: None,
            ..Default::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("fewer than the 9 free parameters"), "{e}");
    // A start outside the bounds.
    let settings = DynamicFitSettings {
        upper: {
            let mut u = DynamicFitSettings::default().upper;
            u[..9].copy_from_slice(&[20.0, 0.1, 100.0, 20.0, 20.0, 20.0, 20.0, 50.0, 50.0]);
            u
        },
        ..Default::default()
    };
    let six = synthetic_cases(&TABLE6);
    let e = fit_dynamic(&six, R3Form::Absolute, prior, &settings)
        .unwrap_err()
        .to_string();
    assert!(e.contains("bounds.alpha1"), "{e}");
    // Inconsistent duplicated cases, and missing cells.
    let text = "case,coefficient,alpha0_deg,alphav_deg,k,c0,s1,c1,s2,c2\n1,cl,10,10,0.1,1,1,1,1,1\n2,cl,10,10,0.1,1,1,1,1,0.5\n";
    let e = parse_fit_cases(text, Path::new("h.csv"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("inconsistent") && e.contains("line 3"), "{e}");
    let text = "coefficient,alpha0_deg,alphav_deg,k,c0,s1,c1,s2,c2\ncl,10,10,,1,1,1,1,1\n";
    let e = parse_fit_cases(text, Path::new("h.csv"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("`k`") && e.contains("line 2"), "{e}");
    let e = parse_fit_cases("coefficient,alpha0_deg\n", Path::new("h.csv"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("alphav_deg"), "{e}");
}

#[test]
fn static_fit_of_the_quasi_static_frame() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/mcalister1982");
    let p = dir.join("frame_13205_cl_alpha.csv");
    if !p.exists() {
        eprintln!("SKIPPED: ../shared/data/mcalister1982 is not present; the frame 13205 static fit did not run");
        return;
    }
    // Frame 13205 (k = 0.003, 5 ± 10 deg) is a quasi-static polar of the NACA 0012. The
    // single-break-point curve puts the break where the traced lift curve bends, near 10 deg
    // (issue 3 expects 10-13 deg; the fit gives 9.6 ± 0.3), with a lift slope near 2π.
    let polar = stallfit::fit::polar::read_polar(&p).unwrap();
    let f = stallfit::fit::static_fit::fit_static_curve(
        &polar.alpha_rad,
        &polar.coefficients[0].1,
        None,
        Some(0.01),
    )
    .unwrap();
    let a1 = f.curve.stall_angle_rad.to_degrees();
    assert!((9.0..13.5).contains(&a1), "stall angle {a1}");
    assert!((5.0..7.5).contains(&f.curve.slope_per_rad), "{f:?}");
    assert!(f.curve.post_stall_slope_per_rad > 0.0);
}

#[test]
fn a_three_hinge_static_curve_is_found_and_recovered() {
    // Harmonics made by the Table 5 model with a NACA 0012-like post-stall curve (a drop at
    // 10 deg, a partial recovery at 15 deg, levelling at 19 deg) on the 20-case design: the
    // BIC chooses three hinges and the fit returns the break angles to 0.05 deg and the slopes
    // to 1 % (noise-free data, the truth in the model class).
    use stallfit::aero::{Hinge, StaticCurve};
    use stallfit::fit::dynamic::HingeCount;
    use stallfit::fit::hinges::fit_with_hinges;
    let (mut m, _) = table5();
    let mut curve = StaticCurve::single_break(6.28, 10f64.to_radians(), 12.0);
    curve.further_hinges[0] = Hinge {
        angle_rad: 15f64.to_radians(),
        slope_per_rad: -7.0,
    };
    curve.further_hinges[1] = Hinge {
        angle_rad: 19f64.to_radians(),
        slope_per_rad: -3.0,
    };
    m.lift.static_curve = curve;
    let cases = cases_of(&m, &design20(), stallfit::signal::Coefficient::Cl);
    // The prior: the thesis's one-hinge Table 5 curve.
    let (_, prior) = table5();
    let settings = DynamicFitSettings {
        hinges: HingeCount::Select { max: 4 },
        starts: 8,
        prior: None,
        ..Default::default()
    };
    let (fit, trials) = fit_with_hinges(&cases, R3Form::Absolute, prior, &settings).unwrap();
    let found = stallfit::fit::dynamic::curve_of_vector(&fit.vector);
    assert_eq!(found.hinge_count(), 3, "{trials:?}");
    let want = [(10.0, 12.0), (15.0, -7.0), (19.0, -3.0)];
    for ((a, b), (wa, wb)) in found.hinges().zip(want) {
        assert!((a.to_degrees() - wa).abs() < 0.05, "{:?}", found);
        assert!((b - wb).abs() < 0.01 * wb.abs(), "{:?}", found);
    }
}

#[test]
fn normal_force_is_fitted_with_the_lift_equations_and_round_trips() {
    // C_N cases made by the lift's ONERA equations with a static curve of their own
    // (a0 6.0 /rad, stall 12 deg, b1 6.0 /rad; the Table 5 r-parabolas) on the 20-case design:
    // the refit's [normal] section reproduces them (noise-free: to 1e-6), the lift and moment
    // sections stay the prior's, and the fit file reads back with schema version 2.
    let (mut m, _) = table5();
    m.lift.static_curve = stallfit::aero::StaticCurve::single_break(6.0, 12f64.to_radians(), 6.0);
    let cases = cases_of(&m, &design20(), stallfit::signal::Coefficient::Cn);
    let settings = DynamicFitSettings {
        prior: None,
        free: FitParameter::ALL[..9].to_vec(),
        ..Default::default()
    };
    let r = refit(&FitTable::chen1993_table5(), &cases, None, &settings).unwrap();
    assert!(r.lift.is_none() && r.moment.is_none() && r.normal.is_some());
    let (force, rp) = r.table.normal_model().unwrap();
    for c in &cases {
        let p = force
            .pitch_response_own_r(
                &rp,
                c.motion.alpha0_rad,
                c.motion.alphav_rad,
                c.motion.reduced_frequency,
            )
            .total;
        assert!(
            p.max_abs_diff(&c.harmonics) < 1e-6,
            "case {}: {p:?}",
            c.label
        );
    }
    let text = r.table.to_toml_string();
    let back = FitTable::from_toml_str(&text, Path::new("cn.toml")).unwrap();
    assert_eq!(back.schema_version, 2);
    assert_eq!(back.normal, r.table.normal);
    assert_eq!(back.lift, FitTable::chen1993_table5().lift);
}

#[test]
fn a_negative_stall_of_its_own_is_held_through_a_refit_and_fits_what_the_mirror_cannot() {
    // Truth: the Table 5 set with a lift that stalls earlier below zero (at -7 deg, deviation
    // slope 5 /rad), as a cambered airfoil does. Its lift harmonics on 12 motions, half of
    // them reaching below -7 deg, are fitted from a start with other r values (HARM7d1's
    // magnitudes) and the truth's negative side in the prior: the refit keeps the negative
    // side in its file (schema 4) and returns the truth's stall angle, slope and r values
    // (noise-free data: 1e-4 relative). The same data fitted with the mirrored curve misfit
    // by far more (the negative loops' mean and first harmonic are the negative stall's).
    let text = stallfit::aero::CHEN1993_TABLE5
        .replace("schema_version = 1", "schema_version = 4")
        .replace(
            "post_stall_slope_per_rad = 8.30\n",
            "post_stall_slope_per_rad = 8.30\nnegative_break_points = [{ angle_deg = -7.0, slope_per_rad = 5.0 }]\n",
        );
    let truth = FitTable::from_toml_str(&text, Path::new("truth.toml")).unwrap();
    let m = truth.model();
    let design: Vec<(f64, f64, f64)> = (0..12)
        .map(|i| {
            let f = i as f64;
            (
                -8.0 + 2.0 * f,
                6.0 + (f * 3.7) % 6.0,
                0.05 + (f * 0.061) % 0.2,
            )
        })
        .collect();
    let cases = cases_of(&m, &design, stallfit::signal::Coefficient::Cl);
    let mut start = truth.clone();
    start.lift.r_parabolas.r10 = 0.5;
    start.lift.r_parabolas.r20 = 0.3;
    start.lift.r_parabolas.r30 = -0.1;
    let settings = DynamicFitSettings {
        free: ["alpha1", "b1", "r10", "r12", "r20", "r22", "r30", "r32"]
            .iter()
            .map(|n| FitParameter::from_name(n).unwrap())
            .collect(),
        hinges: stallfit::fit::dynamic::HingeCount::Prior,
        prior: None,
        ..Default::default()
    };
    let out = refit(&start, &cases, None, &settings).unwrap();
    assert_eq!(
        out.table.lift.negative_break_points,
        truth.lift.negative_break_points
    );
    assert_eq!(out.table.minimum_schema_version(), 4);
    let (a, b) = (out.table.model(), m);
    let pa = parameter_vector(&a.lift.static_curve, &a.lift_r, &a.lift.linear);
    let pb = parameter_vector(&b.lift.static_curve, &b.lift_r, &b.lift.linear);
    for i in 1..9 {
        assert!(
            (pa[i] - pb[i]).abs() < 1e-4 * (pb[i].abs() + 0.01),
            "parameter {i}: {} against the truth's {}",
            pa[i],
            pb[i]
        );
    }
    let own_rms = out.lift.as_ref().unwrap().rms_after;
    let mut mirrored = start.clone();
    mirrored.lift.negative_break_points.clear();
    let out = refit(&mirrored, &cases, None, &settings).unwrap();
    let mirror_rms = out.lift.as_ref().unwrap().rms_after;
    assert!(out.table.lift.negative_break_points.is_empty());
    assert!(
        own_rms < 1e-6 && mirror_rms > 0.01,
        "rms with the negative stall {own_rms}, with the mirror {mirror_rms}"
    );
}

#[test]
fn failed_starts_are_counted_and_named_in_the_verdict() {
    // Issue "One vocabulary": failed starts must be counted and reported, never dropped. On
    // the noise-free Table 6 harmonics every one of the 8 starts ends with a finite cost (the
    // model is finite everywhere inside the parameter ranges the starts are clamped to); a fit
    // that lost starts says how many in its verdict.
    let (_, truth) = table5();
    let cases = synthetic_cases(TABLE6.as_ref());
    let settings = DynamicFitSettings {
        prior: None,
        ..Default::default()
    };
    let mut fit = fit_dynamic(&cases, R3Form::Absolute, truth, &settings).unwrap();
    assert_eq!(fit.failed_starts, 0);
    assert_eq!(fit.starts.0, settings.starts);
    fit.failed_starts = 3;
    let reasons = match fit.verdict() {
        stallfit::fit::outcome::FitVerdict::PoorlyDetermined(r) => r,
        v => panic!("{v:?}"),
    };
    let want = format!("3 of {} starts failed", settings.starts + 3);
    assert!(reasons.iter().any(|r| r.contains(&want)), "{reasons:?}");
}

#[test]
fn the_summary_says_what_the_prior_was_weighed_by() {
    // A Gaussian prior that takes its weight from the data is weighed by the rms of the same
    // fit without the prior: the oracle is that fit itself, made by the binary with
    // `--prior-width none` on the thesis's Table 7 cases (one hinge, so both fit the same
    // curve). The summary's `prior_harmonic_error` row and the fit file's record must be it.
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let tmp = tempfile::tempdir().unwrap();
    let run = |width: &str| {
        let out = tmp.path().join(format!("{width}.toml"));
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_stallfit"))
            .args([
                "fit",
                "--harmonics",
                "data/chen1993/table7_experimental.csv",
            ])
            .args(["--hinges", "1", "--prior-width", width, "--out"])
            .arg(&out)
            .current_dir(dir)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let summary = String::from_utf8_lossy(&o.stdout).to_string();
        let row = |name: &str| -> Option<f64> {
            summary
                .lines()
                .find(|l| l.starts_with(&format!("cl,{name},")))
                .map(|l| l.split(',').nth(2).unwrap().parse().unwrap())
        };
        let file: toml::Table = std::fs::read_to_string(&out).unwrap().parse().unwrap();
        let recorded = file["provenance"]["details"]["lift"]
            .get("prior_harmonic_error")
            .map(|v| v.as_float().unwrap());
        (
            row("rms_after").unwrap(),
            row("prior_harmonic_error"),
            recorded,
        )
    };
    let (without_rms, without_row, without_record) = run("none");
    assert_eq!((without_row, without_record), (None, None));
    let (_, row, recorded) = run("1");
    let row = row.expect("a prior_harmonic_error row");
    assert!(
        (row - without_rms).abs() <= 1e-12 * without_rms,
        "{row} against {without_rms}"
    );
    // The summary prints 15 significant digits, the file all of them.
    let recorded = recorded.expect("the fit file's record");
    assert!(
        (recorded - row).abs() <= 1e-12 * row,
        "{recorded} against {row}"
    );
}
