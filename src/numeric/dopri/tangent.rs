//! The derivative of the integrator's own map with respect to the initial state.
//!
//! Differentiating each accepted Dormand-Prince step with its step size held fixed gives the
//! same Runge-Kutta method applied to the variational equations `Φ' = J(t, y(t)) Φ`, with the
//! Jacobian taken at each stage's own state (Bock's internal numerical differentiation:
//! H. G. Bock, *Numerical treatment of inverse problems in chemical reaction kinetics*, in
//! Ebert, Deuflhard & Jäger (eds.), *Modelling of Chemical Reaction Systems*, Springer 1981;
//! Hairer, Nørsett & Wanner, *Solving ODEs I*, section II.6, on the variational equations).
//! The product of these step derivatives is the exact derivative of the computed end state
//! with respect to the start, to rounding: what a Newton iteration on that end state needs,
//! and, for an orbit integrated to a tolerance, its monodromy matrix to that tolerance.
//!
//! Compared with integrating the variational equations beside the orbit as `N (N + 1)`
//! states, the steps are the orbit's own (the step control sees only the `N` states of the
//! orbit), and nothing is spent on rejected steps: the Jacobians are taken once a step has
//! been accepted, at the stage states rebuilt from its stages.

use super::{
    AcceptedStep, A21, A31, A32, A41, A42, A43, A51, A52, A53, A54, A61, A62, A63, A64, A65, A71,
    A73, A74, A75, A76, C2, C3, C4, C5,
};

/// An `N × N` matrix, rows by component of the state at the end.
type Matrix<const N: usize> = [[f64; N]; N];

/// `∂y(t)/∂y(t0)` of an integration, advanced one accepted step at a time.
#[derive(Debug, Clone, PartialEq)]
pub struct Tangent<const N: usize> {
    matrix: Matrix<N>,
    support: Support<N>,
    /// The stages' derivatives `D_i = J_i (Φ + h Σ a_il D_l)` of the step being taken.
    derivatives: [Matrix<N>; 6],
    /// Room for the sum `Φ + h Σ a_il D_l`.
    sum: Matrix<N>,
}

impl<const N: usize> Default for Tangent<N> {
    fn default() -> Self {
        Self::identity()
    }
}

/// The entries of the Jacobians seen so far that were not zero, row by row (compressed
/// rows): the products skip the rest. The entries a Jacobian can have are the same along an
/// integration but for the few that vanish on some pieces of a piecewise-defined right-hand
/// side, so the set is grown when one appears and otherwise only checked.
#[derive(Debug, Clone, PartialEq)]
struct Support<const N: usize> {
    /// All bits set where no Jacobian had a nonzero yet, none where one had.
    unseen: [[u64; N]; N],
    row_starts: [usize; N],
    row_ends: [usize; N],
    columns: Vec<usize>,
}

impl<const N: usize> Support<N> {
    fn new() -> Self {
        Self {
            unseen: [[u64::MAX; N]; N],
            row_starts: [0; N],
            row_ends: [0; N],
            columns: Vec::new(),
        }
    }

    /// Takes in the nonzeros of `j`. The check ORs the bits of the entries not taken in yet
    /// (their sign bit shifted out, so that `-0.0` counts as zero): no branch on each entry,
    /// and no floating-point sum, whose order would keep it from being vectorised.
    fn take(&mut self, j: &Matrix<N>) {
        let mut outside = 0u64;
        for (ui, ri) in self.unseen.as_flattened().iter().zip(j.as_flattened()) {
            outside |= (ri.to_bits() << 1) & ui;
        }
        if outside == 0 {
            return;
        }
        self.columns.clear();
        for (i, (u, r)) in self.unseen.iter_mut().zip(j).enumerate() {
            self.row_starts[i] = self.columns.len();
            for (k, (ui, ri)) in u.iter_mut().zip(r).enumerate() {
                if *ri != 0.0 {
                    *ui = 0;
                }
                if *ui == 0 {
                    self.columns.push(k);
                }
            }
            self.row_ends[i] = self.columns.len();
        }
    }

