//! The parameters of the Beddoes-Leishman model at one Mach number, and the indicial
//! constants the Mach number gives.
//!
//! Names follow dos Santos and Marques (2021, Table 1 and their code's structure), with
//! angles in radians and the time constants in semichords of travel (`T U / b`): the fit file
//! writes angles in degrees (`_deg`), as their table does.

use crate::error::{invalid, Result};

/// How a parameter is written in a fit file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unit {
    /// An angle: radians inside, degrees (`<name>_deg`) in the file.
    Angle,
    /// A slope per angle: per radian inside, per degree (`<name>_per_deg`) in the file.
    PerAngle,
    /// A number with no unit (or the unit in its doc): the same inside and in the file.
    Plain,
}

impl Unit {
    /// A value in internal units written in the file's (degrees, per degree).
    pub fn to_file(self, internal: f64) -> f64 {
        match self {
            Unit::Angle => internal.to_degrees(),
            Unit::PerAngle => internal.to_radians(),
            Unit::Plain => internal,
        }
    }

    /// A value in the file's units in internal ones (radians, per radian).
    pub fn from_file(self, file: f64) -> f64 {
        match self {
            Unit::Angle => file.to_radians(),
            Unit::PerAngle => file.to_degrees(),
            Unit::Plain => file,
        }
    }
}

