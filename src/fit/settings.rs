//! The dynamic fit's parameter layout and settings: which parameters there are and how
//! they are addressed, which are free, their bounds, the Gaussian prior, the hinge count and
//! what a polar's static curve does ([`super::dynamic`] solves with them).

use crate::error::{invalid, Result};
use crate::signal::HarmonicSet;

/// Number of fit parameters: the thesis's nine, two per further hinge, the curve's value
/// at zero angle `cz0` and the five linear coefficients `s1, s2, s3, lambda1, lambda2`.
pub const PARAMETERS: usize = 9 + 2 * (crate::aero::MAX_HINGES - 1) + 1 + 5;

/// One parameter of the dynamic fit. Its discriminant is its place in the parameter vector
/// (`[f64; PARAMETERS]`, in the order of [`PARAMETER_NAMES`]): the lift slope, the first hinge,
/// the six r's, the further hinges, the value at zero angle and the linear coefficients of
/// eqs 3.2-3.3 (thesis Table 2: thin-airfoil theory's values unless a fit frees them).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum FitParameter {
    /// `a0`: the static curve's attached-flow slope, per radian.
    A0,
    /// `alpha1`: the stall angle (the first hinge's angle), radians inside, degrees in reports.
    Alpha1,
    /// `b1`: the first hinge's slope loss, per radian.
    B1,
    /// `r10`: the constant of the damping parabola `r1 = r10 + r12 ΔC²`.
    R10,
    /// `r12`: the quadratic coefficient of `r1`.
    R12,
    /// `r20`: the constant of the stiffness parabola `r2`.
    R20,
    /// `r22`: the quadratic coefficient of `r2`.
    R22,
    /// `r30`: the constant of the forcing parabola `r3`.
    R30,
    /// `r32`: the quadratic coefficient of `r3`.
    R32,
    /// `alpha2`: the second hinge's angle, radians.
    Alpha2,
    /// `b2`: the second hinge's slope loss, per radian.
    B2,
    /// `alpha3`: the third hinge's angle, radians.
    Alpha3,
    /// `b3`: the third hinge's slope loss, per radian.
    B3,
    /// `alpha4`: the fourth hinge's angle, radians.
    Alpha4,
    /// `b4`: the fourth hinge's slope loss, per radian.
    B4,
    /// `cz0`: the static curve's value at zero angle (`C_L0 = -a0 α_L0`, or `C_M0`).
    Cz0,
    /// `s1`: the apparent-mass coefficient of `dα/dτ` (eq 3.2).
    S1,
    /// `s2`: the coefficient of `d²θ/dτ²` (eq 3.2).
    S2,
    /// `s3`: the coefficient of `dθ/dτ` (eq 3.2; in pure pitch only `s1 + s3` is seen).
    S3,
    /// `lambda1`: the pole of the circulatory lag (eq 3.3).
    Lambda1,
    /// `lambda2`: the lag's high-frequency value (eq 3.3).
    Lambda2,
}

impl FitParameter {
    /// Every parameter, in the order of the parameter vector.
    pub const ALL: [FitParameter; PARAMETERS] = [
        Self::A0,
        Self::Alpha1,
        Self::B1,
        Self::R10,
        Self::R12,
        Self::R20,
        Self::R22,
        Self::R30,
        Self::R32,
        Self::Alpha2,
        Self::B2,
        Self::Alpha3,
        Self::B3,
        Self::Alpha4,
        Self::B4,
        Self::Cz0,
        Self::S1,
        Self::S2,
        Self::S3,
        Self::Lambda1,
        Self::Lambda2,
    ];

    /// The five linear coefficients of eqs 3.2-3.3, in the parameter vector's order.
    pub const LINEAR: [FitParameter; 5] =
        [Self::S1, Self::S2, Self::S3, Self::Lambda1, Self::Lambda2];

    /// Its place in the parameter vector.
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The parameter at place `i` of the vector.
    pub fn from_index(i: usize) -> Option<Self> {
        Self::ALL.get(i).copied()
    }

