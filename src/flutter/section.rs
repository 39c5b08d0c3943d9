//! The linear aeroelastic section: structure and incompressible unsteady aerodynamics in
//! structural coordinates at mid-chord (thesis sections 2.3-2.4).
//!
//! Coordinates: `q1` plunge of the mid-chord (m, positive up), `q2` pitch (rad, nose up).
//! The air loads are referenced to the quarter chord (`a = -1/2`) and moved to the mid-chord:
//! `h_1/4 = q1 + (b/2) q2`, `M_1/2 = M_1/4 + (b/2) L` (eqs 2.26, 3.99-3.100).
//!
//! The air loads are the linear parts of the airfoil's ONERA model (eqs 3.2-3.3): lift slope
//! `a0`, apparent-mass coefficients `s1, s2, s3` of lift and moment, and the circulation lag.
//! Thin-airfoil theory (Theodorsen) is the set `a0 = 2π`, `s = (π, π/2, 0)` for lift and
//! `a0 = 0`, `s = (-π/4, -3π/16, -π/4)` for the quarter-chord moment, of which thesis Table 2
//! prints the values rounded to four figures; a fitted model brings its own lift slope.

use crate::aero::{AirfoilModel, LinearCoefficients};
use crate::structure::Wing;
use num_complex::Complex64;
use std::f64::consts::PI;

/// The linear air-load coefficients of one force (lift or quarter-chord moment) that the
/// linear flutter analyses use: its static slope and apparent-mass coefficients.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearForce {
    /// Static slope `a0`, per radian (2π for thin-airfoil lift, 0 for its quarter-chord
    /// moment).
    pub slope_per_rad: f64,
    /// Apparent-mass coefficients `s1, s2, s3` (the lag constants are not used here: the
    /// analyses take the circulation lag as a Theodorsen model).
    pub linear: LinearCoefficients,
}

impl LinearForce {
    /// Thin-airfoil lift (Theodorsen, `a = -1/2`): `a0 = 2π`, `s1 = π`, `s2 = π/2`, `s3 = 0`.
    pub const THIN_AIRFOIL_LIFT: LinearForce = LinearForce {
        slope_per_rad: 2.0 * PI,
        linear: LinearCoefficients {
            s1: PI,
            s2: 0.5 * PI,
            s3: 0.0,
            lambda1: 0.15,
            lambda2: 0.55,
        },
    };
    /// Thin-airfoil quarter-chord moment: `a0 = 0`, `s1 = -π/4`, `s2 = -3π/16`, `s3 = -π/4`.
    pub const THIN_AIRFOIL_MOMENT: LinearForce = LinearForce {
        slope_per_rad: 0.0,
        linear: LinearCoefficients {
            s1: -0.25 * PI,
            s2: -0.1875 * PI,
            s3: -0.25 * PI,
            lambda1: 0.15,
            lambda2: 0.55,
        },
    };
}

/// The generalised air loads on `(q1, q2)` at one speed, per unit span and with the coupling
/// factors applied: `F = A_m q̈ + A_c q̇ + circ · Cw`, where `Cw` is the lagged effective
/// downwash `w = U q2 - q̇1 + (b/2) q̇2` (m/s).
struct AirloadMatrices {
    /// Coefficients of `q̈` (apparent mass).
    mass: [[f64; 2]; 2],
    /// Non-circulatory coefficients of `q̇`.
    damping: [[f64; 2]; 2],
    /// Circulatory force per unit lagged downwash, on each equation.
    circulation: [f64; 2],
}

/// A two-degree-of-freedom aeroelastic section, per unit span.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AeroelasticSection {
    /// Mass per length `M`, kg/m.
    pub mass: f64,
    /// Static moment per length `Sα`, kg (positive for the centre of gravity aft).
    pub static_moment: f64,
    /// Pitch inertia per length about mid-chord `Iα`, kg·m.
    pub inertia: f64,
    /// Bending stiffness `Kh`, N/m².
    pub bending_stiffness: f64,
    /// Torsional stiffness `Kα`, N/rad.
    pub torsional_stiffness: f64,
    /// Semi-chord `b`, m.
    pub semichord: f64,
    /// Air density `ρ`, kg/m³.
    pub air_density: f64,
    /// Factor on the bending equation's pitch terms: 1 for the typical section, `I2/I1` with
    /// spanwise modes (eq 2.69).
    pub bending_coupling: f64,
    /// Factor on the torsion equation's plunge terms: 1, or `I2/I3` with spanwise modes.
    pub torsion_coupling: f64,
    /// Linear lift of the airfoil (thin-airfoil theory unless [`Self::with_airfoil`]).
    pub lift: LinearForce,
    /// Linear quarter-chord moment of the airfoil.
    pub moment: LinearForce,
}

