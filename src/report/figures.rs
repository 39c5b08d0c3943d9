//! Figures as SVG (plotters): the thesis's Figures 7-9.

use crate::aero::theodorsen::TheodorsenModel;
use crate::error::{Error, Result};
use crate::flutter::branches::LimitCyclePoint;
use crate::flutter::{
    pade_eigenvalues, pade_flutter, ug_sweep, AeroelasticSection, LinearSettings, SectionModel,
};
use crate::structure::Wing;
use plotters::prelude::*;
use std::f64::consts::TAU;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeriesStyle {
    /// A solid line.
    Line,
    /// A dashed line (unstable cycles).
    Dashed,
    /// A dotted line (neutral cycles).
    Dotted,
    /// A thin line (cycles whose stability was not computed or not found).
    Thin,
    /// A thin grey dashed line: a reference value (linear flutter, divergence).
    Reference,
    /// Markers at the points.
    Markers,
}

/// One named series of a chart. A series with an empty name continues the one before it:
/// same colour, no legend entry (a branch drawn solid where stable, dashed where not).
pub struct Series {
    /// Legend text.
    pub name: String,
    /// Points `(x, y)`.
    pub points: Vec<(f64, f64)>,
    /// How it is drawn.
    pub style: SeriesStyle,
}

/// A chart panel: title, axis labels with units, and its series.
pub struct Panel {
    /// Title above the panel.
    pub title: String,
    /// x-axis label (with units).
    pub x_label: String,
    /// y-axis label (with units).
    pub y_label: String,
    /// Series drawn.
    pub series: Vec<Series>,
    /// Where the legend goes.
    pub legend: SeriesLabelPosition,
}

const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = 0.05 * (hi - lo).max(1e-9);
    (lo - pad, hi + pad)
}

fn plot_err(e: impl std::fmt::Display) -> Error {
    crate::error::failed("figure", format_args!("drawing failed: {e}"))
}

/// Renders panels stacked vertically into one SVG document.
pub fn render_panels(panels: &[Panel], width: u32, panel_height: u32) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, panel_height * panels.len() as u32))
            .into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        let areas = root.split_evenly((panels.len(), 1));
        for (area, panel) in areas.iter().zip(panels) {
            draw_panel(area, panel)?;
        }
        root.present().map_err(plot_err)?;
    }
    Ok(svg)
}

/// The chart of one panel.
type PanelChart<'a, 'b> = ChartContext<
    'a,
    SVGBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// One panel: its axes over the range of its points, each series in its style and colour (an
/// unnamed series continues the colour of the one before and has no legend entry), the legend.
fn draw_panel(
    area: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
    panel: &Panel,
) -> Result<()> {
    let xr = range(
        panel
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.0)),
    );
    let yr = range(
        panel
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1)),
    );
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .draw()
        .map_err(plot_err)?;
    let mut colour = 0;
    for (i, s) in panel.series.iter().enumerate() {
        if i > 0 && !s.name.is_empty() {
            colour += 1;
        }
        draw_series(&mut chart, s, COLORS[colour % COLORS.len()])?;
    }
    chart
        .configure_series_labels()
        .position(panel.legend.clone())
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(plot_err)?;
    Ok(())
}

/// One series in its style and colour, with its legend entry when it has a name.
fn draw_series<'a, 'b: 'a>(
    chart: &mut PanelChart<'a, 'b>,
    s: &Series,
    color: RGBColor,
) -> Result<()> {
    let pts: Vec<(f64, f64)> = s
        .points
        .iter()
        .copied()
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect();
    let grey = RGBColor(110, 110, 110);
    let drawn = match s.style {
        SeriesStyle::Markers => chart
            .draw_series(pts.iter().map(|&p| Circle::new(p, 2, color.filled())))
            .map_err(plot_err)?,
        SeriesStyle::Line => chart
            .draw_series(LineSeries::new(pts, color.stroke_width(2)))
            .map_err(plot_err)?,
        SeriesStyle::Dashed => chart
            .draw_series(DashedLineSeries::new(pts, 6, 4, color.stroke_width(2)))
            .map_err(plot_err)?,
        SeriesStyle::Dotted => chart
            .draw_series(DashedLineSeries::new(pts, 2, 3, color.stroke_width(2)))
            .map_err(plot_err)?,
        SeriesStyle::Thin => chart
            .draw_series(LineSeries::new(pts, color.stroke_width(1)))
            .map_err(plot_err)?,
        SeriesStyle::Reference => chart
            .draw_series(DashedLineSeries::new(pts, 3, 3, grey.stroke_width(1)))
            .map_err(plot_err)?,
    };
    if s.name.is_empty() {
        return Ok(());
    }
    let style = s.style;
    drawn
        .label(s.name.as_str())
        .legend(move |(x, y)| match style {
            SeriesStyle::Markers => Circle::new((x + 10, y), 3, color.filled()).into_dyn(),
            SeriesStyle::Reference => {
                PathElement::new(vec![(x, y), (x + 20, y)], grey.stroke_width(1)).into_dyn()
            }
            _ => PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)).into_dyn(),
        });
    Ok(())
}

