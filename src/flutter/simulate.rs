//! Time integration of the coupled ONERA-structure system and the judgement of where it
//! settles: the check on the harmonic balance that the thesis's conclusion asks for.
//!
//! The stall-station angle of attack is sampled at a fixed step of `τ` (from the dense
//! output) and cut into cycles at its upward crossings of the previous cycle's mean. Each
//! cycle gives its period, mean and first-harmonic amplitude (trapezoidal Fourier integrals
//! over exactly that period). Only the current cycle's samples and the last cycle records
//! are kept: memory does not grow with the length of the run unless a history is asked for.

use super::branches::static_path;
use super::harmonic_balance::{FlutterModel, HarmonicBalancePoint};
use super::time_domain::{index, RMode, TimeDomainModel, STATES};
use crate::aero::AirfoilModel;
use crate::error::{invalid, Result};
use crate::numeric::dopri::{integrate, DormandPrince, IntegrationStats};
use crate::structure::Wing;
use serde::Serialize;
use std::collections::VecDeque;
use std::f64::consts::TAU;
use std::ops::ControlFlow;

/// Settings of a simulation.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimulationSettings {
    /// Where the r-coefficients are evaluated (frozen by default: the verification model).
    pub r_mode: RMode,
    /// Length of the run at most, in torsion periods `2π / kα` (docs/DESIGN.md `--cycles`).
    pub max_cycles: f64,
    /// Stop as soon as the oscillation is judged settled.
    pub stop_when_settled: bool,
    /// Number of last cycles over which the settled state is judged (8).
    pub judged_cycles: usize,
    /// Largest relative spread of amplitude and period over the judged cycles for
    /// "settled" (1e-3).
    pub settle_tolerance: f64,
    /// Samples of the stall-station angle per torsion period (256).
    pub samples_per_period: usize,
    /// Time constant of the cycle-mean filters of the frozen r mode, torsion periods (2).
    pub mean_filter_periods: f64,
    /// Amplitude of the stall-station angle beyond which the run stops as growing, degrees.
    pub max_amplitude_deg: f64,
    /// Integrator tolerances.
    pub integrator: DormandPrince,
}

impl Default for SimulationSettings {
    fn default() -> Self {
        Self {
            r_mode: RMode::Frozen,
            max_cycles: 400.0,
            stop_when_settled: true,
            judged_cycles: 8,
            settle_tolerance: 1e-3,
            samples_per_period: 256,
            mean_filter_periods: 2.0,
            max_amplitude_deg: 60.0,
            integrator: DormandPrince {
                rtol: 1e-8,
                atol: 1e-10,
                ..DormandPrince::default()
            },
        }
    }
}

impl SimulationSettings {
    /// Refuses cycle counts, tolerances and amplitudes that are not positive, fewer than three
    /// judged cycles, and an integrator whose settings are not positive.
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("cycles", self.max_cycles),
            ("settle_tolerance", self.settle_tolerance),
            ("max_amplitude_deg", self.max_amplitude_deg),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(invalid(name, v, "must be positive"));
            }
        }
        if self.judged_cycles < 3 {
            return Err(invalid(
                "judged_cycles",
                self.judged_cycles as f64,
                "at least 3 cycles are needed to judge a trend",
            ));
        }
        if self.samples_per_period < 16 {
            return Err(invalid(
                "samples_per_period",
                self.samples_per_period as f64,
                "at least 16",
            ));
        }
        Ok(())
    }
}

/// Where a simulation ended up.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Settlement {
    /// Periodic: amplitude and period steady over the judged cycles.
    Settled,
    /// The amplitude grows cycle after cycle (or passed the amplitude limit).
    Growing,
    /// The amplitude decays cycle after cycle (or the motion died out).
    Decaying,
    /// None of these: too few cycles, or amplitude and period wander.
    NotPeriodic,
    /// The angle left the amplitude limit before a single cycle could be measured (static
    /// divergence, or flutter far past its onset): there is no amplitude or frequency.
    Diverged,
}

