//! Properties of the 2-D ONERA harmonic-balance model.

use num_dual::Dual64;
use stallfit::aero::{FitTable, HarmonicMotion};
use stallfit::signal::HarmonicSet;

/// Reconstructed loops: the discrete Fourier coefficients of N uniform loop samples return
/// the harmonic set they were made from (discrete orthogonality, exact for N >= 5).
#[test]
fn reconstructed_loops_return_their_harmonics() {
    let model = FitTable::chen1993_table5().model();
    for (a0, av, k) in [
        (9.8, 9.9, 0.104),
        (14.7, 14.0, 0.104),
        (0.0, 25.0, 0.3),
        (5.0, 2.0, 0.05),
    ] {
        let r = model.pitch_response(f64::to_radians(a0), f64::to_radians(av), k);
        for n in [16, 37, 360] {
            let pts = r.loop_points(n);
            let cl: Vec<f64> = pts.iter().map(|p| p.cl).collect();
            let cm: Vec<f64> = pts.iter().map(|p| p.cm).collect();
            let alpha: Vec<f64> = pts.iter().map(|p| p.alpha_deg.to_radians()).collect();
            let back_cl = HarmonicSet::from_uniform_period(&cl).unwrap();
            let back_cm = HarmonicSet::from_uniform_period(&cm).unwrap();
            let back_alpha = HarmonicSet::from_uniform_period(&alpha).unwrap();
            assert!(back_cl.max_abs_diff(&r.lift.total) < 1e-12);
            assert!(back_cm.max_abs_diff(&r.moment.total) < 1e-12);
            // The pitch motion is the phase reference: α = α0 + αv sin kτ.
            let expect = HarmonicSet {
                c0: a0.to_radians(),
                s1: av.to_radians(),
                ..Default::default()
            };
            assert!(back_alpha.max_abs_diff(&expect) < 1e-12);
        }
    }
}

/// Below stall the model is linear: C_L = a0 C(ik)-lagged response plus apparent mass.
/// Oracle: the quasi-steady limit k -> 0 of eqs 3.2-3.3 is the static slope, C_L = a0 α.
#[test]
fn unstalled_low_frequency_limit_is_the_static_slope() {
    let model = FitTable::chen1993_table5().model();
    let r = model.pitch_response(2f64.to_radians(), 3f64.to_radians(), 1e-7);
    assert!((r.lift.total.c0 - 6.28 * 2f64.to_radians()).abs() < 1e-12);
    assert!((r.lift.total.s1 - 6.28 * 3f64.to_radians()).abs() < 1e-6);
    assert!(r.lift.stall.max_abs_diff(&HarmonicSet::default()) < 1e-15);
    assert!(r.moment.total.max_abs_diff(&HarmonicSet::default()) < 1e-6);
}

/// The generic model evaluated with dual numbers gives the derivative that central
/// differences give (the basis of the exact Jacobians of the fit and the flutter solver).
#[test]
fn dual_numbers_give_the_finite_difference_derivative() {
    let model = FitTable::chen1993_table5().model();
    let dual_model = model.to_scalar::<Dual64>();
    // General pitch + plunge motion; differentiate with respect to each motion component.
    let base = [0.2, 0.15, 0.03, 0.0, 0.1, -0.05];
    let k = 0.2;
    let eval = |x: [f64; 6]| {
        let m = HarmonicMotion {
            theta0_rad: x[0],
            theta_s_rad: x[1],
            theta_c_rad: x[2],
            h0_over_b: x[3],
            hs_over_b: x[4],
            hc_over_b: x[5],
        };
        let r = model.response(&m, k);
        [r.lift.total.to_array(), r.moment.total.to_array()].concat()
    };
    for i in 0..6 {
        let x: Vec<Dual64> = base
            .iter()
            .enumerate()
            .map(|(j, &v)| {
                if i == j {
                    Dual64::from(v).derivative()
                } else {
                    Dual64::from(v)
                }
            })
            .collect();
        let m = HarmonicMotion {
            theta0_rad: x[0],
            theta_s_rad: x[1],
            theta_c_rad: x[2],
            h0_over_b: x[3],
            hs_over_b: x[4],
            hc_over_b: x[5],
        };
        let r = dual_model.response(&m, Dual64::from(k));
        let exact: Vec<f64> = [r.lift.total.to_array(), r.moment.total.to_array()]
            .concat()
            .iter()
            .map(|d| d.eps)
            .collect();
        let h = 1e-6;
        let (mut up, mut dn) = (base, base);
        up[i] += h;
        dn[i] -= h;
        let (fu, fd) = (eval(up), eval(dn));
        for j in 0..10 {
            let fd_deriv = (fu[j] - fd[j]) / (2.0 * h);
            assert!(
                (exact[j] - fd_deriv).abs() < 1e-6 * (1.0 + fd_deriv.abs()),
                "d out[{j}] / d x[{i}]: dual {} vs central difference {fd_deriv}",
                exact[j]
            );
        }
        assert!((r.lift.total.c0.re - eval(base)[0]).abs() < 1e-15);
    }
}
