//! The static-curve fit to a static polar, by least squares: the curve's value at zero angle
//! `C_Z0`, slope `a0`, and its hinges, the stall angle `α1` with its post-stall slope `b1`
//! (eq 3.32, the symmetric curve of Appendix D) and up to three further break points.
//!
//! For fixed break angles the model `C = C_Z0 + a0 α - Σ b_j d(α; α_j)`, with
//! `d = (α - α_j)⁺ + (α + α_j)⁻`, is linear in `(a0, C_Z0, b_j)`: its normal equations are
//! solved directly, and where the solution leaves the bounds `b1 >= 0` (and `a0 >= a0_min`
//! for lift) the convex QP is solved with clarabel. The break angles are found by an outer
//! search: a grid scan of the profile cost for each added hinge, refined by golden sections
//! (argmin's `GoldenSectionSearch`) of each angle in turn. The number of hinges is chosen by
//! the Bayesian information criterion `n ln(SSR/n) + p ln n` (`p = 2 + 2h`), counting up
//! from one and stopping at the first count that does not lower it.
//!
//! A polar that reaches past a negative stall may show one of its own (a cambered airfoil
//! stalls at other angles and slopes below zero lift): after the symmetric fit, the negative
//! side's hinges `b⁻_j (α - α⁻_j)⁻` are searched the same way with the positive side held,
//! and kept where they lower the BIC below the mirrored curve's.

use super::break_search::{count_up, linear_at, model_at, Breaks, Profile, COST_RESOLUTION};
pub use super::break_search::{MIN_HINGE_SPACING_DEG, POINTS_PAST_EACH_BREAK};
use super::hinges::HingeTrial;
use super::settings::{
    hinge_angle_index, hinge_slope_index, FitParameter, HingeCount, ZERO_ANGLE_INDEX,
};
use crate::aero::{StaticCurve, MAX_HINGES};
use crate::error::{invalid, Result};
use serde::Serialize;

/// How the linear problem of a static fit at its break angles was solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LinearSolve {
    /// By the normal equations: no bound was active.
    NormalEquations,
    /// By clarabel's convex QP, where a bound was active (a slope held at zero).
    QuadraticProgram {
        /// Clarabel reported the problem almost solved (to its reduced tolerances).
        almost_solved: bool,
    },
}

impl std::fmt::Display for LinearSolve {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::NormalEquations => "normal equations",
            Self::QuadraticProgram {
                almost_solved: false,
            } => "QP solved",
            Self::QuadraticProgram {
                almost_solved: true,
            } => "QP almost solved",
        })
    }
}

/// The outcome of a static fit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StaticFit {
    /// The fitted curve.
    pub curve: StaticCurve,
    /// Standard errors of (a0, α1 in degrees, b1).
    pub standard_errors: [f64; 3],
    /// Standard error of every fitted parameter as `(index in the dynamic fit's parameter
    /// vector, standard error in its units)` (radians for angles): `a0`, `cz0`, and each
    /// hinge's angle (when searched) and slope.
    pub parameter_errors: Vec<(usize, f64)>,
    /// rms residual.
    pub rms_residual: f64,
    /// Number of points.
    pub points: usize,
    /// How the linear problem at the final break angles was solved.
    pub status: LinearSolve,
    /// The hinge counts tried with their BIC (one entry when the count was not chosen).
    pub hinge_trials: Vec<HingeTrial>,
    /// The negative side's own hinge counts tried, with the BIC of the whole curve (empty
    /// when the polar does not reach below zero or the angles were held); the mirrored
    /// curve's BIC is the chosen count's in `hinge_trials`.
    pub negative_hinge_trials: Vec<HingeTrial>,
}

/// What a static fit searches.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticFitOptions {
    /// Break angles held, radians, in increasing order (the moment takes the lift's);
    /// `None`: searched.
    pub break_angles: Option<Vec<f64>>,
    /// Number of hinges when the angles are searched ([`HingeCount::Prior`]: the thesis's
    /// one).
    pub hinges: HingeCount,
    /// Lower bound of `a0` (lift: a small positive number; moment: `None`).
    pub min_slope: Option<f64>,
    /// What the curve does below zero.
    pub negative_side: NegativeSide,
}

