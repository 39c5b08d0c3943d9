//! The harmonic-balance flutter equations of the cantilevered wing (thesis eqs 3.144-3.149,
//! Appendix E), with the structural cubic stiffness of Appendix F (eqs F.7-F.9).
//!
//! Unknowns (Appendix E): `x = (q1o, q2o, q1s, q1c, kα, k)` at a given torsion amplitude
//! `q2s` with `q2c = 0`; the `q̃i = qi / b` are modal amplitudes over the semi-chord, `kα =
//! ωα b / U` and `k = ω b / U`. Only the mean and first harmonic of the air loads enter
//! (docs/ERRATA.md); the stall is evaluated with the mode values at the stall station, and its
//! terms are weighted by `I4` (lift) and `I5` (moment transferred to mid-chord,
//! `C_T = C_M + C_L / 4`). The linear air loads are the ONERA linear part (eqs 3.20-3.31)
//! of the modal motions, weighted by `I1, I2` (lift) and `I2, I3` (transferred moment).

use crate::aero::{AirfoilModel, HarmonicMotion, RMode, Scalar};
use crate::error::{Error, Result};
use crate::numeric::newton::{chord_newton, NewtonFailure, NewtonSettings};
use crate::numeric::small_lu::SmallLu;
use crate::signal::HarmonicSet;
use crate::structure::Wing;
use num_dual::{Dual64, DualSVec64};
use serde::Serialize;
use std::f64::consts::{PI, TAU};

/// The constants of the flutter equations for one wing, airfoil model and root angle.
#[derive(Debug, Clone, PartialEq)]
pub struct FlutterModel {
    /// The airfoil's ONERA model.
    pub aero: AirfoilModel,
    /// Root angle of attack `θR`, radians.
    pub root_angle_rad: f64,
    /// Mass ratio `μ`.
    pub mu: f64,
    /// Radius of gyration over semi-chord `rα`.
    pub r_alpha: f64,
    /// Frequency ratio `Ω = ωh / ωα`.
    pub omega_ratio: f64,
    /// Torsion frequency `ωα`, rad/s.
    pub omega_alpha: f64,
    /// Semi-chord, m.
    pub semichord: f64,
    /// Modal integrals `I1..I5`.
    pub integrals: [f64; 5],
    /// Mode values `(φh, φα)` at the stall station.
    pub modes_at_stall: (f64, f64),
    /// Cubic torsion stiffness `C_N` (Appendix F).
    pub cubic_torsion: f64,
    /// A general torsion nonlinearity `F_N` (Appendix F, eqs F.10-F.16), if any.
    pub torsion_nonlinearity: crate::structure::NonlinearityHandle,
    /// Whether the stall (nonlinear) terms are included.
    pub stall: bool,
}

/// Where each unknown of the harmonic balance sits in its vector `x` (Appendix E), and in
/// the vectors the continuations extend it to.
pub mod unknown {
    /// `q̃1o`: the bending displacement's mean.
    pub const BENDING_MEAN: usize = 0;
    /// `q̃2o`: the torsion's mean, radians.
    pub const TORSION_MEAN: usize = 1;
    /// `q̃1s`: the bending's part in phase with the torsion.
    pub const BENDING_SINE: usize = 2;
    /// `q̃1c`: the bending's part in quadrature with the torsion.
    pub const BENDING_COSINE: usize = 3;
    /// `kα = ωα b / U`: the flow speed's parameter.
    pub const K_ALPHA: usize = 4;
    /// `k = ω b / U`: the cycle's reduced frequency.
    pub const REDUCED_FREQUENCY: usize = 5;
    /// `q̃2s`, the torsion amplitude: appended to `x` by the branch's arclength continuation
    /// (its 7-vector).
    pub const TORSION_AMPLITUDE: usize = 6;
    /// The root angle, radians: appended by the root-angle continuation (its 8-vector).
    pub const ROOT_ANGLE: usize = 7;
    /// The structural damping `g`, in the place of `kα` in the damping march's vector.
    pub const DAMPING: usize = K_ALPHA;
}

