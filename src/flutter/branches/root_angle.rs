//! Following a limit cycle of fixed stall-station amplitude in root angle: pseudo-arclength
//! continuation in `(x, q̃2s, θR)`, through turning points in the root angle.

use super::*;
use crate::aero::AirfoilModel;
use crate::error::{invalid, Error, Result};
use crate::flutter::harmonic_balance::unknown;
use crate::flutter::harmonic_balance::FlutterModel;
use crate::numeric::arclength::{
    bordered_newton, branch_tangent, follow, norm, Arclength, Continuation, ContinuationEnd,
};
use crate::numeric::without_float_noise;
use crate::structure::Wing;

/// A limit cycle at a root angle: a point of the flutter boundary, or of a branch followed in
/// root angle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RootAnglePoint {
    /// Root angle of attack `θR`, radians.
    pub root_angle_rad: f64,
    /// The limit cycle there (its stall-station amplitude is the branch's).
    pub cycle: LimitCyclePoint,
}

/// Root angles from `from_rad` towards `to_rad` on the grid `from_rad + i step_rad` (radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RootAngleGrid {
    /// First root angle, radians.
    pub from_rad: f64,
    /// Last root angle, radians (below `from_rad` to go down).
    pub to_rad: f64,
    /// Grid step, radians (positive).
    pub step_rad: f64,
}

/// The limit cycle of stall-station amplitude `amplitude_rad` followed in root angle from
/// its onset at `from_rad` (see [`flutter_onset_of`]) towards `to_rad`, reported on the grid
/// `from_rad + i step_rad` (a grid angle the branch passes twice, across a turning point,
/// gets two points). One plain step in the root angle, then pseudo-arclength continuation in
/// `z = (q̃1o, q̃2o, q̃1s, q̃1c, kα, k, q̃2s, θR)` on eqs 3.144-3.149 with the amplitude
/// equation: secant predictor, corrector Newton with the exact Jacobian (`∂F/∂θR` by dual
/// numbers), each step at most one grid step in the root angle and halved up to six times at
/// sharp turns; the grid points are solved exactly (αv given) from the secant between the
/// continuation points around them.
///
/// Stops when the branch passes `to_rad`, turns back past `from_rad`, leaves the speeds up
/// to `settings.max_speed_mps`, or after `64 |to - from| / step` steps. Unlike
/// [`flutter_boundary_of`], which searches for the lowest-speed cycle at every root angle,
/// this keeps to one branch: where a lower branch appears, the two part. Returns the points
/// and, when the branch stopped short of `to_rad`, why ([`RootAngleBranchEnd`]).
pub fn root_angle_branch(
    wing: &Wing,
    aero: AirfoilModel,
    amplitude_rad: f64,
    grid: RootAngleGrid,
    wanted: BranchFamily,
    settings: &BranchSettings,
) -> Result<(Vec<RootAnglePoint>, Option<RootAngleBranchEnd>)> {
    let RootAngleGrid {
        from_rad,
        to_rad,
        step_rad,
    } = grid;
    if !(step_rad.is_finite() && step_rad > 0.0) {
        return Err(invalid("root angle step", step_rad, "must be positive"));
    }
    crate::error::finite("root angle", to_rad)?;
    let onset = flutter_onset_of(wing, aero, from_rad, amplitude_rad, wanted, settings)?;
    let first = RootAnglePoint {
        root_angle_rad: from_rad,
        cycle: onset,
    };
    if (to_rad - from_rad).abs() < 1e-15 {
        return Ok((vec![first], None));
    }
    let mut walk = RootAngleWalk {
        base: FlutterModel::new(wing, aero, from_rad)?,
        onset,
        amplitude_rad,
        grid,
        direction: (to_rad - from_rad).signum(),
        settings,
        points: vec![first],
    };
    let stop = walk.run();
    let out = walk.points;
    let end = stop.map(|stop| RootAngleBranchEnd {
        amplitude_rad,
        from_rad,
        stop,
    });
    Ok((out, end))
}