impl Settlement {
    /// `settled`, `growing`, `decaying` or `not periodic`.
    pub fn name(&self) -> &'static str {
        match self {
            Settlement::Settled => "settled",
            Settlement::Growing => "growing",
            Settlement::Decaying => "decaying",
            Settlement::NotPeriodic => "not periodic",
            Settlement::Diverged => "diverged",
        }
    }
}

/// One cycle of the stall-station angle, between upward mean crossings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CycleRecord {
    /// `τ` at the start of the cycle.
    pub start_tau: f64,
    /// Period in `τ`.
    pub period_tau: f64,
    /// Mean angle, radians.
    pub mean_rad: f64,
    /// First-harmonic amplitude, radians.
    pub amplitude_rad: f64,
}

/// What a simulation found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimulationResult {
    /// Where the r-coefficients were evaluated over a cycle.
    pub r_mode: RMode,
    /// Flow speed, m/s.
    pub speed_mps: f64,
    /// Root angle, degrees.
    pub root_angle_deg: f64,
    /// How the run started.
    pub start: StartedFrom,
    /// Settled, growing, decaying or not periodic.
    pub settlement: Settlement,
    /// First-harmonic amplitude of the stall-station angle over the last cycle, degrees.
    pub amplitude_deg: f64,
    /// Oscillation frequency from the mean period of the judged cycles, Hz.
    pub frequency_hz: f64,
    /// Mean stall-station angle over the last cycle, degrees.
    pub mean_angle_deg: f64,
    /// Growth rate of the amplitude over the last cycle, 1/s (negative when decaying).
    pub growth_rate_per_s: f64,
    /// Relative spread of the amplitude over the judged cycles.
    pub amplitude_spread: f64,
    /// Relative spread of the period over the judged cycles.
    pub period_spread: f64,
    /// Cycles detected.
    pub cycles: usize,
    /// `τ` reached.
    pub tau_end: f64,
    /// Time reached, s.
    pub time_end_s: f64,
    /// Integrator counts.
    #[serde(skip)]
    pub stats: IntegrationStats,
    /// The last judged cycles.
    #[serde(skip)]
    pub last_cycles: Vec<CycleRecord>,
    /// The state at the end.
    #[serde(skip)]
    pub final_state: [f64; STATES],
}

/// One sample of the time history.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HistorySample {
    /// Non-dimensional time `τ = U t / b`.
    pub tau: f64,
    /// Time, s.
    pub time_s: f64,
    /// Bending coordinate `q̃1`.
    pub q1: f64,
    /// Torsion coordinate `q̃2`.
    pub q2: f64,
    /// `dq̃1/dτ`.
    pub q1_rate: f64,
    /// `dq̃2/dτ`.
    pub q2_rate: f64,
    /// Angle of attack at the stall station, degrees.
    pub alpha_deg: f64,
    /// Stall lift `C_L2` at the stall station.
    pub cl2: f64,
    /// Stall moment `C_M2` at the stall station.
    pub cm2: f64,
}

/// Cuts the sampled angle into cycles (the state of the settled-state detection).
struct CycleMonitor {
    level: f64,
    previous: Option<(f64, f64)>,
    started: bool,
    buffer: Vec<(f64, f64)>,
    records: VecDeque<CycleRecord>,
    keep: usize,
    count: usize,
    stale_after: usize,
    window: usize,
    resets_in_a_row: usize,
    patient: bool,
    window_range: (f64, f64, usize),
    first_range: Option<f64>,
    last_range: Option<f64>,
}

impl CycleMonitor {
    fn new(level: f64, keep: usize, stale_after: usize, window: usize) -> Self {
        Self {
            level,
            previous: None,
            started: false,
            buffer: Vec::new(),
            records: VecDeque::with_capacity(keep + 1),
            keep,
            count: 0,
            stale_after,
            window,
            resets_in_a_row: 0,
            patient: false,
            window_range: (f64::INFINITY, f64::NEG_INFINITY, 0),
            first_range: None,
            last_range: None,
        }
    }

