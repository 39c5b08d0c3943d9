//! Stall-flutter limit cycles with the Table 5 parameters against the trends of the thesis's
//! Chapter 4 (Figures 11-12) and docs/ERRATA.md.

use stallfit::aero::FitTable;
use stallfit::flutter::branches::{
    flutter_boundary, flutter_onset, limit_cycle_branch, BranchSettings,
};
use stallfit::structure::Wing;

fn setup() -> (Wing, stallfit::aero::AirfoilModel, BranchSettings) {
    (
        Wing::chen1993(),
        FitTable::chen1993_table5().model(),
        BranchSettings::default(),
    )
}

#[test]
fn zero_root_angle_onset_is_the_linear_hbm_flutter_point() {
    // θR = 0 at 1 deg amplitude stays below stall: Table 1's HBM row, 21.70 m/s, 12.95 Hz.
    let (w, a, s) = setup();
    let p = flutter_onset(&w, a, 0.0, 1f64.to_radians(), &s).unwrap();
    assert!(
        (p.point.speed_mps - 21.70).abs() < 0.05 && (p.point.frequency_hz - 12.95).abs() < 0.05,
        "{p:?}"
    );
    assert_eq!(p.family, "torsion");
}

#[test]
fn the_boundary_falls_in_speed_and_rises_toward_the_torsion_frequency() {
    // Chapter 4 / Figure 12: as the root angle grows from 1 to 15 deg the boundary speed
    // falls and its frequency rises toward the 24.6 Hz torsion frequency (Table 4:
    // ω_α = 154.6 rad/s), every point a torsion-type cycle on the static equilibrium.
    let (w, a, s) = setup();
    let angles: Vec<f64> = (1..=15)
        .step_by(2)
        .map(|d| (d as f64).to_radians())
        .collect();
    let pts: Vec<_> = flutter_boundary(&w, a, &angles, 1f64.to_radians(), &s)
        .into_iter()
        .map(|(_, p)| p.unwrap())
        .collect();
    for w in pts.windows(2) {
        assert!(w[1].point.speed_mps < w[0].point.speed_mps, "speed {w:?}");
        assert!(
            w[1].point.frequency_hz > w[0].point.frequency_hz,
            "frequency {w:?}"
        );
    }
    let last = pts.last().unwrap().point;
    assert!(
        last.frequency_hz < 24.7 && last.frequency_hz > 20.0,
        "{last:?}"
    );
    for p in &pts {
        assert_eq!(p.family, "torsion");
        assert!(p.point.residual < 1e-9);
        assert!((p.point.amplitude_deg - 1.0).abs() < 1e-6);
    }
}

#[test]
fn at_one_degree_root_angle_the_branch_turns_back_near_12_degrees() {
    // Chapter 4 / Figure 11: "for the θR = 1° case, the velocity began to decrease at around
    // an oscillation amplitude of 12°" (the oscillation reaches the negative stall angle).
    let (w, a, s) = setup();
    let b = limit_cycle_branch(
        &w,
        a,
        1f64.to_radians(),
        16f64.to_radians(),
        0.5f64.to_radians(),
        &s,
    )
    .unwrap();
    let top = b
        .iter()
        .max_by(|x, y| x.point.speed_mps.total_cmp(&y.point.speed_mps))
        .unwrap();
    assert!(
        (10.5..13.5).contains(&top.point.amplitude_deg),
        "speed peaks at {:?}",
        top.point
    );
    assert!(b.last().unwrap().point.speed_mps < top.point.speed_mps - 0.5);
    assert!(b
        .iter()
        .all(|p| p.point.residual < 1e-9 && p.family == "torsion"));
}

