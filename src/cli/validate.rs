//! `stallfit validate`: how well a fit predicts cases it never saw.

use super::io::*;
use anyhow::Result;
use clap::Args;
use stallfit::fit::cases::FitCase;
use stallfit::fit::dynamic::DynamicFitSettings;
use stallfit::fit::polar::read_polar;
use stallfit::fit::validate::{validate, Split, Validation};
use stallfit::pipeline::cases_from_file;
use stallfit::report;
use std::path::{Path, PathBuf};

/// Arguments of `stallfit validate`.
#[derive(Args)]
pub struct ValidateArgs {
    /// Manifests or harmonics tables of the cases to split into folds (with --folds).
    pub cases: Vec<PathBuf>,
    /// Number of folds (the number of cases: leave one case out).
    #[arg(long, conflicts_with_all = ["train", "test"])]
    pub folds: Option<usize>,
    /// Manifest or harmonics table to fit on (with --test).
    #[arg(long, requires = "test")]
    pub train: Option<PathBuf>,
    /// Manifest or harmonics table to predict (with --train).
    #[arg(long, requires = "train")]
    pub test: Option<PathBuf>,
    /// Static polar for the static curve (as `fit --static`).
    #[arg(long = "static")]
    pub polar: Option<PathBuf>,
    #[command(flatten)]
    pub static_curve: super::io::StaticCurveArgs,
    /// Prior fit file (Table 5 set when omitted).
    #[arg(long)]
    pub prior: Option<PathBuf>,
    /// Free parameters (as `fit --free`; each family's default when omitted).
    #[arg(long, value_delimiter = ',')]
    pub free: Vec<String>,
    /// The model family refitted in each fold (as `fit --model`); with beddoes-leishman, only
    /// --folds, the prior a Beddoes-Leishman fit file (the published set when omitted).
    #[arg(long, value_enum, default_value = "onera")]
    pub model: super::io::ModelFamily,
    /// Starts of each Beddoes-Leishman fit (3).
    #[arg(long)]
    pub starts: Option<usize>,
    /// Hinges of the lift's static curve (as `fit --hinges`).
    #[arg(long, default_value = "auto", value_parser = super::fit::parse_hinges)]
    pub hinges: stallfit::fit::dynamic::HingeCount,
    /// Gaussian prior's relative width, or none (as `fit --prior-width`).
    #[arg(long, default_value = "1", value_parser = super::fit::parse_prior_width)]
    pub prior_width: super::fit::PriorWidth,
    /// Where the fitted models evaluate their r-coefficients over a cycle: frozen at the
    /// cycle-mean deviation (the thesis's harmonic balance), at the instantaneous deviation
    /// (mean loads that depend on k), or auto (the default): both validated, the one of the
    /// lower prediction error kept and said so.
    #[arg(long, value_enum, default_value = "auto")]
    pub r_mode: super::io::FitRModeArg,
    /// Where the moment breaks: at the lift's stall angle, or auto: at its own where that
    /// lowers the moment's K-fold prediction error (the choice printed in the fit file's
    /// `details.moment.stall_angle`).
    #[arg(long, value_enum, default_value = "lift")]
    pub moment_stall: super::io::MomentStallArg,
    /// Mach numbers of the nodes of a Mach-dependent fit (as `fit --mach-nodes`): every fit
    /// made with them, each case predicted at its own Mach number.
    #[arg(long, value_delimiter = ',')]
    pub mach_nodes: Vec<f64>,
    /// Leave one Mach group out: the cases grouped by the nearest of these Mach numbers, each
    /// group predicted by fits on the others, both single-Mach and with a node at each
    /// training group; a table of both, group by group.
    #[arg(long, value_delimiter = ',', conflicts_with_all = ["folds", "train", "test", "mach_nodes"])]
    pub mach_groups: Vec<f64>,
    /// Static stall angle the regimes are judged by, degrees (the prior's lift stall angle
    /// when omitted).
    #[arg(long)]
    pub stall_angle_deg: Option<f64>,
    /// A fit file (ONERA or Beddoes-Leishman, e.g. fits/naca0012-bl-dsm2021.toml) that also
    /// predicts the same held-out cases as it stands, without a refit: its rows have `fit`
    /// = `published` beside the refit's, on stderr too. A Beddoes-Leishman fit needs each
    /// case's Mach number.
    #[arg(long, conflicts_with = "mach_groups")]
    pub published: Option<PathBuf>,
    /// Print the pooled errors (per coefficient and regime) instead of each case's.
    #[arg(long)]
    pub pooled: bool,
    /// Write the figures (best and worst predicted loops; error against mean angle and k)
    /// into this folder (written whole; replaced only with --force when stallfit wrote it).
    #[arg(long)]
    pub figures: Option<PathBuf>,
    #[command(flatten)]
    pub output: Output,
}

