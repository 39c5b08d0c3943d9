//! The harmonic-balance flutter solver (issue 5 targets on the project's 2-core machine: one
//! Newton solve under 5 µs, a 120-point branch under 1 ms, the boundary for 61 root angles
//! under 100 ms).

use criterion::{criterion_group, criterion_main, Criterion};
use stallfit::aero::FitTable;
use stallfit::flutter::branches::{
    flutter_boundaries_observed, flutter_boundary, flutter_onset, limit_cycle_branch,
    root_angle_branch, BranchFamily, BranchSettings,
};
use stallfit::flutter::harmonic_balance::FlutterModel;
use stallfit::numeric::newton::NewtonSettings;
use stallfit::structure::Wing;

fn nonlinear(c: &mut Criterion) {
    let wing = Wing::chen1993();
    let aero = FitTable::chen1993_table5().model();
    let s = BranchSettings::default();
    let tr = 5f64.to_radians();
    let onset = flutter_onset(&wing, aero, tr, 1f64.to_radians(), &s).unwrap();
    let model = FlutterModel::new(&wing, aero, tr).unwrap();
    // A Newton solve from a start 1 % off the solution.
    let start = onset.point.x.map(|v| v * 1.01);
    c.bench_function("newton_solve_theta_r_5deg", |b| {
        b.iter(|| {
            model
                .solve(start, onset.point.q2s, NewtonSettings::new(1e-10, 30))
                .unwrap()
        })
    });
    c.bench_function("residual_and_dual_jacobian", |b| {
        b.iter(|| model.jacobian(&onset.point.x, onset.point.q2s))
    });
    let mut group = c.benchmark_group("branches");
    group.sample_size(10);
    group.bench_function("branch_120_points_theta_r_5deg", |b| {
        b.iter(|| {
            limit_cycle_branch(&wing, aero, tr, 12f64.to_radians(), 0.1f64.to_radians(), &s)
                .unwrap()
        })
    });
    // The branch's onset alone: the branch's points cost the difference over 120.
    group.bench_function("onset_theta_r_5deg", |b| {
        b.iter(|| flutter_onset(&wing, aero, tr, 1f64.to_radians(), &s).unwrap())
    });
    let angles: Vec<f64> = (0..=60).map(|i| (0.25 * i as f64).to_radians()).collect();
    group.bench_function("boundary_61_root_angles", |b| {
        b.iter(|| flutter_boundary(&wing, aero, &angles, 1f64.to_radians(), &s))
    });
    // Issue 15: both families at 61 root angles under 20 ms (the bending family's own march).
    group.bench_function("boundary_61_root_angles_both_families", |b| {
        b.iter(|| {
            flutter_boundaries_observed(
                &wing,
                aero,
                &angles,
                1f64.to_radians(),
                &[BranchFamily::Torsion, BranchFamily::Bending],
                &s,
                &|_, _| {},
            )
        })
    });
    // The same cycle followed from 1 to 15 deg in steps of 0.25 deg (57 angles) by
    // pseudo-arclength continuation in root angle, onset at 1 deg included.
    group.bench_function("root_angle_continuation_57_angles", |b| {
        b.iter(|| {
            root_angle_branch(
                &wing,
                aero,
                1f64.to_radians(),
                stallfit::flutter::branches::RootAngleGrid {
                    from_rad: 1f64.to_radians(),
                    to_rad: 15f64.to_radians(),
                    step_rad: 0.25f64.to_radians(),
                },
                BranchFamily::Torsion,
                &s,
            )
            .unwrap()
        })
    });
    group.finish();
}

