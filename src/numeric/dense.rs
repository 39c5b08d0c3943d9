//! A dense linear solve in any dual-number scalar: Gaussian elimination with partial pivoting
//! chosen on the real parts, so that the derivative parts follow the same elimination (the
//! forward-mode derivative of the solution, exactly). For the small systems of the varying-r
//! stall response (a few dozen unknowns), where faer's `f64` kernels cannot carry duals.

use num_dual::DualNum;

/// Solves `a x = b` in place: `a` is `n × n` row-major, `b` has length `n` and receives `x`.
/// Returns `None` when a pivot's real part is zero or not finite (a singular system).
pub fn solve_in_place<T: DualNum<Primitive = f64> + Copy>(a: &mut [T], b: &mut [T]) -> Option<()> {
    let n = b.len();
    debug_assert_eq!(a.len(), n * n);
    for col in 0..n {
        let pivot = (col..n).max_by(|&i, &j| {
            a[i * n + col]
                .re()
                .abs()
                .total_cmp(&a[j * n + col].re().abs())
        })?;
        let p = a[pivot * n + col];
        if p.re() == 0.0 || !p.re().is_finite() {
            return None;
        }
        if pivot != col {
            for j in 0..n {
                a.swap(pivot * n + j, col * n + j);
            }
            b.swap(pivot, col);
        }
        let inv = a[col * n + col].recip();
        for i in col + 1..n {
            let factor = a[i * n + col] * inv;
            for j in col + 1..n {
                let v = a[col * n + j];
                a[i * n + j] -= factor * v;
            }
            let v = b[col];
            b[i] -= factor * v;
        }
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for j in i + 1..n {
            s -= a[i * n + j] * b[j];
        }
        b[i] = s / a[i * n + i];
    }
    Some(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::Dual64;

    #[test]
    fn solves_and_differentiates() {
        // A 3×3 system with a zero leading pivot (the pivoting must swap) whose solution is
        // known: x = (1, -2, 3). The derivative of x in a parameter t entering a[0][1] as
        // 1 + t is, by implicit differentiation, dx/dt = -A⁻¹ (dA/dt) x, checked against a
        // central difference of the f64 solve.
        let build = |t: Dual64| {
            let one = Dual64::from(1.0);
            let a = vec![
                Dual64::from(0.0),
                one + t,
                Dual64::from(2.0),
                Dual64::from(4.0),
                Dual64::from(1.0),
                Dual64::from(-1.0),
                Dual64::from(1.0),
                Dual64::from(3.0),
                Dual64::from(1.0),
            ];
            a
        };
        let x_true = [1.0, -2.0, 3.0];
        let a0 = build(Dual64::from(0.0));
        let mut b: Vec<Dual64> = (0..3)
            .map(|i| (0..3).map(|j| a0[i * 3 + j] * x_true[j]).sum())
            .collect();
        let mut a = build(Dual64::from(0.0).derivative());
        solve_in_place(&mut a, &mut b).unwrap();
        let solve_f64 = |t: f64| {
            let mut a: Vec<f64> = build(Dual64::from(t)).iter().map(|v| v.re).collect();
            let mut b: Vec<f64> = (0..3)
                .map(|i| (0..3).map(|j| a0[i * 3 + j].re * x_true[j]).sum())
                .collect();
            solve_in_place(&mut a, &mut b).unwrap();
            b
        };
        let (hi, lo) = (solve_f64(1e-6), solve_f64(-1e-6));
        for i in 0..3 {
            assert!((b[i].re - x_true[i]).abs() < 1e-14);
            let fd = (hi[i] - lo[i]) / 2e-6;
            assert!((b[i].eps - fd).abs() < 1e-8, "{} vs {fd}", b[i].eps);
        }
        let mut singular = vec![1.0, 2.0, 2.0, 4.0];
        assert!(solve_in_place(&mut singular, &mut [1.0, 1.0]).is_none());
    }
}
