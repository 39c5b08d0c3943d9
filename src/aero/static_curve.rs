//! The static force curve, a sum of hinges, and its Fourier integrals.
//!
//! Thesis eq 3.6 and 3.32 with the symmetric curve of Appendix D:
//! `C(α) = a0 α - ΔC(α)`, where the stall deviation is
//! `ΔC = b1 (α - α1)` above the stall angle `α1`, `ΔC = b1 (α + α1)` below the second stall
//! angle `-α1`, and zero between them. A real post-stall polar bends more than once (the
//! lift of a NACA 0012 drops at stall, then levels off): up to [`MAX_HINGES`] `- 1` further
//! hinges `b_j (α - α_j)⁺` (and `b_j (α + α_j)⁻` below `-α_j`) add to the deviation. Each
//! hinge's Fourier integrals over a sinusoidal motion have the closed form of D.6-D.8, so the
//! deviation's harmonics stay exact (and generic over dual numbers) whatever the number of
//! hinges. A cambered airfoil's curve does not pass through the origin: the constant
//! `C_Z0` (the coefficient at zero angle: `-a0 α_L0` for a lift with zero-lift angle `α_L0`,
//! `C_M0` for the moment) adds to the linear part, `C(α) = C_Z0 + a0 α - ΔC(α)`; its
//! harmonics are the constant itself. The thesis's curve is the one with no further hinge and
//! `C_Z0 = 0`.
//!
//! The negative side mirrors the positive one unless the curve has a negative stall of its
//! own ([`StaticCurve::negative_stall`]: a cambered airfoil stalls at different angles and
//! slopes below zero lift): then the deviation below zero is `Σ b⁻_j (α - α⁻_j)⁻`, with
//! negative break angles `α⁻_j` and slopes `b⁻_j` of its own, and each of those hinges has the
//! same closed form.

use super::scalar::{constant, Scalar};
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_2, PI};

/// Most hinges a static curve has (the stall angle's and three more).
pub const MAX_HINGES: usize = 4;

/// A further break point of the static curve: the deviation gains `slope (α - angle)` above
/// `angle` (and `slope (α + angle)` below `-angle`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Hinge<T = f64> {
    /// Break angle `α_j`, radians.
    pub angle_rad: T,
    /// Change of the deviation's slope `b_j` there, per radian (0: no hinge).
    pub slope_per_rad: T,
}

/// No further hinge: the thesis's curve.
pub const NO_FURTHER_HINGES: [Hinge<f64>; MAX_HINGES - 1] = [Hinge {
    angle_rad: 0.0,
    slope_per_rad: 0.0,
}; MAX_HINGES - 1];

/// Static force curve of one coefficient (lift or moment), thesis eq 3.6, 3.32 and Appendix D.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StaticCurve<T = f64> {
    /// Slope `a0` of the linear (unstalled) curve, per radian (6.28 for lift, 0 for the
    /// quarter-chord moment in Table 2).
    pub slope_per_rad: T,
    /// Stall angle `α1`, radians; the curve is symmetric, with its second stall angle at `-α1`.
    pub stall_angle_rad: T,
    /// Slope `b1` of the stall deviation `ΔC = b1 (α - α1)`, per radian (Table 5: 8.30 lift,
    /// 0.40 moment).
    pub post_stall_slope_per_rad: T,
    /// Further hinges beyond the stall angle (slope 0: unused; [`NO_FURTHER_HINGES`] for the
    /// thesis's curve).
    pub further_hinges: [Hinge<T>; MAX_HINGES - 1],
    /// `C_Z0`, the linear part's value at zero angle of attack (camber): `-a0 α_L0` for lift,
    /// `C_M0` for the quarter-chord moment; 0 for the thesis's symmetric NACA 0012.
    pub zero_angle_coefficient: T,
    /// The negative stall's own hinges, when it does not mirror the positive one: break
    /// angles `α⁻_j` (radians, negative) and slopes `b⁻_j` (per radian; 0: unused), each adding
    /// `b⁻_j (α - α⁻_j)` to the deviation below `α⁻_j`. `None`: the hinges at `-α_j` with the
    /// slopes `b_j` (the thesis's symmetric curve).
    pub negative_stall: Option<[Hinge<T>; MAX_HINGES]>,
}

