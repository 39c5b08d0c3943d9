//! Harmonic extraction from a one-million-row uniform time history (issue 8: at least 50 MB/s
//! of CSV on the project's 2-core machine, memory proportional to one cycle; issue 15:
//! 150 MB/s).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use stallfit::aero::{synthesize, FitTable, PitchOscillation, SynthLayout, SynthSettings};
use stallfit::report::{model::synth_table, OutputFormat};
use stallfit::signal::extract::{extract_harmonics, ExtractionSettings};

fn million_rows(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("million.csv");
    let model = FitTable::chen1993_table5().model();
    let osc = PitchOscillation::from_degrees(9.8, 9.9, 0.104).unwrap();
    let settings = SynthSettings {
        layout: SynthLayout::Time {
            semichord_m: 0.305,
            speed_mps: 12.0,
        },
        cycles: 1000,
        samples_per_cycle: 1000,
        noise: 0.01,
        ..Default::default()
    };
    let samples = synthesize(&model, &osc, &settings).unwrap();
    let text = synth_table(&samples, settings.layout).render(OutputFormat::Csv);
    std::fs::write(&path, &text).unwrap();
    drop(samples);
    let mut group = c.benchmark_group("harmonics");
    group.sample_size(10);
    group.throughput(Throughput::Bytes(text.len() as u64));
    group.bench_function("time_history_1e6_rows", |b| {
        b.iter(|| extract_harmonics(&path, &ExtractionSettings::default()).unwrap())
    });
    group.finish();
}

criterion_group!(benches, million_rows);
criterion_main!(benches);