    fn push(&mut self, tau: f64, alpha: f64) {
        if let Some((tp, ap)) = self.previous {
            let level = self.level;
            if ap < level && alpha >= level {
                let tc = tp + (level - ap) / (alpha - ap) * (tau - tp);
                if self.started {
                    self.buffer.push((tc, level));
                    if let Some(r) = close_cycle(&self.buffer) {
                        self.resets_in_a_row = 0;
                        self.records.push_back(r);
                        self.count += 1;
                        if self.records.len() > self.keep {
                            self.records.pop_front();
                        }
                        self.level = r.mean_rad;
                    }
                }
                self.buffer.clear();
                self.buffer.push((tc, level));
                self.started = true;
            }
        }
        // Before the first crossing the buffer collects samples for re-levelling.
        self.buffer.push((tau, alpha));
        let len = self.buffer.len();
        let soft = 6 * self.window;
        // No upward crossing for six torsion periods: the level is outside the motion (its
        // mean has drifted), so take the mean seen so far and start again. When that happens
        // twice in a row with no cycle closed between, the motion is slower than the torsion
        // mode (a bending-type cycle, some 8 torsion periods long): from then on the cutter
        // waits, while the motion since the last crossing still spans the level, up to
        // `stale_after` samples (three wind-off bending periods).
        let give_up = if !self.patient {
            len > soft
        } else if len > soft && (len - soft) % self.window == 0 {
            // (The first point is the last crossing itself, on the level.)
            let (lo, hi) = self.buffer[1..]
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                    (lo.min(p.1), hi.max(p.1))
                });
            !(lo <= self.level && self.level <= hi) || len > self.stale_after
        } else {
            false
        };
        if give_up {
            let n = len as f64;
            self.level = self.buffer.iter().map(|p| p.1).sum::<f64>() / n;
            self.buffer.clear();
            self.started = false;
            self.resets_in_a_row += 1;
            if self.resets_in_a_row >= 2 {
                self.patient = true;
            }
        }
        self.previous = Some((tau, alpha));
        // Range of the angle over windows of one torsion period: the first and the last.
        let (lo, hi, n) = &mut self.window_range;
        *lo = lo.min(alpha);
        *hi = hi.max(alpha);
        *n += 1;
        if *n >= self.window {
            let range = *hi - *lo;
            self.first_range.get_or_insert(range);
            self.last_range = Some(range);
            self.window_range = (f64::INFINITY, f64::NEG_INFINITY, 0);
        }
    }

    /// Relative spread `(max - min) / mean` of amplitude and period over the last `n`.
    fn spreads(&self, n: usize) -> Option<(f64, f64)> {
        if self.records.len() < n {
            return None;
        }
        let last: Vec<&CycleRecord> = self.records.iter().rev().take(n).collect();
        let spread = |f: &dyn Fn(&CycleRecord) -> f64| {
            let (lo, hi, sum) = last
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY, 0.0), |(lo, hi, s), r| {
                    (lo.min(f(r)), hi.max(f(r)), s + f(r))
                });
            let mean = sum / n as f64;
            if mean > 0.0 {
                (hi - lo) / mean
            } else {
                f64::INFINITY
            }
        };
        Some((spread(&|r| r.amplitude_rad), spread(&|r| r.period_tau)))
    }
}

/// Period, mean and first harmonic of one cycle by the trapezoidal rule.
fn close_cycle(points: &[(f64, f64)]) -> Option<CycleRecord> {
    let (ta, tb) = (points.first()?.0, points.last()?.0);
    let period = tb - ta;
    if points.len() < 8 || period <= 0.0 {
        return None;
    }
    let w = TAU / period;
    let (mut m, mut s, mut c) = (0.0, 0.0, 0.0);
    for pair in points.windows(2) {
        let ((t0, a0), (t1, a1)) = (pair[0], pair[1]);
        let h = 0.5 * (t1 - t0);
        m += h * (a0 + a1);
        s += h * (a0 * (w * (t0 - ta)).sin() + a1 * (w * (t1 - ta)).sin());
        c += h * (a0 * (w * (t0 - ta)).cos() + a1 * (w * (t1 - ta)).cos());
    }
    Some(CycleRecord {
        start_tau: ta,
        period_tau: period,
        mean_rad: m / period,
        amplitude_rad: (2.0 / period) * s.hypot(c),
    })
}