    /// `out = j m` over the entries taken in.
    #[inline(always)]
    fn multiply_into(&self, j: &Matrix<N>, m: &Matrix<N>, out: &mut Matrix<N>) {
        for (i, (row, o)) in j.iter().zip(out.iter_mut()).enumerate() {
            // Summed in a local row, which stays in registers.
            let mut sum = [0.0; N];
            for &k in &self.columns[self.row_starts[i]..self.row_ends[i]] {
                let jk = row[k];
                for (si, v) in sum.iter_mut().zip(&m[k]) {
                    *si += jk * v;
                }
            }
            *o = sum;
        }
    }
}

impl<const N: usize> Tangent<N> {
    /// The derivative at the start: the identity.
    pub fn identity() -> Self {
        Self {
            matrix: std::array::from_fn(|i| std::array::from_fn(|j| f64::from(u8::from(i == j)))),
            support: Support::new(),
            derivatives: [[[0.0; N]; N]; 6],
            sum: [[0.0; N]; N],
        }
    }

    /// `∂y(t)/∂y(t0)` (rows: components of `y(t)`, columns: of `y(t0)`).
    pub fn matrix(&self) -> &Matrix<N> {
        &self.matrix
    }

    /// Takes the derivative across one accepted step, `jacobian(t, y, d)` being `∂f/∂y` of
    /// the system integrated (rows: components of `f`) at `(t, y)`, the step lying from
    /// there in the direction `d` of the state (`f(t, y)` at the step's start and inside it,
    /// `-f(t, y)` at its end): for a right-hand side that kinks where a step begins or ends
    /// ([`super::integrate_across_kinks`]), the side of the kink to take it on. It is called
    /// at the step's six stages; zeros of a sparse Jacobian cost nothing.
    pub fn advance(
        &mut self,
        step: &AcceptedStep<N>,
        jacobian: impl FnMut(f64, &[f64; N], &[f64; N]) -> Matrix<N>,
    ) {
        // The matrix sums run with the widest vector instructions the processor has (pulp
        // picks them at run time): the same operations in the same order on every machine,
        // two or four entries at a time.
        pulp::Arch::new().dispatch(Advance {
            tangent: self,
            step,
            jacobian,
        });
    }

    /// [`Tangent::advance`], written out to be inlined where it is dispatched.
    #[inline(always)]
    fn advance_inline(
        &mut self,
        step: &AcceptedStep<N>,
        mut jacobian: impl FnMut(f64, &[f64; N], &[f64; N]) -> Matrix<N>,
    ) {
        let [k1, k2, k3, k4, k5, k6, _] = step.stages;
        let (t, h, y) = (step.t0, step.h, step.y0);
        let backwards: [f64; N] = std::array::from_fn(|i| -k6[i]);
        let rates = [k1, k2, k3, k4, k5, &backwards];
        let ks = [k1, k2, k3, k4, k5];
        let Self {
            matrix,
            support,
            derivatives,
            sum,
        } = self;
        for (i, (row, c)) in STAGE_WEIGHTS.iter().zip(STAGE_TIMES).enumerate() {
            let terms: [(f64, &[f64; N]); 5] = std::array::from_fn(|l| (row[l], ks[l]));
            let state = super::combine(y, h, &terms[..i]);
            let j = jacobian(t + c * h, &state, rates[i]);
            support.take(&j);
            let (done, rest) = derivatives.split_at_mut(i);
            let weights: [f64; 5] = std::array::from_fn(|l| h * row[l]);
            // Φ + h Σ a_il D_l, summed term by term in one pass over the entries.
            let operand = match i {
                0 => &*matrix,
                1 => sum_into::<N, 1>(sum, matrix, &weights, done),
                2 => sum_into::<N, 2>(sum, matrix, &weights, done),
                3 => sum_into::<N, 3>(sum, matrix, &weights, done),
                4 => sum_into::<N, 4>(sum, matrix, &weights, done),
                _ => sum_into::<N, 5>(sum, matrix, &weights, done),
            };
            support.multiply_into(&j, operand, &mut rest[0]);
        }
        // The fifth-order solution's weights (`k2`'s is zero).
        let [b1, _, b3, b4, b5, b6] = SOLUTION_WEIGHTS.map(|b| h * b);
        let [d1, _, d3, d4, d5, d6] = &*derivatives;
        add_into(matrix, [b1, b3, b4, b5, b6], [d1, d3, d4, d5, d6]);
    }
}

