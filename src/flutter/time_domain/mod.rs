//! The ONERA equations (3.1-3.4) coupled to the modal equations of the cantilevered wing
//! (3.103-3.104, with the cubic torsion stiffness of Appendix F and any general torsion
//! nonlinearity `F_N` of the wing) as a first-order system in
//! the time `τ = U t / b`: the model the harmonic balance solves, without its one-harmonic
//! assumption.
//!
//! The linear air loads are the ONERA linear part of the modal motions weighted along the
//! span exactly as in the harmonic balance: the bending equation sees the lift of the motion
//! `I1 × bending + I2 × torsion`, the torsion equation the transferred moment
//! `C_M + C_L / 4` of `I2 × bending + I3 × torsion`. Each of these three weighted loads
//! (lift for bending, lift and moment for torsion) has its circulatory lag state, written as
//! `γ̃ = C_Zγ - λ2 a0 w` so that `γ̃' = -λ1 γ̃ + λ1 (1 - λ2) a0 w` needs no acceleration
//! (`w = α + θ'`). The stall parts `C_L2, C_M2` obey eq 3.4 at the stall station and are
//! weighted by `I4` (lift) and `I5` (moment), as in eqs 3.144-3.149. The apparent-mass
//! terms put the accelerations on both sides; the 2×2 mass matrix is inverted once.
//!
//! The r-coefficients are evaluated in one of two ways ([`RMode`]): frozen at the cycle-mean
//! deviation (the model the harmonic balance solves), or at the instantaneous deviation.
//! The cycle mean is followed by two cascaded first-order filters of time constant
//! `T_f` (a few torsion periods): in a settled oscillation of reduced frequency `k` their
//! output ripples by `1 / (1 + (k T_f)²)` of the deviation's first harmonic.
//!
//! Eq 3.4 forces the stall part with the rate of the deviation, `r3 dΔC/dτ`, and `dΔC/dα`
//! jumps at every break point: written with `dC2/dτ` as a state, the right-hand side would
//! jump wherever the angle crosses one. Each stall part's second state is therefore
//! `ζ = dC2/dτ + r3 ΔC` (r3 at the deviation the r-coefficients are evaluated at), for which
//! eq 3.4 reads
//!
//! `dC2/dτ = ζ - r3 ΔC`,  `dζ/dτ = -r1 dC2/dτ - r2 (C2 + ΔC) + ΔC dr3/dτ`,
//!
//! with no derivative of `ΔC`. In the frozen mode `dr3/dτ` is the slope of the r3 parabola
//! times the rate of the filtered mean, so the right-hand side is continuous (it only kinks
//! at a break point) and the flow is continuously differentiable: the variational equations
//! of [`crate::flutter::floquet`] need no jump (saltation) terms. The right-hand side is
//! written once, generic over the scalar type, for both.

use super::harmonic_balance::{FlutterModel, HarmonicBalancePoint};
use crate::aero::{ForceModel, MomentR, RParabolas, RValues, Scalar};
use crate::error::{invalid, Result};
use crate::numeric::dopri::OdeSystem;
use std::f64::consts::{PI, TAU};

mod jacobian;
mod kinks;
pub use jacobian::Jacobian;
pub(crate) use kinks::crossing;

/// Number of states of the coupled system.
pub const STATES: usize = 15;

/// States the stall-free equations move (modal coordinates, rates and lag states, the first
/// of [`index`]); the stall and filter states stand still without stall.
pub const STALL_FREE_STATES: usize = 7;

