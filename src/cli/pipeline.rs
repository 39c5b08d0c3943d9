//! `stallfit pipeline`.

use anyhow::Result;
use clap::Args;
use stallfit::aero::FitTable;
use stallfit::flutter::branches::CycleKind;
use stallfit::structure::Wing;
use std::path::PathBuf;

/// Arguments of `stallfit pipeline`.
#[derive(Args)]
pub struct PipelineArgs {
    /// Manifests (CSV: case,file,alpha0_deg,alphav_deg,k) of the loops to fit.
    pub loops: Vec<PathBuf>,
    /// Static polar (CSV with alpha_deg and cl/cm) for the static curve.
    #[arg(long = "static")]
    pub polar: Option<PathBuf>,
    #[command(flatten)]
    pub static_curve: super::io::StaticCurveArgs,
    /// Wing file (TOML); the thesis wing of Table 4 when omitted.
    #[arg(long)]
    pub wing: Option<PathBuf>,
    /// Fit file to start from (linear coefficients and prior); Table 5 when omitted.
    #[arg(long)]
    pub prior: Option<PathBuf>,
    /// The report folder.
    #[arg(long)]
    pub out_dir: PathBuf,
    /// Free parameters (as `fit --free`).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = stallfit::fit::dynamic::DEFAULT_FREE
    )]
    pub free: Vec<String>,
    /// Hinges of the lift's static curve when it is fitted (as `fit --hinges`).
    #[arg(long, default_value = "auto", value_parser = super::fit::parse_hinges)]
    pub hinges: stallfit::fit::dynamic::HingeCount,
    /// Gaussian prior's relative width, or none (as `fit --prior-width`).
    #[arg(long, default_value = "1", value_parser = super::fit::parse_prior_width)]
    pub prior_width: super::fit::PriorWidth,
    /// Where the fitted model evaluates its r-coefficients over a cycle: frozen at the
    /// cycle-mean deviation (the thesis's harmonic balance) or at the instantaneous deviation
    /// (mean loads that depend on k; written into the fit file as schema 3).
    #[arg(long, value_enum, default_value = "frozen")]
    pub r_mode: super::io::RModeArg,
    /// Run the flutter analyses even on a fit whose verdict is failed (every flutter result
    /// then says it comes from a failed fit).
    #[arg(long)]
    pub accept_poor_fit: bool,
    /// Replace an existing report folder.
    #[arg(long)]
    pub force: bool,
}