/// Which section model: the typical section, or the wing's spanwise modes (eqs 2.67-2.70).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SectionModel {
    /// The 2-D typical section (eqs 2.1-2.2).
    Typical,
    /// One bending and one torsion mode along the span, couplings weighted by `I2/I1` and
    /// `I2/I3` (eq 2.69).
    Spanwise,
}

impl SectionModel {
    /// Short name: `typical` or `spanwise`.
    pub fn name(&self) -> &'static str {
        match self {
            SectionModel::Typical => "typical",
            SectionModel::Spanwise => "spanwise",
        }
    }
}

impl AeroelasticSection {
    /// The section of a wing for the given model.
    pub fn of_wing(wing: &Wing, model: SectionModel) -> Self {
        let (bc, tc) = match model {
            SectionModel::Typical => (1.0, 1.0),
            SectionModel::Spanwise => {
                let i = wing.modal_integrals();
                (i.i2 / i.i1, i.i2 / i.i3)
            }
        };
        Self {
            mass: wing.mass_per_length_kg_m,
            static_moment: wing.static_moment_per_length_kg,
            inertia: wing.torsional_inertia_per_length_kg_m,
            bending_stiffness: wing.bending_stiffness_n_m2,
            torsional_stiffness: wing.torsional_stiffness_n_rad,
            semichord: wing.semichord_m(),
            air_density: wing.air_density_kg_m3,
            bending_coupling: bc,
            torsion_coupling: tc,
            lift: LinearForce::THIN_AIRFOIL_LIFT,
            moment: LinearForce::THIN_AIRFOIL_MOMENT,
        }
    }

    /// The same section with the linear air loads of an airfoil model (its fitted lift slope
    /// and apparent-mass coefficients) in place of thin-airfoil theory.
    pub fn with_airfoil(self, aero: &AirfoilModel) -> Self {
        let force = |f: &crate::aero::ForceModel| LinearForce {
            slope_per_rad: f.static_curve.slope_per_rad,
            linear: f.linear,
        };
        Self {
            lift: force(&aero.lift),
            moment: force(&aero.moment),
            ..self
        }
    }

    /// The air-load matrices at speed `U` (eqs 3.2-3.3 in physical time, `d/dτ = (b/U) d/dt`,
    /// `α = q2 - (q̇1 + (b/2) q̇2)/U`): lift `L = ρU²b C_L`, quarter-chord moment
    /// `M = 2ρU²b² C_M`, mid-chord moment `M + (b/2) L`.
    fn airloads(&self, speed: f64) -> AirloadMatrices {
        let (rho, b, u) = (self.air_density, self.semichord, speed);
        let (l, m) = (&self.lift.linear, &self.moment.linear);
        // Lift: ρb²[-s1 q̈1 + b (s2 - s1/2) q̈2] + ρUb² (s1 + s3) q̇2 + ρUb a0 Cw.
        let lift_mass = [-rho * b * b * l.s1, rho * b * b * b * (l.s2 - 0.5 * l.s1)];
        let lift_damping = [0.0, rho * u * b * b * (l.s1 + l.s3)];
        let lift_circ = rho * u * b * self.lift.slope_per_rad;
        // Quarter-chord moment: 2b times the same with the moment's coefficients.
        let qc_mass = [
            -2.0 * rho * b * b * b * m.s1,
            2.0 * rho * b * b * b * b * (m.s2 - 0.5 * m.s1),
        ];
        let qc_damping = [0.0, 2.0 * rho * u * b * b * b * (m.s1 + m.s3)];
        let qc_circ = 2.0 * rho * u * b * b * self.moment.slope_per_rad;
        let mid = |qc: f64, lift: f64| qc + 0.5 * b * lift;
        let (bc, tc) = (self.bending_coupling, self.torsion_coupling);
        AirloadMatrices {
            mass: [
                [lift_mass[0], lift_mass[1] * bc],
                [
                    mid(qc_mass[0], lift_mass[0]) * tc,
                    mid(qc_mass[1], lift_mass[1]),
                ],
            ],
            damping: [
                [lift_damping[0], lift_damping[1] * bc],
                [
                    mid(qc_damping[0], lift_damping[0]) * tc,
                    mid(qc_damping[1], lift_damping[1]),
                ],
            ],
            circulation: [lift_circ, mid(qc_circ, lift_circ)],
        }
    }

    /// The structural mass matrix with the coupling factors applied.
    fn structural_mass(&self) -> [[f64; 2]; 2] {
        [
            [self.mass, -self.static_moment * self.bending_coupling],
            [-self.static_moment * self.torsion_coupling, self.inertia],
        ]
    }