/// Integrates `model` from the state `start` and judges where it settles; every sample is
/// handed to `history` when one is given.
pub fn simulate(
    model: &TimeDomainModel,
    start: [f64; STATES],
    start_name: StartedFrom,
    settings: &SimulationSettings,
    mut history: Option<&mut dyn FnMut(&HistorySample)>,
) -> Result<SimulationResult> {
    settings.validate()?;
    let ka = model.torsion_reduced_frequency();
    let period = TAU / ka;
    let dt = period / settings.samples_per_period as f64;
    let tau_end = settings.max_cycles * period;
    let mut monitor = cycle_monitor(model, &start, settings);
    let max_amp = settings.max_amplitude_deg.to_radians();
    let seconds = model.seconds_per_tau();
    let mut next = 0usize;
    let mut blew_up = false;
    let mut sample = |tau: f64, y: &[f64; STATES], monitor: &mut CycleMonitor| {
        let alpha = model.stall_station_angle(y);
        monitor.push(tau, alpha);
        if let Some(h) = history.as_mut() {
            h(&HistorySample {
                tau,
                time_s: tau * seconds,
                q1: y[index::Q1],
                q2: y[index::Q2],
                q1_rate: y[index::Q1_RATE],
                q2_rate: y[index::Q2_RATE],
                alpha_deg: alpha.to_degrees(),
                cl2: y[index::CL2],
                cm2: y[index::CM2],
            });
        }
        alpha
    };
    let end = integrate(model, &settings.integrator, 0.0, start, tau_end, |step| {
        while (next as f64) * dt <= step.t1 {
            let tau = next as f64 * dt;
            let y = if next == 0 {
                *step.y0
            } else {
                step.state_at(tau)
            };
            let alpha = sample(tau, &y, &mut monitor);
            next += 1;
            if (alpha - monitor.level).abs() > max_amp || !alpha.is_finite() {
                blew_up = true;
                return ControlFlow::Break(());
            }
        }
        let done = settings.stop_when_settled
            && monitor
                .spreads(settings.judged_cycles)
                .is_some_and(|(a, p)| {
                    a < settings.settle_tolerance && p < settings.settle_tolerance
                });
        let died = monitor
            .records
            .back()
            .is_some_and(|r| r.amplitude_rad < 1e-9 && monitor.count > 4);
        if done || died {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    })?;
    let j = judge(&monitor, settings, blew_up, seconds);
    let eq = &model.equations;
    Ok(SimulationResult {
        r_mode: model.r_mode,
        speed_mps: model.speed_mps,
        root_angle_deg: eq.root_angle_rad.to_degrees(),
        start: start_name,
        settlement: j.settlement,
        amplitude_deg: j.last.map_or(f64::NAN, |r| r.amplitude_rad.to_degrees()),
        frequency_hz: 1.0 / (j.mean_period * seconds),
        mean_angle_deg: j
            .last
            .map_or(model.stall_station_angle(&end.y), |r| r.mean_rad)
            .to_degrees(),
        growth_rate_per_s: j.growth,
        amplitude_spread: j.amp_spread,
        period_spread: j.per_spread,
        cycles: monitor.count,
        tau_end: end.t,
        time_end_s: end.t * seconds,
        stats: end.stats,
        last_cycles: j.judged,
        final_state: end.y,
    })
}

/// The cycle monitor of a run from `start`. A cycle may be as long as a few periods of the
/// slowest mode: the bending-type cycles near the wind-off bending frequency are some 8
/// torsion periods long. The cycle cutter gives up on a level (and re-levels) only after three
/// wind-off bending periods, at least six torsion periods, without a crossing.
fn cycle_monitor(
    model: &TimeDomainModel,
    start: &[f64; STATES],
    settings: &SimulationSettings,
) -> CycleMonitor {
    let slowest_periods = (3.0 / model.equations.omega_ratio).max(6.0);
    CycleMonitor::new(
        model.stall_station_angle(start),
        settings.judged_cycles.max(4),
        (slowest_periods * settings.samples_per_period as f64).ceil() as usize,
        settings.samples_per_period,
    )
}

/// What the cycles of a run say.
struct Judgement {
    settlement: Settlement,
    /// The last cycle, when there is one.
    last: Option<CycleRecord>,
    /// The cycles judged (the last `judged_cycles`).
    judged: Vec<CycleRecord>,
    /// Their mean period, in τ.
    mean_period: f64,
    /// The growth rate of the last two cycles' amplitude, 1/s.
    growth: f64,
    amp_spread: f64,
    per_spread: f64,
}

/// Judges where a run settled from its cycles (`blew_up`: the angle left the amplitude
/// limit; `seconds`: seconds per τ).
fn judge(
    monitor: &CycleMonitor,
    settings: &SimulationSettings,
    blew_up: bool,
    seconds: f64,
) -> Judgement {
    let n = settings.judged_cycles.min(monitor.records.len());
    let records: Vec<CycleRecord> = monitor.records.iter().copied().collect();
    let last = records.last().copied();
    let (amp_spread, per_spread) = monitor.spreads(n.max(1)).unwrap_or((f64::NAN, f64::NAN));
    let growth = match records.as_slice() {
        [.., a, b] if a.amplitude_rad > 0.0 && b.amplitude_rad > 0.0 => {
            (b.amplitude_rad / a.amplitude_rad).ln() / b.period_tau / seconds
        }
        _ => f64::NAN,
    };
    let judged = &records[records.len() - n..];
    // Ranges of the angle over the first and the last torsion period: the judgement when
    // the cycles are too few or too irregular (several modes, a drifting mean).
    let range_ratio = match (monitor.first_range, monitor.last_range) {
        (Some(a), Some(b)) if a > 0.0 => b / a,
        _ => f64::NAN,
    };
    // A trend counts only when the cycles are regular (periods within 5 %): an irregular
    // motion whose last few amplitudes happen to fall is not decaying.
    let regular = per_spread < 0.05;
    let settlement = if blew_up && last.is_none() {
        Settlement::Diverged
    } else if blew_up {
        Settlement::Growing
    } else if n >= 3
        && amp_spread < settings.settle_tolerance
        && per_spread < settings.settle_tolerance
    {
        Settlement::Settled
    } else if n >= 3
        && regular
        && judged
            .windows(2)
            .all(|w| w[1].amplitude_rad > w[0].amplitude_rad)
    {
        Settlement::Growing
    } else if n >= 3
        && regular
        && judged
            .windows(2)
            .all(|w| w[1].amplitude_rad < w[0].amplitude_rad)
        || last.is_some_and(|r| r.amplitude_rad < 1e-9)
        || range_ratio < 0.1
    {
        Settlement::Decaying
    } else if n < 3 && range_ratio > 10.0 {
        Settlement::Growing
    } else {
        Settlement::NotPeriodic
    };
    let mean_period = if n > 0 {
        judged.iter().map(|r| r.period_tau).sum::<f64>() / n as f64
    } else {
        f64::NAN
    };
    Judgement {
        settlement,
        last,
        judged: judged.to_vec(),
        mean_period,
        growth,
        amp_spread,
        per_spread,
    }
}

/// Where a wing simulation starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    /// At rest on the static equilibrium reached from low speed (the undeformed wing when
    /// there is none at this speed), the stall-station angle disturbed by `disturbance_rad`.
    Rest {
        /// Disturbance of the stall-station angle, degrees.
        disturbance_rad: f64,
    },
    /// On a harmonic-balance solution at the simulated speed.
    Balance(HarmonicBalancePoint),
}

