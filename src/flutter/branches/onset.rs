//! The onset of each solution family on the static path, and the boundary against root angle.

use super::damping::{
    bending_damping_path, damping_path, DampedBendingCycle, DampedCycle, DampingMarch,
};
use super::*;
use crate::aero::AirfoilModel;
use crate::error::{Error, Result};
use crate::flutter::harmonic_balance::unknown;
use crate::flutter::harmonic_balance::{
    hbm_divergence_speed, linear_hbm_flutter, FlutterModel, HarmonicBalancePoint,
};
use crate::numeric::without_float_noise;
use crate::structure::Wing;

/// The two families of solutions of eqs 3.144-3.149 (docs/ERRATA.md): torsion-dominated limit
/// cycles (10-25 Hz for the thesis wing) and bending-type ones near 3 Hz, which come from the
/// negative plunge damping of deep stall (`b1 > a0L`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BranchFamily {
    /// Torsion amplitude `q̃2s` above the bending amplitude `|q̃1|`.
    Torsion,
    /// Bending amplitude above the torsion amplitude.
    Bending,
}

impl BranchFamily {
    /// `torsion` or `bending` (the `branch` column of the tables).
    pub fn name(&self) -> &'static str {
        match self {
            BranchFamily::Torsion => "torsion",
            BranchFamily::Bending => "bending",
        }
    }
}

/// The torsion-type limit cycle of stall-station amplitude `amplitude_rad` at the lowest
/// speed whose mean deflection lies on the static equilibrium reached from low speed (see
/// [`flutter_onset_of`]).
pub fn flutter_onset(
    wing: &Wing,
    aero: AirfoilModel,
    root_angle_rad: f64,
    amplitude_rad: f64,
    settings: &BranchSettings,
) -> Result<LimitCyclePoint> {
    flutter_onset_of(
        wing,
        aero,
        root_angle_rad,
        amplitude_rad,
        BranchFamily::Torsion,
        settings,
    )
}

/// The limit cycle of the given family and stall-station amplitude `amplitude_rad` at the
/// lowest speed whose mean deflection lies on the static equilibrium reached from low speed.
/// Each family marches the structural damping its cycle needs along the static path from
/// its wind-off mode and takes the first change of sign, then Newton there: the torsion
/// family at the torsion amplitude ([`damping_path`]), the bending family at the
/// stall-station amplitude in the bending-referenced phase ([`bending_damping_path`]; where
/// that march ends at the static divergence, the divergence is returned, labelled so).
/// Failing that, Newton from seeds along the static path (see `onset_by_seeds`); the bending
/// family's march that runs the whole path without a sign change is taken as no onset.
/// Finally the stall-station amplitude is set exactly.
pub fn flutter_onset_of(
    wing: &Wing,
    aero: AirfoilModel,
    root_angle_rad: f64,
    amplitude_rad: f64,
    wanted: BranchFamily,
    settings: &BranchSettings,
) -> Result<LimitCyclePoint> {
    let mut onsets = flutter_onsets(
        wing,
        aero,
        root_angle_rad,
        amplitude_rad,
        &[wanted],
        settings,
    )?;
    onsets.remove(0)
}

/// [`flutter_onset_of`] for each of `families` at one root angle, on one static path (the
/// path is most of a torsion onset's cost). The outer error is the one all share (the wing,
/// the amplitude or the static path); the inner ones are each family's, in the order given.
pub fn flutter_onsets(
    wing: &Wing,
    aero: AirfoilModel,
    root_angle_rad: f64,
    amplitude_rad: f64,
    families: &[BranchFamily],
    settings: &BranchSettings,
) -> Result<Vec<Result<LimitCyclePoint>>> {
    settings.validate()?;
    crate::aero::check_amplitude_rad("amplitude_deg", amplitude_rad)?;
    let model = FlutterModel::new(wing, aero, root_angle_rad)?;
    let speeds: Vec<f64> = (1..=(settings.max_speed_mps * 2.0) as usize)
        .map(|i| 0.5 * i as f64)
        .collect();
    // The static path as far as it exists (it may end where the equilibrium is lost).
    let (path, lost) = static_path(wing, aero, root_angle_rad, &speeds)?;
    let on_path = |&wanted: &BranchFamily| {
        onset_on_path(
            wing,
            &model,
            &path,
            lost.is_some(),
            amplitude_rad,
            wanted,
            settings,
        )
    };
    Ok(families.iter().map(on_path).collect())
}