/// Figure 7: root locus of the Padé (single-lag) state space of the typical section, the
/// eigenvalues for speeds from 1 m/s to `max_speed` m/s, with the flutter point.
pub fn figure7_root_locus(wing: &Wing, max_speed: f64) -> Result<String> {
    let section = AeroelasticSection::of_wing(wing, SectionModel::Typical);
    let mut pts = Vec::new();
    let mut u = 1.0;
    while u <= max_speed {
        for z in pade_eigenvalues(&section, u, 0.15, 0.55)? {
            if z.im >= 0.0 {
                pts.push((z.re, z.im / TAU));
            }
        }
        u += 0.25;
    }
    let mut series = vec![Series {
        name: format!("eigenvalues, U = 1 to {max_speed} m/s"),
        points: pts,
        style: SeriesStyle::Markers,
    }];
    if let Ok(f) = pade_flutter(&section, 0.15, 0.55, &LinearSettings::default()) {
        series.push(Series {
            name: format!("flutter: {:.2} m/s, {:.2} Hz", f.speed_mps, f.frequency_hz),
            points: vec![(0.0, f.frequency_hz)],
            style: SeriesStyle::Markers,
        });
    }
    render_panels(
        &[Panel {
            title: "Figure 7. Padé approximation: root locus (typical section)".into(),
            x_label: "real part (1/s)".into(),
            y_label: "imaginary part / 2π (Hz)".into(),
            series,
            legend: SeriesLabelPosition::UpperLeft,
        }],
        800,
        560,
    )
}

/// Figures 8 and 9: U-g damping and frequency against speed for the typical section
/// (Figure 8) or the spanwise modes (Figure 9).
pub fn figure_ug(
    wing: &Wing,
    model: SectionModel,
    theodorsen: TheodorsenModel,
    max_speed: f64,
) -> Result<String> {
    let section = AeroelasticSection::of_wing(wing, model);
    let branches = ug_sweep(&section, theodorsen, &LinearSettings::default())?;
    let pick = |f: fn(&crate::flutter::UgPoint) -> f64| -> Vec<Series> {
        branches
            .iter()
            .map(|b| Series {
                name: format!("{} mode", b.mode),
                points: b
                    .points
                    .iter()
                    .filter(|p| p.speed_mps <= max_speed)
                    .map(|p| (p.speed_mps, f(p)))
                    .collect(),
                style: SeriesStyle::Line,
            })
            .collect()
    };
    let (number, what) = match model {
        SectionModel::Typical => (8, "typical section"),
        SectionModel::Spanwise => (9, "varying spanwise deflection"),
    };
    render_panels(
        &[
            Panel {
                title: format!(
                    "Figure {number}. U-g flutter analysis ({what}, {} Theodorsen): damping",
                    theodorsen.name()
                ),
                x_label: "speed U (m/s)".into(),
                y_label: "structural damping g".into(),
                series: pick(|p| p.damping_g),
                legend: SeriesLabelPosition::UpperLeft,
            },
            Panel {
                title: format!("Figure {number}. frequency"),
                x_label: "speed U (m/s)".into(),
                y_label: "frequency (Hz)".into(),
                series: pick(|p| p.frequency_hz),
                legend: SeriesLabelPosition::UpperRight,
            },
        ],
        800,
        420,
    )
}

/// What a figure says of a cycle's stability: each drawn in its own style.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum CycleState {
    Stable,
    Unstable,
    Neutral,
    /// Not computed, not found, or an orbit that is another cycle's.
    Unknown,
}

