use stallfit::fit::static_fit::*;
fn main() {
    for f in ["frame_13205_cl_alpha.csv", "frame_13205_cm_alpha.csv"] {
        let p = read_polar(std::path::Path::new(&format!(
            "../shared/data/mcalister1982/{f}"
        )))
        .unwrap();
        let (_, c) = &p.coefficients[0];
        let r = fit_static_curve(
            &p.alpha_rad,
            c,
            if f.contains("cm") {
                Some(12f64.to_radians())
            } else {
                None
            },
            if f.contains("cl") { Some(0.01) } else { None },
        )
        .unwrap();
        println!(
            "{f} a0 {:.3} a1 {:.2} deg b1 {:.3} se {:?} rms {:.4} {}",
            r.curve.slope_per_rad,
            r.curve.stall_angle_rad.to_degrees(),
            r.curve.post_stall_slope_per_rad,
            r.standard_errors,
            r.rms_residual,
            r.status
        );
    }
}