/// Where a simulation actually started (a rest start lands on the undeformed wing where there
/// is no static equilibrium at its speed).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StartedFrom {
    /// On a harmonic-balance solution.
    HarmonicBalance,
    /// On the static equilibrium reached from low speed, disturbed.
    StaticEquilibrium,
    /// On the undeformed wing, disturbed: no static equilibrium at this speed.
    UndeformedWing,
    /// On a state the caller gave ([`simulate`]).
    GivenState,
}

impl StartedFrom {
    /// The start in words, as the tables print it.
    pub fn name(self) -> &'static str {
        match self {
            Self::HarmonicBalance => "harmonic balance",
            Self::StaticEquilibrium => "static equilibrium, disturbed",
            Self::UndeformedWing => {
                "undeformed wing, disturbed (no static equilibrium at this speed)"
            }
            Self::GivenState => "given state",
        }
    }
}

impl std::fmt::Display for StartedFrom {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl Serialize for StartedFrom {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// Simulates the wing with airfoil `aero` at root angle `root_angle_rad` and speed
/// `speed_mps` from `start`.
///
/// ```
/// use stallfit::flutter::simulate::{Settlement, Start};
/// use stallfit::prelude::*;
///
/// // At 1 deg root angle the boundary lies near 20 m/s (Table 1: 21.70 m/s at zero root
/// // angle, lower with stall); at 15 m/s a disturbed static equilibrium is stable.
/// let start = Start::Rest { disturbance_rad: 1f64.to_radians() };
/// let r = simulate_wing(
///     &Wing::chen1993(),
///     FitTable::chen1993_table5().model(),
///     1f64.to_radians(),
///     15.0,
///     start,
///     &SimulationSettings::default(),
///     None,
/// )?;
/// assert_eq!(r.settlement, Settlement::Decaying);
/// assert!(r.amplitude_deg < 0.01 && r.growth_rate_per_s < 0.0);
/// # Ok::<(), stallfit::Error>(())
/// ```
pub fn simulate_wing(
    wing: &Wing,
    aero: AirfoilModel,
    root_angle_rad: f64,
    speed_mps: f64,
    start: Start,
    settings: &SimulationSettings,
    history: Option<&mut dyn FnMut(&HistorySample)>,
) -> Result<SimulationResult> {
    let equations = FlutterModel::new(wing, aero, root_angle_rad)?;
    let model = TimeDomainModel::new(
        equations,
        speed_mps,
        settings.r_mode,
        settings.mean_filter_periods,
    )?;
    let (y0, name) = match start {
        Start::Balance(p) => (model.balance_state(&p)?, StartedFrom::HarmonicBalance),
        Start::Rest { disturbance_rad } => {
            crate::error::finite("disturbance_deg", disturbance_rad)?;
            if disturbance_rad.to_degrees().abs() >= 0.5 * settings.max_amplitude_deg {
                return Err(crate::error::invalid(
                    "disturbance_deg",
                    disturbance_rad.to_degrees(),
                    &format!(
                        "a disturbance must stay below half the amplitude limit ({} deg) that ends \
                         a run as diverged: it is a small push off the equilibrium",
                        settings.max_amplitude_deg
                    ),
                ));
            }
            let mut speeds: Vec<f64> = (1..)
                .map(|i| 0.5 * i as f64)
                .take_while(|&u| u < speed_mps)
                .collect();
            speeds.push(speed_mps);
            let (path, _) = static_path(wing, aero, root_angle_rad, &speeds)?;
            match path.last() {
                Some(p) if (p.speed_mps - speed_mps).abs() < 1e-12 => (
                    model.rest_state(p.q1o, p.q2o, disturbance_rad),
                    StartedFrom::StaticEquilibrium,
                ),
                _ => (
                    model.rest_state(0.0, 0.0, disturbance_rad),
                    StartedFrom::UndeformedWing,
                ),
            }
        }
    };
    simulate(&model, y0, name, settings, history)
}
