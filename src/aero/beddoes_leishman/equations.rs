//! The equations of the model at one instant: the state's rate and the loads, given the
//! motion, the continuous state and the stall memory.
//!
//! Equation numbers are dos Santos and Marques (2021), "D&M"; where the variant departs from
//! Leishman and Beddoes (1989), "L&B", the doc says so. Time is `τ = U t / b` throughout, so
//! the impulsive time scale is `T_I = 2 M` and every lag is in semichords.

use super::memory::StallMemory;
use super::parameters::{BlParameters, IndicialConstants};
use std::f64::consts::PI;

/// The number of continuous states: 8 linear indicial states, the lagged incidence, three
/// lagged separation points (normal force, moment, chord force) and two lagged reduced
/// pitch rates.
pub const STATES: usize = 14;

/// The continuous state (`τ` units: the indicial states are the dimensional ones times
/// `U / b`).
pub type BlState = [f64; STATES];

/// Index of the lagged incidence `α'` in the state.
pub const LAGGED_ALPHA: usize = 8;
/// Index of the lagged reduced pitch rate `R_D` (lag `3 Ta`).
pub const LAGGED_RATE: usize = 12;

/// The motion at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlInput {
    /// Incidence, radians.
    pub alpha: f64,
    /// `dα/dτ`, radians per semichord.
    pub alpha_rate: f64,
    /// `d²α/dτ²`.
    pub alpha_acceleration: f64,
    /// The reduced frequency `k` that scales the pitch acceleration's ratio `Ṙ` (D&M's
    /// static-stall modifier).
    pub reduced_frequency: f64,
}

impl BlInput {
    /// The motion `α = α0 + αv sin(k τ)` at `τ`.
    pub fn pitch(alpha0_rad: f64, alphav_rad: f64, k: f64, tau: f64) -> Self {
        let (s, c) = (k * tau).sin_cos();
        Self {
            alpha: alpha0_rad + alphav_rad * s,
            alpha_rate: alphav_rad * k * c,
            alpha_acceleration: -alphav_rad * k * k * s,
            reduced_frequency: k,
        }
    }
}

/// The model at one Mach number: its parameters, the indicial constants and the diagonal
/// linear system of the attached flow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeddoesLeishman {
    /// The parameters.
    pub parameters: BlParameters,
    /// The indicial constants at the Mach number.
    pub indicial: IndicialConstants,
    /// Decay rates of the 8 linear states, per semichord (negative).
    pub(crate) decay: [f64; 8],
}

/// Everything derived from the motion, state and memory at one instant that both the
/// state's rate and the loads use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Instant {
    /// Reduced pitch rate `q = 2 dα/dτ`.
    pub q: f64,
    /// `|q/2| / r0`, unbounded.
    pub rate_ratio: f64,
    /// `R = min(|q/2| / r0, 1)`.
    pub r: f64,
    /// Stall ratio `θ = α' / α_cr`.
    pub theta: f64,
    /// The light-stall factor `P` (0 on the upstroke).
    pub light_stall: f64,
    /// 1 on a downstroke after stall, else 0 (`S`).
    pub stalled: f64,
    /// The quasi-static separation point of the incidence, `f(α)`.
    pub f_static: f64,
    /// `Σ2`, how near stall the last minimum of `θ` came.
    pub sigma2: f64,
    /// Unlagged separation points `f'` of the normal force, moment and chord force.
    pub f_prime: [f64; 3],
    /// Their lags `T_f`, semichords.
    pub t_f: [f64; 3],
}