/// Fourier components of the stall deviation `ΔC(α0 + αv sin φ)` in the phase `φ` of the
/// angle of attack (eq 3.37): `ΔC = mean + s1 sin φ + c2 cos 2φ`. A single-valued function of
/// `α` has no `cos φ` or `sin 2φ` part.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StallDeviation<T = f64> {
    /// `ΔC_0`, the cycle mean of the deviation (eq D.6).
    pub mean: T,
    /// `ΔC_S1`, coefficient of `sin φ` (eq D.7).
    pub s1: T,
    /// `ΔC_C2`, coefficient of `cos 2φ` (eq D.8, with the `cos 3φ1` correction of docs/ERRATA.md).
    pub c2: T,
}

impl StaticCurve<f64> {
    /// The same curve in another scalar type (constants with zero derivative).
    pub fn to_scalar<T: Scalar>(&self) -> StaticCurve<T> {
        StaticCurve {
            slope_per_rad: constant(self.slope_per_rad),
            stall_angle_rad: constant(self.stall_angle_rad),
            post_stall_slope_per_rad: constant(self.post_stall_slope_per_rad),
            further_hinges: self.further_hinges.map(|h| Hinge {
                angle_rad: constant(h.angle_rad),
                slope_per_rad: constant(h.slope_per_rad),
            }),
            zero_angle_coefficient: constant(self.zero_angle_coefficient),
            negative_stall: self.negative_stall.map(|side| {
                side.map(|h| Hinge {
                    angle_rad: constant(h.angle_rad),
                    slope_per_rad: constant(h.slope_per_rad),
                })
            }),
        }
    }

    /// The thesis's curve: one break point at `±α1`.
    pub fn single_break(
        slope_per_rad: f64,
        stall_angle_rad: f64,
        post_stall_slope_per_rad: f64,
    ) -> Self {
        Self {
            slope_per_rad,
            stall_angle_rad,
            post_stall_slope_per_rad,
            further_hinges: NO_FURTHER_HINGES,
            zero_angle_coefficient: 0.0,
            negative_stall: None,
        }
    }

    /// The zero-lift angle `α_L0 = -C_Z0 / a0` of a lift curve, radians (0 for a curve with
    /// no slope).
    pub fn zero_lift_angle_rad(&self) -> f64 {
        if self.slope_per_rad == 0.0 {
            0.0
        } else {
            -self.zero_angle_coefficient / self.slope_per_rad
        }
    }

    /// Every hinge in use as `(angle, slope)`, the stall angle's first.
    pub fn hinges(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        std::iter::once((self.stall_angle_rad, self.post_stall_slope_per_rad)).chain(
            self.further_hinges
                .iter()
                .filter(|h| h.slope_per_rad != 0.0)
                .map(|h| (h.angle_rad, h.slope_per_rad)),
        )
    }

    /// Every hinge of the negative side in use as `(angle, slope)`, angles negative: the
    /// mirror of [`Self::hinges`] unless the curve has a negative stall of its own.
    pub fn negative_hinges(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        let mirror = self
            .negative_stall
            .is_none()
            .then(|| self.hinges().map(|(a, b)| (-a, b)))
            .into_iter()
            .flatten();
        let own = self
            .negative_stall
            .iter()
            .flatten()
            .filter(|h| h.slope_per_rad != 0.0)
            .map(|h| (h.angle_rad, h.slope_per_rad));
        mirror.chain(own)
    }

    /// Number of hinges in use (1 for the thesis's curve).
    pub fn hinge_count(&self) -> usize {
        1 + self
            .further_hinges
            .iter()
            .filter(|h| h.slope_per_rad != 0.0)
            .count()
    }

    /// The stall deviation `ΔC(α)` at angle `alpha_rad` (in any scalar type: a dual number
    /// carries the derivative `dΔC/dα` of the side of each break point it is on).
    pub fn deviation<T: Scalar>(&self, alpha_rad: T) -> T {
        // At most one side's hinges are passed at any angle (the break angles of the positive
        // side are positive, the negative side's negative).
        let upper: T = self
            .hinges()
            .filter(|(a, _)| alpha_rad > *a)
            .map(|(a, b)| (alpha_rad - a) * b)
            .sum();
        let lower: T = self
            .negative_hinges()
            .filter(|(a, _)| alpha_rad < *a)
            .map(|(a, b)| (alpha_rad - a) * b)
            .sum();
        upper + lower
    }

