//! The report folder: the tables and figures of a [`PipelineReport`], staged and renamed into
//! place.

use super::compute::compute_loops;
use super::loops::read_manifests;
use super::{index, PipelineReport, PipelineSettings};
use crate::error::Result;
use crate::flutter::branches::BranchFamily;
use crate::flutter::study::StudiedBoundary;
use crate::report::fit_figures::{fit_loop_figure, fit_residual_figure};
use crate::report::folder::Staging;
use crate::report::{self, Table};
use std::path::{Path, PathBuf};

/// Prepends a `root_angle_deg` column to a table of one root angle.
fn with_root_angle(root_deg: f64, t: Table) -> Table {
    let mut columns = vec!["root_angle_deg".to_string()];
    columns.extend(t.columns);
    let rows = t
        .rows
        .into_iter()
        .map(|r| {
            let mut row = vec![root_deg.into()];
            row.extend(r);
            row
        })
        .collect();
    Table { columns, rows, ..t }
}

/// Writes the tables and figures of `report` into the staged report folder.
fn write_report(
    report: &PipelineReport,
    settings: &PipelineSettings,
    stage: &mut Staging,
) -> Result<()> {
    write_fit(report, settings, stage)?;
    let wing = &settings.wing;
    let single = crate::aero::theodorsen::TheodorsenModel::THESIS_SINGLE_LAG;
    stage.table(
        "linear_flutter",
        &report::tables::table1_table(&report.linear, wing.is_chen1993()),
    )?;
    stage.write(
        "figures/ug_spanwise.svg",
        report::figures::figure_ug(wing, crate::flutter::SectionModel::Spanwise, single, 30.0)?
            .as_bytes(),
    )?;
    let study = &report.study;
    let mut lco = None::<Table>;
    for b in &study.branches {
        let d = b.root_angle_rad.to_degrees();
        let t = with_root_angle(d, report::tables::lco_table(&b.points, &b.stability));
        match &mut lco {
            Some(all) => all.rows.extend(t.rows),
            None => lco = Some(t),
        }
    }
    if let Some(t) = &lco {
        stage.table("limit_cycles", t)?;
    }
    write_boundary(report, stage)?;
    for (name, svg) in report::figures::figures_10_to_12(study, &report.linear)? {
        stage.write(&format!("figures/{name}"), svg.as_bytes())?;
    }
    Ok(())
}

/// The fit's files: the harmonics it was fitted to, the fit file and its summary, the
/// prediction error, each case's loops and the residuals.
fn write_fit(
    report: &PipelineReport,
    settings: &PipelineSettings,
    stage: &mut Staging,
) -> Result<()> {
    let fitted = &report.refit;
    let model = fitted.table.model();
    stage.table("harmonics", &report::fit::fit_cases_table(&report.cases))?;
    stage.write("fit.toml", fitted.table.to_toml_string().as_bytes())?;
    stage.table("fit_summary", &report::fit::fit_summary_table(fitted))?;
    if let Some(v) = &report.validation {
        stage.table("prediction", &report::validation::predictions_table(v))?;
        stage.table("prediction_pooled", &report::validation::pooled_table(v))?;
        stage.write(
            "figures/prediction_loops.svg",
            report::validation::prediction_loops_figure(v)?.as_bytes(),
        )?;
        stage.write(
            "figures/prediction_errors.svg",
            report::validation::prediction_errors_figure(v)?.as_bytes(),
        )?;
    }
    let prior_model = settings.prior.model();
    for m in &report.measured_loops {
        let svg = fit_loop_figure(m, &model, &prior_model, &settings.prior.name)?;
        stage.write(
            &format!("figures/fit_loop_case_{}.svg", m.case),
            svg.as_bytes(),
        )?;
    }
    stage.write(
        "figures/fit_residuals.svg",
        fit_residual_figure(&report.cases, &model)?.as_bytes(),
    )?;
    for (name, svg) in report::mach_figures::mach_parameter_figures(&fitted.table)? {
        stage.write(&format!("figures/{name}"), svg.as_bytes())?;
    }
    Ok(())
}

