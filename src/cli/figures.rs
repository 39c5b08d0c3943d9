//! `stallfit figures`: the thesis's Figures 7-12 as SVG.

use super::io::*;
use anyhow::Result;
use clap::Args;
use stallfit::aero::theodorsen::TheodorsenModel;
use stallfit::flutter::SectionModel;
use stallfit::report;
use std::path::PathBuf;

/// Arguments of `stallfit figures`.
#[derive(Args)]
pub struct FiguresArgs {
    /// Output folder (written whole, and replaced only with --force when stallfit wrote it).
    #[arg(long, default_value = "figures")]
    pub out: PathBuf,
    /// The wing, and the fit file of Figures 10-12.
    #[command(flatten)]
    pub model: WingAndFit,
    /// Replace a figures folder that stallfit wrote.
    #[arg(long)]
    pub force: bool,
}

/// Runs `stallfit figures`.
pub fn run(a: FiguresArgs) -> Result<()> {
    remove_staging_on_signals();
    let (wing, fit) = a.model.load(POOLED_MACH)?;
    let inputs: Vec<PathBuf> = a.model.paths().into_iter().map(PathBuf::from).collect();
    let mut folder = report::folder::Staging::begin(&a.out, a.force, &inputs)?;
    for p in folder.stale_removed() {
        eprintln!(
            "removed {}, the staging folder of an earlier run that was killed",
            p.display()
        );
    }
    let single = TheodorsenModel::THESIS_SINGLE_LAG;
    let mut figures: Vec<(String, String)> = vec![
        (
            "fig07_pade_root_locus.svg".into(),
            report::figures::figure7_root_locus(&wing, 30.0)?,
        ),
        (
            "fig08_ug_typical.svg".into(),
            report::figures::figure_ug(&wing, SectionModel::Typical, single, 30.0)?,
        ),
        (
            "fig09_ug_spanwise.svg".into(),
            report::figures::figure_ug(&wing, SectionModel::Spanwise, single, 30.0)?,
        ),
    ];
    let study = stallfit::flutter::study::study(
        &wing,
        fit.model(),
        &Default::default(),
        &Default::default(),
        &Default::default(),
    )?;
    let linear = stallfit::flutter::table1_rows(&wing, fit.model(), false)?;
    figures.extend(report::figures::figures_10_to_12(&study, &linear)?);
    for (name, svg) in &figures {
        folder.write(name, svg.as_bytes())?;
    }
    let written = folder.finish(&a.out, a.force, &inputs)?;
    eprintln!("wrote {} figures to {}", written.len(), a.out.display());
    Ok(())
}