/// A point of a harmonic-balance solution.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HarmonicBalancePoint {
    /// `q̃1o, q̃2o, q̃1s, q̃1c, kα, k`.
    pub x: [f64; 6],
    /// Torsion amplitude `q̃2s` (the given parameter; `q̃2c = 0`).
    pub q2s: f64,
    /// Flow speed `U = ωα b / kα`, m/s.
    pub speed_mps: f64,
    /// Frequency `ω = k U / b`, Hz.
    pub frequency_hz: f64,
    /// Mean angle of attack at the stall station, degrees.
    pub mean_angle_deg: f64,
    /// Amplitude of the angle of attack at the stall station, degrees.
    pub amplitude_deg: f64,
    /// Euclidean norm of the residual of eqs 3.144-3.149 at the point.
    pub residual: f64,
    /// Newton iterations used.
    pub iterations: usize,
}

/// The stall loads at the stall station for one harmonic motion there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StallLoads<T = f64> {
    /// `C_L2` in the phase `kτ`.
    pub lift: HarmonicSet<T>,
    /// `C_M2` (quarter chord) in the phase `kτ`.
    pub moment: HarmonicSet<T>,
    /// Cycle-mean lift deviation `ΔC_L0`.
    pub lift_mean_deviation: T,
    /// Cycle-mean moment deviation `ΔC_M0`.
    pub moment_mean_deviation: T,
}

impl FlutterModel {
    /// The equations for `wing` with the airfoil `aero` at root angle `root_angle_rad`.
    pub fn new(wing: &Wing, aero: AirfoilModel, root_angle_rad: f64) -> Result<Self> {
        wing.validate()?;
        crate::error::finite("root_angle", root_angle_rad)?;
        crate::aero::check_angle_deg("root_angle_deg", root_angle_rad.to_degrees())?;
        let i = wing.modal_integrals();
        Ok(Self {
            aero,
            root_angle_rad,
            mu: wing.mass_ratio(),
            r_alpha: wing.radius_of_gyration(),
            omega_ratio: wing.frequency_ratio(),
            omega_alpha: wing.torsion_frequency_rad_s(),
            semichord: wing.semichord_m(),
            integrals: [i.i1, i.i2, i.i3, i.i4, i.i5],
            modes_at_stall: wing.modes_at_stall_station(),
            cubic_torsion: wing.cubic_torsion_stiffness,
            torsion_nonlinearity: wing.torsion_nonlinearity.clone(),
            stall: true,
        })
    }

    /// The stall parts `C_L2`, `C_M2` at the stall station for the angle of attack
    /// `α0 + αs sin kτ + αc cos kτ` there (eqs 3.129-3.131), turned to the phase `kτ`
    /// (eqs 3.69-3.73), with the mean deviations the r-parabolas were evaluated at.
    pub fn stall_loads<T: Scalar>(&self, alpha0: T, alpha_s: T, alpha_c: T, k: T) -> StallLoads<T> {
        stall_loads_of(&self.aero.to_scalar::<T>(), alpha0, alpha_s, alpha_c, k)
    }

    /// Residuals of eqs 3.144-3.149 (left minus right side), with the cubic-stiffness terms
    /// F.7-F.9, at `x = (q1o, q2o, q1s, q1c, kα, k)` and torsion amplitude `q2s`, `q2c = 0`.
    pub fn residual<T: Scalar>(&self, x: &[T; 6], q2s: T) -> [T; 6] {
        self.residual_at_root_angle(x, q2s, T::from(self.root_angle_rad))
    }

    /// [`FlutterModel::residual`] with the root angle `θR` (radians) given in place of the
    /// model's own: the form continuation in root angle differentiates.
    pub fn residual_at_root_angle<T: Scalar>(&self, x: &[T; 6], q2s: T, theta_r: T) -> [T; 6] {
        self.residual_in_any_phase(x, q2s, T::from(0.0), theta_r)
    }

