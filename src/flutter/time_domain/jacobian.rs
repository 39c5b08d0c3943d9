//! The Jacobian `∂f/∂y` of the time-domain right-hand side, written out for the frozen-r mode.
//!
//! The variational equations of [`crate::flutter::floquet`] evaluate it at every stage of
//! every step; one pass of the right-hand side in 15-wide dual numbers costs some sixty
//! evaluations in `f64`, so the frozen mode (the model the harmonic balance solves) has the
//! derivatives in closed form. The equations are linear but for the torsion nonlinearity, the
//! static curves' deviations (piecewise linear in the stall-station angle) and the
//! r-coefficients (polynomials in the filtered mean deviation, whose own derivatives come from
//! scalar dual numbers). The instantaneous mode takes the dual-number Jacobian
//! ([`TimeDomainModel::dual_jacobian`]), against which a test checks this one.

use super::index::*;
use super::{RMode, TimeDomainModel, WeightedLoad, STATES};
use crate::aero::{MomentR, RParabolas};
use num_dual::{Dual64, DualSVec64};

/// A row of the Jacobian: the gradient of one component.
type Row = [f64; STATES];

/// The Jacobian, rows by component.
pub type Jacobian = [Row; STATES];

/// `out += a x`.
fn axpy(out: &mut Row, a: f64, x: &Row) {
    for (o, v) in out.iter_mut().zip(x) {
        *o += a * v;
    }
}

/// The gradient of the single state `i`.
fn unit(i: usize) -> Row {
    let mut r = [0.0; STATES];
    r[i] = 1.0;
    r
}

impl WeightedLoad {
    /// Gradient of the circulatory forcing `w`.
    fn forcing_gradient(&self) -> Row {
        let mut g = [0.0; STATES];
        g[Q2] = 0.5 * self.wt;
        g[Q1_RATE] = -self.wb;
        g[Q2_RATE] = 0.25 * self.wt;
        g
    }

    /// Gradients of the load and of its lag state's rate, the lag state being `lag`.
    fn gradients(&self, lag: usize) -> (Row, Row) {
        let w = self.forcing_gradient();
        let mut load = unit(lag);
        load[Q2_RATE] += 0.5 * self.wt * (self.s1 + self.s3);
        axpy(&mut load, self.lambda2 * self.a0, &w);
        let mut rate = [0.0; STATES];
        axpy(&mut rate, self.lambda1 * (1.0 - self.lambda2) * self.a0, &w);
        rate[lag] -= self.lambda1;
        (load, rate)
    }
}

/// The r-coefficients at the deviation `e` with the first derivatives of `r1, r2, r3` and the
/// second of `r3`: `(r, r', r3'')` as `([r1, r2, r3], [r1', r2', r3'], r3'')`.
fn r_with_slopes(p: &RParabolas, e: f64) -> ([f64; 3], [f64; 3], f64) {
    let ed = Dual64::from(e).derivative();
    let pd = p.to_scalar::<Dual64>();
    let r = pd.evaluate(ed);
    let s = pd.r3_slope(ed);
    (
        [r.r1.re, r.r2.re, r.r3.re],
        [r.r1.eps, r.r2.eps, s.re],
        s.eps,
    )
}

impl TimeDomainModel {
    /// `∂f/∂y` at `y` (rows: components of `f`): in closed form in the frozen mode, by dual
    /// numbers in the instantaneous one. At a break point of a static curve the side the
    /// angle is on (not past the break: the slope before it) gives the derivative, as the
    /// dual numbers do.
    pub fn jacobian(&self, y: &[f64; STATES]) -> Jacobian {
        self.jacobian_with_slopes_at(y, self.stall_station_angle(y))
    }

