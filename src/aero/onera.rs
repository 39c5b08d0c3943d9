//! The ONERA dynamic-stall model in harmonic-balance form (thesis sections 3.2-3.3).
//!
//! Eqs 3.1-3.4 for one force coefficient `C_Z = C_Z1 + C_Z2`:
//!
//! * linear part `C_Z1 = s1 α̇ + s2 θ̈ + s3 θ̇ + C_Zγ`, with the circulatory lag
//!   `Ċ_Zγ + λ1 C_Zγ = λ1 a0 (α + θ̇) + λ2 a0 (α̇ + θ̈)`;
//! * stall part `C̈_Z2 + r1 Ċ_Z2 + r2 C_Z2 = -r2 ΔC - r3 ΔĊ`, driven by the stall deviation
//!   `ΔC(α)` of the static curve.
//!
//! Both are solved for one-harmonic motion. The linear part is written directly from
//! `α = θ - ḣ/b` (h up), which reproduces the E coefficients of eqs 3.124-3.127 (the printed
//! eqs 3.27-3.28 and 3.30 carry sign slips, docs/ERRATA.md). The stall part is eqs 3.47-3.73, kept
//! to the second harmonic.

use super::coefficients::{LinearCoefficients, RParabolas, RValues};
use super::motion::{AngleOfAttack, HarmonicMotion};
use super::scalar::{constant, Scalar};
use super::static_curve::{StallDeviation, StaticCurve};
use super::theodorsen::single_lag;
use super::varying_r::{stall_response_varying_r, stall_responses_varying_r_shared, RMode};
use crate::signal::HarmonicSet;
use serde::{Deserialize, Serialize};

/// The ONERA coefficients of one force (lift or moment) apart from the r-parabolas.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ForceModel<T = f64> {
    /// Linear coefficients `s1, s2, s3, λ1, λ2` (Table 2).
    pub linear: LinearCoefficients<T>,
    /// Static curve `a0, α1, b1` (Table 2 and Table 5).
    pub static_curve: StaticCurve<T>,
}

/// Where the moment takes its r-coefficients from (Appendix B and docs/ERRATA.md). A fit file
/// writes it as `r_parabolas = "lift"` or as a table of the moment's own parabolas.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MomentR<T = f64> {
    /// The lift's r values, evaluated at the lift's `ΔC_L0` (Appendix B, Table 5 set).
    SameAsLift,
    /// Own parabolas, evaluated at the moment's `ΔC_M0` (the HARM7d1 listing).
    Own(RParabolas<T>),
}

/// A complete ONERA model of an airfoil: lift and quarter-chord moment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirfoilModel<T = f64> {
    /// Lift coefficient model.
    pub lift: ForceModel<T>,
    /// r-parabolas of the lift.
    pub lift_r: RParabolas<T>,
    /// Quarter-chord moment coefficient model.
    pub moment: ForceModel<T>,
    /// r-coefficients of the moment.
    pub moment_r: MomentR<T>,
    /// Where the r-coefficients are evaluated over a cycle (the thesis's mean deviation by
    /// default).
    pub r_mode: RMode,
}

/// The harmonic response of one force coefficient, split into its parts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ForceResponse<T = f64> {
    /// Total coefficient `C_Z = C_Z1 + C_Z2` in the phase `kτ` (eq 3.7).
    pub total: HarmonicSet<T>,
    /// Linear part `C_Z1` (eqs 3.29-3.31; no second harmonic).
    pub linear: HarmonicSet<T>,
    /// Stall part `C_Z2` in the phase `kτ` (eqs 3.69-3.73).
    pub stall: HarmonicSet<T>,
    /// Stall part `C_Z2` in the phase `φ` of the angle of attack: the `B` coefficients of
    /// eqs 3.54-3.58 (the form the flutter equations 3.144-3.149 use).
    pub stall_in_alpha_phase: HarmonicSet<T>,
    /// Fourier components of the stall deviation (eqs D.6-D.8).
    pub deviation: StallDeviation<T>,
    /// The r values used (eqs B.1-B.3).
    pub r: RValues<T>,
}

/// The response of the airfoil to one harmonic motion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AirfoilResponse<T = f64> {
    /// The angle of attack of the motion.
    pub alpha: AngleOfAttack<T>,
    /// Lift coefficient.
    pub lift: ForceResponse<T>,
    /// Quarter-chord moment coefficient.
    pub moment: ForceResponse<T>,
}