    /// Eqs 3.144-3.149 with the torsion's cosine part `q̃2c` given as well (the phase
    /// reference is then free): the form a bending-referenced cycle (`q̃1c = 0`) needs. The
    /// oscillating residuals turn with the phase like the motion does.
    pub fn residual_in_any_phase<T: Scalar>(
        &self,
        x: &[T; 6],
        q2s: T,
        q2c: T,
        theta_r: T,
    ) -> [T; 6] {
        let c = |v: f64| T::from(v);
        let [q1o, q2o, q1s, q1c, ka, k] = *x;
        let [i1, i2, i3, i4, i5] = self.integrals.map(c);
        let (ph, pa) = (c(self.modes_at_stall.0), c(self.modes_at_stall.1));
        let aero = self.aero.to_scalar::<T>();
        let zero = c(0.0);
        // Linear air loads of unit modal motions (φ = 1): bending moves the quarter chord by
        // b q1; torsion pitches by q2/2 and moves the quarter chord by b q2/4 (eqs 3.110-3.111).
        let bending = HarmonicMotion {
            theta0_rad: zero,
            theta_s_rad: zero,
            theta_c_rad: zero,
            h0_over_b: zero,
            hs_over_b: q1s,
            hc_over_b: q1c,
        };
        let torsion = HarmonicMotion {
            theta0_rad: zero,
            theta_s_rad: q2s * 0.5,
            theta_c_rad: q2c * 0.5,
            h0_over_b: zero,
            hs_over_b: q2s * 0.25,
            hc_over_b: q2c * 0.25,
        };
        let lb = aero.lift.linear_response(&bending, k);
        let lt = aero.lift.linear_response(&torsion, k);
        let mb = aero.moment.linear_response(&bending, k);
        let mt = aero.moment.linear_response(&torsion, k);
        // Transferred moment C_T = C_M + C_L / 4 (eqs 3.136-3.143).
        let tb_s = mb.s1 + lb.s1 * 0.25;
        let tb_c = mb.c1 + lb.c1 * 0.25;
        let tt_s = mt.s1 + lt.s1 * 0.25;
        let tt_c = mt.c1 + lt.c1 * 0.25;
        let a0l = aero.lift.static_curve.slope_per_rad;
        let a0t = aero.moment.static_curve.slope_per_rad + a0l * 0.25;
        // Camber: the static curves' values at zero angle, steady and uniform along the span
        // like the root angle's loads (transferred moment C_M0 + C_L0/4).
        let cl0 = aero.lift.static_curve.zero_angle_coefficient;
        let ct0 = aero.moment.static_curve.zero_angle_coefficient + cl0 * 0.25;

        // Stall at the stall station (eqs 3.129-3.131).
        let alpha0 = theta_r + pa * q2o * 0.5;
        let alpha_s = pa * (q2s * 0.5 + k * q2c * 0.25) + ph * k * q1c;
        let alpha_c = pa * (q2c * 0.5 - k * q2s * 0.25) - ph * k * q1s;
        let (mut bl0, mut bls, mut blc, mut bt0, mut bts, mut btc) =
            (zero, zero, zero, zero, zero, zero);
        if self.stall {
            let StallLoads { lift, moment, .. } =
                stall_loads_of(&aero, alpha0, alpha_s, alpha_c, k);
            // The bracketed terms of eqs 3.146-3.149; the moment transferred to mid-chord.
            bl0 = lift.c0;
            bls = lift.s1;
            blc = lift.c1;
            bt0 = moment.c0 + lift.c0 * 0.25;
            bts = moment.s1 + lift.s1 * 0.25;
            btc = moment.c1 + lift.c1 * 0.25;
        }
        let mu = c(self.mu);
        let om2 = c(self.omega_ratio * self.omega_ratio);
        let ra2 = c(self.r_alpha * self.r_alpha);
        let pi = c(PI);
        let ka2 = ka * ka;
        let k2 = k * k;
        let mb_mass = mu * pi * i1;
        let mt_mass = mu * pi * 0.25 * ra2 * i3;
        // Appendix F: -μ (π/16) rα² I3 kα² C_N (...) q2.
        let cn = mt_mass * ka2 * (self.cubic_torsion * 0.25);
        let amp2 = q2s * q2s + q2c * q2c;
        // A general nonlinearity through its Fourier coefficients (eqs F.10-F.16).
        let (fn0, fns, fnc) = match self.torsion_nonlinearity.get() {
            Some(n) => {
                let [b0, bs, bc] = torsion_nonlinearity_harmonics(n, q2o, q2s, q2c, k);
                let scale = mt_mass * ka2;
                (scale * b0, scale * bs, scale * bc)
            }
            None => (zero, zero, zero),
        };
        [
            mb_mass * om2 * ka2 * q1o
                - (i4 * (a0l * theta_r + cl0) + i2 * a0l * 0.5 * q2o + i4 * bl0),
            mt_mass * ka2 * q2o - (i5 * (a0t * theta_r + ct0) + i3 * a0t * 0.5 * q2o + i5 * bt0)
                + cn * (q2o * q2o + amp2 * 1.5) * q2o
                + fn0,
            mb_mass * (om2 * ka2 - k2) * q1s - (i1 * lb.s1 + i2 * lt.s1 + i4 * bls),
            mb_mass * (om2 * ka2 - k2) * q1c - (i1 * lb.c1 + i2 * lt.c1 + i4 * blc),
            mt_mass * (ka2 - k2) * q2s - (i2 * tb_s + i3 * tt_s + i5 * bts)
                + cn * (q2o * q2o * 3.0 + amp2 * 0.75) * q2s
                + fns,
            mt_mass * (ka2 - k2) * q2c - (i2 * tb_c + i3 * tt_c + i5 * btc)
                + cn * (q2o * q2o * 3.0 + amp2 * 0.75) * q2c
                + fnc,
        ]
    }

