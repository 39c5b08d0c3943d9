//! The span of the conditions a fit's data were measured at, and which conditions of a
//! prediction lie outside it: the model is extrapolated there and the user is told.

use serde::{Deserialize, Serialize};

/// The span of the conditions a fit's data were measured at: what it may be trusted within.
/// Each span is `[smallest, largest]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DataRange {
    /// Smallest and largest reduced frequency `k`.
    pub reduced_frequency: [f64; 2],
    /// Smallest and largest largest angle of the motions `α0 + αv`, degrees.
    pub max_angle_deg: [f64; 2],
    /// Smallest and largest Mach number, where every case's is known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mach: Option<[f64; 2]>,
    /// Smallest and largest Reynolds number, where every case's is known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reynolds: Option<[f64; 2]>,
    /// Smallest and largest mean angle `α0` of the motions, degrees (absent in fit files
    /// written before it was recorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mean_angle_deg: Option<[f64; 2]>,
    /// Smallest and largest pitch amplitude `αv` of the motions, degrees (absent in fit
    /// files written before it was recorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplitude_deg: Option<[f64; 2]>,
}

/// A condition of a prediction that a fit's [`DataRange`] spans.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Condition {
    /// Mean angle of attack `α0`, degrees.
    MeanAngle,
    /// Pitch amplitude `αv`, degrees.
    Amplitude,
    /// Reduced frequency `k`.
    ReducedFrequency,
    /// Mach number.
    Mach,
}

impl Condition {
    /// Its name in messages and in the `outside_data` column (`mean_angle_deg`, `k`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Condition::MeanAngle => "mean_angle_deg",
            Condition::Amplitude => "amplitude_deg",
            Condition::ReducedFrequency => "k",
            Condition::Mach => "Mach",
        }
    }
}

/// A condition of a prediction outside the span of the fit's data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutsideSpan {
    /// Which condition.
    pub condition: Condition,
    /// Its value in the prediction.
    pub value: f64,
    /// The span of the fit's data, `[smallest, largest]`.
    pub span: [f64; 2],
}

impl std::fmt::Display for OutsideSpan {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let [lo, hi] = self.span;
        let name = self.condition.name();
        write!(
            f,
            "{name} {:.3} outside the fit's data ({name} {lo:.3}-{hi:.3})",
            self.value
        )
    }
}

impl DataRange {
    /// The span of `condition` in the data, where recorded.
    pub fn span(&self, condition: Condition) -> Option<[f64; 2]> {
        match condition {
            Condition::MeanAngle => self.mean_angle_deg,
            Condition::Amplitude => self.amplitude_deg,
            Condition::ReducedFrequency => Some(self.reduced_frequency),
            Condition::Mach => self.mach,
        }
    }

    /// The motion's spans in words, for a summary: `, mean angles A-B deg, amplitudes C-D
    /// deg` (each where recorded; empty for neither).
    pub fn motion_spans_text(&self) -> String {
        let mut s = String::new();
        if let Some([lo, hi]) = self.mean_angle_deg {
            s += &format!(", mean angles {lo:.1}-{hi:.1} deg");
        }
        if let Some([lo, hi]) = self.amplitude_deg {
            s += &format!(", amplitudes {lo:.1}-{hi:.1} deg");
        }
        s
    }

    /// The conditions among `values` that lie outside their recorded span (strictly: a
    /// prediction at a condition of the data itself is inside); a condition whose span is
    /// not recorded is not judged.
    pub fn outside(&self, values: &[(Condition, f64)]) -> Vec<OutsideSpan> {
        values
            .iter()
            .filter_map(|&(condition, value)| {
                let span = self.span(condition)?;
                (value < span[0] || value > span[1]).then_some(OutsideSpan {
                    condition,
                    value,
                    span,
                })
            })
            .collect()
    }

    /// The conditions of a pitch motion `α0 + αv sin kτ` (degrees, and `k`) outside the
    /// span, with its Mach number where known.
    pub fn outside_motion(
        &self,
        alpha0_deg: f64,
        alphav_deg: f64,
        k: f64,
        mach: Option<f64>,
    ) -> Vec<OutsideSpan> {
        let mut values = vec![
            (Condition::MeanAngle, alpha0_deg),
            (Condition::Amplitude, alphav_deg),
            (Condition::ReducedFrequency, k),
        ];
        values.extend(mach.map(|m| (Condition::Mach, m)));
        self.outside(&values)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn range() -> DataRange {
        DataRange {
            reduced_frequency: [0.05, 0.15],
            max_angle_deg: [15.0, 25.0],
            mach: None,
            reynolds: None,
            mean_angle_deg: Some([5.0, 15.0]),
            amplitude_deg: Some([8.0, 10.0]),
        }
    }

    /// The ends of a span are inside; just past them, outside; an unrecorded span (Mach
    /// here) judges nothing.
    #[test]
    fn the_span_ends_are_inside_and_unrecorded_spans_judge_nothing() {
        let r = range();
        assert!(r.outside_motion(5.0, 10.0, 0.15, Some(0.9)).is_empty());
        let out = r.outside_motion(15.5, 7.9, 0.1, None);
        let names: Vec<_> = out.iter().map(|o| o.condition.name()).collect();
        assert_eq!(names, ["mean_angle_deg", "amplitude_deg"]);
        assert_eq!(
            out[0].to_string(),
            "mean_angle_deg 15.500 outside the fit's data (mean_angle_deg 5.000-15.000)"
        );
        let old = DataRange {
            mean_angle_deg: None,
            amplitude_deg: None,
            ..r
        };
        assert!(old.outside_motion(30.0, 1.0, 0.1, None).is_empty());
    }
}