    /// Its name in fit files and on the command line (`alpha1`, `r10`, ...).
    pub fn name(self) -> &'static str {
        PARAMETER_NAMES[self.index()]
    }

    /// The parameter of a name.
    pub fn from_name(name: &str) -> Option<Self> {
        PARAMETER_NAMES
            .iter()
            .position(|n| *n == name)
            .map(|i| Self::ALL[i])
    }

    /// Whether it is an angle (radians inside, degrees in reports).
    pub fn is_angle(self) -> bool {
        matches!(
            self,
            Self::Alpha1 | Self::Alpha2 | Self::Alpha3 | Self::Alpha4
        )
    }

    /// Whether it is one of the six r-coefficients.
    pub fn is_r(self) -> bool {
        matches!(
            self,
            Self::R10 | Self::R12 | Self::R20 | Self::R22 | Self::R30 | Self::R32
        )
    }

    /// Whether it is one of the linear coefficients `s1, s2, s3, lambda1, lambda2`.
    pub fn is_linear(self) -> bool {
        Self::LINEAR.contains(&self)
    }

    /// Whether it belongs to a further hinge (`alpha2, b2, ... alpha4, b4`).
    pub fn is_further_hinge(self) -> bool {
        self.hinge().is_some_and(|j| j > 0)
    }

    /// The hinge it belongs to (0: the stall angle's), if it is a hinge's angle or slope.
    pub fn hinge(self) -> Option<usize> {
        (0..crate::aero::MAX_HINGES)
            .find(|&j| self == Self::hinge_angle(j) || self == Self::hinge_slope(j))
    }

    /// The angle of hinge `j` (0: the stall angle `alpha1`; `j < MAX_HINGES`).
    pub fn hinge_angle(j: usize) -> Self {
        [Self::Alpha1, Self::Alpha2, Self::Alpha3, Self::Alpha4][j]
    }

    /// The slope loss of hinge `j` (0: `b1`; `j < MAX_HINGES`).
    pub fn hinge_slope(j: usize) -> Self {
        [Self::B1, Self::B2, Self::B3, Self::B4][j]
    }
}

/// Index of `cz0`, the static curve's value at zero angle (`C_L0 = -a0 α_L0` or `C_M0`).
pub const ZERO_ANGLE_INDEX: usize = FitParameter::Cz0.index();

/// Names of the fit parameters, in the order of the parameter vector.
pub const PARAMETER_NAMES: [&str; PARAMETERS] = [
    "a0", "alpha1", "b1", "r10", "r12", "r20", "r22", "r30", "r32", "alpha2", "b2", "alpha3", "b3",
    "alpha4", "b4", "cz0", "s1", "s2", "s3", "lambda1", "lambda2",
];

/// Index of the angle parameter of hinge `j` (0: the stall angle `alpha1`).
pub fn hinge_angle_index(j: usize) -> usize {
    FitParameter::hinge_angle(j).index()
}

/// Index of the slope parameter of hinge `j` (0: `b1`).
pub fn hinge_slope_index(j: usize) -> usize {
    FitParameter::hinge_slope(j).index()
}

/// The parameters a fit frees by default (the command line's `--free` default): the stall
/// curve's `alpha1, b1`, the six r's and the camber constant `cz0`. A refit adds each
/// section's static slope `a0` where the cases span mean angles and no polar gives the lift's
/// curve (see [`super::refit::refit`]).
pub const DEFAULT_FREE: &str = "alpha1,b1,r10,r12,r20,r22,r30,r32,cz0";

/// Index of a parameter by name.
pub fn parameter_index(name: &str) -> Option<usize> {
    FitParameter::from_name(name).map(FitParameter::index)
}