    /// The slope `dΔC/dα` at `alpha_rad`: the sum of the slopes of the hinges passed.
    pub fn deviation_slope(&self, alpha_rad: f64) -> f64 {
        let upper: f64 = self
            .hinges()
            .filter(|(a, _)| alpha_rad > *a)
            .map(|(_, b)| b)
            .sum();
        let lower: f64 = self
            .negative_hinges()
            .filter(|(a, _)| alpha_rad < *a)
            .map(|(_, b)| b)
            .sum();
        upper + lower
    }

    /// The static coefficient `C(α) = C_Z0 + a0 α - ΔC(α)` (eq 3.6 with camber).
    pub fn value(&self, alpha_rad: f64) -> f64 {
        self.zero_angle_coefficient + self.slope_per_rad * alpha_rad - self.deviation(alpha_rad)
    }
}

/// The limit of integration `φ1` of eqs 3.44-3.45 for a break point at `break_angle`:
/// `asin δ` with `δ = (α_break - α0) / αv`, clamped to `±π/2` outside `[-1, 1]`.
/// Written without dividing by `αv` when the amplitude is zero (the static limit), where the
/// clamp follows the sign of `α_break - α0`. Returns `(φ1, sin φ1, cos φ1)`.
fn integration_limit<T: Scalar>(break_angle: T, alpha0: T, alphav: T) -> (T, T, T) {
    let gap = break_angle - alpha0;
    let end = |up: bool| {
        let sign = if up { 1.0 } else { -1.0 };
        (constant(sign * FRAC_PI_2), constant(sign), constant(0.0))
    };
    if alphav.re() <= 0.0 {
        return end(gap.re() >= 0.0);
    }
    let delta = gap / alphav;
    if delta.re() >= 1.0 {
        end(true)
    } else if delta.re() <= -1.0 {
        end(false)
    } else {
        // |p| < π/2: cos p is the positive root.
        (delta.asin(), delta, (-(delta * delta) + 1.0).sqrt())
    }
}

impl<T: Scalar> StaticCurve<T> {
    /// The stall deviation `ΔC(α)` and its slope `dΔC/dα` at `alpha_rad`, with the curve's
    /// own parameters in the scalar type (a dual number then carries the derivatives in the
    /// break angles and slopes too). Hinges of slope exactly 0 are not in use.
    pub fn deviation_with_slope(&self, alpha_rad: T) -> (T, T) {
        let zero = constant::<T>(0.0);
        let (mut value, mut slope) = (zero, zero);
        let mirrored = self.negative_stall.is_none();
        let mut add = |a: T, b: T| {
            if alpha_rad.re() > a.re() {
                value += (alpha_rad - a) * b;
                slope += b;
            } else if mirrored && alpha_rad.re() < -a.re() {
                value += (alpha_rad + a) * b;
                slope += b;
            }
        };
        add(self.stall_angle_rad, self.post_stall_slope_per_rad);
        for h in &self.further_hinges {
            if h.slope_per_rad.re() != 0.0 {
                add(h.angle_rad, h.slope_per_rad);
            }
        }
        for h in self.negative_stall.iter().flatten() {
            if h.slope_per_rad.re() != 0.0 && alpha_rad.re() < h.angle_rad.re() {
                value += (alpha_rad - h.angle_rad) * h.slope_per_rad;
                slope += h.slope_per_rad;
            }
        }
        (value, slope)
    }

    /// The curve's values (the real parts, without derivatives).
    pub fn values(&self) -> StaticCurve<f64> {
        let hinge = |h: &Hinge<T>| Hinge {
            angle_rad: h.angle_rad.re(),
            slope_per_rad: h.slope_per_rad.re(),
        };
        StaticCurve {
            slope_per_rad: self.slope_per_rad.re(),
            stall_angle_rad: self.stall_angle_rad.re(),
            post_stall_slope_per_rad: self.post_stall_slope_per_rad.re(),
            further_hinges: std::array::from_fn(|j| hinge(&self.further_hinges[j])),
            zero_angle_coefficient: self.zero_angle_coefficient.re(),
            negative_stall: self
                .negative_stall
                .as_ref()
                .map(|side| std::array::from_fn(|j| hinge(&side[j]))),
        }
    }

