//! The general torsion nonlinearity F_N of Appendix F (eqs F.10-F.16) as a trait a user
//! implements: it must reproduce the closed-form cubic of eqs F.7-F.9, carry an exact
//! Jacobian, and enter the harmonic balance and the time integration alike.

use stallfit::aero::FitTable;
use stallfit::flutter::branches::{limit_cycle_branch, BranchSettings};
use stallfit::flutter::harmonic_balance::FlutterModel;
use stallfit::flutter::simulate::{simulate_wing, Settlement, SimulationSettings, Start};
use stallfit::structure::{CubicTorsion, NonlinearityHandle, TorsionNonlinearity, Wing};

/// A user's nonlinearity: saturating stiffening plus a rate-dependent (dry-friction-like,
/// smoothed) moment; nothing polynomial, so the Fourier quadrature is what is tested.
#[derive(Debug)]
struct Smooth;

impl TorsionNonlinearity for Smooth {
    fn value(&self, q2: f64, rate: f64) -> f64 {
        0.3 * (2.0 * q2).tanh() * q2 * q2 + 0.02 * (5.0 * rate).tanh()
    }
    fn gradient(&self, q2: f64, rate: f64) -> (f64, f64) {
        let t = (2.0 * q2).tanh();
        (
            0.3 * (2.0 * (1.0 - t * t) * q2 * q2 + 2.0 * t * q2),
            0.02 * 5.0 * (1.0 - (5.0 * rate).tanh().powi(2)),
        )
    }
}

const X: [f64; 6] = [0.05, 0.12, 0.01, -0.02, 0.9, 0.7];

#[test]
fn the_cubic_through_the_trait_is_the_closed_form_of_eqs_f7_to_f9() {
    let aero = FitTable::chen1993_table5().model();
    let mut closed = Wing::chen1993();
    closed.cubic_torsion_stiffness = 20.0;
    let mut general = Wing::chen1993();
    general.torsion_nonlinearity = NonlinearityHandle::new(CubicTorsion { c_n: 20.0 });
    let root = 5f64.to_radians();
    let (a, b) = (
        FlutterModel::new(&closed, aero, root).unwrap(),
        FlutterModel::new(&general, aero, root).unwrap(),
    );
    for q2s in [0.05, 0.2, 0.4] {
        let (ra, rb) = (a.residual(&X, q2s), b.residual(&X, q2s));
        for (u, v) in ra.iter().zip(rb) {
            // 64-point trapezoid integrates the cubic's harmonics exactly (to rounding).
            assert!((u - v).abs() < 1e-12 * (1.0 + u.abs()), "{ra:?} vs {rb:?}");
        }
        let (ja, jb) = (a.jacobian(&X, q2s), b.jacobian(&X, q2s));
        for (ra, rb) in ja.iter().zip(&jb) {
            for (u, v) in ra.iter().zip(rb) {
                assert!((u - v).abs() < 1e-11 * (1.0 + u.abs()));
            }
        }
    }
    // The same branch point from either form (θR = 10 deg, C_N = 20 raises the speed).
    let s = BranchSettings::default();
    let top = |w: &Wing| {
        let deg = f64::to_radians;
        let b = limit_cycle_branch(w, aero, deg(10.0), deg(4.0), deg(0.5), &s).unwrap();
        b.last().unwrap().point
    };
    let (ea, eb) = (top(&closed), top(&general));
    assert!((ea.speed_mps - eb.speed_mps).abs() < 1e-8, "{ea:?} {eb:?}");
}

#[test]
fn a_users_nonlinearity_has_an_exact_jacobian() {
    // Central differences (h = 1e-6) against the dual-number Jacobian, which for F_N goes
    // through the trait's gradient: agreement to 1e-6 relative.
    let mut wing = Wing::chen1993();
    wing.torsion_nonlinearity = NonlinearityHandle::new(Smooth);
    let model = FlutterModel::new(
        &wing,
        FitTable::chen1993_table5().model(),
        10f64.to_radians(),
    )
    .unwrap();
    let q2s = 0.3;
    let j = model.jacobian(&X, q2s);
    for col in 0..6 {
        let h = 1e-6;
        let (mut xp, mut xm) = (X, X);
        xp[col] += h;
        xm[col] -= h;
        let (fp, fm) = (model.residual(&xp, q2s), model.residual(&xm, q2s));
        for row in 0..6 {
            let fd = (fp[row] - fm[row]) / (2.0 * h);
            assert!(
                (fd - j[row][col]).abs() < 1e-6 * (1.0 + fd.abs()),
                "J[{row}][{col}] = {} vs central difference {fd}",
                j[row][col]
            );
        }
    }
}

#[test]
fn a_users_nonlinearity_limits_the_cycle_alike_in_both_analyses() {
    // θR = 0: below stall the user's stiffening alone limits the cycle above the 21.7 m/s
    // flutter speed; the frozen-r simulation started on the balance must settle within
    // 2 % / 0.5 % of it (the tolerance of issue 6).
    #[derive(Debug)]
    struct Quintic;
    impl TorsionNonlinearity for Quintic {
        fn value(&self, q2: f64, _: f64) -> f64 {
            8.0 * q2.powi(5)
        }
        fn gradient(&self, q2: f64, _: f64) -> (f64, f64) {
            (40.0 * q2.powi(4), 0.0)
        }
    }
    let mut wing = Wing::chen1993();
    wing.torsion_nonlinearity = NonlinearityHandle::new(Quintic);
    let aero = FitTable::chen1993_table5().model();
    let branch = limit_cycle_branch(
        &wing,
        aero,
        0.0,
        6f64.to_radians(),
        0.5f64.to_radians(),
        &BranchSettings::default(),
    )
    .unwrap();
    let p = branch.last().unwrap().point;
    assert!(
        p.speed_mps > 21.75,
        "the stiffening must raise the speed: {p:?}"
    );
    let r = simulate_wing(
        &wing,
        aero,
        0.0,
        p.speed_mps,
        Start::Balance(p),
        &SimulationSettings::default(),
        None,
    )
    .unwrap();
    assert_eq!(r.settlement, Settlement::Settled, "{r:?}");
    assert!(
        (r.amplitude_deg - p.amplitude_deg).abs() < 0.02 * p.amplitude_deg,
        "{r:?} {p:?}"
    );
    assert!((r.frequency_hz - p.frequency_hz).abs() < 0.005 * p.frequency_hz);
}

/// A cubic stiffness in the wing file and a torsion nonlinearity set in code would both be
/// added (the cubic counted twice when the nonlinearity is the same cubic): such a wing is
/// refused, naming the wing file's key.
#[test]
fn a_wing_with_both_a_cubic_stiffness_and_a_nonlinearity_is_refused() {
    let mut both = Wing::chen1993();
    both.cubic_torsion_stiffness = 20.0;
    both.torsion_nonlinearity = NonlinearityHandle::new(CubicTorsion { c_n: 20.0 });
    let e = FlutterModel::new(&both, FitTable::chen1993_table5().model(), 0.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("cubic_torsion_stiffness"), "{e}");
}
