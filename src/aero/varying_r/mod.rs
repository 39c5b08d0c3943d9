//! The stall part with the r-coefficients at the instantaneous deviation, by Hill's method.
//!
//! The thesis's harmonic balance (eqs 3.47-3.62, Appendix B) evaluates `r1, r2, r3` of eq 3.4
//! at the cycle-mean deviation `ΔC0`: over one cycle the stall equation is then linear with
//! constant coefficients, and the mean of its response is `-ΔC0` at every reduced frequency.
//! The ONERA model as Tran and Petot wrote it evaluates them at the instantaneous deviation
//! `ΔC(α(τ))` ([`RMode::Instantaneous`]): the stall part lags by different amounts where the
//! flow is attached and where it is separated, and its mean depends on `k` (measured loops'
//! mean lift does:
//! on the Glasgow NACA 0012 runs at 19.5 ± 10 deg it is 0.94 at `k = 0.01` and 1.31 at
//! `k = 0.15`).
//!
//! For a prescribed motion `α = α0 + αv sin φ`, `φ = kτ`, the equation
//! `C̈ + r1(φ) Ċ + r2(φ) C = -r2(φ) ΔC(φ) - r3(φ) ΔĊ(φ)` is linear with periodic
//! coefficients. Its periodic response is approximated in the span of the first
//! [`HARMONICS`] harmonics by Galerkin projection (Hill's method, e.g. Nayfeh & Mook,
//! *Nonlinear Oscillations*, 1979, §5.3): with complex Fourier coefficients `û_n` of `C` and
//! `ρ1_m, ρ2_m` of
//! `r1, r2`, for every `m` in `-N..=N`,
//!
//! `-m² k² û_m + Σ_n (ρ2_{m-n} + i n k ρ1_{m-n}) û_n = f̂_m`,
//!
//! where `f` is the right-hand side. The Fourier coefficients come from Gauss-Legendre
//! quadrature on the arcs between the phases where `α` crosses a break angle (the integrands
//! are smooth on each arc), so they are differentiable in every parameter: the fit's
//! dual-number Jacobian stays exact. With constant r the system decouples into the
//! closed form of [`super::stall_response_in_alpha_phase`] (a test checks the two agree).
//!
//! Hill's system is solved in plain numbers; the derivatives come from its adjoint (the
//! implicit function theorem on the Galerkin residual, see `hill`), and the residual's
//! derivatives at the nodes in closed form ([`sensitivity`]): every parameter reaches the
//! integrand through the r-parabolas' coefficients, the motion and the hinges the angle is
//! past, so the nodes are summed in plain numbers, one sum for each of those primitives and
//! reported harmonic, and the dual numbers enter once per primitive (where a dual solve
//! summed each node into all `5N + 3` Fourier coefficients of `r1`, `r2` and the forcing and
//! then eliminated in dual numbers, and then the adjoint summed each node's dual residual).

use super::coefficients::{RParabolas, RValues};
use super::scalar::{constant, Scalar};
use super::static_curve::StaticCurve;
use crate::numeric::gauss_legendre;
use crate::numeric::small_lu::DenseLu;
use crate::signal::HarmonicSet;
use sensitivity::Sensitivity;
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::sync::OnceLock;

mod sensitivity;

/// Where the r-coefficients of eq 3.4 are evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RMode {
    /// At the cycle-mean deviation `ΔC0`: the thesis's harmonic balance (eqs B.1-B.3). The
    /// time domain follows the mean with a slow filter, to verify the balance.
    #[default]
    Frozen,
    /// At the instantaneous deviation `ΔC(α(τ))`: Tran and Petot's form, whose mean load
    /// depends on the reduced frequency (see the module documentation).
    Instantaneous,
}

impl RMode {
    /// `frozen` or `instantaneous`.
    pub fn name(&self) -> &'static str {
        match self {
            RMode::Frozen => "frozen",
            RMode::Instantaneous => "instantaneous",
        }
    }
}

/// Harmonics `N` the periodic response is resolved in (the mean and the first two are
/// reported; the higher ones carry the coupling through the varying coefficients). The
/// response is continuously differentiable with a jump in its second derivative wherever
/// the angle crosses a break, so its harmonics decay like `n⁻³` and the reported ones
/// converge like `N⁻³`: at 8 they are within 1e-3 of 32 harmonics' values (5e-4 at the
/// lowest k, where the response follows the kinked deviation most closely; test), two
/// orders below the harmonic residuals of a fit to measured loops (0.02-0.07).
pub const HARMONICS: usize = 8;

/// Gauss-Legendre points on each arc of at most π/4 between break-angle crossings.
const POINTS_PER_ARC: usize = 10;

fn nodes() -> &'static [(f64, f64)] {
    static NODES: OnceLock<Vec<(f64, f64)>> = OnceLock::new();
    NODES.get_or_init(|| gauss_legendre(POINTS_PER_ARC))
}

/// A complex number in the scalar type (only what Hill's matrix needs).
#[derive(Clone, Copy)]
struct Cx<T> {
    re: T,
    im: T,
}

impl<T: Scalar> Cx<T> {
    fn conj(self) -> Self {
        Self {
            re: self.re,
            im: -self.im,
        }
    }
}