/// Index of each state in the state vector.
pub mod index {
    /// Bending coordinate `q̃1`.
    pub const Q1: usize = 0;
    /// Torsion coordinate `q̃2`.
    pub const Q2: usize = 1;
    /// `dq̃1/dτ`.
    pub const Q1_RATE: usize = 2;
    /// `dq̃2/dτ`.
    pub const Q2_RATE: usize = 3;
    /// Lag state of the lift in the bending equation.
    pub const LAG_LIFT_BENDING: usize = 4;
    /// Lag state of the lift in the torsion equation.
    pub const LAG_LIFT_TORSION: usize = 5;
    /// Lag state of the moment in the torsion equation.
    pub const LAG_MOMENT_TORSION: usize = 6;
    /// Stall lift `C_L2` at the stall station.
    pub const CL2: usize = 7;
    /// `ζ_L = dC_L2/dτ + r3 ΔC_L` (see the module documentation).
    pub const CL2_AUX: usize = 8;
    /// Stall moment `C_M2` at the stall station.
    pub const CM2: usize = 9;
    /// `ζ_M = dC_M2/dτ + r3 ΔC_M`.
    pub const CM2_AUX: usize = 10;
    /// First filter of the lift deviation (cycle mean).
    pub const MEAN_LIFT_1: usize = 11;
    /// Second filter of the lift deviation: the cycle-mean `ΔC_L0` used in frozen mode.
    pub const MEAN_LIFT_2: usize = 12;
    /// First filter of the moment deviation.
    pub const MEAN_MOMENT_1: usize = 13;
    /// Second filter of the moment deviation: `ΔC_M0` in frozen mode.
    pub const MEAN_MOMENT_2: usize = 14;
}
use index::*;

pub use crate::aero::RMode;

/// The weights of one spanwise-weighted linear load: `wb × bending + wt × torsion`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct WeightedLoad {
    wb: f64,
    wt: f64,
    s1: f64,
    s2: f64,
    s3: f64,
    lambda1: f64,
    lambda2: f64,
    a0: f64,
}

impl WeightedLoad {
    fn new(force: &ForceModel, wb: f64, wt: f64) -> Self {
        let l = &force.linear;
        Self {
            wb,
            wt,
            s1: l.s1,
            s2: l.s2,
            s3: l.s3,
            lambda1: l.lambda1,
            lambda2: l.lambda2,
            a0: force.static_curve.slope_per_rad,
        }
    }

    /// Coefficients of `q̃1''` and `q̃2''` in the load (apparent mass).
    fn acceleration_terms(&self) -> [f64; 2] {
        [
            -self.s1 * self.wb,
            self.wt * (0.5 * self.s2 - 0.25 * self.s1),
        ]
    }

    /// The circulatory forcing `w = α + θ'` of the weighted motion: `θ = wt q̃2/2`,
    /// `h/b = wb q̃1 + wt q̃2/4`, `α = θ - (h/b)'`.
    fn forcing<T: Scalar>(&self, q2: T, q1_rate: T, q2_rate: T) -> T {
        q2 * (0.5 * self.wt) - q1_rate * self.wb + q2_rate * (0.25 * self.wt)
    }

    /// The load apart from its acceleration terms, and the rate of its lag state.
    fn load_and_lag_rate<T: Scalar>(&self, q2: T, q2_rate: T, q1_rate: T, lag: T) -> (T, T) {
        let w = self.forcing(q2, q1_rate, q2_rate);
        let load =
            q2_rate * (0.5 * self.wt * (self.s1 + self.s3)) + lag + w * (self.lambda2 * self.a0);
        let lag_rate = w * (self.lambda1 * (1.0 - self.lambda2) * self.a0) - lag * self.lambda1;
        (load, lag_rate)
    }

    /// The steady-periodic lag state at `τ = 0` for the harmonic motion of a balance point.
    fn periodic_lag(&self, x: &[f64; 6], q2s: f64) -> f64 {
        let [_, q2o, q1s, q1c, _, k] = *x;
        // w = w0 + ws sin kτ + wc cos kτ, from q̃1' = k (q1s cos - q1c sin), q̃2' = k q2s cos.
        let w0 = 0.5 * self.wt * q2o;
        let ws = 0.5 * self.wt * q2s + self.wb * k * q1c;
        let wc = -self.wb * k * q1s + 0.25 * self.wt * k * q2s;
        let c = self.lambda1 * (1.0 - self.lambda2) * self.a0;
        // γ̃' + λ1 γ̃ = c w: complex amplitude G = c W / (λ1 + i k), W = wc - i ws.
        let (wr, wi) = (wc, -ws);
        let (dr, di) = (self.lambda1, k);
        let den = dr * dr + di * di;
        let g_re = c * (wr * dr + wi * di) / den;
        c * w0 / self.lambda1 + g_re
    }
}

