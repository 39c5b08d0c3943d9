//! Following a branch: continuation in the stall-station amplitude, pseudo-arclength
//! through folds, and the cycle at a given speed.

use super::*;
use crate::aero::AirfoilModel;
use crate::error::{invalid, Error, Result};
use crate::flutter::harmonic_balance::unknown;
use crate::flutter::harmonic_balance::FlutterModel;
use crate::numeric::arclength::{
    bordered_newton, follow, norm, Arclength, Continuation, ContinuationEnd,
};
use crate::numeric::without_float_noise;
use crate::structure::Wing;

/// The torsion-type limit-cycle branch at a root angle (see [`limit_cycle_branch_of`]).
///
/// ```
/// use stallfit::prelude::*;
///
/// // At zero root angle a 1-deg cycle stays below stall: it is the linear flutter point of
/// // the harmonic balance, Table 1's HBM row (21.70 m/s, 12.95 Hz).
/// let branch = limit_cycle_branch(
///     &Wing::chen1993(),
///     FitTable::chen1993_table5().model(),
///     0.0,
///     1f64.to_radians(),
///     0.5f64.to_radians(),
///     &BranchSettings::default(),
/// )?;
/// let top = branch.last().unwrap().point;
/// assert!((top.amplitude_deg - 1.0).abs() < 1e-6);
/// assert!((top.speed_mps - 21.70).abs() < 0.05 && (top.frequency_hz - 12.95).abs() < 0.05);
/// # Ok::<(), stallfit::Error>(())
/// ```
pub fn limit_cycle_branch(
    wing: &Wing,
    aero: AirfoilModel,
    root_angle_rad: f64,
    max_amplitude_rad: f64,
    step_rad: f64,
    settings: &BranchSettings,
) -> Result<Vec<LimitCyclePoint>> {
    limit_cycle_branch_of(
        wing,
        aero,
        root_angle_rad,
        max_amplitude_rad,
        step_rad,
        BranchFamily::Torsion,
        settings,
    )
}

/// Stall-station amplitude at which a branch starts (0.5 deg), radians: its onset is found at this
/// amplitude whatever the step, and the branch is continued from there down to the smallest
/// and up to the largest amplitude asked for, so that the branch does not depend on the step
/// that samples it (a branch started at the first step's amplitude could land on another
/// family of cycles for a small step).
pub const BRANCH_START_AMPLITUDE_RAD: f64 = 0.5f64.to_radians();

/// A limit-cycle branch on an amplitude grid and, when it stops short of the amplitudes asked
/// for, where and why.
#[derive(Debug, Clone, PartialEq)]
pub struct Branch {
    /// The cycles, in increasing amplitude (then along the arclength past a fold).
    pub points: Vec<LimitCyclePoint>,
    /// Why the branch stops short of the grid asked for, if it does.
    pub end: Option<BranchEnd>,
}

/// Why an amplitude branch stops short of the largest amplitude asked for (printed in words).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BranchEnd {
    /// Below the starting amplitude the branch does not continue: it ends or folds there.
    EndsBelow {
        /// The smallest amplitude reached, degrees.
        amplitude_deg: f64,
    },
    /// A cycle lies above the speed range searched.
    LeftSpeedRange {
        /// The cycle's amplitude, degrees.
        amplitude_deg: f64,
        /// Its speed, m/s.
        speed_mps: f64,
        /// The range's top, m/s.
        max_speed_mps: f64,
    },
    /// The branch turns into another solution family.
    TurnedInto {
        /// The family followed.
        wanted: BranchFamily,
        /// The kind it turned into.
        kind: CycleKind,
        /// The first cycle of the other kind.
        amplitude_deg: f64,
        /// Its speed, m/s.
        speed_mps: f64,
        /// Its frequency, Hz.
        frequency_hz: f64,
    },
}

