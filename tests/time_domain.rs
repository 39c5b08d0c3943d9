//! Time integration of the ONERA-structure system against the two analyses it must agree
//! with: the eigenvalues of the Padé state space (no stall) and the harmonic-balance limit
//! cycles (Table 5 set, frozen r), as issue 6 asks.

use stallfit::aero::{AirfoilModel, FitTable, MomentR};
use stallfit::flutter::branches::{limit_cycle_branch, BranchSettings, LimitCyclePoint};
use stallfit::flutter::harmonic_balance::FlutterModel;
use stallfit::flutter::simulate::{
    simulate, simulate_wing, Settlement, SimulationResult, SimulationSettings, Start, StartedFrom,
};
use stallfit::flutter::time_domain::{RMode, TimeDomainModel};
use stallfit::flutter::{pade_eigenvalues, AeroelasticSection, SectionModel};
use stallfit::structure::Wing;
use std::f64::consts::PI;

/// The Table 5 set with the linear coefficients of thin-airfoil theory written exactly
/// (Table 2 prints them to three decimals: 3.142, 1.571, -0.786, -0.589), so that the ONERA
/// linear part is the single-lag Padé model of section 2 with no rounding between them.
fn exact_linear_airfoil() -> AirfoilModel {
    let mut a = FitTable::chen1993_table5().model();
    a.lift.linear.s1 = PI;
    a.lift.linear.s2 = PI / 2.0;
    a.lift.linear.s3 = 0.0;
    a.lift.static_curve.slope_per_rad = 2.0 * PI;
    a.moment.linear.s1 = -PI / 4.0;
    a.moment.linear.s2 = -3.0 * PI / 16.0;
    a.moment.linear.s3 = -PI / 4.0;
    a
}

#[test]
fn linear_decay_and_growth_match_the_pade_eigenvalues() {
    // Typical section (all modal integrals and stall-station mode values 1), no stall: the
    // time-domain system is then the Padé state space of eqs 2.17-2.43, whose least-damped
    // oscillatory eigenvalue must set the decay (12, 15 m/s) or growth (23 m/s, above the
    // 21.44 m/s flutter speed of Table 1) rate and the frequency of the simulated motion.
    // Tolerance: rate within 2 %, frequency within 0.5 % (issue 6). 23 m/s is also above
    // divergence (20.82 m/s), whose slower real root (3.2 1/s) moves the mean; the frequency
    // is taken from the last cycle, where the flutter mode dominates most.
    let wing = Wing::chen1993();
    let section = AeroelasticSection::of_wing(&wing, SectionModel::Typical);
    for speed in [12.0, 15.0, 23.0] {
        let mut eq = FlutterModel::new(&wing, exact_linear_airfoil(), 0.0).unwrap();
        eq.stall = false;
        eq.integrals = [1.0; 5];
        eq.modes_at_stall = (1.0, 1.0);
        let model = TimeDomainModel::new(eq, speed, RMode::Frozen, 2.0).unwrap();
        let settings = SimulationSettings {
            max_cycles: 30.0,
            stop_when_settled: false,
            ..SimulationSettings::default()
        };
        // Linear: the size of the disturbance does not matter; 1e-3 rad keeps 30 periods of
        // growth below the amplitude limit.
        let y0 = model.rest_state(0.0, 0.0, 1e-3);
        let r = simulate(&model, y0, StartedFrom::GivenState, &settings, None).unwrap();
        let ev = pade_eigenvalues(&section, speed, 0.15, 0.55).unwrap();
        let mode = ev
            .iter()
            .filter(|z| z.im > 1.0)
            .max_by(|a, b| a.re.total_cmp(&b.re))
            .unwrap();
        let last = r.last_cycles.last().unwrap();
        let f_last = 1.0 / (last.period_tau * model.seconds_per_tau());
        let f_pade = mode.im / (2.0 * PI);
        assert!(
            (r.growth_rate_per_s - mode.re).abs() < 0.02 * mode.re.abs(),
            "{speed} m/s: rate {} vs Padé {}",
            r.growth_rate_per_s,
            mode.re
        );
        assert!(
            (f_last - f_pade).abs() < 0.005 * f_pade,
            "{speed} m/s: {f_last} Hz vs Padé {f_pade} Hz"
        );
        let expected = if mode.re > 0.0 {
            Settlement::Growing
        } else {
            Settlement::Decaying
        };
        assert_eq!(r.settlement, expected, "{speed} m/s: {r:?}");
    }
}

