//! The moment's own stall angle, kept by K-fold error (issue 40, item 2). The data are
//! noise-free harmonics of the published Table 5 set with its moment's break moved from the
//! lift's 10 deg to 14 deg (`stall_angle_deg` of the `[moment]` section): the moment's own
//! stall angle then predicts held-out cases better than the lift's, `fit --moment-stall auto`
//! must keep it and find the 14 deg it was made with. A copy with noise (0.002 rms on every
//! harmonic) gives a covariance to draw from, and the draws keep the moment's own angle.

mod common;
use common::{stallfit, stderr};
use stallfit::prelude::*;

/// The harmonics table of the cases (α0 4-16 deg, αv 6 deg, k 0.05-0.2) of `model`, each
/// harmonic with a uniform noise of rms `noise` (a fixed linear congruential sequence).
fn harmonics_csv(model: &AirfoilModel, noise: f64) -> String {
    let mut state: u64 = 12345;
    let mut uniform = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * noise * 12f64.sqrt()
    };
    let mut csv = String::from("case,coefficient,alpha0_deg,alphav_deg,k,c0,s1,c1,s2,c2\n");
    let mut case = 0;
    for alpha0 in [4.0, 8.0, 12.0, 16.0] {
        for k in [0.05, 0.1, 0.2] {
            case += 1;
            let r = model.pitch_response(f64::to_radians(alpha0), f64::to_radians(6.0), k);
            for (name, set) in [("cl", r.lift.total), ("cm", r.moment.total)] {
                let h = set.to_array().map(|v| v + uniform());
                csv += &format!(
                    "{case},{name},{alpha0},6,{k},{},{},{},{},{}\n",
                    h[0], h[1], h[2], h[3], h[4]
                );
            }
        }
    }
    csv
}

/// `fit --moment-stall auto` of a harmonics table, read back.
fn fit_own(dir: &std::path::Path, csv: &str) -> (FitTable, String) {
    std::fs::write(dir.join("h.csv"), csv).unwrap();
    let o = stallfit(
        &[
            "fit",
            "--harmonics",
            "h.csv",
            "--moment-stall",
            "auto",
            "--hinges",
            "prior",
            "--accept-poor-fit",
            "--force",
            "--out",
            "own.toml",
        ],
        dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(dir.join("own.toml")).unwrap();
    (FitTable::from_path(&dir.join("own.toml")).unwrap(), text)
}

#[test]
fn a_moment_that_breaks_on_its_own_gets_its_own_stall_angle() {
    let mut table = FitTable::chen1993_table5();
    table.moment.stall_angle_deg = 14.0;
    let model = table.model();
    let dir = tempfile::tempdir().unwrap();
    let (fit, text) = fit_own(dir.path(), &harmonics_csv(&model, 0.0));
    // The lift keeps the 10 deg it was made with, the moment finds its own 14 deg (noise-free
    // data: to 0.05 deg).
    assert!(
        (fit.lift.stall_angle_deg - 10.0).abs() < 0.05,
        "{}",
        fit.lift.stall_angle_deg
    );
    assert!(
        (fit.moment.stall_angle_deg - 14.0).abs() < 0.05,
        "{}",
        fit.moment.stall_angle_deg
    );
    assert!(
        text.contains("moment stall angle: its own by 5-fold"),
        "{text}"
    );

    // Draws from a noisy fit's covariance keep the moment's own stall angle (they used to
    // move it to each draw's lift stall angle).
    let (fit, _) = fit_own(dir.path(), &harmonics_csv(&model, 0.002));
    assert!(
        stallfit::fit::uncertainty::covariance_refusal(&fit).is_none(),
        "{:?}",
        stallfit::fit::uncertainty::covariance_refusal(&fit)
    );
    assert!(
        (fit.moment.stall_angle_deg - 14.0).abs() < 0.5,
        "{}",
        fit.moment.stall_angle_deg
    );
    for draw in stallfit::fit::uncertainty::draw_fit_tables(&fit, 20, 7).unwrap() {
        assert!(
            (draw.moment.stall_angle_deg - 14.0).abs() < 1.0
                && (draw.moment.stall_angle_deg - draw.lift.stall_angle_deg).abs() > 2.0,
            "{} {}",
            draw.moment.stall_angle_deg,
            draw.lift.stall_angle_deg
        );
    }
}
