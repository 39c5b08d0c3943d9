//! The Glasgow dynamic-stall runs in ../shared/data/glasgow1991 (skipped, with a note, when
//! absent): reading and extracting all 73 runs (issue "Refit from the public dynamic-stall
//! databases": under 100 ms), and the 5-fold validation of the 72 good ones (under 2 s).

use criterion::{criterion_group, criterion_main, Criterion};
use stallfit::fit::dynamic::DynamicFitSettings;
use stallfit::fit::validate::{validate, Split};
use stallfit::pipeline::scan::{loop_files_in, scan_runs};
use stallfit::signal::extract::{extract_harmonics, ExtractionSettings};
use std::path::Path;

fn glasgow(c: &mut Criterion) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/glasgow1991");
    if !dir.is_dir() {
        eprintln!("SKIPPED: ../shared/data/glasgow1991 is not present; no database benches");
        return;
    }
    let files = loop_files_in(&dir).unwrap();
    let mut group = c.benchmark_group("database");
    group.sample_size(10);
    group.bench_function("glasgow_read_and_extract_73_runs", |b| {
        b.iter(|| {
            files
                .iter()
                .filter_map(|f| extract_harmonics(f, &ExtractionSettings::default()).ok())
                .count()
        })
    });
    let scan = scan_runs(std::slice::from_ref(&dir)).unwrap();
    let cases: Vec<_> = scan
        .rows
        .iter()
        .flat_map(|spec| stallfit::pipeline::fit_cases_of(spec).unwrap())
        .collect();
    let prior = stallfit::aero::FitTable::chen1993_table5();
    group.bench_function("glasgow_validate_5_folds_72_runs", |b| {
        b.iter(|| {
            validate(
                &prior,
                &cases,
                None,
                &DynamicFitSettings::default(),
                &Split::Folds(5),
                None,
            )
            .unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, glasgow);
criterion_main!(benches);
