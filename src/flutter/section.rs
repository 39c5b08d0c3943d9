//! The linear aeroelastic section: structure and incompressible unsteady aerodynamics in
//! structural coordinates at mid-chord (thesis sections 2.3-2.4).
//!
//! Coordinates: `q1` plunge of the mid-chord (m, positive up), `q2` pitch (rad, nose up).
//! The air loads are referenced to the quarter chord (`a = -1/2`) and moved to the mid-chord:
//! `h_1/4 = q1 + (b/2) q2`, `M_1/2 = M_1/4 + (b/2) L` (eqs 2.26, 3.99-3.100).

use crate::structure::Wing;
use num_complex::Complex64;
use std::f64::consts::PI;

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
        }
    }

    /// The U-g matrix `B(k)` of eqs 2.60-2.64 (with the coupling factors of eq 2.69), for
    /// the Theodorsen value `c = C(k)`: the equations read `(B - Z K) q = 0`,
    /// `K = diag(Kh, Kα)`, `Z = (1 + i g) / ω²`.
    pub fn ug_matrix(&self, k: f64, c: Complex64) -> [[Complex64; 2]; 2] {
        let i = Complex64::i();
        let (rho, b) = (self.air_density, self.semichord);
        // Eqs 2.54-2.57 (a = -1/2).
        let lh = 1.0 - i * 2.0 * c / k;
        let lt = -0.5 + 2.0 * c / (k * k) + i / k * (1.0 + 2.0 * c);
        let mh = Complex64::new(-0.5, 0.0);
        let mt = 0.375 - i / k;
        let pb2 = PI * rho * b * b;
        let b11 = self.mass + pb2 * lh;
        let b12 = (-self.static_moment + pb2 * b * (lt + 0.5 * lh)) * self.bending_coupling;
        let b21 = (-self.static_moment + pb2 * b * (mh + 0.5 * lh)) * self.torsion_coupling;
        let b22 = self.inertia + pb2 * b * b * (mt + 0.5 * mh + 0.5 * lt + 0.25 * lh);
        [[b11, b12], [b21, b22]]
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
    /// With `C(p̄) = λ2 + λ1 (1 - λ2) / (p̄ + λ1)`, `p̄ = p b / U`, the circulatory lift is
    /// `2π ρ U b [λ2 w + λ1 (1 - λ2) z]`, where `w = -ḣ + U θ + b θ̇` is the quarter-chord
    /// downwash term and the lag state obeys `ż = (U/b)(w - λ1 z)`. Returns
    /// `(M, C, K, g)`: `M q̈ + C q̇ + K q = g z`.
    #[allow(clippy::type_complexity)]
    pub fn pade_matrices(
        &self,
        speed: f64,
        lambda1: f64,
        lambda2: f64,
    ) -> ([[f64; 2]; 2], [[f64; 2]; 2], [[f64; 2]; 2], [f64; 2]) {
        let (rho, b, u) = (self.air_density, self.semichord, speed);
        let pb2 = PI * rho * b * b;
        let circ = 2.0 * PI * rho * u * b;
        let (bc, tc) = (self.bending_coupling, self.torsion_coupling);
        // Lift: L = πρb²(-q̈1 + U q̇2) + circ [λ2 (-q̇1 + (b/2) q̇2 + U q2) + λ1(1-λ2) z].
        // Quarter-chord moment: πρb²((b/2) q̈1 - (b²/8) q̈2 - U b q̇2); mid-chord M = (b/2) L + M_1/4.
        let l_c = [circ * lambda2, -(pb2 * u + circ * lambda2 * 0.5 * b)];
        let l_k = [0.0, -circ * lambda2 * u];
        let l_g = circ * lambda1 * (1.0 - lambda2);
        let m = [
            [self.mass + pb2, (-self.static_moment) * bc],
            [(-self.static_moment) * tc, self.inertia + pb2 * b * b / 8.0],
        ];
        let c = [
            [l_c[0], l_c[1] * bc],
            [0.5 * b * l_c[0] * tc, 0.5 * b * l_c[1] + pb2 * b * u],
        ];
        let k = [
            [self.bending_stiffness + l_k[0], l_k[1] * bc],
            [
                0.5 * b * l_k[0] * tc,
                self.torsional_stiffness + 0.5 * b * l_k[1],
            ],
        ];
        let g = [l_g, 0.5 * b * l_g];
        (m, c, k, g)
    }

    /// The static aeroelastic stiffness `K* = K - U² Q` (eq 2.41 with C = 1): the
    /// divergence speed makes its determinant vanish. Returns `Q` per `U²`.
    pub fn static_aero_stiffness_per_speed_squared(&self) -> [[f64; 2]; 2] {
        let (rho, b) = (self.air_density, self.semichord);
        // Static lift L = 2π ρ U² b q2, mid-chord moment (b/2) L.
        let l = 2.0 * PI * rho * b;
        [[0.0, l * self.bending_coupling], [0.0, 0.5 * b * l]]
    }
}
