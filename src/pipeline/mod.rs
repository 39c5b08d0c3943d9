//! One run from measured loops to a flutter boundary: harmonics of every loop, the ONERA fit,
//! linear flutter, limit-cycle branches and the boundary with the fitted model, and a report
//! folder with tables, figures and an `index.md` that states the provenance.
//!
//! The report is written into a fresh folder beside the target and renamed into place at the
//! end: an interrupted run leaves the previous report (or nothing) behind, never half a
//! report.

mod index;
pub mod manifest;
pub mod scan;
pub mod summary;

use crate::aero::FitTable;
use crate::error::{Error, Result};
use crate::fit::cases::FitCase;
use crate::fit::dynamic::DynamicFitSettings;
use crate::fit::polar::read_polar;
use crate::fit::refit::{refit, InputFile, Refit};
use crate::flutter::branches::{BranchFamily, BranchSettings, RootAnglePoint};
use crate::flutter::floquet::FloquetSettings;
use crate::flutter::study::{study, StallFlutterStudy, StudiedBoundary, StudyGrids};
use crate::flutter::LinearFlutterResult;
use crate::report::fit_figures::{fit_loop_figure, fit_residual_figure, MeasuredLoop};
use crate::report::folder::Staging;
use crate::report::{self, Table};
use crate::signal::extract::{extract_harmonics, ExtractionSettings};
use crate::signal::ingest::{Abscissa, LoopReader, Sample};
use crate::structure::Wing;
pub use manifest::{parse_manifest, read_manifest, LoopSpec};
use std::path::{Path, PathBuf};

/// The manifest of the bundled synthetic loops in the source tree (`data/synthetic/cases.csv`:
/// the six Table 6 cases synthesized from `fits/chen1993-table5.toml`). An installed binary
/// does not have the source tree: it uses [`BundledLoops`], the same files built in.
pub fn bundled_manifest() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data/synthetic/cases.csv")
}

/// The bundled loops' files, built into the binary (name, contents).
const BUNDLED_FILES: [(&str, &str); 7] = [
    ("cases.csv", include_str!("../../data/synthetic/cases.csv")),
    (
        "table6_case1.csv",
        include_str!("../../data/synthetic/table6_case1.csv"),
    ),
    (
        "table6_case2.csv",
        include_str!("../../data/synthetic/table6_case2.csv"),
    ),
    (
        "table6_case3.csv",
        include_str!("../../data/synthetic/table6_case3.csv"),
    ),
    (
        "table6_case4.csv",
        include_str!("../../data/synthetic/table6_case4.csv"),
    ),
    (
        "table6_case5.csv",
        include_str!("../../data/synthetic/table6_case5.csv"),
    ),
    (
        "table6_case6.csv",
        include_str!("../../data/synthetic/table6_case6.csv"),
    ),
];

/// The bundled synthetic loops (the six Table 6 cases), built into the binary and written
/// to a private temporary folder for as long as the value lives, so that the pipeline runs
/// on them wherever the binary is installed.
pub struct BundledLoops {
    dir: tempfile::TempDir,
}

impl BundledLoops {
    /// Writes the built-in files to a fresh temporary folder.
    pub fn unpack() -> Result<Self> {
        let dir = tempfile::Builder::new()
            .prefix("stallfit-bundled-")
            .tempdir()
            .map_err(|source| Error::Io {
                path: std::env::temp_dir(),
                source,
            })?;
        for (name, text) in BUNDLED_FILES {
            let path = dir.path().join(name);
            std::fs::write(&path, text).map_err(|source| Error::Io { path, source })?;
        }
        Ok(Self { dir })
    }

    /// The manifest of the unpacked loops.
    pub fn manifest(&self) -> PathBuf {
        self.dir.path().join("cases.csv")
    }

    /// The folder the files are unpacked in.
    pub fn folder(&self) -> &Path {
        self.dir.path()
    }
}

