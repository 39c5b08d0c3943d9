//! Linear flutter and divergence: the U-g method and the single-lag (Padé) state space
//! (thesis sections 2.2-2.4, Table 1, Figures 7-9).

use super::section::{AeroelasticSection, SectionModel};
use crate::aero::theodorsen::TheodorsenModel;
use crate::error::{invalid, Error, Result};
use crate::numeric::find_root;
use faer::Mat;
use num_complex::Complex64;
use serde::Serialize;
use std::f64::consts::TAU;

/// A flutter or divergence point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FlutterPoint {
    /// Flow speed, m/s.
    pub speed_mps: f64,
    /// Frequency of the neutrally stable oscillation, Hz.
    pub frequency_hz: f64,
    /// Reduced frequency `k = ω b / U`.
    pub reduced_frequency: f64,
}

/// The methods of Table 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LinearMethod {
    /// The Padé state space of the typical section (eigenvalues against speed).
    Pade,
    /// The U-g method on the typical section.
    UgTypical,
    /// The U-g method with the spanwise mode shapes.
    UgSpanwise,
    /// The harmonic balance without stall (eqs 3.144-3.149, linear).
    Hbm,
}

impl LinearMethod {
    /// Its name in Table 1 (`pade`, `ug-typical`, `ug-spanwise`, `hbm`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Pade => "pade",
            Self::UgTypical => "ug-typical",
            Self::UgSpanwise => "ug-spanwise",
            Self::Hbm => "hbm",
        }
    }
}

impl std::fmt::Display for LinearMethod {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl PartialEq<&str> for LinearMethod {
    fn eq(&self, name: &&str) -> bool {
        self.name() == *name
    }
}

/// One row of Table 1.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinearFlutterResult {
    /// The method.
    pub method: LinearMethod,
    /// The Theodorsen function's model.
    pub theodorsen: TheodorsenModel,
    /// The flutter point.
    pub flutter: FlutterPoint,
    /// Static divergence speed, m/s.
    pub divergence_speed_mps: f64,
}

/// One point of a U-g branch.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct UgPoint {
    /// Reduced frequency.
    pub reduced_frequency: f64,
    /// Speed `U = ω b / k`, m/s.
    pub speed_mps: f64,
    /// Frequency `ω / 2π`, Hz.
    pub frequency_hz: f64,
    /// Required structural damping `g = Im Z / Re Z` (positive: unstable without it).
    pub damping_g: f64,
}

/// A mode followed across reduced frequency in the U-g method.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UgBranch {
    /// `bending` or `torsion`: the uncoupled mode the branch starts from at low speed.
    pub mode: String,
    /// Points in order of decreasing `k` (increasing speed).
    pub points: Vec<UgPoint>,
}

/// Settings of the linear analyses.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LinearSettings {
    /// Highest speed searched, m/s (60).
    pub max_speed_mps: f64,
    /// Reduced frequencies of the U-g sweep, from `k_max` down to `k_min` (2.0 to 0.01).
    pub k_range: (f64, f64),
    /// Points of the U-g sweep, logarithmically spaced (600).
    pub k_points: usize,
    /// Speed step of the Padé scan before root refinement, m/s (1).
    pub speed_step_mps: f64,
}

impl Default for LinearSettings {
    fn default() -> Self {
        Self {
            max_speed_mps: 60.0,
            k_range: (2.0, 0.01),
            k_points: 600,
            speed_step_mps: 1.0,
        }
    }
}

impl LinearSettings {
    /// Checks the settings, naming the one at fault.
    pub fn validate(&self) -> Result<()> {
        if !(self.max_speed_mps.is_finite() && self.max_speed_mps > 0.0) {
            return Err(invalid(
                "max_speed_mps",
                self.max_speed_mps,
                "must be positive",
            ));
        }
        let (hi, lo) = self.k_range;
        if !(lo > 0.0 && hi > lo && hi.is_finite()) {
            return Err(invalid("k_range", lo, "needs 0 < k_min < k_max"));
        }
        if self.k_points < 10 {
            return Err(invalid(
                "k_points",
                self.k_points as f64,
                "at least 10 points",
            ));
        }
        if !(self.speed_step_mps > 0.0 && self.speed_step_mps < self.max_speed_mps) {
            return Err(invalid(
                "speed_step_mps",
                self.speed_step_mps,
                "must be positive and below max_speed_mps",
            ));
        }
        Ok(())
    }
}

