//! Beddoes-Leishman fit files: the model tag, the variant, provenance, and every parameter
//! either one number or a column against Mach number, evaluated at a Mach number by the
//! not-a-knot spline the authors' `interp1(..., 'spline')` is.
//!
//! ```toml
//! schema_version = 1
//! name = "naca0012-bl-dsm2021"
//! model = "beddoes-leishman"
//! variant = "dos-santos-marques-2021"
//!
//! [provenance]
//! source = "..."
//! method = "as published"
//! tool_version = "stallfit 0.1.0"
//!
//! [parameters]
//! mach = [0.035, 0.072, 0.110]
//! alpha_ss_deg = [11.9, 13.5, 15.0]
//! fb = 0.7
//! ```
//!
//! Angles are in degrees with `_deg` in the key, the normal-force slope per degree
//! (`c_n_alpha_per_deg`); the time constants `ta`, `tf0`, `tvl` in
//! semichords; every other parameter as [`BlParameters`] documents it.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

use super::equations::BeddoesLeishman;
use super::parameters::{BlParameters, Unit};
use crate::aero::Provenance;
use crate::error::{invalid, Error, Result};
use crate::numeric::spline::NotAKnotSpline;

/// The `model` key of a Beddoes-Leishman fit file.
pub const MODEL_TAG: &str = "beddoes-leishman";
/// The one variant implemented.
pub const VARIANT_DSM2021: &str = "dos-santos-marques-2021";
/// The newest schema version of Beddoes-Leishman fit files this build reads.
pub const BL_SCHEMA_VERSION: u32 = 1;
/// The published NACA 0012 set of dos Santos and Marques (2021) against Mach number, as
/// shipped in `fits/naca0012-bl-dsm2021.toml`.
pub const DSM2021_NACA0012: &str = include_str!("../../../fits/naca0012-bl-dsm2021.toml");

/// One parameter of a fit file: a number, or a column of values at the file's Mach numbers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Column {
    /// The same at every Mach number.
    Constant(f64),
    /// One value at each of the file's Mach numbers.
    ByMach(Vec<f64>),
}

/// The parameters of a fit file (`[parameters]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParameterTable {
    /// The Mach numbers of the columns, increasing.
    pub mach: Vec<f64>,
    /// Every parameter by its file key (`alpha_ss_deg`, `fb`, ...).
    #[serde(flatten)]
    pub columns: BTreeMap<String, Column>,
}

/// A Beddoes-Leishman fit file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BlFit {
    /// File format version ([`BL_SCHEMA_VERSION`]).
    pub schema_version: u32,
    /// Short name of the fit.
    pub name: String,
    /// The model family, [`MODEL_TAG`].
    pub model: String,
    /// The variant of the equations, [`VARIANT_DSM2021`].
    pub variant: String,
    /// Where the numbers come from.
    pub provenance: Provenance,
    /// The parameters.
    pub parameters: ParameterTable,
}

/// The file key of a parameter: its name, with `_deg` for an angle.
pub fn file_key(name: &str, unit: Unit) -> String {
    match unit {
        Unit::Angle => format!("{name}_deg"),
        Unit::PerAngle => format!("{name}_per_deg"),
        Unit::Plain => name.to_string(),
    }
}

impl BlFit {
    /// Parses and validates a fit file's text; `origin` names it in errors.
    pub fn from_toml_str(text: &str, origin: &Path) -> Result<Self> {
        let fit: BlFit = crate::error::parse_toml(text, origin)?;
        fit.validate()
            .map_err(|e| crate::error::in_fit_file(e, origin))?;
        Ok(fit)
    }

    /// The published NACA 0012 set of dos Santos and Marques (2021).
    pub fn dsm2021_naca0012() -> Self {
        Self::from_toml_str(DSM2021_NACA0012, Path::new("fits/naca0012-bl-dsm2021.toml"))
            .expect("the shipped Beddoes-Leishman fit file is valid")
    }

    /// The fit file as TOML text.
    pub fn to_toml_string(&self) -> String {
        toml::to_string(self).expect("a fit file serializes")
    }

    /// The Mach span of the columns `[first, last]`.
    pub fn mach_span(&self) -> [f64; 2] {
        let m = &self.parameters.mach;
        [m[0], m[m.len() - 1]]
    }

