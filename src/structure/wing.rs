//! Wing definitions (TOML) and the quantities derived from them.

use super::modes::{bending_mode, torsion_mode, ModalIntegrals};
use crate::error::{finite, invalid, Error, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A uniform cantilevered wing with one bending and one torsion mode (thesis Table 4).
/// Per-length properties; the elastic axis and the centre of gravity at mid-chord unless a
/// static moment is given.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wing {
    /// File format version (1).
    pub schema_version: u32,
    /// Short name.
    pub name: String,
    /// Where the numbers come from.
    pub source: String,
    /// Semi-span `l`, metres.
    pub span_m: f64,
    /// Chord `c`, metres.
    pub chord_m: f64,
    /// Mass per unit length `M`, kg/m.
    pub mass_per_length_kg_m: f64,
    /// Torsional inertia per unit length about mid-chord `Iα`, kg·m²/m (= kg·m).
    pub torsional_inertia_per_length_kg_m: f64,
    /// Static moment per unit length `Sα` (positive for the centre of gravity aft), kg·m/m.
    #[serde(default)]
    pub static_moment_per_length_kg: f64,
    /// Bending stiffness per unit length `Kh`, N/m².
    pub bending_stiffness_n_m2: f64,
    /// Torsional stiffness per unit length `Kα`, N·m/rad per m (N/rad).
    pub torsional_stiffness_n_rad: f64,
    /// Air density `ρ`, kg/m³.
    pub air_density_kg_m3: f64,
    /// Span station of the stall evaluation, as a fraction of the span (0.75).
    pub stall_station: f64,
    /// `C_N` of Appendix F, cubic torsional stiffening (0: linear). The one cubic law of a
    /// wing: a wing with a torsion nonlinearity set in code must leave it 0.
    #[serde(default)]
    pub cubic_torsion_stiffness: f64,
    /// Bending mode value at the stall station, overriding the cantilever mode's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bending_mode_at_stall_station: Option<f64>,
    /// Torsion mode value at the stall station, overriding `sin(π x̄ / 2)`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torsion_mode_at_stall_station: Option<f64>,
    /// Speed of sound of the air, m/s, for the Mach number of a flutter speed
    /// ([`Wing::speed_of_sound`]; the standard sea-level 340.3 m/s when omitted).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_of_sound_mps: Option<f64>,
    /// Free-form remarks.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub notes: Option<String>,
    /// A general torsion nonlinearity `F_N` (Appendix F, eqs F.10-F.16), set in code; not
    /// read from or written to the wing file.
    #[serde(skip)]
    pub torsion_nonlinearity: super::NonlinearityHandle,
}

/// Speed of sound of the standard sea-level atmosphere (ISA, 15 °C), m/s.
pub const STANDARD_SPEED_OF_SOUND_MPS: f64 = 340.3;

/// The thesis wing (Table 4), as shipped in `data/wings/chen1993.toml`.
pub const CHEN1993_WING: &str = include_str!("../../data/wings/chen1993.toml");

/// The wing of the HARM7d1 listing (`data/wings/chen1993-harm7d1.toml`), built in.
pub const CHEN1993_HARM7D1_WING: &str = include_str!("../../data/wings/chen1993-harm7d1.toml");

impl Wing {
    /// Parses and validates a wing file's text; `origin` names it in errors.
    pub fn from_toml_str(text: &str, origin: &Path) -> Result<Self> {
        let wing: Wing = crate::error::parse_toml(text, origin)?;
        wing.validate().map_err(|e| Error::Toml {
            path: origin.to_path_buf(),
            message: e.to_string(),
        })?;
        Ok(wing)
    }

    /// Reads and validates a wing file.
    pub fn from_path(path: &Path) -> Result<Self> {
        Self::from_toml_str(&crate::error::read_text(path)?, path)
    }

    /// The thesis wing of Table 4 (`data/wings/chen1993.toml`, built in).
    pub fn chen1993() -> Self {
        Self::from_toml_str(CHEN1993_WING, Path::new("data/wings/chen1993.toml"))
            .expect("the bundled data/wings/chen1993.toml is valid")
    }

