//! What a measured oscillating-airfoil record can plausibly hold, in one table, checked the
//! same way for every reader: a value past these limits is almost always a unit or a column
//! mix-up (degrees in a radians column, C_L in percent, time in milliseconds), and a wrong unit
//! gives numbers that look like results. Each refusal names the value and the likely cause.
//!
//! | quantity | limit | the usual cause past it |
//! |---|---|---|
//! | peak angle of attack `|α0| + αv` | below [`MAX_ANGLE_DEG`] (90 deg) | degrees in a radians column |
//! | peak of a force coefficient (`cl`, `cn`, `cd`, `cc`, `ct`) | at most [`MAX_FORCE_COEFFICIENT`] (5) | percent, or a force in newtons |
//! | peak of the moment coefficient `cm` | at most [`MAX_MOMENT_COEFFICIENT`] (1) | percent, or a moment in N m |
//! | reduced frequency `k` | [`MIN_REDUCED_FREQUENCY`] (0.001) to [`MAX_REDUCED_FREQUENCY`] (2) | time in ms, frequency in rad/s for Hz, the chord for the semi-chord |
//! | a force coefficient's swing per radian of motion, `range / (2 αv)` | at most [`MAX_LOOP_SLOPE_PER_RAD`] (60) | an α column that does not describe the motion (constant, or radians in a degrees column) |
//!
//! The peaks are the harmonic series' mean plus half the loop's range (or the first
//! harmonics' amplitudes where the range is not known). The 72 readable Glasgow 1991 runs and
//! the McAlister 1982 phase frames (`../shared/data`) stay well inside every limit: peaks of
//! C_N 2.9, C_L 2.6, |C_M| 0.62, k from 0.0097 to 0.17, swings of at most 9.5 per radian.

use crate::error::{data_error, Result};
use std::path::Path;

/// Largest peak angle of attack `|α0| + αv` of a record, degrees.
pub const MAX_ANGLE_DEG: f64 = 90.0;
/// Largest magnitude of a force coefficient (lift, normal, drag, chord force).
pub const MAX_FORCE_COEFFICIENT: f64 = 5.0;
/// Largest magnitude of the pitching-moment coefficient.
pub const MAX_MOMENT_COEFFICIENT: f64 = 1.0;
/// Smallest reduced frequency of an oscillation: below it a loop has no hysteresis to fit
/// and is a static polar.
pub const MIN_REDUCED_FREQUENCY: f64 = 1e-3;
/// Largest reduced frequency of an oscillation `k = ω b / U`; dynamic-stall tests stay below
/// about 0.3, and the model's apparent-mass terms dominate past 1.
pub const MAX_REDUCED_FREQUENCY: f64 = 2.0;
/// Largest swing of a force coefficient per radian of motion, `range / (2 αv)`: about ten
/// times the thin-airfoil lift slope 2π.
pub const MAX_LOOP_SLOPE_PER_RAD: f64 = 60.0;

/// The limit on the magnitude of coefficient `name` (`cm` the moment's, any other a force's).
pub fn coefficient_limit(name: &str) -> f64 {
    if name == "cm" {
        MAX_MOMENT_COEFFICIENT
    } else {
        MAX_FORCE_COEFFICIENT
    }
}

/// Refuses a coefficient whose peak magnitude `peak` passes [`coefficient_limit`], naming
/// the file, line and column.
pub fn check_coefficient_peak(path: &Path, line: u64, name: &str, peak: f64) -> Result<()> {
    let limit = coefficient_limit(name);
    if peak.abs() > limit {
        return Err(data_error(
            path,
            line,
            Some(name),
            format!(
                "{name} reaches {peak:.4}, beyond what an airfoil produces (|{name}| <= {limit}): \
                 is it in percent, or a force or moment rather than its coefficient?"
            ),
        ));
    }
    Ok(())
}

/// Why a reduced frequency `k` is no dynamic-stall oscillation's, with the likely causes:
/// `None` when it lies in [`MIN_REDUCED_FREQUENCY`]..=[`MAX_REDUCED_FREQUENCY`].
pub fn reduced_frequency_problem(k: f64) -> Option<String> {
    if !k.is_finite() {
        Some("the reduced frequency must be a finite number".into())
    } else if k > MAX_REDUCED_FREQUENCY {
        Some(format!(
            "a reduced frequency k = ω b / U above {MAX_REDUCED_FREQUENCY} is no dynamic-stall \
             test: is ω in rad/s where Hz was meant, the chord given for the semi-chord, or the \
             speed in the wrong unit?"
        ))
    } else if k < MIN_REDUCED_FREQUENCY {
        Some(format!(
            "a reduced frequency below {MIN_REDUCED_FREQUENCY} is a static polar, not an \
             oscillation (k <= 0 is none): is a time column in milliseconds rather than seconds?"
        ))
    } else {
        None
    }
}