/// One step of [`Tangent::advance`] as a task for [`pulp::Arch::dispatch`].
struct Advance<'a, 'b, const N: usize, J> {
    tangent: &'a mut Tangent<N>,
    step: &'a AcceptedStep<'b, N>,
    jacobian: J,
}

impl<const N: usize, J: FnMut(f64, &[f64; N], &[f64; N]) -> Matrix<N>> pulp::WithSimd
    for Advance<'_, '_, N, J>
{
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) {
        self.tangent.advance_inline(self.step, self.jacobian);
    }
}

/// The stages' rows `a_il` of the Butcher tableau.
const STAGE_WEIGHTS: [[f64; 5]; 6] = [
    [0.0; 5],
    [A21, 0.0, 0.0, 0.0, 0.0],
    [A31, A32, 0.0, 0.0, 0.0],
    [A41, A42, A43, 0.0, 0.0],
    [A51, A52, A53, A54, 0.0],
    [A61, A62, A63, A64, A65],
];

/// The stages' times `c_i`.
const STAGE_TIMES: [f64; 6] = [0.0, C2, C3, C4, C5, 1.0];

/// The weights `b_l` of the fifth-order solution (`k2`'s is zero).
const SOLUTION_WEIGHTS: [f64; 6] = [A71, 0.0, A73, A74, A75, A76];

/// `out = m + Σ c_l d_l` over the first `K` weights and matrices, entry by entry, the terms
/// added in their order; returns `out`. `K` is a constant so that the sum over the terms
/// unrolls and the pass over the entries vectorises.
#[inline(always)]
fn sum_into<'a, const N: usize, const K: usize>(
    out: &'a mut Matrix<N>,
    m: &Matrix<N>,
    c: &[f64; 5],
    d: &[Matrix<N>],
) -> &'a Matrix<N> {
    let d: [&[f64]; K] = std::array::from_fn(|l| d[l].as_flattened());
    for (e, (o, mi)) in out
        .as_flattened_mut()
        .iter_mut()
        .zip(m.as_flattened())
        .enumerate()
    {
        let mut s = *mi;
        for l in 0..K {
            s += c[l] * d[l][e];
        }
        *o = s;
    }
    out
}