/// The coupled system at one speed.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeDomainModel {
    /// The constants of the flutter equations (wing, airfoil, root angle). The model keeps
    /// what it derives from them (the Jacobian's constant part among it): build a new one
    /// rather than change them.
    pub equations: FlutterModel,
    /// Flow speed, m/s.
    pub speed_mps: f64,
    /// Where the r-coefficients are evaluated.
    pub r_mode: RMode,
    /// Time constant of the cycle-mean filters, in `τ`.
    pub mean_filter_tau: f64,
    torsion_reduced_frequency: f64,
    lift_bending: WeightedLoad,
    lift_torsion: WeightedLoad,
    moment_torsion: WeightedLoad,
    inverse_mass: [[f64; 2]; 2],
    bending_mass: f64,
    torsion_mass: f64,
    /// The part of the Jacobian that does not depend on the state.
    constant_jacobian: Jacobian,
    /// Where the right-hand side kinks: the static curves' break points (radians).
    break_angles_rad: Vec<f64>,
}

impl TimeDomainModel {
    /// The system for `equations` at `speed_mps`, with the cycle-mean filters at
    /// `mean_filter_periods` torsion periods.
    pub fn new(
        equations: FlutterModel,
        speed_mps: f64,
        r_mode: RMode,
        mean_filter_periods: f64,
    ) -> Result<Self> {
        if !(speed_mps.is_finite() && speed_mps > 0.0) {
            return Err(invalid("speed_mps", speed_mps, "must be positive"));
        }
        if !(mean_filter_periods.is_finite() && mean_filter_periods > 0.0) {
            return Err(invalid(
                "mean_filter_periods",
                mean_filter_periods,
                "must be positive",
            ));
        }
        let ka = equations.omega_alpha * equations.semichord / speed_mps;
        let [i1, i2, i3, _, _] = equations.integrals;
        let lift_bending = WeightedLoad::new(&equations.aero.lift, i1, i2);
        let lift_torsion = WeightedLoad::new(&equations.aero.lift, i2, i3);
        let moment_torsion = WeightedLoad::new(&equations.aero.moment, i2, i3);
        let bending_mass = equations.mu * PI * i1;
        let torsion_mass = equations.mu * PI * 0.25 * equations.r_alpha.powi(2) * i3;
        let lb = lift_bending.acceleration_terms();
        let (lt, mt) = (
            lift_torsion.acceleration_terms(),
            moment_torsion.acceleration_terms(),
        );
        let m = [
            [bending_mass - lb[0], -lb[1]],
            [
                -(mt[0] + 0.25 * lt[0]),
                torsion_mass - (mt[1] + 0.25 * lt[1]),
            ],
        ];
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        if det.is_nan() || det.abs() <= 1e-12 * (m[0][0] * m[1][1]).abs() {
            return Err(invalid(
                "mass_ratio",
                equations.mu,
                "the structural plus apparent mass matrix is singular",
            ));
        }
        let inverse_mass = [
            [m[1][1] / det, -m[0][1] / det],
            [-m[1][0] / det, m[0][0] / det],
        ];
        let mut model = Self {
            mean_filter_tau: mean_filter_periods * TAU / ka,
            equations,
            speed_mps,
            r_mode,
            torsion_reduced_frequency: ka,
            lift_bending,
            lift_torsion,
            moment_torsion,
            inverse_mass,
            bending_mass,
            torsion_mass,
            constant_jacobian: [[0.0; STATES]; STATES],
            break_angles_rad: Vec::new(),
        };
        model.constant_jacobian = model.state_free_jacobian();
        model.break_angles_rad = model.break_points();
        Ok(model)
    }

    /// The states that move: all of them with stall, the first [`STALL_FREE_STATES`]
    /// without (the others then have no multiplier and no harmonics of their own).
    pub fn moving_states(&self) -> usize {
        if self.equations.stall {
            STATES
        } else {
            STALL_FREE_STATES
        }
    }

    /// Torsional reduced frequency `kα = ωα b / U`.
    pub fn torsion_reduced_frequency(&self) -> f64 {
        self.torsion_reduced_frequency
    }