impl CycleState {
    fn of(stability: &crate::flutter::floquet::BranchStability, i: usize) -> Self {
        match stability.at(i) {
            Some(s) if !s.is_of_the_balance_cycle() => Self::Unknown,
            Some(s) if s.neutral() => Self::Neutral,
            Some(s) if s.stable() => Self::Stable,
            Some(_) => Self::Unstable,
            None => Self::Unknown,
        }
    }

    fn style(self) -> SeriesStyle {
        match self {
            Self::Stable => SeriesStyle::Line,
            Self::Unstable => SeriesStyle::Dashed,
            Self::Neutral => SeriesStyle::Dotted,
            Self::Unknown => SeriesStyle::Thin,
        }
    }
}

/// How the stability styles read, for a figure's title.
const STABILITY_KEY: &str = "solid: stable, dashed: unstable, dotted: neutral, thin: not computed";

/// A curve split into runs drawn in the style of each point's [`CycleState`]; neighbouring
/// runs share their end point, and the first carries the name.
fn by_stability(name: String, points: &[(f64, f64)], states: &[CycleState]) -> Vec<Series> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < points.len() {
        let mut j = i;
        while j + 1 < points.len() && states[j + 1] == states[i] {
            j += 1;
        }
        let end = (j + 1).min(points.len() - 1);
        out.push(Series {
            name: if out.is_empty() {
                name.clone()
            } else {
                String::new()
            },
            points: points[i..=end].to_vec(),
            style: states[i].style(),
        });
        i = j + 1;
    }
    out
}

/// Horizontal reference lines across the root angles of `points` at the linear flutter and
/// static divergence speeds of `linear`'s harmonic-balance row (its last row without one).
fn reference_lines<'a>(
    points: impl Iterator<Item = &'a crate::flutter::branches::RootAnglePoint>,
    linear: &[crate::flutter::linear::LinearFlutterResult],
) -> Vec<Series> {
    use crate::flutter::linear::LinearMethod;
    let Some(row) = linear
        .iter()
        .find(|l| l.method == LinearMethod::Hbm)
        .or(linear.last())
    else {
        return Vec::new();
    };
    let (lo, hi) = points
        .map(|p| p.root_angle_rad.to_degrees())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    if !lo.is_finite() {
        return Vec::new();
    }
    [
        ("linear flutter", row.flutter.speed_mps),
        ("static divergence", row.divergence_speed_mps),
    ]
    .into_iter()
    .filter(|(_, u)| u.is_finite())
    .map(|(what, u)| Series {
        name: format!("{what}, {u:.2} m/s"),
        points: vec![(lo, u), (hi, u)],
        style: SeriesStyle::Reference,
    })
    .collect()
}

/// Figures 10-12 of a stall-flutter study: static position and average angle against speed,
/// limit-cycle amplitude against speed and frequency, and the flutter boundary per family;
/// cycles drawn solid where stable, dashed where unstable, dotted where neutral and thin where
/// their stability is not known. Returns `(file name, SVG)` pairs.
///
/// `linear`: the wing's linear flutter rows (Table 1's); the harmonic-balance row's flutter and
/// divergence speeds are drawn on Figure 12's speed panel as reference lines, the speeds the
/// stall boundary is read against.
pub fn figures_10_to_12(
    study: &crate::flutter::study::StallFlutterStudy,
    linear: &[crate::flutter::linear::LinearFlutterResult],
) -> Result<Vec<(String, String)>> {
    Ok(vec![
        (
            "fig10_static_and_average_angle.svg".into(),
            figure_10(study)?,
        ),
        ("fig11_limit_cycles.svg".into(), figure_11(study)?),
        (
            "fig12_flutter_boundary.svg".into(),
            figure_12(study, linear)?,
        ),
    ])
}