fn ug_point(section: &AeroelasticSection, k: f64, z: Complex64) -> UgPoint {
    let omega = 1.0 / z.re.max(1e-300).sqrt();
    UgPoint {
        reduced_frequency: k,
        speed_mps: omega * section.semichord / k,
        frequency_hz: omega / TAU,
        damping_g: z.im / z.re,
    }
}

/// The U-g sweep (eqs 2.60-2.66): both roots at each `k`, followed from high to low `k` by
/// continuity of `Z` so that each branch's `g(U)` curve is continuous.
pub fn ug_sweep(
    section: &AeroelasticSection,
    theodorsen: TheodorsenModel,
    settings: &LinearSettings,
) -> Result<[UgBranch; 2]> {
    settings.validate()?;
    let (hi, lo) = settings.k_range;
    let n = settings.k_points;
    let ks: Vec<f64> = (0..n)
        .map(|i| hi * (lo / hi).powf(i as f64 / (n - 1) as f64))
        .collect();
    let mut zs: Vec<[Complex64; 2]> = Vec::with_capacity(n);
    for &k in &ks {
        let mut roots = section.ug_roots(k, theodorsen.at(k));
        if let Some(prev) = zs.last() {
            let keep = (roots[0] - prev[0]).norm() + (roots[1] - prev[1]).norm();
            let swap = (roots[1] - prev[0]).norm() + (roots[0] - prev[1]).norm();
            if swap < keep {
                roots.swap(0, 1);
            }
        } else {
            // At the highest k (lowest speed) order by the uncoupled modes: bending has the
            // larger Z = 1/ω².
            if roots[1].re > roots[0].re {
                roots.swap(0, 1);
            }
        }
        zs.push(roots);
    }
    let branch = |j: usize, mode: &str| UgBranch {
        mode: mode.to_string(),
        points: ks
            .iter()
            .zip(&zs)
            .map(|(&k, z)| ug_point(section, k, z[j]))
            .collect(),
    };
    Ok([branch(0, "bending"), branch(1, "torsion")])
}

/// Linear flutter by the U-g method: the lowest speed at which a branch's damping `g`
/// crosses zero from below, refined by Brent's method in `k`.
pub fn ug_flutter(
    section: &AeroelasticSection,
    theodorsen: TheodorsenModel,
    settings: &LinearSettings,
) -> Result<FlutterPoint> {
    let branches = ug_sweep(section, theodorsen, settings)?;
    let mut best: Option<FlutterPoint> = None;
    for br in &branches {
        for w in br.points.windows(2) {
            let (a, b) = (w[0], w[1]);
            if !(a.damping_g < 0.0 && b.damping_g >= 0.0) || b.speed_mps > settings.max_speed_mps {
                continue;
            }
            // Follow the branch inside the bracket: the root nearest the interpolant of the
            // bracket's ends in damping and speed.
            let g_of_k = |k: f64| {
                let roots = section.ug_roots(k, theodorsen.at(k));
                let t = (k.ln() - a.reduced_frequency.ln())
                    / (b.reduced_frequency.ln() - a.reduced_frequency.ln());
                let target = a.damping_g + t * (b.damping_g - a.damping_g);
                let pts = roots.map(|z| ug_point(section, k, z));
                let speed = a.speed_mps + t * (b.speed_mps - a.speed_mps);
                let dist = |p: &UgPoint| {
                    (p.damping_g - target).abs() + (p.speed_mps - speed).abs() / speed.max(1.0)
                };
                if dist(&pts[0]) <= dist(&pts[1]) {
                    pts[0].damping_g
                } else {
                    pts[1].damping_g
                }
            };
            let k = find_root(g_of_k, b.reduced_frequency, a.reduced_frequency, 1e-12)
                .map_err(|e| crate::error::failed("U-g flutter crossing", e))?;
            let roots = section.ug_roots(k, theodorsen.at(k));
            let p = roots
                .map(|z| ug_point(section, k, z))
                .into_iter()
                .min_by(|x, y| x.damping_g.abs().total_cmp(&y.damping_g.abs()))
                .expect("two roots");
            let fp = FlutterPoint {
                speed_mps: p.speed_mps,
                frequency_hz: p.frequency_hz,
                reduced_frequency: k,
            };
            if best.is_none_or(|b| fp.speed_mps < b.speed_mps) {
                best = Some(fp);
            }
            break;
        }
    }
    best.ok_or_else(|| Error::NotFound {
        what: format!("linear flutter (U-g, {} Theodorsen)", theodorsen.name()),
        range: format!(
            "below {} m/s (no damping crossing for k in [{}, {}])",
            settings.max_speed_mps, settings.k_range.1, settings.k_range.0
        ),
    })
}