fn branch_point_near(root_deg: f64, amplitude_deg: f64) -> LimitCyclePoint {
    let wing = Wing::chen1993();
    let aero = FitTable::chen1993_table5().model();
    let branch = limit_cycle_branch(
        &wing,
        aero,
        root_deg.to_radians(),
        (amplitude_deg + 1.0).to_radians(),
        0.5f64.to_radians(),
        &BranchSettings::default(),
    )
    .unwrap();
    *branch
        .iter()
        .min_by(|a, b| {
            (a.point.amplitude_deg - amplitude_deg)
                .abs()
                .total_cmp(&(b.point.amplitude_deg - amplitude_deg).abs())
        })
        .unwrap()
}

fn agree(r: &SimulationResult, p: &LimitCyclePoint, what: &str) {
    let hb = &p.point;
    assert_eq!(r.settlement, Settlement::Settled, "{what}: {r:?}");
    assert!(
        (r.amplitude_deg - hb.amplitude_deg).abs() < 0.02 * hb.amplitude_deg,
        "{what}: amplitude {} vs harmonic balance {}",
        r.amplitude_deg,
        hb.amplitude_deg
    );
    assert!(
        (r.frequency_hz - hb.frequency_hz).abs() < 0.005 * hb.frequency_hz,
        "{what}: frequency {} vs harmonic balance {}",
        r.frequency_hz,
        hb.frequency_hz
    );
}

#[test]
fn settled_cycles_agree_with_the_harmonic_balance_on_stable_torsion_branches() {
    // Issue 6: at θR = 5, 10, 15 deg on the torsion branches near 9 deg amplitude, the
    // frozen-r simulation must settle within 2 % in first-harmonic amplitude and 0.5 % in
    // frequency of the harmonic-balance cycle, started on that cycle and from a 1 deg
    // disturbance of the static equilibrium at the same speed. (The harmonic balance keeps
    // one harmonic; the simulation keeps all of them: the two are different models, and
    // this is how far apart they are allowed to be.)
    let wing = Wing::chen1993();
    let aero = FitTable::chen1993_table5().model();
    for root_deg in [5.0, 10.0, 15.0] {
        let p = branch_point_near(root_deg, 9.0);
        let hb = p.point;
        assert!(hb.residual < 1e-9);
        let settings = SimulationSettings {
            max_cycles: 1500.0,
            ..SimulationSettings::default()
        };
        for start in [
            Start::Balance(hb),
            Start::Rest {
                disturbance_rad: 1.0f64.to_radians(),
            },
        ] {
            let r = simulate_wing(
                &wing,
                aero,
                root_deg.to_radians(),
                hb.speed_mps,
                start,
                &settings,
                None,
            )
            .unwrap();
            agree(&r, &p, &format!("θR = {root_deg} deg from {}", r.start));
            assert_eq!(r.r_mode.name(), "frozen");
        }
    }
}