impl<T: Scalar> ForceResponse<T> {
    /// A response of NaN loads (a model that has no periodic response).
    fn not_a_number() -> Self {
        let nan = constant::<T>(f64::NAN);
        let set = HarmonicSet::from_array([nan; 5]);
        ForceResponse {
            total: set,
            linear: set,
            stall: set,
            stall_in_alpha_phase: set,
            deviation: StallDeviation {
                mean: nan,
                s1: nan,
                c2: nan,
            },
            r: RValues {
                r1: nan,
                r2: nan,
                r3: nan,
            },
        }
    }
}

impl<T: Scalar> ForceModel<T> {
    /// Linear part `C_Z1` for the motion at reduced frequency `k` (eqs 3.20-3.31).
    ///
    /// With the complex amplitude `X = x_c - i x_s` of a signal `x_s sin kτ + x_c cos kτ`,
    /// the lag gives `C_Zγ = a0 C(ik) W` for the forcing `w = α + θ̇`, with `C(ik) = F + iG`:
    /// `C_Zγs = F ws - G wc`, `C_Zγc = G ws + F wc`, where `ws = αs - k θc`,
    /// `wc = αc + k θs`. Then `C_Z1s = -k s1 αc - k² s2 θs - k s3 θc + C_Zγs` and
    /// `C_Z1c = k s1 αs - k² s2 θc + k s3 θs + C_Zγc`, `C_Z10 = C_Z0 + a0 θ0` (the static
    /// curve's camber constant `C_Z0` is steady: the lag passes it unchanged).
    pub fn linear_response(&self, motion: &HarmonicMotion<T>, k: T) -> HarmonicSet<T> {
        let l = &self.linear;
        let a0 = self.static_curve.slope_per_rad;
        let alpha = motion.angle_of_attack(k);
        let (ts, tc) = (motion.theta_s_rad, motion.theta_c_rad);
        let (f, g) = single_lag(k, l.lambda1, l.lambda2);
        let ws = alpha.sin_rad - k * tc;
        let wc = alpha.cos_rad + k * ts;
        let gamma_s = a0 * (f * ws - g * wc);
        let gamma_c = a0 * (g * ws + f * wc);
        let k2 = k * k;
        let zero = constant(0.0);
        HarmonicSet {
            c0: self.static_curve.zero_angle_coefficient + a0 * motion.theta0_rad,
            s1: -k * l.s1 * alpha.cos_rad - k2 * l.s2 * ts - k * l.s3 * tc + gamma_s,
            c1: k * l.s1 * alpha.sin_rad - k2 * l.s2 * tc + k * l.s3 * ts + gamma_c,
            s2: zero,
            c2: zero,
        }
    }
}

impl<T: Scalar> ForceModel<T> {
    /// The force's response to `motion` given the deviation harmonics of its static curve and
    /// the r values to use: linear part plus stall part turned to the phase `kτ`.
    pub fn respond(
        &self,
        motion: &HarmonicMotion<T>,
        k: T,
        deviation: StallDeviation<T>,
        r: RValues<T>,
    ) -> ForceResponse<T> {
        let (cos_xi, sin_xi) = motion.angle_of_attack(k).phase();
        let linear = self.linear_response(motion, k);
        let stall_phi = stall_response_in_alpha_phase(&deviation, &r, k);
        let stall = to_motion_phase(&stall_phi, cos_xi, sin_xi);
        ForceResponse {
            total: linear + stall,
            linear,
            stall,
            stall_in_alpha_phase: stall_phi,
            deviation,
            r,
        }
    }

    /// Response to pure pitch `α = α0 + αv sin kτ` with the force's own r-parabolas evaluated
    /// at its own mean deviation: the thesis's model of one coefficient.
    pub fn pitch_response_own_r(
        &self,
        parabolas: &RParabolas<T>,
        alpha0_rad: T,
        alphav_rad: T,
        k: T,
    ) -> ForceResponse<T> {
        self.pitch_response_in_mode(parabolas, RMode::Frozen, alpha0_rad, alphav_rad, k)
    }