/// The parts of the equations that depend on the memory alone: constant over a time step
/// (the memory changes only between steps), computed once a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MemoryTerms {
    /// `T = exp(-50 R_Dm)`: near 1 in quasi-static motion.
    static_condition: f64,
    /// `P` and `S` of a downstroke (0 on the upstroke).
    light_stall_down: f64,
    stalled_down: f64,
    /// `Σ1` of a downstroke.
    sigma1_down: f64,
    /// `min(|θ_min|^2.5, 0.5)` (0 when `θ` or `θ_min` is 0).
    sigma2: f64,
    /// The downstroke's continuation of `fb`.
    fb_ext: f64,
    /// `(1 - cos(2π R_D,tv0)) / 2`, `1 - R_D,tv0²` and `(1 - R_D,tv0)^(1/4)`.
    onset_cos: f64,
    onset_square: f64,
    onset_root: f64,
}

impl MemoryTerms {
    /// The terms of `memory` for the parameters `p`.
    pub fn of(memory: &StallMemory, p: &BlParameters) -> Self {
        let static_condition = (-50.0 * memory.rd_m).exp();
        let stalled = memory.theta_max.abs() > 1.0;
        let light = if stalled {
            (-p.gamma_ls * (memory.theta_max.abs().powi(4) - 1.0)).exp()
        } else {
            0.0
        };
        let rd_v = memory.rd_tv0;
        Self {
            static_condition,
            light_stall_down: light,
            stalled_down: if stalled { 1.0 } else { 0.0 },
            sigma1_down: if stalled {
                light.powi(3) * (1.0 - static_condition)
            } else {
                0.0
            },
            sigma2: memory.theta_min.abs().powf(2.5).min(0.5),
            fb_ext: if stalled { p.fb } else { p.f0 },
            onset_cos: (1.0 - (2.0 * PI * rd_v).cos()) / 2.0,
            onset_square: 1.0 - rd_v * rd_v,
            onset_root: (1.0 - rd_v).max(0.0).powf(0.25),
        }
    }
}

/// The loads at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlLoads {
    /// Normal force.
    pub c_n: f64,
    /// Quarter-chord moment, nose up positive.
    pub c_m: f64,
    /// Chord force, positive forward.
    pub c_c: f64,
    /// Lift, `C_N cos α + C_C sin α`.
    pub c_l: f64,
}

impl BeddoesLeishman {
    /// The model with parameters `parameters` at Mach number `mach`.
    pub fn new(parameters: BlParameters, mach: f64) -> crate::error::Result<Self> {
        parameters.validate()?;
        let p = &parameters;
        let ind = IndicialConstants::at_mach(mach, p)?;
        let b2 = ind.beta * ind.beta;
        let decay = [
            -b2 * p.b1,
            -b2 * p.b2,
            -1.0 / (ind.k_alpha * ind.t_i),
            -1.0 / (ind.k_q * ind.t_i),
            -1.0 / (p.b3 * ind.k_alpha_moment * ind.t_i),
            -1.0 / (p.b4 * ind.k_alpha_moment * ind.t_i),
            -p.b5 * b2,
            -1.0 / (ind.k_q_moment * ind.t_i),
        ];
        Ok(Self {
            parameters,
            indicial: ind,
            decay,
        })
    }

    /// The fastest rate of the nonlinear lags, per semichord: `4 / Ta` (the rate lag's
    /// shortest `Ta / 4`) or `8 / Tf0` (the moment's separation lag on a downstroke, at
    /// least `Tf0 / 8`), whichever is larger.
    pub fn fastest_lag_rate(&self) -> f64 {
        let p = &self.parameters;
        (4.0 / p.ta).max(8.0 / p.tf0)
    }

    /// The fastest rate of all the states, per semichord (the linear states' decay
    /// included): what bounds an explicit step of the whole system.
    pub fn fastest_rate(&self) -> f64 {
        self.decay
            .iter()
            .map(|d| d.abs())
            .fold(self.fastest_lag_rate(), f64::max)
    }

    /// The stall ratio `θ = α' / α_cr`, `α_cr = α_ss + (α_ds0 - α_ss) R_Dθ` (D&M eq. 13).
    pub fn stall_ratio(&self, x: &BlState) -> f64 {
        x[LAGGED_ALPHA] / self.critical_angle(x)
    }

