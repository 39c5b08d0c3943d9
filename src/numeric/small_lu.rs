//! LU factorisation and solves of small dense systems on the stack, through faer's in-place
//! partial-pivoting LU: the Newton steps of the harmonic balance solve 6×6 and 7×7 systems
//! millions of times, and the owned `Mat` API would allocate four times per step. Hill's
//! systems (a size known at run time, solved by the matrix and by its transpose) take
//! [`DenseLu`].

use faer::dyn_stack::MemStack;
use faer::linalg::lu::partial_pivoting::factor;
use faer::{MatMut, Par};
use std::mem::MaybeUninit;

/// The LU factors of an `N × N` matrix (row-major, on the stack) with its row permutation.
#[derive(Debug, Clone, Copy)]
pub struct SmallLu<const N: usize> {
    factors: [[f64; N]; N],
    perm: [usize; N],
    perm_inv: [usize; N],
}

/// Scratch big enough for the permutations of a system of up to 16 unknowns.
const SCRATCH: usize = 1024;

impl<const N: usize> SmallLu<N> {
    /// Factors `a` (rows of the matrix). Returns `None` when a pivot is zero or not finite.
    pub fn new(a: [[f64; N]; N]) -> Option<Self> {
        let mut lu = Self {
            factors: a,
            perm: [0; N],
            perm_inv: [0; N],
        };
        let mut buf = [MaybeUninit::<u8>::uninit(); SCRATCH];
        let stack = MemStack::new(&mut buf);
        let m = MatMut::from_row_major_slice_mut(lu.factors.as_flattened_mut(), N, N);
        factor::lu_in_place(
            m,
            &mut lu.perm,
            &mut lu.perm_inv,
            Par::Seq,
            stack,
            Default::default(),
        );
        let ok = (0..N).all(|i| {
            let p = lu.factors[i][i];
            p.is_finite() && p != 0.0
        });
        ok.then_some(lu)
    }

    /// Solves `A x = b`: the row permutation, then the two triangular substitutions with the
    /// unit lower factor and the upper one, written out for the fixed `N` (for a 6×6 or 7×7
    /// system these 2N² operations cost less than the dispatch of faer's general triangular
    /// solves, which were a sixth of a limit-cycle branch's time; the factorisation, with its
    /// pivot search, stays faer's).
    pub fn solve(&self, b: [f64; N]) -> [f64; N] {
        let f = &self.factors;
        // P A = L U with row i of P A the row perm[i] of A.
        let mut x: [f64; N] = std::array::from_fn(|i| b[self.perm[i]]);
        for i in 0..N {
            let mut v = x[i];
            for j in 0..i {
                v -= f[i][j] * x[j];
            }
            x[i] = v;
        }
        for i in (0..N).rev() {
            let mut v = x[i];
            for j in i + 1..N {
                v -= f[i][j] * x[j];
            }
            x[i] = v / f[i][i];
        }
        x
    }

    /// [`SmallLu::solve`] by faer's own triangular solves (the reference the written-out
    /// substitution is tested against).
    #[cfg(test)]
    fn solve_by_faer(&self, b: [f64; N]) -> [f64; N] {
        use faer::linalg::lu::partial_pivoting::solve;
        use faer::MatRef;
        let mut x = b;
        let mut buf = [MaybeUninit::<u8>::uninit(); SCRATCH];
        let stack = MemStack::new(&mut buf);
        let f = MatRef::from_row_major_slice(self.factors.as_flattened(), N, N);
        // The permutation arrays come from `lu_in_place`, so they are valid.
        let perm = faer::perm::PermRef::new_checked(&self.perm, &self.perm_inv, N);
        let rhs = MatMut::from_column_major_slice_mut(&mut x, N, 1);
        solve::solve_in_place(f, f, perm, rhs, Par::Seq, stack);
        x
    }
}

/// The LU factors of an `n × n` matrix whose size is known at run time (Hill's systems of
/// `2N + 1` unknowns), row-major on the heap, with solves by the matrix and by its
/// transpose. The partial-pivoting elimination is written out as well: at 17 unknowns faer's
/// recursive LU and its dispatch took 8 % of Hill's evaluation in plain numbers (perf), more
/// than the elimination's 1 600 multiplications.
#[derive(Debug, Clone)]
pub struct DenseLu {
    n: usize,
    factors: Vec<f64>,
    perm: Vec<usize>,
}

impl DenseLu {
    /// Factors the `n × n` matrix `a` (row-major, `n²` entries). `None` when a pivot is zero
    /// or not finite, or `a` is not `n × n`.
    pub fn new(mut a: Vec<f64>, n: usize) -> Option<Self> {
        if a.len() != n * n {
            return None;
        }
        // Row pivoting by the largest magnitude, eliminating below each pivot.
        let mut perm: Vec<usize> = (0..n).collect();
        for col in 0..n {
            let pivot =
                (col..n).max_by(|&i, &j| a[i * n + col].abs().total_cmp(&a[j * n + col].abs()))?;
            let p = a[pivot * n + col];
            if p == 0.0 || !p.is_finite() {
                return None;
            }
            if pivot != col {
                for j in 0..n {
                    a.swap(pivot * n + j, col * n + j);
                }
                perm.swap(pivot, col);
            }
            let (upper, lower) = a.split_at_mut((col + 1) * n);
            let pivot_row = &upper[col * n..];
            for row in lower.chunks_exact_mut(n) {
                let factor = row[col] / p;
                row[col] = factor;
                for (x, u) in row[col + 1..].iter_mut().zip(&pivot_row[col + 1..]) {
                    *x -= factor * u;
                }
            }
        }
        Some(Self {
            n,
            factors: a,
            perm,
        })
    }