/// One family's onset on the static path `path` (`lost`: the path ends below the top speed).
fn onset_on_path(
    wing: &Wing,
    model: &FlutterModel,
    path: &[StaticPoint],
    lost: bool,
    amplitude_rad: f64,
    wanted: BranchFamily,
    settings: &BranchSettings,
) -> Result<LimitCyclePoint> {
    let root_angle_rad = model.root_angle_rad;
    let q2s = amplitude_rad / (0.5 * model.modes_at_stall.1);
    let valid = |p: &HarmonicBalancePoint| {
        let on_static = static_q2o(path, p.speed_mps)
            .is_some_and(|q| (p.x[unknown::TORSION_MEAN] - q).abs() <= 0.05 * q.abs() + 0.01);
        // The bending family's onset may collapse to zero frequency: a static divergence,
        // kept and labelled as such rather than dropped.
        let kind = family(p);
        (kind.family() == Some(wanted)
            || (wanted == BranchFamily::Bending && kind == CycleKind::Divergence))
            && on_static
    };
    // The torsion family: the first speed on the static path where the cycle stops needing
    // damping, then Newton from there; the seeds below when that finds nothing valid.
    let by_damping = match wanted {
        BranchFamily::Torsion => onset_by_damping(model, path, q2s, settings, &valid),
        BranchFamily::Bending => {
            onset_by_bending_damping(model, path, amplitude_rad, settings, &valid)
        }
    };
    let best = match by_damping {
        Marched::Onset(p) => Some(p),
        Marched::NoOnset => None,
        Marched::Seeds => {
            let seeds: Vec<&StaticPoint> = path.iter().step_by(4).collect();
            onset_by_seeds(wing, model, &seeds, q2s, wanted, &valid, settings)?
        }
    };
    let mut p = best.ok_or_else(|| Error::NotFound {
        what: format!(
            "{} limit cycle of {} deg at root angle {:.2} deg",
            wanted.name(),
            without_float_noise(amplitude_rad.to_degrees()),
            root_angle_rad.to_degrees()
        ),
        range: match (lost, path.last()) {
            (true, Some(last)) => format!(
                "on the static equilibrium from low speed, which ends at {:.1} m/s (static divergence or loss of the equilibrium)",
                last.speed_mps
            ),
            _ => format!(
                "below {} m/s on the static equilibrium from low speed{}",
                settings.max_speed_mps,
                stalled_from(model, path)
            ),
        },
    })?;
    // Set the stall-station amplitude exactly (αv as the given parameter), in steps when the
    // seed's amplitude is far below it.
    for frac in [0.5, 0.75] {
        if p.amplitude_deg.to_radians() < 0.9 * frac * amplitude_rad {
            p = model.solve_at_amplitude(p.x, p.q2s, frac * amplitude_rad, settings.newton(40))?;
        }
    }
    if (p.amplitude_deg.to_radians() - amplitude_rad).abs() > 1e-9 * amplitude_rad {
        p = model.solve_at_amplitude(p.x, p.q2s, amplitude_rad, settings.newton(40))?;
    }
    // The amplitude as asked (not 0.500000000002 for 0.5), the solve having met it.
    if (p.amplitude_deg.to_radians() - amplitude_rad).abs() <= 1e-6 * amplitude_rad {
        p.amplitude_deg = amplitude_rad.to_degrees();
    }
    Ok(LimitCyclePoint::of(p))
}

/// Where the static path reaches the static stall angle at the stall station, said so (`""`
/// where it does not): past it the equilibrium is a stalled one, on either side.
fn stalled_from(model: &FlutterModel, path: &[StaticPoint]) -> String {
    let stall_deg = model.aero.lift.static_curve.stall_angle_rad.to_degrees();
    path.iter()
        .find(|p| p.mean_angle_deg.abs() >= stall_deg)
        .map_or(String::new(), |p| {
            format!(
                ", which is stalled from {:.1} m/s (mean angle {:.1} deg at the stall station)",
                p.speed_mps, p.mean_angle_deg
            )
        })
}

