//! Harmonic pitch and plunge motion of the airfoil and the angle of attack it produces.

use super::scalar::{constant, Scalar};
use serde::{Deserialize, Serialize};

/// One-harmonic pitch and plunge motion about the quarter chord (thesis eqs 3.10-3.11):
///
/// `θ = θ0 + θs sin kτ + θc cos kτ` (radians, nose up) and
/// `h/b = H0 + Hs sin kτ + Hc cos kτ` (plunge over the semi-chord, positive **up**,
/// docs/ERRATA.md), so that the angle of attack is `α = θ - (dh/dτ)/b` (eq 2.5).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HarmonicMotion<T = f64> {
    /// Mean pitch angle `θ0`, radians.
    pub theta0_rad: T,
    /// Pitch coefficient of `sin kτ`, radians.
    pub theta_s_rad: T,
    /// Pitch coefficient of `cos kτ`, radians.
    pub theta_c_rad: T,
    /// Mean plunge over semi-chord `h0/b`.
    pub h0_over_b: T,
    /// Plunge over semi-chord, coefficient of `sin kτ`.
    pub hs_over_b: T,
    /// Plunge over semi-chord, coefficient of `cos kτ`.
    pub hc_over_b: T,
}

/// The angle of attack `α = α0 + αs sin kτ + αc cos kτ` in radians (eqs 3.16-3.19),
/// also written `α0 + αv sin(kτ + ξ)` with `αv = sqrt(αs² + αc²)` (eqs 3.33-3.36).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AngleOfAttack<T = f64> {
    /// Mean angle `α0`.
    pub mean_rad: T,
    /// Coefficient `αs` of `sin kτ`.
    pub sin_rad: T,
    /// Coefficient `αc` of `cos kτ`.
    pub cos_rad: T,
}

impl<T: Scalar> HarmonicMotion<T> {
    /// Pure pitch about the quarter chord, `α = θ = α0 + αv sin kτ`: the motion of the
    /// 2-D loop model and of Table 7 (docs/ERRATA.md).
    pub fn pure_pitch(alpha0_rad: T, alphav_rad: T) -> Self {
        let zero = constant(0.0);
        Self {
            theta0_rad: alpha0_rad,
            theta_s_rad: alphav_rad,
            theta_c_rad: zero,
            h0_over_b: zero,
            hs_over_b: zero,
            hc_over_b: zero,
        }
    }

    /// The angle of attack at reduced frequency `k` (eqs 3.17-3.19 with `α = θ - ḣ/b`):
    /// `α0 = θ0`, `αs = θs + k Hc`, `αc = θc - k Hs`.
    pub fn angle_of_attack(&self, k: T) -> AngleOfAttack<T> {
        AngleOfAttack {
            mean_rad: self.theta0_rad,
            sin_rad: self.theta_s_rad + k * self.hc_over_b,
            cos_rad: self.theta_c_rad - k * self.hs_over_b,
        }
    }
}

impl<T: Scalar> AngleOfAttack<T> {
    /// Amplitude `αv = sqrt(αs² + αc²)` (eq 3.34), radians.
    ///
    /// At zero amplitude the value is 0 with a zero derivative part: `sqrt` has no derivative
    /// at 0, and a NaN there would poison the Jacobians of static problems (where nothing
    /// oscillates and the amplitude is not varied).
    pub fn amplitude_rad(&self) -> T {
        let a2 = self.sin_rad * self.sin_rad + self.cos_rad * self.cos_rad;
        if a2.re() <= 0.0 {
            return constant(0.0);
        }
        a2.sqrt()
    }

    /// `(cos ξ, sin ξ) = (αs / αv, αc / αv)` (eqs 3.65-3.66): the phase of the angle of
    /// attack relative to `kτ`. At zero amplitude the phase is undefined; `(1, 0)` is returned,
    /// which is harmless because nothing then oscillates.
    pub fn phase(&self) -> (T, T) {
        let av = self.amplitude_rad();
        if av.re() <= 0.0 {
            (constant(1.0), constant(0.0))
        } else {
            (self.sin_rad / av, self.cos_rad / av)
        }
    }

    /// Value at phase `kτ` (radians).
    pub fn at_phase(&self, phase_rad: f64) -> T {
        let (s, c) = phase_rad.sin_cos();
        self.mean_rad + self.sin_rad * s + self.cos_rad * c
    }
}