    /// The critical angle `α_cr` of dynamic stall onset.
    pub fn critical_angle(&self, x: &BlState) -> f64 {
        let p = &self.parameters;
        p.alpha_ss + (p.alpha_ds0 - p.alpha_ss) * x[13]
    }

    /// The quasi-static separation point `f(α)` (D&M eq. 9; L&B's exponential Kirchhoff fit
    /// with the break at `α_ss`, `f = fb` there).
    pub fn static_separation(&self, alpha: f64) -> f64 {
        let p = &self.parameters;
        let a = alpha.abs();
        if a <= p.alpha_ss {
            1.0 - (1.0 - p.fb) * ((a - p.alpha_ss) / p.s1).exp()
        } else {
            p.f0 + (p.fb - p.f0) * ((p.alpha_ss - a) / p.s2).exp()
        }
    }

    /// The quantities of one instant.
    pub fn instant(&self, x: &BlState, input: &BlInput, memory: &StallMemory) -> Instant {
        self.instant_with(x, input, memory, &MemoryTerms::of(memory, &self.parameters))
    }

    /// The quantities of one instant, with the memory's terms already computed.
    pub fn instant_with(
        &self,
        x: &BlState,
        input: &BlInput,
        memory: &StallMemory,
        terms: &MemoryTerms,
    ) -> Instant {
        let p = &self.parameters;
        let q = 2.0 * input.alpha_rate;
        let rate_ratio = (q / 2.0).abs() / p.r0;
        let r = rate_ratio.min(1.0);
        let rd = x[LAGGED_RATE];
        let theta = self.stall_ratio(x);
        let breaks = self.break_angles(x, rate_ratio, r, q * theta, terms);
        let f_static = self.static_separation(input.alpha);
        let sigma2 = if memory.theta_min * theta != 0.0 {
            terms.sigma2
        } else {
            0.0
        };
        let rate_change = input.alpha_acceleration / (input.reduced_frequency * p.r0);
        let upstroke = theta * q > 0.0;
        let sep = Separation {
            so: x[LAGGED_ALPHA].abs(),
            rd,
            r,
            upstroke,
            // Σ1 is P³ (1 - T) with the instant's P: 0 on the upstroke, where it is not used.
            sigma1: terms.sigma1_down,
            sigma2,
            fb_ext: terms.fb_ext,
            rate_change: rate_change.clamp(-1.0, 1.0),
            d_s2mc: terms.static_condition.powi(2) / 2.0,
            onset: [terms.onset_cos, terms.onset_square, terms.onset_root],
        };
        let f_prime = [
            self.normal_separation(&sep, breaks.alpha1[0]),
            self.moment_separation(&sep, breaks.alpha1[1]),
            self.chord_separation(&sep, breaks.alpha1[2]),
        ];
        Instant {
            q,
            rate_ratio,
            r,
            theta,
            light_stall: breaks.light_stall,
            stalled: breaks.stalled,
            f_static,
            sigma2,
            f_prime,
            t_f: self.separation_lags(theta, q, r, x[13], &breaks),
        }
    }

    /// The state's rate `dx/dτ` (D&M eqs. 1-8 and 28-33).
    pub fn rate(&self, x: &BlState, input: &BlInput, inst: &Instant) -> BlState {
        let p = &self.parameters;
        let (a, q) = (input.alpha, inst.q);
        let d = &self.decay;
        let inputs = [a + q / 2.0, a + q / 2.0, a, q, a, a, q, q];
        let mut dx = [0.0; STATES];
        for j in 0..8 {
            dx[j] = d[j] * x[j] + inputs[j];
        }
        dx[LAGGED_ALPHA] = (a - x[LAGGED_ALPHA]) / p.ta;
        for j in 0..3 {
            dx[9 + j] = (inst.f_prime[j] - x[9 + j]) / inst.t_f[j];
        }
        let rd = x[LAGGED_RATE];
        dx[LAGGED_RATE] = (inst.r - rd) / (3.0 * p.ta);
        dx[13] = (inst.r - x[13]) * (4.0 - p.fss * rd * rd) / p.ta;
        dx
    }