/// The torsion cycle at the first change of sign of the required damping along the static
/// path (speeds every 2 m/s, [`damping_path`]): Newton with `kα` free from the state
/// interpolated to the zero of `g`, else from either end of the bracket.
fn onset_by_damping(
    model: &FlutterModel,
    path: &[StaticPoint],
    q2s: f64,
    settings: &BranchSettings,
    valid: &dyn Fn(&HarmonicBalancePoint) -> bool,
) -> Marched {
    let speeds: Vec<f64> = path.iter().step_by(4).map(|p| p.speed_mps).collect();
    let march = damping_path(model, q2s, &speeds);
    Marched::of(&march, false, DampedCycle::damping, valid, |lo, hi| {
        let t = lo.damping() / (lo.damping() - hi.damping());
        let (xl, xh) = (lo.unknowns(model), hi.unknowns(model));
        let speed = lo.speed_mps + t * (hi.speed_mps - lo.speed_mps);
        let mut x: [f64; 6] = std::array::from_fn(|i| xl[i] + t * (xh[i] - xl[i]));
        x[unknown::K_ALPHA] = model.omega_alpha * model.semichord / speed;
        [x, xl, xh]
            .into_iter()
            .find_map(|x0| model.solve(x0, q2s, settings.newton(20)).ok())
    })
}

/// The bending cycle at the first change of sign of the required damping along the static
/// path (speeds every 2 m/s, [`bending_damping_path`] at the stall-station amplitude
/// `amplitude_rad`): Newton at that amplitude with `kα` free from the cycle interpolated to
/// the zero of `g`, else from either end of the bracket.
fn onset_by_bending_damping(
    model: &FlutterModel,
    path: &[StaticPoint],
    amplitude_rad: f64,
    settings: &BranchSettings,
    valid: &dyn Fn(&HarmonicBalancePoint) -> bool,
) -> Marched {
    let speeds: Vec<f64> = path.iter().step_by(4).map(|p| p.speed_mps).collect();
    let march = bending_damping_path(model, amplitude_rad, &speeds);
    if let Some(p) = divergence_ending(model, &march, &speeds, amplitude_rad, settings) {
        if valid(&p) {
            return Marched::Onset(p);
        }
    }
    Marched::of(
        &march,
        true,
        DampedBendingCycle::damping,
        valid,
        |lo, hi| {
            let t = lo.damping() / (lo.damping() - hi.damping());
            let mid = DampedBendingCycle {
                speed_mps: lo.speed_mps + t * (hi.speed_mps - lo.speed_mps),
                y: std::array::from_fn(|i| lo.y[i] + t * (hi.y[i] - lo.y[i])),
            };
            [mid, *lo, *hi].into_iter().find_map(|c| {
                let (x, q2s) = c.torsion_referenced(model);
                model
                    .solve_at_amplitude(x, q2s, amplitude_rad, settings.newton(30))
                    .ok()
            })
        },
    )
}

/// Where the bending march stops short because its frequency collapses at the static
/// divergence (eqs 3.144-3.149 without stall, [`hbm_divergence_speed`], lies between its last
/// speed and the one it failed at), the zero-frequency solution there: Newton at the
/// stall-station amplitude from the last cycle moved to the divergence speed, at half its
/// frequency. `None` otherwise, or when Newton fails.
fn divergence_ending(
    model: &FlutterModel,
    march: &DampingMarch<DampedBendingCycle>,
    speeds: &[f64],
    amplitude_rad: f64,
    settings: &BranchSettings,
) -> Option<HarmonicBalancePoint> {
    march.stopped.as_ref()?;
    let last = march.cycles.last()?;
    let failed_at = *speeds.get(march.cycles.len())?;
    let divergence = hbm_divergence_speed(model).ok()?;
    if !(last.speed_mps..=failed_at).contains(&divergence) {
        return None;
    }
    let (mut x, q2s) = last.torsion_referenced(model);
    x[unknown::K_ALPHA] = model.omega_alpha * model.semichord / divergence;
    x[unknown::REDUCED_FREQUENCY] *= 0.5;
    model
        .solve_at_amplitude(x, q2s, amplitude_rad, settings.newton(40))
        .ok()
        .filter(|p| family(p) == CycleKind::Divergence)
}

