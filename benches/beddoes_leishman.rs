//! The Beddoes-Leishman model's periodic response to one prescribed pitch oscillation (issue
//! 42: target under 1 ms a case; the published code takes 36-235 s a case under Octave), on
//! two of the reference cases: Glasgow run 11013621 (M 0.116, k 0.100, 13.8 +- 8.3 deg, deep
//! stall) and McAlister frame 8021 (M 0.035, k 0.151, 10 +- 10 deg).

use criterion::{criterion_group, criterion_main, Criterion};
use stallfit::aero::beddoes_leishman::{BlFit, PitchRunSettings};
use std::hint::black_box;

fn periodic_response(c: &mut Criterion) {
    let fit = BlFit::dsm2021_naca0012();
    for (name, mach, k, a0, av) in [
        (
            "bl_cycle_glasgow_11013621",
            0.11584,
            0.10016,
            13.7562f64,
            8.3258f64,
        ),
        ("bl_cycle_mcalister_8021", 0.035, 0.151, 10.0, 10.0),
    ] {
        let model = fit.model_at(mach).unwrap();
        let settings = PitchRunSettings::default();
        c.bench_function(name, |b| {
            b.iter(|| {
                model
                    .pitch_response(black_box(a0.to_radians()), av.to_radians(), k, &settings)
                    .unwrap()
                    .samples
                    .len()
            })
        });
    }
}

criterion_group!(benches, periodic_response);
criterion_main!(benches);