impl std::fmt::Display for BranchEnd {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            BranchEnd::EndsBelow { amplitude_deg } => write!(
                f,
                "below {amplitude_deg:.3} deg amplitude the branch does not continue (it ends or folds there)"
            ),
            BranchEnd::LeftSpeedRange {
                amplitude_deg,
                speed_mps,
                max_speed_mps,
            } => write!(
                f,
                "the branch leaves the speed range at {amplitude_deg:.2} deg amplitude ({speed_mps:.2} m/s, above {max_speed_mps} m/s): stopped there"
            ),
            BranchEnd::TurnedInto {
                wanted,
                kind,
                amplitude_deg,
                speed_mps,
                frequency_hz,
            } => write!(
                f,
                "the {} branch turns {} at {amplitude_deg:.2} deg amplitude ({speed_mps:.2} m/s, {frequency_hz:.2} Hz): stopped there",
                wanted.name(),
                match kind {
                    CycleKind::Divergence => "into a static divergence".to_string(),
                    other => format!("into the {} family", other.name()),
                },
            ),
        }
    }
}

/// The limit-cycle branch of a family at a root angle (see [`limit_cycle_branch_ended`]);
/// where it stops short, the points found.
pub fn limit_cycle_branch_of(
    wing: &Wing,
    aero: AirfoilModel,
    root_angle_rad: f64,
    max_amplitude_rad: f64,
    step_rad: f64,
    family_wanted: BranchFamily,
    settings: &BranchSettings,
) -> Result<Vec<LimitCyclePoint>> {
    limit_cycle_branch_ended(
        wing,
        aero,
        root_angle_rad,
        max_amplitude_rad,
        step_rad,
        family_wanted,
        settings,
    )
    .map(|b| b.points)
}

/// Cycles the branch predictor's polynomial passes through.
const PREDICTOR_POINTS: usize = 4;

/// The next cycle of a branch at stall-station amplitude `target_rad` from the last ones
/// (`history`, oldest first, the last the current cycle): predicted by the polynomial in the
/// amplitude through up to [`PREDICTOR_POINTS`] of them (cubic extrapolation), αv given;
/// failing that, in `q̃2s`.
fn next_at_amplitude(
    model: &FlutterModel,
    history: &[LimitCyclePoint],
    target_rad: f64,
    per_rad: f64,
    settings: &BranchSettings,
    warm: &mut Option<crate::numeric::small_lu::SmallLu<7>>,
) -> Result<crate::flutter::harmonic_balance::HarmonicBalancePoint> {
    let q2s = target_rad * per_rad;
    let known = &history[history.len().saturating_sub(PREDICTOR_POINTS)..];
    let cur = known[known.len() - 1].point;
    let (guess, q2s_guess) = if known.len() == 1 {
        (cur.x, q2s)
    } else {
        // Lagrange weights of the known cycles at the target amplitude (on the stack: this
        // runs once per branch point).
        let mut weights = [0.0; PREDICTOR_POINTS];
        for (i, w) in weights.iter_mut().enumerate().take(known.len()) {
            let ai = known[i].point.amplitude_deg.to_radians();
            *w = (0..known.len()).filter(|&j| j != i).fold(1.0, |w, j| {
                let aj = known[j].point.amplitude_deg.to_radians();
                w * (target_rad - aj) / (ai - aj)
            });
        }
        let along = |value: &dyn Fn(&LimitCyclePoint) -> f64| -> f64 {
            known.iter().zip(&weights).map(|(p, w)| w * value(p)).sum()
        };
        (
            std::array::from_fn(|j| along(&|p| p.point.x[j])),
            along(&|p| p.point.q2s),
        )
    };
    // A point that took many chord iterations leaves a stale factorisation: the next point
    // starts from a fresh Jacobian instead (quadratic convergence from the predictor).
    if cur.iterations > 4 {
        *warm = None;
    }
    let mut p = model
        .solve_at_amplitude_warm(guess, q2s_guess, target_rad, settings.newton(30), warm)
        .or_else(|_| model.solve(guess, q2s, settings.newton(60)))
        .or_else(|_| model.solve(cur.x, q2s, settings.newton(100)))?;
    // The amplitude asked for, as asked (not 0.500000000002 for 0.5) where the solve met it
    // within its tolerance.
    let target_deg = target_rad.to_degrees();
    if (p.amplitude_deg - target_deg).abs() <= 1e-6 * target_deg.abs() {
        p.amplitude_deg = target_deg;
    }
    Ok(p)
}

