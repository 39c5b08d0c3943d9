//! Table 7 of the thesis regenerated from the published parameters.

use stallfit::aero::FitTable;
use stallfit::reference::{table6, table7, Coefficient, Table7Source};
use stallfit::report::tables::model_harmonics;

/// The analytical C_L rows of Table 7 (thesis Appendix B, as printed to three decimals) from
/// fits/chen1993-table5.toml. docs/ERRATA.md: this reading reproduces every entry within 0.002;
/// issue 2 asks for 0.0025.
#[test]
fn analytical_lift_harmonics_match_table7() {
    let fit = FitTable::chen1993_table5();
    let printed = table7();
    let mut worst: f64 = 0.0;
    for case in table6() {
        let (cl, _) = model_harmonics(&fit, &case);
        let thesis = printed
            .iter()
            .find(|r| {
                r.case == case.case
                    && r.coefficient == Coefficient::Cl
                    && r.source == Table7Source::Thesis
            })
            .expect("Table 7 has an analytical C_L row for every case");
        for (name, (ours, theirs)) in ["c0", "s1", "c1", "s2", "c2"]
            .iter()
            .zip(cl.to_array().iter().zip(thesis.harmonics.to_array()))
        {
            let gap = (ours - theirs).abs();
            worst = worst.max(gap);
            assert!(
                gap < 0.0025,
                "case {} {name}: model {ours:.4}, Table 7 {theirs:.3}",
                case.case
            );
        }
    }
    eprintln!("largest gap to the analytical Table 7: {worst:.4}");
}
