//! Time marching of the model under a prescribed motion, and the periodic response to a
//! pitch oscillation.

use super::equations::{BeddoesLeishman, BlInput, BlLoads, BlState, Instant, MemoryTerms, STATES};
use super::memory::{Level, StallMemory};
use crate::error::{invalid, Result};
use crate::signal::HarmonicSet;
use std::f64::consts::TAU;

/// One output sample of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlSample {
    /// Time, semichords from the start of the run.
    pub tau: f64,
    /// Incidence, radians.
    pub alpha: f64,
    /// The loads.
    pub loads: BlLoads,
}

/// A run of the model: its state, memory and time.
#[derive(Debug, Clone)]
pub struct BlRun<'a> {
    model: &'a BeddoesLeishman,
    /// The continuous state.
    pub state: BlState,
    /// The discrete memory.
    pub memory: StallMemory,
    /// Time, semichords.
    pub tau: f64,
    /// The stall ratio at the previous step's start (the extremes need three levels).
    previous_theta: f64,
    /// For a prescribed pitch oscillation, the linear states' periodic solution: they are
    /// then not integrated (nothing else depends on them) but evaluated where the loads are.
    periodic_linear: Option<PeriodicLinear>,
    /// The instant of the current state, when the last step's memory update changed
    /// nothing (it is then the next step's first stage).
    current: Option<Instant>,
}

/// The periodic solution of the 8 linear indicial states under `α = α0 + αv sin(k τ)`:
/// `x_j = m_j + a_j sin(k τ) + b_j cos(k τ)`. Their transients decay as `exp(d_j τ)`, the
/// slowest `d = -β² b1` (0.35 a semichord for the NACA 0012): gone within a cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeriodicLinear {
    k: f64,
    mean: [f64; 8],
    sine: [f64; 8],
    cosine: [f64; 8],
}

impl PeriodicLinear {
    /// The periodic solution for `model` under the oscillation.
    pub fn new(model: &BeddoesLeishman, alpha0_rad: f64, alphav_rad: f64, k: f64) -> Self {
        // Each state's input `g_α α + g_q q`, with q = 2 αv k cos(k τ).
        const GAINS: [(f64, f64); 8] = [
            (1.0, 0.5),
            (1.0, 0.5),
            (1.0, 0.0),
            (0.0, 1.0),
            (1.0, 0.0),
            (1.0, 0.0),
            (0.0, 1.0),
            (0.0, 1.0),
        ];
        let mut out = Self {
            k,
            mean: [0.0; 8],
            sine: [0.0; 8],
            cosine: [0.0; 8],
        };
        for (j, &(ga, gq)) in GAINS.iter().enumerate() {
            let d = model.decay[j];
            let (u0, us, uc) = (ga * alpha0_rad, ga * alphav_rad, 2.0 * gq * alphav_rad * k);
            // x' = d x + u0 + us sin + uc cos, matched term by term.
            let a = (k * uc - d * us) / (k * k + d * d);
            out.mean[j] = -u0 / d;
            out.sine[j] = a;
            out.cosine[j] = -(d * a + us) / k;
        }
        out
    }

    /// Writes the states at `tau` into `x[0..8]`.
    pub fn fill(&self, x: &mut BlState, tau: f64) {
        let (s, c) = (self.k * tau).sin_cos();
        for (j, x) in x[..8].iter_mut().enumerate() {
            *x = self.mean[j] + self.sine[j] * s + self.cosine[j] * c;
        }
    }
}

impl<'a> BlRun<'a> {
    /// A run from `state` at `tau` with no stall remembered.
    pub fn new(model: &'a BeddoesLeishman, state: BlState, tau: f64) -> Self {
        Self {
            model,
            state,
            memory: StallMemory::default(),
            tau,
            previous_theta: 0.0,
            periodic_linear: None,
            current: None,
        }
    }

    /// A run whose linear states follow `periodic` (see [`PeriodicLinear`]) instead of
    /// being integrated: the step is then bounded by the nonlinear lags alone.
    pub fn with_periodic_linear(mut self, periodic: PeriodicLinear) -> Self {
        periodic.fill(&mut self.state, self.tau);
        self.periodic_linear = Some(periodic);
        self
    }

