//! The Glasgow dynamic-stall runs in ../shared/data/glasgow1991 (skipped, with a note, when
//! absent): reading and extracting all 73 runs (issue "Refit from the public dynamic-stall
//! databases": under 100 ms), and the 5-fold validation of the 72 good ones (under 2 s); the
//! NACA 0012 across Mach numbers ([`naca0012_mach`]).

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
    // One coefficient's dynamic fit of the 72 runs (issue "Trustworthy refits": under 100
    // ms): the lift with the default settings (hinge count by BIC, Gaussian prior, 8 starts).
    let cl: Vec<_> = cases
        .iter()
        .filter(|c| c.coefficient == stallfit::signal::Coefficient::Cl)
        .cloned()
        .collect();
    let model = prior.model();
    let start = stallfit::fit::dynamic::parameter_vector(
        &model.lift.static_curve,
        &model.lift_r,
        &model.lift.linear,
    );
    group.bench_function("glasgow_dynamic_fit_cl_72_runs", |b| {
        b.iter(|| {
            stallfit::fit::hinges::fit_with_hinges(
                &cl,
                model.lift_r.r3_form,
                start,
                &DynamicFitSettings::default(),
            )
            .unwrap()
        })
    });
    group.bench_function("glasgow_refit_cl_cm_cn_72_runs", |b| {
        b.iter(|| {
            stallfit::fit::refit::refit(&prior, &cases, None, &DynamicFitSettings::default())
                .unwrap()
        })
    });
    // The same refit with r at the instantaneous deviation (Hill's method, `--r-mode
    // instantaneous`): the frozen model's multi-start search, then one start of Hill's.
    let instantaneous = DynamicFitSettings {
        r_mode: stallfit::aero::RMode::Instantaneous,
        ..DynamicFitSettings::default()
    };
    group.bench_function("glasgow_refit_cl_cm_cn_72_runs_instantaneous", |b| {
        b.iter(|| stallfit::fit::refit::refit(&prior, &cases, None, &instantaneous).unwrap())
    });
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
    // The 5-fold validation with r at the instantaneous deviation: the C_L target of #19
    // (0.060) is met by this model, so its validation is what the 2 s target is held to.
    group.bench_function("glasgow_validate_5_folds_72_runs_instantaneous", |b| {
        b.iter(|| validate(&prior, &cases, None, &instantaneous, &Split::Folds(5), None).unwrap())
    });
    // `validate --r-mode auto`: both modes' 5-fold validations, the lower kept (issue 40's
    // 5 s target).
    group.bench_function("glasgow_validate_5_folds_72_runs_auto", |b| {
        b.iter(|| {
            stallfit::fit::r_mode_choice::validate_choosing_r_mode(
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

/// The NACA 0012 across Mach numbers (issue 41): the manifest and harmonics of the 64 traced
/// frames of the AMES-01 and the NACA 0012 at M 0.18-0.30 (target under 100 ms), and the
/// Mach-node fit of all NACA 0012 cases of the three databases, defaults with `--r-mode auto`
/// (target under 5 s). Skipped, with a note, without ../shared/data.
fn naca0012_mach(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data");
    let folder = |d: &str| root.join(d);
    let needed = [
        "mcalister1982",
        "glasgow1991",
        "mcalister1982_naca0012_m03",
        "mcalister1982_ames01",
    ];
    if needed.iter().any(|d| !folder(d).is_dir()) {
        eprintln!("SKIPPED: ../shared/data lacks a NACA 0012 or AMES-01 folder; no Mach benches");
        return;
    }
    let mut group = c.benchmark_group("mach");
    group.sample_size(10);
    let new_frames = [
        folder("mcalister1982_ames01"),
        folder("mcalister1982_naca0012_m03"),
    ];
    let cases_of = |dirs: &[std::path::PathBuf]| -> Vec<stallfit::fit::cases::FitCase> {
        dirs.iter()
            .flat_map(|d| {
                let rows = match stallfit::pipeline::traced::traced_rows(d).unwrap() {
                    Some(rows) => rows,
                    None => scan_runs(std::slice::from_ref(d)).unwrap().rows,
                };
                rows.into_iter()
                    .flat_map(|spec| stallfit::pipeline::fit_cases_of(&spec).unwrap())
                    .collect::<Vec<_>>()
            })
            .filter(|c| c.coefficient.is_fitted())
            .collect()
    };
    group.bench_function("manifest_and_harmonics_64_traced_frames", |b| {
        b.iter(|| cases_of(&new_frames).len())
    });
    let cases = cases_of(&[
        folder("mcalister1982"),
        folder("glasgow1991"),
        folder("mcalister1982_naca0012_m03"),
    ]);
    let prior = stallfit::aero::FitTable::chen1993_table5();
    let settings = DynamicFitSettings {
        mach_nodes: vec![0.035, 0.09, 0.27],
        ..DynamicFitSettings::default()
    };
    group.bench_function("naca0012_mach_node_fit_three_databases_auto", |b| {
        b.iter(|| {
            stallfit::fit::r_mode_choice::refit_choosing_r_mode(&prior, &cases, None, &settings)
                .unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, glasgow, naca0012_mach);
criterion_main!(benches);