/// Runs `stallfit pipeline`.
pub fn run(args: PipelineArgs) -> Result<()> {
    let PipelineArgs {
        loops,
        polar,
        static_curve,
        wing,
        prior,
        out_dir,
        free,
        hinges,
        prior_width,
        r_mode,
        accept_poor_fit,
        force,
    } = args;
    use stallfit::pipeline::{run, BundledLoops, PipelineSettings};
    super::io::remove_staging_on_signals();
    let started = std::time::Instant::now();
    let mut settings = PipelineSettings {
        polar,
        ..PipelineSettings::default()
    };
    settings.fit.free = super::fit::parse_free(&free)?;
    settings.fit.hinges = hinges;
    settings.fit.prior = prior_width.0;
    settings.fit.r_mode = r_mode.into();
    settings.accept_failed_fit = accept_poor_fit;
    settings.fit.polar_curve = static_curve.rule()?;
    // With no manifest, the loops built into the binary (unpacked while the run lasts).
    let bundled = if loops.is_empty() {
        let b = BundledLoops::unpack()?;
        settings.relabel = Some((b.folder().to_path_buf(), "data/synthetic".into()));
        Some(b)
    } else {
        None
    };
    let loops = match &bundled {
        Some(b) => vec![b.manifest()],
        None => loops,
    };
    if let Some(p) = &wing {
        settings.wing = Wing::from_path(p)?;
        settings.wing_source = p.display().to_string();
        settings.other_inputs.push(p.clone());
    }
    if let Some(p) = &prior {
        settings.prior = FitTable::from_path(p)?;
        settings.prior_source = p.display().to_string();
        settings.other_inputs.push(p.clone());
    }
    let bar = super::progress::Progress::new(stallfit::pipeline::STAGES, "pipeline stages");
    let mut progress = |what: &str| bar.stage(what);
    let report = run(&loops, &settings, &out_dir, force, &mut progress);
    bar.finish();
    let report = report?;
    for line in stallfit::report::fit::verdict_lines(&report.refit) {
        eprintln!("fit verdict {line}");
    }
    for p in &report.stale_staging_removed {
        eprintln!(
            "removed {}, the staging folder of an earlier run that was killed",
            p.display()
        );
    }
    let fit = report.refit.table.model();
    let cases = {
        let mut l: Vec<&str> = report.cases.iter().map(|c| c.label.as_str()).collect();
        l.dedup();
        l.len()
    };
    outln!("report: {}", out_dir.join("index.md").display());
    outln!(
        "fit: {} cases; lift stall angle {:.2} deg, post-stall slope {:.3} /rad",
        cases,
        fit.lift.static_curve.stall_angle_rad.to_degrees(),
        fit.lift.static_curve.post_stall_slope_per_rad
    );
    let table = &report.refit.table;
    outln!(
        "static curves: lift {} hinge(s), zero-lift angle {:.2} deg; moment slope {:.4} /rad, C_M0 {:.4}, {} r values",
        fit.lift.static_curve.hinge_count(),
        fit.lift.static_curve.zero_lift_angle_rad().to_degrees(),
        fit.moment.static_curve.slope_per_rad,
        fit.moment.static_curve.zero_angle_coefficient,
        match table.moment.r_parabolas {
            stallfit::aero::MomentR::SameAsLift => "the lift's",
            stallfit::aero::MomentR::Own(_) => "its own",
        }
    );
    if let Some(d) = &report.refit.table.provenance.data_range {
        outln!(
            "fit data: k {:.4}-{:.4}, largest angles {:.1}-{:.1} deg{}{}",
            d.reduced_frequency[0],
            d.reduced_frequency[1],
            d.max_angle_deg[0],
            d.max_angle_deg[1],
            d.mach
                .map_or(String::new(), |m| format!(", Mach {:.3}-{:.3}", m[0], m[1])),
            d.reynolds.map_or(String::new(), |r| format!(
                ", Reynolds {:.3e}-{:.3e}",
                r[0], r[1]
            ))
        );
    }
    for f in [
        &report.refit.lift,
        &report.refit.moment,
        &report.refit.normal,
    ]
    .into_iter()
    .flatten()
    {
        outln!(
            "  {}: rms residual {:.4} -> {:.4}",
            f.coefficient,
            f.rms_before,
            f.rms_after
        );
    }
    if let Some(v) = &report.validation {
        for line in stallfit::report::validation::summary_lines(v) {
            outln!("  {line}");
        }
    }
    if let Some(why) = &report.failed_fit {
        eprintln!("warning: every flutter result below comes from a failed fit ({why})");
    }
    for n in &report.extrapolation {
        eprintln!("outside the fitted data: {n}");
    }
    for l in &report.linear {
        outln!(
            "linear flutter ({}): {:.2} m/s, {:.2} Hz; divergence {:.2} m/s",
            l.method,
            l.flutter.speed_mps,
            l.flutter.frequency_hz,
            l.divergence_speed_mps
        );
    }
    for (name, boundary) in [
        ("torsion", report.boundary()),
        ("bending", report.bending_boundary()),
    ] {
        // Solutions whose frequency collapsed to zero are static divergences, said so.
        for p in boundary
            .iter()
            .filter(|p| p.cycle.family == CycleKind::Divergence)
        {
            outln!(
                "static divergence ({name} family's onset): {:.2} m/s at {:.0} deg",
                p.cycle.point.speed_mps,
                p.root_angle_rad.to_degrees()
            );
        }
        let cycles: Vec<_> = boundary
            .iter()
            .filter(|p| p.cycle.family != CycleKind::Divergence)
            .collect();
        if let (Some(first), Some(last)) = (cycles.first(), cycles.last()) {
            outln!(
                "stall-flutter boundary ({name}): {:.2} m/s {:.2} Hz at {:.0} deg ... {:.2} m/s {:.2} Hz at {:.0} deg",
                first.cycle.point.speed_mps,
                first.cycle.point.frequency_hz,
                first.root_angle_rad.to_degrees(),
                last.cycle.point.speed_mps,
                last.cycle.point.frequency_hz,
                last.root_angle_rad.to_degrees()
            );
        }
    }
    for n in &report.notes {
        outln!("not computed: {n}");
    }
    outln!(
        "{} files in {:.2} s",
        report.files.len(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