/// A validated pure-pitch oscillation `α = α0 + αv sin kτ` (the 2-D loop model's input).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PitchOscillation {
    /// Mean angle `α0`, radians.
    pub alpha0_rad: f64,
    /// Amplitude `αv >= 0`, radians (zero is the static limit).
    pub alphav_rad: f64,
    /// Reduced frequency `k = ω b / U > 0`.
    pub reduced_frequency: f64,
}

/// Checks an angle of attack, root angle or mean angle in degrees: finite and within ±90 deg
/// (the models are of an airfoil in forward flow), naming the parameter at fault.
pub fn check_angle_deg(name: &str, value: f64) -> crate::Result<f64> {
    crate::error::finite(name, value)?;
    if value.abs() >= 90.0 {
        return Err(crate::error::invalid(
            name,
            value,
            "angles must lie within ±90 degrees",
        ));
    }
    Ok(value)
}

/// Checks an oscillation amplitude or amplitude step in degrees: finite, positive and below
/// 90 deg, naming the parameter at fault.
pub fn check_amplitude_deg(name: &str, value: f64) -> crate::Result<f64> {
    crate::error::finite(name, value)?;
    if value <= 0.0 {
        return Err(crate::error::invalid(name, value, "must be positive"));
    }
    if value >= 90.0 {
        return Err(crate::error::invalid(
            name,
            value,
            "amplitudes must be below 90 degrees",
        ));
    }
    Ok(value)
}

/// Checks an amplitude or amplitude step given in radians as [`check_amplitude_deg`] does,
/// naming the parameter at fault and its value in degrees (the unit users give it in).
pub fn check_amplitude_rad(name: &str, value_rad: f64) -> crate::Result<f64> {
    check_amplitude_deg(
        name,
        crate::numeric::without_float_noise(value_rad.to_degrees()),
    )?;
    Ok(value_rad)
}

impl PitchOscillation {
    /// Validates an oscillation given in degrees, naming the parameter at fault with the
    /// command-line spelling (`alpha0_deg`, `alphav_deg`, `k`).
    pub fn from_degrees(alpha0_deg: f64, alphav_deg: f64, k: f64) -> crate::Result<Self> {
        use crate::error::{finite, invalid};
        finite("alpha0_deg", alpha0_deg)?;
        finite("alphav_deg", alphav_deg)?;
        finite("k", k)?;
        if alphav_deg < 0.0 {
            return Err(invalid(
                "alphav_deg",
                alphav_deg,
                "the amplitude must not be negative (a negative amplitude is a half-period phase shift)",
            ));
        }
        check_angle_deg("alpha0_deg", alpha0_deg)?;
        check_angle_deg("alphav_deg", alphav_deg)?;
        if k <= 0.0 {
            return Err(invalid(
                "k",
                k,
                "the reduced frequency must be positive (k = 0 is a static polar, not an oscillation)",
            ));
        }
        if k > crate::signal::plausibility::MAX_REDUCED_FREQUENCY {
            crate::signal::plausibility::check_reduced_frequency("k", k)?;
        }
        if alpha0_deg.abs() + alphav_deg >= crate::signal::plausibility::MAX_ANGLE_DEG {
            return Err(invalid(
                "alphav_deg",
                alphav_deg,
                &format!(
                    "the motion {alpha0_deg} +/- {alphav_deg} deg passes {} deg: angles of attack \
                     must stay within ±90 degrees",
                    crate::signal::plausibility::MAX_ANGLE_DEG
                ),
            ));
        }
        Ok(Self {
            alpha0_rad: alpha0_deg.to_radians(),
            alphav_rad: alphav_deg.to_radians(),
            reduced_frequency: k,
        })
    }

    /// Validates an oscillation given in radians as [`PitchOscillation::from_degrees`] does
    /// (faults named and valued in degrees, as users give them); the radians are kept as
    /// given.
    pub fn from_radians(alpha0_rad: f64, alphav_rad: f64, k: f64) -> crate::Result<Self> {
        Self::from_degrees(alpha0_rad.to_degrees(), alphav_rad.to_degrees(), k)?;
        Ok(Self {
            alpha0_rad,
            alphav_rad,
            reduced_frequency: k,
        })
    }
}
