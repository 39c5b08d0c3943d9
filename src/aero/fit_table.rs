//! Fit files: an ONERA parameter table in TOML with its provenance.
//!
//! ```toml
//! schema_version = 1
//! name = "chen1993-table5"
//!
//! [provenance]
//! source = "..."
//! method = "..."
//! tool_version = "..."
//!
//! [lift]
//! s1 = 3.142            # Table 2
//! s2 = 1.571
//! s3 = 0.0
//! lambda1 = 0.15
//! lambda2 = 0.55
//! slope_per_rad = 6.28
//! stall_angle_deg = 10.0
//! post_stall_slope_per_rad = 8.30
//!
//! [lift.r_parabolas]    # Appendix B
//! r3_form = "absolute"  # or "scaled_by_r2" (HARM7d1)
//! r10 = 0.700
//! r12 = 0.150
//! r20 = 0.246
//! r22 = 0.005
//! r30 = -0.024
//! r32 = 0.116
//!
//! [moment]
//! # ... the same keys; its r_parabolas is either a table like the lift's or the string
//! # "lift": use the lift's r values (Appendix B).
//! r_parabolas = "lift"
//! ```
//!
//! Angles are in degrees in the file (it is an edge of the library) and radians inside.
//! Every key is required and unknown keys are refused, so a misspelt key is named.

use super::coefficients::{LinearCoefficients, RParabolas};
use super::onera::{AirfoilModel, ForceModel, MomentR};
use super::static_curve::StaticCurve;
use super::varying_r::RMode;
use crate::error::{invalid, Result};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::path::Path;

/// The newest schema version this build reads and writes: version 2 adds the further break
/// points of the static curve (`further_break_points`), its value at zero angle
/// (`zero_angle_coefficient`, camber) and the `[normal]` section; a file without them is
/// written as version 1, which still loads and means what it meant. Version 3 adds
/// `r_mode = "instantaneous"` (the r-coefficients at the instantaneous deviation): a build
/// that does not know the key would read such a file as the thesis's model, so it must refuse
/// it; a file without the key is still written as version 1 or 2. Version 4 adds a negative
/// stall of its own (`negative_break_points`): read by an older build, a curve that no longer
/// mirrors would be taken for the mirror, so only a file with the key is written as version 4.
pub const SCHEMA_VERSION: u32 = 5;

/// Where a parameter table came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Provenance {
    /// The data or publication the numbers come from.
    pub source: String,
    /// How they were obtained ("as published", "least squares", ...).
    pub method: String,
    /// Version of the tool that wrote the file.
    pub tool_version: String,
    /// Free-form remarks.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub notes: Option<String>,
    /// Machine-written details of a fit (inputs and checksums, settings, residuals,
    /// uncertainties).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub details: Option<toml::Table>,
    /// The conditions of the data the parameters were fitted to (absent where unknown, as in
    /// the published sets).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub data_range: Option<DataRange>,
}

pub use super::data_range::DataRange;
use super::parameter_ranges::{validate_r, validate_section};
pub use super::parameter_ranges::{
    MOMENT_SLOPE_LIMIT_PER_RAD, PARAMETER_RANGES, ZERO_ANGLE_LIFT_LIMIT, ZERO_ANGLE_MOMENT_LIMIT,
};

/// One force section of a fit file (`[lift]` or `[moment]`). `R` is the r-parabola
/// specification: always a table for the lift, a table or `"lift"` for the moment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForceSection<R> {
    /// `s1` of eq 3.2.
    pub s1: f64,
    /// `s2` of eq 3.2.
    pub s2: f64,
    /// `s3` of eq 3.2.
    pub s3: f64,
    /// `λ1` of eq 3.3.
    pub lambda1: f64,
    /// `λ2` of eq 3.3.
    pub lambda2: f64,
    /// Linear slope `a0`, per radian.
    pub slope_per_rad: f64,
    /// Stall angle `α1`, degrees (the second stall angle is `-α1`).
    pub stall_angle_deg: f64,
    /// Post-stall deviation slope `b1`, per radian.
    pub post_stall_slope_per_rad: f64,
    /// The r-parabolas.
    pub r_parabolas: R,
    /// Further break points of the static curve beyond the stall angle (schema version 2;
    /// none in the thesis's curve), in increasing angle.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub further_break_points: Vec<BreakPoint>,
    /// The static curve's value at zero angle `C_Z0` (schema version 2; 0 when absent, the
    /// thesis's symmetric airfoil): `C_L0 = -a0 α_L0` for lift with zero-lift angle `α_L0`,
    /// `C_M0` for the moment.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub zero_angle_coefficient: f64,
    /// The negative stall's own break points (schema version 4), in decreasing angle, every
    /// angle negative: the deviation gains `slope (α - angle)` below each. Absent: the negative
    /// side mirrors the positive one (`-stall_angle_deg` with `post_stall_slope_per_rad`, and
    /// the mirror of each further break point), as in the thesis.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub negative_break_points: Vec<BreakPoint>,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// A further break point of a fit file's static curve (see [`crate::aero::StaticCurve`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BreakPoint {
    /// Break angle, degrees.
    pub angle_deg: f64,
    /// Change of the deviation's slope there, per radian.
    pub slope_per_rad: f64,
}

