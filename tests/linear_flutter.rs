//! Linear flutter and divergence of the thesis wing against Table 1 and closed forms.

use stallfit::aero::theodorsen::TheodorsenModel;
use stallfit::flutter::{
    divergence_speed, linear_flutter_table, pade_eigenvalues, pade_flutter, ug_flutter, ug_sweep,
    AeroelasticSection, LinearSettings, SectionModel,
};
use stallfit::structure::Wing;

fn row(method: &str, theodorsen: TheodorsenModel) -> stallfit::flutter::LinearFlutterResult {
    let aero = stallfit::aero::FitTable::chen1993_table5().model();
    linear_flutter_table(
        &Wing::chen1993(),
        &aero,
        theodorsen,
        &LinearSettings::default(),
    )
    .unwrap()
    .into_iter()
    .find(|r| r.method == method)
    .unwrap()
}

/// Table 1 (thesis Chapter 4) as printed in data/chen1993/table1.csv: Padé, U-g typical and
/// U-g spanwise rows. With the docs/ERRATA.md readings careful implementations give Padé 13.545 Hz
/// (printed 13.56) and V_D 20.82 (printed 20.83 on the Padé row), U-g spanwise 21.69-21.71 m/s
/// and 12.96-12.98 Hz: within the tolerance of 0.05 m/s and 0.05 Hz (issue 4), k within 0.001.
#[test]
fn table1_single_lag_rows() {
    let single = TheodorsenModel::THESIS_SINGLE_LAG;
    let printed = stallfit::reference::table1();
    let linear_rows = printed
        .iter()
        .filter(|p| p.method != stallfit::flutter::LinearMethod::Hbm);
    assert_eq!(linear_rows.clone().count(), 3);
    for p in linear_rows {
        let method = p.method.name();
        let (speed, freq, k) = (p.flutter_speed_mps, p.flutter_frequency_hz, p.k);
        let r = row(method, single);
        assert!(
            (r.flutter.speed_mps - speed).abs() < 0.05,
            "{method}: {:?}",
            r.flutter
        );
        assert!(
            (r.flutter.frequency_hz - freq).abs() < 0.05,
            "{method}: {:?}",
            r.flutter
        );
        assert!(
            (r.flutter.reduced_frequency - k).abs() < 0.001,
            "{method}: {:?}",
            r.flutter
        );
        assert!(
            (r.divergence_speed_mps - p.divergence_speed_mps).abs() < 0.05,
            "{method}: {}",
            r.divergence_speed_mps
        );
    }
}

#[test]
fn pade_and_ug_agree_on_the_typical_section() {
    // At p = ik the single-lag state space and the single-lag U-g method are the same problem
    // (docs/ERRATA.md): their flutter points coincide to solver precision.
    let wing = Wing::chen1993();
    let s = AeroelasticSection::of_wing(&wing, SectionModel::Typical);
    let set = LinearSettings::default();
    let p = pade_flutter(&s, 0.15, 0.55, &set).unwrap();
    let u = ug_flutter(&s, TheodorsenModel::THESIS_SINGLE_LAG, &set).unwrap();
    assert!((p.speed_mps - u.speed_mps).abs() < 1e-6, "{p:?} vs {u:?}");
    assert!((p.frequency_hz - u.frequency_hz).abs() < 1e-6);
}

#[test]
fn exact_theodorsen_gives_a_different_flutter_point() {
    // The exact function has more phase lag than the single-lag fit near k = 0.28
    // (G(0.3) = -0.179 exact against -0.106 single-lag): flutter comes earlier.
    let single = row("ug-typical", TheodorsenModel::THESIS_SINGLE_LAG);
    let exact = row("ug-typical", TheodorsenModel::Exact);
    assert!(
        exact.flutter.speed_mps < single.flutter.speed_mps - 0.2,
        "{exact:?}"
    );
    assert!((exact.divergence_speed_mps - single.divergence_speed_mps).abs() < 1e-12);
}

