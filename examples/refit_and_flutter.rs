//! From measured loops to a stall-flutter boundary, through the library: the harmonics of the
//! bundled synthetic Table 6 loops, the ONERA refit, and the flutter boundary of the thesis
//! wing with the refitted model beside the boundary of the published set.
//!
//! Run with `cargo run --release --example refit_and_flutter`.

use stallfit::prelude::*;

fn main() -> Result<()> {
    // 1. The loops and their motion (the built-in data/synthetic/cases.csv).
    let bundled = BundledLoops::unpack()?;
    let mut cases = Vec::new();
    for spec in read_manifest(&bundled.manifest())? {
        cases.extend(fit_cases_of(&spec)?);
    }
    println!("{} harmonic sets from the bundled loops", cases.len());

    // 2. The refit, started from the published set.
    let prior = FitTable::chen1993_table5();
    let fitted = refit(&prior, &cases, None, &DynamicFitSettings::default())?;
    for f in [&fitted.lift, &fitted.moment].into_iter().flatten() {
        println!(
            "{}: rms residual {:.4} -> {:.4}",
            f.coefficient, f.rms_before, f.rms_after
        );
    }

    // 3. The torsion-family flutter boundary at 1 deg amplitude, refit against published.
    let wing = Wing::chen1993();
    let angles: Vec<f64> = [1.0f64, 5.0, 10.0, 15.0]
        .iter()
        .map(|d| d.to_radians())
        .collect();
    let settings = BranchSettings::default();
    let boundary = |fit: &FitTable| {
        flutter_boundary_of(
            &wing,
            fit.model(),
            &angles,
            1f64.to_radians(),
            BranchFamily::Torsion,
            &settings,
        )
    };
    println!("root_angle_deg,refit_speed_mps,published_speed_mps");
    for ((r, ours), (_, published)) in boundary(&fitted.table).into_iter().zip(boundary(&prior)) {
        let speed = |p: Result<LimitCyclePoint>| p.map_or(f64::NAN, |p| p.point.speed_mps);
        println!(
            "{:.0},{:.3},{:.3}",
            r.to_degrees(),
            speed(ours),
            speed(published)
        );
    }
    Ok(())
}