    /// Response to pure pitch `α = α0 + αv sin kτ` with the force's own r-parabolas evaluated
    /// at its own deviation as `r_mode` says: the model one coefficient is fitted with.
    pub fn pitch_response_in_mode(
        &self,
        parabolas: &RParabolas<T>,
        r_mode: RMode,
        alpha0_rad: T,
        alphav_rad: T,
        k: T,
    ) -> ForceResponse<T> {
        let motion = HarmonicMotion::pure_pitch(alpha0_rad, alphav_rad);
        if r_mode == RMode::Instantaneous {
            return self
                .respond_varying_r(&motion, k, parabolas, None)
                .unwrap_or_else(ForceResponse::not_a_number);
        }
        let deviation = self
            .static_curve
            .deviation_harmonics(alpha0_rad, alphav_rad);
        let r = parabolas.evaluate(deviation.mean);
        self.respond(&motion, k, deviation, r)
    }
}

impl<T: Scalar> ForceModel<T> {
    /// The force's response to `motion` with the r-coefficients of `parabolas` at the
    /// instantaneous deviation of `r_curve` (the force's own static curve when `None`), by
    /// Hill's method ([`super::stall_response_varying_r`]). The response's `deviation` and `r`
    /// are the closed-form deviation harmonics and the r values at their mean, for reference.
    /// `None` when Hill's matrix is singular.
    pub fn respond_varying_r(
        &self,
        motion: &HarmonicMotion<T>,
        k: T,
        parabolas: &RParabolas<T>,
        r_curve: Option<&StaticCurve<T>>,
    ) -> Option<ForceResponse<T>> {
        let parts = self.varying_r_parts(motion, k, parabolas, r_curve)?;
        let (a0, av) = (parts.alpha0_rad, parts.alphav_rad);
        let deviation = self.static_curve.deviation_harmonics(a0, av);
        let mean_for_r = match r_curve {
            Some(c) => c.deviation_harmonics(a0, av).mean,
            None => deviation.mean,
        };
        Some(ForceResponse {
            total: parts.linear + parts.stall,
            linear: parts.linear,
            stall: parts.stall,
            stall_in_alpha_phase: parts.stall_in_alpha_phase,
            deviation,
            r: parabolas.evaluate(mean_for_r),
        })
    }

    /// The total of [`Self::respond_varying_r`] alone (linear part plus stall part), without
    /// the reference deviation harmonics and r values: what a fit needs of each case (those
    /// cost a twentieth of a refit by Hill's method). `None` when Hill's matrix is singular.
    pub fn total_varying_r(
        &self,
        motion: &HarmonicMotion<T>,
        k: T,
        parabolas: &RParabolas<T>,
        r_curve: Option<&StaticCurve<T>>,
    ) -> Option<HarmonicSet<T>> {
        let parts = self.varying_r_parts(motion, k, parabolas, r_curve)?;
        Some(parts.linear + parts.stall)
    }

    /// The linear part and Hill's stall part (in the angle's phase and in the motion's) of
    /// [`Self::respond_varying_r`].
    fn varying_r_parts(
        &self,
        motion: &HarmonicMotion<T>,
        k: T,
        parabolas: &RParabolas<T>,
        r_curve: Option<&StaticCurve<T>>,
    ) -> Option<VaryingRParts<T>> {
        let alpha = motion.angle_of_attack(k);
        let (cos_xi, sin_xi) = alpha.phase();
        let (a0, av) = (alpha.mean_rad, alpha.amplitude_rad());
        let own = &self.static_curve;
        let stall_phi =
            super::stall_response_varying_r(own, r_curve.unwrap_or(own), parabolas, a0, av, k)?;
        Some(VaryingRParts {
            linear: self.linear_response(motion, k),
            stall: to_motion_phase(&stall_phi, cos_xi, sin_xi),
            stall_in_alpha_phase: stall_phi,
            alpha0_rad: a0,
            alphav_rad: av,
        })
    }
}

/// What [`ForceModel::respond_varying_r`] and [`ForceModel::total_varying_r`] share.
struct VaryingRParts<T> {
    linear: HarmonicSet<T>,
    stall: HarmonicSet<T>,
    stall_in_alpha_phase: HarmonicSet<T>,
    alpha0_rad: T,
    alphav_rad: T,
}

