//! A refit's provenance: the input files with their SHA-256, the span of the data, and the
//! fit file's `provenance.details` (settings, the polar's static fit, each section's fit, the
//! hinge counts tried).

use super::cases::FitCase;
use super::dynamic::{DynamicFit, DynamicFitSettings};
use super::refit::Refit;
use super::static_fit::StaticFit;
use crate::aero::{FitTable, MomentR, RMode};
use crate::error::Result;
use sha2::{Digest, Sha256};

/// An input file named in the provenance, with its SHA-256.
#[derive(Debug, Clone, PartialEq)]
pub struct InputFile {
    /// Path as given.
    pub path: String,
    /// Hex SHA-256 of its bytes.
    pub sha256: String,
}

impl InputFile {
    /// Names `path` and hashes `bytes`.
    pub fn new(path: &str, bytes: &[u8]) -> Self {
        let digest = Sha256::digest(bytes);
        Self {
            path: path.to_string(),
            sha256: digest.iter().map(|b| format!("{b:02x}")).collect(),
        }
    }

    /// Reads the file at `path` and hashes it, naming it `label`.
    pub fn read(path: &std::path::Path, label: &str) -> Result<Self> {
        let bytes = std::fs::read(path).map_err(|source| crate::error::Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Ok(Self::new(label, &bytes))
    }

    /// The fit file's record of it (`path`, `sha256`).
    pub(crate) fn to_toml(&self) -> toml::Value {
        let mut t = toml::Table::new();
        t.insert("path".into(), self.path.clone().into());
        t.insert("sha256".into(), self.sha256.clone().into());
        t.into()
    }
}

/// The span of the cases' conditions (Mach and Reynolds numbers only where every case has
/// them).
pub fn data_range(cases: &[FitCase]) -> Option<crate::aero::DataRange> {
    if cases.is_empty() {
        return None;
    }
    let span = |v: Vec<f64>| -> [f64; 2] {
        v.iter()
            .fold([f64::INFINITY, f64::NEG_INFINITY], |[lo, hi], x| {
                [lo.min(*x), hi.max(*x)]
            })
    };
    let all = |f: &dyn Fn(&FitCase) -> Option<f64>| -> Option<[f64; 2]> {
        let v: Option<Vec<f64>> = cases.iter().map(f).collect();
        v.map(span)
    };
    Some(crate::aero::DataRange {
        reduced_frequency: span(cases.iter().map(|c| c.motion.reduced_frequency).collect()),
        max_angle_deg: span(
            cases
                .iter()
                .map(|c| (c.motion.alpha0_rad + c.motion.alphav_rad).to_degrees())
                .collect(),
        ),
        mach: all(&|c| c.flow.mach),
        reynolds: all(&|c| c.flow.reynolds),
        mean_angle_deg: Some(span(
            cases
                .iter()
                .map(|c| c.motion.alpha0_rad.to_degrees())
                .collect(),
        )),
        amplitude_deg: Some(span(
            cases
                .iter()
                .map(|c| c.motion.alphav_rad.to_degrees())
                .collect(),
        )),
    })
}

/// Hinge counts tried, as a TOML array of `{hinges, bic, rms}` (absent where not known).
fn trials_toml(trials: &[super::hinges::HingeTrial]) -> toml::Value {
    trials
        .iter()
        .map(|h| {
            let mut e = toml::Table::new();
            e.insert("hinges".into(), (h.hinges as i64).into());
            if let Some(b) = h.bic {
                e.insert("bic".into(), b.into());
            }
            if h.rms.is_finite() {
                e.insert("rms".into(), h.rms.into());
            }
            toml::Value::from(e)
        })
        .collect::<Vec<_>>()
        .into()
}

fn fit_details(f: &DynamicFit) -> toml::Table {
    let mut t = toml::Table::new();
    let mut params = toml::Table::new();
    for p in &f.parameters {
        let mut e = toml::Table::new();
        e.insert("value".into(), p.value.into());
        e.insert("free".into(), p.free.into());
        if p.free {
            e.insert("standard_error".into(), p.standard_error.into());
            e.insert(
                "relative_standard_error".into(),
                p.relative_standard_error.into(),
            );
            e.insert("identified".into(), p.identified.into());
            e.insert("status".into(), p.status.name().into());
        }
        params.insert(p.name.clone(), e.into());
    }
    t.insert("parameters".into(), params.into());
    let verdict = f.verdict();
    t.insert("verdict".into(), verdict.name().into());
    if !verdict.reasons().is_empty() {
        t.insert("verdict_reasons".into(), verdict.reasons().to_vec().into());
    }
    t.insert("condition_number".into(), f.condition_number.into());
    t.insert("rms_residual_before".into(), f.rms_before.into());
    t.insert("rms_residual_after".into(), f.rms_after.into());
    t.insert("stopping_reason".into(), f.stopping_reason.name().into());
    t.insert("iterations".into(), (f.iterations as i64).into());
    t.insert("starts_run".into(), (f.starts.0 as i64).into());
    t.insert("starts_reaching_best".into(), (f.starts.1 as i64).into());
    if f.failed_starts > 0 {
        t.insert("starts_failed".into(), (f.failed_starts as i64).into());
    }
    if let Some(e) = f.prior_harmonic_error {
        t.insert("prior_harmonic_error".into(), e.into());
    }
    let free: Vec<toml::Value> = f.free.iter().map(|p| p.name().into()).collect();
    t.insert("correlation_order".into(), free.into());
    let corr: Vec<toml::Value> = f
        .correlation
        .iter()
        .map(|row| toml::Value::Array(row.iter().map(|x| (*x).into()).collect()))
        .collect();
    t.insert("correlation".into(), corr.into());
    let mut res = toml::Table::new();
    for c in &f.residuals {
        let mut e = toml::Table::new();
        e.insert(
            "before".into(),
            c.before
                .to_array()
                .iter()
                .map(|x| toml::Value::from(*x))
                .collect::<Vec<_>>()
                .into(),
        );
        e.insert(
            "after".into(),
            c.after
                .to_array()
                .iter()
                .map(|x| toml::Value::from(*x))
                .collect::<Vec<_>>()
                .into(),
        );
        res.insert(c.label.clone(), e.into());
    }
    t.insert("residuals_c0_s1_c1_s2_c2".into(), res.into());
    t
}

/// The fit file's `provenance.details`: the settings, the polar's static fit, each section's
/// fit and the lift's hinge counts tried (`fits` are lift, moment and normal force).
pub(super) fn refit_details(
    table: &FitTable,
    prior: &FitTable,
    settings: &DynamicFitSettings,
    static_lift: Option<&StaticFit>,
    fits: [Option<&DynamicFit>; 3],
    lift_hinges: &[super::hinges::HingeTrial],
) -> toml::Table {
    let [lift, moment, normal] = fits;
    let mut details = toml::Table::new();
    // The input files are recorded by `Refit::with_provenance`.
    details.insert("inputs".into(), toml::Value::Array(Vec::new()));
    details.insert("settings".into(), settings_details(settings, prior).into());
    if let Some(f) = static_lift {
        details.insert("static_lift".into(), static_lift_details(f).into());
    }
    if let Some(f) = lift {
        details.insert("lift".into(), fit_details(f).into());
    }
    if !lift_hinges.is_empty() {
        let mut t = toml::Table::new();
        t.insert(
            "criterion".into(),
            match settings.r_mode {
                RMode::Frozen => "BIC = n ln(SSR/n) + p ln n on the harmonic residuals",
                RMode::Instantaneous => {
                    "BIC = n ln(SSR/n) + p ln n on the harmonic residuals of the frozen model \
                     (r at the cycle-mean deviation); the chosen count refitted with r at the \
                     instantaneous deviation"
                }
            }
            .into(),
        );
        t.insert(
            "chosen".into(),
            (table.lift.further_break_points.len() as i64 + 1).into(),
        );
        t.insert("tried".into(), trials_toml(lift_hinges));
        details.insert("lift_hinges".into(), t.into());
    }
    if let Some(f) = moment {
        let mut t = fit_details(f);
        t.insert(
            "r_values".into(),
            match table.moment.r_parabolas {
                MomentR::SameAsLift => {
                    "the lift's (Appendix B): the data do not determine the moment's own"
                }
                MomentR::Own(_) => "the moment's own: they lower the BIC against the lift's",
            }
            .into(),
        );
        details.insert("moment".into(), t.into());
    }
    if let Some(f) = normal {
        details.insert("normal".into(), fit_details(f).into());
    }
    details
}

/// The fit settings as the fit file records them.
fn settings_details(settings: &DynamicFitSettings, prior: &FitTable) -> toml::Table {
    let list = |v: Vec<toml::Value>| toml::Value::from(v);
    let mut set = toml::Table::new();
    set.insert(
        "free".into(),
        list(settings.free.iter().map(|p| p.name().into()).collect()),
    );
    set.insert(
        "harmonic_weights".into(),
        list(
            settings
                .harmonic_weights
                .iter()
                .map(|w| (*w).into())
                .collect(),
        ),
    );
    set.insert(
        "regularization".into(),
        list(
            settings
                .regularization
                .iter()
                .map(|(p, l)| format!("{}={l}", p.name()).into())
                .collect(),
        ),
    );
    set.insert("starts".into(), (settings.starts as i64).into());
    set.insert("seed".into(), (settings.seed as i64).into());
    set.insert("prior".into(), prior.name.clone().into());
    set
}

/// The polar's static fit of the lift as the fit file records it.
fn static_lift_details(f: &StaticFit) -> toml::Table {
    let mut t = toml::Table::new();
    t.insert("points".into(), (f.points as i64).into());
    t.insert("rms_residual".into(), f.rms_residual.into());
    t.insert(
        "standard_errors_a0_alpha1deg_b1".into(),
        f.standard_errors
            .iter()
            .map(|x| toml::Value::from(*x))
            .collect::<Vec<_>>()
            .into(),
    );
    t.insert(
        "hinge_criterion".into(),
        "BIC = n ln(SSR/n) + (2 + 2h) ln n on the polar's points, breaks at least 2 deg apart"
            .into(),
    );
    t.insert("hinges".into(), (f.curve.hinge_count() as i64).into());
    t.insert("hinges_tried".into(), trials_toml(&f.hinge_trials));
    t
}

impl Refit {
    /// Names the fitted table and records in its provenance the input files it was fitted
    /// from (their paths as its `source`, with their SHA-256 in its details); refuses a name
    /// the fit file cannot hold.
    pub fn with_provenance(mut self, name: &str, inputs: &[InputFile]) -> Result<Self> {
        let files: Vec<toml::Value> = inputs.iter().map(InputFile::to_toml).collect();
        let p = &mut self.table.provenance;
        p.source = inputs
            .iter()
            .map(|i| i.path.as_str())
            .collect::<Vec<_>>()
            .join(", ");
        if let Some(details) = p.details.as_mut() {
            details.insert("inputs".into(), files.into());
        }
        self.table.name = name.to_string();
        self.table.validate()?;
        Ok(self)
    }
}
