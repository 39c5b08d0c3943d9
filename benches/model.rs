//! The six-case Table 7 evaluation of the 2-D ONERA model (issue 2: target under 10 µs for all
//! six cases, lift and moment, on the project's 2-core machine), in the thesis's closed form
//! and with r at the instantaneous deviation (Hill's method: the cost of
//! `--r-mode instantaneous` per evaluation).

use criterion::{criterion_group, criterion_main, Criterion};
use stallfit::aero::{AirfoilModel, FitTable, RMode};
use stallfit::reference::table6;
use std::hint::black_box;

fn six_cases(c: &mut Criterion, name: &str, model: AirfoilModel) {
    let cases: Vec<(f64, f64, f64)> = table6()
        .iter()
        .map(|c| {
            let m = c.motion;
            (m.alpha0_rad, m.alphav_rad, m.reduced_frequency)
        })
        .collect();
    c.bench_function(name, |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for &(a0, av, k) in black_box(&cases) {
                let r = model.pitch_response(a0, av, k);
                acc += r.lift.total.c0 + r.moment.total.s1;
            }
            acc
        })
    });
}

fn table7_six_cases(c: &mut Criterion) {
    let model = FitTable::chen1993_table5().model();
    six_cases(c, "table7_six_cases_lift_and_moment", model);
    let varying = AirfoilModel {
        r_mode: RMode::Instantaneous,
        ..model
    };
    six_cases(c, "table7_six_cases_lift_and_moment_varying_r", varying);
}

/// One lift case's stall response by Hill's method with the derivatives a fit's Jacobian
/// takes (10-wide dual numbers seeded on the stall angle, the post-stall slope, the six r's and
/// the mean angle): the cost of one case's row of `--r-mode instantaneous`'s Jacobian.
fn varying_r_jacobian_row(c: &mut Criterion) {
    use num_dual::DualSVec64;
    use stallfit::aero::{stall_response_varying_r, RParabolas};
    type D = DualSVec64<10>;
    let model = FitTable::chen1993_table5().model();
    let (curve, r) = (model.lift.static_curve, model.lift_r);
    let seeded = |i: usize, v: f64| D::from_re(v).derivative(i);
    let mut dual_curve = curve.to_scalar::<D>();
    dual_curve.stall_angle_rad = seeded(0, curve.stall_angle_rad);
    dual_curve.post_stall_slope_per_rad = seeded(1, curve.post_stall_slope_per_rad);
    let dual_r = RParabolas {
        r3_form: r.r3_form,
        r10: seeded(2, r.r10),
        r12: seeded(3, r.r12),
        r20: seeded(4, r.r20),
        r22: seeded(5, r.r22),
        r30: seeded(6, r.r30),
        r32: seeded(7, r.r32),
    };
    // Deep stall: 15 ± 10 deg at k = 0.1 (Table 6's third case is 15 ± 10 deg at 0.1).
    let (a0, av, k) = (
        seeded(8, 15f64.to_radians()),
        D::from(10f64.to_radians()),
        D::from(0.1),
    );
    c.bench_function("varying_r_lift_case_with_10_derivatives", |b| {
        b.iter(|| {
            stall_response_varying_r(
                black_box(&dual_curve),
                &dual_curve,
                black_box(&dual_r),
                a0,
                av,
                k,
            )
        })
    });
}

criterion_group!(benches, table7_six_cases, varying_r_jacobian_row);
criterion_main!(benches);
