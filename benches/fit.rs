//! The fits (issue 3 targets on the project's 2-core machine: the eight-parameter dynamic fit
//! to six cases under 5 ms, the static fit under 5 ms).

use criterion::{criterion_group, criterion_main, Criterion};
use stallfit::aero::{FitTable, R3Form};
use stallfit::fit::cases::parse_fit_cases;
use stallfit::fit::dynamic::{fit_dynamic, parameter_vector, DynamicFitSettings};
use stallfit::fit::static_fit::fit_static_curve;
use std::path::Path;

/// A polar of `points` angles every 0.25 deg from `from_deg` on `curve`, with a smooth
/// sinusoidal "noise" of amplitude `noise`.
fn polar(
    curve: &stallfit::aero::StaticCurve,
    from_deg: f64,
    points: usize,
    noise: f64,
) -> (Vec<f64>, Vec<f64>) {
    let alpha: Vec<f64> = (0..points)
        .map(|i| (from_deg + 0.25 * i as f64).to_radians())
        .collect();
    let c = alpha
        .iter()
        .map(|&a| curve.value(a) + noise * (a * 37.0).sin())
        .collect();
    (alpha, c)
}

/// The static fit with its default options: hinges 1 to 4 by BIC, the negative side searched.
fn fit_with_defaults(alpha: &[f64], cl: &[f64]) -> stallfit::fit::static_fit::StaticFit {
    stallfit::fit::static_fit::fit_static_curve_with(
        alpha,
        cl,
        &stallfit::fit::static_fit::StaticFitOptions::default(),
    )
    .unwrap()
}

fn fits(c: &mut Criterion) {
    let text = include_str!("../data/chen1993/table7_experimental.csv");
    let cases: Vec<_> = parse_fit_cases(text, Path::new("t7"))
        .unwrap()
        .into_iter()
        .filter(|c| c.coefficient == "cl")
        .collect();
    let m = FitTable::chen1993_table5().model();
    let prior = parameter_vector(&m.lift.static_curve, &m.lift_r, &m.lift.linear);
    let settings = DynamicFitSettings::default();
    c.bench_function("dynamic_fit_8_parameters_6_cases_8_starts", |b| {
        b.iter(|| fit_dynamic(&cases, R3Form::Absolute, prior, &settings).unwrap())
    });
    let one = DynamicFitSettings {
        starts: 1,
        ..Default::default()
    };
    c.bench_function("dynamic_fit_8_parameters_6_cases_1_start", |b| {
        b.iter(|| fit_dynamic(&cases, R3Form::Absolute, prior, &one).unwrap())
    });
    // A 101-point polar from the Table 5 lift curve (-5 to 20 deg).
    let (alpha, cl) = polar(&m.lift.static_curve, -5.0, 101, 0.01);
    c.bench_function("static_fit_101_points", |b| {
        b.iter(|| fit_static_curve(&alpha, &cl, None, Some(0.01)).unwrap())
    });
    // The same polar with 1 to 4 hinges chosen by BIC (issue "Trustworthy refits": under
    // 20 ms).
    c.bench_function("static_fit_101_points_hinge_selection", |b| {
        b.iter(|| fit_with_defaults(&alpha, &cl))
    });
    // A cambered polar past both stalls (-20 to 22 deg; stall at 13 deg levelling at 18, a
    // negative stall of its own at -9): both sides' hinges searched (issue "Trustworthy
    // refits": the static fit with hinge selection under 20 ms).
    let mut cambered = stallfit::aero::StaticCurve::single_break(6.0, 13f64.to_radians(), 9.0);
    cambered.zero_angle_coefficient = 0.15;
    cambered.further_hinges[0].angle_rad = 18f64.to_radians();
    cambered.further_hinges[0].slope_per_rad = -5.0;
    let mut side = [stallfit::aero::Hinge {
        angle_rad: 0.0,
        slope_per_rad: 0.0,
    }; stallfit::aero::MAX_HINGES];
    side[0].angle_rad = (-9f64).to_radians();
    side[0].slope_per_rad = 6.0;
    cambered.negative_stall = Some(side);
    let (alpha, cl) = polar(&cambered, -20.0, 169, 0.005);
    c.bench_function("static_fit_169_points_both_stalls", |b| {
        b.iter(|| fit_with_defaults(&alpha, &cl))
    });
}

criterion_group!(benches, fits);
criterion_main!(benches);