#[test]
fn deep_in_stall_the_speed_is_nearly_constant_at_small_amplitude() {
    // Chapter 4 / Figure 11: at θR = 10° and 15° "at low oscillation amplitude, the velocity
    // is constant up to a point": the oscillation stays inside the stalled range. Within 1 %
    // from 1 to 3 deg amplitude; then the speed rises with amplitude.
    let (w, a, s) = setup();
    for tr in [10.0f64, 15.0] {
        let b = limit_cycle_branch(
            &w,
            a,
            tr.to_radians(),
            12f64.to_radians(),
            1f64.to_radians(),
            &s,
        )
        .unwrap();
        let u1 = b[0].point.speed_mps;
        let u3 = b[2].point.speed_mps;
        assert!((u3 - u1).abs() < 0.01 * u1, "θR {tr}: {u1} -> {u3}");
        assert!(b.last().unwrap().point.speed_mps > u1 + 0.1, "θR {tr}");
    }
}

#[test]
fn cubic_torsion_stiffening_raises_the_limit_cycle_speed() {
    // Appendix F: a hardening torsion spring (C_N of the order of 20) stiffens the wing at
    // finite amplitude, so the same limit-cycle amplitude needs a higher speed.
    let (w, a, s) = setup();
    let mut stiff = w.clone();
    stiff.cubic_torsion_stiffness = 20.0;
    let soft = limit_cycle_branch(
        &w,
        a,
        5f64.to_radians(),
        6f64.to_radians(),
        2f64.to_radians(),
        &s,
    )
    .unwrap();
    let hard = limit_cycle_branch(
        &stiff,
        a,
        5f64.to_radians(),
        6f64.to_radians(),
        2f64.to_radians(),
        &s,
    )
    .unwrap();
    let (us, uh) = (soft.last().unwrap().point, hard.last().unwrap().point);
    assert!((us.amplitude_deg - uh.amplitude_deg).abs() < 0.5);
    assert!(
        uh.speed_mps > us.speed_mps,
        "C_N = 20: {} m/s against {} m/s",
        uh.speed_mps,
        us.speed_mps
    );
}

#[test]
fn every_shipped_fit_file_runs_through_the_flutter_solver() {
    // The published Table 5 set and the refit of Table 7 give torsion-type boundary points at
    // 5 deg root angle with converged residuals. The HARM7d1 set (with the listing's own
    // wing) gives its linear flutter point and its static path; its limit cycles are not
    // found on the static path at 5 deg, neither by the damping march nor by the seeds
    // (docs/ERRATA.md: with those constants the boundary does not show the Chapter 4 trends),
    // and the search says so instead of guessing.
    let s = BranchSettings::default();
    for fit in [
        FitTable::chen1993_table5(),
        FitTable::from_toml_str(
            include_str!("../fits/naca0012-chen1993-refit.toml"),
            std::path::Path::new("r"),
        )
        .unwrap(),
    ] {
        let p = flutter_onset(
            &Wing::chen1993(),
            fit.model(),
            5f64.to_radians(),
            1f64.to_radians(),
            &s,
        )
        .unwrap_or_else(|e| panic!("{}: {e}", fit.name));
        assert!(
            p.point.residual < 1e-9 && p.family == "torsion",
            "{}: {p:?}",
            fit.name
        );
        assert!(
            p.point.speed_mps > 5.0 && p.point.speed_mps < 40.0,
            "{}: {p:?}",
            fit.name
        );
    }
    let harm_wing = Wing::chen1993_harm7d1();
    let harm = FitTable::chen1993_harm7d1().model();
    let lin = stallfit::flutter::harmonic_balance::linear_hbm_flutter(&harm_wing, harm).unwrap();
    assert!(
        lin.residual < 1e-9 && lin.speed_mps > 15.0 && lin.speed_mps < 30.0,
        "{lin:?}"
    );
    let speeds: Vec<f64> = (1..=40).map(|i| i as f64).collect();
    assert_eq!(
        stallfit::flutter::branches::statics(&harm_wing, harm, 5f64.to_radians(), &speeds)
            .unwrap()
            .len(),
        40
    );
    let e = flutter_onset(&harm_wing, harm, 5f64.to_radians(), 1f64.to_radians(), &s)
        .unwrap_err()
        .to_string();
    assert!(e.contains("nothing found below 40 m/s"), "{e}");
}

