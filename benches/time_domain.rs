//! Time integration of the coupled ONERA-structure system (issue 6 target on the project's
//! 2-core machine: τ = 3000 in under 50 ms; scipy's DOP853 takes 6-11 s for the same run).

use criterion::{criterion_group, criterion_main, Criterion};
use stallfit::aero::FitTable;
use stallfit::flutter::harmonic_balance::FlutterModel;
use stallfit::flutter::simulate::{simulate, SimulationSettings, StartedFrom};
use stallfit::flutter::time_domain::{RMode, TimeDomainModel};
use stallfit::structure::Wing;
use std::f64::consts::TAU;

fn time_domain(c: &mut Criterion) {
    let wing = Wing::chen1993();
    let aero = FitTable::chen1993_table5().model();
    let root = 10f64.to_radians();
    let mut group = c.benchmark_group("time_domain");
    group.sample_size(20);
    for r_mode in [RMode::Frozen, RMode::Instantaneous] {
        let eq = FlutterModel::new(&wing, aero, root).unwrap();
        // 15.4 m/s: a stable 9 deg torsion cycle at θR = 10 deg (stall every cycle).
        let model = TimeDomainModel::new(eq, 15.4, r_mode, 2.0).unwrap();
        // Started near the static twist (q2o = 0.2) with a 1 deg disturbance.
        let y0 = model.rest_state(0.0, 0.2, 1f64.to_radians());
        let settings = SimulationSettings {
            r_mode,
            max_cycles: 3000.0 * model.torsion_reduced_frequency() / TAU,
            stop_when_settled: false,
            max_amplitude_deg: 1e3,
            ..SimulationSettings::default()
        };
        group.bench_function(format!("tau_3000_theta_r_10deg_{}", r_mode.name()), |b| {
            b.iter(|| simulate(&model, y0, StartedFrom::GivenState, &settings, None).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, time_domain);
criterion_main!(benches);