/// Stall part `C_Z2` in the phase `φ` of the angle of attack (eqs 3.47-3.62): the forced
/// response of `C̈ + r1 Ċ + r2 C = -r2 ΔC - r3 ΔĊ` to the deviation harmonics.
///
/// For harmonic `n` the operator is `K = r2 - n²k² + i n r1 k` and the right-hand side
/// `R = -(r2 + i n k r3) D`; in the thesis's notation `K1 + i K2` and `K3 + i K4`.
/// The mean is `B0 = R0 / r2 = -ΔC0`, written without the division.
pub fn stall_response_in_alpha_phase<T: Scalar>(
    deviation: &StallDeviation<T>,
    r: &RValues<T>,
    k: T,
) -> HarmonicSet<T> {
    let (r1, r2, r3) = (r.r1, r.r2, r.r3);
    // Right-hand side, eqs 3.48-3.52.
    let rs1 = -r2 * deviation.s1;
    let rc1 = -r3 * k * deviation.s1;
    let rs2 = r3 * k * deviation.c2 * 2.0;
    let rc2 = -r2 * deviation.c2;
    // Operators, eqs 3.59-3.62.
    let k1 = r2 - k * k;
    let k2 = r1 * k;
    let k3 = r2 - k * k * 4.0;
    let k4 = r1 * k * 2.0;
    let d1 = k1 * k1 + k2 * k2;
    let d2 = k3 * k3 + k4 * k4;
    HarmonicSet {
        c0: -deviation.mean,
        s1: (k1 * rs1 + k2 * rc1) / d1,
        c1: (k1 * rc1 - k2 * rs1) / d1,
        s2: (k3 * rs2 + k4 * rc2) / d2,
        c2: (k3 * rc2 - k4 * rs2) / d2,
    }
}

/// Re-references a set written in the phase `φ = kτ + ξ` to the phase `kτ`
/// (eqs 3.63-3.73), given `(cos ξ, sin ξ)`.
pub fn to_motion_phase<T: Scalar>(set: &HarmonicSet<T>, cos_xi: T, sin_xi: T) -> HarmonicSet<T> {
    let cos2 = cos_xi * cos_xi - sin_xi * sin_xi;
    let sin2 = sin_xi * cos_xi * 2.0;
    HarmonicSet {
        c0: set.c0,
        s1: set.s1 * cos_xi - set.c1 * sin_xi,
        c1: set.s1 * sin_xi + set.c1 * cos_xi,
        s2: set.s2 * cos2 - set.c2 * sin2,
        c2: set.s2 * sin2 + set.c2 * cos2,
    }
}

impl<T: Scalar> AirfoilModel<T> {
    /// The stall deviation harmonics and r values of lift and moment for an angle of attack
    /// `α0 + αv sin φ`: the moment takes the lift's r values or its own parabolas at its own
    /// mean deviation (Appendix B, docs/ERRATA.md).
    #[allow(clippy::type_complexity)]
    pub fn stall_inputs(
        &self,
        alpha0_rad: T,
        alphav_rad: T,
    ) -> (
        (StallDeviation<T>, RValues<T>),
        (StallDeviation<T>, RValues<T>),
    ) {
        let lift_dev = self
            .lift
            .static_curve
            .deviation_harmonics(alpha0_rad, alphav_rad);
        let lift_r = self.lift_r.evaluate(lift_dev.mean);
        let moment_dev = self
            .moment
            .static_curve
            .deviation_harmonics(alpha0_rad, alphav_rad);
        let moment_r = match &self.moment_r {
            MomentR::SameAsLift => lift_r,
            MomentR::Own(p) => p.evaluate(moment_dev.mean),
        };
        ((lift_dev, lift_r), (moment_dev, moment_r))
    }

    /// The moment's r-parabolas and the static curve whose deviation they are evaluated at:
    /// the lift's (Appendix B) or the moment's own.
    pub fn moment_r_source(&self) -> (&RParabolas<T>, &StaticCurve<T>) {
        match &self.moment_r {
            MomentR::SameAsLift => (&self.lift_r, &self.lift.static_curve),
            MomentR::Own(p) => (p, &self.moment.static_curve),
        }
    }