/// How far above its own speed a seed of the static path still converges to a cycle, m/s
/// (the seed search stops this far above the lowest cycle found).
const SEED_REACH_MPS: f64 = 4.0;

/// What a march of the required damping along the static path says of a family's onset.
enum Marched {
    /// The valid cycle at the first sign change.
    Onset(HarmonicBalancePoint),
    /// No valid cycle at a sign change: the seeds decide. The march stopped short (Newton
    /// failed: the branch folds, or its frequency collapses as at a static divergence, which
    /// the seeds may find and label), or it ran the whole path without a sign change, or
    /// Newton at the sign change failed or found a cycle of another family or off the
    /// static path.
    Seeds,
    /// The march ran the whole static path and the damping never changed sign, taken as no
    /// onset (the bending family only: on the three bundled fits at stall-station amplitudes
    /// of 0.5, 1 and 2 deg and 61 root angles each, the seeds found no bending cycle wherever
    /// its march found no sign change; the torsion family's seeds do find cycles there near
    /// the top of the speed range, so for it the seeds still decide).
    NoOnset,
}

impl Marched {
    /// The verdict of `march`, with `onset` the Newton solve from a sign change's bracket.
    fn of<C>(
        march: &DampingMarch<C>,
        whole_path_decides: bool,
        damping: impl Fn(&C) -> f64,
        valid: &dyn Fn(&HarmonicBalancePoint) -> bool,
        onset: impl Fn(&C, &C) -> Option<HarmonicBalancePoint>,
    ) -> Marched {
        match (march.bracket(&damping), &march.stopped) {
            (Some((lo, hi)), _) => onset(lo, hi)
                .filter(|p| valid(p))
                .map_or(Marched::Seeds, Marched::Onset),
            (None, None) if whole_path_decides => Marched::NoOnset,
            (None, _) => Marched::Seeds,
        }
    }
}

/// The cycle of the family at the lowest speed found by Newton from `seeds`, points of the
/// static path (every 2 m/s; mean deflections from the statics; for the torsion family the
/// oscillating part from the linear flutter mode, for the bending family bending-dominated
/// motions near the bending frequency).
fn onset_by_seeds(
    wing: &Wing,
    model: &FlutterModel,
    seeds: &[&StaticPoint],
    q2s: f64,
    wanted: BranchFamily,
    valid: &(dyn Fn(&HarmonicBalancePoint) -> bool + Sync),
    settings: &BranchSettings,
) -> Result<Option<HarmonicBalancePoint>> {
    let b = model.semichord;
    // Oscillating parts of the seeds at a static point of speed U: (q1s, q1c, k).
    let shapes: Vec<(f64, f64, f64)> = match wanted {
        BranchFamily::Torsion => {
            let lin = linear_hbm_flutter(wing, model.aero)?;
            let mode = (
                lin.x[unknown::BENDING_SINE] / lin.q2s,
                lin.x[unknown::BENDING_COSINE] / lin.q2s,
            );
            vec![(mode.0, mode.1, lin.x[unknown::REDUCED_FREQUENCY])]
        }
        BranchFamily::Bending => {
            // k is set per speed from the bending frequency below (marked by a negative k).
            let mut v = Vec::new();
            for q1 in [2.0, 8.0, -2.0, -8.0] {
                for kf in [0.7, 1.0, 1.3] {
                    v.push((q1, q1, -kf));
                }
            }
            v
        }
    };
    let q2s_seed = match wanted {
        BranchFamily::Torsion => q2s,
        BranchFamily::Bending => 0.3 * q2s,
    };
    let wh = wing.bending_frequency_rad_s();
    use rayon::prelude::*;
    let solve_seed = |s: &&StaticPoint| {
        let ka = model.omega_alpha * b / s.speed_mps;
        shapes.iter().find_map(|&(m1, m2, k)| {
            let k = if k < 0.0 {
                -k * wh * b / s.speed_mps
            } else {
                k
            };
            let x0 = [s.q1o, s.q2o, m1 * q2s_seed, m2 * q2s_seed, ka, k];
            let p = model.solve(x0, q2s_seed, settings.newton(20)).ok()?;
            valid(&p).then_some(p)
        })
    };
    // Seeds in increasing speed, a few at a time in parallel; once a valid cycle is found,
    // seeds more than 4 m/s above it are not tried (a seed converges to a cycle near its
    // own speed). The lowest-speed cycle wins, ties by seed order.
    let mut best: Option<HarmonicBalancePoint> = None;
    for chunk in seeds.chunks(4) {
        if best.is_some_and(|p| chunk[0].speed_mps > p.speed_mps + SEED_REACH_MPS) {
            break;
        }
        let found: Vec<_> = chunk.par_iter().map(solve_seed).collect();
        for p in found.into_iter().flatten() {
            if best.is_none_or(|b| p.speed_mps < b.speed_mps - 1e-9) {
                best = Some(p);
            }
        }
    }
    Ok(best)
}