/// The negative side of a fitted static curve.
#[derive(Debug, Clone, PartialEq)]
pub enum NegativeSide {
    /// The mirror of the positive side (the thesis's symmetric curve, Appendix D).
    Mirrored,
    /// A negative stall of its own where the polar calls for one (`negative_side`), else
    /// the mirror; with held positive break angles, the mirror.
    Searched,
    /// A negative stall of its own at these break angles, radians, negative (the moment
    /// takes the lift's).
    Held(Vec<f64>),
}

impl Default for StaticFitOptions {
    /// Searched break angles, 1 to [`MAX_HINGES`] hinges by BIC, `a0 >= 0.01`.
    fn default() -> Self {
        Self {
            break_angles: None,
            hinges: HingeCount::Select { max: MAX_HINGES },
            min_slope: Some(0.01),
            negative_side: NegativeSide::Searched,
        }
    }
}

/// Standard errors of the fitted parameters from the Jacobian of the model in
/// `(a0, C_Z0, [α_j,] b_j)`, `σ² = SSR/(n - p)`, as `(parameter index, error)`. A negative
/// side of its own enters the Jacobian (its parameters are estimated with the others) but is
/// not in the dynamic fit's parameter vector, so its errors are not returned.
fn parameter_errors(
    alpha: &[f64],
    breaks: &Breaks,
    x: &[f64],
    ssr: f64,
    angles_fitted: bool,
) -> Vec<(usize, f64)> {
    let mut index = vec![Some(FitParameter::A0.index()), Some(ZERO_ANGLE_INDEX)];
    for j in 0..breaks.count() {
        let upper = j < breaks.upper.len();
        if angles_fitted {
            index.push(upper.then(|| hinge_angle_index(j)));
        }
        index.push(upper.then(|| hinge_slope_index(j)));
    }
    let p = index.len();
    let mut jtj = faer::Mat::<f64>::zeros(p, p);
    for &a in alpha {
        let mut r = vec![a, 1.0];
        let (d, dd) = (breaks.deviations(a), breaks.angle_derivatives(a));
        for j in 0..breaks.count() {
            let b = x[2 + j];
            if angles_fitted {
                r.push(-b * dd[j]);
            }
            r.push(-d[j]);
        }
        for i in 0..p {
            for k in 0..p {
                jtj[(i, k)] += r[i] * r[k];
            }
        }
    }
    let sigma2 = ssr / (alpha.len() as f64 - p as f64).max(1.0);
    let diag: Vec<f64> = match jtj.llt(faer::Side::Lower) {
        Ok(llt) => {
            use faer::prelude::*;
            let inv = llt.solve(faer::Mat::<f64>::identity(p, p));
            (0..p).map(|i| (sigma2 * inv[(i, i)]).sqrt()).collect()
        }
        Err(_) => vec![f64::NAN; p],
    };
    index
        .into_iter()
        .zip(diag)
        .filter_map(|(i, e)| i.map(|i| (i, e)))
        .collect()
}

/// Fits `a0, α1, b1` (and the value at zero angle) to `(α, C)` points: the thesis's
/// one-hinge curve. `stall_angle_rad`: fixed break point (the moment uses the lift's), or
/// `None` to search it in `(0.5°, max|α|)`. `min_slope`: lower bound of `a0` (lift: a small
/// positive number; moment: `None`). [`fit_static_curve_with`] chooses further hinges.
pub fn fit_static_curve(
    alpha: &[f64],
    c: &[f64],
    stall_angle_rad: Option<f64>,
    min_slope: Option<f64>,
) -> Result<StaticFit> {
    fit_static_curve_with(
        alpha,
        c,
        &StaticFitOptions {
            break_angles: stall_angle_rad.map(|a| vec![a]),
            hinges: HingeCount::Fixed(1),
            min_slope,
            negative_side: NegativeSide::Mirrored,
        },
    )
}