/// Why a new point ends the branch: above the speed range, or of another family.
fn out_of_range(
    p: &LimitCyclePoint,
    family_wanted: BranchFamily,
    settings: &BranchSettings,
) -> Option<BranchEnd> {
    if p.point.speed_mps > settings.max_speed_mps {
        return Some(BranchEnd::LeftSpeedRange {
            amplitude_deg: p.point.amplitude_deg,
            speed_mps: p.point.speed_mps,
            max_speed_mps: settings.max_speed_mps,
        });
    }
    if p.family.family() != Some(family_wanted) {
        return Some(BranchEnd::TurnedInto {
            wanted: family_wanted,
            kind: p.family,
            amplitude_deg: p.point.amplitude_deg,
            speed_mps: p.point.speed_mps,
            frequency_hz: p.point.frequency_hz,
        });
    }
    None
}

/// The limit-cycle branch of a family at a root angle on the amplitude grid `step_rad,
/// 2 step_rad, ...` up to `max_amplitude_rad`: the onset at [`BRANCH_START_AMPLITUDE_RAD`]
/// (or `max_amplitude_rad` when smaller), continued down the grid below it and up the grid
/// above it with a secant predictor in the amplitude, and by pseudo-arclength past a fold in
/// amplitude. The branch stops, saying so in [`Branch::end`], where it ends below its start,
/// leaves the speed range of `settings`, or turns into another family; an error names the last
/// good point when a step up fails outright.
pub fn limit_cycle_branch_ended(
    wing: &Wing,
    aero: AirfoilModel,
    root_angle_rad: f64,
    max_amplitude_rad: f64,
    step_rad: f64,
    family_wanted: BranchFamily,
    settings: &BranchSettings,
) -> Result<Branch> {
    crate::aero::check_amplitude_rad("step_deg", step_rad)?;
    crate::aero::check_amplitude_rad("max_amplitude_deg", max_amplitude_rad)?;
    if max_amplitude_rad < step_rad {
        return Err(invalid(
            "max_amplitude_deg",
            without_float_noise(max_amplitude_rad.to_degrees()),
            "must be at least the amplitude step",
        ));
    }
    let model = FlutterModel::new(wing, aero, root_angle_rad)?;
    let start_rad = BRANCH_START_AMPLITUDE_RAD.min(max_amplitude_rad);
    let onset = flutter_onset_of(
        wing,
        aero,
        root_angle_rad,
        start_rad,
        family_wanted,
        settings,
    )?;
    let n = (max_amplitude_rad / step_rad + 1e-9).floor() as usize;
    let grid: Vec<f64> = (1..=n).map(|i| i as f64 * step_rad).collect();
    let tol = 1e-9 * step_rad;
    let walk = AmplitudeWalk {
        model: &model,
        onset,
        per_rad: onset.point.q2s / onset.point.amplitude_deg.to_radians(),
        settings,
    };
    // Down the grid below the starting amplitude, from the onset, then up above it.
    let below: Vec<f64> = grid
        .iter()
        .rev()
        .copied()
        .filter(|&a| a < start_rad - tol)
        .collect();
    let (mut out, mut end) = walk.down(&below);
    if grid.iter().any(|&a| (a - start_rad).abs() <= tol) {
        out.push(onset);
    }
    let above: Vec<f64> = grid
        .iter()
        .copied()
        .filter(|&a| a > start_rad + tol)
        .collect();
    walk.up(&above, &mut out, &mut end, family_wanted, max_amplitude_rad)
        .map_err(|failed| {
            let (cur, e) = *failed;
            let what = format!(
                "limit-cycle branch at root angle {:.2} deg beyond {:.2} deg amplitude, in amplitude and by arclength (last good point {:.3} m/s, {:.3} Hz)",
                root_angle_rad.to_degrees(),
                cur.amplitude_deg,
                cur.speed_mps,
                cur.frequency_hz
            );
            crate::error::failed_as(what, e)
        })?;
    Ok(Branch { points: out, end })
}