/// The crossings of the break angles (`±α_j`, or the negative stall's own) of `curve` by `α0 + αv sin φ`: each as the break
/// angle crossed and the phase in `[-π/2, 3π/2]` (the phase carries the derivatives in `α0`,
/// `αv` and the break angle).
fn crossings<T: Scalar>(curve: &StaticCurve<T>, alpha0: T, alphav: T) -> Vec<(T, T)> {
    let mut out = Vec::new();
    if alphav.re() > 0.0 {
        for target in curve.break_angles() {
            let delta = (target - alpha0) / alphav;
            if delta.re().abs() < 1.0 {
                let up = delta.asin();
                out.push((target, up));
                out.push((target, constant::<T>(PI) - up));
            }
        }
    }
    out
}

/// The phases in `[-π/2, 3π/2]` that cut the cycle into arcs on which the deviation and
/// the r-coefficients are smooth: the turning points, equal steps (of at most π/4, shorter
/// for more harmonics: the integrands then oscillate faster), and `crossings`.
fn arc_cuts(crossings: &[f64], harmonics: usize) -> Vec<f64> {
    let mut cuts: Vec<f64> = equal_cuts(harmonics)
        .chain(crossings.iter().copied())
        .collect();
    cuts.sort_by(f64::total_cmp);
    cuts
}

/// A quadrature node: the sine and cosine of its phase, and its weight over 2π.
type Node = ((f64, f64), f64);

/// The quadrature nodes of the arc `[lo, hi]`.
fn arc_nodes(lo: f64, hi: f64) -> impl Iterator<Item = Node> {
    let (half, mid) = (0.5 * (hi - lo), 0.5 * (hi + lo));
    nodes()
        .iter()
        .map(move |&(x, wt)| ((mid + half * x).sin_cos(), half * wt / TAU))
}

/// The equal steps' cuts of [`arc_cuts`] for `harmonics`.
fn equal_cuts(harmonics: usize) -> impl Iterator<Item = f64> {
    let arcs = 8 * harmonics.div_ceil(8).max(1);
    (0..=arcs).map(move |j| -FRAC_PI_2 + TAU * j as f64 / arcs as f64)
}

/// The nodes of `[lo, hi]` when it is one of the equal steps of [`HARMONICS`] uncut by a
/// crossing: the same every call, so computed once (the cuts are the same computed numbers,
/// so they compare exactly).
fn uncut_arc(lo: f64, hi: f64, harmonics: usize) -> Option<&'static [Node]> {
    static ARCS: OnceLock<Vec<(f64, f64, Vec<Node>)>> = OnceLock::new();
    if harmonics != HARMONICS {
        return None;
    }
    let arcs = ARCS.get_or_init(|| {
        let cuts: Vec<f64> = equal_cuts(HARMONICS).collect();
        cuts.windows(2)
            .map(|w| (w[0], w[1], arc_nodes(w[0], w[1]).collect()))
            .collect()
    });
    arcs.iter()
        .find(|(a, b, _)| a.to_bits() == lo.to_bits() && b.to_bits() == hi.to_bits())
        .map(|(_, _, n)| n.as_slice())
}

/// Periodic stall response `C_Z2` of one force in the phase `φ` of the angle of attack
/// `α = α0 + αv sin φ` (radians) at reduced frequency `k > 0`, with `r1, r2, r3` from
/// `parabolas` at the instantaneous deviation of `r_curve` (the force's own curve, or the
/// lift's when the moment takes the lift's r values), and the deviation of `curve` as the
/// forcing. Returns `None` when Hill's matrix is singular (an r2 that vanishes over the
/// whole cycle).
pub fn stall_response_varying_r<T: Scalar>(
    curve: &StaticCurve<T>,
    r_curve: &StaticCurve<T>,
    parabolas: &RParabolas<T>,
    alpha0_rad: T,
    alphav_rad: T,
    k: T,
) -> Option<HarmonicSet<T>> {
    let motion = [alpha0_rad, alphav_rad, k];
    let [response] = hill([curve], r_curve, parabolas, motion, HARMONICS)?;
    Some(response)
}

/// The stall responses of two forces whose r values are read on the same curve with the same
/// parabolas (lift and moment when the moment takes the lift's r values, `r_curve` then the
/// lift's): [`stall_response_varying_r`] of each, with the one Hill matrix they share built
/// and factored once. The cycle is cut at the crossings of both forces' breaks, so where the
/// curves break at different angles each response is that of a finer quadrature.
pub fn stall_responses_varying_r_shared<T: Scalar>(
    curves: [&StaticCurve<T>; 2],
    r_curve: &StaticCurve<T>,
    parabolas: &RParabolas<T>,
    alpha0_rad: T,
    alphav_rad: T,
    k: T,
) -> Option<[HarmonicSet<T>; 2]> {
    let motion = [alpha0_rad, alphav_rad, k];
    hill(curves, r_curve, parabolas, motion, HARMONICS)
}