    /// The loads at `tau` (D&M eqs. 14-27): attached and separated normal force, the centre
    /// of pressure's move with the lagged separation point, the chord force, the vortex.
    pub fn loads(
        &self,
        x: &BlState,
        input: &BlInput,
        inst: &Instant,
        memory: &StallMemory,
        tau: f64,
    ) -> BlLoads {
        let p = &self.parameters;
        let ind = &self.indicial;
        let (m, ti, alpha, q) = (ind.mach, ind.t_i, input.alpha, inst.q);
        let b2 = ind.beta * ind.beta;
        let alpha_e = b2 * (p.a1 * p.b1 * x[0] + p.a2 * p.b2 * x[1]);
        let c_n_circ = p.c_n_alpha * (alpha_e - p.alpha_zero_lift).sin();
        let f_n = x[9].max(0.0);
        let c_nf = c_n_circ * ((1.0 + f_n.sqrt()) / 2.0).powi(2);
        let c_ni = -4.0 / (m * ind.k_alpha * ti) * x[2] - 1.0 / (m * ind.k_q * ti) * x[3]
            + 4.0 * alpha / m
            + q / m;
        let c_mf = self.centre_of_pressure(x, inst) * c_nf;
        let c_mi = p.a3 / (m * p.b3 * ind.k_alpha_moment * ti) * x[4]
            + p.a4 / (m * p.b4 * ind.k_alpha_moment * ti) * x[5]
            + 7.0 / (12.0 * m * ind.k_q_moment * ti) * x[7]
            - alpha / m
            - 7.0 * q / (12.0 * m);
        let c_c = self.chord_force(x, alpha, alpha_e, inst.theta);
        let (cn_v, cm_v) = self.vortex(inst, memory, tau);
        let c_n = c_nf + c_ni + cn_v;
        BlLoads {
            c_n,
            c_m: c_mf + c_mi + p.c_m0 + cm_v,
            c_c,
            c_l: c_n * alpha.cos() + c_c * alpha.sin(),
        }
    }

    /// The centre of pressure behind the quarter chord, `ΔCP = K0 + K1 (1 - f'') +
    /// K2 sin(π f''^κ) + K3 d` (D&M eq. 22). Departure from L&B: the upstroke term
    /// `d = -R |θ| (1 - f'')` and, on a stalled downstroke, `K2` grown by
    /// `R R_D³ (1 - P) |θ|^(1/4)`.
    fn centre_of_pressure(&self, x: &BlState, inst: &Instant) -> f64 {
        let p = &self.parameters;
        let f_m = x[10].max(0.0);
        let (d, k2) = if inst.theta * inst.q > 0.0 {
            (-inst.r * inst.theta.abs() * (1.0 - f_m), p.k2)
        } else {
            let rd = x[LAGGED_RATE];
            let grow = inst.r * rd.powi(3) * inst.stalled * (1.0 - inst.light_stall);
            (0.0, p.k2 * (1.0 + grow * inst.theta.abs().powf(0.25)))
        };
        p.k0 + p.k1 * (1.0 - f_m) + k2 * (PI * f_m.powf(p.kappa)).sin() + p.k3 * d
    }

    /// The chord force (D&M eq. 25): the leading-edge suction of the attached flow, scaled
    /// by the lagged separation point to the power `|θ|`, less `E0` terms that let it turn
    /// negative after stall, and the drag at zero incidence.
    fn chord_force(&self, x: &BlState, alpha: f64, alpha_e: f64, theta: f64) -> f64 {
        let p = &self.parameters;
        let rd = x[LAGGED_RATE];
        let e = alpha_e - p.alpha_zero_lift;
        let f_c = x[11].max(0.0).powf(theta.abs());
        let offset = if theta.abs() < 1.0 {
            p.e0 * rd * rd
        } else {
            let zeta = (1.0 / rd).min(20.0);
            p.e0 * (rd * rd + p.e1 * (1.0 - (-zeta * (theta.abs() - 1.0)).exp()))
        };
        -p.c_d0 * alpha.cos() + p.c_n_alpha * e * e.sin() * (f_c - offset)
    }
}