impl<R> ForceSection<R> {
    /// The section's linear coefficients `s1, s2, s3, λ1, λ2`.
    pub fn linear(&self) -> LinearCoefficients {
        LinearCoefficients {
            s1: self.s1,
            s2: self.s2,
            s3: self.s3,
            lambda1: self.lambda1,
            lambda2: self.lambda2,
        }
    }

    /// Sets the section's linear coefficients.
    pub fn set_linear(&mut self, l: &LinearCoefficients) {
        self.s1 = l.s1;
        self.s2 = l.s2;
        self.s3 = l.s3;
        self.lambda1 = l.lambda1;
        self.lambda2 = l.lambda2;
    }

    /// The section's static curve.
    pub fn static_curve(&self) -> StaticCurve {
        let mut curve = StaticCurve::single_break(
            self.slope_per_rad,
            self.stall_angle_deg.to_radians(),
            self.post_stall_slope_per_rad,
        );
        for (h, b) in curve
            .further_hinges
            .iter_mut()
            .zip(&self.further_break_points)
        {
            h.angle_rad = b.angle_deg.to_radians();
            h.slope_per_rad = b.slope_per_rad;
        }
        curve.zero_angle_coefficient = self.zero_angle_coefficient;
        if !self.negative_break_points.is_empty() {
            let mut side = [crate::aero::Hinge {
                angle_rad: 0.0,
                slope_per_rad: 0.0,
            }; crate::aero::MAX_HINGES];
            for (h, b) in side.iter_mut().zip(&self.negative_break_points) {
                h.angle_rad = b.angle_deg.to_radians();
                h.slope_per_rad = b.slope_per_rad;
            }
            curve.negative_stall = Some(side);
        }
        curve
    }

    /// Whether the section needs schema version 4 (a negative stall of its own).
    pub fn needs_version_4(&self) -> bool {
        !self.negative_break_points.is_empty()
    }

    /// Whether the section needs schema version 2 (further break points or camber).
    pub fn needs_version_2(&self) -> bool {
        !self.further_break_points.is_empty() || self.zero_angle_coefficient != 0.0
    }

    /// Sets the section's static curve (its further hinges in use become break points).
    pub fn set_static_curve(&mut self, curve: &StaticCurve) {
        self.slope_per_rad = curve.slope_per_rad;
        self.stall_angle_deg = curve.stall_angle_rad.to_degrees();
        self.post_stall_slope_per_rad = curve.post_stall_slope_per_rad;
        self.zero_angle_coefficient = curve.zero_angle_coefficient;
        self.further_break_points = curve
            .further_hinges
            .iter()
            .filter(|h| h.slope_per_rad != 0.0)
            .map(|h| BreakPoint {
                angle_deg: h.angle_rad.to_degrees(),
                slope_per_rad: h.slope_per_rad,
            })
            .collect();
        self.negative_break_points = curve
            .negative_stall
            .iter()
            .flatten()
            .filter(|h| h.slope_per_rad != 0.0)
            .map(|h| BreakPoint {
                angle_deg: h.angle_rad.to_degrees(),
                slope_per_rad: h.slope_per_rad,
            })
            .collect();
    }
}