/// Hill's method with `harmonics` harmonics, at least 2, for the forcings of `curves` with r
/// read on `r_curve` (see [`stall_response_varying_r`]); `motion` is `[α0, αv, k]`.
fn hill<T: Scalar, const F: usize>(
    curves: [&StaticCurve<T>; F],
    r_curve: &StaticCurve<T>,
    parabolas: &RParabolas<T>,
    motion: [T; 3],
    harmonics: usize,
) -> Option<[HarmonicSet<T>; F]> {
    let n_max = harmonics.max(2);
    let [a0, av, k] = motion;
    // The integrands are smooth on each arc, so the nodes are plain numbers; where an
    // integrand jumps at a crossing, the crossing's motion adds the Leibniz term below.
    let same = curves.map(|c| std::ptr::eq(c, r_curve));
    let own_crossings = curves.map(|c| crossings(c, a0, av));
    let mut all: Vec<f64> = own_crossings
        .iter()
        .flatten()
        .map(|(_, p)| p.re())
        .collect();
    if !same.contains(&true) {
        all.extend(crossings(r_curve, a0, av).iter().map(|(_, p)| p.re()));
    }
    let cuts = arc_cuts(&all, n_max);
    let mut nodes: Vec<Node> = Vec::with_capacity(POINTS_PER_ARC * cuts.len());
    for w in cuts.windows(2).filter(|w| w[1] > w[0]) {
        match uncut_arc(w[0], w[1], n_max) {
            Some(cached) => nodes.extend_from_slice(cached),
            None => nodes.extend(arc_nodes(w[0], w[1])),
        }
    }
    // Hill's system in plain numbers, from the values of the curves and parabolas.
    let plain = Integrands {
        curves: curves.map(|c| c.values()),
        same,
        r_curve: r_curve.values(),
        parabolas: parabolas.values(),
        alpha0_rad: a0.re(),
        alphav_rad: av.re(),
        k: k.re(),
    };
    let system = HillSystem::new(&nodes, &plain, n_max, T::NDERIV > 0)?;
    if T::NDERIV == 0 {
        return Some(std::array::from_fn(|i| {
            harmonics_of(|j| constant(system.solutions[i][j]))
        }));
    }
    // The derivatives by the implicit function theorem: with the Galerkin residual
    // R(x, θ) = A(θ) x - b(θ) and λ_j the rows of A⁻¹ of the reported unknowns (Aᵀ λ_j = e_j),
    // dx_j = -λ_j · ∂R/∂θ. At the solution's nodes ∂R_m/∂θ is the quadrature of
    // e^{-imφ} ∂h/∂θ with h = C̈ + r1 Ċ + r2 C - f (C the solution, fixed), so
    // dx_j = -Σ_p w_p ψ_j(φ_p) ∂h_p/∂θ with ψ_j(φ) = λ_j0 + Σ_m (λ_j,2m-1 cos mφ - λ_j,2m sin mφ),
    // and ∂h_p/∂θ in closed form (`sensitivity`): plain sums at the nodes.
    Some(std::array::from_fn(|i| {
        let curve = curves[i];
        let mut sensitivity =
            Sensitivity::new(curve, (!same[i]).then_some(r_curve), parabolas, motion);
        for &(sin_cos, weight) in &nodes {
            let (response, psi) = system.at(i, sin_cos);
            sensitivity.add_node(sin_cos, response, &psi.map(|p| -weight * p));
        }
        let mut derivative = sensitivity.derivatives();
        // r1 and r2 are continuous in φ; the forcing's rate term jumps where α crosses a
        // break of `curve` (its slope dΔC/dα changes there). Moving the crossing phase φc
        // moves the jump: d/dp ∫ f e^{-imφ} gains (f(φc⁻) - f(φc⁺)) e^{-imφc} dφc/dp / 2π,
        // and ∂R_m/∂p the opposite. The dual `φc - Re φc` carries dφc/dp with no value.
        for (target, phase) in &own_crossings[i] {
            let pc = phase.re();
            let at_crossing = pc.sin_cos();
            let ((_, _, r3), _) = plain.r_at(at_crossing.0);
            let step = 1e-9;
            let below = curve.deviation_with_slope(*target - step).1.re();
            let above = curve.deviation_with_slope(*target + step).1.re();
            let rising = at_crossing.1 > 0.0;
            let (slope_before, slope_after) = if rising {
                (below, above)
            } else {
                (above, below)
            };
            let jump = -(r3 * k.re() * av.re() * at_crossing.1) * (slope_before - slope_after);
            let moved = (*phase - pc) * (jump / TAU);
            for (d, p) in derivative.iter_mut().zip(system.at(i, at_crossing).1) {
                *d += moved * p;
            }
        }
        let x = &system.solutions[i];
        harmonics_of(|j| derivative[j] + x[j])
    }))
}

/// The reported unknowns: `x0 = û_0`, `x1, y1, x2, y2` (real and imaginary parts of `û_1`,
/// `û_2`).
const REPORTED: usize = 5;

/// `C = û_0 + Σ 2 Re(û_n e^{inφ}) = x0 + Σ (2 x_n cos nφ - 2 y_n sin nφ)` as a harmonic set,
/// from the reported unknowns.
fn harmonics_of<T: Scalar>(x: impl Fn(usize) -> T) -> HarmonicSet<T> {
    HarmonicSet {
        c0: x(0),
        s1: -x(2) * 2.0,
        c1: x(1) * 2.0,
        s2: -x(4) * 2.0,
        c2: x(3) * 2.0,
    }
}

/// What the integrands of Hill's system depend on, in plain numbers: the forcings' curves,
/// the curve the r-coefficients are evaluated on, and the motion.
struct Integrands<const F: usize> {
    curves: [StaticCurve; F],
    /// Whether each of `curves` is `r_curve` (its deviation is then the one r is read at).
    same: [bool; F],
    r_curve: StaticCurve,
    parabolas: RParabolas,
    alpha0_rad: f64,
    alphav_rad: f64,
    k: f64,
}