/// Refuses a reduced frequency that [`reduced_frequency_problem`] finds fault with, naming
/// the parameter `name`.
pub fn check_reduced_frequency(name: &str, k: f64) -> Result<()> {
    match reduced_frequency_problem(k) {
        Some(reason) => Err(crate::error::invalid(name, k, &reason)),
        None => Ok(()),
    }
}

/// Refuses a motion whose peak angle passes [`MAX_ANGLE_DEG`]; `in_radians` says the file's
/// column was read as radians, so the message gives the degrees reading too.
pub fn check_motion_peak(
    path: &Path,
    alpha0_rad: f64,
    alphav_rad: f64,
    in_radians: bool,
) -> Result<()> {
    let peak_deg = (alpha0_rad.abs() + alphav_rad.abs()).to_degrees();
    if peak_deg < MAX_ANGLE_DEG {
        return Ok(());
    }
    let hint = if in_radians {
        format!(
            ": the column is read as radians; as degrees it would be {:.3} +/- {:.3} deg, so it is \
             likely in degrees (name it alpha_deg)",
            alpha0_rad, alphav_rad
        )
    } else {
        String::new()
    };
    Err(data_error(
        path,
        1,
        Some(if in_radians { "alpha_rad" } else { "alpha_deg" }),
        format!(
            "the motion is {:.1} +/- {:.1} deg, past the {MAX_ANGLE_DEG} deg an airfoil in forward \
             flow can have{hint}",
            alpha0_rad.to_degrees(),
            alphav_rad.to_degrees()
        ),
    ))
}

/// Refuses a force coefficient whose swing `range` is out of all proportion to the motion's
/// amplitude `alphav_rad` (more than [`MAX_LOOP_SLOPE_PER_RAD`] per radian); `alpha_in_degrees`
/// says the α column was read as degrees, so the message gives the radians reading too.
pub fn check_swing_against_motion(
    path: &Path,
    name: &str,
    range: f64,
    alphav_rad: f64,
    alpha_in_degrees: bool,
) -> Result<()> {
    if name == "cm" || !range.is_finite() {
        return Ok(());
    }
    if range <= MAX_LOOP_SLOPE_PER_RAD * 2.0 * alphav_rad.abs() {
        return Ok(());
    }
    // Radians in a degrees column: the amplitude read as radians is 57.3 times larger.
    let as_radians = alphav_rad.abs().to_degrees();
    let hint = if alpha_in_degrees && range <= MAX_LOOP_SLOPE_PER_RAD * 2.0 * as_radians {
        format!(
            "; if the alpha column is in radians, the amplitude is {:.3} deg (name it alpha_rad)",
            alphav_rad.to_degrees().to_degrees()
        )
    } else {
        String::new()
    };
    Err(data_error(
        path,
        1,
        Some(name),
        format!(
            "{name} swings by {range:.4} while the motion's amplitude is {} deg: no airfoil \
             responds so to so small a motion (at most {MAX_LOOP_SLOPE_PER_RAD} per radian), so \
             the alpha column does not describe the motion{hint}",
            if alphav_rad.to_degrees().abs() >= 1e-3 {
                format!("{:.4}", alphav_rad.to_degrees())
            } else {
                format!("{:.2e}", alphav_rad.to_degrees())
            }
        ),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_limits_pass_the_thesis_cases_and_refuse_unit_slips() {
        let p = Path::new("t.csv");
        // Table 6 case 6 (14.7 +/- 14.0 deg; thesis Appendix B) is well inside.
        assert!(check_motion_peak(p, 14.7f64.to_radians(), 14.0f64.to_radians(), true).is_ok());
        // The same numbers read as radians are 842 +/- 802 deg.
        let e = check_motion_peak(p, 14.7, 14.0, true)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("14.700 +/- 14.000 deg") && e.contains("alpha_deg"),
            "{e}"
        );
        // C_L of Table 7 case 1 (C0 0.632) passes; the same in percent does not.
        assert!(check_coefficient_peak(p, 2, "cl", 0.632 + 0.75).is_ok());
        assert!(check_coefficient_peak(p, 2, "cl", 63.2).is_err());
        assert!(check_coefficient_peak(p, 2, "cm", -1.2).is_err());
        // Table 6's frequencies 0.104-0.253 pass; ms for s gives a thousandth of them.
        assert!(check_reduced_frequency("k", 0.104).is_ok());
        assert!(check_reduced_frequency("k", 0.104e-3).is_err());
        assert!(check_reduced_frequency("k", 50.0).is_err());
        // A thin-airfoil loop (2π per radian over ±10 deg) passes; a constant α does not.
        let av = 10f64.to_radians();
        assert!(check_swing_against_motion(p, "cl", 2.0 * av * 6.3, av, true).is_ok());
        assert!(check_swing_against_motion(p, "cl", 1.57, 3e-19, true).is_err());
        // Radians in a degrees column: 0.17 "deg" of amplitude is 9.9 deg.
        let e = check_swing_against_motion(p, "cl", 1.5, 0.1728f64.to_radians(), true)
            .unwrap_err()
            .to_string();
        assert!(e.contains("9.901 deg"), "{e}");
    }
}
