use stallfit::aero::*;
use stallfit::fit::{cases::read_fit_cases, dynamic::*};
fn main() {
    let text = std::fs::read_to_string("data/chen1993/table7_experimental.csv").unwrap();
    let cases = read_fit_cases(&text, std::path::Path::new("x")).unwrap();
    let cl: Vec<_> = cases
        .into_iter()
        .filter(|c| c.coefficient == "cl")
        .collect();
    let fit = FitTable::chen1993_table5();
    let m = fit.model();
    let prior = parameter_vector(&m.lift.static_curve, &m.lift_r);
    let t = std::time::Instant::now();
    let r = fit_dynamic(
        &cl,
        m.lift.linear,
        R3Form::Absolute,
        prior,
        &DynamicFitSettings::default(),
    )
    .unwrap();
    println!("{:?}", t.elapsed());
    for p in &r.parameters {
        println!(
            "{} {:.4} se {:.4} rel {:.3} id {}",
            p.name, p.value, p.standard_error, p.relative_standard_error, p.identified
        );
    }
    println!(
        "rms {:.4} -> {:.4}, cond {:.3e}, {} iters {}, starts {:?}",
        r.rms_before, r.rms_after, r.condition_number, r.stopping_reason, r.iterations, r.starts
    );
}