    /// The downwash's coefficients on `(q1, q2)` and `(q̇1, q̇2)`, with the coupling factor
    /// of the equation `row` applied to the other coordinate.
    fn downwash(&self, speed: f64, row: usize) -> ([f64; 2], [f64; 2]) {
        let b = self.semichord;
        let (bc, tc) = (self.bending_coupling, self.torsion_coupling);
        let (w_q, w_qdot) = ([0.0, speed], [-1.0, 0.5 * b]);
        if row == 0 {
            ([w_q[0], w_q[1] * bc], [w_qdot[0], w_qdot[1] * bc])
        } else {
            ([w_q[0] * tc, w_q[1]], [w_qdot[0] * tc, w_qdot[1]])
        }
    }

    /// The U-g matrix `B(k)` of eqs 2.60-2.64 (with the coupling factors of eq 2.69), for
    /// the Theodorsen value `c = C(k)`: the equations read `(B - Z K) q = 0`,
    /// `K = diag(Kh, Kα)`, `Z = (1 + i g) / ω²`, and `B = M + A/ω²` with `A` the air loads per
    /// unit harmonic displacement `q e^{iωt}`. Written at `U = ω b / k` with `ω = 1` (B does
    /// not depend on ω at fixed k).
    pub fn ug_matrix(&self, k: f64, c: Complex64) -> [[Complex64; 2]; 2] {
        let i = Complex64::i();
        let u = self.semichord / k;
        let air = self.airloads(u);
        let ms = self.structural_mass();
        let mut b = [[Complex64::new(0.0, 0.0); 2]; 2];
        for (r, row) in b.iter_mut().enumerate() {
            let (w_q, w_qdot) = self.downwash(u, r);
            for (col, v) in row.iter_mut().enumerate() {
                // At ω = 1: q̈ = -q, q̇ = i q.
                let w = w_q[col] + i * w_qdot[col];
                *v = ms[r][col] - air.mass[r][col]
                    + i * air.damping[r][col]
                    + air.circulation[r] * c * w;
            }
        }
        b
    }

    /// The two roots `Z` of `det(B - Z K) = 0` at reduced frequency `k`.
    pub fn ug_roots(&self, k: f64, c: Complex64) -> [Complex64; 2] {
        let [[b11, b12], [b21, b22]] = self.ug_matrix(k, c);
        // (b11 - Z Kh)(b22 - Z Kα) - b12 b21 = 0.
        let (kh, ka) = (self.bending_stiffness, self.torsional_stiffness);
        let qa = Complex64::new(kh * ka, 0.0);
        let qb = -(b11 * ka + b22 * kh);
        let qc = b11 * b22 - b12 * b21;
        let disc = (qb * qb - 4.0 * qa * qc).sqrt();
        [(-qb + disc) / (2.0 * qa), (-qb - disc) / (2.0 * qa)]
    }

    /// Mass, damping and stiffness matrices and the lag-state coupling of the single-lag
    /// (Padé) state-space model at speed `U` (eqs 2.17-2.43, written with one lag state).
    ///
    /// With `C(p̄) = λ2 + λ1 (1 - λ2) / (p̄ + λ1)`, `p̄ = p b / U`, the circulatory loads are
    /// `circ [λ2 w + λ1 (1 - λ2) z]` (thin airfoil: lift `circ = 2π ρ U b`), where
    /// `w = -q̇1 + (b/2) q̇2 + U q2` is the quarter-chord downwash term and the lag state obeys
    /// `ż = (U/b)(w - λ1 z)`; lift and moment share the lag. Returns `(M, C, K, g)`:
    /// `M q̈ + C q̇ + K q = g z`.
    #[allow(clippy::type_complexity)]
    pub fn pade_matrices(
        &self,
        speed: f64,
        lambda1: f64,
        lambda2: f64,
    ) -> ([[f64; 2]; 2], [[f64; 2]; 2], [[f64; 2]; 2], [f64; 2]) {
        let air = self.airloads(speed);
        let ms = self.structural_mass();
        let ks = [
            [self.bending_stiffness, 0.0],
            [0.0, self.torsional_stiffness],
        ];
        let (mut m, mut c, mut k) = ([[0.0; 2]; 2], [[0.0; 2]; 2], [[0.0; 2]; 2]);
        for r in 0..2 {
            let (w_q, w_qdot) = self.downwash(speed, r);
            let circ = air.circulation[r] * lambda2;
            for col in 0..2 {
                m[r][col] = ms[r][col] - air.mass[r][col];
                c[r][col] = -air.damping[r][col] - circ * w_qdot[col];
                k[r][col] = ks[r][col] - circ * w_q[col];
            }
        }
        let g = air.circulation.map(|a| a * lambda1 * (1.0 - lambda2));
        (m, c, k, g)
    }

