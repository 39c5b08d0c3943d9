//! `stallfit tables`: the thesis's tables regenerated.

use super::io::*;
use anyhow::Result;
use clap::Args;
use stallfit::report;

/// Arguments of `stallfit tables`.
#[derive(Args)]
pub struct TablesArgs {
    /// Table number.
    #[arg(value_parser = ["1", "3", "5", "6", "7"])]
    pub number: String,
    /// The wing of Table 1 and the fit file of Tables 1 (HBM row), 5 and 7.
    #[command(flatten)]
    pub model: WingAndFit,
    #[command(flatten)]
    pub output: Output,
}

/// Runs `stallfit tables`.
pub fn run(a: TablesArgs) -> Result<()> {
    let n = a.number.as_str();
    if a.model.wing.is_some() && n != "1" {
        anyhow::bail!(
            "--wing: Table {n} does not depend on the wing (only Table 1 does; Table 3 is the thesis wing's modal integrals)"
        );
    }
    if a.model.fit.is_some() && !matches!(n, "1" | "5" | "7") {
        anyhow::bail!("--fit: Table {n} does not depend on the fit (Tables 1, 5 and 7 do)");
    }
    if n == "7" {
        if let stallfit::aero::StallModelFit::BeddoesLeishman(bl) =
            load_any_fit(a.model.fit.as_deref())?
        {
            eprintln!(
                "note: the Beddoes-Leishman fit `{}` is evaluated at M {}, the Mach number of the thesis's McAlister frames",
                bl.name,
                report::tables::THESIS_FRAMES_MACH
            );
            let table = report::tables::table7_table_beddoes_leishman(&bl)?;
            return emit(&table, &a.output, &a.model.paths());
        }
    }
    let fit = load_fit(a.model.fit.as_deref())?;
    let table = match a.number.as_str() {
        "1" => {
            let wing = load_wing(a.model.wing.as_deref())?;
            let rows = stallfit::flutter::table1_rows(&wing, fit.model(), true)?;
            report::tables::table1_table(&rows, wing.is_chen1993())
        }
        "3" => report::tables::table3_table(),
        "5" => report::tables::table5_table(&fit),
        "6" => report::tables::table6_table(),
        _ => report::tables::table7_table(&fit),
    };
    emit(&table, &a.output, &a.model.paths())
}