impl<const F: usize> Integrands<F> {
    /// `r1, r2, r3` at the phase of sine `s`, and the deviation and slope of `r_curve` there.
    fn r_at(&self, s: f64) -> ((f64, f64, f64), (f64, f64)) {
        let alpha = self.alpha0_rad + self.alphav_rad * s;
        let e = self.r_curve.deviation_with_slope(alpha);
        let RValues { r1, r2, r3 } = self.parabolas.evaluate(e.0);
        ((r1, r2, r3), e)
    }

    /// The forcing of curve `i` at the phase of sine and cosine `(s, c)`, with `r2, r3` and
    /// `r_curve`'s deviation and slope there.
    fn forcing(&self, i: usize, (s, c): (f64, f64), (r2, r3): (f64, f64), e: (f64, f64)) -> f64 {
        let (dev, slope) = if self.same[i] {
            e
        } else {
            self.curves[i].deviation_with_slope(self.alpha0_rad + self.alphav_rad * s)
        };
        // dΔC/dτ = k dΔC/dα αv cos φ.
        -(r2 * dev) - r3 * self.k * slope * self.alphav_rad * c
    }
}

/// Hill's system in plain numbers, solved for each forcing, with the adjoint rows of the
/// reported unknowns.
struct HillSystem {
    /// For each forcing: `x0`, then `(x_n, y_n)` for `n = 1..N`.
    solutions: Vec<Vec<f64>>,
    /// For each forcing, what [`HillSystem::at`] sums (none in plain numbers: no derivative
    /// needs it): the functions `ψ_0..ψ_4, C, dC/dφ, d²C/dφ²` (lanes) of the phase, each
    /// `v_0 + Σ_n (a_n cos nφ - b_n sin nφ)`: `v_0`, then `(a_n, b_n)` for `n = 1..N`.
    series: Vec<Vec<([f64; LANES_AT], [f64; LANES_AT])>>,
}

/// The functions [`HillSystem::at`] evaluates: the five `ψ_j`, then `C, dC/dφ, d²C/dφ²`.
const LANES_AT: usize = REPORTED + 3;

/// The most forcings one Hill matrix is solved for (lift and moment).
const MAX_FORCINGS: usize = 2;

/// The Fourier coefficients of Hill's system from the integrands at the quadrature nodes:
/// `ρ1_m, ρ2_m` (m = 0..2N) and each forcing's `f̂_m` (m = 0..N), `(1/2π) ∫ g e^{-imφ}`.
/// The nodes go in groups of `LANES`, each lane with its own sums: the recurrences of a group
/// are independent, so they run side by side instead of one node's waiting on its own
/// previous term.
#[allow(clippy::type_complexity)]
fn fourier_sums<const F: usize>(
    nodes: &[Node],
    integrands: &Integrands<F>,
    n_max: usize,
) -> (Vec<Cx<f64>>, Vec<Cx<f64>>, Vec<Vec<Cx<f64>>>) {
    const LANES: usize = 4;
    let terms = 2 * n_max + 1;
    // Per term m: Re and Im of ρ1, ρ2 and each f̂ (f̂ for m <= N only), lane by lane.
    let mut sums = vec![[[0.0; LANES]; 2 * (2 + MAX_FORCINGS)]; terms];
    for group in nodes.chunks(LANES) {
        let mut g = [[0.0; LANES]; 2 + MAX_FORCINGS];
        let (mut cos, mut sin) = ([1.0; LANES], [0.0; LANES]);
        for (q, &((s, c), w)) in group.iter().enumerate() {
            let ((r1, r2, r3), e) = integrands.r_at(s);
            (g[0][q], g[1][q]) = (r1 * w, r2 * w);
            for i in 0..F {
                g[2 + i][q] = integrands.forcing(i, (s, c), (r2, r3), e) * w;
            }
            (cos[q], sin[q]) = (c, s);
        }
        // e^{-imφ} by recurrence from e^{-iφ} = (c, -s); a lane past the group's end
        // has no weight.
        let (mut em_re, mut em_im) = ([1.0; LANES], [0.0; LANES]);
        for (m, sum) in sums.iter_mut().enumerate() {
            let parts = if m <= n_max { 2 + F } else { 2 };
            for (j, gj) in g.iter().enumerate().take(parts) {
                for q in 0..LANES {
                    sum[2 * j][q] += gj[q] * em_re[q];
                    sum[2 * j + 1][q] += gj[q] * em_im[q];
                }
            }
            for q in 0..LANES {
                let next_re = em_re[q] * cos[q] + em_im[q] * sin[q];
                em_im[q] = em_im[q] * cos[q] - em_re[q] * sin[q];
                em_re[q] = next_re;
            }
        }
    }
    let total = |m: usize, j: usize| Cx {
        re: sums[m][2 * j].iter().sum::<f64>(),
        im: sums[m][2 * j + 1].iter().sum::<f64>(),
    };
    let rho1: Vec<Cx<f64>> = (0..terms).map(|m| total(m, 0)).collect();
    let rho2: Vec<Cx<f64>> = (0..terms).map(|m| total(m, 1)).collect();
    let forcings: Vec<Vec<Cx<f64>>> = (0..F)
        .map(|i| (0..=n_max).map(|m| total(m, 2 + i)).collect())
        .collect();
    (rho1, rho2, forcings)
}