/// The break angles of the three separation points at one instant and the stall factors.
struct Breaks {
    alpha1: [f64; 3],
    light_stall: f64,
    stalled: f64,
}

/// The inputs of the separation points' equations.
struct Separation {
    so: f64,
    rd: f64,
    r: f64,
    upstroke: bool,
    sigma1: f64,
    sigma2: f64,
    fb_ext: f64,
    /// `Ṙ`, the pitch acceleration's ratio, within ±1.
    rate_change: f64,
    d_s2mc: f64,
    /// `(1 - cos(2π R_D,tv0)) / 2`, `1 - R_D,tv0²`, `(1 - R_D,tv0)^(1/4)`.
    onset: [f64; 3],
}

/// `1 - (1 - fb) exp((|α'| - α1) / S)`: the attached branch of a separation point.
fn attached(fb: f64, so: f64, alpha1: f64, s: f64) -> f64 {
    1.0 - (1.0 - fb) * ((so - alpha1) / s).exp()
}

impl BeddoesLeishman {
    /// The break angles `α1` (D&M eqs. 10-12): on the upstroke raised with the critical
    /// angle; on a downstroke after stall lowered by `Δα0 + Δα1 R (1 + 2 P sqrt(R_D))` to
    /// delay reattachment (a departure from L&B, whose `α1` is one static break).
    fn break_angles(
        &self,
        x: &BlState,
        rate_ratio: f64,
        r: f64,
        tq: f64,
        m: &MemoryTerms,
    ) -> Breaks {
        let p = &self.parameters;
        let (rd, rdt) = (x[LAGGED_RATE], x[13]);
        let static_condition = m.static_condition;
        let (dn, dm, dc, light_stall, stalled) = if tq >= 0.0 {
            let dn = (p.alpha_ds0 - p.alpha_ss) * rdt;
            (
                dn,
                dn + p.d_cm,
                dn * p.z_cc + p.d_cc * (1.0 - rdt),
                0.0,
                0.0,
            )
        } else {
            let (pl, s) = (m.light_stall_down, m.stalled_down);
            let dn = -s
                * (p.delta_alpha_0 + p.delta_alpha_1 * rate_ratio * (1.0 + pl * 2.0 * rd.sqrt()));
            let cont = s * p.delta_alpha_0 * (1.0 - rdt) * (1.0 - static_condition);
            let dm = dn * (1.0 - p.z_cm * r * r) + p.d_cm * (1.0 - rdt) + cont;
            let dc = dn * (1.0 + (1.0 - rdt) * (1.0 - pl)) + p.d_cc * (1.0 - rdt) + cont;
            (dn, dm, dc, pl, s)
        };
        Breaks {
            alpha1: [p.alpha_ss + dn, p.alpha_ss + dm, p.alpha_ss + dc],
            light_stall,
            stalled,
        }
    }

