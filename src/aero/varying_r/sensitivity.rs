//! The derivatives of Hill's residual integrand in closed form, for the adjoint sums.
//!
//! At a quadrature node `φ` the residual's integrand is (with the response `C` fixed: the
//! implicit function theorem differentiates the residual, not the solution)
//!
//! `h = k² C'' + k r1 C' + r2 (C + ΔC) + r3 k αv cos φ ΔC'`,
//!
//! `C' = dC/dφ`, `ΔC' = dΔC/dα`, and `r1, r2, r3` the parabolas at the deviation `e` of the
//! curve the r values are read on. Every parameter reaches `h` through a few plain numbers of
//! the node: the parabolas' six coefficients, the motion (`α0`, `αv`, `k`) and the break angle
//! and slope of each hinge the angle is past. So `∂h/∂θ = Σ_q c_q(φ) ∂q/∂θ` over those
//! primitives `q`, with plain coefficients `c_q`, and the adjoint sums `Σ_p w_p ψ_j(φ_p) ∂h_p/∂θ`
//! are `Σ_q (Σ_p w_p ψ_j(φ_p) c_q(φ_p)) ∂q/∂θ`: plain sums at the nodes, one product by each
//! primitive's derivative (a dual number's) per reported harmonic. Evaluating `h` in dual
//! numbers at every node instead costs the dual width at every operation.

use super::super::coefficients::{R3Form, RParabolas};
use super::super::scalar::{constant, Scalar};
use super::super::static_curve::StaticCurve;
use super::REPORTED;

/// How a hinge adds to the deviation.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Side {
    /// A positive-side break at `a` (the stall angle or a further one) and, on a symmetric
    /// curve, its mirror at `-a`.
    Upper { mirrored: bool },
    /// One of the negative stall's own breaks, adding `b (α - a)` below `a`.
    Negative,
}

/// One hinge in use, in plain numbers, with the index of its angle's primitive (its slope's
/// is the next).
#[derive(Debug, Clone, Copy)]
struct PlainHinge {
    angle: f64,
    slope: f64,
    side: Side,
    primitive: usize,
}

impl PlainHinge {
    /// `Some(sign)` when the angle `alpha` is past the hinge: the deviation then gains
    /// `b (α - sign a)`, whose derivatives are `-sign b` in `a` and `α - sign a` in `b`.
    fn active(&self, alpha: f64) -> Option<f64> {
        match self.side {
            Side::Upper { mirrored } => {
                if alpha > self.angle {
                    Some(1.0)
                } else if mirrored && alpha < -self.angle {
                    Some(-1.0)
                } else {
                    None
                }
            }
            Side::Negative => (alpha < self.angle).then_some(1.0),
        }
    }
}

/// The hinges of `curve` in use, in the order of [`StaticCurve::deviation_with_slope`], their
/// primitives numbered from `first`; and their angles and slopes in the scalar type.
fn hinges_of<T: Scalar>(curve: &StaticCurve<T>, first: usize) -> (Vec<PlainHinge>, Vec<T>) {
    let mirrored = curve.negative_stall.is_none();
    let upper = std::iter::once((curve.stall_angle_rad, curve.post_stall_slope_per_rad, true))
        .chain(
            curve
                .further_hinges
                .iter()
                .map(|h| (h.angle_rad, h.slope_per_rad, h.slope_per_rad.re() != 0.0)),
        )
        .map(|(a, b, used)| (a, b, used, Side::Upper { mirrored }));
    let negative = curve.negative_stall.iter().flatten().map(|h| {
        let used = h.slope_per_rad.re() != 0.0;
        (h.angle_rad, h.slope_per_rad, used, Side::Negative)
    });
    let mut plain = Vec::new();
    let mut values = Vec::new();
    for (a, b, used, side) in upper.chain(negative) {
        if used {
            plain.push(PlainHinge {
                angle: a.re(),
                slope: b.re(),
                side,
                primitive: first + values.len(),
            });
            values.extend([a, b]);
        }
    }
    (plain, values)
}

/// The deviation and its slope in `α` from plain hinges.
fn deviation(hinges: &[PlainHinge], alpha: f64) -> (f64, f64) {
    let (mut value, mut slope) = (0.0, 0.0);
    for h in hinges {
        if let Some(sign) = h.active(alpha) {
            value += (alpha - sign * h.angle) * h.slope;
            slope += h.slope;
        }
    }
    (value, slope)
}

/// Primitives `α0, αv, k, r10, r12, r20, r22, r30, r32`, then each hinge's angle and slope.
const MOTION_AND_R: usize = 9;

/// The adjoint sums of Hill's residual in closed form (see the module documentation).
pub(super) struct Sensitivity<T> {
    hinges: Vec<PlainHinge>,
    /// The hinges of the curve the r values are read on, when it is not the forcing's.
    r_hinges: Option<Vec<PlainHinge>>,
    parabolas: RParabolas<f64>,
    alpha0: f64,
    alphav: f64,
    k: f64,
    /// Every primitive in the scalar type.
    primitives: Vec<T>,
    /// Per reported unknown, the weighted sum of each primitive's coefficient.
    sums: [Vec<f64>; REPORTED],
    /// One node's coefficients.
    coefficients: Vec<f64>,
}