#[test]
fn instantaneous_and_frozen_r_agree_when_the_parabolas_are_flat() {
    // With r12 = r22 = r32 = 0 the r values do not depend on the deviation, so the two r
    // modes are the same equations: their settled cycles must agree to integration accuracy.
    let wing = Wing::chen1993();
    let mut aero = FitTable::chen1993_table5().model();
    aero.lift_r.r12 = 0.0;
    aero.lift_r.r22 = 0.0;
    aero.lift_r.r32 = 0.0;
    assert!(matches!(aero.moment_r, MomentR::SameAsLift));
    let root = 10f64.to_radians();
    let run = |r_mode| {
        let settings = SimulationSettings {
            r_mode,
            max_cycles: 600.0,
            ..SimulationSettings::default()
        };
        simulate_wing(
            &wing,
            aero,
            root,
            16.0,
            Start::Rest {
                disturbance_rad: 2.0f64.to_radians(),
            },
            &settings,
            None,
        )
        .unwrap()
    };
    let (f, i) = (run(RMode::Frozen), run(RMode::Instantaneous));
    assert_eq!(
        (f.r_mode.name(), i.r_mode.name()),
        ("frozen", "instantaneous")
    );
    assert_eq!(f.settlement, Settlement::Settled, "{f:?}");
    assert!((f.amplitude_deg - i.amplitude_deg).abs() < 1e-4 * f.amplitude_deg);
    assert!((f.frequency_hz - i.frequency_hz).abs() < 1e-5 * f.frequency_hz);
}

#[test]
fn cubic_torsion_stiffness_enters_both_analyses_alike() {
    // Appendix F: with C_N = 5 at θR = 0 (below stall up to 10 deg, so the cubic stiffness
    // alone limits the cycle above the 21.7 m/s flutter speed) the harmonic balance
    // (eqs F.7-F.9) and the simulation (the cubic restoring moment in time) must agree within
    // 2 % / 0.5 % at 3 and 8 deg. (With C_N = 20 the one-harmonic balance is 3 % off at
    // 8 deg, and more at θR = 10 deg, where the mean twist makes the cubic term feed a second
    // harmonic: the truncation, not the stiffness, is then what differs.)
    let mut wing = Wing::chen1993();
    wing.cubic_torsion_stiffness = 5.0;
    let aero = FitTable::chen1993_table5().model();
    let branch = limit_cycle_branch(
        &wing,
        aero,
        0.0,
        8.5f64.to_radians(),
        0.5f64.to_radians(),
        &BranchSettings::default(),
    )
    .unwrap();
    for amplitude in [3.0, 8.0] {
        let p = *branch
            .iter()
            .min_by(|a, b| {
                (a.point.amplitude_deg - amplitude)
                    .abs()
                    .total_cmp(&(b.point.amplitude_deg - amplitude).abs())
            })
            .unwrap();
        // The cubic stiffness raises the speed of the cycle above the linear flutter speed.
        assert!(p.point.speed_mps > 21.75, "{p:?}");
        let r = simulate_wing(
            &wing,
            aero,
            0.0,
            p.point.speed_mps,
            Start::Balance(p.point),
            &SimulationSettings::default(),
            None,
        )
        .unwrap();
        agree(&r, &p, &format!("C_N = 5 at {amplitude} deg"));
    }
}

#[test]
fn below_the_onset_a_disturbance_decays_and_the_history_is_streamed() {
    // At θR = 10 deg the 1-deg onset is near 14.6 m/s (Figure 12); at 12 m/s the static
    // equilibrium is stable, so a 2 deg disturbance must die out, and every sample of the
    // run reaches the history sink in time order.
    let wing = Wing::chen1993();
    let aero = FitTable::chen1993_table5().model();
    let mut samples = 0usize;
    let mut last_tau = -1.0;
    let mut ordered = true;
    let mut sink = |h: &stallfit::flutter::simulate::HistorySample| {
        samples += 1;
        ordered &= h.tau > last_tau;
        last_tau = h.tau;
    };
    let settings = SimulationSettings {
        max_cycles: 60.0,
        ..SimulationSettings::default()
    };
    let r = simulate_wing(
        &wing,
        aero,
        10f64.to_radians(),
        12.0,
        Start::Rest {
            disturbance_rad: 2.0f64.to_radians(),
        },
        &settings,
        Some(&mut sink),
    )
    .unwrap();
    assert_eq!(r.settlement, Settlement::Decaying, "{r:?}");
    assert!(r.growth_rate_per_s < 0.0);
    assert!(ordered && samples > 1000);
}