impl HillSystem {
    /// Builds and solves Hill's system from the integrands at the quadrature nodes (each the
    /// sine and cosine of its phase and its weight over 2π), once for each forcing. `None`
    /// when it is singular. `adjoint`: whether to compute the adjoint rows (only derivatives
    /// need them).
    fn new<const F: usize>(
        nodes: &[Node],
        integrands: &Integrands<F>,
        n_max: usize,
        adjoint: bool,
    ) -> Option<Self> {
        const { assert!(F >= 1 && F <= MAX_FORCINGS) };
        let (rho1, rho2, forcings) = fourier_sums(nodes, integrands, n_max);
        let (a, rhs) = hill_matrix(&rho1, &rho2, &forcings, integrands.k, n_max);
        let size = 2 * n_max + 1;
        let lu = DenseLu::new(a, size)?;
        let mut solutions = rhs;
        for solution in &mut solutions {
            lu.solve(solution);
        }
        let rows: Vec<Vec<f64>> = (0..if adjoint { REPORTED } else { 0 })
            .map(|j| {
                let mut row: Vec<f64> = (0..size).map(|i| f64::from(i == j)).collect();
                lu.solve_transpose(&mut row);
                row
            })
            .collect();
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if !(solutions.iter().all(|x| finite(x)) && rows.iter().all(|r| finite(r))) {
            return None;
        }
        // C = x0 + Σ 2 (x_n cos nφ - y_n sin nφ); dC/dφ = Σ (-2n y_n cos nφ - 2n x_n sin nφ);
        // d²C/dφ² = Σ -2n² (x_n cos nφ - y_n sin nφ).
        let series_of = |x: &[f64]| -> Vec<([f64; LANES_AT], [f64; LANES_AT])> {
            let mut v0 = [0.0; LANES_AT];
            for (v, row) in v0.iter_mut().zip(&rows) {
                *v = row[0];
            }
            v0[REPORTED] = x[0];
            std::iter::once((v0, [0.0; LANES_AT]))
                .chain((1..=n_max).map(|n| {
                    let (xn, yn, nf) = (x[2 * n - 1], x[2 * n], n as f64);
                    let (mut a, mut b) = ([0.0; LANES_AT], [0.0; LANES_AT]);
                    for (j, row) in rows.iter().enumerate() {
                        (a[j], b[j]) = (row[2 * n - 1], row[2 * n]);
                    }
                    let r = REPORTED;
                    (a[r], b[r]) = (2.0 * xn, 2.0 * yn);
                    (a[r + 1], b[r + 1]) = (-2.0 * nf * yn, 2.0 * nf * xn);
                    (a[r + 2], b[r + 2]) = (-2.0 * nf * nf * xn, -2.0 * nf * nf * yn);
                    (a, b)
                }))
                .collect()
        };
        let series = if adjoint {
            solutions.iter().map(|x| series_of(x)).collect()
        } else {
            Vec::new()
        };
        Some(Self { solutions, series })
    }

    /// At the phase `φ` (given by its sine and cosine): the response `C`, `dC/dφ` and `d²C/dφ²`, and
    /// `ψ_j(φ) = λ_j0 + Σ_m (λ_j,2m-1 cos mφ - λ_j,2m sin mφ)` for each reported unknown `j`
    /// (the weight of a change of the residual's integrand at `phi` in that unknown).
    fn at(&self, forcing: usize, (s1, c1): (f64, f64)) -> ((f64, f64, f64), [f64; REPORTED]) {
        let series = &self.series[forcing];
        let mut v = series[0].0;
        // cos nφ and sin nφ by recurrence from cos φ and sin φ.
        let (mut s, mut c) = (s1, c1);
        for (a, b) in &series[1..] {
            for q in 0..LANES_AT {
                v[q] += a[q] * c - b[q] * s;
            }
            (s, c) = (s * c1 + c * s1, c * c1 - s * s1);
        }
        let r = REPORTED;
        ((v[r], v[r + 1], v[r + 2]), std::array::from_fn(|j| v[j]))
    }
}

