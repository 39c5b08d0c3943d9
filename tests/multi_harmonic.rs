//! The multi-harmonic balance of the whole time-domain system and its Hill stability,
//! checked against an independent computation of the same cycles: the periodic orbit by
//! shooting with its monodromy matrix (`flutter::floquet`, integrated by Dormand-Prince at
//! rtol 1e-9).

mod common;

use stallfit::flutter::branches::BranchFamily;
use stallfit::flutter::floquet::{
    cycle_stability, periodic_orbit_from, poincare_multipliers, CycleStability, FloquetSettings,
};
use stallfit::flutter::multi_harmonic::{
    balance_cycle, hill_stability, monodromy_stability, BalanceSettings, CycleConstraint,
    DEFAULT_HARMONICS,
};
use stallfit::flutter::time_domain::{RMode, TimeDomainModel, STATES};

use common::table5_branch;

/// Every `stride`-th torsion cycle of the Table 5 branches at 1, 5, 10 and 15 deg, at the
/// default order on `samples` samples a period (0: the default): the balance at the cycle's
/// speed against its shooting orbit. The tolerances: amplitude 0.005 deg, frequency
/// 1e-4 relative, the largest multiplier's modulus 1e-3 (relative above 1), the same verdict
/// farther than 0.02 from the unit circle.
fn balance_against_shooting(stride: usize, samples: usize, with_hill: bool) {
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
            // Near a fold two cycles share a speed, and shooting may close the other one (at 5
            // deg root angle it closes a 16.23-deg orbit for the 15.5-deg cycle, where the
            // balance finds 15.33 deg); the one-harmonic truncation is 0.06-0.16 deg, so an
            // orbit farther than 0.25 deg from its thesis cycle is another cycle's.
            let slid = (shot.orbit.amplitude_deg - p.point.amplitude_deg).abs() > 0.25;
            if !shot.is_of_the_balance_cycle() || shot.neutral() || slid {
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
            let mono =
                monodromy_stability(&equations, &cycle, p.point.amplitude_deg, &settings).unwrap();
            let methods: &[(&str, &CycleStability)] = if with_hill {
                &[("Hill", &hill), ("monodromy", &mono)]
            } else {
                &[("monodromy", &mono)]
            };
            for (method, s) in methods {
                let dm = (s.max_abs() - shot.max_abs()).abs();
                assert!(
                    dm <= 1e-3 * shot.max_abs().max(1.0),
                    "{at}: {method}'s largest multiplier {} against shooting's {}",
                    s.max_abs(),
                    shot.max_abs()
                );
                if (shot.max_abs() - 1.0).abs() > 0.02 {
                    assert_eq!(
                        s.stable(),
                        shot.stable(),
                        "{at}: {method}'s verdict differs"
                    );
                }
            }
            checked += 1;
        }
    }
    assert!(checked >= 60 / stride, "only {checked} cycles compared");
}

#[test]
fn the_balance_is_the_shooting_orbit_on_the_table5_branches() {
    balance_against_shooting(4, 0, true);
}

