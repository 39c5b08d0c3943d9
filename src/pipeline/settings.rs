//! What the pipeline runs with.

use crate::aero::FitTable;
use crate::error::Result;
use crate::fit::dynamic::DynamicFitSettings;
use crate::flutter::study::StudyGrids;
use crate::structure::Wing;
use std::path::{Path, PathBuf};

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
    /// Both r modes fitted and the one of the lower K-fold prediction error kept, as `fit
    /// --r-mode auto` ([`crate::fit::r_mode_choice`]; `fit.r_mode` then unused): the default.
    /// `false`: the fit in `fit.r_mode`.
    pub choose_r_mode: bool,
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
    /// unpacked to a temporary folder ([`BundledLoops::folder`](super::BundledLoops::folder)) are
    /// `data/synthetic/NAME (built in)`.
    pub relabel: Option<(PathBuf, String)>,
    /// Run the flutter analyses on a fit whose verdict is `failed` (they then say so);
    /// without it the pipeline stops after the fit.
    pub accept_failed_fit: bool,
    /// How the study finds each cycle's stability (shooting by default).
    pub stability: crate::flutter::study::StudyStability,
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
            choose_r_mode: true,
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
            stability: Default::default(),
        }
    }
}

impl PipelineSettings {
    /// How a path is named in the report: relative to the built-in data when relabelled.
    pub(super) fn label(&self, p: &Path) -> String {
        match &self.relabel {
            Some((dir, name)) => match p.strip_prefix(dir) {
                Ok(rest) => format!("{name}/{} (built in)", rest.display()),
                Err(_) => p.display().to_string(),
            },
            None => p.display().to_string(),
        }
    }
}