/// Settings of the dynamic fit.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DynamicFitSettings {
    /// The free parameters (default: alpha1, b1, the six r's and the camber constant `cz0`;
    /// the moment's static slope `a0` is fitted with its `cz0`).
    pub free: Vec<FitParameter>,
    /// Weight of each harmonic (c0, s1, c1, s2, c2); 1 by default.
    pub harmonic_weights: [f64; 5],
    /// Regularisation toward the prior: (parameter, λ). Each adds the residual
    /// `sqrt(λ) (p - p_prior) / max(|p_prior|, 0.01)`.
    pub regularization: Vec<(FitParameter, f64)>,
    /// Lower bounds of the nine parameters (the physical ranges of a fit file,
    /// [`crate::aero::PARAMETER_RANGES`], by default).
    pub lower: [f64; PARAMETERS],
    /// Upper bounds of the nine parameters.
    pub upper: [f64; PARAMETERS],
    /// Number of starts: the prior, then seeded random perturbations of it (8).
    pub starts: usize,
    /// Seed of the perturbed starts.
    pub seed: u64,
    /// Iteration limit of each start (200).
    pub max_iters: u64,
    /// How many hinges the lift's static curve gets when its static curve is fitted (see
    /// [`super::hinges`]; 1 to 4 by BIC by default); the moment keeps the lift's break
    /// angles.
    pub hinges: HingeCount,
    /// What a refit does with the static curve a polar gave (see [`PolarCurve`]).
    pub polar_curve: PolarCurve,
    /// A Gaussian prior on every free parameter, centred on the prior fit file's value:
    /// `None` for none (plain least squares).
    pub prior: Option<GaussianPrior>,
    /// Where the r values come from: `None` (the default), the coefficient's own parabolas
    /// (`r10 ... r32` of the parameter vector) at its own mean deviation; `Some`, another
    /// coefficient's parabolas at that coefficient's mean deviation (the moment with the
    /// lift's r values, Appendix B), the r parameters then unused.
    pub r_from: Option<RSource>,
    /// Where the r-coefficients are evaluated over a cycle: at the mean deviation (the
    /// thesis's harmonic balance, the default) or at the instantaneous deviation (Hill's
    /// method, [`crate::aero::stall_response_varying_r`]).
    pub r_mode: crate::aero::RMode,
    /// The negative stall's own hinges, held through the fit (not in the parameter vector:
    /// they come from the prior fit file or the polar). `None` (the default): the fitted
    /// curve's negative side mirrors its positive side, as in the thesis.
    pub negative_stall: Option<[crate::aero::Hinge; crate::aero::MAX_HINGES]>,
    /// Whether the moment breaks at the lift's stall angle (the default) or, where that
    /// predicts held-out cases better, at its own ([`super::moment_form`]).
    pub moment_stall: super::moment_form::MomentStall,
    /// The Mach numbers of a Mach-dependent fit's nodes, increasing (empty, the default: one
    /// fit for every Mach number). [`super::refit::refit`] fits each node to the cases
    /// nearest it ([`super::mach_nodes`]).
    pub mach_nodes: Vec<f64>,
}

/// The r values of another coefficient (Appendix B: the moment takes the lift's): its
/// parabolas evaluated at its own mean stall deviation for each case's motion.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RSource {
    /// The other coefficient's r-parabolas.
    pub parabolas: crate::aero::RParabolas,
    /// The other coefficient's static curve (its mean deviation evaluates the parabolas).
    pub curve: crate::aero::StaticCurve,
}

/// A Gaussian prior on the free parameters of a fit: each adds the residual
/// `σ_h (p - p_prior) / (w · max(|p_prior|, floor))`, where `σ_h` is the expected error of one
/// measured harmonic and `w` the prior's relative width. A parameter the data determine moves
/// as the data say; one they do not stays near the prior instead of wandering to a bound.
/// Whether a parameter is identified is judged from the data's information alone.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GaussianPrior {
    /// Relative width `w` of the prior (1: one standard deviation is the prior's own size).
    pub relative_width: f64,
    /// Expected error of one measured harmonic, `σ_h`; 0 (the default): the data's own, the
    /// rms residual of a fit without the prior (see [`super::dynamic::fit_dynamic`]).
    pub harmonic_error: f64,
    /// Absolute widths (standard deviations, in the parameter vector's units) by parameter
    /// index, replacing the relative width where given: a static polar's standard errors of
    /// its curve's parameters when that curve is fitted jointly with the loops
    /// ([`PolarCurve::Joint`]).
    pub absolute_widths: [Option<f64>; PARAMETERS],
}

impl Default for GaussianPrior {
    /// Width 1 (a parameter may move by its own size at the cost of one harmonic's error),
    /// `σ_h` from the data.
    fn default() -> Self {
        Self {
            relative_width: 1.0,
            harmonic_error: 0.0,
            absolute_widths: [None; PARAMETERS],
        }
    }
}

/// Smallest scale of a parameter in the prior's width (a prior value of 0 still has a width).
pub const PRIOR_SCALE_FLOOR: f64 = 0.1;