// The moment's r-coefficients in a fit file: `r_parabolas = "lift"` (the lift's r values,
// Appendix B) or a table of the moment's own parabolas (HARM7d1).
impl Serialize for MomentR {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        match self {
            MomentR::SameAsLift => s.serialize_str("lift"),
            MomentR::Own(p) => p.serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for MomentR {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = MomentR;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(r#"the string "lift" or a table of r-parabolas"#)
            }
            fn visit_str<E: serde::de::Error>(
                self,
                v: &str,
            ) -> std::result::Result<Self::Value, E> {
                if v == "lift" {
                    Ok(MomentR::SameAsLift)
                } else {
                    Err(E::invalid_value(serde::de::Unexpected::Str(v), &self))
                }
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                map: A,
            ) -> std::result::Result<Self::Value, A::Error> {
                RParabolas::deserialize(serde::de::value::MapAccessDeserializer::new(map))
                    .map(MomentR::Own)
            }
        }
        d.deserialize_any(Visitor)
    }
}

/// A fit file: the ONERA parameters of one airfoil, lift and moment, with provenance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FitTable {
    /// File format version ([`SCHEMA_VERSION`]).
    pub schema_version: u32,
    /// Short name of the table.
    pub name: String,
    /// Where the numbers come from.
    pub provenance: Provenance,
    /// Lift coefficient section.
    pub lift: ForceSection<RParabolas>,
    /// Quarter-chord moment coefficient section.
    pub moment: ForceSection<MomentR>,
    /// Normal-force coefficient section (schema version 2), when C_N was fitted: the lift's
    /// ONERA equations with C_N's own static curve and r-parabolas. The flutter solver uses
    /// the lift and moment; this section predicts C_N loops.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub normal: Option<ForceSection<RParabolas>>,
    /// Where the r-coefficients are evaluated over a cycle (key `r_mode`): `frozen`, at the
    /// mean deviation as the thesis's harmonic balance does (the default, and the meaning of
    /// every file without the key), or `instantaneous` (Hill's method,
    /// [`crate::aero::stall_response_varying_r`]). The parameters of one mode do not describe
    /// the same airfoil in the other.
    #[serde(default, skip_serializing_if = "is_frozen")]
    pub r_mode: RMode,
    /// The sections at several Mach numbers (schema version 5), in increasing Mach number;
    /// empty for a single-Mach table. The sections above are then the fit of all the cases
    /// together; [`FitTable::at_mach`] gives the table at one Mach number.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub mach_nodes: Vec<super::mach_nodes::MachNode>,
}

fn is_frozen(mode: &RMode) -> bool {
    *mode == RMode::Frozen
}

/// The published Table 2 + Table 5 parameter set, as shipped in `fits/chen1993-table5.toml`.
pub const CHEN1993_TABLE5: &str = include_str!("../../fits/chen1993-table5.toml");
/// The constants of the HARM7d1 listing, as shipped in `fits/chen1993-harm7d1.toml`.
pub const CHEN1993_HARM7D1: &str = include_str!("../../fits/chen1993-harm7d1.toml");

impl FitTable {
    /// Parses and validates a fit file's text; `origin` names it in errors.
    pub fn from_toml_str(text: &str, origin: &Path) -> Result<Self> {
        let table: FitTable = crate::error::parse_toml(text, origin)?;
        table
            .validate()
            .map_err(|e| crate::error::in_fit_file(e, origin))?;
        Ok(table)
    }

    /// Reads and validates a fit file.
    pub fn from_path(path: &Path) -> Result<Self> {
        Self::from_toml_str(&crate::error::read_text(path)?, path)
    }

    /// What a motion reaching `alpha_max_rad` asks of the fit beyond its data, for the user
    /// to be told: past the largest angle its data reached (`data_range.max_angle_deg`, by
    /// more than 1 deg), or, for a fit that records no data range, past the angle where its
    /// static lift curve, extrapolated along its last post-stall line, no longer gives lift
    /// of the angle's sign. `None` within both.
    pub fn extrapolation_warning(&self, alpha_max_rad: f64) -> Option<String> {
        let peak_deg = alpha_max_rad.to_degrees();
        if let Some(range) = &self.provenance.data_range {
            let top = range.max_angle_deg[1];
            return (peak_deg > top + 1.0).then(|| {
                format!(
                    "the motion reaches {peak_deg:.1} deg, past the {top:.1} deg the fit `{}`'s data reached: its static curve and r-parabolas are extrapolated there",
                    self.name
                )
            });
        }
        let curve = self.lift.static_curve();
        let lift = curve.value(alpha_max_rad);
        (alpha_max_rad > curve.zero_lift_angle_rad() && lift <= 0.0).then(|| {
            format!(
                "the motion reaches {peak_deg:.1} deg, where the fit `{}`'s static lift curve, extrapolated along its post-stall line, gives C_L = {lift:.3}: the model is far past its data there",
                self.name
            )
        })
    }