    /// Seconds per unit of `τ`: `b / U`.
    pub fn seconds_per_tau(&self) -> f64 {
        self.equations.semichord / self.speed_mps
    }

    /// The angle of attack at the stall station (eqs 3.129-3.131 in time):
    /// `α = θR + φα q̃2/2 - φh q̃1' - φα q̃2'/4`, radians.
    pub fn stall_station_angle<T: Scalar>(&self, y: &[T; STATES]) -> T {
        let (ph, pa) = self.equations.modes_at_stall;
        y[Q2] * (0.5 * pa) - y[Q1_RATE] * ph - y[Q2_RATE] * (0.25 * pa)
            + self.equations.root_angle_rad
    }

    fn r_values(&self, lift_dev: f64, moment_dev: f64) -> (RValues, RValues) {
        let aero = &self.equations.aero;
        let lift = aero.lift_r.evaluate(lift_dev);
        let moment = match &aero.moment_r {
            MomentR::SameAsLift => lift,
            MomentR::Own(p) => p.evaluate(moment_dev),
        };
        (lift, moment)
    }

    /// A state at rest: the mean deflections `(q̃1o, q̃2o)` with the torsion coordinate
    /// disturbed so that the stall-station angle moves by `disturbance_rad`; lag, stall and
    /// filter states in equilibrium with the disturbed position.
    pub fn rest_state(&self, q1o: f64, q2o: f64, disturbance_rad: f64) -> [f64; STATES] {
        let pa = self.equations.modes_at_stall.1;
        let mut y = [0.0; STATES];
        y[Q1] = q1o;
        y[Q2] = q2o + disturbance_rad / (0.5 * pa);
        for (load, i) in [
            (&self.lift_bending, LAG_LIFT_BENDING),
            (&self.lift_torsion, LAG_LIFT_TORSION),
            (&self.moment_torsion, LAG_MOMENT_TORSION),
        ] {
            y[i] = (1.0 - load.lambda2) * load.a0 * load.forcing(y[Q2], 0.0, 0.0);
        }
        if self.equations.stall {
            let alpha = self.stall_station_angle(&y);
            let aero = &self.equations.aero;
            let (dl, dm) = (
                aero.lift.static_curve.deviation(alpha),
                aero.moment.static_curve.deviation(alpha),
            );
            y[CL2] = -dl;
            y[CM2] = -dm;
            let (rl, rm) = self.r_values(dl, dm);
            y[CL2_AUX] = rl.r3 * dl;
            y[CM2_AUX] = rm.r3 * dm;
            y[MEAN_LIFT_1] = dl;
            y[MEAN_LIFT_2] = dl;
            y[MEAN_MOMENT_1] = dm;
            y[MEAN_MOMENT_2] = dm;
        }
        y
    }

