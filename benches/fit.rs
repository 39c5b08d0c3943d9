//! The fits (issue 3 targets on the project's 2-core machine: the eight-parameter dynamic fit
//! to six cases under 5 ms, the static fit under 5 ms).

use criterion::{criterion_group, criterion_main, Criterion};
use stallfit::aero::{FitTable, R3Form};
use stallfit::fit::cases::read_fit_cases;
use stallfit::fit::dynamic::{fit_dynamic, parameter_vector, DynamicFitSettings};
use stallfit::fit::static_fit::fit_static_curve;
use std::path::Path;

fn fits(c: &mut Criterion) {
    let text = include_str!("../data/chen1993/table7_experimental.csv");
    let cases: Vec<_> = read_fit_cases(text, Path::new("t7"))
        .unwrap()
        .into_iter()
        .filter(|c| c.coefficient == "cl")
        .collect();
    let m = FitTable::chen1993_table5().model();
    let prior = parameter_vector(&m.lift.static_curve, &m.lift_r);
    let settings = DynamicFitSettings::default();
    c.bench_function("dynamic_fit_8_parameters_6_cases_8_starts", |b| {
        b.iter(|| fit_dynamic(&cases, m.lift.linear, R3Form::Absolute, prior, &settings).unwrap())
    });
    let one = DynamicFitSettings {
        starts: 1,
        ..Default::default()
    };
    c.bench_function("dynamic_fit_8_parameters_6_cases_1_start", |b| {
        b.iter(|| fit_dynamic(&cases, m.lift.linear, R3Form::Absolute, prior, &one).unwrap())
    });
    // A 101-point polar from the Table 5 lift curve (-5 to 20 deg).
    let curve = m.lift.static_curve;
    let alpha: Vec<f64> = (0..=100)
        .map(|i| (-5.0 + 0.25 * i as f64).to_radians())
        .collect();
    let cl: Vec<f64> = alpha
        .iter()
        .map(|&a| curve.value(a) + 0.01 * (a * 37.0).sin())
        .collect();
    c.bench_function("static_fit_101_points", |b| {
        b.iter(|| fit_static_curve(&alpha, &cl, None, Some(0.01)).unwrap())
    });
    // The same polar with 1 to 4 hinges chosen by BIC (issue "Trustworthy refits": under
    // 20 ms).
    c.bench_function("static_fit_101_points_hinge_selection", |b| {
        b.iter(|| {
            stallfit::fit::static_fit::fit_static_curve_with(
                &alpha,
                &cl,
                &stallfit::fit::static_fit::StaticFitOptions::default(),
            )
            .unwrap()
        })
    });
}

criterion_group!(benches, fits);
criterion_main!(benches);