    /// Everything a prediction of the pitch motion `motion` asks of the fit beyond its data:
    /// [`FitTable::extrapolation_warning`], then each of its mean angle, amplitude and reduced
    /// frequency (and Mach number, where given) outside the span the fit file records
    /// ([`DataRange::outside_motion`]). Empty within them, and for a published set past
    /// nothing but its static curve's reach.
    pub fn extrapolation_warnings(
        &self,
        motion: &super::PitchOscillation,
        mach: Option<f64>,
    ) -> Vec<String> {
        let mut out: Vec<String> = self
            .extrapolation_warning(motion.alpha0_rad + motion.alphav_rad)
            .into_iter()
            .collect();
        if let Some(range) = &self.provenance.data_range {
            out.extend(
                range
                    .outside_motion(
                        motion.alpha0_rad.to_degrees(),
                        motion.alphav_rad.to_degrees(),
                        motion.reduced_frequency,
                        mach,
                    )
                    .into_iter()
                    .map(|o| {
                        format!(
                            "the motion's {o}: the fit `{}` is extrapolated there",
                            self.name
                        )
                    }),
            );
        }
        out
    }

    /// The verdicts a fit file records for its sections (`provenance.details.lift.verdict`,
    /// `moment`, `normal`, as `stallfit fit` writes them): `(section, verdict, reasons)`, in
    /// that order, for the sections that record one. A published set records none.
    pub fn recorded_verdicts(&self) -> Vec<(String, String, Vec<String>)> {
        let Some(details) = self.provenance.details.as_ref() else {
            return Vec::new();
        };
        ["lift", "moment", "normal"]
            .into_iter()
            .filter_map(|section| {
                let d = details.get(section)?.as_table()?;
                let verdict = d.get("verdict")?.as_str()?.to_string();
                let reasons = d
                    .get("verdict_reasons")
                    .and_then(|r| r.as_array())
                    .map(|r| {
                        r.iter()
                            .filter_map(|x| x.as_str().map(str::to_string))
                            .collect()
                    })
                    .unwrap_or_default();
                Some((section.to_string(), verdict, reasons))
            })
            .collect()
    }

    /// One line per section whose recorded verdict is not `good` (`fit `NAME`: lift failed:
    /// REASONS`): what a command that uses the fit must tell its user.
    pub fn verdict_warnings(&self) -> Vec<String> {
        self.recorded_verdicts()
            .into_iter()
            .filter(|(_, verdict, _)| verdict != "good")
            .map(|(section, verdict, reasons)| {
                let mut line = format!("fit `{}`: {section} {verdict}", self.name);
                if !reasons.is_empty() {
                    line += &format!(": {}", reasons.join("; "));
                }
                line
            })
            .collect()
    }

    /// The published Table 5 set (`fits/chen1993-table5.toml`, built into the binary).
    pub fn chen1993_table5() -> Self {
        Self::from_toml_str(CHEN1993_TABLE5, Path::new("fits/chen1993-table5.toml"))
            .expect("the bundled fits/chen1993-table5.toml is valid")
    }

    /// The constants of the HARM7d1 listing (`fits/chen1993-harm7d1.toml`, built in).
    pub fn chen1993_harm7d1() -> Self {
        Self::from_toml_str(CHEN1993_HARM7D1, Path::new("fits/chen1993-harm7d1.toml"))
            .expect("the bundled fits/chen1993-harm7d1.toml is valid")
    }

    /// Serialises the table as TOML.
    pub fn to_toml_string(&self) -> String {
        toml::to_string_pretty(self).expect("a fit table always serialises")
    }