/// What the pipeline runs with.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PipelineSettings {
    /// The fit file the fit starts from (linear coefficients and the prior of the
    /// parameters): the published Table 5 set by default.
    pub prior: FitTable,
    /// Where the prior came from (for the provenance).
    pub prior_source: String,
    /// The wing.
    pub wing: Wing,
    /// Where the wing came from.
    pub wing_source: String,
    /// A static polar for the static curve (`a0, α1, b1` then stay fixed in the dynamic
    /// fit, which fits the r-parabolas), if any.
    pub polar: Option<PathBuf>,
    /// Settings of the dynamic fit.
    pub fit: DynamicFitSettings,
    /// Name of the fitted fit file.
    pub fit_name: String,
    /// The grids of the stall-flutter study: branches at root angles 1, 5, 10 and 15 deg to
    /// 16 deg amplitude, the boundary of both families at 1 deg amplitude for root angles 0
    /// to 15 deg by 1.
    pub grids: StudyGrids,
    /// Parameter sets drawn from the fit's covariance for the boundary's band (100; 0: no
    /// band).
    pub band_samples: usize,
    /// Seed of the band's draws (1).
    pub band_seed: u64,
    /// Input files beyond the manifests, their loops and the polar (the wing and prior
    /// files): the report folder may not hold them.
    pub other_inputs: Vec<PathBuf>,
    /// A folder of inputs shown under another name in the report: the built-in loops
    /// unpacked to a temporary folder ([`BundledLoops::folder`]) are
    /// `data/synthetic/NAME (built in)`.
    pub relabel: Option<(PathBuf, String)>,
    /// Run the flutter analyses on a fit whose verdict is `failed` (they then say so);
    /// without it the pipeline stops after the fit.
    pub accept_failed_fit: bool,
}

impl PipelineSettings {
    /// Checks the grids, the fit's settings, the wing and the prior, naming what is wrong.
    pub fn validate(&self) -> Result<()> {
        self.grids.validate()?;
        self.fit.validate()?;
        self.wing.validate()?;
        self.prior.validate()
    }
}

impl Default for PipelineSettings {
    fn default() -> Self {
        Self {
            prior: FitTable::chen1993_table5(),
            prior_source: "fits/chen1993-table5.toml (built in)".into(),
            wing: Wing::chen1993(),
            wing_source: "data/wings/chen1993.toml (built in)".into(),
            polar: None,
            fit: DynamicFitSettings::default(),
            fit_name: "pipeline-fit".into(),
            grids: StudyGrids {
                boundary_root_angles_deg: (0..=15).map(f64::from).collect(),
                ..StudyGrids::default()
            },
            band_samples: 100,
            band_seed: 1,
            other_inputs: Vec::new(),
            relabel: None,
            accept_failed_fit: false,
        }
    }
}

/// What a pipeline run produced.
#[derive(Debug)]
pub struct PipelineReport {
    /// The harmonics of every loop, as fit cases.
    pub cases: Vec<FitCase>,
    /// The fit.
    pub refit: Refit,
    /// Linear flutter and divergence (Padé, U-g typical and spanwise, HBM with the fit).
    pub linear: Vec<LinearFlutterResult>,
    /// The limit-cycle branches and the boundary of both families, with every cycle's
    /// stability.
    pub study: StallFlutterStudy,
    /// Parameter sets the boundary's band was drawn from (0: no band, the fit records no
    /// covariance or none was asked for).
    pub band_samples: usize,
    /// The boundary's band of each family that has one (the torsion family's when drawn).
    pub bands: Vec<(BranchFamily, Vec<crate::flutter::branches::BoundaryBand>)>,
    /// The measured points of every case, for the figures of the fit.
    pub measured_loops: Vec<MeasuredLoop>,
    /// The input files (manifests, loops, polar) with their SHA-256.
    pub inputs: Vec<InputFile>,
    /// How many of the inputs are loop files.
    pub loop_files: usize,
    /// The K-fold prediction error of the fit (K = [`PREDICTION_FOLDS`], or one case out
    /// when there are fewer cases), `None` with fewer than three cases.
    pub validation: Option<crate::fit::validate::Validation>,
    /// What could not be computed, in words (a branch or boundary point not found).
    pub notes: Vec<String>,
    /// Why the fit failed, when it did and its flutter analyses were run anyway (every
    /// flutter result of the report then comes from a failed fit).
    pub failed_fit: Option<String>,
    /// Flutter results that lie outside the conditions the fit's data span (Mach number,
    /// reduced frequency), in words.
    pub extrapolation: Vec<String>,
    /// Files of the report folder, relative to it.
    pub files: Vec<String>,
    /// Staging folders of killed earlier runs that this run removed.
    pub stale_staging_removed: Vec<PathBuf>,
}