/// The Padé (single-lag) state matrix of eq 2.38 at speed `U`, state `(q1, q2, q̇1, q̇2, z)`,
/// for a typical section.
pub fn pade_state_matrix(
    section: &AeroelasticSection,
    speed: f64,
    lambda1: f64,
    lambda2: f64,
) -> Mat<f64> {
    let (m, c, k, g) = section.pade_matrices(speed, lambda1, lambda2);
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let inv = [
        [m[1][1] / det, -m[0][1] / det],
        [-m[1][0] / det, m[0][0] / det],
    ];
    let mul = |a: [[f64; 2]; 2]| {
        let mut r = [[0.0; 2]; 2];
        for i in 0..2 {
            for j in 0..2 {
                r[i][j] = inv[i][0] * a[0][j] + inv[i][1] * a[1][j];
            }
        }
        r
    };
    let (mk, mc) = (mul(k), mul(c));
    let mg = [
        inv[0][0] * g[0] + inv[0][1] * g[1],
        inv[1][0] * g[0] + inv[1][1] * g[1],
    ];
    let (b, u) = (section.semichord, speed);
    let mut a = Mat::<f64>::zeros(5, 5);
    a[(0, 2)] = 1.0;
    a[(1, 3)] = 1.0;
    for i in 0..2 {
        for j in 0..2 {
            a[(2 + i, j)] = -mk[i][j];
            a[(2 + i, 2 + j)] = -mc[i][j];
        }
        a[(2 + i, 4)] = mg[i];
    }
    // ż = (U/b)(-q̇1 + (b/2) q̇2 + U q2 - λ1 z).
    a[(4, 1)] = u * u / b;
    a[(4, 2)] = -u / b;
    a[(4, 3)] = 0.5 * u;
    a[(4, 4)] = -lambda1 * u / b;
    a
}

/// Eigenvalues of the Padé state matrix at speed `U`, 1/s (faer's dense eigensolver).
pub fn pade_eigenvalues(
    section: &AeroelasticSection,
    speed: f64,
    lambda1: f64,
    lambda2: f64,
) -> Result<Vec<Complex64>> {
    let a = pade_state_matrix(section, speed, lambda1, lambda2);
    let ev = a.eigenvalues().map_err(|e| {
        crate::error::failed(
            format!("eigenvalues of the Padé state matrix at {speed} m/s"),
            format_args!("{e:?}"),
        )
    })?;
    Ok(ev.into_iter().map(|c| Complex64::new(c.re, c.im)).collect())
}

/// The largest real part among the oscillatory eigenvalues (|Im| above 1e-6 of the
/// eigenvalue's size), with its frequency in rad/s.
fn critical_oscillatory(ev: &[Complex64]) -> Option<(f64, f64)> {
    ev.iter()
        .filter(|z| z.im > 1e-6 * z.norm().max(1.0))
        .map(|z| (z.re, z.im))
        .max_by(|a, b| a.0.total_cmp(&b.0))
}

/// Linear flutter from the Padé state space: the lowest speed at which an oscillatory
/// eigenvalue crosses into the right half plane, scanned then refined by Brent's method.
pub fn pade_flutter(
    section: &AeroelasticSection,
    lambda1: f64,
    lambda2: f64,
    settings: &LinearSettings,
) -> Result<FlutterPoint> {
    settings.validate()?;
    if (section.bending_coupling - 1.0).abs() > 1e-12
        || (section.torsion_coupling - 1.0).abs() > 1e-12
    {
        return Err(invalid(
            "section",
            section.bending_coupling,
            "the Padé state space is built for the typical section (SectionModel::Typical)",
        ));
    }
    let growth = |u: f64| -> f64 {
        pade_eigenvalues(section, u, lambda1, lambda2)
            .ok()
            .and_then(|ev| critical_oscillatory(&ev))
            .map_or(f64::NAN, |c| c.0)
    };
    let mut u0 = settings.speed_step_mps;
    let mut g0 = growth(u0);
    while u0 < settings.max_speed_mps {
        let u1 = (u0 + settings.speed_step_mps).min(settings.max_speed_mps);
        let g1 = growth(u1);
        if g0 < 0.0 && g1 >= 0.0 {
            let u = find_root(growth, u0, u1, 1e-10)
                .map_err(|e| crate::error::failed("Padé flutter crossing", e))?;
            let ev = pade_eigenvalues(section, u, lambda1, lambda2)?;
            let (_, omega) =
                critical_oscillatory(&ev).expect("an oscillatory root at the crossing");
            return Ok(FlutterPoint {
                speed_mps: u,
                frequency_hz: omega / TAU,
                reduced_frequency: omega * section.semichord / u,
            });
        }
        u0 = u1;
        g0 = g1;
    }
    Err(Error::NotFound {
        what: "linear flutter (Padé state space)".into(),
        range: format!("below {} m/s", settings.max_speed_mps),
    })
}

