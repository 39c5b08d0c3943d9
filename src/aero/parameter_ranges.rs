//! The physical range of every parameter a fit file may hold, and the checks of a fit
//! file's sections against them.

use super::coefficients::RParabolas;
use super::fit_table::ForceSection;
use crate::error::{finite, invalid, Result};

/// The physical range of each ONERA parameter, in the order `a0` (/rad), `alpha1` (rad), `b1`
/// (/rad), `r10, r12, r20, r22, r30, r32`, then `alpha2, b2, alpha3, b3, alpha4, b4` of the
/// further hinges, the value at zero angle `cz0` (a lift within ±1, the zero-lift angle
/// of a strongly cambered airfoil; a moment within ±0.3) and the linear coefficients `s1, s2,
/// s3, lambda1, lambda2`: what a fit file may hold and the bounds of the dynamic fit. A lift slope above 20 /rad (three times thin-airfoil theory's 2π) or a
/// post-stall deviation slope above 100 /rad is no airfoil's; `r20` must be positive (eq 3.4
/// loses its stiffness at zero); the stall angle lies within 0.5-40 deg. The moment's static
/// slope (the aerodynamic centre's offset from the quarter chord) may be of either sign and
/// is bounded by [`MOMENT_SLOPE_LIMIT_PER_RAD`] instead of the first range.
pub const PARAMETER_RANGES: [(f64, f64); 21] = [
    (0.01, 20.0),
    (
        0.5 * std::f64::consts::PI / 180.0,
        40.0 * std::f64::consts::PI / 180.0,
    ),
    (0.0, 100.0),
    (0.0, 20.0),
    (-20.0, 20.0),
    (1e-3, 20.0),
    (-20.0, 20.0),
    (-50.0, 50.0),
    (-50.0, 50.0),
    // Further hinges: angles in the stall angle's range, slope changes of either sign.
    (
        0.5 * std::f64::consts::PI / 180.0,
        40.0 * std::f64::consts::PI / 180.0,
    ),
    (-100.0, 100.0),
    (
        0.5 * std::f64::consts::PI / 180.0,
        40.0 * std::f64::consts::PI / 180.0,
    ),
    (-100.0, 100.0),
    (
        0.5 * std::f64::consts::PI / 180.0,
        40.0 * std::f64::consts::PI / 180.0,
    ),
    (-100.0, 100.0),
    (-ZERO_ANGLE_LIFT_LIMIT, ZERO_ANGLE_LIFT_LIMIT),
    // Linear coefficients: s1, s2, s3 within a few times thin-airfoil theory's (at most π);
    // the lag's pole positive (theory 0.15, Jones's 0.09-0.3) and its high-frequency value
    // C(∞) within 0-1 (theory 0.5-0.55).
    (-20.0, 20.0),
    (-20.0, 20.0),
    (-20.0, 20.0),
    (0.01, 2.0),
    (0.0, 1.0),
];

/// Largest magnitude of the lift's value at zero angle `C_L0` (a zero-lift angle of about
/// -9 deg at 2π: beyond any airfoil's camber).
pub const ZERO_ANGLE_LIFT_LIMIT: f64 = 1.0;

/// Largest magnitude of the moment's value at zero angle `C_M0` (cambered airfoils reach
/// about -0.1).
pub const ZERO_ANGLE_MOMENT_LIMIT: f64 = 0.3;

/// Largest magnitude of the moment's static slope, /rad (the lift slope's range).
pub const MOMENT_SLOPE_LIMIT_PER_RAD: f64 = 20.0;

fn in_range(name: &str, v: f64, (lo, hi): (f64, f64), unit: &str, why: &str) -> Result<()> {
    if v < lo || v > hi {
        return Err(invalid(
            name,
            v,
            &format!("must lie in [{lo}, {hi}]{unit}: {why}"),
        ));
    }
    Ok(())
}

pub(super) fn validate_section<R>(name: &str, s: &ForceSection<R>) -> Result<()> {
    for (key, v) in [
        ("s1", s.s1),
        ("s2", s.s2),
        ("s3", s.s3),
        ("lambda1", s.lambda1),
        ("lambda2", s.lambda2),
        ("slope_per_rad", s.slope_per_rad),
        ("stall_angle_deg", s.stall_angle_deg),
        ("post_stall_slope_per_rad", s.post_stall_slope_per_rad),
        ("zero_angle_coefficient", s.zero_angle_coefficient),
    ] {
        finite(&format!("{name}.{key}"), v)?;
    }
    let limit = if name.ends_with("moment") {
        ZERO_ANGLE_MOMENT_LIMIT
    } else {
        ZERO_ANGLE_LIFT_LIMIT
    };
    in_range(
        &format!("{name}.zero_angle_coefficient"),
        s.zero_angle_coefficient,
        (-limit, limit),
        "",
        "the static curve's value at zero angle comes from camber",
    )?;
    if s.lambda1 <= 0.0 {
        return Err(invalid(
            &format!("{name}.lambda1"),
            s.lambda1,
            "the lag pole must be positive",
        ));
    }
    let r = PARAMETER_RANGES;
    if name.ends_with("moment") {
        let l = MOMENT_SLOPE_LIMIT_PER_RAD;
        in_range(
            &format!("{name}.slope_per_rad"),
            s.slope_per_rad,
            (-l, l),
            " /rad",
            "the moment's static slope is the aerodynamic centre's offset times the lift slope",
        )?;
    } else {
        in_range(
            &format!("{name}.slope_per_rad"),
            s.slope_per_rad,
            r[0],
            " /rad",
            "a lift slope is positive and near 2π",
        )?;
    }
    in_range(
        &format!("{name}.stall_angle_deg"),
        s.stall_angle_deg,
        (r[1].0.to_degrees(), r[1].1.to_degrees()),
        " deg",
        "the stall angle of the symmetric static curve",
    )?;
    in_range(
        &format!("{name}.post_stall_slope_per_rad"),
        s.post_stall_slope_per_rad,
        r[2],
        " /rad",
        "the deviation slope b1 is not negative and of the order of the lift slope",
    )?;
    validate_further_breaks(name, s)?;
    validate_negative_breaks(name, s)
}