    /// The exact Jacobian `∂F/∂x` by forward-mode dual numbers (one pass per column).
    pub fn jacobian(&self, x: &[f64; 6], q2s: f64) -> [[f64; 6]; 6] {
        self.jacobian_columns(x, q2s, [0, 1, 2, 3, 4, 5])
    }

    /// The columns `cols` of the Jacobian `∂F/∂x`, by one pass of the residual in vector dual
    /// numbers that carry the `C` derivatives together (the real part, with its trigonometry
    /// and stall-angle crossings, is computed once): the static problem needs only the mean
    /// deflections' two.
    pub fn jacobian_columns<const C: usize>(
        &self,
        x: &[f64; 6],
        q2s: f64,
        cols: [usize; C],
    ) -> [[f64; C]; 6] {
        let xd: [DualSVec64<C>; 6] = std::array::from_fn(|i| {
            let v = DualSVec64::from_re(x[i]);
            match cols.iter().position(|&c| c == i) {
                Some(c) => v.derivative(c),
                None => v,
            }
        });
        crate::numeric::dual_rows(&self.residual(&xd, DualSVec64::from_re(q2s)))
    }

    /// `∂F/∂θR`: the residual's derivative with respect to the root angle (radians).
    pub fn root_angle_derivative(&self, x: &[f64; 6], q2s: f64) -> [f64; 6] {
        let xd = x.map(Dual64::from);
        self.residual_at_root_angle(
            &xd,
            Dual64::from(q2s),
            Dual64::from(self.root_angle_rad).derivative(),
        )
        .map(|f| f.eps)
    }

    /// `∂F/∂q̃2s`: the residual's derivative with respect to the torsion amplitude.
    pub fn q2s_derivative(&self, x: &[f64; 6], q2s: f64) -> [f64; 6] {
        let xd = x.map(Dual64::from);
        self.residual(&xd, Dual64::from(q2s).derivative())
            .map(|f| f.eps)
    }

    /// The stall-station angle amplitude `αv` (radians) of `(x, q̃2s)` and its gradient with
    /// respect to `(x, q̃2s)` (eqs 3.129-3.131).
    pub(crate) fn amplitude_with_gradient(&self, x: &[f64; 6], q2s: f64) -> (f64, [f64; 7]) {
        let (ph, pa) = self.modes_at_stall;
        let [_, _, q1s, q1c, _, k] = *x;
        let a_s = 0.5 * pa * q2s + ph * k * q1c;
        let a_c = -0.25 * pa * k * q2s - ph * k * q1s;
        let amp = a_s.hypot(a_c);
        if amp <= 0.0 {
            return (0.0, [0.0; 7]);
        }
        let (ds, dc) = (a_s / amp, a_c / amp);
        (
            amp,
            [
                0.0,
                0.0,
                -dc * ph * k,
                ds * ph * k,
                0.0,
                ds * ph * q1c + dc * (-0.25 * pa * q2s - ph * q1s),
                ds * 0.5 * pa - dc * 0.25 * pa * k,
            ],
        )
    }

