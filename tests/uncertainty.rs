//! The flutter boundary's uncertainty band from a fit's covariance (issue "Which limit cycles
//! are real": item 3).

use stallfit::aero::FitTable;
use stallfit::fit::dynamic::DynamicFitSettings;
use stallfit::fit::uncertainty::{draw_fit_tables, parameter_gaussians, with_parameter};
use stallfit::flutter::branches::{boundary_band, flutter_onset, BranchFamily, BranchSettings};
use stallfit::structure::Wing;

/// The refit of the six bundled synthetic loops (made from the published set with noise).
fn bundled_fit() -> FitTable {
    let manifest =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/synthetic/cases.csv");
    let cases = stallfit::pipeline::cases_from_file(&manifest).unwrap();
    stallfit::fit::refit::refit(
        &FitTable::chen1993_table5(),
        &cases,
        None,
        &DynamicFitSettings::default(),
    )
    .unwrap()
    .table
}

/// With small standard errors the band's width is the first-order (delta-method) spread:
/// `σ² = gᵀ Σ g` with `g` the onset speed's derivative with respect to each fitted parameter
/// (central differences of one tenth of its standard error) and `Σ` the fit's covariance.
/// The band's 5-95 % width over 400 draws, divided by 2 × 1.645, agrees within 20 % (the
/// sampling error of the percentiles is about 7 %), at root angle 5 deg.
#[test]
fn the_band_width_is_the_delta_method_spread() {
    let wing = Wing::chen1993();
    let fit = bundled_fit();
    let settings = BranchSettings::default();
    let theta = 5f64.to_radians();
    let speed = |t: &FitTable| {
        flutter_onset(&wing, t.model(), theta, 1f64.to_radians(), &settings)
            .unwrap()
            .point
            .speed_mps
    };
    let mut variance = 0.0;
    for g in parameter_gaussians(&fit).unwrap() {
        let k = g.names.len();
        let se: Vec<f64> = (0..k).map(|i| g.covariance[i * k + i].sqrt()).collect();
        let grad: Vec<f64> = (0..k)
            .map(|i| {
                let h = 0.1 * se[i];
                let up = with_parameter(&fit, g.section, &g.names[i], g.mean[i] + h);
                let dn = with_parameter(&fit, g.section, &g.names[i], g.mean[i] - h);
                (speed(&up) - speed(&dn)) / (2.0 * h)
            })
            .collect();
        for i in 0..k {
            for j in 0..k {
                variance += grad[i] * g.covariance[i * k + j] * grad[j];
            }
        }
    }
    let delta = variance.sqrt();
    assert!(delta > 0.0);
    let models: Vec<_> = draw_fit_tables(&fit, 400, 7)
        .unwrap()
        .iter()
        .map(|t| t.model())
        .collect();
    let band = boundary_band(
        &wing,
        &models,
        &[theta],
        1f64.to_radians(),
        BranchFamily::Torsion,
        &settings,
    );
    let [p05, _, p95] = band[0].speed_mps;
    let sigma = (p95 - p05) / (2.0 * 1.645);
    eprintln!("band sigma {sigma} m/s, delta method {delta} m/s");
    assert!(
        (sigma / delta - 1.0).abs() < 0.2,
        "band sigma {sigma} m/s against the delta method's {delta} m/s"
    );
    assert!(band[0].no_onset_share < 1e-12);
}

/// The published set records no covariance: asked for a band, the library says there is no
/// uncertainty to propagate instead of a zero-width band.
#[test]
fn a_published_set_has_no_band() {
    let e = draw_fit_tables(&FitTable::chen1993_table5(), 10, 1)
        .unwrap_err()
        .to_string();
    assert!(e.contains("no uncertainty to propagate"), "{e}");
}