/// `m += Σ c_l d_l`, entry by entry, the terms added in their order.
#[inline(always)]
fn add_into<const N: usize, const K: usize>(m: &mut Matrix<N>, c: [f64; K], d: [&Matrix<N>; K]) {
    let d = d.map(|d| d.as_flattened());
    for (e, mi) in m.as_flattened_mut().iter_mut().enumerate() {
        let mut s = *mi;
        for l in 0..K {
            s += c[l] * d[l][e];
        }
        *mi = s;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::dopri::tests::Oscillator;
    use crate::numeric::dopri::{integrate, DormandPrince, OdeSystem};
    use std::ops::ControlFlow;

    /// `y' = -y²`: `y(t) = y0 / (1 + y0 t)`, so `∂y(t)/∂y0 = 1 / (1 + y0 t)²`.
    struct Riccati;

    impl OdeSystem<1> for Riccati {
        fn rhs(&self, _t: f64, y: &[f64; 1], d: &mut [f64; 1]) {
            d[0] = -y[0] * y[0];
        }
    }

    fn tangent_of<const N: usize>(
        system: &impl OdeSystem<N>,
        y0: [f64; N],
        t_end: f64,
        jacobian: impl Fn(f64, &[f64; N], &[f64; N]) -> Matrix<N>,
    ) -> Matrix<N> {
        let settings = DormandPrince {
            rtol: 1e-11,
            atol: 1e-13,
            ..DormandPrince::default()
        };
        let mut tangent = Tangent::identity();
        integrate(system, &settings, 0.0, y0, t_end, |step| {
            tangent.advance(step, &jacobian);
            ControlFlow::Continue(())
        })
        .unwrap();
        *tangent.matrix()
    }

    /// `y' = -y` above 1 and `1 - 2y` below: continuous at 1, its slope jumps there.
    struct Kinked;

    impl OdeSystem<1> for Kinked {
        fn rhs(&self, _t: f64, y: &[f64; 1], d: &mut [f64; 1]) {
            d[0] = if y[0] > 1.0 { -y[0] } else { 1.0 - 2.0 * y[0] };
        }
    }

    #[test]
    fn the_derivative_across_a_kink_is_the_closed_form_one() {
        // From y0 > 1: y = y0 e^{-t} down to 1 at t1 = ln y0, then y = 1/2 + e^{-2(t - t1)}/2,
        // so y(T) = 1/2 + y0² e^{-2T}/2 and ∂y(T)/∂y0 = y0 e^{-2T}: 2 e^{-4} at y0 = 2, T = 2.
        let settings = DormandPrince {
            rtol: 1e-10,
            atol: 1e-12,
            ..DormandPrince::default()
        };
        // The Jacobian on the side the step lies in, where the state is on the kink.
        let jacobian = |_: f64, y: &[f64; 1], d: &[f64; 1]| {
            let below = if (y[0] - 1.0).abs() < 1e-9 {
                d[0] < 0.0
            } else {
                y[0] < 1.0
            };
            [[if below { -2.0 } else { -1.0 }]]
        };
        let first_kink = |step: &AcceptedStep<1>| {
            let (mut a, mut b) = (step.t0, step.t1);
            if (step.y0[0] - 1.0) * (step.y1[0] - 1.0) >= 0.0 {
                return None;
            }
            for _ in 0..100 {
                let m = 0.5 * (a + b);
                if step.state_at(m)[0] > 1.0 {
                    a = m;
                } else {
                    b = m;
                }
            }
            Some(0.5 * (a + b))
        };
        let mut tangent = Tangent::identity();
        let end = crate::numeric::dopri::integrate_across_kinks(
            &Kinked,
            &settings,
            0.0,
            [2.0],
            2.0,
            first_kink,
            |step| {
                tangent.advance(step, jacobian);
                ControlFlow::Continue(())
            },
        )
        .unwrap();
        assert!(end.stats.kinks >= 1, "{:?}", end.stats);
        assert!(
            (end.y[0] - (0.5 + 2.0 * (-4f64).exp())).abs() < 1e-9,
            "{:?}",
            end.y
        );
        let want = 2.0 * (-4f64).exp();
        let got = tangent.matrix()[0][0];
        assert!((got - want).abs() < 1e-8, "{got} against {want}");
    }

    #[test]
    fn the_derivative_of_a_nonlinear_flow_is_the_closed_form_one() {
        // 1 / (1 + y0 t)² at y0 = 2, t = 3: 1/49.
        let m = tangent_of(&Riccati, [2.0], 3.0, |_, y, _| [[-2.0 * y[0]]]);
        assert!((m[0][0] - 1.0 / 49.0).abs() < 1e-9, "{}", m[0][0]);
    }

    #[test]
    fn the_derivative_of_a_linear_flow_is_its_transition_matrix() {
        // The damped oscillator's transition matrix in closed form: the columns are the
        // motions from (1, 0) and (0, 1), x(t) = e^{-σt} (x0 cos ω_d t + (v0 + σ x0)/ω_d sin ω_d t).
        let o = Oscillator {
            omega: 2.0,
            zeta: 0.1,
        };
        let (s, wd) = (o.zeta * o.omega, o.omega * (1.0 - o.zeta * o.zeta).sqrt());
        let t = 7.3;
        let motion = |x0: f64, v0: f64| {
            let (a, b) = (x0, (v0 + s * x0) / wd);
            let e = (-s * t).exp();
            let x = e * (a * (wd * t).cos() + b * (wd * t).sin());
            let v = e * ((-s * a + wd * b) * (wd * t).cos() + (-s * b - wd * a) * (wd * t).sin());
            [x, v]
        };
        let (c0, c1) = (motion(1.0, 0.0), motion(0.0, 1.0));
        let w2 = o.omega * o.omega;
        let m = tangent_of(&o, [0.3, -0.2], t, |_, _, _| {
            [[0.0, 1.0], [-w2, -2.0 * o.zeta * o.omega]]
        });
        for i in 0..2 {
            assert!((m[i][0] - c0[i]).abs() < 1e-9, "{m:?} against {c0:?}");
            assert!((m[i][1] - c1[i]).abs() < 1e-9, "{m:?} against {c1:?}");
        }
    }
}