/// One branch's walk along the amplitude grid from its onset: the solves, their predictor
/// (the last cycles' Lagrange polynomial in the amplitude) and a warm factorisation.
struct AmplitudeWalk<'a> {
    model: &'a FlutterModel,
    onset: LimitCyclePoint,
    /// `q̃2s` per radian of stall-station amplitude at the onset (the first guess's scale).
    per_rad: f64,
    settings: &'a BranchSettings,
}

impl AmplitudeWalk<'_> {
    /// The cycles at the amplitudes `targets` below the onset (decreasing), returned in
    /// increasing amplitude; where a solve fails the walk ends there, saying so.
    fn down(&self, targets: &[f64]) -> (Vec<LimitCyclePoint>, Option<BranchEnd>) {
        let mut below: Vec<LimitCyclePoint> = vec![self.onset];
        let mut warm = None;
        let mut end = None;
        for &target in targets {
            let cur = below[below.len() - 1].point;
            match next_at_amplitude(
                self.model,
                &below,
                target,
                self.per_rad,
                self.settings,
                &mut warm,
            ) {
                Ok(p) => below.push(LimitCyclePoint::of(p)),
                Err(_) => {
                    end = Some(BranchEnd::EndsBelow {
                        amplitude_deg: cur.amplitude_deg,
                    });
                    break;
                }
            }
        }
        (below.into_iter().skip(1).rev().collect(), end)
    }

    /// The cycles at the amplitudes `targets` above the onset (increasing), appended to
    /// `out`; where a solve fails, the branch continued past a fold by pseudo-arclength from
    /// its last two points. Err: the last good cycle and the error when both fail.
    fn up(
        &self,
        targets: &[f64],
        out: &mut Vec<LimitCyclePoint>,
        end: &mut Option<BranchEnd>,
        family_wanted: BranchFamily,
        max_amplitude_rad: f64,
    ) -> std::result::Result<
        (),
        Box<(
            crate::flutter::harmonic_balance::HarmonicBalancePoint,
            Error,
        )>,
    > {
        // The factored Jacobian of the previous point starts the next solve.
        let mut warm = None;
        let mut up: Vec<LimitCyclePoint> = vec![self.onset];
        for (k, &target) in targets.iter().enumerate() {
            let cur = up[up.len() - 1].point;
            let prev = (up.len() >= 2).then(|| up[up.len() - 2].point);
            let e = match next_at_amplitude(
                self.model,
                &up,
                target,
                self.per_rad,
                self.settings,
                &mut warm,
            ) {
                Ok(next) => {
                    let p = LimitCyclePoint::of(next);
                    if let Some(why) = out_of_range(&p, family_wanted, self.settings) {
                        *end = Some(why);
                        return Ok(());
                    }
                    up.push(p);
                    out.push(p);
                    continue;
                }
                Err(e) => e,
            };
            // The amplitude may turn back at a fold: continue by pseudo-arclength from the
            // last two points, up to the amplitude asked for.
            if let Some(prev) = prev {
                let (a, b) = (packed(&cur), packed(&prev));
                let ds = norm(&std::array::from_fn::<f64, 7, _>(|i| a[i] - b[i]));
                if let Ok(arc) = arclength_branch(
                    self.model,
                    &prev,
                    &cur,
                    ds,
                    4 * (targets.len() - k),
                    max_amplitude_rad,
                    self.settings.tolerance,
                ) {
                    for p in arc.into_iter().skip(2) {
                        if let Some(why) = out_of_range(&p, family_wanted, self.settings) {
                            *end = Some(why);
                            break;
                        }
                        out.push(p);
                    }
                    return Ok(());
                }
            }
            return Err(Box::new((cur, e)));
        }
        Ok(())
    }
}