/// Why a branch followed in root angle stopped short of its last angle (printed in words).
#[derive(Debug)]
pub struct RootAngleBranchEnd {
    /// The branch's stall-station amplitude, radians.
    pub amplitude_rad: f64,
    /// Its first root angle, radians.
    pub from_rad: f64,
    /// What stopped it.
    pub stop: RootAngleStop,
}

/// What stops a branch followed in root angle.
#[derive(Debug)]
pub enum RootAngleStop {
    /// It turns back at `farthest_rad` and returns past the first root angle.
    TurnsBack {
        /// The largest root angle reached along the direction of travel, radians.
        farthest_rad: f64,
    },
    /// It leaves the speed range searched.
    LeftSpeedRange {
        /// Root angle where it does, radians.
        at_rad: f64,
        /// The speed there, m/s.
        speed_mps: f64,
        /// The range's top, m/s.
        max_speed_mps: f64,
    },
    /// Its last two points coincide (no direction to go on in).
    PointsCoincide {
        /// Root angle where they do, radians.
        at_rad: f64,
    },
    /// The step budget ran out.
    StepBudget {
        /// Root angle reached, radians.
        at_rad: f64,
        /// The budget, steps.
        steps: usize,
    },
    /// A step failed (its error names the last good point), or the branch cannot leave a
    /// zero root angle.
    Failed(Error),
}

impl std::fmt::Display for RootAngleBranchEnd {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let why = match &self.stop {
            RootAngleStop::Failed(e) => return write!(f, "{e}"),
            RootAngleStop::TurnsBack { farthest_rad } => format!(
                "beyond {:.2} deg: the branch turns back there and returns past the first root angle",
                farthest_rad.to_degrees()
            ),
            RootAngleStop::LeftSpeedRange {
                at_rad,
                speed_mps,
                max_speed_mps,
            } => format!(
                "beyond {:.2} deg root angle, where the branch leaves the speed range ({speed_mps:.1} m/s, above {max_speed_mps} m/s)",
                at_rad.to_degrees()
            ),
            RootAngleStop::PointsCoincide { at_rad } => format!(
                "beyond {:.2} deg root angle, where the branch's last two points coincide",
                at_rad.to_degrees()
            ),
            RootAngleStop::StepBudget { at_rad, steps } => format!(
                "beyond {:.2} deg root angle: the step budget ({steps} steps) ran out",
                at_rad.to_degrees()
            ),
        };
        write!(
            f,
            "the {}-deg cycle followed in root angle from {:.2} deg: nothing found {why}",
            without_float_noise(self.amplitude_rad.to_degrees()),
            self.from_rad.to_degrees()
        )
    }
}

/// One branch's continuation in root angle from its onset: the equations at any root angle,
/// the grid and the direction of travel.
struct RootAngleWalk<'a> {
    base: FlutterModel,
    onset: LimitCyclePoint,
    amplitude_rad: f64,
    grid: RootAngleGrid,
    /// +1 up the root angle, -1 down.
    direction: f64,
    settings: &'a BranchSettings,
    /// The branch's points so far, the onset first.
    points: Vec<RootAnglePoint>,
}