/// Fits a static curve to `(α, C)` points as `options` say: the break angles held or
/// searched, the number of hinges fixed or chosen by BIC.
pub fn fit_static_curve_with(
    alpha: &[f64],
    c: &[f64],
    options: &StaticFitOptions,
) -> Result<StaticFit> {
    let n = alpha.len();
    check_polar(alpha, c, options)?;
    let profile = Profile::new(alpha, c, options.min_slope);
    // `h` hinges in all (both sides), each with an angle and a slope. The SSR floored at the
    // searches' resolution: below it a count's SSR is where the search's rounding left its
    // angles, not what the hinges fit (an exact polar would otherwise take a fourth hinge).
    let floor = COST_RESOLUTION * c.iter().map(|y| y * y).sum::<f64>();
    let bic = |ssr: f64, h: usize| {
        let nf = n as f64;
        nf * (ssr.max(floor).max(1e-300) / nf).ln() + (2 + 2 * h) as f64 * nf.ln()
    };
    let (at, exact_at) = (
        |angles: &[f64]| profile.at(angles),
        |angles: &[f64]| profile.exact_at(angles),
    );
    let (angles, trials) = match &options.break_angles {
        Some(angles) => (angles.clone(), Vec::new()),
        None => {
            let lo = 0.5f64.to_radians();
            let hi = alpha.iter().map(|a| a.abs()).fold(0.0, f64::max);
            if hi <= lo {
                return Err(invalid(
                    "polar",
                    hi.to_degrees(),
                    "the angles do not reach past 0.5 deg: no stall to fit",
                ));
            }
            let (first, last) = hinge_counts(options.hinges);
            let (chosen, trials) = count_up(&at, &exact_at, (lo, hi), (first, last), 0, &bic, n);
            let Some((_, angles)) = chosen else {
                return Err(invalid(
                    "polar",
                    n as f64,
                    &format!(
                        "no break angle has {POINTS_PAST_EACH_BREAK} points past it: the polar does not reach past stall"
                    ),
                ));
            };
            (angles, trials)
        }
    };
    let (breaks, negative_hinge_trials) = match &options.negative_side {
        NegativeSide::Held(lower) => {
            let mut lower = lower.clone();
            lower.sort_by(f64::total_cmp);
            (
                Breaks {
                    upper: angles,
                    lower: Some(lower),
                },
                Vec::new(),
            )
        }
        NegativeSide::Searched if options.break_angles.is_none() => {
            negative_side(&profile, &angles, hinge_counts(options.hinges), &bic)
        }
        NegativeSide::Searched | NegativeSide::Mirrored => (Breaks::mirrored(&angles), Vec::new()),
    };
    let fit = linear_at(alpha, c, &breaks, options.min_slope)?;
    let angles = &breaks.upper;
    let curve = curve_of_fit(&fit.x, &breaks);
    let errors = parameter_errors(
        alpha,
        &breaks,
        &fit.x,
        fit.ssr,
        options.break_angles.is_none(),
    );
    let se = |i: usize| {
        errors
            .iter()
            .find(|(k, _)| *k == i)
            .map_or(f64::NAN, |e| e.1)
    };
    let trials = if trials.is_empty() {
        vec![HingeTrial {
            hinges: angles.len(),
            bic: Some(bic(fit.ssr, breaks.count())),
            rms: (fit.ssr / n as f64).sqrt(),
        }]
    } else {
        trials
    };
    Ok(StaticFit {
        curve,
        standard_errors: [se(0), se(1).to_degrees(), se(2)],
        parameter_errors: errors,
        rms_residual: (fit.ssr / n as f64).sqrt(),
        points: n,
        status: fit.status,
        hinge_trials: trials,
        negative_hinge_trials,
    })
}

/// A polar's points enough for a static fit, and the break angles held no more than a curve
/// has.
fn check_polar(alpha: &[f64], c: &[f64], options: &StaticFitOptions) -> Result<()> {
    let n = alpha.len();
    if n < 4 || c.len() != n {
        return Err(invalid(
            "polar",
            n as f64,
            "a static fit needs at least 4 points",
        ));
    }
    let held_lower = match &options.negative_side {
        NegativeSide::Held(l) => l.len(),
        _ => 0,
    };
    let held_upper = options.break_angles.as_ref().map_or(0, Vec::len);
    if held_upper.max(held_lower) > MAX_HINGES {
        return Err(invalid(
            "break angles",
            held_upper.max(held_lower) as f64,
            &format!("a static curve has at most {MAX_HINGES} hinges on each side"),
        ));
    }
    Ok(())
}