/// Static divergence: the lowest speed at which `det(K - U² Q) = 0` (eq 2.41 with the
/// static aerodynamics). For the typical section with the centre of gravity at mid-chord this
/// is `sqrt(Kα / (π ρ b²))` (the quasi-steady analysis of section 2.2).
pub fn divergence_speed(section: &AeroelasticSection, max_speed_mps: f64) -> Result<f64> {
    let q = section.static_aero_stiffness_per_speed_squared();
    let (k11, k22) = (section.bending_stiffness, section.torsional_stiffness);
    // det = (k11 - s q11)(k22 - s q22) - (0 - s q12)(0 - s q21), s = U².
    let a = q[0][0] * q[1][1] - q[0][1] * q[1][0];
    let b = -(k11 * q[1][1] + k22 * q[0][0]);
    let c = k11 * k22;
    let roots: Vec<f64> = if a.abs() < 1e-300 {
        vec![-c / b]
    } else {
        let d = b * b - 4.0 * a * c;
        if d < 0.0 {
            vec![]
        } else {
            vec![(-b - d.sqrt()) / (2.0 * a), (-b + d.sqrt()) / (2.0 * a)]
        }
    };
    roots
        .into_iter()
        .filter(|s| *s > 0.0 && s.sqrt() <= max_speed_mps)
        .map(f64::sqrt)
        .min_by(f64::total_cmp)
        .ok_or_else(|| Error::NotFound {
            what: "static divergence".into(),
            range: format!("below {max_speed_mps} m/s"),
        })
}

/// Table 1's linear rows for a wing and an airfoil: Padé (typical section, single lag), U-g
/// typical and U-g spanwise, with the Theodorsen model given for the U-g rows (the thesis used
/// the single lag). The air loads are the airfoil model's linear parts (its lift slope and
/// apparent-mass coefficients, [`AeroelasticSection::with_airfoil`]): the published Table 5
/// set gives the thesis's rows, a fitted model its own.
///
/// ```
/// use stallfit::aero::theodorsen::TheodorsenModel;
/// use stallfit::flutter::LinearMethod;
/// use stallfit::prelude::*;
///
/// let rows = linear_flutter_table(
///     &Wing::chen1993(),
///     &FitTable::chen1993_table5().model(),
///     TheodorsenModel::THESIS_SINGLE_LAG,
///     &LinearSettings::default(),
/// )?;
/// // Table 1's Padé row: flutter at 21.44 m/s and 13.56 Hz, divergence at 20.83 m/s.
/// let pade = rows.iter().find(|r| r.method == LinearMethod::Pade).unwrap();
/// assert!((pade.flutter.speed_mps - 21.44).abs() < 0.05);
/// assert!((pade.flutter.frequency_hz - 13.56).abs() < 0.05);
/// assert!((pade.divergence_speed_mps - 20.83).abs() < 0.05);
/// # Ok::<(), stallfit::Error>(())
/// ```
pub fn linear_flutter_table(
    wing: &crate::structure::Wing,
    aero: &crate::aero::AirfoilModel,
    theodorsen: TheodorsenModel,
    settings: &LinearSettings,
) -> Result<Vec<LinearFlutterResult>> {
    let typical = AeroelasticSection::of_wing(wing, SectionModel::Typical).with_airfoil(aero);
    let spanwise = AeroelasticSection::of_wing(wing, SectionModel::Spanwise).with_airfoil(aero);
    let mut rows = Vec::new();
    if let TheodorsenModel::SingleLag { lambda1, lambda2 } = theodorsen {
        rows.push(LinearFlutterResult {
            method: LinearMethod::Pade,
            theodorsen,
            flutter: pade_flutter(&typical, lambda1, lambda2, settings)?,
            divergence_speed_mps: divergence_speed(&typical, settings.max_speed_mps)?,
        });
    }
    for (method, section) in [
        (LinearMethod::UgTypical, typical),
        (LinearMethod::UgSpanwise, spanwise),
    ] {
        rows.push(LinearFlutterResult {
            method,
            theodorsen,
            flutter: ug_flutter(&section, theodorsen, settings)?,
            divergence_speed_mps: divergence_speed(&section, settings.max_speed_mps)?,
        });
    }
    Ok(rows)
}