/// The flutter boundary of the torsion family (see [`flutter_boundary_of`]).
pub fn flutter_boundary(
    wing: &Wing,
    aero: AirfoilModel,
    root_angles_rad: &[f64],
    amplitude_rad: f64,
    settings: &BranchSettings,
) -> Vec<(f64, Result<LimitCyclePoint>)> {
    flutter_boundary_of(
        wing,
        aero,
        root_angles_rad,
        amplitude_rad,
        BranchFamily::Torsion,
        settings,
    )
}

/// The flutter boundary of a family: its onset at `amplitude_rad` for each root angle (in
/// parallel).
///
/// ```
/// use stallfit::prelude::*;
///
/// let angles = [0.0, 10f64.to_radians()];
/// let boundary = flutter_boundary_of(
///     &Wing::chen1993(),
///     FitTable::chen1993_table5().model(),
///     &angles,
///     1f64.to_radians(),
///     BranchFamily::Torsion,
///     &BranchSettings::default(),
/// );
/// let speed = |i: usize| boundary[i].1.as_ref().unwrap().point.speed_mps;
/// // At zero root angle, Table 1's HBM flutter speed (21.70 m/s); stall at 10 deg lowers it
/// // (the thesis's Figure 12).
/// assert!((speed(0) - 21.70).abs() < 0.05);
/// assert!(speed(1) < speed(0) - 2.0);
/// ```
pub fn flutter_boundary_of(
    wing: &Wing,
    aero: AirfoilModel,
    root_angles_rad: &[f64],
    amplitude_rad: f64,
    family: BranchFamily,
    settings: &BranchSettings,
) -> Vec<(f64, Result<LimitCyclePoint>)> {
    flutter_boundary_observed(
        wing,
        aero,
        root_angles_rad,
        amplitude_rad,
        family,
        settings,
        &|_, _| {},
    )
}

/// [`flutter_boundary_of`] telling `on_angle` of each root angle (radians) as its search
/// ends, in whatever order the parallel searches finish: the hook for a progress display.
pub fn flutter_boundary_observed(
    wing: &Wing,
    aero: AirfoilModel,
    root_angles_rad: &[f64],
    amplitude_rad: f64,
    family: BranchFamily,
    settings: &BranchSettings,
    on_angle: &(dyn Fn(f64, &Result<LimitCyclePoint>) + Sync),
) -> Vec<(f64, Result<LimitCyclePoint>)> {
    use rayon::prelude::*;
    root_angles_rad
        .par_iter()
        .map(|&r| {
            let p = flutter_onset_of(wing, aero, r, amplitude_rad, family, settings);
            on_angle(r, &p);
            (r, p)
        })
        .collect()
}