    /// The static aeroelastic stiffness `K* = K - U² Q` (eq 2.41 with C = 1): the
    /// divergence speed makes its determinant vanish. Returns `Q` per `U²`: the steady
    /// circulatory loads of a pitch `q2` (thin airfoil: lift `2π ρ U² b q2`, mid-chord moment
    /// `(b/2) L`).
    pub fn static_aero_stiffness_per_speed_squared(&self) -> [[f64; 2]; 2] {
        // The lag passes a steady downwash `U q2` unchanged; circulation is per U.
        let air = self.airloads(1.0);
        [
            [0.0, air.circulation[0] * self.bending_coupling],
            [0.0, air.circulation[1]],
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Theodorsen's U-g matrix for `a = -1/2` as printed in eqs 2.54-2.57 (the oracle: it is
    /// written from the thesis's closed forms, not from the ONERA coefficients).
    fn theodorsen_ug(s: &AeroelasticSection, k: f64, c: Complex64) -> [[Complex64; 2]; 2] {
        let i = Complex64::i();
        let (rho, b) = (s.air_density, s.semichord);
        let lh = 1.0 - i * 2.0 * c / k;
        let lt = -0.5 + 2.0 * c / (k * k) + i / k * (1.0 + 2.0 * c);
        let mh = Complex64::new(-0.5, 0.0);
        let mt = 0.375 - i / k;
        let pb2 = PI * rho * b * b;
        [
            [
                s.mass + pb2 * lh,
                (-s.static_moment + pb2 * b * (lt + 0.5 * lh)) * s.bending_coupling,
            ],
            [
                (-s.static_moment + pb2 * b * (mh + 0.5 * lh)) * s.torsion_coupling,
                s.inertia + pb2 * b * b * (mt + 0.5 * mh + 0.5 * lt + 0.25 * lh),
            ],
        ]
    }

    #[test]
    fn thin_airfoil_coefficients_are_theodorsen() {
        // Thin-airfoil ONERA coefficients reproduce eqs 2.54-2.57 to rounding (1e-12
        // relative), for the typical section and the spanwise couplings, exact and single-lag
        // C(k).
        let wing = Wing::chen1993();
        for model in [SectionModel::Typical, SectionModel::Spanwise] {
            let s = AeroelasticSection::of_wing(&wing, model);
            for k in [0.01, 0.05, 0.278, 1.0, 2.0] {
                for c in [
                    crate::aero::theodorsen::exact(k),
                    crate::aero::theodorsen::TheodorsenModel::THESIS_SINGLE_LAG.at(k),
                ] {
                    let (a, o) = (s.ug_matrix(k, c), theodorsen_ug(&s, k, c));
                    for r in 0..2 {
                        for col in 0..2 {
                            let gap = (a[r][col] - o[r][col]).norm();
                            assert!(gap <= 1e-12 * o[r][col].norm(), "k {k} [{r}][{col}]: {gap}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn thin_airfoil_pade_matrices_match_the_closed_form() {
        // The closed forms of eqs 2.17-2.43 for the typical section (lift πρb²(-q̈1 + U q̇2)
        // plus 2πρUb[λ2 w + λ1(1-λ2) z]; quarter-chord moment πρb²((b/2) q̈1 - (b²/8) q̈2 -
        // U b q̇2); mid-chord moment (b/2) L + M_1/4).
        let s = AeroelasticSection::of_wing(&Wing::chen1993(), SectionModel::Typical);
        let (rho, b, u, l1, l2) = (s.air_density, s.semichord, 17.0, 0.15, 0.55);
        let pb2 = PI * rho * b * b;
        let circ = 2.0 * PI * rho * u * b;
        let l_c = [circ * l2, -(pb2 * u + circ * l2 * 0.5 * b)];
        let m = [
            [s.mass + pb2, -s.static_moment],
            [-s.static_moment, s.inertia + pb2 * b * b / 8.0],
        ];
        let c = [
            [l_c[0], l_c[1]],
            [0.5 * b * l_c[0], 0.5 * b * l_c[1] + pb2 * b * u],
        ];
        let k = [
            [s.bending_stiffness, -circ * l2 * u],
            [0.0, s.torsional_stiffness - 0.5 * b * circ * l2 * u],
        ];
        let g = [circ * l1 * (1.0 - l2), 0.5 * b * circ * l1 * (1.0 - l2)];
        let (pm, pc, pk, pg) = s.pade_matrices(u, l1, l2);
        let close = |x: f64, y: f64| (x - y).abs() <= 1e-12 * (1.0 + y.abs());
        for r in 0..2 {
            assert!(close(pg[r], g[r]));
            for col in 0..2 {
                assert!(close(pm[r][col], m[r][col]), "M[{r}][{col}]");
                assert!(close(pc[r][col], c[r][col]), "C[{r}][{col}]");
                assert!(close(pk[r][col], k[r][col]), "K[{r}][{col}]");
            }
        }
    }
}
