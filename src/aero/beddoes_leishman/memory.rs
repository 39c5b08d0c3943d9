//! The model's discrete memory: what it remembers of the last stall onset (for the vortex
//! loads) and of the last extremes of the stall ratio (for reattachment), updated once a
//! time step as dos Santos and Marques's integrator does.

use super::equations::{BeddoesLeishman, BlState, Instant, LAGGED_ALPHA, LAGGED_RATE};
use super::parameters::BlParameters;

/// "No vortex yet": a vortex time so negative that no vortex window is open.
const NO_VORTEX: f64 = -1e9;

/// The largest gap between the primary and the secondary vortex, in `T_vL`.
const MAX_VORTEX_GAP: f64 = 2.5;

/// What the model remembers between time steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StallMemory {
    /// Time of the last dynamic stall onset, semichords.
    pub tv0: f64,
    /// Lagged pitch rate `R_D` at onset.
    pub rd_tv0: f64,
    /// `f'' - f` of the normal force at onset: the primary vortex's strength.
    pub f_diff_tv0: f64,
    /// The primary vortex's convection time, semichords (`T_vL`, lengthened for stall near
    /// the top of the stroke).
    pub tvl_tv0: f64,
    /// Stall ratio at onset (its sign is the vortex's).
    pub theta_tv0: f64,
    /// `f'' - f` when the secondary vortex is shed.
    pub f_diff_tv0_2: f64,
    /// `R_D` when the secondary vortex is shed.
    pub rd_tv0_2: f64,
    /// The secondary vortex's convection time, semichords.
    pub tvl_tv0_2: f64,
    /// Whether a secondary vortex may still be shed after this onset.
    pub second_vortex_pending: bool,
    /// The last minimum of the stall ratio `θ`.
    pub theta_min: f64,
    /// The last maximum of `θ` (0 after a minimum: the next cycle is assumed unstalled).
    pub theta_max: f64,
    /// `R_D` at the last maximum of `θ`.
    pub rd_m: f64,
}

impl Default for StallMemory {
    /// The memory at the start of a run: no stall yet.
    fn default() -> Self {
        Self {
            tv0: 0.0,
            rd_tv0: 0.0,
            f_diff_tv0: 0.0,
            tvl_tv0: NO_VORTEX,
            theta_tv0: 0.0,
            f_diff_tv0_2: 0.0,
            rd_tv0_2: 1.0,
            tvl_tv0_2: NO_VORTEX,
            second_vortex_pending: false,
            theta_min: 0.0,
            theta_max: 1.0,
            rd_m: 1.0,
        }
    }
}

/// The values of one time level that the memory's updates compare across a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Level {
    /// Time, semichords.
    pub tau: f64,
    /// Lagged incidence `α'`.
    pub so: f64,
    /// Critical angle `α_cr`.
    pub so_lim: f64,
    /// Reduced pitch rate `q`.
    pub q: f64,
}

impl Level {
    /// The level of state `x` at `tau` with pitch rate `q`.
    pub fn of(model: &BeddoesLeishman, x: &BlState, tau: f64, q: f64) -> Self {
        Self {
            tau,
            so: x[LAGGED_ALPHA],
            so_lim: model.critical_angle(x),
            q,
        }
    }

    /// The stall ratio `θ`.
    pub fn theta(&self) -> f64 {
        self.so / self.so_lim
    }
}

impl StallMemory {
    /// The gap between the primary and secondary vortex in `T_vL`: `g_v`, widened towards
    /// 2.5 at low pitch rates at onset (D&M eq. 39).
    pub fn vortex_gap(&self, p: &BlParameters) -> f64 {
        if p.g_v < MAX_VORTEX_GAP {
            p.g_v + (MAX_VORTEX_GAP - p.g_v) * (1.0 - self.rd_tv0 * self.rd_tv0)
        } else {
            p.g_v
        }
    }

    /// Stall onset and the secondary vortex over a step from `before` to `after` (state
    /// `x` and instant `inst` at the end): onset when `|α'|` reaches `α_cr`, its time by
    /// linear interpolation; the secondary vortex once `g_v T_vL` has passed, if `f'' > f`.
    pub fn detect_onset(
        &mut self,
        model: &BeddoesLeishman,
        before: &Level,
        after: &Level,
        x: &BlState,
        inst: &Instant,
    ) {
        let p = &model.parameters;
        let rd = x[LAGGED_RATE];
        let f_diff = x[9] - inst.f_static;
        if after.so.abs() >= after.so_lim
            && before.so.abs() < before.so_lim
            && after.tau > before.tau
        {
            let sign = if after.so < 0.0 { -1.0 } else { 1.0 };
            let dt = after.tau - before.tau;
            let rate_so = (after.so - before.so) / dt;
            let rate_lim = sign * (after.so_lim - before.so_lim) / dt;
            self.tv0 = before.tau + (sign * before.so_lim - before.so) / (rate_so - rate_lim);
            self.f_diff_tv0 = f_diff;
            self.rd_tv0 = rd;
            self.tvl_tv0 = if rd > inst.r || inst.theta * inst.q < 0.0 {
                p.tvl * (1.0 + p.gamma_tvl * (rd - inst.r).abs().min(0.5))
            } else {
                p.tvl
            };
            self.theta_tv0 = inst.theta;
            self.second_vortex_pending = true;
            self.tvl_tv0_2 = NO_VORTEX;
        }
        let tau_v = (after.tau - self.tv0).max(0.0);
        let gap = self.vortex_gap(p);
        if tau_v > gap * self.tvl_tv0 && self.second_vortex_pending {
            self.second_vortex_pending = false;
            if f_diff > 0.0 {
                self.f_diff_tv0_2 = f_diff;
                self.rd_tv0_2 = rd;
                self.tvl_tv0_2 =
                    p.tvl * (1.0 + (2.0 - gap).powi(2) + (1.0 - self.rd_tv0 * self.rd_tv0) / 4.0);
            }
        }
    }

    /// The extremes of `θ` at the middle of three levels (D&M's `theta_extremes`): a maximum
    /// of `|θ|` (or `|θ|` past 1 still growing on the downstroke) is remembered with the
    /// lagged rate `rd`; a minimum on the upstroke resets the maximum.
    pub fn track_extremes(&mut self, prev: f64, now: &Level, next: f64, rd: f64) {
        let (a, b, c) = (prev.abs(), now.theta().abs(), next.abs());
        let th = now.theta();
        if (c < b && b > a) || (b > 1.0 && c > b && th * now.q < 0.0) {
            self.theta_max = th;
            self.rd_m = rd;
        } else if c > b && b < a && th * now.q > 0.0 {
            self.theta_min = th;
            self.theta_max = 0.0;
        }
    }

    /// The step's crossings that reset the maximum: the pitch rate through zero with
    /// `|θ| > 1` (stalled at the top of the stroke: the maximum is at least that), and `θ`
    /// through zero.
    pub fn at_crossings(&mut self, before: &Level, after: &Level) {
        let (t0, t1) = (before.theta(), after.theta());
        let crossed_q = before.q * after.q < -1e-16;
        let crossed_theta = t0 * t1 < -1e-16;
        if crossed_q && t1.abs() > 1.0 {
            self.theta_max = t1;
        }
        if crossed_theta && t1.abs() > 0.0 {
            self.theta_max = 0.0;
        }
    }
}
