//! The not-a-knot cubic interpolating spline: MATLAB's and Octave's `spline` and
//! `interp1(..., 'spline')`, SciPy's `CubicSpline(bc_type='not-a-knot')`.
//!
//! Written here rather than taken from a crate: `ndarray-interp` 0.6's `NotAKnot` boundary
//! gives 0.2657617 rad where Octave and SciPy give 0.2657318 rad on the dos Santos-Marques
//! `alpha_ss` table at M = 0.11789 (non-uniform knots), and the published Beddoes-Leishman
//! parameters are defined by the Octave interpolation.

use super::small_lu::DenseLu;

/// A cubic spline through `(x_i, y_i)` whose third derivative is continuous at the second
/// and the last but one knot ("not-a-knot"); with three knots, the parabola through them,
/// with two, the line.
#[derive(Debug, Clone, PartialEq)]
pub struct NotAKnotSpline {
    x: Vec<f64>,
    y: Vec<f64>,
    /// Second derivatives at the knots.
    curvature: Vec<f64>,
}

/// Why a spline could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SplineError {
    /// Fewer than two knots, or abscissae and ordinates of different lengths.
    #[error("a spline needs at least two knots and as many values as knots ({knots} knots, {values} values)")]
    Shape {
        /// Number of abscissae.
        knots: usize,
        /// Number of ordinates.
        values: usize,
    },
    /// The abscissae do not increase strictly, or a value is not finite.
    #[error("knot {index}: abscissae must increase strictly and every value be finite")]
    Knot {
        /// 0-based index of the first bad knot.
        index: usize,
    },
}

impl NotAKnotSpline {
    /// The spline through the knots `x` (strictly increasing) with values `y`.
    pub fn new(x: &[f64], y: &[f64]) -> Result<Self, SplineError> {
        let n = x.len();
        if n < 2 || y.len() != n {
            return Err(SplineError::Shape {
                knots: n,
                values: y.len(),
            });
        }
        for i in 0..n {
            let increasing = i == 0 || x[i] > x[i - 1];
            if !increasing || !x[i].is_finite() || !y[i].is_finite() {
                return Err(SplineError::Knot { index: i });
            }
        }
        let curvature = if n == 2 {
            vec![0.0; 2]
        } else if n == 3 {
            // Not-a-knot at both inner knots of three: one parabola, constant curvature.
            let (d0, d1) = (slope(x, y, 0), slope(x, y, 1));
            vec![2.0 * (d1 - d0) / (x[2] - x[0]); 3]
        } else {
            curvatures(x, y)
        };
        Ok(Self {
            x: x.to_vec(),
            y: y.to_vec(),
            curvature,
        })
    }

    /// The spline's value at `at`; beyond the knots, the end cubic continued (as MATLAB's
    /// `spline` does).
    pub fn value(&self, at: f64) -> f64 {
        let n = self.x.len();
        let i = self.x[1..n - 1].partition_point(|&k| k <= at);
        let (x0, x1) = (self.x[i], self.x[i + 1]);
        let (m0, m1) = (self.curvature[i], self.curvature[i + 1]);
        let h = x1 - x0;
        let (a, b) = ((x1 - at) / h, (at - x0) / h);
        a * self.y[i]
            + b * self.y[i + 1]
            + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0
    }

    /// The knots' abscissae.
    pub fn knots(&self) -> &[f64] {
        &self.x
    }
}

fn slope(x: &[f64], y: &[f64], i: usize) -> f64 {
    (y[i + 1] - y[i]) / (x[i + 1] - x[i])
}

/// Second derivatives of the not-a-knot spline through four or more knots: continuity of
/// the first derivative at the inner knots, continuity of the third at the second and the
/// last but one.
fn curvatures(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
    let mut a = vec![0.0; n * n];
    let mut rhs = vec![0.0; n];
    a[0] = h[1];
    a[1] = -(h[0] + h[1]);
    a[2] = h[0];
    for i in 1..n - 1 {
        let row = &mut a[i * n..(i + 1) * n];
        row[i - 1] = h[i - 1];
        row[i] = 2.0 * (h[i - 1] + h[i]);
        row[i + 1] = h[i];
        rhs[i] = 6.0 * (slope(x, y, i) - slope(x, y, i - 1));
    }
    let last = &mut a[(n - 1) * n..];
    last[n - 3] = h[n - 2];
    last[n - 2] = -(h[n - 3] + h[n - 2]);
    last[n - 1] = h[n - 3];
    // Strictly increasing knots make the system regular.
    let lu = DenseLu::new(a, n).expect("not-a-knot system of increasing knots is regular");
    lu.solve(&mut rhs);
    rhs
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cubic_is_reproduced_exactly() {
        // Not-a-knot splines reproduce any cubic (de Boor, A Practical Guide to Splines, IV).
        let f = |x: f64| 2.0 - x + 0.5 * x * x - 0.3 * x * x * x;
        let x = [0.0, 0.3, 1.1, 1.5, 2.6, 3.0];
        let y: Vec<f64> = x.iter().map(|&v| f(v)).collect();
        let s = NotAKnotSpline::new(&x, &y).unwrap();
        for at in [-0.5, 0.1, 0.7, 1.3, 2.0, 2.9, 3.4] {
            assert!((s.value(at) - f(at)).abs() < 1e-12, "{at}");
        }
    }

    #[test]
    fn matches_octave_on_the_dos_santos_marques_stall_angle_table() {
        // alpha_ss of their NACA 0012 table (deg) at M 0.035..0.3; the value at M = 0.11789
        // is what their code, run under Octave 7.3, used (shared/reference/bl-dsm2021,
        // 11013401_parameters.csv: 0.2657317522 rad). SciPy's not-a-knot gives the same.
        let m = [0.035, 0.072, 0.110, 0.185, 0.215, 0.25, 0.28, 0.3];
        let deg = [11.9, 13.5, 15.0, 16.1, 16.2, 15.8, 14.6, 13.7f64];
        let rad: Vec<f64> = deg.iter().map(|d| d.to_radians()).collect();
        let s = NotAKnotSpline::new(&m, &rad).unwrap();
        assert!((s.value(0.11789) - 0.2657317522).abs() < 1e-9);
        assert!((s.value(0.035) - 11.9f64.to_radians()).abs() < 1e-15);
    }

    #[test]
    fn bad_knots_are_refused() {
        assert!(NotAKnotSpline::new(&[0.0], &[1.0]).is_err());
        assert!(NotAKnotSpline::new(&[0.0, 0.0, 1.0], &[1.0, 2.0, 3.0]).is_err());
        assert!(NotAKnotSpline::new(&[0.0, 1.0], &[1.0, f64::NAN]).is_err());
        let line = NotAKnotSpline::new(&[0.0, 2.0], &[1.0, 5.0]).unwrap();
        assert!((line.value(1.0) - 3.0).abs() < 1e-15);
    }
}