impl RootAngleWalk<'_> {
    /// The equations at root angle `theta`.
    fn at(&self, theta: f64) -> FlutterModel {
        let mut m = self.base.clone();
        m.root_angle_rad = theta;
        m
    }

    /// The cycle of the branch's amplitude at exactly `theta`, from the guess `(x, q̃2s)`.
    fn exact_at(&self, theta: f64, x: [f64; 6], q2s: f64) -> Result<RootAnglePoint> {
        self.at(theta)
            .solve_at_amplitude(x, q2s, self.amplitude_rad, self.settings.newton(40))
            .map(|p| RootAnglePoint {
                root_angle_rad: theta,
                cycle: LimitCyclePoint::of(p),
            })
    }

    /// Why the branch stopped on a failed step: from a zero root angle past divergence, that;
    /// else the step that failed, after the last good point.
    fn failed(&self, e: Error) -> RootAngleStop {
        RootAngleStop::Failed(
            leaving_the_symmetric_wing(&self.base, &self.onset, self.amplitude_rad)
                .unwrap_or_else(|| continuation_error(&self.points, e)),
        )
    }

    /// The grid's `i`-th root angle along the direction of travel.
    fn grid_angle(&self, i: i64) -> f64 {
        self.grid.from_rad + self.direction * self.grid.step_rad * i as f64
    }

    /// Follows the branch, pushing its grid points to `points`; `None` when it reaches the
    /// last angle.
    fn run(&mut self) -> Option<RootAngleStop> {
        let (from_rad, to_rad, step_rad) =
            (self.grid.from_rad, self.grid.to_rad, self.grid.step_rad);
        let second = match self.second_point() {
            Ok(q) => q,
            Err(e) => return Some(self.failed(e)),
        };
        let (first, next) = (pack(&self.points[0]), pack(&second));
        if (second.root_angle_rad - self.grid_angle(1)).abs() < 1e-12 {
            self.points.push(second);
        }
        let ds_max = 4.0 * norm(&std::array::from_fn::<f64, 8, _>(|i| next[i] - first[i]));
        let mut arc = Arclength::new(first, next, ds_max / 4.0, ds_max, 6);
        let budget = (64.0 * (to_rad - from_rad).abs() / step_rad).ceil() as usize + 8;
        let at_rad = |arc: &Arclength<8>| arc.current[unknown::ROOT_ANGLE];
        match follow(&mut arc, budget, self) {
            ContinuationEnd::Stopped(stop) => stop,
            ContinuationEnd::Failed(e) => Some(self.failed(e)),
            ContinuationEnd::PointsCoincide => Some(RootAngleStop::PointsCoincide {
                at_rad: at_rad(&arc),
            }),
            ContinuationEnd::StepBudget => Some(RootAngleStop::StepBudget {
                at_rad: at_rad(&arc),
                steps: budget,
            }),
        }
    }

    /// The second point: the next grid angle, by a plain step from the onset (a shorter one
    /// if need be, down to a 32nd of the grid step).
    fn second_point(&self) -> Result<RootAnglePoint> {
        let mut step = self.direction * self.grid.step_rad;
        let p = self.onset.point;
        loop {
            match self.exact_at(self.grid.from_rad + step, p.x, p.q2s) {
                Ok(q) => return Ok(q),
                Err(e) if step.abs() < self.grid.step_rad / 32.0 => return Err(e),
                Err(_) => step *= 0.5,
            }
        }
    }

    /// The grid angles the step from `cur` to `z` crossed, in the order met, each solved
    /// exactly from the secant between them (not the grid angle the step started on: it was
    /// reported when reached), pushed to the branch's points.
    fn grid_points_between(&mut self, cur: &[f64; 8], z: &[f64; 8]) -> Result<()> {
        let (from_rad, to_rad, step_rad) =
            (self.grid.from_rad, self.grid.to_rad, self.grid.step_rad);
        let direction = self.direction;
        let (a, b) = (
            (cur[unknown::ROOT_ANGLE] - from_rad) * direction,
            (z[unknown::ROOT_ANGLE] - from_rad) * direction,
        );
        let i_of = |s: f64| s / step_rad;
        let mut crossed: Vec<i64> = if b > a {
            ((i_of(a).floor() as i64 + 1)..=(i_of(b).floor() as i64)).collect()
        } else {
            ((i_of(b).ceil() as i64)..=(i_of(a).ceil() as i64 - 1))
                .rev()
                .collect()
        };
        crossed.retain(|&i| {
            i >= 0
                && self.grid_angle(i) * direction <= to_rad * direction + 1e-12
                && (self.grid_angle(i) - cur[unknown::ROOT_ANGLE]).abs() > 1e-12
        });
        for i in crossed {
            let theta = self.grid_angle(i);
            let w = (theta - cur[unknown::ROOT_ANGLE])
                / (z[unknown::ROOT_ANGLE] - cur[unknown::ROOT_ANGLE]);
            let y: [f64; 8] = std::array::from_fn(|j| cur[j] + w * (z[j] - cur[j]));
            let point = self.exact_at(
                theta,
                std::array::from_fn(|j| y[j]),
                y[unknown::TORSION_AMPLITUDE],
            )?;
            self.points.push(point);
        }
        Ok(())
    }
}