impl PipelineReport {
    /// The torsion family's boundary points.
    pub fn boundary(&self) -> &[RootAnglePoint] {
        self.study
            .boundary(BranchFamily::Torsion)
            .map_or(&[], |b| b.points.as_slice())
    }

    /// The bending family's boundary points (near 3 Hz).
    pub fn bending_boundary(&self) -> &[RootAnglePoint] {
        self.study
            .boundary(BranchFamily::Bending)
            .map_or(&[], |b| b.points.as_slice())
    }
}

/// How many stages [`run`] reports to its `progress` (the band's only when it is drawn).
pub const STAGES: u64 = 8;

/// Folds of the pipeline's prediction error (fewer cases: leave one case out).
pub const PREDICTION_FOLDS: usize = 5;

/// The harmonics of one manifest row's loop file, extracted with `base` and the row's motion
/// (checked against the file's alpha column) and its `k` (checked against a time history's
/// measured frequency, and then the record's `k`). A missing loop file is named by the
/// manifest row that lists it.
pub fn loop_harmonics_of(
    spec: &LoopSpec,
    base: &ExtractionSettings,
) -> Result<crate::signal::extract::LoopHarmonics> {
    let settings = ExtractionSettings {
        alpha0_rad: Some(spec.alpha0_rad),
        alphav_rad: Some(spec.alphav_rad),
        semichord_m: spec.semichord_m,
        speed_mps: spec.speed_mps,
        ..base.clone()
    };
    if let Err(e) = std::fs::metadata(&spec.file) {
        return Err(Error::Data {
            path: spec.manifest.clone(),
            line: spec.line,
            column: Some("file".into()),
            message: format!("{}: {e}", spec.file.display()),
        });
    }
    let mut h = extract_harmonics(&spec.file, &settings)?;
    if let Some(k) = spec.reduced_frequency {
        h.check_reduced_frequency(k)?;
        h.reduced_frequency = Some(k);
    }
    Ok(h)
}

/// The C_L and C_M harmonics of one manifest row's loop file as fit cases: extracted with the
/// row's motion (checked against the file's alpha column), its `k` (checked against a time
/// history's measured frequency) or the one the time history gives. A missing loop file is
/// named by the manifest row that lists it.
pub fn fit_cases_of(spec: &LoopSpec) -> Result<Vec<FitCase>> {
    let h = loop_harmonics_of(spec, &ExtractionSettings::default())?;
    let osc = spec.motion(h.reduced_frequency)?;
    Ok(h.coefficients
        .iter()
        .filter_map(|c| {
            crate::signal::Coefficient::parse(&c.name)
                .filter(|k| k.is_fitted())
                .map(|k| (k, c))
        })
        .map(|(coefficient, c)| FitCase {
            label: spec.case.clone(),
            coefficient,
            motion: osc,
            harmonics: c.series.to_harmonic_set(),
            line: spec.line,
            loop_floor: Some(c.rms_residual),
            loop_range: Some(c.range),
            flow: crate::signal::extract::FlowConditions {
                mach: spec.mach.or(h.flow.mach),
                reynolds: spec.reynolds.or(h.flow.reynolds),
                speed_mps: h.flow.speed_mps,
            },
        })
        .collect())
}

/// The fit cases of a file that is either a manifest (a `file` column: its loops are read and
/// their harmonics extracted) or a harmonics table (a `c0` column, as `stallfit harmonics`
/// writes it).
pub fn cases_from_file(path: &Path) -> Result<Vec<FitCase>> {
    let text = crate::error::read_text(path)?;
    let (_, headers) = crate::error::csv_with_header(&text, path)?;
    let has = |n: &str| headers.iter().any(|h| h == n);
    if has("c0") {
        crate::fit::cases::parse_fit_cases(&text, path)
    } else if has("file") {
        let specs = parse_manifest(&text, path)?;
        let mut cases = Vec::new();
        for spec in &specs {
            cases.extend(fit_cases_of(spec)?);
        }
        Ok(cases)
    } else {
        Err(Error::Data {
            path: path.to_path_buf(),
            line: 1,
            column: None,
            message: format!(
                "neither a manifest (a `file` column) nor a harmonics table (a `c0` column); the header has: {}",
                headers.join(", ")
            ),
        })
    }
}