    /// One step of length `h` (semichords) by the classical fourth-order Runge-Kutta
    /// formula with the memory held over the step, then the memory's updates from the
    /// step's two ends (as dos Santos and Marques's integrator makes them, once a step).
    /// Returns the sample at the step's start, with the updated memory (as theirs does).
    pub fn step(&mut self, h: f64, motion: &impl Fn(f64) -> BlInput) -> BlSample {
        let (x0, t0) = (self.state, self.tau);
        self.advance(h, motion);
        let m = self.model;
        let in0 = motion(t0);
        let inst0 = m.instant(&x0, &in0, &self.memory);
        BlSample {
            tau: t0,
            alpha: in0.alpha,
            loads: m.loads(&x0, &in0, &inst0, &self.memory, t0),
        }
    }

    /// One step as [`Self::step`], without the sample.
    pub fn advance(&mut self, h: f64, motion: &impl Fn(f64) -> BlInput) {
        let m = self.model;
        let (x0, t0) = (self.state, self.tau);
        let in0 = motion(t0);
        let linear = self.periodic_linear.is_some();
        let terms = MemoryTerms::of(&self.memory, &m.parameters);
        let memory = self.memory;
        let rate_of = |x: &BlState, input: &BlInput, inst: &Instant| {
            let mut dx = m.rate(x, input, inst);
            if linear {
                dx[..8].fill(0.0);
            }
            dx
        };
        let rate_at = |x: &BlState, input: &BlInput| {
            rate_of(x, input, &m.instant_with(x, input, &memory, &terms))
        };
        let in_mid = motion(t0 + h / 2.0);
        let in1 = motion(t0 + h);
        let k1 = match self.current.take() {
            Some(inst) => rate_of(&x0, &in0, &inst),
            None => rate_at(&x0, &in0),
        };
        let k2 = rate_at(&axpy(&x0, h / 2.0, &k1), &in_mid);
        let k3 = rate_at(&axpy(&x0, h / 2.0, &k2), &in_mid);
        let k4 = rate_at(&axpy(&x0, h, &k3), &in1);
        let mut x1 = x0;
        for j in 0..STATES {
            x1[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
        let inst1 = m.instant_with(&x1, &in1, &memory, &terms);
        let before = Level::of(m, &x0, t0, 2.0 * in0.alpha_rate);
        let after = Level::of(m, &x1, t0 + h, inst1.q);
        self.memory.detect_onset(m, &before, &after, &x1, &inst1);
        self.memory
            .track_extremes(self.previous_theta, &before, after.theta(), x0[12]);
        self.memory.at_crossings(&before, &after);
        if let Some(p) = &self.periodic_linear {
            p.fill(&mut x1, t0 + h);
        }
        self.previous_theta = before.theta();
        self.state = x1;
        self.tau = t0 + h;
        if self.memory == memory {
            self.current = Some(inst1);
        }
    }
}

fn axpy(x: &BlState, a: f64, y: &BlState) -> BlState {
    std::array::from_fn(|j| x[j] + a * y[j])
}

/// How a pitch oscillation is run to its periodic response.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PitchRunSettings {
    /// The largest time step, semichords (smaller where the model's fastest lag needs it).
    pub max_step: f64,
    /// Cycles run and discarded before the cycle returned (at least 1: the memory needs a
    /// cycle's history).
    pub settling_cycles: usize,
    /// The step is at most this fraction of the fastest nonlinear lag (0.4 still keeps the
    /// reference loops within 0.004 of their range; 0.3 with steps of at most 0.1 semichord
    /// within 0.0023).
    pub lag_step_fraction: f64,
}

impl Default for PitchRunSettings {
    /// Steps of at most 0.1 semichord and 0.3 of the fastest lag; one cycle discarded.
    /// Against their code's loops (steps of 1e-4 s, 0.004-0.015 semichord) this is within
    /// 0.0023 of the range (0.0009 at half the step).
    fn default() -> Self {
        Self {
            max_step: 0.1,
            settling_cycles: 1,
            lag_step_fraction: 0.3,
        }
    }
}

/// One cycle of the periodic response to `α = α0 + αv sin(k τ)`: samples at the uniform
/// phases `2π j / n` of the motion, `j = 0..n`.
#[derive(Debug, Clone, PartialEq)]
pub struct PitchCycle {
    /// Mean incidence, radians.
    pub alpha0_rad: f64,
    /// Pitch amplitude, radians.
    pub alphav_rad: f64,
    /// Reduced frequency.
    pub reduced_frequency: f64,
    /// The samples (their `tau` from the run's start, a whole number of periods before the
    /// first).
    pub samples: Vec<BlSample>,
}

impl PitchCycle {
    /// The loads at phase `phase_rad` of the motion, linear between the two samples beside
    /// it (the incidence exact).
    pub fn at_phase(&self, phase_rad: f64) -> BlSample {
        let n = self.samples.len();
        let x = phase_rad.rem_euclid(TAU) / TAU * n as f64;
        let i = (x.floor() as usize).min(n - 1);
        let w = x - i as f64;
        let (a, b) = (&self.samples[i], &self.samples[(i + 1) % n]);
        let mix = |u: f64, v: f64| (1.0 - w) * u + w * v;
        BlSample {
            tau: self.samples[0].tau + phase_rad.rem_euclid(TAU) / self.reduced_frequency,
            alpha: self.alpha0_rad + self.alphav_rad * phase_rad.sin(),
            loads: BlLoads {
                c_n: mix(a.loads.c_n, b.loads.c_n),
                c_m: mix(a.loads.c_m, b.loads.c_m),
                c_c: mix(a.loads.c_c, b.loads.c_c),
                c_l: mix(a.loads.c_l, b.loads.c_l),
            },
        }
    }