    /// [`TimeDomainModel::jacobian`] with the slopes of the static curves' deviations taken
    /// at the angle `slope_angle_rad` (the side of a break point to take them on).
    pub(crate) fn jacobian_with_slopes_at(
        &self,
        y: &[f64; STATES],
        slope_angle_rad: f64,
    ) -> Jacobian {
        if self.r_mode == RMode::Instantaneous {
            return self.dual_jacobian(y);
        }
        let eq = &self.equations;
        let mut j = self.constant_jacobian;
        // The torsion stiffness's nonlinear part, through the inverse mass matrix.
        let kt = self.torsion_mass * self.torsion_reduced_frequency.powi(2);
        let (q2, q2r) = (y[Q2], y[Q2_RATE]);
        let mut stiffness = [-0.75 * eq.cubic_torsion * q2 * q2 * kt, 0.0];
        if let Some(n) = eq.torsion_nonlinearity.get() {
            let (g2, g2r) = n.gradient(q2, q2r);
            stiffness[0] -= kt * g2;
            stiffness[1] -= kt * g2r;
        }
        let inv = &self.inverse_mass;
        for (row, k) in [(Q1_RATE, 0), (Q2_RATE, 1)] {
            j[row][Q2] += inv[k][1] * stiffness[0];
            j[row][Q2_RATE] += inv[k][1] * stiffness[1];
        }
        if !eq.stall {
            return j;
        }
        let (ph, pa) = eq.modes_at_stall;
        let alpha = self.stall_station_angle(y);
        let mut grad_alpha = [0.0; STATES];
        grad_alpha[Q2] = 0.5 * pa;
        grad_alpha[Q1_RATE] = -ph;
        grad_alpha[Q2_RATE] = -0.25 * pa;
        let tf = self.mean_filter_tau;
        let aero = &eq.aero;
        let curves = [&aero.lift.static_curve, &aero.moment.static_curve];
        let deviations = curves.map(|c| c.deviation(alpha));
        let grad_dev = curves.map(|c| {
            let mut g = [0.0; STATES];
            axpy(&mut g, c.deviation_slope(slope_angle_rad), &grad_alpha);
            g
        });
        // The mean each force's r-coefficients are evaluated at (the moment may take the
        // lift's), and the gradient of its rate.
        let lift_mean = (MEAN_LIFT_1, MEAN_LIFT_2);
        let moment_mean = (MEAN_MOMENT_1, MEAN_MOMENT_2);
        let (moment_r, moment_e) = match &aero.moment_r {
            MomentR::SameAsLift => (&aero.lift_r, lift_mean),
            MomentR::Own(p) => (p, moment_mean),
        };
        let parts = [
            (&aero.lift_r, lift_mean, CL2, CL2_AUX, 0),
            (moment_r, moment_e, CM2, CM2_AUX, 1),
        ];
        for (p, (m1, m2), c2, aux, k) in parts {
            let (dev, gdev) = (deviations[k], &grad_dev[k]);
            let e = y[m2];
            let e_rate = (y[m1] - y[m2]) / tf;
            let mut grad_e_rate = [0.0; STATES];
            grad_e_rate[m1] = 1.0 / tf;
            grad_e_rate[m2] = -1.0 / tf;
            let ([r1, r2, r3], [d1, d2, d3], dd3) = r_with_slopes(p, e);
            let c2_rate = y[aux] - r3 * dev;
            let mut g_c2 = unit(aux);
            axpy(&mut g_c2, -r3, gdev);
            g_c2[m2] -= dev * d3;
            let mut g_aux = [0.0; STATES];
            axpy(&mut g_aux, -r1, &g_c2);
            g_aux[m2] -= d1 * c2_rate + d2 * (y[c2] + dev) - dev * e_rate * dd3;
            g_aux[c2] -= r2;
            axpy(&mut g_aux, -r2 + d3 * e_rate, gdev);
            axpy(&mut g_aux, dev * d3, &grad_e_rate);
            j[c2] = g_c2;
            j[aux] = g_aux;
        }
        for ((m1, m2), k) in [(lift_mean, 0), (moment_mean, 1)] {
            let mut g = [0.0; STATES];
            axpy(&mut g, 1.0 / tf, &grad_dev[k]);
            g[m1] -= 1.0 / tf;
            j[m1] = g;
            let mut g = [0.0; STATES];
            g[m1] = 1.0 / tf;
            g[m2] = -1.0 / tf;
            j[m2] = g;
        }
        j
    }