    /// The state at `τ = 0` of a harmonic-balance solution: the modal motion, the
    /// steady-periodic lag states, the stall parts (mean, first and second harmonic) and
    /// the cycle-mean deviations. The point must be at this model's speed.
    pub fn balance_state(&self, point: &HarmonicBalancePoint) -> Result<[f64; STATES]> {
        let ka = self.torsion_reduced_frequency;
        if (point.x[super::harmonic_balance::unknown::K_ALPHA] - ka).abs() > 1e-9 * ka {
            return Err(invalid(
                "speed_mps",
                self.speed_mps,
                &format!(
                    "the harmonic-balance point is at {} m/s, not at the simulated speed",
                    point.speed_mps
                ),
            ));
        }
        let [q1o, q2o, q1s, q1c, _, k] = point.x;
        let q2s = point.q2s;
        let mut y = [0.0; STATES];
        y[Q1] = q1o + q1c;
        y[Q2] = q2o;
        y[Q1_RATE] = k * q1s;
        y[Q2_RATE] = k * q2s;
        y[LAG_LIFT_BENDING] = self.lift_bending.periodic_lag(&point.x, q2s);
        y[LAG_LIFT_TORSION] = self.lift_torsion.periodic_lag(&point.x, q2s);
        y[LAG_MOMENT_TORSION] = self.moment_torsion.periodic_lag(&point.x, q2s);
        if self.equations.stall {
            let (ph, pa) = self.equations.modes_at_stall;
            let alpha0 = self.equations.root_angle_rad + 0.5 * pa * q2o;
            let alpha_s = 0.5 * pa * q2s + ph * k * q1c;
            let alpha_c = -0.25 * pa * k * q2s - ph * k * q1s;
            let s = self.equations.stall_loads(alpha0, alpha_s, alpha_c, k);
            let alpha = self.stall_station_angle(&y);
            let aero = &self.equations.aero;
            let (dl, dm) = (
                aero.lift.static_curve.deviation(alpha),
                aero.moment.static_curve.deviation(alpha),
            );
            let (rl, rm) = self.r_values(s.lift_mean_deviation, s.moment_mean_deviation);
            y[CL2] = s.lift.c0 + s.lift.c1 + s.lift.c2;
            y[CL2_AUX] = k * (s.lift.s1 + 2.0 * s.lift.s2) + rl.r3 * dl;
            y[CM2] = s.moment.c0 + s.moment.c1 + s.moment.c2;
            y[CM2_AUX] = k * (s.moment.s1 + 2.0 * s.moment.s2) + rm.r3 * dm;
            y[MEAN_LIFT_1] = s.lift_mean_deviation;
            y[MEAN_LIFT_2] = s.lift_mean_deviation;
            y[MEAN_MOMENT_1] = s.moment_mean_deviation;
            y[MEAN_MOMENT_2] = s.moment_mean_deviation;
        }
        Ok(y)
    }
}

