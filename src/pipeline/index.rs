//! The report's index.md.

use super::{PipelineReport, PipelineSettings};
use crate::fit::dynamic::DynamicFitSettings;
use crate::fit::refit::InputFile;
use crate::report::{self, OutputFormat};

/// The report's `index.md`: provenance, the main numbers, the figures, links to every file;
/// in sections by stage.
pub(super) fn index_markdown(
    r: &PipelineReport,
    settings: &PipelineSettings,
    fit: &DynamicFitSettings,
    inputs: &[InputFile],
    loop_files: usize,
    files: &[String],
) -> String {
    let mut s = header(r, loop_files);
    s += &provenance(settings, fit, inputs);
    s += &fit_section(r, files);
    let warning = r.failed_fit.as_ref().map(|why| {
        format!("**These results come from a failed fit** ({why}); they were computed because the run accepted it.\n\n")
    });
    s += &linear_section(r, settings, files, warning.as_deref());
    s += &stall_flutter_section(r, settings, files, warning.as_deref());
    s += &branches_section(r, settings, files);
    s += &closing_sections(r, files);
    s
}

/// The title, what the report was made from, and the fit's verdicts.
fn header(r: &PipelineReport, loop_files: usize) -> String {
    let mut s = String::new();
    s += "# stallfit pipeline report\n\n";
    s += &format!(
        "Made by stallfit {} from {} loop file(s) of {} case(s).\n\n",
        env!("CARGO_PKG_VERSION"),
        loop_files,
        {
            let mut labels: Vec<&str> = r.cases.iter().map(|c| c.label.as_str()).collect();
            labels.dedup();
            labels.len()
        }
    );
    s += "Fit verdict (good; poorly determined: a parameter the data leave undetermined, or a \
          cost with several minima; failed):\n\n";
    for line in report::fit::verdict_lines(&r.refit) {
        s += &format!("- {line}\n");
    }
    s
}

/// The prior, the wing, the fit's settings and the inputs with their SHA-256.
fn provenance(
    settings: &PipelineSettings,
    fit: &DynamicFitSettings,
    inputs: &[InputFile],
) -> String {
    let mut s = String::new();
    s += "\n## Provenance\n\n";
    s += &format!("- prior fit file: {}\n", settings.prior_source);
    s += &format!(
        "- wing: {} ({})\n",
        settings.wing.name, settings.wing_source
    );
    s += &format!(
        "- fit: {} starts, seed {}, free parameters {:?}\n",
        fit.starts,
        fit.seed,
        fit.free.iter().map(|p| p.name()).collect::<Vec<_>>()
    );
    s += "- inputs (SHA-256):\n";
    for i in inputs {
        s += &format!("  - `{}` {}\n", i.path, i.sha256);
    }
    s
}

/// The fit: its summary, its prediction error and its figures.
fn fit_section(r: &PipelineReport, files: &[String]) -> String {
    let mut s = String::new();
    s += "\n## Fit\n\n";
    s += "[fit.toml](fit.toml) is the fitted fit file; every command takes it with `--fit`.\n\n";
    s += &report::fit::fit_summary_table(&r.refit).render(OutputFormat::Md);
    if let Some(choice) = &r.r_mode_choice {
        s += &format!("\nWhere the r-coefficients are evaluated: {choice}.\n");
    }
    if let Some(note) = super::summary::mach_node_note(&r.refit.table) {
        s += &format!("\nMach numbers: {note}.\n");
    }
    if let Some(v) = &r.validation {
        s += &format!(
            "\n### Prediction of cases the fit never saw\n\nEach case predicted by a fit on the others ({}-fold; [prediction.csv](prediction.csv) per case, [prediction_pooled.csv](prediction_pooled.csv) pooled), beside the training residual:\n\n",
            v.folds
        );
        for line in report::validation::summary_lines(v) {
            s += &format!("- {line}\n");
        }
        s += "\n";
        s += &report::validation::pooled_table(v).render(OutputFormat::Md);
        s += &shown(
            files,
            "figures/prediction_loops.svg",
            "best and worst predicted loops",
        );
        s += &shown(
            files,
            "figures/prediction_errors.svg",
            "prediction error against mean angle and k",
        );
    }
    s += &shown(
        files,
        "figures/fit_residuals.svg",
        "harmonics fitted against measured",
    );
    s += "\nMeasured and fitted loops, one figure per case:\n\n";
    for f in files
        .iter()
        .filter(|f| f.starts_with("figures/fit_loop_case_"))
    {
        let case = f
            .trim_start_matches("figures/fit_loop_case_")
            .trim_end_matches(".svg");
        s += &format!("- [case {case}]({f})\n");
    }
    s
}

/// Linear flutter and divergence with the fitted model (Table 1's rows).
fn linear_section(
    r: &PipelineReport,
    settings: &PipelineSettings,
    files: &[String],
    warning: Option<&str>,
) -> String {
    let mut s = String::new();
    s += "\n## Linear flutter\n\n";
    s += warning.unwrap_or("");
    s += &report::tables::table1_table(&r.linear, settings.wing.is_chen1993())
        .render(OutputFormat::Md);
    s += &shown(
        files,
        "figures/ug_spanwise.svg",
        "U-g diagram, spanwise modes",
    );
    s
}

