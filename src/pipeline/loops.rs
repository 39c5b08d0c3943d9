//! The loops the manifests list, read and turned into fit cases and measured loops.

use super::{parse_manifest, LoopSpec, PipelineSettings};
use crate::error::{Error, Result};
use crate::fit::cases::FitCase;
use crate::fit::refit::InputFile;
use crate::report::fit_figures::MeasuredLoop;
use crate::signal::extract::{extract_harmonics, ExtractionSettings};
use crate::signal::ingest::{Abscissa, LoopReader, Sample};
use std::path::{Path, PathBuf};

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
pub(super) fn harmonics_of(
    specs: &[LoopSpec],
    label: &dyn Fn(&Path) -> String,
) -> Result<(Vec<FitCase>, Vec<InputFile>)> {
    let mut cases = Vec::new();
    let mut inputs: Vec<InputFile> = Vec::new();
    for spec in specs {
        cases.extend(fit_cases_of(spec)?);
        let name = label(&spec.file);
        if !inputs.iter().any(|i| i.path == name) {
            inputs.push(InputFile::read(&spec.file, &name)?);
        }
    }
    Ok((cases, inputs))
}

/// The measured points of every case against α (a phase history without an α column takes
/// `α0 + αv sin φ`; time histories without α are left out), thinned to at most 2000 points.
pub(super) fn measured_loops(specs: &[LoopSpec], cases: &[FitCase]) -> Result<Vec<MeasuredLoop>> {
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

/// The loops the manifests list (a manifest given twice is read once) and the manifests as
/// input files (labelled as the settings say).
pub(super) fn read_manifests(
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
        // Read once: parsed, and hashed for the provenance.
        let text = crate::error::read_text(m)?;
        specs.extend(parse_manifest(&text, m)?);
        inputs.push(InputFile::new(&settings.label(m), text.as_bytes()));
    }
    Ok((specs, inputs))
}
