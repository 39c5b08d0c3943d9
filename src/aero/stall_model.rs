//! A fit file of either model family: ONERA (no `model` key, every file before the second
//! family) or Beddoes-Leishman (`model = "beddoes-leishman"`).

use super::beddoes_leishman::{BlFit, MODEL_TAG};
use super::FitTable;
use crate::error::{Error, Result};
use std::path::Path;

/// A fit file of either model family.
#[derive(Debug, Clone, PartialEq)]
pub enum StallModelFit {
    /// The ONERA equations (thesis).
    Onera(Box<FitTable>),
    /// The Beddoes-Leishman equations of dos Santos and Marques (2021).
    BeddoesLeishman(Box<BlFit>),
}

impl StallModelFit {
    /// Parses a fit file's text of either family; `origin` names it in errors.
    pub fn from_toml_str(text: &str, origin: &Path) -> Result<Self> {
        let table: toml::Table = crate::error::parse_toml(text, origin)?;
        match table.get("model") {
            None => FitTable::from_toml_str(text, origin).map(|f| Self::Onera(Box::new(f))),
            Some(toml::Value::String(tag)) if tag == MODEL_TAG => {
                BlFit::from_toml_str(text, origin).map(|f| Self::BeddoesLeishman(Box::new(f)))
            }
            Some(other) => Err(Error::Toml {
                path: origin.to_path_buf(),
                message: format!(
                    "key `model` = {other}: this build knows \"{MODEL_TAG}\" (and ONERA fit files, which have no `model` key)"
                ),
            }),
        }
    }

    /// Reads a fit file of either family.
    pub fn from_path(path: &Path) -> Result<Self> {
        Self::from_toml_str(&crate::error::read_text(path)?, path)
    }

    /// The fit's name.
    pub fn name(&self) -> &str {
        match self {
            Self::Onera(f) => &f.name,
            Self::BeddoesLeishman(f) => &f.name,
        }
    }

    /// The model family's name as the command line spells it.
    pub fn family(&self) -> &'static str {
        match self {
            Self::Onera(_) => "onera",
            Self::BeddoesLeishman(_) => MODEL_TAG,
        }
    }

    /// The ONERA fit, or an error for a Beddoes-Leishman one (for the commands that have
    /// only the ONERA path so far).
    pub fn into_onera(self) -> Result<FitTable> {
        match self {
            Self::Onera(f) => Ok(*f),
            Self::BeddoesLeishman(f) => Err(Error::InvalidParameter {
                name: "fit".into(),
                value: None,
                reason: format!(
                    "`{}` is a Beddoes-Leishman fit; this command takes ONERA fits only so far (Beddoes-Leishman fits go to `model`, `synth`, `tables 7` and `validate`)",
                    f.name
                ),
            }),
        }
    }
}