    /// Checks the tag, the variant, the keys, the columns' lengths and the parameters at
    /// every Mach number of the file.
    pub fn validate(&self) -> Result<()> {
        if !(1..=BL_SCHEMA_VERSION).contains(&self.schema_version) {
            return Err(invalid(
                "schema_version",
                self.schema_version as f64,
                &format!(
                    "this build reads Beddoes-Leishman schema version 1 to {BL_SCHEMA_VERSION}"
                ),
            ));
        }
        if self.model != MODEL_TAG {
            return Err(bad_key("model", &format!("must be \"{MODEL_TAG}\"")));
        }
        if self.variant != VARIANT_DSM2021 {
            return Err(bad_key(
                "variant",
                &format!("this build implements \"{VARIANT_DSM2021}\" only"),
            ));
        }
        let mach = &self.parameters.mach;
        if mach.is_empty() {
            return Err(bad_key("parameters.mach", "needs at least one Mach number"));
        }
        for (i, w) in mach.windows(2).enumerate() {
            if w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater) {
                return Err(invalid(
                    &format!("parameters.mach[{}]", i + 1),
                    w[1],
                    "Mach numbers must increase",
                ));
            }
        }
        if let Some(&m) = mach.iter().find(|&&m| !(m > 0.0 && m < 1.0)) {
            return Err(invalid("parameters.mach", m, "must be between 0 and 1"));
        }
        let known: Vec<String> = BlParameters::NAMES
            .iter()
            .map(|&(n, u)| file_key(n, u))
            .collect();
        for (key, column) in &self.parameters.columns {
            if !known.contains(key) {
                return Err(bad_key(
                    &format!("parameters.{key}"),
                    "is not a parameter of the model",
                ));
            }
            if let Column::ByMach(v) = column {
                if v.len() != mach.len() {
                    return Err(bad_key(
                        &format!("parameters.{key}"),
                        &format!("has {} values for {} Mach numbers", v.len(), mach.len()),
                    ));
                }
            }
        }
        if let Some(key) = known
            .iter()
            .find(|k| !self.parameters.columns.contains_key(*k))
        {
            return Err(bad_key(&format!("parameters.{key}"), "is missing"));
        }
        for &m in mach {
            self.parameters_at(m).validate()?;
        }
        Ok(())
    }

    /// The parameters at Mach number `mach`: each column by the not-a-knot spline through
    /// the file's Mach numbers, with `mach` held to the file's span first (as dos Santos and
    /// Marques bound theirs to 0.035-0.30).
    pub fn parameters_at(&self, mach: f64) -> BlParameters {
        let t = &self.parameters;
        let [lo, hi] = self.mach_span();
        let at = mach.clamp(lo, hi);
        let mut p = BlParameters::default();
        for &(name, unit) in BlParameters::NAMES {
            let value = match &t.columns[&file_key(name, unit)] {
                Column::Constant(v) => *v,
                Column::ByMach(v) if v.len() == 1 => v[0],
                Column::ByMach(v) => NotAKnotSpline::new(&t.mach, v)
                    .map(|s| s.value(at))
                    .unwrap_or(f64::NAN),
            };
            p.set(name, unit.from_file(value));
        }
        p
    }

    /// The model at Mach number `mach` (its parameters as [`Self::parameters_at`], its
    /// indicial constants at `mach` itself).
    pub fn model_at(&self, mach: f64) -> Result<BeddoesLeishman> {
        BeddoesLeishman::new(self.parameters_at(mach), mach)
    }

    /// A warning when `mach` lies outside the file's Mach span, where the parameters are
    /// held at the nearer end.
    pub fn mach_warning(&self, mach: f64) -> Option<String> {
        let [lo, hi] = self.mach_span();
        (mach < lo - 1e-9 || mach > hi + 1e-9).then(|| {
            format!(
                "M {mach:.3} is outside the fit `{}`'s Mach span {lo:.3}-{hi:.3}: its parameters are held at M {:.3}",
                self.name,
                mach.clamp(lo, hi)
            )
        })
    }
}

fn bad_key(name: &str, reason: &str) -> Error {
    Error::InvalidParameter {
        name: name.to_string(),
        value: None,
        reason: reason.to_string(),
    }
}