    /// Eqs 3.144-3.149 and the amplitude equation `αv(x, q̃2s) - amplitude_rad` at
    /// `y = (x, q̃2s)`: the system of the stall-station amplitude as the given parameter.
    pub(crate) fn amplitude_residual(&self, y: &[f64; 7], amplitude_rad: f64) -> [f64; 7] {
        let x: [f64; 6] = std::array::from_fn(|i| y[i]);
        let f = self.residual(&x, y[unknown::TORSION_AMPLITUDE]);
        let (amp, _) = self.amplitude_with_gradient(&x, y[unknown::TORSION_AMPLITUDE]);
        std::array::from_fn(|i| if i < 6 { f[i] } else { amp - amplitude_rad })
    }

    /// The exact Jacobian of [`FlutterModel::amplitude_residual`] with respect to `y`.
    pub(crate) fn amplitude_jacobian(&self, y: &[f64; 7]) -> [[f64; 7]; 7] {
        let x: [f64; 6] = std::array::from_fn(|i| y[i]);
        let jx = self.jacobian(&x, y[unknown::TORSION_AMPLITUDE]);
        let jq = self.q2s_derivative(&x, y[unknown::TORSION_AMPLITUDE]);
        let (_, ga) = self.amplitude_with_gradient(&x, y[unknown::TORSION_AMPLITUDE]);
        std::array::from_fn(|r| {
            std::array::from_fn(|c| match (r, c) {
                (6, c) => ga[c],
                (r, 6) => jq[r],
                (r, c) => jx[r][c],
            })
        })
    }

    /// Solves eqs 3.144-3.149 with the stall-station amplitude `αv = amplitude_rad` given
    /// instead of `q̃2s` (issue 5's second parameterisation): Newton on the seven unknowns
    /// `(x, q̃2s)` with the amplitude equation added, from `(start, q2s_start)`.
    pub fn solve_at_amplitude(
        &self,
        start: [f64; 6],
        q2s_start: f64,
        amplitude_rad: f64,
        newton: NewtonSettings,
    ) -> Result<HarmonicBalancePoint> {
        self.solve_at_amplitude_warm(start, q2s_start, amplitude_rad, newton, &mut None)
    }

    /// [`FlutterModel::solve_at_amplitude`] starting from the factored Jacobian `warm` of a
    /// nearby solution (a continuation's previous point), refreshed only when it stops
    /// contracting; on return `warm` holds the factorization last used.
    pub fn solve_at_amplitude_warm(
        &self,
        start: [f64; 6],
        q2s_start: f64,
        amplitude_rad: f64,
        newton: NewtonSettings,
        warm: &mut Option<SmallLu<7>>,
    ) -> Result<HarmonicBalancePoint> {
        if !(amplitude_rad.is_finite() && amplitude_rad > 0.0) {
            return Err(crate::error::invalid(
                "amplitude",
                amplitude_rad,
                "must be positive",
            ));
        }
        let y0: [f64; 7] = std::array::from_fn(|i| if i < 6 { start[i] } else { q2s_start });
        let split = |y: &[f64; 7]| -> ([f64; 6], f64) {
            (std::array::from_fn(|i| y[i]), y[unknown::TORSION_AMPLITUDE])
        };
        let residual = |y: &[f64; 7]| self.amplitude_residual(y, amplitude_rad);
        let jacobian = |y: &[f64; 7]| self.amplitude_jacobian(y);
        let admissible =
            |y: &[f64; 7]| y[unknown::K_ALPHA] > 0.0 && y[unknown::REDUCED_FREQUENCY] > 0.0;
        match chord_newton(y0, residual, jacobian, admissible, newton, warm) {
            Ok(end) => {
                let (x, q2s) = split(&end.y);
                // The harmonic-balance part of the last residual (the amplitude equation's
                // row left out).
                let n = end.residual[..6].iter().map(|v| v * v).sum::<f64>().sqrt();
                Ok(self.point(x, q2s, n, end.iterations))
            }
            Err((_, end)) => Err(Error::NotConverged {
                what: format!(
                    "harmonic balance at stall-station amplitude {:.4} deg",
                    amplitude_rad.to_degrees()
                ),
                iterations: end.iterations as u64,
                residual: end.norm,
            }),
        }
    }

