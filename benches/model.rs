//! The six-case Table 7 evaluation of the 2-D ONERA model (issue 2: target under 10 µs for all
//! six cases, lift and moment, on the project's 2-core machine), in the thesis's closed form
//! and with r at the instantaneous deviation (Hill's method: the cost of
//! `--r-mode instantaneous` per evaluation).

use criterion::{criterion_group, criterion_main, Criterion};
use stallfit::aero::{AirfoilModel, FitTable, RMode};
use stallfit::reference::table6;
use std::hint::black_box;

fn six_cases(c: &mut Criterion, name: &str, model: AirfoilModel) {
    let cases: Vec<(f64, f64, f64)> = table6()
        .iter()
        .map(|c| {
            let m = c.motion;
            (m.alpha0_rad, m.alphav_rad, m.reduced_frequency)
        })
        .collect();
    c.bench_function(name, |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for &(a0, av, k) in black_box(&cases) {
                let r = model.pitch_response(a0, av, k);
                acc += r.lift.total.c0 + r.moment.total.s1;
            }
            acc
        })
    });
}

fn table7_six_cases(c: &mut Criterion) {
    let model = FitTable::chen1993_table5().model();
    six_cases(c, "table7_six_cases_lift_and_moment", model);
    let varying = AirfoilModel {
        r_mode: RMode::Instantaneous,
        ..model
    };
    six_cases(c, "table7_six_cases_lift_and_moment_varying_r", varying);
}

criterion_group!(benches, table7_six_cases);
criterion_main!(benches);