#[test]
fn the_balance_is_the_shooting_orbit_on_every_table5_cycle() {
    // Hill's matrix is left out: the 12.0-deg cycle at 1 deg root angle, whose largest angle
    // grazes a break of the static curve, has its largest multiplier 0.0072 below shooting's
    // on 128 samples, 0.0024 on the default 256, 0.0009 on 512.
    balance_against_shooting(1, 0, false);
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

/// The binary run with `args` (in the crate's folder): its stdout and stderr (it must
/// succeed).
fn stallfit(args: &[&str]) -> (String, String) {
    let out = common::stallfit(args, std::path::Path::new(env!("CARGO_MANIFEST_DIR")));
    assert!(out.status.success(), "{}", common::stderr(&out));
    (common::stdout(&out), common::stderr(&out))
}

/// The cells of the column `name` of a CSV text.
fn column(csv: &str, name: &str) -> Vec<String> {
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let at = header.iter().position(|c| *c == name).unwrap();
    csv.lines()
        .skip(1)
        .map(|l| l.split(',').nth(at).unwrap().to_string())
        .collect()
}

/// `stallfit flutter lco` at 1 deg root angle to 4 deg with `extra` arguments: its CSV and
/// stderr.
fn lco(extra: &[&str]) -> (String, String) {
    let mut args = vec![
        "flutter",
        "lco",
        "--root-angle-deg",
        "1",
        "--max-amplitude-deg",
        "4",
    ];
    args.extend(extra);
    stallfit(&args)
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
    assert!(err.contains("multipliers: Hill's matrix"), "{err}");
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 8);
    assert!(
        rows.iter()
            .all(|r| r.contains(",false,") && r.contains(",unstable,")),
        "{csv}"
    );
    let (shot, _) = lco(&[]);
    let mu = |csv: &str| -> Vec<f64> {
        column(csv, "floquet_max_abs")
            .iter()
            .map(|v| v.parse().unwrap())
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

/// The largest multiplier's modulus of the time domain's own monodromy matrix over one
/// period from `y0`: the flow and its variational equations `Φ' = J Φ` integrated together by
/// the classical Runge-Kutta method on fixed steps (independent of the balance's series and
/// of the crate's adaptive integrator), reduced to the Poincaré map.
fn flow_multiplier(model: &TimeDomainModel, y0: [f64; STATES], period: f64) -> f64 {
    type M = [[f64; STATES]; STATES];
    let steps = 20_000;
    let h = period / steps as f64;
    let f = |y: &[f64; STATES], phi: &M| -> ([f64; STATES], M) {
        let j = model.jacobian(y);
        let dphi = std::array::from_fn(|r| {
            std::array::from_fn(|c| (0..STATES).map(|k| j[r][k] * phi[k][c]).sum())
        });
        (model.derivatives(y), dphi)
    };
    let step = |y: &[f64; STATES], phi: &M, s: f64, dy: &[f64; STATES], dphi: &M| {
        let y2: [f64; STATES] = std::array::from_fn(|i| y[i] + s * dy[i]);
        let p2: M = std::array::from_fn(|r| std::array::from_fn(|c| phi[r][c] + s * dphi[r][c]));
        (y2, p2)
    };
    let mut y = y0;
    let mut phi: M = std::array::from_fn(|r| std::array::from_fn(|c| f64::from(u8::from(r == c))));
    for _ in 0..steps {
        let (k1, l1) = f(&y, &phi);
        let (y2, p2) = step(&y, &phi, 0.5 * h, &k1, &l1);
        let (k2, l2) = f(&y2, &p2);
        let (y3, p3) = step(&y, &phi, 0.5 * h, &k2, &l2);
        let (k3, l3) = f(&y3, &p3);
        let (y4, p4) = step(&y, &phi, h, &k3, &l3);
        let (k4, l4) = f(&y4, &p4);
        y = std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        phi = std::array::from_fn(|r| {
            std::array::from_fn(|c| {
                phi[r][c] + h / 6.0 * (l1[r][c] + 2.0 * l2[r][c] + 2.0 * l3[r][c] + l4[r][c])
            })
        });
    }
    let flow = model.derivatives(&y0);
    let (_, multipliers) = poincare_multipliers(&phi, &flow, STATES).unwrap();
    multipliers[0].norm()
}

#[test]
fn bending_cycles_get_verdicts_that_the_time_domain_confirms() {
    // The bending family at 1 deg root angle, whose orbits single shooting does not close
    // (their multipliers run from 1e2 to 1e5: one period amplifies the start's error past
    // the orbit's size). Every cycle up to 6.5 deg gets a verdict from the monodromy matrix
    // along its balance; Hill's matrix of the same balance (10 harmonics: the torsion mode
    // runs five times faster than these 3-Hz cycles) gives the same critical multiplier's
    // modulus within 10 %. On the three smallest (|μ| 80-1000) the time domain confirms it:
    // started from the balance's state (not the thesis's), the crate's shooting closes the
    // orbit, and that orbit's own monodromy matrix (the flow and its variational equations
    // by fixed-step Runge-Kutta, [`flow_multiplier`]) gives |μ| within 1 % (0.17 % at 0.5
    // deg, 84.03 against 83.89; at 4 harmonics the balance is 30 % off, 59.4, and shooting
    // from it diverges).
    let settings = BalanceSettings::with_harmonics(10);
    let (equations, points) = table5_branch(1.0, BranchFamily::Bending);
    let mut verdicts = 0;
    for p in points.iter().filter(|p| p.point.amplitude_deg <= 6.5) {
        let a = CycleConstraint::StallAmplitude(p.point.amplitude_deg.to_radians());
        let cycle = balance_cycle(&equations, &p.point, a, &settings).unwrap();
        let at = format!("{:.2}-deg bending cycle", cycle.amplitude_deg);
        let mono = monodromy_stability(&equations, &cycle, p.point.amplitude_deg, &settings)
            .unwrap_or_else(|e| panic!("{at}: {e}"));
        let hill = hill_stability(&equations, &cycle, p.point.amplitude_deg, &settings)
            .unwrap_or_else(|e| panic!("{at}: {e}"));
        assert!(mono.unstable() && hill.unstable(), "{at}: not unstable");
        let ratio = hill.max_abs() / mono.max_abs();
        assert!(
            (ratio - 1.0).abs() < 0.1,
            "{at}: Hill {} against monodromy {}",
            hill.max_abs(),
            mono.max_abs()
        );
        verdicts += 1;
        if verdicts <= 3 {
            let model =
                TimeDomainModel::new(equations.clone(), cycle.speed_mps, RMode::Frozen, 2.0)
                    .unwrap();
            let (orbit, _) = periodic_orbit_from(
                &model,
                cycle.state_at(0.0),
                cycle.period_tau(),
                None,
                &FloquetSettings::default(),
            )
            .unwrap_or_else(|e| panic!("{at}: {e}"));
            let flow = flow_multiplier(&model, orbit.initial_state, orbit.period_tau);
            assert!(
                (flow / mono.max_abs() - 1.0).abs() < 0.01,
                "{at}: the flow's |μ| {flow} against the balance's {}",
                mono.max_abs()
            );
        }
    }
    // 0.5 to 6.5 deg by 0.5: the branch's 13 cycles in that range, every one with a verdict.
    assert_eq!(verdicts, 13);
}

#[test]
fn the_boundary_s_bending_cycles_get_verdicts_from_the_balance() {
    // Shooting leaves the bending family's boundary cycles at 1-2 deg without a verdict
    // (their multipliers are in the tens); the balance gives each one, unstable, as the
    // branch test above confirms on the 1-deg branch's smallest cycles.
    let run = |method: &str| {
        let args = [
            "flutter",
            "boundary",
            "--family",
            "bending",
            "--root-angles-deg",
            "1:2:0.5",
        ];
        stallfit(&[&args[..], &["--stability", method]].concat()).0
    };
    let shot = run("shooting");
    let balanced = run("monodromy");
    assert_eq!(column(&shot, "speed_mps"), column(&balanced, "speed_mps"));
    let verdicts = column(&balanced, "stability");
    assert_eq!(verdicts.len(), 3);
    assert!(verdicts.iter().all(|v| v == "unstable"), "{verdicts:?}");
    assert!(
        column(&shot, "stability").iter().any(|v| v.is_empty()),
        "{shot}"
    );
}

#[test]
fn the_pipeline_takes_the_balance_for_its_stability() {
    // The report's boundary.csv: by shooting, some bending rows have no verdict ("other
    // orbit" or empty); from the balance, every bending row has one, and where shooting
    // gave one the two agree (neutral, stable or unstable).
    let dir = std::env::temp_dir().join(format!("stallfit-mh-pipeline-{}", std::process::id()));
    let run = |method: &str| {
        let out_dir = dir.join(method);
        let path = out_dir.to_str().unwrap();
        stallfit(&[
            "pipeline",
            "--force",
            "--stability",
            method,
            "--out-dir",
            path,
        ]);
        let csv = std::fs::read_to_string(out_dir.join("boundary.csv")).unwrap();
        let (families, verdicts) = (column(&csv, "branch"), column(&csv, "stability"));
        families.into_iter().zip(verdicts).collect::<Vec<_>>()
    };
    let (shot, balanced) = (run("shooting"), run("monodromy"));
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(shot.len(), balanced.len());
    let verdict = |v: &str| matches!(v, "stable" | "unstable" | "neutral");
    let mut bending = 0;
    for ((family, s), (_, b)) in shot.iter().zip(&balanced) {
        if family == "bending" {
            bending += 1;
            assert!(verdict(b), "a bending row without a verdict: {b:?}");
        }
        if verdict(s) {
            assert_eq!(s, b, "{family}: shooting {s}, balance {b}");
        }
    }
    assert!(bending >= 10);
    assert!(shot.iter().any(|(f, s)| f == "bending" && !verdict(s)));
}

#[test]
fn the_boundary_at_h_harmonics_is_the_branch_s_one_degree_cycle() {
    // Two paths to the same cycle of the whole system: the boundary searched at 1 deg
    // amplitude and taken to 4 harmonics, and the branch continued in amplitude and taken to
    // 4 harmonics, at its 1-deg row. Both solve the balance at 1 deg amplitude from different
    // thesis starts; the same cycle is the same speed and frequency to the Newton tolerance.
    // At one harmonic the boundary is the thesis's, byte for byte.
    let boundary = |extra: &[&str]| {
        let args = ["flutter", "boundary", "--root-angles-deg", "5:5:1"];
        stallfit(&[&args[..], extra].concat()).0
    };
    assert_eq!(boundary(&[]), boundary(&["--harmonics", "1"]));
    let b = boundary(&["--harmonics", "4"]);
    let l = stallfit(&[
        "flutter",
        "lco",
        "--root-angle-deg",
        "5",
        "--max-amplitude-deg",
        "1",
        "--harmonics",
        "4",
    ])
    .0;
    let value =
        |csv: &str, name: &str, row: usize| -> f64 { column(csv, name)[row].parse().unwrap() };
    assert!((value(&l, "amplitude_deg", 1) - 1.0).abs() < 1e-9);
    for name in ["speed_mps", "frequency_hz", "mean_angle_deg"] {
        let (x, y) = (value(&b, name, 0), value(&l, name, 1));
        assert!(
            (x - y).abs() <= 1e-6 * y.abs().max(1.0),
            "{name}: boundary {x}, branch {y}"
        );
    }
}