    /// Solves eqs 3.144-3.149 at amplitude `q2s` by damped Newton from `start`, converged as
    /// `newton` says.
    pub fn solve(
        &self,
        start: [f64; 6],
        q2s: f64,
        newton: NewtonSettings,
    ) -> Result<HarmonicBalancePoint> {
        let admissible =
            |x: &[f64; 6]| x[unknown::K_ALPHA] > 0.0 && x[unknown::REDUCED_FREQUENCY] > 0.0;
        match chord_newton(
            start,
            |x| self.residual(x, q2s),
            |x| self.jacobian(x, q2s),
            admissible,
            newton,
            &mut None,
        ) {
            Ok(end) => Ok(self.point(end.y, q2s, end.norm, end.iterations)),
            Err((why, end)) => Err(Error::NotConverged {
                what: match why {
                    NewtonFailure::Singular => {
                        format!("harmonic balance at q2s = {q2s} (singular Jacobian)")
                    }
                    NewtonFailure::NoDescent => format!(
                        "harmonic balance at q2s = {q2s} (no descent along the Newton step)"
                    ),
                    NewtonFailure::Budget => format!("harmonic balance at q2s = {q2s}"),
                },
                iterations: end.iterations as u64,
                residual: end.norm,
            }),
        }
    }

    fn point(
        &self,
        x: [f64; 6],
        q2s: f64,
        residual: f64,
        iterations: usize,
    ) -> HarmonicBalancePoint {
        let speed = self.omega_alpha * self.semichord / x[unknown::K_ALPHA];
        let pa = self.modes_at_stall.1;
        let k = x[unknown::REDUCED_FREQUENCY];
        let (amplitude_rad, _) = self.amplitude_with_gradient(&x, q2s);
        HarmonicBalancePoint {
            x,
            q2s,
            speed_mps: speed,
            frequency_hz: k * speed / self.semichord / TAU,
            mean_angle_deg: (self.root_angle_rad + 0.5 * pa * x[unknown::TORSION_MEAN])
                .to_degrees(),
            amplitude_deg: amplitude_rad.to_degrees(),
            residual,
            iterations,
        }
    }
}

/// Linear flutter from the harmonic-balance equations with no stall and `θR = 0` (the HBM
/// row of Table 1), Newton from the U-g spanwise solution.
pub fn linear_hbm_flutter(wing: &Wing, aero: AirfoilModel) -> Result<HarmonicBalancePoint> {
    let mut model = FlutterModel::new(wing, aero, 0.0)?;
    model.stall = false;
    let section =
        super::AeroelasticSection::of_wing(wing, super::SectionModel::Spanwise).with_airfoil(&aero);
    let seed = super::ug_flutter(
        &section,
        crate::aero::theodorsen::TheodorsenModel::THESIS_SINGLE_LAG,
        &super::LinearSettings::default(),
    )?;
    let ka = model.omega_alpha * model.semichord / seed.speed_mps;
    let start = [0.0, 0.0, 0.0, 0.0, ka, seed.reduced_frequency];
    model
        .solve(start, 1e-3, NewtonSettings::new(1e-13, 50))
        .map_err(|e| match e {
            Error::NotConverged {
                what,
                iterations,
                residual,
            } => Error::NotConverged {
                what: format!("linear harmonic-balance flutter ({what})"),
                iterations,
                residual,
            },
            other => other,
        })
}

/// Static divergence of the harmonic-balance equations without stall: eq 3.145 with no
/// oscillation loses its stiffness when `μ (π/4) rα² I3 kα² = I3 a0T / 2`, so
/// `U_D = ωα b / kα` with `kα² = 2 a0T / (μ π rα²)`, `a0T = a0M + a0L / 4`.
pub fn hbm_divergence_speed(model: &FlutterModel) -> Result<f64> {
    let a0t = model.aero.moment.static_curve.slope_per_rad
        + 0.25 * model.aero.lift.static_curve.slope_per_rad;
    if a0t <= 0.0 {
        return Err(Error::NotFound {
            what: "harmonic-balance divergence".into(),
            range: format!(
                "at any speed (the transferred moment slope a0T = {a0t} is not positive)"
            ),
        });
    }
    let ka = (2.0 * a0t / (model.mu * PI * model.r_alpha * model.r_alpha)).sqrt();
    Ok(model.omega_alpha * model.semichord / ka)
}