#[test]
fn arclength_continuation_follows_the_same_branch_through_the_speed_maximum() {
    // Oracle: the branch continued in amplitude. Each arclength point, re-solved by Newton at
    // its own amplitude from the nearest point of the amplitude-continued branch, is the same
    // solution (speed within 1e-8 m/s); the path passes the θR = 1 deg speed maximum near
    // 12 deg (thesis Chapter 4).
    use stallfit::flutter::branches::arclength_branch;
    use stallfit::flutter::harmonic_balance::FlutterModel;
    use stallfit::numeric::newton::NewtonSettings;
    let (w, a, s) = setup();
    let tr = 1f64.to_radians();
    let natural =
        limit_cycle_branch(&w, a, tr, 16f64.to_radians(), 0.25f64.to_radians(), &s).unwrap();
    let model = FlutterModel::new(&w, a, tr).unwrap();
    let arc = arclength_branch(
        &model,
        &natural[0].point,
        &natural[1].point,
        0.01,
        400,
        15f64.to_radians(),
        1e-10,
    )
    .unwrap();
    assert!(arc.last().unwrap().point.amplitude_deg > 15.0);
    for p in &arc {
        assert!(p.point.residual < 1e-9);
        let near = natural
            .iter()
            .min_by(|x, y| {
                (x.point.q2s - p.point.q2s)
                    .abs()
                    .total_cmp(&(y.point.q2s - p.point.q2s).abs())
            })
            .unwrap();
        let again = model
            .solve(near.point.x, p.point.q2s, NewtonSettings::new(1e-11, 60))
            .unwrap();
        assert!(
            (again.speed_mps - p.point.speed_mps).abs() < 1e-8,
            "at {} deg",
            p.point.amplitude_deg
        );
    }
    let top = arc
        .iter()
        .max_by(|x, y| x.point.speed_mps.total_cmp(&y.point.speed_mps))
        .unwrap();
    assert!(
        (10.5..13.5).contains(&top.point.amplitude_deg),
        "{:?}",
        top.point
    );
    assert!(arc.last().unwrap().point.speed_mps < top.point.speed_mps - 0.5);
}

#[test]
fn a_sharp_turn_is_passed_by_arclength_continuation() {
    // With the shipped refit of the Table 7 experimental harmonics the θR = 1 deg branch turns
    // sharply near 13.5 deg (the speed falls from 21 to 18 m/s within half a degree) and
    // continuation in the amplitude stops there; `limit_cycle_branch` must switch to
    // pseudo-arclength (its points leave the 0.5-deg amplitude grid) and reach 20 deg, every
    // point a solution of eqs 3.144-3.149 (residual below 1e-9, issue 5).
    let wing = Wing::chen1993();
    let fit = FitTable::from_path(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fits/naca0012-chen1993-refit.toml"),
    )
    .unwrap();
    let branch = limit_cycle_branch(
        &wing,
        fit.model(),
        1f64.to_radians(),
        20f64.to_radians(),
        0.5f64.to_radians(),
        &BranchSettings::default(),
    )
    .unwrap();
    let last = branch.last().unwrap().point;
    assert!(last.amplitude_deg >= 20.0, "{last:?}");
    assert!(branch.iter().all(|p| p.point.residual < 1e-9));
    let off_grid = branch
        .iter()
        .filter(|p| {
            ((p.point.amplitude_deg / 0.5).round() * 0.5 - p.point.amplitude_deg).abs() > 1e-6
        })
        .count();
    assert!(off_grid >= 2, "no arclength points in {branch:?}");
    // The amplitude-grid points are exactly on the grid (αv as the given parameter).
    assert!(branch
        .iter()
        .take(20)
        .all(
            |p| ((p.point.amplitude_deg / 0.5).round() * 0.5 - p.point.amplitude_deg).abs() < 1e-9
        ));
}