    /// The normal force's unlagged separation point `f'_N` of the lagged incidence (D&M
    /// eqs. 15-18, with their modifiers of `S1`, `S2` and `f0`).
    fn normal_separation(&self, s: &Separation, alpha1: f64) -> f64 {
        let p = &self.parameters;
        if s.so <= alpha1 {
            let s1 = if s.upstroke {
                p.s1
            } else {
                p.s1 * (1.0 + s.r * s.r)
            };
            return attached(p.fb, s.so, alpha1, s1);
        }
        let [cos_v, square_v, _] = s.onset;
        let f0 = p.f0 + s.sigma2 / 4.0 * cos_v + s.sigma2 / 20.0 * square_v;
        let mid = p.fsig2_n * s.sigma2 * s.rd * (1.0 - s.rd);
        // D&M's quasi-static modifier: only where the motion is slow and not turning.
        let d_s2n = (-20.0 * s.rd - 30.0 * s.rate_change.abs()).exp();
        let slow = p.fs2_n * (1.0 - s.rd.sqrt()) - d_s2n;
        if s.upstroke {
            let s2 = p.s2 * (1.0 + slow + mid);
            return f0 + (p.fb - f0) * ((alpha1 - s.so) / s2).exp();
        }
        let s2 = p.s2 * (1.0 + slow + p.fsig_1n * s.sigma1 + mid);
        self.downstroke_separation(s, alpha1, f0, s2)
    }

    /// The downstroke's separated branch: the attached curve with a flattened `S1 = 2 S1`
    /// while it stays above `fb_ext`, else the separated curve shifted to join it there.
    fn downstroke_separation(&self, s: &Separation, alpha1: f64, f0: f64, s2: f64) -> f64 {
        let p = &self.parameters;
        let s1 = 2.0 * p.s1;
        let ext = attached(p.fb, s.so, alpha1, s1);
        if ext > s.fb_ext {
            return ext;
        }
        let w = s1 * ((s.fb_ext - 1.0) / (p.fb - 1.0)).ln();
        f0 + (s.fb_ext - f0) * ((alpha1 + w - s.so) / s2).exp()
    }

    /// The moment's unlagged separation point `f'_M` (D&M's moment modifiers).
    fn moment_separation(&self, s: &Separation, alpha1: f64) -> f64 {
        let p = &self.parameters;
        if s.so <= alpha1 {
            return attached(p.fb, s.so, alpha1, p.s1 * (1.0 - s.rd * s.rd / 2.0));
        }
        let [cos_v, square_v, _] = s.onset;
        let f0 = p.f0 + s.sigma2 / 4.0 * cos_v + s.sigma2 / 4.0 * square_v;
        if s.upstroke {
            let s2 = p.s2 * (1.0 + s.rd);
            return f0 + (p.fb - f0) * ((alpha1 - s.so) / s2).exp();
        }
        let s2 = p.s2 * (1.0 + 2.0 * s.rd + s.d_s2mc);
        self.downstroke_separation(s, alpha1, f0, s2)
    }

    /// The chord force's unlagged separation point `f'_C` (D&M's chord-force modifiers).
    fn chord_separation(&self, s: &Separation, alpha1: f64) -> f64 {
        let p = &self.parameters;
        if s.so <= alpha1 {
            let s1 = if s.upstroke {
                p.s1 * (1.0 - 0.75 * s.rd)
            } else {
                p.s1 * (1.0 + s.rd)
            };
            return attached(p.fb, s.so, alpha1, s1);
        }
        let [cos_v, square_v, root_v] = s.onset;
        let f0 =
            (p.f0 + s.sigma2 / 2.0 * cos_v + s.sigma2 / 4.0 * square_v + p.df0_c * root_v).min(0.2);
        if s.upstroke {
            let s2 = p.s2 * (1.0 + p.fs2_c_up * s.r * s.r - s.d_s2mc);
            return f0 + (p.fb - f0) * ((alpha1 - s.so) / s2).exp();
        }
        let s2 =
            p.s2 * (1.0 + 2.0 * s.r * s.r + p.fs2_c_down * s.sigma1 * s.rd.powf(0.25) - s.d_s2mc);
        self.downstroke_separation(s, alpha1, f0, s2)
    }