    /// The part of `∂f/∂y` that does not depend on the state (frozen mode): the modal and lag
    /// rows without the torsion stiffness's nonlinear part, and the stall parts' loads.
    pub(super) fn state_free_jacobian(&self) -> Jacobian {
        let eq = &self.equations;
        let mut j = [[0.0; STATES]; STATES];
        let ka2 = self.torsion_reduced_frequency.powi(2);
        let [_, _, _, i4, i5] = eq.integrals;
        let (lb, lb_rate) = self.lift_bending.gradients(LAG_LIFT_BENDING);
        let (lt, lt_rate) = self.lift_torsion.gradients(LAG_LIFT_TORSION);
        let (mt, mt_rate) = self.moment_torsion.gradients(LAG_MOMENT_TORSION);
        let mut f1 = lb;
        f1[Q1] -= self.bending_mass * eq.omega_ratio.powi(2) * ka2;
        let mut f2 = mt;
        axpy(&mut f2, 0.25, &lt);
        f2[Q2] -= self.torsion_mass * ka2;
        if eq.stall {
            f1[CL2] += i4;
            f2[CM2] += i5;
            f2[CL2] += 0.25 * i5;
        }
        j[Q1][Q1_RATE] = 1.0;
        j[Q2][Q2_RATE] = 1.0;
        let inv = &self.inverse_mass;
        for (row, k) in [(Q1_RATE, 0), (Q2_RATE, 1)] {
            axpy(&mut j[row], inv[k][0], &f1);
            axpy(&mut j[row], inv[k][1], &f2);
        }
        j[LAG_LIFT_BENDING] = lb_rate;
        j[LAG_LIFT_TORSION] = lt_rate;
        j[LAG_MOMENT_TORSION] = mt_rate;
        j
    }

    /// `∂f/∂y` at `y` by one pass of the right-hand side in vector dual numbers.
    pub fn dual_jacobian(&self, y: &[f64; STATES]) -> Jacobian {
        let yd: [DualSVec64<STATES>; STATES] =
            std::array::from_fn(|i| DualSVec64::from_re(y[i]).derivative(i));
        crate::numeric::dual_rows(&self.derivatives(&yd))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::FitTable;
    use crate::flutter::harmonic_balance::FlutterModel;
    use crate::structure::Wing;

    #[test]
    fn the_closed_form_jacobian_is_the_dual_number_one() {
        // Both published sets (Table 5: the moment with the lift's r-parabolas, r3 absolute;
        // HARM7d1: the moment's own, r3 scaled by r2), with the cubic torsion stiffness of Appendix F, at states past
        // the stall angle and below it: every entry equal to rounding.
        let mut wing = Wing::chen1993();
        wing.cubic_torsion_stiffness = 20.0;
        let sets = [FitTable::chen1993_table5(), FitTable::chen1993_harm7d1()];
        for fit in sets {
            for root_deg in [1.0, 10.0] {
                let eq = FlutterModel::new(&wing, fit.model(), f64::to_radians(root_deg)).unwrap();
                let model = TimeDomainModel::new(eq, 16.0, RMode::Frozen, 2.0).unwrap();
                for q2 in [-0.2, 0.05, 0.4] {
                    let mut y = model.rest_state(0.3, q2, 0.01);
                    for (i, v) in y.iter_mut().enumerate() {
                        *v += 0.013 * (i as f64 - 7.0);
                    }
                    let (closed, dual) = (model.jacobian(&y), model.dual_jacobian(&y));
                    for i in 0..STATES {
                        for k in 0..STATES {
                            let (a, b) = (closed[i][k], dual[i][k]);
                            assert!(
                                (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
                                "∂f{i}/∂y{k}: {a} against {b} (root {root_deg}, q2 {q2})"
                            );
                        }
                    }
                }
            }
        }
    }
}