#[test]
fn the_bending_family_lives_in_deep_stall_near_3_hz() {
    // docs/ERRATA.md: besides the torsion-dominated cycles, eqs 3.144-3.149 have bending-type
    // roots near 3 Hz that come from the negative plunge damping of deep stall (b1 = 8.3 >
    // a0L = 6.28 in Table 5). So a bending-type onset must (a) oscillate below the
    // 4.3 Hz bending frequency (Table 4: ω_h = 27.02 rad/s) and near 3 Hz, (b) sit on a
    // static equilibrium whose stall-station angle is beyond the 10 deg stall angle, and
    // (c) not exist at θR = 0, where the static equilibrium stays below stall.
    use stallfit::flutter::branches::{flutter_onset_of, statics, BranchFamily};
    let (w, a, s) = setup();
    for root_deg in [2.0f64, 10.0, 15.0] {
        let root = root_deg.to_radians();
        let p =
            flutter_onset_of(&w, a, root, 1f64.to_radians(), BranchFamily::Bending, &s).unwrap();
        assert_eq!(p.family, "bending");
        assert!(p.point.residual < 1e-9);
        assert!(
            (2.5..4.3).contains(&p.point.frequency_hz),
            "θR = {root_deg}: {} Hz",
            p.point.frequency_hz
        );
        // The static equilibrium reached from low speed, at the onset speed.
        let mut speeds: Vec<f64> = (1..)
            .map(|i| 0.5 * i as f64)
            .take_while(|&u| u < p.point.speed_mps)
            .collect();
        speeds.push(p.point.speed_mps);
        let st = *statics(&w, a, root, &speeds).unwrap().last().unwrap();
        assert!(st.mean_angle_deg > 10.0, "θR = {root_deg}: {st:?}");
        assert!((p.point.mean_angle_deg - st.mean_angle_deg).abs() < 0.5);
    }
    // At θR = 0 the family has no limit cycle: its branch ends in the static divergence,
    // which is reported labelled as such (frequency zero, at the static divergence speed:
    // Table 1 gives 20.82-20.86 m/s by its four methods), or not at all.
    match flutter_onset_of(&w, a, 0.0, 1f64.to_radians(), BranchFamily::Bending, &s) {
        Ok(p) => {
            assert_eq!(p.family, "divergence", "{p:?}");
            assert!((20.80..20.88).contains(&p.point.speed_mps), "{p:?}");
        }
        Err(none) => assert!(none.to_string().contains("bending limit cycle"), "{none}"),
    }
}

#[test]
fn continuation_in_root_angle_meets_the_boundary_on_its_grid() {
    // Pseudo-arclength continuation in root angle from the 1-deg onset at θR = 1 deg must
    // land, at every grid angle up to 15 deg, on the cycle the per-angle onset search finds
    // there (two independent routes to the same solution of eqs 3.144-3.149: within 1e-6
    // relative), with the Chapter 4 trend (speed falls, frequency rises) along the way.
    let (w, a, s) = setup();
    let (branch, end) = stallfit::flutter::branches::root_angle_branch(
        &w,
        a,
        1f64.to_radians(),
        stallfit::flutter::branches::RootAngleGrid {
            from_rad: 1f64.to_radians(),
            to_rad: 15f64.to_radians(),
            step_rad: 1f64.to_radians(),
        },
        stallfit::flutter::branches::BranchFamily::Torsion,
        &s,
    )
    .unwrap();
    assert!(end.is_none(), "{end:?}");
    assert_eq!(branch.len(), 15);
    for (i, p) in branch.iter().enumerate() {
        let theta = (1.0 + i as f64).to_radians();
        assert!((p.root_angle_rad - theta).abs() < 1e-12);
        let q = p.cycle.point;
        assert!(
            q.residual < 1e-9 && (q.amplitude_deg - 1.0).abs() < 1e-6,
            "{q:?}"
        );
        let onset = flutter_onset(&w, a, theta, 1f64.to_radians(), &s)
            .unwrap()
            .point;
        assert!(
            (q.speed_mps - onset.speed_mps).abs() < 1e-6 * onset.speed_mps
                && (q.frequency_hz - onset.frequency_hz).abs() < 1e-6 * onset.frequency_hz,
            "{} deg: {q:?} vs {onset:?}",
            i + 1
        );
    }
    for p in branch.windows(2) {
        assert!(p[1].cycle.point.speed_mps < p[0].cycle.point.speed_mps);
        assert!(p[1].cycle.point.frequency_hz > p[0].cycle.point.frequency_hz);
    }
}