/// The static curve of a linear fit's coefficients `x` (slope, value at zero, b1, the
/// further hinges' slopes, the negative side's) at the break angles `breaks`.
fn curve_of_fit(x: &[f64], breaks: &Breaks) -> StaticCurve {
    let angles = &breaks.upper;
    let mut curve = StaticCurve::single_break(x[0], angles[0], x[2]);
    curve.zero_angle_coefficient = x[1];
    for (j, h) in curve.further_hinges.iter_mut().enumerate() {
        if let Some(&a) = angles.get(j + 1) {
            h.angle_rad = a;
            h.slope_per_rad = x[3 + j];
        }
    }
    if let Some(lower) = &breaks.lower {
        let mut side = [crate::aero::Hinge {
            angle_rad: 0.0,
            slope_per_rad: 0.0,
        }; MAX_HINGES];
        // Fit files list them outward from zero (decreasing angle).
        for (k, (j, &a)) in lower.iter().enumerate().rev().enumerate() {
            side[k] = crate::aero::Hinge {
                angle_rad: a,
                slope_per_rad: x[2 + angles.len() + j],
            };
        }
        curve.negative_stall = Some(side);
    }
    curve
}

/// The counts of hinges a search tries, `(first, last)`.
fn hinge_counts(hinges: HingeCount) -> (usize, usize) {
    match hinges {
        HingeCount::Prior => (1, 1),
        HingeCount::Fixed(h) => (h.clamp(1, MAX_HINGES), h.clamp(1, MAX_HINGES)),
        HingeCount::Select { max } => (1, max.clamp(1, MAX_HINGES)),
    }
}

/// Significance below which the mirrored curve's misfit below zero calls for a negative side
/// of its own (the F test of `mirror_misfits_below_zero`).
pub const NEGATIVE_SIDE_SIGNIFICANCE: f64 = 0.01;

/// Whether the mirror of the curve fitted to the points at or above zero (the symmetric fit's
/// break angles, its slopes refitted to those points) fails to predict the points below zero,
/// by the F test of the mean squared residuals (`F = (SSR₋/n₋) / (SSR₊/(n₊ - p))`, `p` the
/// curve's parameters, one-sided at [`NEGATIVE_SIDE_SIGNIFICANCE`]): a polar whose negative
/// side the mirror predicts (a symmetric airfoil, or one that does not reach its negative
/// stall) is not searched for one of its own.
fn mirror_misfits_below_zero(profile: &Profile, mirrored: &Breaks) -> bool {
    let (alpha, c): (Vec<f64>, Vec<f64>) = profile
        .alpha
        .iter()
        .zip(profile.c)
        .filter(|(a, _)| **a >= 0.0)
        .map(|(a, y)| (*a, *y))
        .unzip();
    let Ok(fit) = linear_at(&alpha, &c, mirrored, profile.min_slope) else {
        return false;
    };
    let (mut below, mut above) = ((0.0, 0usize), (0.0, 0usize));
    for (&a, &y) in profile.alpha.iter().zip(profile.c) {
        let side = if a < 0.0 { &mut below } else { &mut above };
        side.0 += (model_at(mirrored, a, &fit.x) - y).powi(2);
        side.1 += 1;
    }
    let p = 2 + 2 * mirrored.count();
    if below.1 < POINTS_PAST_EACH_BREAK || above.1 <= p || above.0 <= 0.0 {
        return below.0 > 0.0 && above.0 <= 0.0;
    }
    let (d1, d2) = (below.1 as f64, (above.1 - p) as f64);
    let f = (below.0 / d1) / (above.0 / d2);
    // P(F > f) for F(d1, d2): the regularised incomplete beta I_{d2/(d2 + d1 f)}(d2/2, d1/2).
    let p_value = puruspe::betai(d2 / 2.0, d1 / 2.0, d2 / (d2 + d1 * f));
    p_value < NEGATIVE_SIDE_SIGNIFICANCE
}