#[test]
fn a_balance_point_at_another_speed_is_refused() {
    let wing = Wing::chen1993();
    let aero = FitTable::chen1993_table5().model();
    let p = branch_point_near(10.0, 3.0);
    let e = simulate_wing(
        &wing,
        aero,
        10f64.to_radians(),
        p.point.speed_mps + 1.0,
        Start::Balance(p.point),
        &SimulationSettings::default(),
        None,
    )
    .unwrap_err();
    assert!(e.to_string().contains("speed_mps"), "{e}");
}

#[test]
fn an_irregular_motion_is_reported_as_not_periodic() {
    // With the author's HARM7d1 constants and wing at θR = 5 deg the harmonic balance finds
    // no torsion cycle on the static path (tests/limit_cycles.rs); in time, a 1 deg
    // disturbance at 20 m/s leads to an irregular motion between about 1 and 27 deg whose
    // periods scatter by more than a factor of two. It must not be called settled,
    // growing or decaying.
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let wing = Wing::from_path(&root.join("data/wings/chen1993-harm7d1.toml")).unwrap();
    let aero = FitTable::from_path(&root.join("fits/chen1993-harm7d1.toml"))
        .unwrap()
        .model();
    let settings = SimulationSettings {
        max_cycles: 300.0,
        ..SimulationSettings::default()
    };
    let r = simulate_wing(
        &wing,
        aero,
        5f64.to_radians(),
        20.0,
        Start::Rest {
            disturbance_rad: 1.0f64.to_radians(),
        },
        &settings,
        None,
    )
    .unwrap();
    assert_eq!(r.settlement, Settlement::NotPeriodic, "{r:?}");
    assert!(r.period_spread > 0.5, "{r:?}");
}

#[test]
fn a_low_speed_torsion_onset_of_the_harm7d1_set_is_confirmed_in_time() {
    // With the HARM7d1 constants at θR = 15 deg the stall feeds the torsion mode already at
    // walking speed: the harmonic balance's first sign change of the required damping along
    // the static path puts the 1-deg onset near 1.9 m/s, near the 24.6 Hz torsion frequency.
    // The time domain, an independent solution of the same model, must agree: a 0.3 deg
    // disturbance decays at 1.5 m/s and grows at 2.5 m/s, at a frequency within 5 % of the
    // harmonic balance's.
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let aero = FitTable::from_path(&root.join("fits/chen1993-harm7d1.toml"))
        .unwrap()
        .model();
    let wing = Wing::chen1993();
    let tr = 15f64.to_radians();
    let onset = stallfit::flutter::branches::flutter_onset(
        &wing,
        aero,
        tr,
        1f64.to_radians(),
        &BranchSettings::default(),
    )
    .unwrap();
    assert!(
        onset.point.speed_mps > 1.5 && onset.point.speed_mps < 2.5,
        "{onset:?}"
    );
    let settings = SimulationSettings {
        max_cycles: 300.0,
        ..SimulationSettings::default()
    };
    let run = |speed: f64| {
        simulate_wing(
            &wing,
            aero,
            tr,
            speed,
            Start::Rest {
                disturbance_rad: 0.3f64.to_radians(),
            },
            &settings,
            None,
        )
        .unwrap()
    };
    let below = run(1.5);
    assert_eq!(below.settlement, Settlement::Decaying, "{below:?}");
    let above = run(2.5);
    assert_eq!(above.settlement, Settlement::Growing, "{above:?}");
    let df = (above.frequency_hz - onset.point.frequency_hz).abs() / onset.point.frequency_hz;
    assert!(df < 0.05, "{above:?} vs {onset:?}");
}
