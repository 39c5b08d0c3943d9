//! The multi-harmonic balance of the whole time-domain system and its Hill stability,
//! checked against an independent computation of the same cycles: the periodic orbit by
//! shooting with its monodromy matrix (`flutter::floquet`, integrated by Dormand-Prince at
//! rtol 1e-9).

use stallfit::aero::FitTable;
use stallfit::flutter::branches::{limit_cycle_branch_ended, BranchFamily, LimitCyclePoint};
use stallfit::flutter::floquet::{cycle_stability, FloquetSettings};
use stallfit::flutter::harmonic_balance::FlutterModel;
use stallfit::flutter::multi_harmonic::{
    balance_cycle, hill_stability, BalanceSettings, CycleConstraint, DEFAULT_HARMONICS,
};
use stallfit::structure::Wing;

/// The Table 5 branch at `root_deg` (0.5 to 16 deg by 0.5) of `family`, with its model.
fn table5_branch(root_deg: f64, family: BranchFamily) -> (FlutterModel, Vec<LimitCyclePoint>) {
    let wing = Wing::chen1993();
    let aero = FitTable::chen1993_table5().model();
    let branch = limit_cycle_branch_ended(
        &wing,
        aero,
        root_deg.to_radians(),
        16f64.to_radians(),
        0.5f64.to_radians(),
        family,
        &Default::default(),
    )
    .unwrap();
    (
        FlutterModel::new(&wing, aero, root_deg.to_radians()).unwrap(),
        branch.points,
    )
}

/// Every `stride`-th torsion cycle of the Table 5 branches at 1, 5, 10 and 15 deg, at the
/// default order on `samples` samples a period (0: the default): the balance at the cycle's
/// speed against its shooting orbit. The tolerances: amplitude 0.005 deg, frequency
/// 1e-4 relative, the largest multiplier's modulus 1e-3 (relative above 1), the same verdict
/// farther than 0.02 from the unit circle.
fn balance_against_shooting(stride: usize, samples: usize) {
    let settings = BalanceSettings {
        time_samples: samples,
        ..BalanceSettings::with_harmonics(DEFAULT_HARMONICS)
    };
    let mut checked = 0;
    for root in [1.0, 5.0, 10.0, 15.0] {
        let (equations, points) = table5_branch(root, BranchFamily::Torsion);
        for p in points.iter().step_by(stride) {
            let Ok(shot) = cycle_stability(&equations, &p.point, &FloquetSettings::default())
            else {
                continue;
            };
            if !shot.is_of_the_balance_cycle() || shot.neutral() {
                continue;
            }
            let cycle =
                balance_cycle(&equations, &p.point, CycleConstraint::Speed, &settings).unwrap();
            let hill =
                hill_stability(&equations, &cycle, p.point.amplitude_deg, &settings).unwrap();
            let at = format!("root {root} deg, {:.2}-deg cycle", p.point.amplitude_deg);
            let da = (cycle.amplitude_deg - shot.orbit.amplitude_deg).abs();
            assert!(da <= 0.005, "{at}: amplitude {da:.4} deg from shooting's");
            let df = (cycle.frequency_hz / shot.orbit.frequency_hz - 1.0).abs();
            assert!(df <= 1e-4, "{at}: frequency {df:.2e} from shooting's");
            let dm = (hill.max_abs() - shot.max_abs()).abs();
            assert!(
                dm <= 1e-3 * shot.max_abs().max(1.0),
                "{at}: largest multiplier {} against shooting's {}",
                hill.max_abs(),
                shot.max_abs()
            );
            if (shot.max_abs() - 1.0).abs() > 0.02 {
                assert_eq!(hill.stable(), shot.stable(), "{at}: verdicts differ");
            }
            checked += 1;
        }
    }
    assert!(checked >= 60 / stride, "only {checked} cycles compared");
}

#[test]
fn the_balance_is_the_shooting_orbit_on_the_table5_branches() {
    balance_against_shooting(4, 0);
}

#[test]
fn the_balance_converges_to_the_orbit_as_the_harmonics_grow() {
    // The truncation error at 1, 2 and 3 harmonics on the 9.5-deg cycle at 1 deg root angle
    // (the one-harmonic balance of the whole system sits 0.01-0.04 deg from the orbit).
    let (equations, points) = table5_branch(1.0, BranchFamily::Torsion);
    let p = points
        .iter()
        .find(|p| (p.point.amplitude_deg - 9.5).abs() < 1e-6)
        .unwrap();
    let shot = cycle_stability(&equations, &p.point, &FloquetSettings::default()).unwrap();
    let error = |h: usize| {
        let c = balance_cycle(
            &equations,
            &p.point,
            CycleConstraint::Speed,
            &BalanceSettings::with_harmonics(h),
        )
        .unwrap();
        (c.amplitude_deg - shot.orbit.amplitude_deg).abs()
    };
    let (e1, e3) = (error(1), error(3));
    assert!(e1 > 0.005, "one harmonic already within 0.005 deg: {e1}");
    assert!(e3 < 0.3 * e1, "three harmonics {e3} against one {e1}");
}

/// `stallfit flutter lco` at 1 deg root angle with `extra` arguments: its CSV and stderr.
fn lco(extra: &[&str]) -> (String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_stallfit"))
        .args([
            "flutter",
            "lco",
            "--root-angle-deg",
            "1",
            "--max-amplitude-deg",
            "4",
        ])
        .args(extra)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    (
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

#[test]
fn one_harmonic_is_the_thesis_branch_byte_for_byte() {
    // The issue: at H = 1 every table as today.
    assert_eq!(lco(&[]).0, lco(&["--harmonics", "1"]).0);
}

#[test]
fn hill_fills_the_stability_columns_and_says_so() {
    // Every cycle of this branch is unstable by shooting (|μ| 1.19-1.24, tests/stability.rs's
    // method); Hill's verdicts are the same, and the report names the method.
    let (csv, err) = lco(&["--stability", "hill"]);
    assert!(err.contains("Hill's matrix"), "{err}");
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 8);
    assert!(
        rows.iter()
            .all(|r| r.contains(",false,") && r.contains(",unstable,")),
        "{csv}"
    );
    let (shot, _) = lco(&[]);
    let mu = |csv: &str| -> Vec<f64> {
        let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
        let at = header.iter().position(|c| *c == "floquet_max_abs").unwrap();
        csv.lines()
            .skip(1)
            .map(|l| l.split(',').nth(at).unwrap().parse().unwrap())
            .collect()
    };
    for (h, s) in mu(&csv).iter().zip(mu(&shot)) {
        assert!((h - s).abs() <= 1e-3 * s, "Hill {h} against shooting {s}");
    }
}

#[test]
fn harmonics_above_one_rebalance_the_rows_and_report_the_truncation() {
    let (csv, err) = lco(&["--harmonics", "4"]);
    assert!(err.contains("at 8 harmonics"), "{err}");
    let (thesis, _) = lco(&[]);
    assert_eq!(csv.lines().count(), thesis.lines().count());
    // The rows keep the thesis rows' amplitudes (the balance is solved at each).
    for (a, b) in csv.lines().zip(thesis.lines()).skip(1) {
        let amp = |l: &str| l.split(',').nth(1).unwrap().parse::<f64>().unwrap();
        assert!((amp(a) - amp(b)).abs() < 1e-9, "{a} / {b}");
    }
}