impl Continuation<8> for RootAngleWalk<'_> {
    /// Why it stopped short of the last angle; `None` when it reached it.
    type Stop = Option<RootAngleStop>;
    type Error = Error;

    /// `Some(None)` past the last angle, `Some(Some(why))` turned back past the first or out
    /// of the speed range.
    fn ended(&mut self, cur: &[f64; 8]) -> Option<Option<RootAngleStop>> {
        let (from_rad, to_rad) = (self.grid.from_rad, self.grid.to_rad);
        let along = (cur[unknown::ROOT_ANGLE] - from_rad) * self.direction;
        if along >= (to_rad - from_rad).abs() - 1e-12 {
            return Some(None);
        }
        if along < -self.grid.step_rad {
            let farthest = self
                .points
                .iter()
                .map(|p| p.root_angle_rad * self.direction)
                .fold(f64::NEG_INFINITY, f64::max)
                * self.direction;
            return Some(Some(RootAngleStop::TurnsBack {
                farthest_rad: farthest,
            }));
        }
        let speed = self.base.omega_alpha * self.base.semichord / cur[unknown::K_ALPHA];
        if speed > self.settings.max_speed_mps {
            return Some(Some(RootAngleStop::LeftSpeedRange {
                at_rad: cur[unknown::ROOT_ANGLE],
                speed_mps: speed,
                max_speed_mps: self.settings.max_speed_mps,
            }));
        }
        None
    }

    /// The branch's tangent at the current point (the secant only orients it: a secant over
    /// a long step can cut across a nearby fold, and a hyperplane normal to it then meets the
    /// branch only far away), at most one grid step in the root angle.
    fn direction(&self, arc: &Arclength<8>, secant: &[f64; 8]) -> ([f64; 8], f64) {
        let at = |theta: f64| self.at(theta);
        let t = branch_tangent(augmented_jacobian(&at, &arc.current), secant).unwrap_or(*secant);
        (
            t,
            self.grid.step_rad / t[unknown::ROOT_ANGLE].abs().max(1e-300),
        )
    }

    /// The frequency parameters kα and k are small numbers beside the q̃ amplitudes, so a
    /// corrector can land on another sheet of the branch (across a fold, at another speed) in
    /// a step that looks short in the arclength norm; then the secant turns back and the
    /// branch retraces itself. A correct corrector stays within a few percent of the
    /// predictor's kα and k: beyond [`FREQUENCY_JUMP`] the step is taken again shorter.
    fn correct(&self, pred: &[f64; 8], t: &[f64; 8], _step: f64) -> Result<[f64; 8]> {
        let at = |theta: f64| self.at(theta);
        let z = arclength_corrector(&at, *pred, t, self.amplitude_rad, self.settings.tolerance)?;
        let jump = (unknown::K_ALPHA..=unknown::REDUCED_FREQUENCY)
            .map(|i| (z[i] - pred[i]).abs() / pred[i].abs())
            .fold(0.0, f64::max);
        if jump <= FREQUENCY_JUMP {
            Ok(z)
        } else {
            Err(crate::error::failed(
                "arclength step in root angle",
                format_args!(
                    "the corrector left the branch (kα or k moved by {jump:.3} of the predictor's)"
                ),
            ))
        }
    }

    fn accepted(&mut self, from: &[f64; 8], to: &[f64; 8]) -> Result<Option<Self::Stop>> {
        self.grid_points_between(from, to).map(|()| None)
    }
}

/// A boundary point as the continuation's unknowns `z = (x, q̃2s, θR)`.
fn pack(q: &RootAnglePoint) -> [f64; 8] {
    let p = q.cycle.point;
    std::array::from_fn(|i| match i {
        0..=5 => p.x[i],
        6 => p.q2s,
        _ => q.root_angle_rad,
    })
}

/// Largest relative change of kα or k a corrector may make from its predictor (see
/// [`root_angle_branch`]): a step that lands on the other sheet of a fold changes the speed by
/// tens of percent.
const FREQUENCY_JUMP: f64 = 0.05;