/// The boundary's band (issue "Which limit cycles are real", item 3: a 61-angle torsion
/// boundary with 1000 samples under 10 s): the refit of the bundled loops, 1000 parameter sets
/// drawn from its covariance, the onset at 61 root angles for each.
fn band(c: &mut Criterion) {
    let manifest =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/synthetic/cases.csv");
    let cases = stallfit::pipeline::cases_from_file(&manifest).unwrap();
    let fit = stallfit::fit::refit::refit(
        &FitTable::chen1993_table5(),
        &cases,
        None,
        &Default::default(),
    )
    .unwrap()
    .table;
    let wing = Wing::chen1993();
    let angles: Vec<f64> = (0..=60).map(|i| (0.25 * i as f64).to_radians()).collect();
    let mut group = c.benchmark_group("band");
    group.sample_size(10);
    group.bench_function("boundary_band_61_angles_1000_samples", |b| {
        b.iter(|| {
            let models: Vec<_> = stallfit::fit::uncertainty::draw_fit_tables(&fit, 1000, 1)
                .unwrap()
                .iter()
                .map(|t| t.model())
                .collect();
            stallfit::flutter::branches::boundary_band(
                &wing,
                &models,
                &angles,
                1f64.to_radians(),
                BranchFamily::Torsion,
                &Default::default(),
            )
        })
    });
    group.finish();
}

/// The stability of cycles (issue "Which limit cycles are real", items 1-2 targets: the
/// Floquet multipliers of one cycle under 200 µs, a 120-point branch with stability under
/// 20 ms): shooting from the harmonic-balance cycle and the monodromy matrix.
fn stability(c: &mut Criterion) {
    use stallfit::flutter::floquet::{branch_stability, cycle_stability, FloquetSettings};
    let wing = Wing::chen1993();
    let aero = FitTable::chen1993_table5().model();
    let s = BranchSettings::default();
    let tr = 5f64.to_radians();
    let model = FlutterModel::new(&wing, aero, tr).unwrap();
    let branch =
        limit_cycle_branch(&wing, aero, tr, 12f64.to_radians(), 0.1f64.to_radians(), &s).unwrap();
    let settings = FloquetSettings::default();
    // The 6-deg cycle at root angle 5 deg (stable, 3 Newton iterations from the balance).
    let cycle = branch
        .iter()
        .min_by(|a, b| {
            (a.point.amplitude_deg - 6.0)
                .abs()
                .total_cmp(&(b.point.amplitude_deg - 6.0).abs())
        })
        .unwrap();
    let mut group = c.benchmark_group("stability");
    group.sample_size(10);
    group.bench_function("floquet_one_cycle_theta_r_5deg_6deg", |b| {
        b.iter(|| cycle_stability(&model, &cycle.point, &settings).unwrap())
    });
    group.bench_function("branch_120_points_with_stability_theta_r_5deg", |b| {
        b.iter(|| branch_stability(&model, &branch, &settings))
    });
    // The same cycle and branch by the multi-harmonic balance at its default order (issue
    // "Limit cycles to any harmonic order": one cycle with its stability under 300 µs, a
    // 120-point branch under 40 ms): the balance at the cycle's speed, then Hill's matrix or
    // the monodromy matrix along the balance.
    use stallfit::flutter::multi_harmonic::{
        balance_cycle, branch_stability_by_balance, hill_stability, monodromy_stability,
        BalanceSettings, BalancedStability, CycleConstraint,
    };
    let mh = BalanceSettings::default();
    let at_speed = || balance_cycle(&model, &cycle.point, CycleConstraint::Speed, &mh).unwrap();
    group.bench_function("balance_one_cycle_theta_r_5deg_6deg", |b| b.iter(at_speed));
    group.bench_function("balance_and_monodromy_one_cycle_theta_r_5deg_6deg", |b| {
        b.iter(|| monodromy_stability(&model, &at_speed(), 6.0, &mh).unwrap())
    });
    group.bench_function("balance_and_hill_one_cycle_theta_r_5deg_6deg", |b| {
        b.iter(|| hill_stability(&model, &at_speed(), 6.0, &mh).unwrap())
    });
    group.bench_function("branch_120_points_balance_monodromy_theta_r_5deg", |b| {
        b.iter(|| branch_stability_by_balance(&model, &branch, BalancedStability::Monodromy, &mh))
    });
    group.finish();
}

criterion_group!(benches, nonlinear, band, stability);
criterion_main!(benches);
