//! The whole pipeline on the bundled data (issue 7 target on the project's 2-core machine:
//! under 2 s): six loops -> harmonics -> fit -> linear flutter -> four limit-cycle branches
//! -> the 16-angle boundary -> report folder with 23 files.

use criterion::{criterion_group, criterion_main, Criterion};
use stallfit::pipeline::{bundled_manifest, run, PipelineSettings};

fn pipeline(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("report");
    let settings = PipelineSettings::default();
    let manifests = [bundled_manifest()];
    let mut group = c.benchmark_group("pipeline");
    group.sample_size(10);
    group.bench_function("bundled_data_to_report", |b| {
        b.iter(|| run(&manifests, &settings, &out, true, &mut |_| {}).unwrap())
    });
    group.finish();
}

criterion_group!(benches, pipeline);
criterion_main!(benches);