    /// Every break angle in use, signed: each positive one (the stall angle's first) followed
    /// by its mirror, or, with a negative stall of its own, the positive ones and then the
    /// negative side's.
    pub fn break_angles(&self) -> Vec<T> {
        let upper = std::iter::once(self.stall_angle_rad).chain(
            self.further_hinges
                .iter()
                .filter(|h| h.slope_per_rad.re() != 0.0)
                .map(|h| h.angle_rad),
        );
        match &self.negative_stall {
            None => upper.flat_map(|a| [a, -a]).collect(),
            Some(side) => upper
                .chain(
                    side.iter()
                        .filter(|h| h.slope_per_rad.re() != 0.0)
                        .map(|h| h.angle_rad),
                )
                .collect(),
        }
    }

    /// Closed-form Fourier components of the stall deviation for the motion
    /// `α = α0 + αv sin φ` (radians), eqs D.6-D.10 with the `cos 3φ1` reading of eq 3.43.
    ///
    /// Each bracket is written multiplied through by `αv`, so that `αv = 0` gives the static
    /// limit (`mean = ΔC(α0)`, no oscillating part) instead of dividing by zero in eq 3.46.
    /// `alphav_rad` must be non-negative.
    pub fn deviation_harmonics(&self, alpha0_rad: T, alphav_rad: T) -> StallDeviation<T> {
        let Some(side) = &self.negative_stall else {
            let mut d = hinge_harmonics(
                self.stall_angle_rad,
                self.post_stall_slope_per_rad,
                alpha0_rad,
                alphav_rad,
            );
            for h in &self.further_hinges {
                // An unused hinge (slope exactly 0) adds nothing; a fit frees only hinges in
                // use.
                if h.slope_per_rad.re() != 0.0 {
                    let e = hinge_harmonics(h.angle_rad, h.slope_per_rad, alpha0_rad, alphav_rad);
                    d.add(e);
                }
            }
            return d;
        };
        let mut d = side_harmonics(
            self.stall_angle_rad,
            self.post_stall_slope_per_rad / PI,
            alpha0_rad,
            alphav_rad,
            true,
        );
        let upper = self.further_hinges.iter().map(|h| (h, true));
        for (h, is_upper) in upper.chain(side.iter().map(|h| (h, false))) {
            if h.slope_per_rad.re() != 0.0 {
                let (a, b_pi) = (h.angle_rad, h.slope_per_rad / PI);
                d.add(side_harmonics(a, b_pi, alpha0_rad, alphav_rad, is_upper));
            }
        }
        d
    }
}

impl<T: Scalar> StallDeviation<T> {
    /// Adds another deviation's components (the deviation of a sum of hinges).
    fn add(&mut self, other: StallDeviation<T>) {
        self.mean += other.mean;
        self.s1 += other.s1;
        self.c2 += other.c2;
    }
}

/// `cos 3p` from `sin p` and `cos p`: `cos p (1 - 4 sin² p)`.
fn cos3<T: Scalar>(s: T, c: T) -> T {
    c * (-(s * s) * 4.0 + 1.0)
}

/// The Fourier components of one side's hinge over `α = α0 + αv sin φ`, with `b_pi = b / π`
/// (eqs D.6-D.8): upper, `b (α - a)⁺`, stalled for `φ` in `(φ1, π - φ1)`; lower, `b (α - a)⁻`
/// (`a` negative), stalled for `φ` in `(-π - φ1, φ1)`.
fn side_harmonics<T: Scalar>(
    a: T,
    b_pi: T,
    alpha0_rad: T,
    alphav_rad: T,
    upper: bool,
) -> StallDeviation<T> {
    let (a0, av) = (alpha0_rad, alphav_rad);
    let (p, sp, cp) = integration_limit(a, a0, av);
    let arc = if upper { p - FRAC_PI_2 } else { p + FRAC_PI_2 };
    let d = StallDeviation {
        mean: b_pi * ((a - a0) * arc + av * cp),
        s1: b_pi * av * (-arc - sp * cp),
        c2: b_pi * av * (-cp * 0.5 - cos3(sp, cp) / 6.0),
    };
    if upper {
        d
    } else {
        StallDeviation {
            mean: -d.mean,
            s1: -d.s1,
            c2: -d.c2,
        }
    }
}