/// Harmonics of every loop of the manifests, as fit cases, with the input files hashed.
fn harmonics_of(
    specs: &[LoopSpec],
    label: &dyn Fn(&Path) -> String,
) -> Result<(Vec<FitCase>, Vec<InputFile>)> {
    let mut cases = Vec::new();
    let mut inputs: Vec<InputFile> = Vec::new();
    for spec in specs {
        cases.extend(fit_cases_of(spec)?);
        let bytes = std::fs::read(&spec.file).map_err(|source| Error::Io {
            path: spec.file.clone(),
            source,
        })?;
        if !inputs.iter().any(|i| i.path == label(&spec.file)) {
            inputs.push(InputFile::new(&label(&spec.file), &bytes));
        }
    }
    Ok((cases, inputs))
}

/// The measured points of every case against α (a phase history without an α column takes
/// `α0 + αv sin φ`; time histories without α are left out), thinned to at most 2000 points.
fn measured_loops(specs: &[LoopSpec], cases: &[FitCase]) -> Result<Vec<MeasuredLoop>> {
    let mut out: Vec<MeasuredLoop> = Vec::new();
    for spec in specs {
        // A loop none of whose coefficients was fitted has no motion to draw its model at.
        let Some(motion) = cases
            .iter()
            .find(|c| c.label == spec.case)
            .map(|c| c.motion)
        else {
            continue;
        };
        let i = match out.iter().position(|m| m.case == spec.case) {
            Some(i) => i,
            None => {
                out.push(MeasuredLoop {
                    case: spec.case.clone(),
                    motion,
                    cl: Vec::new(),
                    cm: Vec::new(),
                });
                out.len() - 1
            }
        };
        let mut reader = LoopReader::open(&spec.file, &[])?;
        let kind = reader.columns().abscissa;
        let names = reader.columns().coefficient_names();
        let mut s = Sample::default();
        let mut points: Vec<(f64, Vec<f64>)> = Vec::new();
        while reader.next_sample(&mut s)? {
            let alpha = if s.alpha.is_finite() {
                s.alpha.to_degrees()
            } else if kind == Abscissa::Phase {
                (spec.alpha0_rad + spec.alphav_rad * s.abscissa.sin()).to_degrees()
            } else {
                continue;
            };
            points.push((alpha, s.values.clone()));
        }
        let every = points.len().div_ceil(2000).max(1);
        for (alpha, values) in points.iter().step_by(every) {
            for (name, v) in names.iter().zip(values) {
                match crate::signal::Coefficient::parse(name) {
                    Some(crate::signal::Coefficient::Cl) => out[i].cl.push((*alpha, *v)),
                    Some(crate::signal::Coefficient::Cm) => out[i].cm.push((*alpha, *v)),
                    _ => {}
                }
            }
        }
    }
    Ok(out)
}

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

/// The loops the manifests list (a manifest given twice is read once) and the manifests as
/// input files (labelled as the settings say).
fn read_manifests(
    manifests: &[PathBuf],
    settings: &PipelineSettings,
) -> Result<(Vec<LoopSpec>, Vec<InputFile>)> {
    let mut seen = Vec::new();
    let mut specs = Vec::new();
    let mut inputs = Vec::new();
    for m in manifests {
        // The same manifest given twice is read once.
        let id = crate::report::folder::resolved(m);
        if seen.contains(&id) {
            continue;
        }
        seen.push(id);
        specs.extend(read_manifest(m)?);
        inputs.push(InputFile::new(
            &settings.label(m),
            crate::error::read_text(m)?.as_bytes(),
        ));
    }
    Ok((specs, inputs))
}

