//! End to end on the bundled data: harmonics of the six synthetic Table 6 loops, a refit of
//! the r-parabolas from the published prior, and the flutter onset of the refitted model at
//! three root angles. Run with `cargo run --release --example refit_and_flutter`.

use stallfit::aero::{FitTable, PitchOscillation};
use stallfit::fit::cases::FitCase;
use stallfit::fit::dynamic::{parameter_vector, DynamicFitSettings};
use stallfit::fit::refit::refit;
use stallfit::flutter::branches::{flutter_onset, BranchSettings};
use stallfit::report::reference::table6;
use stallfit::signal::extract::{extract_harmonics, ExtractionSettings};
use stallfit::structure::Wing;
use std::path::Path;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut cases = Vec::new();
    for case in table6() {
        let path = root.join(format!("data/synthetic/table6_case{}.csv", case.case));
        let h = extract_harmonics(&path, &ExtractionSettings::default())?;
        let osc = PitchOscillation::from_degrees(case.alpha0_deg, case.alphav_deg, case.k)?;
        for c in &h.coefficients {
            cases.push(FitCase {
                label: format!("{}", case.case),
                coefficient: c.name.clone(),
                alpha0_rad: osc.alpha0_rad,
                alphav_rad: osc.alphav_rad,
                reduced_frequency: osc.reduced_frequency,
                harmonics: c.series.to_harmonic_set(),
                line: 0,
            });
        }
    }
    let prior = FitTable::chen1993_table5();
    let settings = DynamicFitSettings::default();
    let result = refit(&prior, &cases, None, &settings, "example-refit", &[])?;
    let (before, after) = (prior.model(), result.table.model());
    let p0 = parameter_vector(&before.lift.static_curve, &before.lift_r);
    let p1 = parameter_vector(&after.lift.static_curve, &after.lift_r);
    println!("lift parameters: published -> refitted from the synthetic loops");
    for (i, name) in stallfit::fit::dynamic::PARAMETER_NAMES.iter().enumerate() {
        println!("  {name:>6}: {:>9.4} -> {:>9.4}", p0[i], p1[i]);
    }
    let wing = Wing::chen1993();
    for tr in [1.0f64, 5.0, 10.0] {
        let p = flutter_onset(
            &wing,
            after,
            tr.to_radians(),
            1.0,
            &BranchSettings::default(),
        )?;
        println!(
            "root angle {tr:>4} deg: flutter at {:.2} m/s, {:.2} Hz ({})",
            p.point.speed_mps, p.point.frequency_hz, p.family
        );
    }
    Ok(())
}
