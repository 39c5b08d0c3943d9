//! Where the right-hand side kinks: the stall-station angle crossing a break point of the
//! static curves, where the slope of a deviation `ΔC(α)` jumps.
//!
//! The right-hand side is continuous there (see the module documentation of
//! [`crate::flutter::time_domain`]), its Jacobian is not. An integration that steps onto each
//! crossing ([`crate::numeric::dopri::integrate_across_kinks`] with
//! [`TimeDomainModel::first_kink`]) keeps every step on one smooth piece, and the Jacobian at
//! a stage lying on a break is the one of the side the flow moves into
//! ([`TimeDomainModel::jacobian_along`]).

use super::{RMode, TimeDomainModel, STATES};
use crate::numeric::dopri::AcceptedStep;

/// How near a break the stall-station angle must be (radians) for the Jacobian to be taken
/// on the side the flow moves into rather than the side the angle is on: above the error with
/// which a step cut short lands on the break.
const ON_BREAK_RAD: f64 = 1e-8;

/// Samples of the stall-station angle inside a step whose angle turns (its rate changes
/// sign), where a break can be crossed and crossed back.
const TURN_SAMPLES: usize = 4;

impl TimeDomainModel {
    /// The break points of both static curves ([`crate::aero::StaticCurve::break_angles`],
    /// radians), stall-free models having none: built once, in [`TimeDomainModel::new`].
    pub(super) fn break_points(&self) -> Vec<f64> {
        let aero = &self.equations.aero;
        if !self.equations.stall {
            return Vec::new();
        }
        let mut angles = aero.lift.static_curve.break_angles();
        angles.extend(aero.moment.static_curve.break_angles());
        angles
    }

    /// The stall-station angles at which the right-hand side kinks (radians).
    pub(crate) fn break_angles(&self) -> &[f64] {
        &self.break_angles_rad
    }

    /// The rate of the stall-station angle for the state rate `rate`.
    fn angle_rate(&self, rate: &[f64; STATES]) -> f64 {
        self.stall_station_angle(rate) - self.equations.root_angle_rad
    }

    /// The first time inside `step` at which the stall-station angle of its dense output
    /// crosses a break point of a static curve, if it crosses one.
    pub fn first_kink(&self, step: &AcceptedStep<STATES>) -> Option<f64> {
        let angle_at = |t: f64| self.stall_station_angle(&step.state_at(t));
        let (a0, a1) = (
            self.stall_station_angle(step.y0),
            self.stall_station_angle(step.y1),
        );
        let turns =
            self.angle_rate(step.rate_at_start()) * self.angle_rate(step.rate_at_end()) < 0.0;
        let pieces = if turns { TURN_SAMPLES } else { 1 };
        let span = step.t1 - step.t0;
        let mut start = (step.t0, a0);
        for i in 1..=pieces {
            let end = if i == pieces {
                (step.t1, a1)
            } else {
                let t = step.t0 + span * i as f64 / pieces as f64;
                (t, angle_at(t))
            };
            let first = self
                .break_angles_rad
                .iter()
                .filter(|&&b| (start.1 - b) * (end.1 - b) < 0.0)
                .map(|&b| {
                    crossing(
                        |t| angle_at(t) - b,
                        (start.0, start.1 - b),
                        (end.0, end.1 - b),
                    )
                })
                .min_by(f64::total_cmp);
            if first.is_some() {
                return first;
            }
            start = end;
        }
        None
    }

    /// `∂f/∂y` at `y` ([`TimeDomainModel::jacobian`]), taken on a break point of a static
    /// curve on the side the state's direction `direction` moves the angle into (the
    /// direction in which an integration step lies from `y`: [`crate::numeric::dopri::Tangent`]).
    pub fn jacobian_along(&self, y: &[f64; STATES], direction: &[f64; STATES]) -> super::Jacobian {
        let alpha = self.stall_station_angle(y);
        let on_break = self
            .break_angles_rad
            .iter()
            .any(|b| (alpha - b).abs() <= ON_BREAK_RAD);
        if !on_break {
            return self.jacobian(y);
        }
        let rate = self.angle_rate(direction);
        if self.r_mode == RMode::Instantaneous && rate != 0.0 {
            // The dual numbers take the side the angle is on: a state moved along the
            // direction until the angle is past the break (by twice the tolerance).
            let s = 2.0 * ON_BREAK_RAD / rate.abs();
            let moved: [f64; STATES] = std::array::from_fn(|i| y[i] + s * direction[i]);
            return self.jacobian(&moved);
        }
        self.jacobian_with_slopes_at(y, alpha + 2.0 * ON_BREAK_RAD * rate.signum())
    }
}

/// The time in `(a.0, b.0)` at which `g` vanishes, `a` and `b` being `(t, g(t))` at the two
/// ends, of opposite signs: regula falsi with the Illinois modification (a 20-line root on
/// the integration's hot path, where argmin's Brent solver would build an executor and its
/// state two or three times a period).
pub(crate) fn crossing(g: impl Fn(f64) -> f64, a: (f64, f64), b: (f64, f64)) -> f64 {
    let (mut ta, mut ga) = a;
    let (mut tb, mut gb) = b;
    for _ in 0..60 {
        let t = tb - gb * (tb - ta) / (gb - ga);
        let gt = g(t);
        if gt == 0.0 || (tb - ta).abs() <= 1e-14 * tb.abs().max(1.0) {
            return t;
        }
        if gt * gb < 0.0 {
            (ta, ga) = (tb, gb);
        } else {
            ga *= 0.5;
        }
        (tb, gb) = (t, gt);
        if gt.abs() <= 1e-15 {
            return t;
        }
    }
    tb
}