impl TimeDomainModel {
    /// `dy/dτ` in any scalar type: `f64` for the integration, dual numbers for the exact
    /// Jacobian of the variational equations ([`crate::flutter::floquet`]).
    pub fn derivatives<T: Scalar>(&self, y: &[T; STATES]) -> [T; STATES] {
        let eq = &self.equations;
        let zero = T::from(0.0);
        let ka2 = self.torsion_reduced_frequency.powi(2);
        let [_, _, _, i4, i5] = eq.integrals;
        let (q1, q2, q1r, q2r) = (y[Q1], y[Q2], y[Q1_RATE], y[Q2_RATE]);
        let (lb, lb_rate) = self
            .lift_bending
            .load_and_lag_rate(q2, q2r, q1r, y[LAG_LIFT_BENDING]);
        let (lt, lt_rate) = self
            .lift_torsion
            .load_and_lag_rate(q2, q2r, q1r, y[LAG_LIFT_TORSION]);
        let (mt, mt_rate) =
            self.moment_torsion
                .load_and_lag_rate(q2, q2r, q1r, y[LAG_MOMENT_TORSION]);
        let a0l = eq.aero.lift.static_curve.slope_per_rad;
        let a0t = eq.aero.moment.static_curve.slope_per_rad + 0.25 * a0l;
        // Camber (the static curves' values at zero angle), as in the harmonic balance.
        let cl0 = eq.aero.lift.static_curve.zero_angle_coefficient;
        let ct0 = eq.aero.moment.static_curve.zero_angle_coefficient + 0.25 * cl0;
        let (cl2, cm2) = if eq.stall {
            (y[CL2], y[CM2])
        } else {
            (zero, zero)
        };
        let f1 = lb + cl2 * i4 + i4 * (a0l * eq.root_angle_rad + cl0)
            - q1 * (self.bending_mass * eq.omega_ratio.powi(2) * ka2);
        let mut cubic = q2 * q2 * q2 * (self.torsion_mass * ka2 * 0.25 * eq.cubic_torsion);
        if let Some(n) = eq.torsion_nonlinearity.get() {
            // The value and its gradient carry the first derivatives a dual number needs.
            let (q2_re, q2r_re) = (q2.re(), q2r.re());
            let (g2, g2r) = n.gradient(q2_re, q2r_re);
            let f_n = (q2 - q2_re) * g2 + (q2r - q2r_re) * g2r + n.value(q2_re, q2r_re);
            cubic += f_n * (self.torsion_mass * ka2);
        }
        let f2 = mt + lt * 0.25 + (cm2 + cl2 * 0.25) * i5 + i5 * (a0t * eq.root_angle_rad + ct0)
            - q2 * (self.torsion_mass * ka2)
            - cubic;
        let inv = &self.inverse_mass;
        let q1a = f1 * inv[0][0] + f2 * inv[0][1];
        let q2a = f1 * inv[1][0] + f2 * inv[1][1];
        let mut d = [zero; STATES];
        d[Q1] = q1r;
        d[Q2] = q2r;
        d[Q1_RATE] = q1a;
        d[Q2_RATE] = q2a;
        d[LAG_LIFT_BENDING] = lb_rate;
        d[LAG_LIFT_TORSION] = lt_rate;
        d[LAG_MOMENT_TORSION] = mt_rate;
        if !eq.stall {
            return d;
        }
        let (ph, pa) = eq.modes_at_stall;
        let alpha = self.stall_station_angle(y);
        let lift_curve = &eq.aero.lift.static_curve;
        let moment_curve = &eq.aero.moment.static_curve;
        let (dl, dm) = (lift_curve.deviation(alpha), moment_curve.deviation(alpha));
        // The deviations the r-coefficients are evaluated at, and their rates.
        let tf = self.mean_filter_tau;
        let (el, em, el_rate, em_rate) = match self.r_mode {
            RMode::Frozen => (
                y[MEAN_LIFT_2],
                y[MEAN_MOMENT_2],
                (y[MEAN_LIFT_1] - y[MEAN_LIFT_2]) / tf,
                (y[MEAN_MOMENT_1] - y[MEAN_MOMENT_2]) / tf,
            ),
            RMode::Instantaneous => {
                let alpha_rate = q2r * (0.5 * pa) - q1a * ph - q2a * (0.25 * pa);
                let a = alpha.re();
                (
                    dl,
                    dm,
                    alpha_rate * lift_curve.deviation_slope(a),
                    alpha_rate * moment_curve.deviation_slope(a),
                )
            }
        };
        let aero = &eq.aero;
        let (moment_r, em, em_rate) = match &aero.moment_r {
            MomentR::SameAsLift => (&aero.lift_r, el, el_rate),
            MomentR::Own(p) => (p, em, em_rate),
        };
        let (cl2_rate, zl_rate) = stall_lag(&aero.lift_r, el, el_rate, y[CL2], y[CL2_AUX], dl);
        let (cm2_rate, zm_rate) = stall_lag(moment_r, em, em_rate, y[CM2], y[CM2_AUX], dm);
        d[CL2] = cl2_rate;
        d[CL2_AUX] = zl_rate;
        d[CM2] = cm2_rate;
        d[CM2_AUX] = zm_rate;
        d[MEAN_LIFT_1] = (dl - y[MEAN_LIFT_1]) / tf;
        d[MEAN_LIFT_2] = (y[MEAN_LIFT_1] - y[MEAN_LIFT_2]) / tf;
        d[MEAN_MOMENT_1] = (dm - y[MEAN_MOMENT_1]) / tf;
        d[MEAN_MOMENT_2] = (y[MEAN_MOMENT_1] - y[MEAN_MOMENT_2]) / tf;
        d
    }
}

/// Eq 3.4 for one stall part in the states `(C2, ζ = dC2/dτ + r3 ΔC)`: the rates of both, for
/// the r-coefficients of `parabolas` evaluated at the deviation `e` (changing at `e_rate`)
/// and the deviation `deviation` of the static curve.
fn stall_lag<T: Scalar>(
    parabolas: &RParabolas,
    e: T,
    e_rate: T,
    c2: T,
    aux: T,
    deviation: T,
) -> (T, T) {
    let p = parabolas.to_scalar::<T>();
    let r = p.evaluate(e);
    let c2_rate = aux - r.r3 * deviation;
    let aux_rate = -r.r1 * c2_rate - r.r2 * (c2 + deviation) + deviation * p.r3_slope(e) * e_rate;
    (c2_rate, aux_rate)
}

impl OdeSystem<STATES> for TimeDomainModel {
    fn rhs(&self, _tau: f64, y: &[f64; STATES], d: &mut [f64; STATES]) {
        *d = self.derivatives(y);
    }
}