/// What a refit with a static polar does with the curve the polar gave.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PolarCurve {
    /// Held: the loops fit the r-parabolas only (as the thesis does).
    Held,
    /// Refitted: the loops refit the static-curve parameters that are free, starting from
    /// the polar's curve (held near it only by the relative Gaussian prior).
    Refitted,
    /// Fitted to the polar and the loops together (the default): as `Refitted`, with the
    /// polar's standard errors on `a0, alpha1, b1` as the widths of their prior, divided by
    /// the square root of `weight` (1: the polar's own statistical weight); every parameter of
    /// the polar's curve (`a0`, `cz0`, each hinge's angle and slope) is weighed so. The polar enters
    /// as the Gaussian its least-squares fit leaves (a Laplace approximation of its
    /// likelihood).
    Joint {
        /// Weight of the polar against the loops.
        weight: f64,
    },
}

/// The default weight of a polar fitted jointly with the loops (see [`PolarCurve::Joint`]):
/// 0.03, the polar's standard errors widened by about 6. A traced polar's points are not
/// independent (neighbours share the tracing and, in a slow loop such as McAlister's frame
/// 13205, the hysteresis), so its own standard errors overstate what it knows. Measured as
/// leave-one-out prediction of the three McAlister loops with frame 13205 as the polar, C_L
/// harmonics rms: weight 1 0.123, 0.3 0.115, 0.1 0.109, 0.03 0.104, 0.01 0.102, against 0.106
/// without the polar (C_M 0.023 at every weight); below 0.03 the lift's curve is no longer
/// identified by the loops and the polar together (the refitted rule fails there).
pub const DEFAULT_POLAR_WEIGHT: f64 = 0.03;

impl Default for PolarCurve {
    fn default() -> Self {
        PolarCurve::Joint {
            weight: DEFAULT_POLAR_WEIGHT,
        }
    }
}

/// The number of hinges of a fitted static curve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HingeCount {
    /// As many as the prior's curve has (the thesis's: one).
    Prior,
    /// Exactly this many (1 to [`crate::aero::MAX_HINGES`]).
    Fixed(usize),
    /// The count from 1 to `max` with the lowest Bayesian information criterion.
    Select {
        /// Largest count tried.
        max: usize,
    },
}

impl Default for DynamicFitSettings {
    fn default() -> Self {
        let ranges = crate::aero::PARAMETER_RANGES;
        Self {
            free: DEFAULT_FREE
                .split(',')
                .map(|n| FitParameter::from_name(n).expect("DEFAULT_FREE names parameters"))
                .collect(),
            harmonic_weights: [1.0; 5],
            regularization: Vec::new(),
            lower: ranges.map(|r| r.0),
            upper: ranges.map(|r| r.1),
            starts: 8,
            seed: 1,
            max_iters: 200,
            hinges: HingeCount::Select {
                max: crate::aero::MAX_HINGES,
            },
            polar_curve: PolarCurve::default(),
            prior: Some(GaussianPrior::default()),
            r_from: None,
            r_mode: crate::aero::RMode::Frozen,
            negative_stall: None,
            moment_stall: super::moment_form::MomentStall::Lift,
            mach_nodes: Vec::new(),
        }
    }
}

impl DynamicFitSettings {
    /// Checks the settings, naming what is wrong.
    pub fn validate(&self) -> Result<()> {
        if self.free.is_empty() {
            return Err(invalid("free", 0.0, "at least one parameter must be free"));
        }
        for &(p, l) in &self.regularization {
            if !(l.is_finite() && l >= 0.0) {
                return Err(invalid(
                    &format!("regularization.{}", p.name()),
                    l,
                    "needs λ >= 0",
                ));
            }
        }
        for (i, name) in PARAMETER_NAMES.iter().enumerate() {
            // NaN bounds count as inverted.
            if self.lower[i].is_nan() || self.upper[i].is_nan() || self.lower[i] > self.upper[i] {
                return Err(invalid(
                    &format!("bounds.{name}"),
                    self.lower[i],
                    "lower bound above upper bound",
                ));
            }
        }
        if self.starts == 0 {
            return Err(invalid("starts", 0.0, "at least one start"));
        }
        for (j, w) in self.harmonic_weights.iter().enumerate() {
            if !(w.is_finite() && *w > 0.0) {
                return Err(invalid(
                    &format!("weights.{}", HarmonicSet::NAMES[j]),
                    *w,
                    "a harmonic's weight must be positive (a zero weight leaves the fit blind to it and reports every parameter as determined with no error)",
                ));
            }
        }
        Ok(())
    }
}