/// Runs `stallfit validate`: the per-case (or pooled) table on stdout or `--out`, the pooled
/// prediction error beside the training residual on stderr.
pub fn run(args: ValidateArgs) -> Result<()> {
    let (cases, split) = cases_and_split(&args)?;
    if args.model == super::io::ModelFamily::BeddoesLeishman {
        return validate_beddoes_leishman(&args, &cases, &split);
    }
    let prior = load_fit(args.prior.as_deref())?;
    let polar = args.polar.as_deref().map(read_polar).transpose()?;
    let settings = DynamicFitSettings {
        free: if args.free.is_empty() {
            DynamicFitSettings::default().free
        } else {
            super::fit::parse_free(&args.free)?
        },
        hinges: args.hinges,
        prior: args.prior_width.0,
        polar_curve: args.static_curve.rule()?,
        r_mode: args.r_mode.mode().unwrap_or_default(),
        moment_stall: args.moment_stall.into(),
        mach_nodes: args.mach_nodes.clone(),
        ..Default::default()
    };
    let stall = args.stall_angle_deg.map(f64::to_radians);
    let run_with = |settings: &DynamicFitSettings| -> Result<_> {
        Ok(match args.r_mode.mode() {
            Some(_) => validate(&prior, &cases, polar.as_ref(), settings, &split, stall)?,
            None => {
                let (v, choice) = stallfit::fit::r_mode_choice::validate_choosing_r_mode(
                    &prior,
                    &cases,
                    polar.as_ref(),
                    settings,
                    &split,
                    stall,
                )?;
                eprintln!("{choice}");
                v
            }
        })
    };
    if !args.mach_groups.is_empty() {
        return compare_mach_groups(&args, &settings, run_with);
    }
    let v = run_with(&settings)?;
    finish(&args, v)
}

/// `validate --model beddoes-leishman`: K-fold refits of a Beddoes-Leishman prior.
fn validate_beddoes_leishman(args: &ValidateArgs, cases: &[FitCase], split: &Split) -> Result<()> {
    let Split::Folds(k) = split else {
        anyhow::bail!("--model beddoes-leishman validates by --folds K only");
    };
    let prior = super::fit::load_bl_prior(args.prior.as_deref())?;
    let defaults = stallfit::fit::beddoes_leishman::BlFitSettings::default();
    let settings = stallfit::fit::beddoes_leishman::BlFitSettings {
        free: if args.free.is_empty() {
            defaults.free.clone()
        } else {
            args.free.clone()
        },
        prior_width: args.prior_width.0.map(|p| p.relative_width),
        starts: args.starts.unwrap_or(defaults.starts),
        ..defaults
    };
    // The regimes as the ONERA validation judges them by default (the Table 5 lift stall
    // angle), so that both families' rows split the same cases.
    let stall = args.stall_angle_deg.unwrap_or(
        stallfit::aero::FitTable::chen1993_table5()
            .lift
            .stall_angle_deg,
    );
    let stall = stall.to_radians();
    let v = stallfit::fit::beddoes_leishman::validate_beddoes_leishman(
        &prior, cases, *k, &settings, stall,
    )?;
    finish(args, v)
}