/// The boundaries of several families: [`flutter_boundary_of`] for each of `families` (one
/// list each, in the order given) with each root angle's static path computed once for all
/// of them, telling `on_angle` of each root angle and family as its search ends.
pub fn flutter_boundaries_observed(
    wing: &Wing,
    aero: AirfoilModel,
    root_angles_rad: &[f64],
    amplitude_rad: f64,
    families: &[BranchFamily],
    settings: &BranchSettings,
    on_angle: &(dyn Fn(f64, &Result<LimitCyclePoint>) + Sync),
) -> Vec<Vec<(f64, Result<LimitCyclePoint>)>> {
    use rayon::prelude::*;
    let per_angle: Vec<Vec<Result<LimitCyclePoint>>> = root_angles_rad
        .par_iter()
        .map(|&r| {
            let onsets = flutter_onsets(wing, aero, r, amplitude_rad, families, settings)
                .unwrap_or_else(|_| {
                    // What all share failed: each family says so in its own words.
                    families
                        .iter()
                        .map(|&f| flutter_onset_of(wing, aero, r, amplitude_rad, f, settings))
                        .collect()
                });
            for p in &onsets {
                on_angle(r, p);
            }
            onsets
        })
        .collect();
    let mut out: Vec<Vec<(f64, Result<LimitCyclePoint>)>> =
        families.iter().map(|_| Vec::new()).collect();
    for (&r, onsets) in root_angles_rad.iter().zip(per_angle) {
        for (list, p) in out.iter_mut().zip(onsets) {
            list.push((r, p));
        }
    }
    out
}

/// A boundary sweep's results split into its points and the root angles where no onset was
/// found, each with its error (radians).
pub fn split_boundary(
    results: Vec<(f64, Result<LimitCyclePoint>)>,
) -> (Vec<RootAnglePoint>, Vec<(f64, Error)>) {
    let mut points = Vec::new();
    let mut failures = Vec::new();
    for (r, p) in results {
        match p {
            Ok(cycle) => points.push(RootAnglePoint {
                root_angle_rad: r,
                cycle,
            }),
            Err(e) => failures.push((r, e)),
        }
    }
    (points, failures)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::FitTable;

    /// The bending family's damping march and the seed search it replaced are two methods
    /// for the same cycle: at root angles across the range (the thesis's Table 5 set and its
    /// wing), the onset the march finds is the one the seeds find, to 1e-6 m/s (both solve
    /// eqs 3.144-3.149 to the same tolerance).
    #[test]
    fn the_bending_march_finds_the_cycle_the_seeds_find() {
        let wing = Wing::chen1993();
        let aero = FitTable::chen1993_table5().model();
        let settings = BranchSettings::default();
        for deg in [2.0, 6.0, 10.0, 14.0] {
            let r = f64::to_radians(deg);
            let marched = flutter_onset_of(
                &wing,
                aero,
                r,
                1f64.to_radians(),
                BranchFamily::Bending,
                &settings,
            )
            .unwrap();
            let model = FlutterModel::new(&wing, aero, r).unwrap();
            let speeds: Vec<f64> = (1..=80).map(|i| 0.5 * i as f64).collect();
            let (path, _) = static_path(&wing, aero, r, &speeds).unwrap();
            let seeds: Vec<&StaticPoint> = path.iter().step_by(4).collect();
            let q2s = 1f64.to_radians() / (0.5 * model.modes_at_stall.1);
            let bending = |p: &HarmonicBalancePoint| family(p) == CycleKind::Bending;
            let seeded = onset_by_seeds(
                &wing,
                &model,
                &seeds,
                q2s,
                BranchFamily::Bending,
                &bending,
                &settings,
            )
            .unwrap()
            .unwrap();
            let seeded = model
                .solve_at_amplitude(
                    seeded.x,
                    seeded.q2s,
                    1f64.to_radians(),
                    NewtonSettings::new(1e-10, 40),
                )
                .unwrap();
            assert_eq!(marched.family, CycleKind::Bending);
            assert!(
                (marched.point.speed_mps - seeded.speed_mps).abs() < 1e-6,
                "{deg} deg: march {} m/s, seeds {} m/s",
                marched.point.speed_mps,
                seeded.speed_mps
            );
        }
    }
}