    /// The magnitudes of the pivots (the diagonal of `U`), in elimination order.
    pub fn pivots(&self) -> impl Iterator<Item = f64> + '_ {
        (0..self.n).map(|i| self.factors[i * self.n + i].abs())
    }

    /// Solves `A x = b` in place (`b` of length `n`).
    pub fn solve(&self, b: &mut [f64]) {
        let (n, f) = (self.n, &self.factors);
        // P A = L U with row i of P A the row perm[i] of A.
        let mut x: Vec<f64> = self.perm.iter().map(|&p| b[p]).collect();
        for i in 0..n {
            let row = &f[i * n..i * n + i];
            x[i] -= row.iter().zip(&x[..i]).map(|(l, v)| l * v).sum::<f64>();
        }
        for i in (0..n).rev() {
            let row = &f[i * n + i + 1..(i + 1) * n];
            let s: f64 = row.iter().zip(&x[i + 1..]).map(|(u, v)| u * v).sum();
            x[i] = (x[i] - s) / f[i * n + i];
        }
        b.copy_from_slice(&x);
    }

    /// Solves `Aᵀ y = b` in place: with `A = Pᵀ L U`, `Aᵀ = Uᵀ Lᵀ P`, so `Uᵀ z = b` forward,
    /// `Lᵀ w = z` backward, and `y = Pᵀ w`.
    pub fn solve_transpose(&self, b: &mut [f64]) {
        let (n, f) = (self.n, &self.factors);
        let mut z = b.to_vec();
        for i in 0..n {
            let s: f64 = (0..i).map(|j| f[j * n + i] * z[j]).sum();
            z[i] = (z[i] - s) / f[i * n + i];
        }
        for i in (0..n).rev() {
            let s: f64 = (i + 1..n).map(|j| f[j * n + i] * z[j]).sum();
            z[i] -= s;
        }
        for (i, &p) in self.perm.iter().enumerate() {
            b[p] = z[i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dense_lu_solves_by_the_matrix_and_its_transpose() {
        // A 9×9 system that needs row exchanges; its exact solution x is chosen and the right-
        // hand sides built from it (A x and Aᵀ x), so both solves must return x (1e-12).
        let n = 9;
        let a: Vec<f64> = (0..n * n)
            .map(|k| {
                let (i, j) = ((k / n) as f64, (k % n) as f64);
                (0.9 * i + 1.7 * j * j).cos()
                    + if (2 * (k / n) + k % n) % n == 0 {
                        3.0
                    } else {
                        0.0
                    }
            })
            .collect();
        let x: Vec<f64> = (0..n).map(|i| 1.0 - 0.5 * i as f64).collect();
        let mut by_a: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| a[i * n + j] * x[j]).sum())
            .collect();
        let mut by_at: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| a[j * n + i] * x[j]).sum())
            .collect();
        let lu = DenseLu::new(a, n).unwrap();
        lu.solve(&mut by_a);
        lu.solve_transpose(&mut by_at);
        for i in 0..n {
            assert!((by_a[i] - x[i]).abs() < 1e-12, "{by_a:?}");
            assert!((by_at[i] - x[i]).abs() < 1e-12, "{by_at:?}");
        }
        assert!(DenseLu::new(vec![1.0, 2.0, 2.0, 4.0], 2).is_none());
    }

    #[test]
    fn solves_a_system_that_needs_pivoting() {
        // A zero leading pivot forces a row exchange; the solution is known exactly.
        let a = [[0.0, 2.0, 1.0], [1.0, 1.0, 0.0], [3.0, 0.0, 1.0]];
        let x = [1.0, -2.0, 3.0];
        let b: [f64; 3] = std::array::from_fn(|i| (0..3).map(|j| a[i][j] * x[j]).sum());
        let got = SmallLu::new(a).unwrap().solve(b);
        for (g, e) in got.iter().zip(x) {
            assert!((g - e).abs() < 1e-14, "{got:?}");
        }
        assert!(SmallLu::new([[1.0, 2.0], [2.0, 4.0]]).is_none());
    }

    #[test]
    fn the_written_out_solve_is_faers() {
        // A 7×7 system whose pivots need row exchanges at several steps: the substitution
        // agrees with faer's triangular solves to rounding (1e-13 relative).
        let a: [[f64; 7]; 7] = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let (x, y) = (i as f64, j as f64);
                (1.3 * x + 0.7 * y * y).sin() + if (i + 3 * j) % 7 == 0 { 4.0 } else { 0.0 }
            })
        });
        let b: [f64; 7] = std::array::from_fn(|i| 1.0 + i as f64);
        let lu = SmallLu::new(a).unwrap();
        let (mine, faers) = (lu.solve(b), lu.solve_by_faer(b));
        for (m, f) in mine.iter().zip(faers) {
            assert!(
                (m - f).abs() <= 1e-13 * f.abs().max(1.0),
                "{mine:?} {faers:?}"
            );
        }
        // And it solves the system.
        for (row, bi) in a.iter().zip(b) {
            let r: f64 = row.iter().zip(&mine).map(|(u, v)| u * v).sum();
            assert!((r - bi).abs() < 1e-12, "{r} {bi}");
        }
    }
}