    /// Checks every number: finite, and in the range the model needs.
    pub fn validate(&self) -> Result<()> {
        if !(1..=SCHEMA_VERSION).contains(&self.schema_version) {
            return Err(invalid(
                "schema_version",
                self.schema_version as f64,
                &format!("this build reads schema versions 1 to {SCHEMA_VERSION}"),
            ));
        }
        if self.needs_version_2() && self.schema_version < 2 {
            return Err(invalid(
                "schema_version",
                self.schema_version as f64,
                "further_break_points, zero_angle_coefficient and a [normal] section need schema version 2",
            ));
        }
        if self.r_mode == RMode::Instantaneous && self.schema_version < 3 {
            return Err(invalid(
                "schema_version",
                self.schema_version as f64,
                "r_mode = \"instantaneous\" needs schema version 3",
            ));
        }
        if self.needs_version_4() && self.schema_version < 4 {
            return Err(invalid(
                "schema_version",
                self.schema_version as f64,
                "negative_break_points (a negative stall of its own) need schema version 4",
            ));
        }
        validate_section("lift", &self.lift)?;
        validate_r("lift.r_parabolas", &self.lift.r_parabolas)?;
        validate_section("moment", &self.moment)?;
        if let MomentR::Own(p) = &self.moment.r_parabolas {
            validate_r("moment.r_parabolas", p)?;
        }
        if let Some(n) = &self.normal {
            validate_section("normal", n)?;
            validate_r("normal.r_parabolas", &n.r_parabolas)?;
        }
        if !self.mach_nodes.is_empty() && self.schema_version < 5 {
            return Err(invalid(
                "schema_version",
                self.schema_version as f64,
                "mach_nodes (a Mach-dependent fit) need schema version 5",
            ));
        }
        super::mach_nodes::validate_nodes(self)
    }

    /// Whether the table needs schema version 2: further break points, a camber constant or
    /// a `[normal]` section.
    pub fn needs_version_2(&self) -> bool {
        self.lift.needs_version_2() || self.moment.needs_version_2() || self.normal.is_some()
    }

    /// Whether the table needs schema version 4: a section with a negative stall of its own.
    pub fn needs_version_4(&self) -> bool {
        self.lift.needs_version_4()
            || self.moment.needs_version_4()
            || self.normal.as_ref().is_some_and(|n| n.needs_version_4())
    }

    /// The oldest schema version that holds the table: 5 with Mach nodes, 4 with a negative stall of its own,
    /// 3 with `r_mode = "instantaneous"`, 2 with what [`Self::needs_version_2`] lists, else 1.
    pub fn minimum_schema_version(&self) -> u32 {
        if !self.mach_nodes.is_empty() {
            5
        } else if self.needs_version_4() {
            4
        } else if self.r_mode == RMode::Instantaneous {
            3
        } else if self.needs_version_2() {
            2
        } else {
            1
        }
    }

    /// The normal-force model, when the table has a `[normal]` section: its force model and
    /// r-parabolas (the lift's equations).
    pub fn normal_model(&self) -> Option<(ForceModel, RParabolas)> {
        self.normal
            .as_ref()
            .map(|n| (force_model(n), n.r_parabolas))
    }

    /// The model the table describes.
    pub fn model(&self) -> AirfoilModel {
        AirfoilModel {
            lift: force_model(&self.lift),
            lift_r: self.lift.r_parabolas,
            moment: force_model(&self.moment),
            moment_r: self.moment.r_parabolas,
            r_mode: self.r_mode,
        }
    }
}