    /// The harmonics (mean, first and second) of one load over the cycle, referred to the
    /// pitch phase as every harmonic set of the crate is.
    pub fn harmonics(&self, load: impl Fn(&BlLoads) -> f64) -> HarmonicSet {
        let values: Vec<f64> = self.samples.iter().map(|s| load(&s.loads)).collect();
        HarmonicSet::from_uniform_period(&values).expect("a cycle has thousands of samples")
    }
}

impl BeddoesLeishman {
    /// The nonlinear states in equilibrium with the motion `input` held: the lagged
    /// incidence at the incidence, the lagged separation points at the static one, the
    /// lagged pitch rates at the rate's ratio.
    pub fn quasi_steady_state(&self, input: &BlInput) -> BlState {
        let mut x = [0.0; STATES];
        let f = self.static_separation(input.alpha);
        let r = (input.alpha_rate.abs() / self.parameters.r0).min(1.0);
        x[super::equations::LAGGED_ALPHA] = input.alpha;
        x[9..12].fill(f);
        x[12] = r;
        x[13] = r;
        x
    }

    /// The response to `α = α0 + αv sin(k τ)` once periodic: from the quasi-steady state at
    /// `τ = 0` with no memory, `settings.settling_cycles` cycles discarded and the next
    /// returned, its samples at `τ` from the start. Dos Santos and Marques run one cycle from
    /// rest, then from its end with a fresh memory two cycles discarded and the third kept;
    /// on their five reference cases the two procedures' cycles agree to 1e-4 of the loop
    /// range, while a cycle from rest and none discarded misses by up to 0.21.
    pub fn pitch_response(
        &self,
        alpha0_rad: f64,
        alphav_rad: f64,
        k: f64,
        settings: &PitchRunSettings,
    ) -> Result<PitchCycle> {
        if !(k > 0.0 && k.is_finite()) {
            return Err(invalid("k", k, "the reduced frequency must be positive"));
        }
        if settings.settling_cycles == 0 {
            return Err(invalid(
                "settling_cycles",
                0.0,
                "at least one cycle must be discarded: the stall memory needs a cycle's history",
            ));
        }
        if settings.max_step.is_nan() || settings.max_step <= 0.0 {
            return Err(invalid("max_step", settings.max_step, "must be positive"));
        }
        let period = 2.0 * std::f64::consts::PI / k;
        let fraction = settings.lag_step_fraction;
        if fraction.is_nan() || fraction <= 0.0 || fraction > 1.0 {
            return Err(invalid("lag_step_fraction", fraction, "must lie in (0, 1]"));
        }
        let h_max = settings.max_step.min(fraction / self.fastest_lag_rate());
        let steps = ((period / h_max).ceil() as usize).max(8);
        let h = period / steps as f64;
        let motion = |tau: f64| BlInput::pitch(alpha0_rad, alphav_rad, k, tau);
        let periodic = PeriodicLinear::new(self, alpha0_rad, alphav_rad, k);
        let start = self.quasi_steady_state(&motion(0.0));
        let mut run = BlRun::new(self, start, 0.0).with_periodic_linear(periodic);
        for _ in 0..steps * settings.settling_cycles {
            run.advance(h, &motion);
        }
        let mut cycle = Vec::with_capacity(steps);
        for _ in 0..steps {
            cycle.push(run.step(h, &motion));
        }
        Ok(PitchCycle {
            alpha0_rad,
            alphav_rad,
            reduced_frequency: k,
            samples: cycle,
        })
    }
}
