//! Figures of a fit: measured loops against the fitted ONERA loops (the thesis's Figures
//! 13-15) and the fitted against the measured harmonics of every case.

use super::figures::{render_panels, Panel, Series, SeriesStyle};
use crate::aero::{AirfoilModel, PitchOscillation};
use crate::error::Result;
use crate::fit::cases::FitCase;
use plotters::prelude::SeriesLabelPosition;

/// The measured points of one case: `(α in degrees, coefficient)` for C_L and C_M.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredLoop {
    /// Case label.
    pub case: String,
    /// The pitch motion the loop was measured at.
    pub motion: PitchOscillation,
    /// Lift points.
    pub cl: Vec<(f64, f64)>,
    /// Moment points.
    pub cm: Vec<(f64, f64)>,
}

/// C_L and C_M against α for one case: the measured points, the fitted model's loop and the
/// prior's (the starting fit file's) loop.
pub fn fit_loop_figure(
    measured: &MeasuredLoop,
    fitted: &AirfoilModel,
    prior: &AirfoilModel,
    prior_name: &str,
) -> Result<String> {
    let loop_of = |m: &AirfoilModel| {
        let mut pts = m
            .pitch_response(
                measured.motion.alpha0_rad,
                measured.motion.alphav_rad,
                measured.motion.reduced_frequency,
            )
            .loop_points(181);
        pts.push(pts[0]);
        pts
    };
    let (fit_loop, prior_loop) = (loop_of(fitted), loop_of(prior));
    let panel = |name: &str,
                 note: &str,
                 points: &[(f64, f64)],
                 pick: fn(&crate::aero::LoopPoint) -> f64| {
        let fitted: Vec<(f64, f64)> = fit_loop.iter().map(|p| (p.alpha_deg, pick(p))).collect();
        let prior: Vec<(f64, f64)> = prior_loop.iter().map(|p| (p.alpha_deg, pick(p))).collect();
        Panel {
            title: format!(
                "case {}: {name}, alpha = {} + {} sin(k tau) deg, k = {}{note}",
                measured.case,
                rounded(measured.motion.alpha0_rad.to_degrees(), 2),
                rounded(measured.motion.alphav_rad.to_degrees(), 2),
                rounded(measured.motion.reduced_frequency, 4)
            ),
            x_label: "angle of attack (deg)".into(),
            y_label: name.into(),
            series: vec![
                Series {
                    name: "measured".into(),
                    points: points.to_vec(),
                    style: SeriesStyle::Markers,
                },
                Series {
                    name: format!("fitted ONERA model, {}", loop_direction(&fitted)),
                    points: fitted,
                    style: SeriesStyle::Line,
                },
                Series {
                    name: format!("prior ({prior_name}), {}", loop_direction(&prior)),
                    points: prior,
                    style: SeriesStyle::Line,
                },
            ],
            legend: SeriesLabelPosition::UpperLeft,
        }
    };
    render_panels(
        &[
            panel("C_L", "", &measured.cl, |p| p.cl),
            panel(
                "C_M (quarter chord)",
                " (a clockwise loop feeds the pitch motion: negative damping)",
                &measured.cm,
                |p| p.cm,
            ),
        ],
        900,
        420,
    )
}

/// The fitted against the measured harmonics `c0, s1, c1, s2, c2` of every case, one panel
/// per coefficient, with the line of perfect agreement.
pub fn fit_residual_figure(cases: &[FitCase], fitted: &AirfoilModel) -> Result<String> {
    let mut panels = Vec::new();
    use crate::signal::Coefficient;
    for (coefficient, title) in [(Coefficient::Cl, "C_L"), (Coefficient::Cm, "C_M")] {
        let mut points = Vec::new();
        for c in cases.iter().filter(|c| c.coefficient == coefficient) {
            let r = fitted.pitch_response(
                c.motion.alpha0_rad,
                c.motion.alphav_rad,
                c.motion.reduced_frequency,
            );
            let model = if coefficient == Coefficient::Cl {
                r.lift.total
            } else {
                r.moment.total
            };
            for (m, f) in c.harmonics.to_array().iter().zip(model.to_array()) {
                points.push((*m, f));
            }
        }
        if points.is_empty() {
            continue;
        }
        let (lo, hi) = points
            .iter()
            .flat_map(|p| [p.0, p.1])
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        panels.push(Panel {
            title: format!("{title} harmonics c0, s1, c1, s2, c2 of every case"),
            x_label: "measured".into(),
            y_label: "fitted model".into(),
            series: vec![
                Series {
                    name: "harmonics".into(),
                    points,
                    style: SeriesStyle::Markers,
                },
                Series {
                    name: "agreement".into(),
                    points: vec![(lo, lo), (hi, hi)],
                    style: SeriesStyle::Line,
                },
            ],
            legend: SeriesLabelPosition::UpperLeft,
        });
    }
    render_panels(&panels, 700, 420)
}

/// `x` to `decimals` decimals without trailing zeros, for a title (`9.76433` -> `9.76`,
/// `9.8` -> `9.8`, `0.0097753` to 4 -> `0.0098`).
fn rounded(x: f64, decimals: usize) -> String {
    let text = format!("{x:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// The way a closed loop `(α, C)` is traversed in time, from its signed area (the shoelace
/// sum `½ ∮ (α dC - C dα)`): `counter-clockwise` when positive, `clockwise` when negative,
/// the net sense where the loop crosses itself. For C_M against α the cycle's pitch work is
/// `∮ C_M dα = -area`: a clockwise moment loop puts energy into the pitch motion.
pub fn loop_direction(points: &[(f64, f64)]) -> &'static str {
    let area: f64 = points
        .windows(2)
        .map(|w| w[0].0 * w[1].1 - w[1].0 * w[0].1)
        .sum::<f64>()
        / 2.0;
    if area >= 0.0 {
        "counter-clockwise"
    } else {
        "clockwise"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_loop_s_direction_is_the_sign_of_its_area() {
        // The unit circle (cos t, sin t) for increasing t is counter-clockwise; reversed, it is
        // clockwise.
        let circle: Vec<(f64, f64)> = (0..=64)
            .map(|i| {
                let t = std::f64::consts::TAU * i as f64 / 64.0;
                (t.cos(), t.sin())
            })
            .collect();
        assert_eq!(loop_direction(&circle), "counter-clockwise");
        let reversed: Vec<(f64, f64)> = circle.iter().rev().copied().collect();
        assert_eq!(loop_direction(&reversed), "clockwise");
    }
}