#[test]
fn divergence_is_the_quasi_steady_closed_form() {
    // Section 2.2 (eqs 2.10-2.16) with the centre of gravity at mid-chord: the pitch
    // stiffness vanishes when K_α = π ρ b² U² (lift 2π ρ U² b θ at the quarter chord, b/2
    // ahead of the axis), so U_D = sqrt(K_α / (π ρ b²)).
    let wing = Wing::chen1993();
    let b = wing.semichord_m();
    let closed = (wing.torsional_stiffness_n_rad
        / (std::f64::consts::PI * wing.air_density_kg_m3 * b * b))
        .sqrt();
    for model in [SectionModel::Typical, SectionModel::Spanwise] {
        let s = AeroelasticSection::of_wing(&wing, model);
        assert!((divergence_speed(&s, 60.0).unwrap() - closed).abs() < 1e-9);
    }
    // The Padé state matrix becomes singular there: a real eigenvalue crosses zero.
    let s = AeroelasticSection::of_wing(&wing, SectionModel::Typical);
    let real_max = |u: f64| {
        pade_eigenvalues(&s, u, 0.15, 0.55)
            .unwrap()
            .iter()
            .filter(|z| z.im.abs() < 1e-9)
            .map(|z| z.re)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    assert!(real_max(closed - 0.01) < 0.0 && real_max(closed + 0.01) > 0.0);
}

#[test]
fn ug_branches_are_continuous_and_start_at_the_uncoupled_modes() {
    let wing = Wing::chen1993();
    let s = AeroelasticSection::of_wing(&wing, SectionModel::Typical);
    let branches = ug_sweep(
        &s,
        TheodorsenModel::THESIS_SINGLE_LAG,
        &LinearSettings::default(),
    )
    .unwrap();
    // At the lowest speed the branches sit near ω_h = 27.0 rad/s (4.30 Hz) and
    // ω_α = 154.7 rad/s (24.6 Hz) (Table 4); the air mass lowers them a little.
    let f0: Vec<f64> = branches.iter().map(|b| b.points[0].frequency_hz).collect();
    assert!(
        (f0[0] - 4.30).abs() < 0.4 && (f0[1] - 24.6).abs() < 1.5,
        "{f0:?}"
    );
    for b in &branches {
        for w in b.points.windows(2) {
            let jump = (w[1].frequency_hz - w[0].frequency_hz).abs() / w[0].frequency_hz;
            assert!(
                jump < 0.05,
                "{} branch jumps at k = {}",
                b.mode,
                w[1].reduced_frequency
            );
        }
    }
}

#[test]
fn no_flutter_in_range_is_said_plainly() {
    let wing = Wing::chen1993();
    let s = AeroelasticSection::of_wing(&wing, SectionModel::Typical);
    let settings = LinearSettings {
        max_speed_mps: 15.0,
        ..Default::default()
    };
    let e = pade_flutter(&s, 0.15, 0.55, &settings)
        .unwrap_err()
        .to_string();
    assert!(e.contains("below 15 m/s"), "{e}");
    let e = ug_flutter(&s, TheodorsenModel::THESIS_SINGLE_LAG, &settings)
        .unwrap_err()
        .to_string();
    assert!(e.contains("below 15 m/s"), "{e}");
}

/// The U-g spanwise row and the linear harmonic-balance row solve the same problem (one
/// bending and one torsion mode, single lag, no stall) from the same air loads by two
/// different methods: their flutter points agree to solver precision (1e-6 m/s, 1e-6 Hz),
/// for the published set and for a fitted lift slope.
#[test]
fn ug_spanwise_and_linear_hbm_agree_for_any_lift_slope() {
    let wing = Wing::chen1993();
    for slope in [6.28, 5.2] {
        let mut fit = stallfit::aero::FitTable::chen1993_table5();
        fit.lift.slope_per_rad = slope;
        let rows = stallfit::flutter::table1_rows(&wing, fit.model(), false).unwrap();
        let ug = rows.iter().find(|r| r.method == "ug-spanwise").unwrap();
        let hbm = rows.iter().find(|r| r.method == "hbm").unwrap();
        assert!(
            (ug.flutter.speed_mps - hbm.flutter.speed_mps).abs() < 1e-6
                && (ug.flutter.frequency_hz - hbm.flutter.frequency_hz).abs() < 1e-6,
            "a0 {slope}: {ug:?} against {hbm:?}"
        );
    }
}