/// The Fourier components of one symmetric hinge `b (α - a)⁺ + b (α + a)⁻` over the motion
/// `α = α0 + αv sin φ` (eqs D.6-D.10 with the `cos 3φ1` reading of eq 3.43): its upper side
/// at `a` and its lower side at `-a`.
fn hinge_harmonics<T: Scalar>(a1: T, b1: T, alpha0_rad: T, alphav_rad: T) -> StallDeviation<T> {
    let b1_pi = b1 / PI;
    let mut d = side_harmonics(a1, b1_pi, alpha0_rad, alphav_rad, true);
    d.add(side_harmonics(-a1, b1_pi, alpha0_rad, alphav_rad, false));
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Fourier components (mean, sin φ, cos 2φ) of `ΔC(α0 + αv sin φ)` by quadrature of
    /// eqs 3.38-3.40 over the whole period, split at the kinks of the static curve so each
    /// piece is smooth. The kinks are found by bisection, not by `asin`.
    fn quadrature(curve: &StaticCurve, a0: f64, av: f64) -> [f64; 3] {
        let alpha = |phi: f64| a0 + av * phi.sin();
        let mut cuts = vec![-FRAC_PI_2, FRAC_PI_2, 1.5 * PI];
        let kinks: Vec<f64> = curve.break_angles();
        for target in kinks {
            // α(φ) is monotone on [-π/2, π/2] and on [π/2, 3π/2].
            for (lo, hi) in [(-FRAC_PI_2, FRAC_PI_2), (FRAC_PI_2, 1.5 * PI)] {
                let (fl, fh) = (alpha(lo) - target, alpha(hi) - target);
                if fl * fh < 0.0 {
                    let (mut l, mut h) = (lo, hi);
                    for _ in 0..200 {
                        let m = 0.5 * (l + h);
                        if (alpha(m) - target) * fl > 0.0 {
                            l = m
                        } else {
                            h = m
                        }
                    }
                    cuts.push(0.5 * (l + h));
                }
            }
        }
        cuts.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let gl = crate::numeric::gauss_legendre(20);
        let mut acc = [0.0; 3];
        for w in cuts.windows(2) {
            let (l, h) = (w[0], w[1]);
            for &(x, wt) in &gl {
                let phi = 0.5 * (h - l) * x + 0.5 * (h + l);
                let d = curve.deviation(alpha(phi)) * wt * 0.5 * (h - l);
                acc[0] += d / (2.0 * PI);
                acc[1] += d * phi.sin() / PI;
                acc[2] += d * (2.0 * phi).cos() / PI;
            }
        }
        acc
    }

    #[test]
    fn closed_form_matches_quadrature() {
        // Oracle: numerical quadrature of eqs 3.38-3.40 (tolerance 1e-10, issue 2).
        let one = StaticCurve::single_break(6.28, 10f64.to_radians(), 8.3);
        // A NACA 0012-like polar: a sharp drop at 12 deg, a partial recovery at 16 deg,
        // levelling at 22 deg (hinge slopes of both signs).
        let mut three = StaticCurve::single_break(6.28, 12f64.to_radians(), 20.0);
        three.further_hinges[0] = Hinge {
            angle_rad: 16f64.to_radians(),
            slope_per_rad: -14.0,
        };
        three.further_hinges[1] = Hinge {
            angle_rad: 22f64.to_radians(),
            slope_per_rad: -4.0,
        };
        // A cambered airfoil's curve: its negative stall of its own, earlier and softer
        // (-8 deg, slope 5) with a second break at -15 deg.
        let mut cambered = three;
        cambered.zero_angle_coefficient = 0.2;
        cambered.negative_stall = Some([
            Hinge {
                angle_rad: (-8f64).to_radians(),
                slope_per_rad: 5.0,
            },
            Hinge {
                angle_rad: (-15f64).to_radians(),
                slope_per_rad: -3.0,
            },
            Hinge {
                angle_rad: 0.0,
                slope_per_rad: 0.0,
            },
            Hinge {
                angle_rad: 0.0,
                slope_per_rad: 0.0,
            },
        ]);
        for curve in [one, three, cambered] {
            let mut worst: f64 = 0.0;
            for i in 0..=40 {
                for j in 0..=30 {
                    // α0 from -30 to 30 deg, αv from 0.01 to 45 deg: unstalled, one stall angle,
                    // both stall angles, and fully stalled oscillations.
                    let a0 = (-30.0 + 1.5 * i as f64).to_radians();
                    let av = (0.01 + 1.5 * j as f64).to_radians();
                    let d = curve.deviation_harmonics(a0, av);
                    let q = quadrature(&curve, a0, av);
                    for (x, y) in [d.mean, d.s1, d.c2].iter().zip(q) {
                        worst = worst.max((x - y).abs());
                    }
                }
            }
            assert!(
                worst < 1e-10,
                "largest closed-form/quadrature gap {worst:e}"
            );
        }
    }

    #[test]
    fn a_negative_stall_of_its_own_is_its_own_and_a_mirror_is_the_symmetric_curve() {
        // Pointwise: below the negative break angles the deviation follows the negative
        // side's hinges; above zero it is the positive side's. A negative side written out
        // as the mirror gives the symmetric curve's harmonics to rounding.
        let mut curve = StaticCurve::single_break(6.28, 12f64.to_radians(), 9.0);
        curve.further_hinges[0] = Hinge {
            angle_rad: 18f64.to_radians(),
            slope_per_rad: -4.0,
        };
        let mut mirror = curve;
        let mut side = [Hinge {
            angle_rad: 0.0,
            slope_per_rad: 0.0,
        }; MAX_HINGES];
        for (h, (a, b)) in side.iter_mut().zip(curve.hinges()) {
            *h = Hinge {
                angle_rad: -a,
                slope_per_rad: b,
            };
        }
        mirror.negative_stall = Some(side);
        for i in 0..=30 {
            for j in 0..=20 {
                let a0 = (-25.0 + 1.7 * i as f64).to_radians();
                let av = (0.5 + 1.3 * j as f64).to_radians();
                let (d, m) = (
                    curve.deviation_harmonics(a0, av),
                    mirror.deviation_harmonics(a0, av),
                );
                for (x, y) in [(d.mean, m.mean), (d.s1, m.s1), (d.c2, m.c2)] {
                    assert!((x - y).abs() < 1e-13, "{x} vs {y} at {a0} {av}");
                }
            }
        }
        let mut own = curve;
        own.negative_stall = Some([
            Hinge {
                angle_rad: (-7f64).to_radians(),
                slope_per_rad: 4.0,
            },
            side[1],
            side[2],
            side[3],
        ]);
        // At -10 deg only the -7 deg hinge is passed: b⁻ (α - α⁻) = 4 (-3 deg).
        let alpha = (-10f64).to_radians();
        assert!((own.deviation(alpha) - 4.0 * (-3f64).to_radians()).abs() < 1e-15);
        assert!((own.deviation_slope(alpha) - 4.0).abs() < 1e-15);
        assert!(curve.deviation(alpha).abs() < 1e-15);
        // Above zero the positive side is unchanged.
        let alpha = 20f64.to_radians();
        assert!((own.deviation(alpha) - curve.deviation(alpha)).abs() < 1e-15);
        // The generic value and slope agree with the f64 ones on both sides.
        for deg in [-30.0, -16.0, -9.0, -3.0, 5.0, 14.0, 25.0] {
            let a: f64 = f64::to_radians(deg);
            let (v, sl) = own.deviation_with_slope(a);
            assert!((v - own.deviation(a)).abs() < 1e-15);
            assert!((sl - own.deviation_slope(a)).abs() < 1e-15);
        }
        assert_eq!(own.break_angles().len(), 4);
    }

    #[test]
    fn zero_amplitude_is_the_static_limit() {
        // αv → 0: the mean tends to ΔC(α0) and the oscillating parts vanish (eq 3.32).
        let curve = StaticCurve::single_break(6.28, 0.2, 8.3);
        for a0 in [-0.5, -0.1, 0.0, 0.15, 0.2, 0.35] {
            let d = curve.deviation_harmonics(a0, 0.0);
            assert!((d.mean - curve.deviation(a0)).abs() < 1e-14);
            assert!(d.s1.abs() < 1e-15 && d.c2.abs() < 1e-15);
            let tiny = curve.deviation_harmonics(a0, 1e-9);
            assert!((tiny.mean - d.mean).abs() < 1e-8);
        }
    }
}