    /// The stall parts `C_Z2` of lift and moment in the phase `φ` of the angle of attack
    /// `α0 + αv sin φ` with r at the instantaneous deviation (Hill's method); where the moment
    /// takes the lift's r values the two share one Hill matrix. Each is `None` where its Hill
    /// matrix is singular.
    pub fn stall_parts_varying_r(
        &self,
        alpha0_rad: T,
        alphav_rad: T,
        k: T,
    ) -> (Option<HarmonicSet<T>>, Option<HarmonicSet<T>>) {
        let (a0, av) = (alpha0_rad, alphav_rad);
        let (lift, moment) = (&self.lift.static_curve, &self.moment.static_curve);
        match &self.moment_r {
            MomentR::SameAsLift => {
                let shared =
                    stall_responses_varying_r_shared([lift, moment], lift, &self.lift_r, a0, av, k);
                (shared.map(|[l, _]| l), shared.map(|[_, m]| m))
            }
            MomentR::Own(p) => (
                stall_response_varying_r(lift, lift, &self.lift_r, a0, av, k),
                stall_response_varying_r(moment, moment, p, a0, av, k),
            ),
        }
    }

    /// Harmonic response of lift and moment to `motion` at reduced frequency `k > 0`.
    ///
    /// With [`RMode::Instantaneous`] the stall parts come from Hill's method; a singular Hill
    /// matrix (an r2 that vanishes over the whole cycle) gives NaN loads, as a zero r2 does
    /// in the closed form.
    pub fn response(&self, motion: &HarmonicMotion<T>, k: T) -> AirfoilResponse<T> {
        let alpha = motion.angle_of_attack(k);
        if self.r_mode == RMode::Instantaneous {
            let (moment_r, moment_r_curve) = self.moment_r_source();
            return AirfoilResponse {
                alpha,
                lift: self
                    .lift
                    .respond_varying_r(motion, k, &self.lift_r, None)
                    .unwrap_or_else(ForceResponse::not_a_number),
                moment: self
                    .moment
                    .respond_varying_r(motion, k, moment_r, Some(moment_r_curve))
                    .unwrap_or_else(ForceResponse::not_a_number),
            };
        }
        let ((lift_dev, lift_r), (moment_dev, moment_r)) =
            self.stall_inputs(alpha.mean_rad, alpha.amplitude_rad());
        AirfoilResponse {
            alpha,
            lift: self.lift.respond(motion, k, lift_dev, lift_r),
            moment: self.moment.respond(motion, k, moment_dev, moment_r),
        }
    }

    /// Response to pure pitch `α = α0 + αv sin kτ` about the quarter chord (the 2-D loop
    /// model of Table 7).
    ///
    /// ```
    /// use stallfit::prelude::*;
    ///
    /// // Table 6's case 4 (α = 14.9 + 9.9 sin kτ deg, k = 0.104), past stall.
    /// let model = FitTable::chen1993_table5().model();
    /// let r = model.pitch_response(14.9f64.to_radians(), 9.9f64.to_radians(), 0.104);
    /// // The thesis's analytical C_L (Table 7): C0 0.764, S1 0.503, C1 0.504.
    /// let printed = [0.764, 0.503, 0.504, 0.071, 0.024];
    /// for (ours, theirs) in r.lift.total.to_array().iter().zip(printed) {
    ///     assert!((ours - theirs).abs() < 0.0025);
    /// }
    /// ```
    pub fn pitch_response(&self, alpha0_rad: T, alphav_rad: T, k: T) -> AirfoilResponse<T> {
        self.response(&HarmonicMotion::pure_pitch(alpha0_rad, alphav_rad), k)
    }
}

impl AirfoilModel<f64> {
    /// The same model in another scalar type (constants with zero derivative part).
    pub fn to_scalar<T: Scalar>(&self) -> AirfoilModel<T> {
        let force = |f: &ForceModel| ForceModel {
            linear: f.linear.to_scalar(),
            static_curve: f.static_curve.to_scalar(),
        };
        AirfoilModel {
            lift: force(&self.lift),
            lift_r: self.lift_r.to_scalar(),
            moment: force(&self.moment),
            moment_r: match &self.moment_r {
                MomentR::SameAsLift => MomentR::SameAsLift,
                MomentR::Own(p) => MomentR::Own(p.to_scalar()),
            },
            r_mode: self.r_mode,
        }
    }
}