/// A cycle as the amplitude continuation's unknowns `y = (x, q̃2s)`.
fn packed(p: &crate::flutter::harmonic_balance::HarmonicBalancePoint) -> [f64; 7] {
    let mut y = [0.0; 7];
    y[..6].copy_from_slice(&p.x);
    y[unknown::TORSION_AMPLITUDE] = p.q2s;
    y
}

/// Pseudo-arclength continuation of a branch in `y = (x, q̃2s)` from two converged points:
/// secant predictor of length `ds` in `y`, corrector Newton on `F(y) = 0` together with
/// `t · (y - y_pred) = 0` (`t` the unit secant), by [`crate::numeric::arclength::follow`].
/// Unlike continuation in the amplitude, it passes folds where the amplitude turns back. Runs
/// `steps` steps or until the stall-station amplitude exceeds `max_amplitude_rad` or the
/// branch returns to zero amplitude (the static equilibrium); shortens its step up to six
/// times at sharp turns, then stops with an error naming the last good point.
pub fn arclength_branch(
    model: &FlutterModel,
    first: &crate::flutter::harmonic_balance::HarmonicBalancePoint,
    second: &crate::flutter::harmonic_balance::HarmonicBalancePoint,
    ds: f64,
    steps: usize,
    max_amplitude_rad: f64,
    tolerance: f64,
) -> Result<Vec<LimitCyclePoint>> {
    let mut branch = AmplitudeArclength {
        model,
        points: vec![LimitCyclePoint::of(*first), LimitCyclePoint::of(*second)],
        max_amplitude_rad,
        tolerance,
    };
    let mut arc = Arclength::new(packed(first), packed(second), ds, ds, 6);
    match follow(&mut arc, steps, &mut branch) {
        ContinuationEnd::Stopped(()) | ContinuationEnd::StepBudget => Ok(branch.points),
        ContinuationEnd::PointsCoincide => Err(crate::error::failed(
            "arclength continuation",
            "its two starting points coincide",
        )),
        ContinuationEnd::Failed(e) => Err(e),
    }
}

/// A limit-cycle branch followed by pseudo-arclength in `y = (x, q̃2s)`: its points so far
/// (the two it started from first) and where it stops.
struct AmplitudeArclength<'a> {
    model: &'a FlutterModel,
    points: Vec<LimitCyclePoint>,
    max_amplitude_rad: f64,
    tolerance: f64,
}

impl Continuation<7> for AmplitudeArclength<'_> {
    /// The branch returned to the static equilibrium or passed the largest amplitude.
    type Stop = ();
    type Error = Error;

    fn correct(&self, pred: &[f64; 7], t: &[f64; 7], step: f64) -> Result<[f64; 7]> {
        amplitude_corrector(self.model, pred, t, self.tolerance).map_err(|residual| {
            let last = self.points[self.points.len() - 1].point;
            Error::NotConverged {
                what: format!(
                    "arclength continuation beyond {:.3} deg amplitude at {:.3} m/s (step {step:.2e})",
                    last.amplitude_deg, last.speed_mps
                ),
                iterations: 30,
                residual,
            }
        })
    }

    fn accepted(&mut self, _from: &[f64; 7], y: &[f64; 7]) -> Result<Option<()>> {
        if y[unknown::TORSION_AMPLITUDE] <= 1e-6 * self.points[0].point.q2s.abs() {
            // The branch has come back to the static equilibrium (zero amplitude): beyond
            // it lies the trivial solution, on which k is arbitrary.
            return Ok(Some(()));
        }
        let x: [f64; 6] = std::array::from_fn(|i| y[i]);
        let p = self.model.solve(
            x,
            y[unknown::TORSION_AMPLITUDE],
            NewtonSettings::new(self.tolerance, 5),
        )?;
        self.points.push(LimitCyclePoint::of(p));
        Ok((p.amplitude_deg.to_radians() > self.max_amplitude_rad).then_some(()))
    }
}