    /// The wing of the HARM7d1 listing (`data/wings/chen1993-harm7d1.toml`, built in).
    pub fn chen1993_harm7d1() -> Self {
        Self::from_toml_str(
            CHEN1993_HARM7D1_WING,
            Path::new("data/wings/chen1993-harm7d1.toml"),
        )
        .expect("the bundled data/wings/chen1993-harm7d1.toml is valid")
    }

    /// Whether this is the thesis wing of Table 4: the same structure, flow and stall
    /// station, whatever its name (the printed Table 1 values describe only this wing).
    pub fn is_chen1993(&self) -> bool {
        let thesis = Self::chen1993();
        let same = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1e-12);
        let key = |w: &Wing| {
            [
                w.span_m,
                w.chord_m,
                w.mass_per_length_kg_m,
                w.torsional_inertia_per_length_kg_m,
                w.static_moment_per_length_kg,
                w.bending_stiffness_n_m2,
                w.torsional_stiffness_n_rad,
                w.air_density_kg_m3,
                w.stall_station,
                w.cubic_torsion_stiffness,
            ]
        };
        key(self).iter().zip(key(&thesis)).all(|(&a, b)| same(a, b))
            && self.bending_mode_at_stall_station == thesis.bending_mode_at_stall_station
            && self.torsion_mode_at_stall_station == thesis.torsion_mode_at_stall_station
            && self.torsion_nonlinearity == thesis.torsion_nonlinearity
    }

    /// Checks that every property is finite and physical, naming the key at fault.
    pub fn validate(&self) -> Result<()> {
        if self.schema_version != 1 {
            return Err(invalid(
                "schema_version",
                self.schema_version as f64,
                "this build reads wing schema version 1",
            ));
        }
        for (key, v) in [
            ("span_m", self.span_m),
            ("chord_m", self.chord_m),
            ("mass_per_length_kg_m", self.mass_per_length_kg_m),
            (
                "torsional_inertia_per_length_kg_m",
                self.torsional_inertia_per_length_kg_m,
            ),
            ("bending_stiffness_n_m2", self.bending_stiffness_n_m2),
            ("torsional_stiffness_n_rad", self.torsional_stiffness_n_rad),
            ("air_density_kg_m3", self.air_density_kg_m3),
        ] {
            finite(key, v)?;
            if v <= 0.0 {
                return Err(invalid(key, v, "must be positive"));
            }
        }
        finite(
            "static_moment_per_length_kg",
            self.static_moment_per_length_kg,
        )?;
        finite("cubic_torsion_stiffness", self.cubic_torsion_stiffness)?;
        if self.cubic_torsion_stiffness != 0.0 && self.torsion_nonlinearity.get().is_some() {
            // Both would be added: one restoring law, given once.
            return Err(invalid(
                "cubic_torsion_stiffness",
                self.cubic_torsion_stiffness,
                "a wing with a torsion nonlinearity set in code takes its whole restoring law from it: set the cubic stiffness to 0 (or give the cubic as the nonlinearity, CubicTorsion)",
            ));
        }
        finite("stall_station", self.stall_station)?;
        if !(0.0..=1.0).contains(&self.stall_station) {
            return Err(invalid(
                "stall_station",
                self.stall_station,
                "must lie in [0, 1] (a fraction of the span)",
            ));
        }
        let m = self.mass_per_length_kg_m;
        if self.static_moment_per_length_kg.powi(2) >= m * self.torsional_inertia_per_length_kg_m {
            return Err(invalid(
                "static_moment_per_length_kg",
                self.static_moment_per_length_kg,
                "Sα² must be below M Iα (a positive-definite mass matrix)",
            ));
        }
        for (key, v) in [
            (
                "bending_mode_at_stall_station",
                self.bending_mode_at_stall_station,
            ),
            (
                "torsion_mode_at_stall_station",
                self.torsion_mode_at_stall_station,
            ),
        ] {
            if let Some(v) = v {
                finite(key, v)?;
            }
        }
        Ok(())
    }

    /// Speed of sound, m/s: the wing file's `speed_of_sound_mps`, else
    /// `STANDARD_SPEED_OF_SOUND_MPS`.
    pub fn speed_of_sound(&self) -> f64 {
        self.speed_of_sound_mps
            .unwrap_or(STANDARD_SPEED_OF_SOUND_MPS)
    }

    /// Semi-chord `b = c / 2`, metres.
    pub fn semichord_m(&self) -> f64 {
        0.5 * self.chord_m
    }

    /// Uncoupled bending frequency `ωh = sqrt(Kh / M)`, rad/s.
    pub fn bending_frequency_rad_s(&self) -> f64 {
        (self.bending_stiffness_n_m2 / self.mass_per_length_kg_m).sqrt()
    }

    /// Uncoupled torsion frequency `ωα = sqrt(Kα / Iα)`, rad/s.
    pub fn torsion_frequency_rad_s(&self) -> f64 {
        (self.torsional_stiffness_n_rad / self.torsional_inertia_per_length_kg_m).sqrt()
    }

    /// Mass ratio `μ = M / (π ρ b²)` (eq 3.105).
    pub fn mass_ratio(&self) -> f64 {
        let b = self.semichord_m();
        self.mass_per_length_kg_m / (std::f64::consts::PI * self.air_density_kg_m3 * b * b)
    }

    /// Radius of gyration over the semi-chord, `rα = sqrt(Iα / M) / b` (eq 3.106).
    pub fn radius_of_gyration(&self) -> f64 {
        (self.torsional_inertia_per_length_kg_m / self.mass_per_length_kg_m).sqrt()
            / self.semichord_m()
    }

    /// Frequency ratio `Ω = ωh / ωα`.
    pub fn frequency_ratio(&self) -> f64 {
        self.bending_frequency_rad_s() / self.torsion_frequency_rad_s()
    }

    /// The modal integrals of the cantilever modes (Table 3).
    pub fn modal_integrals(&self) -> ModalIntegrals {
        ModalIntegrals::cantilever()
    }

    /// Bending and torsion mode values `(φh, φα)` at the stall station (overrides first).
    pub fn modes_at_stall_station(&self) -> (f64, f64) {
        (
            self.bending_mode_at_stall_station
                .unwrap_or_else(|| bending_mode(self.stall_station)),
            self.torsion_mode_at_stall_station
                .unwrap_or_else(|| torsion_mode(self.stall_station)),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derived_quantities_match_table4() {
        // Table 4 prints ωh = 27.02 rad/s and ωα = 154.6 rad/s; b = 0.070 m.
        let w = Wing::chen1993();
        assert!((w.semichord_m() - 0.070).abs() < 1e-12);
        assert!((w.bending_frequency_rad_s() - 27.02).abs() < 0.02);
        assert!((w.torsion_frequency_rad_s() - 154.6).abs() < 0.2);
        // μ = 0.283 / (π 1.23 0.07²) = 14.946.
        assert!((w.mass_ratio() - 0.283 / (std::f64::consts::PI * 1.23 * 0.0049)).abs() < 1e-12);
    }

    #[test]
    fn non_physical_wings_are_refused_by_name() {
        for (from, to, key) in [
            (
                "mass_per_length_kg_m = 0.283",
                "mass_per_length_kg_m = 0",
                "mass_per_length_kg_m",
            ),
            ("chord_m = 0.140", "chord_m = -0.14", "chord_m"),
            (
                "torsional_stiffness_n_rad = 8.209",
                "torsional_stiffness_n_rad = nan",
                "torsional_stiffness_n_rad",
            ),
            (
                "stall_station = 0.75",
                "stall_station = 1.5",
                "stall_station",
            ),
            ("span_m = 0.559", "spam_m = 0.559", "spam_m"),
        ] {
            let text = CHEN1993_WING.replace(from, to);
            let e = Wing::from_toml_str(&text, Path::new("w.toml"))
                .unwrap_err()
                .to_string();
            assert!(e.contains(key) && e.contains("w.toml"), "{e}");
        }
    }
}
