//! `stallfit pipeline`.

use anyhow::Result;
use clap::Args;
use stallfit::aero::FitTable;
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
    /// cycle-mean deviation (the thesis's harmonic balance), at the instantaneous deviation
    /// (mean loads that depend on k; written into the fit file as schema 3), or auto: both
    /// fitted, the one of the lower K-fold prediction error kept and said so.
    #[arg(long, value_enum, default_value = "auto")]
    pub r_mode: super::io::FitRModeArg,
    /// Mach numbers of the nodes of a Mach-dependent fit (as `fit --mach-nodes`); the report
    /// then draws each parameter against Mach number, and its flutter analyses use the fit of
    /// all Mach numbers together (and say so).
    #[arg(long, value_delimiter = ',')]
    pub mach_nodes: Vec<f64>,
    /// Run the flutter analyses even on a fit whose verdict is failed (every flutter result
    /// then says it comes from a failed fit).
    #[arg(long)]
    pub accept_poor_fit: bool,
    /// How each branch and boundary cycle's Floquet multipliers are found (as `flutter lco
    /// --stability`): shooting, or from the cycle balanced to 4 harmonics (more for a cycle
    /// slower than the torsion mode) by Hill's matrix or the monodromy along it.
    #[arg(long, value_enum, default_value = "shooting")]
    pub stability: super::flutter::StabilityMethod,
    /// Replace an existing report folder.
    #[arg(long)]
    pub force: bool,
}

/// The pipeline's settings and manifests from the arguments; with no manifest, the loops
/// built into the binary, unpacked while the returned guard lives.
fn settings_of(
    args: PipelineArgs,
) -> Result<(
    stallfit::pipeline::PipelineSettings,
    Vec<PathBuf>,
    Option<stallfit::pipeline::BundledLoops>,
)> {
    let PipelineArgs {
        loops,
        polar,
        static_curve,
        wing,
        prior,
        out_dir: _,
        free,
        hinges,
        prior_width,
        r_mode,
        mach_nodes,
        accept_poor_fit,
        stability,
        force: _,
    } = args;
    use stallfit::pipeline::{BundledLoops, PipelineSettings};
    let mut settings = PipelineSettings {
        polar,
        ..PipelineSettings::default()
    };
    settings.fit.free = super::fit::parse_free(&free)?;
    settings.fit.hinges = hinges;
    settings.fit.prior = prior_width.0;
    settings.fit.r_mode = r_mode.mode().unwrap_or_default();
    settings.fit.mach_nodes = mach_nodes;
    settings.choose_r_mode = r_mode.mode().is_none();
    settings.accept_failed_fit = accept_poor_fit;
    settings.stability = stability.for_study();
    settings.fit.polar_curve = static_curve.rule()?;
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
    Ok((settings, loops, bundled))
}

/// Runs `stallfit pipeline`.
pub fn run(args: PipelineArgs) -> Result<()> {
    super::io::remove_staging_on_signals();
    let started = std::time::Instant::now();
    let out_dir = args.out_dir.clone();
    let force = args.force;
    let (settings, loops, _bundled) = settings_of(args)?;
    let bar = super::progress::Progress::new(stallfit::pipeline::STAGES, "pipeline stages");
    let mut progress = |what: &str| bar.stage(what);
    let report = stallfit::pipeline::run(&loops, &settings, &out_dir, force, &mut progress);
    bar.finish();
    let report = report?;
    let summary = stallfit::pipeline::summary::summary(&report, &out_dir.join("index.md"));
    // The warnings on stderr, the results on stdout.
    for w in &summary.warnings {
        eprintln!("{w}");
    }
    for line in &summary.out {
        outln!("{line}");
    }
    outln!(
        "{} files in {:.2} s",
        report.files.len(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