#[test]
fn continuation_in_root_angle_passes_a_turning_point() {
    // With the HARM7d1 constants the 1-deg torsion cycle followed from θR = 1 deg reaches a
    // largest root angle between 4 and 5 deg and turns back at higher speed: the grid angle
    // 4 deg is met twice, by two distinct converged cycles of the same amplitude, the second
    // faster (from there on the speed grows along the branch).
    let (w, _, s) = setup();
    let harm = FitTable::chen1993_harm7d1().model();
    let (branch, _) = stallfit::flutter::branches::root_angle_branch(
        &w,
        harm,
        1f64.to_radians(),
        stallfit::flutter::branches::RootAngleGrid {
            from_rad: 1f64.to_radians(),
            to_rad: 10f64.to_radians(),
            step_rad: 1f64.to_radians(),
        },
        stallfit::flutter::branches::BranchFamily::Torsion,
        &s,
    )
    .unwrap();
    let degs: Vec<f64> = branch
        .iter()
        .map(|p| p.root_angle_rad.to_degrees())
        .collect();
    let at4: Vec<_> = branch
        .iter()
        .filter(|p| (p.root_angle_rad.to_degrees() - 4.0).abs() < 1e-9)
        .map(|p| p.cycle.point)
        .collect();
    assert_eq!(at4.len(), 2, "{degs:?}");
    assert!(degs.iter().all(|&d| d < 5.0), "{degs:?}");
    assert!(at4[1].speed_mps > at4[0].speed_mps + 1.0, "{at4:?}");
    for p in &branch {
        assert!(p.cycle.point.residual < 1e-9);
        assert!((p.cycle.point.amplitude_deg - 1.0).abs() < 1e-6);
    }
    let turn = degs.iter().position(|&d| (d - 4.0).abs() < 1e-9).unwrap();
    for p in branch[turn..].windows(2) {
        assert!(
            p[1].cycle.point.speed_mps > p[0].cycle.point.speed_mps,
            "{degs:?}"
        );
    }
}

#[test]
fn near_zero_root_angle_the_static_path_passes_divergence_through_stall() {
    // At θR = 0.25 deg the static twist grows fast near the HBM divergence speed (Table 1:
    // 20.86 m/s), but stall limits it: an imperfect bifurcation, whose main branch goes on
    // without a fold. (A 0.5 m/s step used to jump off it and the search reported the path
    // as ended.) The 1-deg cycle then appears on it, between the 0.5-deg onset and the
    // symmetric wing's flutter speed (Table 1: 21.70 m/s), as the boundary falls with root
    // angle (thesis Figure 12).
    let (w, a, s) = setup();
    let at = |deg: f64| {
        flutter_onset(&w, a, deg.to_radians(), 1f64.to_radians(), &s)
            .unwrap_or_else(|e| panic!("{deg} deg: {e}"))
            .point
            .speed_mps
    };
    let (quarter, half) = (at(0.25), at(0.5));
    assert!(half < quarter && quarter < 21.70, "{half} {quarter}");
}