impl<T: Scalar> Sensitivity<T> {
    /// The primitives of `curve` (the forcing's), `r_curve` (when the r values are read on
    /// another curve), `parabolas` and the motion `[α0, αv, k]`.
    pub(super) fn new(
        curve: &StaticCurve<T>,
        r_curve: Option<&StaticCurve<T>>,
        parabolas: &RParabolas<T>,
        motion: [T; 3],
    ) -> Self {
        let p = parabolas;
        let mut primitives: Vec<T> = motion.to_vec();
        primitives.extend([p.r10, p.r12, p.r20, p.r22, p.r30, p.r32]);
        debug_assert_eq!(primitives.len(), MOTION_AND_R);
        let (hinges, values) = hinges_of(curve, primitives.len());
        primitives.extend(values);
        let r_hinges = r_curve.map(|r| {
            let (h, values) = hinges_of(r, primitives.len());
            primitives.extend(values);
            h
        });
        let n = primitives.len();
        Self {
            hinges,
            r_hinges,
            parabolas: parabolas.values(),
            alpha0: motion[0].re(),
            alphav: motion[1].re(),
            k: motion[2].re(),
            primitives,
            sums: std::array::from_fn(|_| vec![0.0; n]),
            coefficients: vec![0.0; n],
        }
    }

    /// Adds the node at the phase of sine and cosine `(s, c)` with the response `(C, C', C'')`
    /// there, each reported unknown's sum weighted by `weights[j]` (`-w ψ_j(φ)`).
    pub(super) fn add_node(
        &mut self,
        (s, c): (f64, f64),
        response: (f64, f64, f64),
        weights: &[f64; REPORTED],
    ) {
        let (u, du, ddu) = response;
        let (k, av) = (self.k, self.alphav);
        let alpha = self.alpha0 + av * s;
        let (dev, slope) = deviation(&self.hinges, alpha);
        let (e, e_slope) = match &self.r_hinges {
            Some(h) => deviation(h, alpha),
            None => (dev, slope),
        };
        let p = &self.parabolas;
        let d2 = e * e;
        let r1 = p.r10 + p.r12 * d2;
        let sqrt_r2 = p.r20 + p.r22 * d2;
        let r2 = sqrt_r2 * sqrt_r2;
        let p3 = p.r30 + p.r32 * d2;
        // r3 and its derivatives in p3 and r2.
        let (r3, r3_p3, r3_r2) = match p.r3_form {
            R3Form::Absolute => (p3, 1.0, 0.0),
            R3Form::ScaledByR2 => (p3 * r2, r2, p3),
        };
        // The coefficients of r1, r2, r3 in h, and of the deviation e.
        let (a1, a2, a3) = (k * du, u + dev, k * av * c * slope);
        let r2_e = 4.0 * sqrt_r2 * p.r22 * e;
        let r3_e = r3_p3 * 2.0 * p.r32 * e + r3_r2 * r2_e;
        let of_e = a1 * 2.0 * p.r12 * e + a2 * r2_e + a3 * r3_e;
        let same = self.r_hinges.is_none();
        // Of the forcing's deviation (r2, and e's when e is it) and of its slope.
        let of_dev = r2 + if same { of_e } else { 0.0 };
        let of_slope = r3 * k * av * c;
        let q = &mut self.coefficients;
        q.fill(0.0);
        let of_alpha = slope * of_dev + if same { 0.0 } else { e_slope * of_e };
        q[0] = of_alpha;
        q[1] = s * of_alpha + r3 * k * c * slope;
        q[2] = 2.0 * k * ddu + r1 * du + r3 * av * c * slope;
        q[3] = a1;
        q[4] = a1 * d2;
        let r2_root = 2.0 * sqrt_r2 * (a2 + a3 * r3_r2);
        q[5] = r2_root;
        q[6] = r2_root * d2;
        q[7] = a3 * r3_p3;
        q[8] = a3 * r3_p3 * d2;
        for h in &self.hinges {
            if let Some(sign) = h.active(alpha) {
                q[h.primitive] = -sign * h.slope * of_dev;
                q[h.primitive + 1] = (alpha - sign * h.angle) * of_dev + of_slope;
            }
        }
        for h in self.r_hinges.iter().flatten() {
            if let Some(sign) = h.active(alpha) {
                q[h.primitive] = -sign * h.slope * of_e;
                q[h.primitive + 1] = (alpha - sign * h.angle) * of_e;
            }
        }
        for (sum, &w) in self.sums.iter_mut().zip(weights) {
            for (s, &c) in sum.iter_mut().zip(q.iter()) {
                *s += w * c;
            }
        }
    }

    /// The reported unknowns' derivative parts: `Σ_q sum_jq (q - Re q)`, scalars with no
    /// value.
    pub(super) fn derivatives(&self) -> [T; REPORTED] {
        let deltas: Vec<T> = self
            .primitives
            .iter()
            .map(|&q| q - constant::<T>(q.re()))
            .collect();
        self.sums.each_ref().map(|sum| {
            sum.iter()
                .zip(&deltas)
                .filter(|(s, _)| **s != 0.0)
                .fold(constant::<T>(0.0), |acc, (&s, &d)| acc + d * s)
        })
    }
}