/// Figure 10: one colour per root angle, its static path as a line and its limit cycles' mean
/// angles as markers of the same colour (an unnamed series continues the one before).
fn figure_10(study: &crate::flutter::study::StallFlutterStudy) -> Result<String> {
    let mut fig10 = Vec::new();
    let means = |b: &crate::flutter::study::StudiedBranch| -> Vec<(f64, f64)> {
        b.points
            .iter()
            .map(|p| (p.point.speed_mps, p.point.mean_angle_deg))
            .collect()
    };
    let same_angle = |a: f64, b: f64| (a - b).abs() < 1e-9;
    for path in &study.static_paths {
        fig10.push(Series {
            name: format!("θR = {}°", path.root_angle_rad.to_degrees().round()),
            points: path
                .points
                .iter()
                .map(|p| (p.speed_mps, p.mean_angle_deg))
                .collect(),
            style: SeriesStyle::Line,
        });
        for b in study
            .branches
            .iter()
            .filter(|b| same_angle(b.root_angle_rad, path.root_angle_rad))
        {
            fig10.push(Series {
                name: String::new(),
                points: means(b),
                style: SeriesStyle::Markers,
            });
        }
    }
    for b in study.branches.iter().filter(|b| {
        !study
            .static_paths
            .iter()
            .any(|p| same_angle(p.root_angle_rad, b.root_angle_rad))
    }) {
        fig10.push(Series {
            name: format!(
                "limit cycle mean, θR = {}°",
                b.root_angle_rad.to_degrees().round()
            ),
            points: means(b),
            style: SeriesStyle::Markers,
        });
    }
    render_panels(
        &[Panel {
            title: "Figure 10. Static position (lines) and limit cycles' average angle (markers) at the stall station".into(),
            x_label: "speed U (m/s)".into(),
            y_label: "angle of attack (deg)".into(),
            series: fig10,
            legend: SeriesLabelPosition::UpperLeft,
        }],
        900,
        600,
    )
}

/// Figure 11: each branch's limit-cycle amplitude against speed and against frequency, drawn
/// by stability.
fn figure_11(study: &crate::flutter::study::StallFlutterStudy) -> Result<String> {
    let (mut amp_u, mut amp_f) = (Vec::new(), Vec::new());
    for b in &study.branches {
        let r = b.root_angle_rad.to_degrees().round();
        let stable: Vec<CycleState> = (0..b.points.len())
            .map(|i| CycleState::of(&b.stability, i))
            .collect();
        let pick = |f: fn(&LimitCyclePoint) -> f64| -> Vec<(f64, f64)> {
            b.points
                .iter()
                .map(|p| (f(p), p.point.amplitude_deg))
                .collect()
        };
        amp_u.extend(by_stability(
            format!("θR = {r}°"),
            &pick(|p| p.point.speed_mps),
            &stable,
        ));
        amp_f.extend(by_stability(
            format!("θR = {r}°"),
            &pick(|p| p.point.frequency_hz),
            &stable,
        ));
    }
    render_panels(
        &[
            Panel {
                title: format!("Figure 11. Limit-cycle amplitude against speed ({STABILITY_KEY})"),
                x_label: "speed U (m/s)".into(),
                y_label: "amplitude at the stall station (deg)".into(),
                series: amp_u,
                legend: SeriesLabelPosition::UpperLeft,
            },
            Panel {
                title: "Figure 11. Limit-cycle amplitude against frequency".into(),
                x_label: "frequency (Hz)".into(),
                y_label: "amplitude at the stall station (deg)".into(),
                series: amp_f,
                legend: SeriesLabelPosition::UpperLeft,
            },
        ],
        900,
        450,
    )
}

/// Figure 12: the boundary's speed (with the linear flutter and divergence speeds as
/// reference lines) and frequency against root angle, per family.
fn figure_12(
    study: &crate::flutter::study::StallFlutterStudy,
    linear: &[crate::flutter::linear::LinearFlutterResult],
) -> Result<String> {
    let mut speeds = boundary_series(study, |p| p.point.speed_mps);
    speeds.extend(reference_lines(
        study.boundaries.iter().flat_map(|b| &b.points),
        linear,
    ));
    render_panels(
        &[
            Panel {
                title: format!(
                    "Figure 12. Flutter boundary (1° amplitude), per family ({STABILITY_KEY})"
                ),
                x_label: "root angle of attack (deg)".into(),
                y_label: "flutter speed (m/s)".into(),
                series: speeds,
                legend: SeriesLabelPosition::UpperRight,
            },
            Panel {
                title: "Figure 12. Flutter frequency".into(),
                x_label: "root angle of attack (deg)".into(),
                y_label: "frequency (Hz)".into(),
                series: boundary_series(study, |p| p.point.frequency_hz),
                legend: SeriesLabelPosition::MiddleRight,
            },
        ],
        900,
        420,
    )
}