/// The further break points above the stall angle: at most `MAX_HINGES - 1`, increasing,
/// each slope change of the order of the lift slope.
fn validate_further_breaks<R>(name: &str, s: &ForceSection<R>) -> Result<()> {
    let r = PARAMETER_RANGES;
    let further = &s.further_break_points;
    if further.len() > crate::aero::MAX_HINGES - 1 {
        return Err(invalid(
            &format!("{name}.further_break_points"),
            further.len() as f64,
            &format!(
                "at most {} further break points (a curve of {} hinges)",
                crate::aero::MAX_HINGES - 1,
                crate::aero::MAX_HINGES
            ),
        ));
    }
    let mut previous = s.stall_angle_deg;
    for (j, b) in further.iter().enumerate() {
        let key = format!("{name}.further_break_points[{j}]");
        finite(&format!("{key}.angle_deg"), b.angle_deg)?;
        finite(&format!("{key}.slope_per_rad"), b.slope_per_rad)?;
        if b.angle_deg <= previous || b.angle_deg > r[1].1.to_degrees() {
            return Err(invalid(
                &format!("{key}.angle_deg"),
                b.angle_deg,
                &format!(
                    "break points lie above the stall angle and the one before ({previous} deg), at most {} deg",
                    r[1].1.to_degrees()
                ),
            ));
        }
        in_range(
            &format!("{key}.slope_per_rad"),
            b.slope_per_rad,
            (-r[2].1, r[2].1),
            " /rad",
            "a change of the deviation's slope of the order of the lift slope",
        )?;
        previous = b.angle_deg;
    }
    Ok(())
}

/// The negative stall's break points: at most `MAX_HINGES`, below zero and decreasing, the
/// first slope not negative (like b1).
fn validate_negative_breaks<R>(name: &str, s: &ForceSection<R>) -> Result<()> {
    let r = PARAMETER_RANGES;
    let negative = &s.negative_break_points;
    if negative.len() > crate::aero::MAX_HINGES {
        return Err(invalid(
            &format!("{name}.negative_break_points"),
            negative.len() as f64,
            &format!("at most {} negative break points", crate::aero::MAX_HINGES),
        ));
    }
    let mut previous = 0.0;
    for (j, b) in negative.iter().enumerate() {
        let key = format!("{name}.negative_break_points[{j}]");
        finite(&format!("{key}.angle_deg"), b.angle_deg)?;
        finite(&format!("{key}.slope_per_rad"), b.slope_per_rad)?;
        if b.angle_deg >= previous || b.angle_deg < -r[1].1.to_degrees() {
            return Err(invalid(
                &format!("{key}.angle_deg"),
                b.angle_deg,
                &format!(
                    "negative break points lie below zero and the one before ({previous} deg), at least -{} deg",
                    r[1].1.to_degrees()
                ),
            ));
        }
        let range = if j == 0 {
            (0.0, r[2].1)
        } else {
            (-r[2].1, r[2].1)
        };
        in_range(
            &format!("{key}.slope_per_rad"),
            b.slope_per_rad,
            range,
            " /rad",
            if j == 0 {
                "the negative stall's deviation slope is not negative, like b1"
            } else {
                "a change of the deviation's slope of the order of the lift slope"
            },
        )?;
        previous = b.angle_deg;
    }
    Ok(())
}

pub(super) fn validate_r(name: &str, p: &RParabolas) -> Result<()> {
    for (key, v) in [
        ("r10", p.r10),
        ("r12", p.r12),
        ("r20", p.r20),
        ("r22", p.r22),
        ("r30", p.r30),
        ("r32", p.r32),
    ] {
        finite(&format!("{name}.{key}"), v)?;
    }
    let r = PARAMETER_RANGES;
    for (i, key, v) in [
        (3, "r10", p.r10),
        (4, "r12", p.r12),
        (5, "r20", p.r20),
        (6, "r22", p.r22),
        (7, "r30", p.r30),
        (8, "r32", p.r32),
    ] {
        in_range(
            &format!("{name}.{key}"),
            v,
            r[i],
            "",
            if key == "r20" {
                "r2 = r20² must not vanish at zero deviation (eq 3.4 would lose its stiffness)"
            } else {
                "the range of the ONERA r-parabolas"
            },
        )?;
    }
    Ok(())
}
