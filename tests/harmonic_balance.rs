//! The harmonic-balance flutter equations (eqs 3.144-3.149): the HBM row of Table 1, the
//! exact Jacobian (at chosen points and as a property over the branches' region), and the
//! static equilibria.

use stallfit::aero::FitTable;
use stallfit::flutter::branches::statics;
use stallfit::flutter::harmonic_balance::{hbm_divergence_speed, hbm_table1_row, FlutterModel};
use stallfit::structure::Wing;

#[test]
fn theta_r_zero_reproduces_the_hbm_row_of_table1() {
    // Table 1 HBM: 21.70 m/s, 12.95 Hz, k 0.263 (docs/ERRATA.md: 0.262 with ω_α = 154.6 rad/s;
    // ω_α is derived from Table 4 here, 154.7 rad/s). Divergence printed 20.86; careful
    // implementations give 20.81 (docs/ERRATA.md). Tolerances 0.05 m/s and 0.05 Hz.
    let printed = stallfit::reference::table1()
        .into_iter()
        .find(|p| p.method == stallfit::flutter::LinearMethod::Hbm)
        .unwrap();
    let r = hbm_table1_row(&Wing::chen1993(), FitTable::chen1993_table5().model()).unwrap();
    assert!(
        (r.flutter.speed_mps - printed.flutter_speed_mps).abs() < 0.05,
        "{r:?}"
    );
    assert!(
        (r.flutter.frequency_hz - printed.flutter_frequency_hz).abs() < 0.05,
        "{r:?}"
    );
    assert!(
        (r.flutter.reduced_frequency - 0.2625).abs() < 0.0015,
        "{r:?}"
    );
    assert!((r.divergence_speed_mps - 20.81).abs() < 0.05, "{r:?}");
}

#[test]
fn the_exact_jacobian_matches_central_differences() {
    // At stalled points (root angles 5-15 deg, amplitudes up to several degrees) the
    // dual-number Jacobian, and its root-angle column, equal central differences (h = 1e-7)
    // to 1e-6 relative.
    let wing = Wing::chen1993();
    for (tr, x, q2s) in [
        (5.0, [0.3, 0.2, -0.01, 0.004, 0.5, 0.3], 0.05),
        (10.0, [0.8, 0.35, 0.02, -0.01, 0.55, 0.35], 0.2),
        (15.0, [1.2, 0.3, -0.03, 0.02, 0.45, 0.4], 0.4),
    ] {
        let m = FlutterModel::new(
            &wing,
            FitTable::chen1993_table5().model(),
            f64::to_radians(tr),
        )
        .unwrap();
        let j = m.jacobian(&x, q2s);
        for col in 0..6 {
            let h = 1e-7 * (1.0 + x[col].abs());
            let (mut up, mut dn) = (x, x);
            up[col] += h;
            dn[col] -= h;
            let (fu, fd) = (m.residual(&up, q2s), m.residual(&dn, q2s));
            for row in 0..6 {
                let fdiff = (fu[row] - fd[row]) / (2.0 * h);
                assert!(
                    (j[row][col] - fdiff).abs() < 1e-6 * (1.0 + fdiff.abs()),
                    "θR {tr}: d F{row} / d x{col}: {} vs {fdiff}",
                    j[row][col]
                );
            }
        }
        // The root-angle column that continuation in θR uses.
        let jt = m.root_angle_derivative(&x, q2s);
        let h = 1e-7;
        let (mut up, mut dn) = (m.clone(), m.clone());
        up.root_angle_rad += h;
        dn.root_angle_rad -= h;
        let (fu, fd) = (up.residual(&x, q2s), dn.residual(&x, q2s));
        for row in 0..6 {
            let fdiff = (fu[row] - fd[row]) / (2.0 * h);
            assert!(
                (jt[row] - fdiff).abs() < 1e-6 * (1.0 + fdiff.abs()),
                "θR {tr}: d F{row} / d θR: {} vs {fdiff}",
                jt[row]
            );
        }
    }
}