    /// The lags of the three separation points (D&M eqs. 19-21): `Tf0` on the upstroke
    /// (half for the chord force, growing with `θ²` past stall); on a downstroke after
    /// stall lengthened as the lagged pitch rate falls.
    fn separation_lags(&self, theta: f64, q: f64, r: f64, rdt: f64, b: &Breaks) -> [f64; 3] {
        let tf0 = self.parameters.tf0;
        let th = theta.abs();
        if theta * q >= 0.0 {
            let c = if th < 1.0 {
                tf0 / 2.0
            } else {
                tf0 / 2.0 * th * th
            };
            return [tf0, tf0, c];
        }
        let s = b.stalled;
        let rdt = rdt.max(1e-12);
        let n = (tf0 * (1.0 + s * (rdt.powf(-0.25) - r.powf(0.25)))).max(tf0 / 2.0);
        let m = (n + tf0 * (s / rdt * (rdt.powf(-0.125) - r.powf(0.125))))
            / (4.0 - 2.0 * b.light_stall);
        let c = if th < 1.0 {
            tf0 * (0.5 + r)
        } else {
            tf0 * (th * th / 2.0 + r)
        };
        [n, m, c]
    }

    /// The vortex loads (D&M eqs. 34-41): a primary vortex over `2 T_vL` from stall onset,
    /// a secondary after the gap `g_v T_vL` and a third shed while the second is half-way;
    /// each normal force times `-Vm` (and `R_D³` for the later ones) gives its moment.
    /// Departure from L&B: the vortex loads are algebraic in time since onset, scaled by
    /// the separation points' difference at onset, not a lagged vortex-lift state.
    fn vortex(&self, inst: &Instant, m: &StallMemory, tau: f64) -> (f64, f64) {
        let p = &self.parameters;
        let tau_v = (tau - m.tv0).max(0.0);
        let mut cn = 0.0;
        let mut cm = 0.0;
        if tau_v <= 2.0 * m.tvl_tv0 {
            let strength = p.vn1 * m.rd_tv0.powf(p.nu_1);
            let shape = (PI * tau_v / (2.0 * m.tvl_tv0))
                .sin()
                .max(0.0)
                .powf(p.nu_2 + m.rd_tv0);
            let scale = (p.tvl / m.tvl_tv0).powi(2);
            let v = strength * m.f_diff_tv0 * shape * m.theta_tv0.signum0() * scale;
            cn += v;
            cm -= p.vm * v * scale;
        }
        let gap = m.vortex_gap(p) * m.tvl_tv0;
        let (t2, r3) = (m.tvl_tv0_2, m.rd_tv0_2.powi(3));
        let mut strength =
            p.vn2 * m.rd_tv0_2.powf(p.nu_1.sqrt()) * (1.0 - (inst.sigma2 / 0.5).powi(2));
        if inst.theta * inst.q < 0.0 {
            strength *= 1.0 - inst.r * inst.light_stall;
        }
        if tau_v > gap && tau_v <= gap + 2.0 * t2 {
            let shape = (1.0 - (2.0 * PI * (tau_v - gap) / (2.0 * t2)).cos()) / 2.0;
            let v = strength * m.f_diff_tv0 * shape * inst.theta.signum0();
            cn += v;
            cm -= p.vm * v * r3;
        }
        if tau_v > gap + t2 / 2.0 && tau_v <= gap + 3.5 * t2 {
            let shape = (1.0 - (2.0 * PI * (tau_v - gap - t2 / 2.0) / (3.0 * t2)).cos()) / 2.0;
            let v = 0.75 * strength * m.f_diff_tv0_2.max(0.0).sqrt() * shape * inst.theta.signum0();
            cn += v;
            cm -= p.vm / 2.0 * v * r3;
        }
        (cn, cm)
    }
}

/// MATLAB's `sign`: 0 at 0.
pub(crate) trait Signum0 {
    /// -1, 0 or 1.
    fn signum0(self) -> f64;
}

impl Signum0 for f64 {
    fn signum0(self) -> f64 {
        if self > 0.0 {
            1.0
        } else if self < 0.0 {
            -1.0
        } else {
            0.0
        }
    }
}
