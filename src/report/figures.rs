//! Figures as SVG (plotters): the thesis's Figures 7-9.

use crate::aero::theodorsen::TheodorsenModel;
use crate::error::{Error, Result};
use crate::flutter::{
    pade_eigenvalues, pade_flutter, ug_sweep, AeroelasticSection, LinearSettings, SectionModel,
};
use crate::structure::Wing;
use plotters::prelude::*;
use std::f64::consts::TAU;

/// One named series of a chart.
pub struct Series {
    /// Legend text.
    pub name: String,
    /// Points `(x, y)`.
    pub points: Vec<(f64, f64)>,
    /// Draw as markers instead of a line.
    pub markers: bool,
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
    Error::InvalidParameter {
        name: "figure".into(),
        value: f64::NAN,
        reason: format!("drawing failed: {e}"),
    }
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
            for (i, s) in panel.series.iter().enumerate() {
                let color = COLORS[i % COLORS.len()];
                let pts: Vec<(f64, f64)> = s
                    .points
                    .iter()
                    .copied()
                    .filter(|p| p.0.is_finite() && p.1.is_finite())
                    .collect();
                if s.markers {
                    chart
                        .draw_series(pts.iter().map(|&p| Circle::new(p, 2, color.filled())))
                        .map_err(plot_err)?
                        .label(s.name.as_str())
                        .legend(move |(x, y)| Circle::new((x + 10, y), 3, color.filled()));
                } else {
                    chart
                        .draw_series(LineSeries::new(pts, color.stroke_width(2)))
                        .map_err(plot_err)?
                        .label(s.name.as_str())
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                        });
                }
            }
            chart
                .configure_series_labels()
                .position(panel.legend.clone())
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()
                .map_err(plot_err)?;
        }
        root.present().map_err(plot_err)?;
    }
    Ok(svg)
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
        markers: true,
    }];
    if let Ok(f) = pade_flutter(&section, 0.15, 0.55, &LinearSettings::default()) {
        series.push(Series {
            name: format!("flutter: {:.2} m/s, {:.2} Hz", f.speed_mps, f.frequency_hz),
            points: vec![(0.0, f.frequency_hz)],
            markers: true,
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
                markers: false,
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

/// Figures 10-12 for a wing and airfoil: static position and average angle against speed,
/// limit-cycle amplitude against speed and frequency, and the flutter boundary, for the root
/// angles 1, 5, 10 and 15 deg. Returns `(file name, SVG)` pairs.
pub fn figures_10_to_12(
    wing: &Wing,
    aero: crate::aero::AirfoilModel,
) -> Result<Vec<(String, String)>> {
    use crate::flutter::branches::{limit_cycle_branch, static_path, BranchSettings};
    let settings = BranchSettings::default();
    let roots = [1.0f64, 5.0, 10.0, 15.0];
    let speeds: Vec<f64> = (1..=60).map(|i| 0.5 * i as f64).collect();
    let (mut fig10, mut amp_u, mut amp_f) = (Vec::new(), Vec::new(), Vec::new());
    for r in roots {
        let (path, _) = static_path(wing, aero, r.to_radians(), &speeds)?;
        fig10.push(Series {
            name: format!("static, θR = {r}°"),
            points: path
                .iter()
                .map(|p| (p.speed_mps, p.mean_angle_deg))
                .collect(),
            markers: false,
        });
        if let Ok(branch) = limit_cycle_branch(wing, aero, r.to_radians(), 16.0, 0.5, &settings) {
            fig10.push(Series {
                name: format!("limit cycle mean, θR = {r}°"),
                points: branch
                    .iter()
                    .map(|p| (p.point.speed_mps, p.point.mean_angle_deg))
                    .collect(),
                markers: true,
            });
            amp_u.push(Series {
                name: format!("θR = {r}°"),
                points: branch
                    .iter()
                    .map(|p| (p.point.speed_mps, p.point.amplitude_deg))
                    .collect(),
                markers: false,
            });
            amp_f.push(Series {
                name: format!("θR = {r}°"),
                points: branch
                    .iter()
                    .map(|p| (p.point.frequency_hz, p.point.amplitude_deg))
                    .collect(),
                markers: false,
            });
        }
    }
    let angles: Vec<f64> = (0..=60).map(|i| (0.25 * i as f64).to_radians()).collect();
    let boundary_of = |family| -> Vec<crate::flutter::branches::RootAnglePoint> {
        // The figure draws the points found; the angles without an onset are left blank.
        crate::flutter::branches::split_boundary(crate::flutter::branches::flutter_boundary_of(
            wing, aero, &angles, 1.0, family, &settings,
        ))
        .0
    };
    use crate::flutter::branches::BranchFamily;
    let families = [
        (
            "torsion-type limit cycles",
            boundary_of(BranchFamily::Torsion),
        ),
        (
            "bending-type limit cycles (~3 Hz)",
            boundary_of(BranchFamily::Bending),
        ),
    ];
    let series_of = |pick: fn(&crate::flutter::branches::LimitCyclePoint) -> f64| -> Vec<Series> {
        // Cycles per family; solutions whose frequency collapsed to zero are static
        // divergences and get a series of their own.
        let mut out = Vec::new();
        for (name, b) in &families {
            for (label, divergence) in [
                (name.to_string(), false),
                ("static divergence".to_string(), true),
            ] {
                let points: Vec<(f64, f64)> = b
                    .iter()
                    .filter(|p| {
                        (p.cycle.family == crate::flutter::branches::CycleKind::Divergence)
                            == divergence
                    })
                    .map(|p| (p.root_angle_rad.to_degrees(), pick(&p.cycle)))
                    .collect();
                if !points.is_empty() {
                    out.push(Series {
                        name: label,
                        points,
                        markers: divergence,
                    });
                }
            }
        }
        out
    };
    let fig10_svg = render_panels(
        &[Panel {
            title: "Figure 10. Static position and average angle at the stall station".into(),
            x_label: "speed U (m/s)".into(),
            y_label: "angle of attack (deg)".into(),
            series: fig10,
            legend: SeriesLabelPosition::UpperLeft,
        }],
        900,
        600,
    )?;
    let fig11_svg = render_panels(
        &[
            Panel {
                title: "Figure 11. Limit-cycle amplitude against speed".into(),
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
    )?;
    let fig12_svg = render_panels(
        &[
            Panel {
                title: "Figure 12. Flutter boundary (1° amplitude), per solution family".into(),
                x_label: "root angle of attack (deg)".into(),
                y_label: "flutter speed (m/s)".into(),
                series: series_of(|p| p.point.speed_mps),
                legend: SeriesLabelPosition::UpperRight,
            },
            Panel {
                title: "Figure 12. Flutter frequency".into(),
                x_label: "root angle of attack (deg)".into(),
                y_label: "frequency (Hz)".into(),
                series: series_of(|p| p.point.frequency_hz),
                legend: SeriesLabelPosition::MiddleRight,
            },
        ],
        900,
        420,
    )?;
    Ok(vec![
        ("fig10_static_and_average_angle.svg".into(), fig10_svg),
        ("fig11_limit_cycles.svg".into(), fig11_svg),
        ("fig12_flutter_boundary.svg".into(), fig12_svg),
    ])
}

/// The flutter boundary with its band: the onset speed against root angle per family, with
/// the 5th and 95th percentiles over parameter sets drawn from the fit's covariance.
pub fn boundary_band_figure(
    torsion: &[crate::flutter::branches::RootAnglePoint],
    bending: &[crate::flutter::branches::RootAnglePoint],
    bands: &[(
        crate::flutter::branches::BranchFamily,
        Vec<crate::flutter::branches::BoundaryBand>,
    )],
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
            markers: false,
        });
    }
    for (family, band) in bands {
        for (k, label) in [(0, "5th"), (2, "95th")] {
            let points: Vec<(f64, f64)> = band
                .iter()
                .filter(|b| b.speed_mps[k].is_finite())
                .map(|b| (b.root_angle_rad.to_degrees(), b.speed_mps[k]))
                .collect();
            if !points.is_empty() {
                series.push(Series {
                    name: format!("{} {label} percentile", family.name()),
                    points,
                    markers: true,
                });
            }
        }
    }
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