/// The corrector of an amplitude-continuation step: `F(y) = 0` with `t · (y - pred) = 0`,
/// by the bordered Newton; its residual norm when it fails or leaves the admissible region
/// (kα and k positive).
fn amplitude_corrector(
    model: &FlutterModel,
    pred: &[f64; 7],
    t: &[f64; 7],
    tolerance: f64,
) -> std::result::Result<[f64; 7], f64> {
    let equations = |y: &[f64; 7]| -> [f64; 7] {
        let x: [f64; 6] = std::array::from_fn(|i| y[i]);
        let f = model.residual(&x, y[unknown::TORSION_AMPLITUDE]);
        std::array::from_fn(|i| if i < 6 { f[i] } else { 0.0 })
    };
    let jacobian = |y: &[f64; 7]| -> [[f64; 7]; 7] {
        let x: [f64; 6] = std::array::from_fn(|i| y[i]);
        let jx = model.jacobian(&x, y[unknown::TORSION_AMPLITUDE]);
        let jq = model.q2s_derivative(&x, y[unknown::TORSION_AMPLITUDE]);
        std::array::from_fn(|r| {
            std::array::from_fn(|c| match (r, c) {
                (6, _) => 0.0,
                (r, 6) => jq[r],
                (r, c) => jx[r][c],
            })
        })
    };
    let admissible =
        |y: &[f64; 7]| y[unknown::K_ALPHA] > 0.0 && y[unknown::REDUCED_FREQUENCY] > 0.0;
    match bordered_newton(
        *pred,
        t,
        equations,
        jacobian,
        admissible,
        NewtonSettings::new(tolerance, 30),
    ) {
        Ok(end) if admissible(&end.y) => Ok(end.y),
        Ok(end) | Err((_, end)) => Err(end.norm),
    }
}

/// The torsion-type limit cycle at exactly `speed_mps`: the first stretch of the branch
/// (from the onset, amplitude steps of 0.5 deg up to `max_amplitude_rad`) whose speeds
/// bracket `speed_mps`, refined in `q̃2s` by Brent's method.
pub fn limit_cycle_at_speed(
    wing: &Wing,
    aero: AirfoilModel,
    root_angle_rad: f64,
    speed_mps: f64,
    max_amplitude_rad: f64,
    settings: &BranchSettings,
) -> Result<LimitCyclePoint> {
    crate::error::finite("speed_mps", speed_mps)?;
    let step_rad = 0.5f64.to_radians();
    let branch = limit_cycle_branch(
        wing,
        aero,
        root_angle_rad,
        max_amplitude_rad,
        step_rad,
        settings,
    )?;
    let model = FlutterModel::new(wing, aero, root_angle_rad)?;
    let not_found = || Error::NotFound {
        what: format!(
            "torsion limit cycle at {speed_mps} m/s, root angle {:.2} deg",
            root_angle_rad.to_degrees()
        ),
        range: format!(
            "on the branch up to {} deg amplitude (its speeds run from {:.3} to {:.3} m/s)",
            without_float_noise(max_amplitude_rad.to_degrees()),
            branch.first().map_or(f64::NAN, |p| p.point.speed_mps),
            branch.last().map_or(f64::NAN, |p| p.point.speed_mps)
        ),
    };
    let pair = branch
        .windows(2)
        .find(|w| (w[0].point.speed_mps - speed_mps) * (w[1].point.speed_mps - speed_mps) <= 0.0)
        .ok_or_else(not_found)?;
    let (a, b) = (pair[0].point, pair[1].point);
    let guess = |q2s: f64| -> [f64; 6] {
        let t = (q2s - a.q2s) / (b.q2s - a.q2s);
        std::array::from_fn(|j| a.x[j] + t * (b.x[j] - a.x[j]))
    };
    let gap = |q2s: f64| {
        model
            .solve(guess(q2s), q2s, settings.newton(60))
            .map_or(f64::NAN, |p| p.speed_mps - speed_mps)
    };
    let q2s = crate::numeric::find_root(gap, a.q2s, b.q2s, 1e-12 * a.q2s.abs().max(1e-12))
        .map_err(|_| not_found())?;
    let p = model.solve(guess(q2s), q2s, settings.newton(60))?;
    Ok(LimitCyclePoint::of(p))
}