/// A negative side of its own for a polar that reaches below zero, against the mirrored curve
/// of break angles `symmetric` (the symmetric fit): the positive side searched (its count as
/// `counts` says) with the negative side held, then the negative side's hinges (as many as
/// `counts` allows) with the positive side held, starting from a straight line below zero, in
/// turn twice, where the mirror misfits the points below zero
/// ([`mirror_misfits_below_zero`]). Kept where its BIC is below the mirrored curve's.
/// Returns the break angles and the negative side's counts tried.
fn negative_side(
    profile: &Profile,
    symmetric: &[f64],
    counts: (usize, usize),
    bic: &dyn Fn(f64, usize) -> f64,
) -> (Breaks, Vec<HingeTrial>) {
    let mirrored = Breaks::mirrored(symmetric);
    let n = profile.alpha.len();
    let lowest = profile.alpha.iter().copied().fold(0.0, f64::min);
    let highest = profile.alpha.iter().copied().fold(0.0, f64::max);
    let floor = 0.5f64.to_radians();
    if lowest >= -floor || highest <= floor {
        return (mirrored, Vec::new());
    }
    if !mirror_misfits_below_zero(profile, &mirrored) {
        return (mirrored, Vec::new());
    }
    let with = |upper: &[f64], lower: &[f64]| Breaks {
        upper: upper.to_vec(),
        lower: Some(lower.to_vec()),
    };
    // Each side's count is judged with the other side's misfit in the residual: the sides
    // are searched in turn, twice, each with the other's latest angles held.
    let (mut upper, mut lower, mut trials) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..2 {
        let upper_cost = |u: &[f64]| profile.of(&with(u, &lower));
        let upper_judged = |u: &[f64]| profile.exact(&with(u, &lower));
        let (Some((_, u)), _) = count_up(
            &upper_cost,
            &upper_judged,
            (floor, highest),
            counts,
            lower.len(),
            bic,
            n,
        ) else {
            return (mirrored, trials);
        };
        upper = u;
        let lower_cost = |l: &[f64]| profile.of(&with(&upper, l));
        let lower_judged = |l: &[f64]| profile.exact(&with(&upper, l));
        let (chosen, t) = count_up(
            &lower_cost,
            &lower_judged,
            (lowest, -floor),
            counts,
            upper.len(),
            bic,
            n,
        );
        trials = t;
        let Some((_, l)) = chosen else {
            return (mirrored, trials);
        };
        lower = l;
    }
    let own = with(&upper, &lower);
    let own_bic = bic(profile.exact(&own), own.count());
    if own_bic < bic(profile.exact(&mirrored), mirrored.count()) {
        (own, trials)
    } else {
        (mirrored, trials)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};

    #[test]
    fn recovers_a_synthetic_polar() {
        // Points from the Table 5 lift curve (a0 6.28, α1 10°, b1 8.3) from -5° to 20°, with
        // noise 0.01: the fit returns the curve within a few standard errors.
        let truth = StaticCurve::single_break(6.28, 10f64.to_radians(), 8.3);
        let mut rng = rand::rngs::StdRng::seed_from_u64(5);
        let noise = Normal::new(0.0, 0.01).unwrap();
        let alpha: Vec<f64> = (0..=100)
            .map(|i| (-5.0 + 0.25 * i as f64).to_radians())
            .collect();
        let c: Vec<f64> = alpha
            .iter()
            .map(|&a| truth.value(a) + noise.sample(&mut rng))
            .collect();
        let f = fit_static_curve(&alpha, &c, None, Some(0.01)).unwrap();
        let se = f.standard_errors;
        assert!((f.curve.slope_per_rad - 6.28).abs() < 4.0 * se[0], "{f:?}");
        assert!(
            (f.curve.stall_angle_rad.to_degrees() - 10.0).abs() < 4.0 * se[1] + 0.05,
            "{f:?}"
        );
        assert!(
            (f.curve.post_stall_slope_per_rad - 8.3).abs() < 4.0 * se[2],
            "{f:?}"
        );
        assert!((f.rms_residual - 0.01).abs() < 0.003);
        // Without noise the fit is exact.
        let c: Vec<f64> = alpha.iter().map(|&a| truth.value(a)).collect();
        let f = fit_static_curve(&alpha, &c, None, Some(0.01)).unwrap();
        assert!(
            (f.curve.stall_angle_rad - truth.stall_angle_rad).abs() < 1e-6,
            "{f:?}"
        );
        assert!((f.curve.post_stall_slope_per_rad - 8.3).abs() < 1e-5);
    }

    #[test]
    fn a_polar_past_both_stalls_gets_a_negative_stall_of_its_own_only_where_it_has_one() {
        // A cambered airfoil's polar from -20 to 22 deg, noise 0.005: C_L0 0.15, a0 6.0, stall
        // at 13 deg (b1 9) levelling at 18 deg (-5), and a negative stall of its own at -9 deg
        // (slope 6). The fit finds both sides (break angles to 0.3 deg, slopes within 4
        // standard errors of a refit at the found angles or 5 %), and the BIC prefers it to
        // the mirror. The same points of a symmetric curve keep the mirror.
        use crate::aero::Hinge;
        let mut truth = StaticCurve::single_break(6.0, 13f64.to_radians(), 9.0);
        truth.zero_angle_coefficient = 0.15;
        truth.further_hinges[0] = Hinge {
            angle_rad: 18f64.to_radians(),
            slope_per_rad: -5.0,
        };
        let mut side = [Hinge {
            angle_rad: 0.0,
            slope_per_rad: 0.0,
        }; MAX_HINGES];
        side[0] = Hinge {
            angle_rad: (-9f64).to_radians(),
            slope_per_rad: 6.0,
        };
        let symmetric = truth;
        truth.negative_stall = Some(side);
        let alpha: Vec<f64> = (0..=168)
            .map(|i| (-20.0 + 0.25 * i as f64).to_radians())
            .collect();
        let mut rng = rand::rngs::StdRng::seed_from_u64(11);
        let noise = Normal::new(0.0, 0.005).unwrap();
        let c: Vec<f64> = alpha
            .iter()
            .map(|&a| truth.value(a) + noise.sample(&mut rng))
            .collect();
        let f = fit_static_curve_with(&alpha, &c, &StaticFitOptions::default()).unwrap();
        let negative: Vec<(f64, f64)> = f.curve.negative_hinges().collect();
        assert!(f.curve.negative_stall.is_some(), "{f:?}");
        assert_eq!(negative.len(), 1, "{f:?}");
        assert!((negative[0].0.to_degrees() + 9.0).abs() < 0.3, "{f:?}");
        assert!((negative[0].1 - 6.0).abs() < 0.05 * 6.0, "{f:?}");
        let upper: Vec<(f64, f64)> = f.curve.hinges().collect();
        assert_eq!(upper.len(), 2, "{f:?}");
        assert!((upper[0].0.to_degrees() - 13.0).abs() < 0.3, "{f:?}");
        assert!((upper[1].0.to_degrees() - 18.0).abs() < 0.3, "{f:?}");
        assert!((f.curve.slope_per_rad - 6.0).abs() < 0.05 * 6.0, "{f:?}");
        assert!(
            (f.curve.zero_angle_coefficient - 0.15).abs() < 0.01,
            "{f:?}"
        );
        assert!((f.rms_residual - 0.005).abs() < 0.001, "{f:?}");
        let mirrored_bic = f.hinge_trials.last().unwrap().bic.unwrap();
        let own_bic = f.negative_hinge_trials[0].bic.unwrap();
        assert!(own_bic < mirrored_bic, "{f:?}");
        // The symmetric curve's points: the mirror is kept.
        let c: Vec<f64> = alpha
            .iter()
            .map(|&a| symmetric.value(a) + noise.sample(&mut rng))
            .collect();
        let f = fit_static_curve_with(&alpha, &c, &StaticFitOptions::default()).unwrap();
        assert!(f.curve.negative_stall.is_none(), "{f:?}");
        assert!(
            (f.curve.stall_angle_rad.to_degrees() - 13.0).abs() < 0.3,
            "{f:?}"
        );
        // Held angles (the moment takes the lift's) are used as given.
        let held = StaticFitOptions {
            break_angles: Some(vec![13f64.to_radians(), 18f64.to_radians()]),
            hinges: HingeCount::Prior,
            min_slope: None,
            negative_side: NegativeSide::Held(vec![(-9f64).to_radians()]),
        };
        let c: Vec<f64> = alpha.iter().map(|&a| truth.value(a)).collect();
        let f = fit_static_curve_with(&alpha, &c, &held).unwrap();
        assert!(f.rms_residual < 1e-12, "{f:?}");
        assert!(
            (f.curve.negative_hinges().next().unwrap().1 - 6.0).abs() < 1e-9,
            "{f:?}"
        );
    }
}