impl PipelineSettings {
    /// How a path is named in the report: relative to the built-in data when relabelled.
    fn label(&self, p: &Path) -> String {
        match &self.relabel {
            Some((dir, name)) => match p.strip_prefix(dir) {
                Ok(rest) => format!("{name}/{} (built in)", rest.display()),
                Err(_) => p.display().to_string(),
            },
            None => p.display().to_string(),
        }
    }
}

/// Runs every stage of the pipeline on the loops of `manifests` and returns the results,
/// writing nothing (`progress` hears of every stage); [`run`] writes them as a report
/// folder.
pub fn compute(
    manifests: &[PathBuf],
    settings: &PipelineSettings,
    progress: &mut dyn FnMut(&str),
) -> Result<PipelineReport> {
    settings.validate()?;
    let (specs, inputs) = read_manifests(manifests, settings)?;
    compute_loops(&specs, inputs, settings, progress)
}

/// [`compute`] on the loops already read from the manifests (`inputs`: the manifests).
fn compute_loops(
    specs: &[LoopSpec],
    mut inputs: Vec<InputFile>,
    settings: &PipelineSettings,
    progress: &mut dyn FnMut(&str),
) -> Result<PipelineReport> {
    progress("reading the loops and extracting their harmonics");
    let label = |p: &Path| settings.label(p);
    let (cases, loop_inputs) = harmonics_of(specs, &label)?;
    let loop_files = loop_inputs.len();
    inputs.extend(loop_inputs);

    progress("fitting the ONERA model");
    let polar = match &settings.polar {
        Some(p) => {
            let bytes = std::fs::read(p).map_err(|source| Error::Io {
                path: p.clone(),
                source,
            })?;
            inputs.push(InputFile::new(&label(p), &bytes));
            Some(read_polar(p)?)
        }
        None => None,
    };
    // With a polar the static curve is the polar's unless the settings ask for it refitted
    // (the rule lives in `refit`, the same for `stallfit fit`).
    let fit_settings = &settings.fit;
    let fitted = refit(&settings.prior, &cases, polar.as_ref(), fit_settings)?
        .with_provenance(&settings.fit_name, &inputs)?;
    // A failed fit goes no further unless accepted: flutter numbers from it would be numbers
    // nobody should believe.
    let failed: Vec<String> = [&fitted.lift, &fitted.moment, &fitted.normal]
        .into_iter()
        .flatten()
        .filter_map(|f| match f.verdict() {
            crate::fit::dynamic::FitVerdict::Failed(r) => {
                Some(format!("{}: {}", f.coefficient, r.join("; ")))
            }
            _ => None,
        })
        .collect();
    if !failed.is_empty() && !settings.accept_failed_fit {
        return Err(Error::FitFailed {
            reasons: failed.join("; "),
        });
    }
    let model = fitted.table.model();

    progress("predicting each case from a fit without it (K-fold)");
    let labels = {
        let mut l: Vec<&str> = cases.iter().map(|c| c.label.as_str()).collect();
        l.sort_unstable();
        l.dedup();
        l.len()
    };
    let mut notes = Vec::new();
    let validation = if labels >= 3 {
        // Around the fit just made: only the folds are refitted.
        Some(crate::fit::validate::validate_with(
            &fitted,
            &settings.prior,
            &cases,
            polar.as_ref(),
            fit_settings,
            &crate::fit::validate::Split::Folds(PREDICTION_FOLDS.min(labels)),
            None,
        )?)
    } else {
        notes.push(format!(
            "prediction error: {labels} case(s); at least three are needed to hold one out"
        ));
        None
    };
    let measured_loops = measured_loops(specs, &cases)?;

    progress("linear flutter and divergence");
    let wing = &settings.wing;
    let linear = crate::flutter::table1_rows(wing, model, false)?;

    progress("limit-cycle branches, the flutter boundary and their stability");
    let branch_settings = BranchSettings::default();
    let study = study(
        wing,
        model,
        &settings.grids,
        &branch_settings,
        &FloquetSettings::default(),
    )?;
    for (r, e) in &study.failures {
        notes.push(format!("branch at root angle {} deg: {e}", r.to_degrees()));
    }
    for b in &study.branches {
        if let Some(end) = &b.end {
            notes.push(format!(
                "branch at root angle {} deg: {end}",
                b.root_angle_rad.to_degrees()
            ));
        }
    }
    for b in &study.boundaries {
        for (r, e) in &b.failed {
            notes.push(format!(
                "{} boundary at {:.2} deg: {e}",
                b.family.name(),
                r.to_degrees()
            ));
        }
    }
    let angles: Vec<f64> = settings
        .grids
        .boundary_root_angles_deg
        .iter()
        .map(|d| d.to_radians())
        .collect();
    // The band: the boundary of parameter sets drawn from the fit's covariance.
    let draws = if settings.band_samples > 0
        && crate::fit::uncertainty::covariance_refusal(&fitted.table).is_none()
        && !crate::fit::uncertainty::parameter_gaussians(&fitted.table)?.is_empty()
    {
        progress("the boundary's band");
        crate::fit::uncertainty::draw_fit_tables(
            &fitted.table,
            settings.band_samples,
            settings.band_seed,
        )?
        .iter()
        .map(|t| t.model())
        .collect()
    } else {
        Vec::new()
    };
    let mut bands = Vec::new();
    if !draws.is_empty() {
        // The torsion family's band (the bending family's, drawn by `flutter boundary
        // --family bending --samples N`, is left out of the report to keep its run short).
        bands.push((
            BranchFamily::Torsion,
            crate::flutter::branches::boundary_band(
                wing,
                &draws,
                &angles,
                settings.grids.boundary_amplitude_deg.to_radians(),
                BranchFamily::Torsion,
                &branch_settings,
            ),
        ));
    }
    let mut extrapolation = Vec::new();
    for l in linear
        .iter()
        .filter(|l| l.method == crate::flutter::linear::LinearMethod::Hbm)
    {
        extrapolation.extend(crate::flutter::outside_fitted_range(
            &fitted.table,
            wing,
            "linear flutter (hbm, the fitted model)",
            &[(l.flutter.speed_mps, l.flutter.frequency_hz)],
        ));
    }
    for (name, family) in [
        ("torsion boundary", BranchFamily::Torsion),
        ("bending boundary", BranchFamily::Bending),
    ] {
        let solutions: Vec<(f64, f64)> = study
            .boundary(family)
            .map_or(&[][..], |b| b.points.as_slice())
            .iter()
            .map(|p| (p.cycle.point.speed_mps, p.cycle.point.frequency_hz))
            .collect();
        extrapolation.extend(crate::flutter::outside_fitted_range(
            &fitted.table,
            wing,
            name,
            &solutions,
        ));
    }
    Ok(PipelineReport {
        cases,
        refit: fitted,
        linear,
        study,
        band_samples: draws.len(),
        bands,
        validation,
        measured_loops,
        notes,
        failed_fit: (!failed.is_empty()).then(|| failed.join("; ")),
        extrapolation,
        inputs,
        loop_files,
        files: Vec::new(),
        stale_staging_removed: Vec::new(),
    })
}

/// Writes the tables and figures of `report` into the staged report folder.
fn write_report(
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
    // A root angle where a family found no cycle is a row with the reason.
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
        stage.table(
            "boundary",
            &report::tables::with_missing_angles(
                report::tables::boundary_table(&both),
                &[],
                &missing,
            ),
        )?;
    } else {
        // Each family's rows with its band where it has one.
        let mut band_rows = Vec::new();
        let mut notes = Vec::new();
        for (family, points) in [
            (BranchFamily::Torsion, boundary),
            (BranchFamily::Bending, bending_boundary),
        ] {
            match report.bands.iter().find(|(f, _)| *f == family) {
                Some((_, band)) => {
                    band_rows.extend(crate::flutter::branches::bands_for(points, band));
                    notes.extend(crate::flutter::branches::other_families(points, band));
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
        stage.write("figures/boundary_band.svg", svg.as_bytes())?;
    }
    for (name, svg) in report::figures::figures_10_to_12(study, &report.linear)? {
        stage.write(&format!("figures/{name}"), svg.as_bytes())?;
    }
    Ok(())
}

/// Runs the pipeline on the loops of `manifests` ([`compute`]) and writes the report folder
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