fn force_model<R>(s: &ForceSection<R>) -> ForceModel {
    ForceModel {
        linear: s.linear(),
        static_curve: s.static_curve(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bundled_tables_parse() {
        let t5 = FitTable::chen1993_table5();
        assert_eq!(t5.moment.r_parabolas, MomentR::SameAsLift);
        let h = FitTable::chen1993_harm7d1();
        assert!(matches!(h.moment.r_parabolas, MomentR::Own(_)));
        // Round trip through TOML.
        let back = FitTable::from_toml_str(&t5.to_toml_string(), Path::new("x")).unwrap();
        assert_eq!(back, t5);
    }

    #[test]
    fn misspelt_and_missing_keys_are_named() {
        let bad = CHEN1993_TABLE5.replace("r10 =", "r1O =");
        let e = FitTable::from_toml_str(&bad, Path::new("f.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("r1O") && e.contains("f.toml"), "{e}");
        let missing = CHEN1993_TABLE5.replace("lambda2 = 0.55\n", "");
        let e = FitTable::from_toml_str(&missing, Path::new("f.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("lambda2"), "{e}");
        let nan = CHEN1993_TABLE5.replace("r20 = 0.246", "r20 = nan");
        let e = FitTable::from_toml_str(&nan, Path::new("f.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("lift.r_parabolas.r20"), "{e}");
    }

    #[test]
    fn camber_needs_version_2_and_round_trips() {
        // A version-1 file with a camber constant is refused naming the key; version 2 loads
        // it, the curve carries it (C(0) = C_Z0, zero-lift angle -C_L0/a0) and it round-trips.
        let cambered = CHEN1993_TABLE5.replace(
            "post_stall_slope_per_rad = 8.30\n",
            "post_stall_slope_per_rad = 8.30\nzero_angle_coefficient = 0.157\n",
        );
        let e = FitTable::from_toml_str(&cambered, Path::new("f.toml"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("zero_angle_coefficient") && e.contains("f.toml"),
            "{e}"
        );
        let v2 = cambered.replace("schema_version = 1", "schema_version = 2");
        let t = FitTable::from_toml_str(&v2, Path::new("f.toml")).unwrap();
        let curve = t.lift.static_curve();
        assert!((curve.value(0.0) - 0.157).abs() < 1e-15);
        assert!((curve.zero_lift_angle_rad() + 0.157 / 6.28).abs() < 1e-15);
        let back = FitTable::from_toml_str(&t.to_toml_string(), Path::new("x")).unwrap();
        assert_eq!(back, t);
        // A camber no airfoil has is refused.
        let wild = v2.replace(
            "zero_angle_coefficient = 0.157",
            "zero_angle_coefficient = 3.0",
        );
        let e = FitTable::from_toml_str(&wild, Path::new("f.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("lift.zero_angle_coefficient"), "{e}");
    }

    #[test]
    fn a_negative_stall_of_its_own_needs_version_4_and_round_trips() {
        // A file before version 4 with negative break points is refused naming the key (a
        // build that read it as the mirror would describe another airfoil); version 4 loads
        // them into the curve, writes them back as version 4, and refuses a break point at a
        // positive angle.
        let own = CHEN1993_TABLE5.replace(
            "post_stall_slope_per_rad = 8.30\n",
            "post_stall_slope_per_rad = 8.30\nnegative_break_points = [{ angle_deg = -8.0, slope_per_rad = 5.0 }, { angle_deg = -14.0, slope_per_rad = -2.0 }]\n",
        );
        for v in ["1", "2", "3"] {
            let text = own.replace("schema_version = 1", &format!("schema_version = {v}"));
            let e = FitTable::from_toml_str(&text, Path::new("f.toml"))
                .unwrap_err()
                .to_string();
            assert!(
                e.contains("negative_break_points") && e.contains("version 4"),
                "{e}"
            );
        }
        let v4 = own.replace("schema_version = 1", "schema_version = 4");
        let t = FitTable::from_toml_str(&v4, Path::new("f.toml")).unwrap();
        assert_eq!(t.minimum_schema_version(), 4);
        let curve = t.lift.static_curve();
        assert_eq!(
            curve.negative_hinges().collect::<Vec<_>>(),
            vec![((-8f64).to_radians(), 5.0), ((-14f64).to_radians(), -2.0)]
        );
        // The positive side is the published one; below -8 deg the negative side's.
        assert_eq!(
            curve.hinges().collect::<Vec<_>>(),
            vec![(10f64.to_radians(), 8.3)]
        );
        let a = (-10f64).to_radians();
        assert!((curve.deviation(a) - 5.0 * (-2f64).to_radians()).abs() < 1e-15);
        let back = FitTable::from_toml_str(&t.to_toml_string(), Path::new("x")).unwrap();
        assert_eq!(back, t);
        let mut section = t.lift.clone();
        section.negative_break_points.clear();
        section.set_static_curve(&curve);
        assert_eq!(section, t.lift);
        let wrong = v4.replace("angle_deg = -14.0", "angle_deg = 3.0");
        let e = FitTable::from_toml_str(&wrong, Path::new("f.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("lift.negative_break_points[1].angle_deg"), "{e}");
        // The published file is still version 1.
        assert_eq!(FitTable::chen1993_table5().minimum_schema_version(), 1);
    }
}