/// Hill's matrix `A` (row-major) and a right-hand side `b` for each forcing, from the Fourier
/// coefficients of `r1`, `r2` and the forcings (`m = 0..=N` each). Real unknowns: `x0 = û_0`, then `(x_n, y_n) = (Re û_n, Im û_n)`
/// for `n = 1..N`, at columns 0 and `(2n - 1, 2n)`. Equations: Re of row `m = 0`, then Re and
/// Im of rows `m = 1..N`.
fn hill_matrix(
    rho1: &[Cx<f64>],
    rho2: &[Cx<f64>],
    forcings: &[Vec<Cx<f64>>],
    k: f64,
    n_max: usize,
) -> (Vec<f64>, Vec<Vec<f64>>) {
    let coefficient = |rho: &[Cx<f64>], j: isize| {
        if j >= 0 {
            rho[j as usize]
        } else {
            rho[(-j) as usize].conj()
        }
    };
    let size = 2 * n_max + 1;
    let mut a = vec![0.0; size * size];
    let mut b = vec![vec![0.0; size]; forcings.len()];
    let row_of = |m: usize, imaginary: bool| {
        if m == 0 {
            0
        } else {
            2 * m - 1 + imaginary as usize
        }
    };
    let mut columns: Vec<(Cx<f64>, Cx<f64>)> = Vec::with_capacity(n_max);
    for m in 0..=n_max {
        let mi = m as isize;
        // Column of û_0: ρ2_m x0.
        let a00 = coefficient(rho2, mi);
        let cells = |n: usize| -> (Cx<f64>, Cx<f64>) {
            // Terms of û_n and of û_{-n} = conj(û_n): a û_n + b conj(û_n) with
            // a = ρ2_{m-n} + i n k ρ1_{m-n}, b = ρ2_{m+n} - i n k ρ1_{m+n}; this is
            // (a + b) x_n + i (a - b) y_n.
            let nk = k * n as f64;
            let (p2, p1) = (
                coefficient(rho2, mi - n as isize),
                coefficient(rho1, mi - n as isize),
            );
            let (q2, q1) = (
                coefficient(rho2, mi + n as isize),
                coefficient(rho1, mi + n as isize),
            );
            let aa = Cx {
                re: p2.re - nk * p1.im,
                im: p2.im + nk * p1.re,
            };
            let bb = Cx {
                re: q2.re + nk * q1.im,
                im: q2.im - nk * q1.re,
            };
            let x_col = Cx {
                re: aa.re + bb.re,
                im: aa.im + bb.im,
            };
            let y_col = Cx {
                re: -(aa.im - bb.im),
                im: aa.re - bb.re,
            };
            (x_col, y_col)
        };
        let parts: &[bool] = if m == 0 { &[false] } else { &[false, true] };
        columns.clear();
        columns.extend((1..=n_max).map(cells));
        for &imaginary in parts {
            let row = row_of(m, imaginary);
            let pick = |z: Cx<f64>| if imaginary { z.im } else { z.re };
            a[row * size] = pick(a00);
            for (n, &(x_col, y_col)) in (1..).zip(&columns) {
                a[row * size + 2 * n - 1] = pick(x_col);
                a[row * size + 2 * n] = pick(y_col);
            }
            if m > 0 {
                // û_m's own column: the row of its real (imaginary) part holds x_m (y_m).
                a[row * size + row] -= k * k * (m * m) as f64;
            }
            for (b, f) in b.iter_mut().zip(forcings) {
                b[row] = pick(f[m]);
            }
        }
    }
    (a, b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::{stall_response_in_alpha_phase, Hinge, R3Form};

    /// A NACA 0012-like lift curve: stall at 12.8 deg, recovery past 19.8 deg.
    fn two_hinge_curve() -> StaticCurve {
        let mut c = StaticCurve::single_break(6.28, 12.76f64.to_radians(), 11.0);
        c.further_hinges[0] = Hinge {
            angle_rad: 19.77f64.to_radians(),
            slope_per_rad: -7.24,
        };
        c
    }

    /// r-parabolas with strong dependence on the deviation (all three vary).
    fn varying() -> RParabolas {
        RParabolas {
            r3_form: R3Form::Absolute,
            r10: 0.28,
            r12: 0.15,
            r20: 0.14,
            r22: -0.03,
            r30: -0.033,
            r32: 0.05,
        }
    }

    /// The periodic response by direct integration of eq 3.4 in the phase φ (states C and
    /// dC/dφ), classical Runge-Kutta with steps that end on every break-angle crossing (the
    /// right-hand side is smooth inside each step), run until the transient has died, then
    /// projected on the harmonics by Gauss-Legendre quadrature of the last cycle's interpolant.
    fn integrated(curve: &StaticCurve, p: &RParabolas, a0: f64, av: f64, k: f64) -> [f64; 5] {
        let rhs = |phi: f64, y: [f64; 2]| {
            let alpha = a0 + av * phi.sin();
            let (dev, slope) = curve.deviation_with_slope(alpha);
            let r = p.evaluate(dev);
            // τ = φ / k: C̈ = k² C'', Ċ = k C'.
            let forcing = -r.r2 * dev - r.r3 * k * slope * av * phi.cos();
            [y[1], (forcing - r.r2 * y[0] - r.r1 * k * y[1]) / (k * k)]
        };
        let crossed: Vec<f64> = crossings(curve, a0, av).iter().map(|c| c.1).collect();
        let cuts = arc_cuts(&crossed, HARMONICS);
        let mut y = [0.0, 0.0];
        let mut last = Vec::new();
        let cycles = (40.0 * k / 0.1).ceil().max(3.0) as usize + 3;
        for cycle in 0..cycles {
            for w in cuts.windows(2) {
                let (lo, hi) = (w[0], w[1]);
                if hi <= lo {
                    continue;
                }
                let steps = 400;
                let h = (hi - lo) / steps as f64;
                for i in 0..steps {
                    let t = lo + h * i as f64;
                    if cycle == cycles - 1 {
                        last.push((t, y[0]));
                    }
                    let k1 = rhs(t, y);
                    let k2 = rhs(
                        t + h / 2.0,
                        [y[0] + h / 2.0 * k1[0], y[1] + h / 2.0 * k1[1]],
                    );
                    let k3 = rhs(
                        t + h / 2.0,
                        [y[0] + h / 2.0 * k2[0], y[1] + h / 2.0 * k2[1]],
                    );
                    let k4 = rhs(t + h, [y[0] + h * k3[0], y[1] + h * k3[1]]);
                    for j in 0..2 {
                        y[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
                    }
                }
            }
        }
        // Composite Simpson over each arc's samples (uniform within an arc).
        let mut out = [0.0; 5];
        last.push((cuts[cuts.len() - 1], y[0]));
        let mut start = 0;
        while start + 1 < last.len() {
            let end = (start + 400).min(last.len() - 1);
            let mut i = start;
            while i + 2 <= end {
                let (t0, t1, t2) = (last[i].0, last[i + 1].0, last[i + 2].0);
                let h = (t2 - t0) / 6.0;
                for (t, c, w) in [
                    (t0, last[i].1, 1.0),
                    (t1, last[i + 1].1, 4.0),
                    (t2, last[i + 2].1, 1.0),
                ] {
                    let g = [
                        1.0 / TAU,
                        t.sin() / PI,
                        t.cos() / PI,
                        (2.0 * t).sin() / PI,
                        (2.0 * t).cos() / PI,
                    ];
                    for j in 0..5 {
                        out[j] += h * w * c * g[j];
                    }
                }
                i += 2;
            }
            start = end;
        }
        out
    }

    #[test]
    fn constant_r_is_the_thesis_closed_form() {
        // Oracle: eqs 3.47-3.62 with D.6-D.8 (the frozen harmonic balance): with r12 = r22 =
        // r32 = 0 the r-coefficients do not vary and Hill's system decouples into it exactly.
        let curve = two_hinge_curve();
        let p = RParabolas {
            r12: 0.0,
            r22: 0.0,
            r32: 0.0,
            ..varying()
        };
        let mut worst: f64 = 0.0;
        for (a0, av) in [
            (15.0, 10.0),
            (10.0, 4.0),
            (20.0, 8.0),
            (3.0, 8.0),
            (-14.0, 6.0),
        ] {
            let (a0, av) = (f64::to_radians(a0), f64::to_radians(av));
            for k in [0.01, 0.1, 0.25] {
                let d = curve.deviation_harmonics(a0, av);
                let closed = stall_response_in_alpha_phase(&d, &p.evaluate(d.mean), k);
                let hill = stall_response_varying_r(&curve, &curve, &p, a0, av, k).unwrap();
                for (x, y) in hill.to_array().iter().zip(closed.to_array()) {
                    worst = worst.max((x - y).abs());
                }
            }
        }
        assert!(worst < 1e-11, "Hill vs closed form: {worst:e}");
    }

    #[test]
    fn varying_r_matches_direct_integration() {
        // Oracle: the periodic solution of eq 3.4 with r at the instantaneous deviation,
        // integrated directly (above). Tolerance 1e-3 absolute (the deviations are O(1)):
        // Hill's truncation at 8 harmonics is below 1e-3 (last test), the integration's own
        // error below 1e-8 at 400 steps per arc.
        let curve = two_hinge_curve();
        let p = varying();
        for (a0, av) in [(15.0, 10.0), (19.5, 10.0), (10.0, 4.0)] {
            let (a0, av) = (f64::to_radians(a0), f64::to_radians(av));
            for k in [0.02, 0.1, 0.2] {
                let hill = stall_response_varying_r(&curve, &curve, &p, a0, av, k).unwrap();
                let direct = integrated(&curve, &p, a0, av, k);
                for (x, y) in hill.to_array().iter().zip(direct) {
                    assert!((x - y).abs() < 1e-3, "k {k}: Hill {x} vs integrated {y}");
                }
            }
        }
        // The mean now depends on k (the point of the varying form): at 19.5 ± 10 deg it
        // differs between k = 0.02 and 0.2 by more than 0.05.
        let (a0, av) = (19.5f64.to_radians(), 10f64.to_radians());
        let slow = stall_response_varying_r(&curve, &curve, &p, a0, av, 0.02).unwrap();
        let fast = stall_response_varying_r(&curve, &curve, &p, a0, av, 0.2).unwrap();
        assert!((slow.c0 - fast.c0).abs() > 0.05);
    }

    #[test]
    fn dual_derivatives_match_central_differences() {
        // Oracle: central differences of the f64 response (step 1e-6, tolerance 1e-6
        // relative to the largest harmonic). The parameters: every break angle and slope (the
        // negative stall's own first hinge on the curve that has one), the six r's, the
        // motion's mean and amplitude, and k; with the moment-like case of r taken from
        // another curve as well; both forms of r3; a motion past the positive stall only and
        // one past both stalls (the mirrored break or the negative stall's own).
        use num_dual::DualSVec64;
        const P: usize = 16;
        type D = DualSVec64<P>;
        let mirrored = two_hinge_curve();
        let mut own_negative = two_hinge_curve();
        let none = Hinge {
            angle_rad: 0.0,
            slope_per_rad: 0.0,
        };
        let mut side = [none; crate::aero::MAX_HINGES];
        side[0] = Hinge {
            angle_rad: (-10.5f64).to_radians(),
            slope_per_rad: 6.0,
        };
        own_negative.negative_stall = Some(side);
        let other = StaticCurve::single_break(6.28, 11.0f64.to_radians(), 9.0);
        for (curve, form, (a0, av)) in [
            (&mirrored, R3Form::Absolute, (15.0, 10.0)),
            (&mirrored, R3Form::ScaledByR2, (2.0, 16.0)),
            (&own_negative, R3Form::Absolute, (2.0, 16.0)),
            (&own_negative, R3Form::ScaledByR2, (15.0, 10.0)),
        ] {
            let p = RParabolas {
                r3_form: form,
                ..varying()
            };
            let negative = curve.negative_stall.map_or(none, |s| s[0]);
            let base: [f64; P] = [
                curve.stall_angle_rad,
                curve.post_stall_slope_per_rad,
                curve.further_hinges[0].angle_rad,
                curve.further_hinges[0].slope_per_rad,
                p.r10,
                p.r12,
                p.r20,
                p.r22,
                p.r30,
                p.r32,
                f64::to_radians(a0),
                f64::to_radians(av),
                0.08,
                other.stall_angle_rad,
                negative.angle_rad,
                negative.slope_per_rad,
            ];
            let eval = |x: &[D; P], own: bool| -> HarmonicSet<D> {
                let mut c = curve.to_scalar::<D>();
                c.stall_angle_rad = x[0];
                c.post_stall_slope_per_rad = x[1];
                c.further_hinges[0].angle_rad = x[2];
                c.further_hinges[0].slope_per_rad = x[3];
                if let Some(side) = c.negative_stall.as_mut() {
                    side[0].angle_rad = x[14];
                    side[0].slope_per_rad = x[15];
                }
                let mut o = other.to_scalar::<D>();
                o.stall_angle_rad = x[13];
                let q = RParabolas {
                    r3_form: form,
                    r10: x[4],
                    r12: x[5],
                    r20: x[6],
                    r22: x[7],
                    r30: x[8],
                    r32: x[9],
                };
                let r_curve = if own { c } else { o };
                stall_response_varying_r(&c, &r_curve, &q, x[10], x[11], x[12]).unwrap()
            };
            for own in [true, false] {
                let seeded: [D; P] = std::array::from_fn(|i| D::from_re(base[i]).derivative(i));
                let d = eval(&seeded, own).to_array();
                let scale = d.iter().map(|v| v.re.abs()).fold(0.0, f64::max);
                for i in 0..P {
                    let at = |h: f64| {
                        let x: [D; P] = std::array::from_fn(|j| {
                            D::from(base[j] + if j == i { h } else { 0.0 })
                        });
                        eval(&x, own).to_array().map(|v| v.re)
                    };
                    let (hi, lo) = (at(1e-6), at(-1e-6));
                    for j in 0..5 {
                        let fd = (hi[j] - lo[j]) / 2e-6;
                        let ad = d[j].eps.0.as_ref().map_or(0.0, |e| e[i]);
                        assert!(
                            (fd - ad).abs() < 1e-6 * scale.max(1.0) + 1e-6 * fd.abs(),
                            "{form:?}, motion {a0} ± {av}, own {own}, parameter {i}, \
                             harmonic {j}: dual {ad} vs difference {fd}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn a_shared_hill_matrix_gives_each_force_its_own_response() {
        // Oracle: the single-force solves. A moment-like curve breaking at the lift's angles
        // (other slopes) is cut at the same phases, so the shared solve must agree to
        // rounding (1e-12), values and derivatives in the motion; one breaking elsewhere is
        // cut at both curves' crossings, a finer quadrature: agreement to Hill's own
        // quadrature error (1e-6 here).
        use num_dual::DualSVec64;
        type D = DualSVec64<3>;
        let lift = two_hinge_curve().to_scalar::<D>();
        let mut moment = two_hinge_curve();
        moment.post_stall_slope_per_rad = 0.45;
        moment.further_hinges[0].slope_per_rad = -0.3;
        let mut elsewhere = moment;
        elsewhere.stall_angle_rad = 14.0f64.to_radians();
        let p = varying().to_scalar::<D>();
        let motion: [D; 3] = std::array::from_fn(|i| {
            D::from_re([15f64.to_radians(), 10f64.to_radians(), 0.08][i]).derivative(i)
        });
        let [a0, av, k] = motion;
        for (moment, tolerance) in [(moment, 1e-12), (elsewhere, 1e-6)] {
            let moment = moment.to_scalar::<D>();
            let [l, m] =
                stall_responses_varying_r_shared([&lift, &moment], &lift, &p, a0, av, k).unwrap();
            let l1 = stall_response_varying_r(&lift, &lift, &p, a0, av, k).unwrap();
            let m1 = stall_response_varying_r(&moment, &lift, &p, a0, av, k).unwrap();
            for (shared, alone) in [(l, l1), (m, m1)] {
                for (x, y) in shared.to_array().iter().zip(alone.to_array()) {
                    assert!((x.re - y.re).abs() < tolerance, "{} vs {}", x.re, y.re);
                    let (dx, dy) = (x.eps.0.unwrap(), y.eps.0.unwrap());
                    for i in 0..3 {
                        assert!((dx[i] - dy[i]).abs() < 10.0 * tolerance, "{dx} vs {dy}");
                    }
                }
            }
        }
    }

    #[test]
    fn harmonics_are_converged() {
        // The reported harmonics with 8 and with 32 harmonics in Hill's system agree to 1e-3
        // (the deviation's range here is about 1.5; the error falls like N⁻³).
        let curve = two_hinge_curve();
        let p = varying();
        for k in [0.01, 0.05, 0.2] {
            let (a0, av) = (15f64.to_radians(), 10f64.to_radians());
            let [a] = hill([&curve], &curve, &p, [a0, av, k], HARMONICS).unwrap();
            let [b] = hill([&curve], &curve, &p, [a0, av, k], 32).unwrap();
            for (x, y) in a.to_array().iter().zip(b.to_array()) {
                assert!((x - y).abs() < 1e-3, "k {k}: {x} vs {y}");
            }
        }
    }
}