/// The boundary table of both families (a row with the reason where a root angle has no
/// point), with the band's columns and figure when the report has a band.
fn write_boundary(report: &PipelineReport, stage: &mut Staging) -> Result<()> {
    let study = &report.study;
    let no_boundary = StudiedBoundary {
        family: BranchFamily::Torsion,
        points: Vec::new(),
        stability: Default::default(),
        failed: Vec::new(),
    };
    let torsion = study
        .boundary(BranchFamily::Torsion)
        .unwrap_or(&no_boundary);
    let bending = study
        .boundary(BranchFamily::Bending)
        .unwrap_or(&no_boundary);
    let (boundary, bending_boundary) = (&torsion.points, &bending.points);
    let both = [
        (boundary.as_slice(), &torsion.stability),
        (bending_boundary.as_slice(), &bending.stability),
    ];
    let missing: Vec<(String, f64, String)> = [torsion, bending]
        .iter()
        .filter(|b| study.boundary(b.family).is_some())
        .flat_map(|b| {
            b.failed
                .iter()
                .map(|(r, e)| (b.family.name().to_string(), *r, e.to_string()))
        })
        .collect();
    if report.bands.is_empty() {
        let table = report::tables::boundary_table(&both);
        return stage.table(
            "boundary",
            &report::tables::with_missing_angles(table, &[], &missing),
        );
    }
    // Each family's rows with its band where it has one.
    let mut band_rows = Vec::new();
    let mut notes = Vec::new();
    for (family, points) in [
        (BranchFamily::Torsion, boundary),
        (BranchFamily::Bending, bending_boundary),
    ] {
        match report.bands.iter().find(|(f, _)| *f == family) {
            Some((_, band)) => {
                let own = crate::flutter::branches::bands_for(points, band);
                notes.extend(crate::flutter::branches::other_families(points, band, &own));
                band_rows.extend(own);
            }
            None => {
                band_rows.extend(points.iter().map(|_| None));
                notes.extend(points.iter().map(|_| String::new()));
            }
        }
    }
    stage.table(
        "boundary",
        &report::tables::with_missing_angles(
            report::tables::boundary_table_with_bands(&both, &band_rows),
            &notes,
            &missing,
        ),
    )?;
    let svg = report::figures::boundary_band_figure(
        boundary,
        bending_boundary,
        &report.bands,
        &report.linear,
    )?;
    stage.write("figures/boundary_band.svg", svg.as_bytes())
}

/// Runs the pipeline on the loops of `manifests` ([`compute`](super::compute)) and writes the report folder
/// `out_dir` (an existing folder is replaced only with `force`). `progress` hears of every
/// stage. Every input is known, and the folder checked, before any work is done.
pub fn run(
    manifests: &[PathBuf],
    settings: &PipelineSettings,
    out_dir: &Path,
    force: bool,
    progress: &mut dyn FnMut(&str),
) -> Result<PipelineReport> {
    settings.validate()?;
    // Every input is known before anything is written: the report folder may replace an
    // earlier report only, never a folder that holds an input.
    let (specs, inputs) = read_manifests(manifests, settings)?;
    let mut input_paths: Vec<PathBuf> = manifests.to_vec();
    input_paths.extend(specs.iter().map(|s| s.file.clone()));
    input_paths.extend(settings.polar.iter().cloned());
    input_paths.extend(settings.other_inputs.iter().cloned());
    let mut stage = Staging::begin(out_dir, force, &input_paths)?;
    let mut report = compute_loops(&specs, inputs, settings, progress)?;

    progress("writing the tables and figures");
    write_report(&report, settings, &mut stage)?;
    progress("writing the index");
    let index = index::index_markdown(
        &report,
        settings,
        &settings.fit,
        &report.inputs,
        report.loop_files,
        stage.files(),
    );
    stage.write("index.md", index.as_bytes())?;
    report.stale_staging_removed = stage.stale_removed().to_vec();
    report.files = stage.finish(out_dir, force, &input_paths)?;
    Ok(report)
}