/// The flutter boundary of both families with its stability and band.
fn stall_flutter_section(
    r: &PipelineReport,
    settings: &PipelineSettings,
    files: &[String],
    warning: Option<&str>,
) -> String {
    let mut s = String::new();
    s += "\n## Stall flutter with the fitted model\n\n";
    s += warning.unwrap_or("");
    s += &format!(
        "Flutter boundary at {} deg amplitude, per solution family (torsion-dominated, and the bending type near 3 Hz that deep stall makes possible; [boundary.csv](boundary.csv)):\n\n",
        settings.grids.boundary_amplitude_deg
    );
    let both: Vec<_> = r
        .study
        .boundaries
        .iter()
        .map(|b| (b.points.as_slice(), &b.stability))
        .collect();
    let missing: Vec<(String, f64, String)> = r
        .study
        .boundaries
        .iter()
        .flat_map(|b| {
            b.failed
                .iter()
                .map(|(a, e)| (b.family.name().to_string(), *a, e.to_string()))
        })
        .collect();
    s += &report::tables::with_missing_angles(report::tables::boundary_table(&both), &[], &missing)
        .render(OutputFormat::Md);
    s += "\n`stable` and `floquet_max_abs`: the Floquet multipliers of the time-domain periodic orbit found by shooting from each harmonic-balance cycle (stable when every nontrivial multiplier lies inside the unit circle; `neutral` when a second multiplier is 1, a cycle inside one straight piece of the static curves).\n";
    if r.band_samples > 0 {
        s += &format!(
            "\nThe torsion boundary's band, from {} parameter sets drawn from the fit's covariance (5th, 50th and 95th percentiles of the onset speed and frequency, and the share of draws with no onset; the bending family's by `stallfit flutter boundary --family bending --samples N`): [boundary.csv](boundary.csv).\n",
            r.band_samples
        );
        s += &shown(files, "figures/boundary_band.svg", "the boundary's band");
    } else if let Some(reason) = crate::fit::uncertainty::covariance_refusal(&r.refit.table) {
        s += &format!("\nNo band: {reason}.\n");
    } else {
        s += "\nNo band: the fit records no covariance (a published set), so there is no uncertainty to propagate.\n";
    }
    s
}

/// The limit-cycle branches, their stability in words, and Figures 10-12.
fn branches_section(r: &PipelineReport, settings: &PipelineSettings, files: &[String]) -> String {
    let mut s = String::new();
    s += "\nLimit-cycle branches at root angles ";
    s += &settings
        .grids
        .branch_root_angles_deg
        .iter()
        .map(|d| format!("{d}"))
        .collect::<Vec<_>>()
        .join(", ");
    s += " deg: [limit_cycles.csv](limit_cycles.csv); in the figures, cycles are solid where stable, dashed where unstable, dotted where neutral and thin where not known.\n\n";
    for b in &r.study.branches {
        s += &format!(
            "- root angle {} deg, {}.\n",
            // Degrees as the settings give them (the radians' round trip leaves 1e-15).
            (b.root_angle_rad.to_degrees() * 1e9).round() / 1e9,
            b.stability.describe(&b.points)
        );
    }
    for (f, caption) in [
        (
            "figures/fig10_static_and_average_angle.svg",
            "Figure 10: static position and average angle at the stall station",
        ),
        (
            "figures/fig11_limit_cycles.svg",
            "Figure 11: limit-cycle amplitude against speed and frequency",
        ),
        (
            "figures/fig12_flutter_boundary.svg",
            "Figure 12: flutter boundary against root angle",
        ),
    ] {
        s += &shown(files, f, caption);
    }
    s
}

/// What lies outside the fitted data, what was not computed, and every file.
fn closing_sections(r: &PipelineReport, files: &[String]) -> String {
    let mut s = String::new();
    if !r.extrapolation.is_empty() {
        s += "\n## Outside the fitted data\n\n";
        if let Some(d) = &r.refit.table.provenance.data_range {
            s += &format!(
                "The fit's data span k {:.3}-{:.3}{} (largest angles {:.1}-{:.1} deg{}). Flutter results beyond them use the model where no measurement supports it:\n\n",
                d.reduced_frequency[0],
                d.reduced_frequency[1],
                d.mach.map_or(String::new(), |m| format!(", M {:.3}-{:.3}", m[0], m[1])),
                d.max_angle_deg[0],
                d.max_angle_deg[1],
                d.motion_spans_text()
            );
        }
        for n in &r.extrapolation {
            s += &format!("- {n}\n");
        }
    }
    if !r.notes.is_empty() {
        s += "\n## Not computed\n\n";
        for n in &r.notes {
            s += &format!("- {n}\n");
        }
    }
    s += "\n## Files\n\n";
    for f in files {
        s += &format!("- [{f}]({f})\n");
    }
    s
}

/// The figure at `path` shown in place (a Markdown image with its caption), when the report
/// has it.
fn shown(files: &[String], path: &str, caption: &str) -> String {
    if files.iter().any(|f| f == path) {
        format!("\n![{caption}]({path})\n")
    } else {
        String::new()
    }
}