/// The HBM row of Table 1: linear harmonic-balance flutter and divergence (`θR = 0`, no stall).
pub fn hbm_table1_row(wing: &Wing, aero: AirfoilModel) -> Result<super::LinearFlutterResult> {
    let p = linear_hbm_flutter(wing, aero)?;
    let model = FlutterModel::new(wing, aero, 0.0)?;
    Ok(super::LinearFlutterResult {
        method: super::linear::LinearMethod::Hbm,
        // The harmonic balance's unsteady lift is ONERA's, the thesis's single lag.
        theodorsen: crate::aero::theodorsen::TheodorsenModel::THESIS_SINGLE_LAG,
        flutter: super::FlutterPoint {
            speed_mps: p.speed_mps,
            frequency_hz: p.frequency_hz,
            reduced_frequency: p.x[unknown::REDUCED_FREQUENCY],
        },
        divergence_speed_mps: hbm_divergence_speed(&model)?,
    })
}

/// [`FlutterModel::stall_loads`] for a model already in the scalar type `T`.
fn stall_loads_of<T: Scalar>(
    aero: &AirfoilModel<T>,
    alpha0: T,
    alpha_s: T,
    alpha_c: T,
    k: T,
) -> StallLoads<T> {
    let zero = T::from(0.0);
    let motion = HarmonicMotion {
        theta0_rad: alpha0,
        theta_s_rad: alpha_s,
        theta_c_rad: alpha_c,
        h0_over_b: zero,
        hs_over_b: zero,
        hc_over_b: zero,
    };
    let alpha = motion.angle_of_attack(k);
    let ((ld, lr), (md, mr)) = aero.stall_inputs(alpha0, alpha.amplitude_rad());
    let (ls, ms) = match aero.r_mode {
        RMode::Frozen => (
            crate::aero::stall_response_in_alpha_phase(&ld, &lr, k),
            crate::aero::stall_response_in_alpha_phase(&md, &mr, k),
        ),
        // The model the fit used: r at the instantaneous deviation, by Hill's method (the
        // moment at the lift's deviation, sharing its Hill matrix, when it takes the lift's r
        // values: `AirfoilModel::stall_parts_varying_r`). A singular Hill
        // matrix gives NaN loads, which the Newton iteration reports as not converged.
        RMode::Instantaneous => {
            let (lift, moment) = aero.stall_parts_varying_r(alpha0, alpha.amplitude_rad(), k);
            let nan = || HarmonicSet::from_array([T::from(f64::NAN); 5]);
            (lift.unwrap_or_else(nan), moment.unwrap_or_else(nan))
        }
    };
    let (cx, sx) = alpha.phase();
    StallLoads {
        lift: crate::aero::to_motion_phase(&ls, cx, sx),
        moment: crate::aero::to_motion_phase(&ms, cx, sx),
        lift_mean_deviation: ld.mean,
        moment_mean_deviation: md.mean,
    }
}

/// Mean, sine and cosine coefficients of `F_N(q̃2(τ), q̃2'(τ))` over one cycle of
/// `q̃2 = q2o + q2s sin kτ + q2c cos kτ` (eqs F.12-F.14 written in the phase `kτ`, F.16), by
/// the trapezoidal rule on 64 points (spectrally accurate for a smooth periodic integrand).
/// Each sample is the first-order Taylor expansion of `F_N` about the sample's value, so that
/// dual numbers carry the exact derivative.
fn torsion_nonlinearity_harmonics<T: Scalar>(
    n: &dyn crate::structure::TorsionNonlinearity,
    q2o: T,
    q2s: T,
    q2c: T,
    k: T,
) -> [T; 3] {
    const POINTS: usize = 64;
    let (mut b0, mut bs, mut bc) = (T::from(0.0), T::from(0.0), T::from(0.0));
    for j in 0..POINTS {
        let phi = TAU * j as f64 / POINTS as f64;
        let (s, c) = phi.sin_cos();
        let q2 = q2o + q2s * s + q2c * c;
        let rate = k * (q2s * c - q2c * s);
        let (q, r) = (q2.re(), rate.re());
        let (gq, gr) = n.gradient(q, r);
        let f = T::from(n.value(q, r)) + (q2 - T::from(q)) * gq + (rate - T::from(r)) * gr;
        b0 += f;
        bs += f * s;
        bc += f * c;
    }
    let m = 1.0 / POINTS as f64;
    [b0 * m, bs * (2.0 * m), bc * (2.0 * m)]
}