/// The published rows, the summary on stderr, the table and the figures of a validation.
fn finish(args: &ValidateArgs, v: Validation) -> Result<()> {
    let v = match args.published.as_deref() {
        Some(p) => v.with_published(&load_any_fit(Some(p))?)?,
        None => v,
    };
    for line in report::validation::summary_lines(&v) {
        eprintln!("{line}");
    }
    let table = if args.pooled {
        report::validation::pooled_table(&v)
    } else {
        report::validation::predictions_table(&v)
    };
    let mut inputs: Vec<&Path> = args.cases.iter().map(PathBuf::as_path).collect();
    inputs.extend(args.train.as_deref());
    inputs.extend(args.test.as_deref());
    inputs.extend(args.polar.as_deref());
    inputs.extend(args.prior.as_deref());
    inputs.extend(args.published.as_deref());
    if let Some(dir) = &args.figures {
        remove_staging_on_signals();
        let owned: Vec<PathBuf> = inputs.iter().map(|p| p.to_path_buf()).collect();
        let mut folder = report::folder::Staging::begin(dir, args.output.force, &owned)?;
        folder.write(
            "prediction_loops.svg",
            report::validation::prediction_loops_figure(&v)?.as_bytes(),
        )?;
        folder.write(
            "prediction_errors.svg",
            report::validation::prediction_errors_figure(&v)?.as_bytes(),
        )?;
        folder.finish(dir, args.output.force, &owned)?;
        eprintln!("wrote the figures to {}", dir.display());
    }
    emit(&table, &args.output, &inputs)
}

/// The cases and how to split them, from `--folds`, `--train`/`--test` or `--mach-groups`.
fn cases_and_split(args: &ValidateArgs) -> Result<(Vec<FitCase>, Split)> {
    let read_all = |files: &[PathBuf]| -> Result<Vec<_>> {
        let mut cases = Vec::new();
        for f in files {
            cases.extend(cases_from_file(f)?);
        }
        Ok(cases)
    };
    Ok(match (&args.train, &args.test, args.folds) {
        (Some(train), Some(test), None) => {
            if !args.cases.is_empty() {
                anyhow::bail!("--train and --test take the cases; give no other case files");
            }
            (
                read_all(std::slice::from_ref(train))?,
                Split::TrainTest {
                    test: read_all(std::slice::from_ref(test))?,
                },
            )
        }
        (None, None, folds) if folds.is_some() || !args.mach_groups.is_empty() => {
            if args.cases.is_empty() {
                anyhow::bail!(
                    "--folds and --mach-groups need the case files (manifests or harmonics tables)"
                );
            }
            let split = match folds {
                Some(k) => Split::Folds(k),
                None => Split::MachGroups(args.mach_groups.clone()),
            };
            (read_all(&args.cases)?, split)
        }
        _ => anyhow::bail!(
            "give either case files with --folds K or --mach-groups M,M,..., or --train A --test B"
        ),
    })
}

/// `--mach-groups`: each group predicted by a single-Mach fit and by a Mach-node fit (a node
/// at every training group) of the other groups; both on stderr and in the table.
fn compare_mach_groups(
    args: &ValidateArgs,
    settings: &DynamicFitSettings,
    run_with: impl Fn(&DynamicFitSettings) -> Result<Validation>,
) -> Result<()> {
    let single = run_with(&DynamicFitSettings {
        mach_nodes: Vec::new(),
        ..settings.clone()
    })?;
    let nodes = run_with(&DynamicFitSettings {
        mach_nodes: args.mach_groups.clone(),
        ..settings.clone()
    })?;
    let fits = [("single-mach", &single), ("mach-nodes", &nodes)];
    let table = report::validation::mach_group_table(&args.mach_groups, fits);
    for line in report::validation::mach_group_lines(&args.mach_groups, fits) {
        eprintln!("{line}");
    }
    let inputs: Vec<&Path> = args.cases.iter().map(PathBuf::as_path).collect();
    emit(&table, &args.output, &inputs)
}