/// The boundary's cycles per family against root angle, drawn by stability; solutions whose
/// frequency collapsed to zero are static divergences and get a series of their own.
fn boundary_series(
    study: &crate::flutter::study::StallFlutterStudy,
    pick: fn(&LimitCyclePoint) -> f64,
) -> Vec<Series> {
    use crate::flutter::branches::CycleKind;
    let mut out = Vec::new();
    for b in &study.boundaries {
        let name = match b.family {
            crate::flutter::branches::BranchFamily::Torsion => "torsion-type limit cycles",
            crate::flutter::branches::BranchFamily::Bending => "bending-type limit cycles (~3 Hz)",
        };
        let cycles: Vec<usize> = (0..b.points.len())
            .filter(|&i| b.points[i].cycle.family != CycleKind::Divergence)
            .collect();
        let points: Vec<(f64, f64)> = cycles
            .iter()
            .map(|&i| {
                (
                    b.points[i].root_angle_rad.to_degrees(),
                    pick(&b.points[i].cycle),
                )
            })
            .collect();
        let stable: Vec<CycleState> = cycles
            .iter()
            .map(|&i| CycleState::of(&b.stability, i))
            .collect();
        out.extend(by_stability(name.to_string(), &points, &stable));
        let divergence: Vec<(f64, f64)> = b
            .points
            .iter()
            .filter(|p| p.cycle.family == CycleKind::Divergence)
            .map(|p| (p.root_angle_rad.to_degrees(), pick(&p.cycle)))
            .collect();
        if !divergence.is_empty() {
            out.push(Series {
                name: "static divergence".into(),
                points: divergence,
                style: SeriesStyle::Markers,
            });
        }
    }
    out
}

/// The flutter boundary with its band: the onset speed against root angle per family, with
/// the 5th and 95th percentiles over parameter sets drawn from the fit's covariance, read
/// against the linear flutter and divergence speeds of `linear` (reference lines).
pub fn boundary_band_figure(
    torsion: &[crate::flutter::branches::RootAnglePoint],
    bending: &[crate::flutter::branches::RootAnglePoint],
    bands: &[(
        crate::flutter::branches::BranchFamily,
        Vec<crate::flutter::branches::BoundaryBand>,
    )],
    linear: &[crate::flutter::linear::LinearFlutterResult],
) -> Result<String> {
    let mut series = Vec::new();
    for (name, points) in [("torsion", torsion), ("bending", bending)] {
        if points.is_empty() {
            continue;
        }
        series.push(Series {
            name: format!("{name} boundary"),
            points: points
                .iter()
                .map(|p| (p.root_angle_rad.to_degrees(), p.cycle.point.speed_mps))
                .collect(),
            style: SeriesStyle::Line,
        });
    }
    for (family, band) in bands {
        let points = match family {
            crate::flutter::branches::BranchFamily::Torsion => torsion,
            crate::flutter::branches::BranchFamily::Bending => bending,
        };
        // The percentiles of each boundary point's own cycle family of draws.
        let own: Vec<_> = crate::flutter::branches::bands_for(points, band)
            .into_iter()
            .flatten()
            .collect();
        for (k, label) in [(0, "5th"), (2, "95th")] {
            let points: Vec<(f64, f64)> = own
                .iter()
                .filter(|b| b.speed_mps[k].is_finite())
                .map(|b| (b.root_angle_rad.to_degrees(), b.speed_mps[k]))
                .collect();
            if !points.is_empty() {
                series.push(Series {
                    name: format!("{} {label} percentile", family.name()),
                    points,
                    style: SeriesStyle::Markers,
                });
            }
        }
        // Draws whose onset is another cycle: their median, apart.
        let others: Vec<(f64, f64)> = band
            .iter()
            .filter(|b| b.family_share > 0.0 && !own.contains(b))
            .map(|b| (b.root_angle_rad.to_degrees(), b.speed_mps[1]))
            .collect();
        if !others.is_empty() {
            series.push(Series {
                name: format!("{} draws on another cycle (median)", family.name()),
                points: others,
                style: SeriesStyle::Markers,
            });
        }
    }
    series.extend(reference_lines(torsion.iter().chain(bending), linear));
    render_panels(
        &[Panel {
            title: "Flutter boundary (1° amplitude) with its band from the fit's covariance".into(),
            x_label: "root angle of attack (deg)".into(),
            y_label: "flutter speed (m/s)".into(),
            series,
            legend: SeriesLabelPosition::UpperRight,
        }],
        900,
        480,
    )
}
