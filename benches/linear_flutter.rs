//! Table 1 (Padé, U-g typical, U-g spanwise with the single-lag Theodorsen function) for the
//! thesis wing (issue 4: target under 2 ms on the project's 2-core machine).

use criterion::{criterion_group, criterion_main, Criterion};
use stallfit::aero::theodorsen::TheodorsenModel;
use stallfit::aero::FitTable;
use stallfit::flutter::{linear_flutter_table, LinearSettings};
use stallfit::structure::Wing;

fn table1(c: &mut Criterion) {
    let wing = Wing::chen1993();
    let settings = LinearSettings::default();
    let aero = FitTable::chen1993_table5().model();
    c.bench_function("table1_linear_flutter_single_lag", |b| {
        b.iter(|| {
            linear_flutter_table(&wing, &aero, TheodorsenModel::THESIS_SINGLE_LAG, &settings)
                .unwrap()
        })
    });
    c.bench_function("table1_ug_exact_theodorsen", |b| {
        b.iter(|| linear_flutter_table(&wing, &aero, TheodorsenModel::Exact, &settings).unwrap())
    });
}

criterion_group!(benches, table1);
criterion_main!(benches);