macro_rules! bl_parameters {
    ($( $(#[doc = $doc:literal])* $field:ident : $unit:ident ),* $(,)?) => {
        /// The Beddoes-Leishman parameters at one Mach number (dos Santos and Marques 2021's
        /// variant "BL"): radians, time constants in semichords.
        #[derive(Debug, Clone, Copy, PartialEq, Default)]
        pub struct BlParameters {
            $( $(#[doc = $doc])* pub $field: f64, )*
        }

        impl BlParameters {
            /// Every parameter's name (the field's; the fit file adds `_deg` to angles) and unit,
            /// in the order of the struct.
            pub const NAMES: &'static [(&'static str, Unit)] = &[ $( (stringify!($field), Unit::$unit), )* ];

            /// The unit of the parameter called `name`, if there is one.
            pub fn unit_of(name: &str) -> Option<Unit> {
                Self::NAMES.iter().find(|(n, _)| *n == name).map(|&(_, u)| u)
            }

            /// The parameter called `name` (a field name), in internal units.
            pub fn get(&self, name: &str) -> Option<f64> {
                match name { $( stringify!($field) => Some(self.$field), )* _ => None }
            }

            /// Sets the parameter called `name` (internal units); false when there is none.
            pub fn set(&mut self, name: &str, value: f64) -> bool {
                match name { $( stringify!($field) => { self.$field = value; true } )* _ => false }
            }
        }
    };
}

bl_parameters! {
    /// Normal-force slope of the attached flow, per radian (`c_n_alpha`).
    c_n_alpha: PerAngle,
    /// Zero-lift angle (`alpha_0L`).
    alpha_zero_lift: Angle,
    /// Static stall angle: where the static separation point reaches `fb` (`alpha_ss`).
    alpha_ss: Angle,
    /// Critical lagged angle at high pitch rate, for dynamic stall onset (`alpha_ds0`).
    alpha_ds0: Angle,
    /// Decay constant of the separation point below the stall angle (`S1`).
    s1: Angle,
    /// Decay constant of the separation point above the stall angle (`S2`).
    s2: Angle,
    /// Separation point of fully separated flow (`f0`).
    f0: Plain,
    /// Separation point at the static stall angle (`fb`).
    fb: Plain,
    /// Reduced pitch rate `q/2` at which the critical angle saturates (`r0`).
    r0: Plain,
    /// Sensitivity of the light-stall factor `P` to the largest stall ratio (`gamma_LS`).
    gamma_ls: Plain,
    /// Base offset of the reattachment break angle (`delta_alpha_0`).
    delta_alpha_0: Angle,
    /// Pitch-rate sensitivity of the reattachment break angle (`delta_alpha_1`).
    delta_alpha_1: Angle,
    /// Offset of the moment's break angle from the normal force's (`d_cm`).
    d_cm: Angle,
    /// Offset of the chord force's break angle from the normal force's (`d_cc`).
    d_cc: Angle,
    /// Pitch-rate factor of the moment's reattachment break angle (`z_cm`).
    z_cm: Plain,
    /// Factor of the chord force's break angle (`z_cc`).
    z_cc: Plain,
    /// Aerodynamic centre ahead of the quarter chord, chords (`K0`; `x_ac = 0.25 - K0`).
    k0: Plain,
    /// Centre-of-pressure shift with separation (`K1`).
    k1: Plain,
    /// Centre-of-pressure bulge with separation (`K2`).
    k2: Plain,
    /// Centre-of-pressure shift of the separated upstroke (`K3`).
    k3: Plain,
    /// Exponent of the separation point in the centre-of-pressure bulge (`kappa`).
    kappa: Plain,
    /// Moment at zero lift (`c_m0`).
    c_m0: Plain,
    /// Drag at zero incidence (`c_d0`).
    c_d0: Plain,
    /// Offset that lets the chord force turn negative (`E0`).
    e0: Plain,
    /// Chord force of fully separated flow (`E1`).
    e1: Plain,
    /// Offset of the chord force's fully separated separation point (`df0_c`).
    df0_c: Plain,
    /// Time constant of the lagged incidence, semichords (`Ta`).
    ta: Plain,
    /// Base time constant of the separation point's lag, semichords (`Tf0`).
    tf0: Plain,
    /// Time the vortex takes to cross the chord, semichords (`TvL`).
    tvl: Plain,
    /// Lengthening of `TvL` for stall near the end of the upstroke (`gamma_TvL`).
    gamma_tvl: Plain,
    /// Strength of the primary vortex's normal force (`Vn1`).
    vn1: Plain,
    /// Strength of the secondary vortices' normal force (`Vn2`).
    vn2: Plain,
    /// Vortex centre of pressure behind the quarter chord, chords (`Vm`).
    vm: Plain,
    /// Pitch-rate exponent of the vortex strength (`nu_1`).
    nu_1: Plain,
    /// Build-up exponent of the primary vortex (`nu_2`).
    nu_2: Plain,
    /// Gap between the primary and the secondary vortex, in `TvL` (`g_v`).
    g_v: Plain,
    /// Upstroke slowing of the normal force's separation at low pitch rates (`fS2_n`).
    fs2_n: Plain,
    /// Flattening of the normal force's reattachment in light stall (`fSig_1n`).
    fsig_1n: Plain,
    /// Separation-point change for oscillations about stall (`fSig2_n`).
    fsig2_n: Plain,
    /// Chord force's separation slowing at high pitch rates, upstroke (`fS2_c_up`).
    fs2_c_up: Plain,
    /// Chord force's reattachment flattening in light stall, downstroke (`fS2_c_down`).
    fs2_c_down: Plain,
    /// Lengthening of the lagged incidence's rate lag at high pitch rates (`fSS`).
    fss: Plain,
    /// Indicial amplitude of the first circulatory lag (`A1`).
    a1: Plain,
    /// Indicial amplitude of the second circulatory lag (`A2`).
    a2: Plain,
    /// Indicial amplitude of the first impulsive moment lag (`A3`).
    a3: Plain,
    /// Indicial amplitude of the second impulsive moment lag (`A4`).
    a4: Plain,
    /// Exponent of the first circulatory lag, per semichord (`b1`).
    b1: Plain,
    /// Exponent of the second circulatory lag, per semichord (`b2`).
    b2: Plain,
    /// Exponent of the first impulsive moment lag (`b3`).
    b3: Plain,
    /// Exponent of the second impulsive moment lag (`b4`).
    b4: Plain,
    /// Exponent of the circulatory pitch-rate moment lag (`b5`).
    b5: Plain,
    /// Factor on the impulsive moment constants `K_aM`, `K_qM` (1 for the NACA 0012, 1.25 for
    /// the AMES-01 in the authors' code).
    impulsive_moment_factor: Plain,
}

/// The indicial constants of the attached flow at one Mach number (Leishman and Nguyen
/// 1990; Leishman 2006, ch. 8), as dos Santos and Marques use them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IndicialConstants {
    /// Mach number.
    pub mach: f64,
    /// Prandtl-Glauert factor `β = sqrt(1 - M²)`.
    pub beta: f64,
    /// Impulsive incidence constant `K_α`.
    pub k_alpha: f64,
    /// Impulsive pitch-rate constant `K_q`.
    pub k_q: f64,
    /// Impulsive moment incidence constant `K_αM`.
    pub k_alpha_moment: f64,
    /// Impulsive moment pitch-rate constant `K_qM`.
    pub k_q_moment: f64,
    /// The impulsive time scale `T_I = 2 b / a` in semichords: `2 M`.
    pub t_i: f64,
}

/// The nominal exponents `b1`, `b2` of Leishman's indicial function, which the impulsive
/// constants use even where an airfoil's own `b1`, `b2` differ (their `read_indicial_params`).
const NOMINAL_B1: f64 = 0.14;
const NOMINAL_B2: f64 = 0.53;

impl IndicialConstants {
    /// The constants at Mach number `mach` (0 < M < 1) for the parameters `p`.
    ///
    /// `K_α = 1 / (1 - M + π β M² (A1 b1 + A2 b2))`, `K_q` the same with `2π`,
    /// `K_αM = (A3 b4 + A4 b3) / (b3 b4 (1 - M))`, `K_qM = 7 / (15 (1 - M) + 3π β M² b5)`
    /// (Leishman 2006, eqs. 8.98-8.110). Departure from Leishman and Beddoes (1989): `K_α`
    /// and `K_q` are reduced by 25 % above M = 0.07 and by `25 (M / 0.07)² %` below (the
    /// authors' reading of Leishman and Nguyen's reduction, faded out at low speed), and
    /// `K_αM`, `K_qM` carry the airfoil's `impulsive_moment_factor`.
    pub fn at_mach(mach: f64, p: &BlParameters) -> Result<Self> {
        if !(mach > 0.0 && mach < 1.0) {
            return Err(invalid(
                "mach",
                mach,
                "the Beddoes-Leishman model needs 0 < M < 1",
            ));
        }
        let beta = (1.0 - mach * mach).sqrt();
        let lag = p.a1 * NOMINAL_B1 + p.a2 * NOMINAL_B2;
        let pm2 = std::f64::consts::PI * beta * mach * mach;
        let reduction = if mach > 0.07 {
            0.75
        } else {
            1.0 - 0.25 * (mach / 0.07).powi(2)
        };
        Ok(Self {
            mach,
            beta,
            k_alpha: reduction / (1.0 - mach + pm2 * lag),
            k_q: reduction / (1.0 - mach + 2.0 * pm2 * lag),
            k_alpha_moment: p.impulsive_moment_factor * (p.a3 * p.b4 + p.a4 * p.b3)
                / (p.b3 * p.b4 * (1.0 - mach)),
            k_q_moment: p.impulsive_moment_factor * 7.0 / (15.0 * (1.0 - mach) + 3.0 * pm2 * p.b5),
            t_i: 2.0 * mach,
        })
    }
}

impl BlParameters {
    /// Checks that every parameter is finite and that those the equations divide by or take
    /// roots of are in range, naming the first that is not.
    pub fn validate(&self) -> Result<()> {
        for &(name, _) in Self::NAMES {
            let v = self.get(name).unwrap_or(f64::NAN);
            if !v.is_finite() {
                return Err(invalid(name, v, "must be finite"));
            }
        }
        let positive = [
            ("c_n_alpha", self.c_n_alpha),
            ("alpha_ss", self.alpha_ss),
            ("s1", self.s1),
            ("s2", self.s2),
            ("r0", self.r0),
            ("ta", self.ta),
            ("tf0", self.tf0),
            ("tvl", self.tvl),
            ("b1", self.b1),
            ("b2", self.b2),
            ("b3", self.b3),
            ("b4", self.b4),
            ("b5", self.b5),
            ("impulsive_moment_factor", self.impulsive_moment_factor),
        ];
        for (name, v) in positive {
            if v <= 0.0 {
                return Err(invalid(name, v, "must be positive"));
            }
        }
        if !(0.0 <= self.f0 && self.f0 < self.fb && self.fb < 1.0) {
            return Err(invalid(
                "fb",
                self.fb,
                "the separation points need 0 <= f0 < fb < 1",
            ));
        }
        if self.alpha_ds0 < self.alpha_ss {
            return Err(invalid(
                "alpha_ds0",
                self.alpha_ds0,
                "the dynamic stall angle must not be below the static stall angle alpha_ss",
            ));
        }
        if self.fss >= 4.0 {
            return Err(invalid(
                "fss",
                self.fss,
                "must be below 4 (the rate lag Ta / (4 - fSS RD²))",
            ));
        }
        Ok(())
    }
}