/// The Jacobian at `z` of the amplitude system's seven equations in `(x, q̃2s, θR)`: its rows
/// with their root-angle column (the amplitude equation does not depend on θR); the eighth row,
/// which the arclength condition takes, zero.
fn augmented_jacobian(at: &impl Fn(f64) -> FlutterModel, z: &[f64; 8]) -> [[f64; 8]; 8] {
    let y: [f64; 7] = std::array::from_fn(|i| z[i]);
    let m = at(z[unknown::ROOT_ANGLE]);
    let jy = m.amplitude_jacobian(&y);
    let x: [f64; 6] = std::array::from_fn(|i| y[i]);
    let jt = m.root_angle_derivative(&x, y[unknown::TORSION_AMPLITUDE]);
    std::array::from_fn(|r| {
        std::array::from_fn(|c| match (r, c) {
            (7, _) => 0.0,
            (6, 7) => 0.0,
            (r, 7) => jt[r],
            (r, c) => jy[r][c],
        })
    })
}

/// Newton on `F(x, q̃2s; θR) = 0`, `αv(x, q̃2s) = amplitude`, `t · (z - pred) = 0` from `pred`.
fn arclength_corrector(
    at: &impl Fn(f64) -> FlutterModel,
    pred: [f64; 8],
    t: &[f64; 8],
    amplitude_rad: f64,
    tol: f64,
) -> Result<[f64; 8]> {
    let equations = |z: &[f64; 8]| -> [f64; 8] {
        let y: [f64; 7] = std::array::from_fn(|i| z[i]);
        let f = at(z[unknown::ROOT_ANGLE]).amplitude_residual(&y, amplitude_rad);
        std::array::from_fn(|i| if i < 7 { f[i] } else { 0.0 })
    };
    bordered_newton(
        pred,
        t,
        equations,
        |z| augmented_jacobian(at, z),
        |z| z[unknown::K_ALPHA] > 0.0 && z[unknown::REDUCED_FREQUENCY] > 0.0,
        NewtonSettings::new(tol, 30),
    )
    .map(|end| end.y)
    .map_err(|(_, end)| Error::NotConverged {
        what: "arclength step in root angle".into(),
        iterations: end.iterations as u64,
        residual: end.norm,
    })
}

/// Why a branch cannot leave a zero root angle, when that is the reason: the symmetric wing
/// keeps its zero-mean equilibrium at any speed, so its cycle may lie above the static
/// divergence speed; off the symmetric angle the equilibrium from low speed is lost at
/// divergence, and no cycle near this one exists to continue to.
fn leaving_the_symmetric_wing(
    model: &FlutterModel,
    onset: &LimitCyclePoint,
    amplitude_rad: f64,
) -> Option<Error> {
    if model.root_angle_rad.abs() >= 1e-12 {
        return None;
    }
    let divergence = crate::flutter::harmonic_balance::hbm_divergence_speed(model).ok()?;
    let speed = onset.point.speed_mps;
    let at = if onset.family == CycleKind::Divergence {
        format!("at zero root angle this family's onset is the static divergence itself ({speed:.3} m/s)")
    } else if speed > divergence * (1.0 + 1e-9) {
        format!("at zero root angle the cycle lies at {speed:.3} m/s, above the static divergence speed {divergence:.3} m/s")
    } else {
        return None;
    };
    Some(Error::Failed {
        what: format!(
            "the {}-deg cycle followed in root angle from 0 deg",
            without_float_noise(amplitude_rad.to_degrees())
        ),
        reason: format!(
            "{at}; off the symmetric angle the wing diverges statically first, so no cycle on the static equilibrium from low speed continues it (start at a root angle whose onset lies below divergence, e.g. --root-angles-deg 1:15:0.25)"
        ),
    })
}

fn continuation_error(out: &[RootAnglePoint], e: Error) -> Error {
    let last = out[out.len() - 1];
    let what = format!(
        "continuation in root angle beyond {:.3} deg (last good point {:.3} m/s, {:.3} Hz)",
        last.root_angle_rad.to_degrees(),
        last.cycle.point.speed_mps,
        last.cycle.point.frequency_hz
    );
    crate::error::failed_as(what, e)
}