#[test]
fn unstalled_statics_match_the_closed_form_and_stall_limits_divergence() {
    // Below stall eq 3.145 is linear: q2o = I5 a0T θR / (μ (π/4) rα² I3 kα² - I3 a0T / 2)
    // (the bending equation 3.144 does not feed back into it); checked at 8 m/s, θR = 1°.
    let wing = Wing::chen1993();
    let aero = FitTable::chen1993_table5().model();
    let m = FlutterModel::new(&wing, aero, 1f64.to_radians()).unwrap();
    let [_, _, i3, _, i5] = m.integrals;
    let a0t = 0.25 * 6.28;
    let u = 8.0;
    let ka = m.omega_alpha * m.semichord / u;
    let closed = i5 * a0t * 1f64.to_radians()
        / (m.mu * std::f64::consts::FRAC_PI_4 * m.r_alpha.powi(2) * i3 * ka * ka - 0.5 * i3 * a0t);
    let p = statics(&wing, aero, 1f64.to_radians(), &[2.0, 4.0, 6.0, u]).unwrap();
    assert!(
        (p[3].q2o - closed).abs() < 1e-10 * closed.abs(),
        "{} vs {closed}",
        p[3].q2o
    );
    // Followed from low speed past the linear divergence speed (20.8 m/s), the equilibrium
    // goes into stall and stays finite: stall limits static divergence (Figure 10, solid
    // lines), and the mean angle grows with speed.
    let ud = hbm_divergence_speed(&m).unwrap();
    let speeds: Vec<f64> = (1..=60).map(|i| 0.5 * i as f64).collect();
    let path = statics(&wing, aero, 1f64.to_radians(), &speeds).unwrap();
    assert!(speeds.last().unwrap() > &ud);
    for w in path.windows(2) {
        assert!(w[1].mean_angle_deg > w[0].mean_angle_deg);
    }
    let at_30 = path.last().unwrap().mean_angle_deg;
    assert!(at_30 > 10.0 && at_30 < 20.0, "{at_30}");
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 96, ..Default::default() })]

    /// Over the region the branches live in (root angles 0-15 deg, mean and oscillating
    /// deflections through and beyond stall, reduced frequencies 0.2-0.8), every column of
    /// the dual-number Jacobian, the q̃2s and the root-angle derivatives equal central
    /// differences (h = 1e-7 relative) to 1e-5 relative.
    #[test]
    fn the_exact_jacobian_matches_central_differences_everywhere(
        tr_deg in 0.0f64..15.0,
        q1o in -0.5f64..1.5,
        q2o in 0.0f64..0.5,
        q1s in -0.05f64..0.05,
        q1c in -0.05f64..0.05,
        ka in 0.3f64..0.8,
        k in 0.2f64..0.8,
        q2s in 0.01f64..0.4,
    ) {
        let m = FlutterModel::new(
            &Wing::chen1993(),
            FitTable::chen1993_table5().model(),
            tr_deg.to_radians(),
        )
        .unwrap();
        let x = [q1o, q2o, q1s, q1c, ka, k];
        let j = m.jacobian(&x, q2s);
        let jq = m.q2s_derivative(&x, q2s);
        let jt = m.root_angle_derivative(&x, q2s);
        let close = |a: f64, b: f64| (a - b).abs() < 1e-5 * (1.0 + b.abs());
        for col in 0..8 {
            let h = 1e-7 * (1.0 + if col < 6 { x[col].abs() } else if col == 6 { q2s } else { 0.0 });
            let at = |s: f64| {
                let mut xs = x;
                let mut mq = q2s;
                let mut ms = m.clone();
                match col {
                    0..=5 => xs[col] += s,
                    6 => mq += s,
                    _ => ms.root_angle_rad += s,
                }
                ms.residual(&xs, mq)
            };
            let (fu, fd) = (at(h), at(-h));
            for row in 0..6 {
                let fdiff = (fu[row] - fd[row]) / (2.0 * h);
                let exact = match col {
                    0..=5 => j[row][col],
                    6 => jq[row],
                    _ => jt[row],
                };
                proptest::prop_assert!(
                    close(exact, fdiff),
                    "θR {tr_deg}: d F{row} / d column {col}: {exact} vs {fdiff}"
                );
            }
        }
    }
}

/// Camber: below stall the static curve's value at zero angle `C_L0` loads the wing exactly as
/// a root angle `C_L0 / a0L` does (`C_L = C_L0 + a0L θ = a0L (θ + C_L0/a0L)`; the transferred
/// moment gains `C_L0/4`, as the root angle's `a0L θ/4`). With the stall terms off, the
/// harmonic-balance residual and the time-domain right-hand side of the cambered wing at
/// `θR = 0` equal those of the symmetric wing at `θR = C_L0/a0L`, to rounding (1e-12).
#[test]
fn camber_below_stall_is_a_root_angle_shift() {
    use stallfit::flutter::time_domain::STATES;
    use stallfit::flutter::time_domain::{RMode, TimeDomainModel};
    use stallfit::numeric::dopri::OdeSystem;
    let wing = Wing::chen1993();
    let symmetric = FitTable::chen1993_table5().model();
    let mut cambered = symmetric;
    cambered.lift.static_curve.zero_angle_coefficient = 0.25;
    let shift = 0.25 / symmetric.lift.static_curve.slope_per_rad;
    let mut a = FlutterModel::new(&wing, cambered, 0.0).unwrap();
    let mut b = FlutterModel::new(&wing, symmetric, shift).unwrap();
    a.stall = false;
    b.stall = false;
    let x: [f64; 6] = [0.01, -0.02, 0.003, -0.004, 0.9, 0.3];
    let (ra, rb) = (a.residual(&x, 0.02f64), b.residual(&x, 0.02f64));
    for (p, q) in ra.iter().zip(&rb) {
        assert!(
            (p - q).abs() <= 1e-12 * (1.0 + q.abs()),
            "{ra:?} against {rb:?}"
        );
    }
    let ta = TimeDomainModel::new(a, 18.0, RMode::Frozen, 4.0).unwrap();
    let tb = TimeDomainModel::new(b, 18.0, RMode::Frozen, 4.0).unwrap();
    let y = ta.rest_state(0.01, 0.02, 0.001);
    let (mut da, mut db) = ([0.0; STATES], [0.0; STATES]);
    ta.rhs(0.0, &y, &mut da);
    tb.rhs(0.0, &y, &mut db);
    for (p, q) in da.iter().zip(&db) {
        assert!(
            (p - q).abs() <= 1e-12 * (1.0 + q.abs()),
            "{da:?} against {db:?}"
        );
    }
    // And the camber is not ignored: the cambered wing's residual differs from the
    // symmetric wing's at the same root angle.
    let mut c = FlutterModel::new(&wing, symmetric, 0.0).unwrap();
    c.stall = false;
    assert!((c.residual(&x, 0.02f64)[0] - ra[0]).abs() > 1e-3);
}
