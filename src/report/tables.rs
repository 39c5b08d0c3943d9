//! The thesis's tables regenerated: Table 5 (parameters), Table 6 (cases), Table 7
//! (harmonics of the 2-D loop model against experiment).

use super::output::{Cell, Table};
use crate::aero::{FitTable, MomentR, RParabolas};
use crate::flutter::floquet::BranchStability;
use crate::flutter::harmonic_balance::unknown;
use crate::reference::{table6, table7, Coefficient, PitchCase, Table7Source};
use crate::signal::HarmonicSet;

/// Table 6: the oscillation cases (`case,alpha0_deg,alphav_deg,k`).
pub fn table6_table() -> Table {
    let mut t = Table::new(&["case", "alpha0_deg", "alphav_deg", "k"]);
    t.digits = 3;
    for c in table6() {
        t.push(vec![
            (c.case as usize).into(),
            c.motion.alpha0_rad.to_degrees().into(),
            c.motion.alphav_rad.to_degrees().into(),
            c.motion.reduced_frequency.into(),
        ]);
    }
    t
}

/// The published Table 5 value of a parameter, where the thesis prints one
/// (`data/chen1993/table5.csv`).
fn published_table5(
    printed: &[crate::reference::PrintedValue],
    section: &str,
    parameter: &str,
) -> Option<f64> {
    printed
        .iter()
        .find(|p| p.section.as_deref() == Some(section) && p.parameter == parameter)
        .map(|p| p.value)
}

/// Table 5 layout for a fit: `section,parameter,value,table5`, where `table5` is the
/// published value (thesis Table 5) where the thesis prints one.
pub fn table5_table(fit: &FitTable) -> Table {
    let mut t = Table::new(&["section", "parameter", "value", "table5"]);
    t.digits = 4;
    let printed = crate::reference::table5();
    let mut push = |section: &str, parameter: &str, value: Cell| {
        t.push(vec![
            section.into(),
            parameter.into(),
            value,
            published_table5(&printed, section, parameter).into(),
        ]);
    };
    let r_rows = |p: &RParabolas| {
        [
            ("r10", p.r10),
            ("r12", p.r12),
            ("r20", p.r20),
            ("r22", p.r22),
            ("r30", p.r30),
            ("r32", p.r32),
        ]
    };
    for (section, a1, b1, a0, r) in [
        (
            "lift",
            fit.lift.stall_angle_deg,
            fit.lift.post_stall_slope_per_rad,
            fit.lift.slope_per_rad,
            Some(fit.lift.r_parabolas),
        ),
        (
            "moment",
            fit.moment.stall_angle_deg,
            fit.moment.post_stall_slope_per_rad,
            fit.moment.slope_per_rad,
            match fit.moment.r_parabolas {
                MomentR::SameAsLift => None,
                MomentR::Own(p) => Some(p),
            },
        ),
    ] {
        push(section, "slope_per_rad", a0.into());
        push(section, "stall_angle_deg", a1.into());
        push(section, "post_stall_slope_per_rad", b1.into());
        match r {
            Some(p) => {
                let form = match p.r3_form {
                    crate::aero::R3Form::Absolute => "absolute",
                    crate::aero::R3Form::ScaledByR2 => "scaled_by_r2",
                };
                push(section, "r3_form", form.into());
                for (name, v) in r_rows(&p) {
                    push(section, name, v.into());
                }
            }
            None => push(section, "r_parabolas", "lift".into()),
        }
    }
    t
}

/// Which rows a Table 7 row came from, as printed in the `source` column.
fn source_name(s: Table7Source) -> &'static str {
    match s {
        Table7Source::Experimental => "experimental",
        Table7Source::Thesis => "thesis",
    }
}

/// One Table 7 row of the model: the C_L and C_M harmonics of `fit` for a case.
pub fn model_harmonics(fit: &FitTable, case: &PitchCase) -> (HarmonicSet, HarmonicSet) {
    let m = &case.motion;
    let r = fit
        .model()
        .pitch_response(m.alpha0_rad, m.alphav_rad, m.reduced_frequency);
    (r.lift.total, r.moment.total)
}

/// Table 7 for `fit`: for each Table 6 case, the experimental C_L and C_M rows, the thesis's
/// analytical C_L row and this model's C_L and C_M rows
/// (`case,coefficient,alpha0_deg,alphav_deg,k,source,c0,s1,c1,s2,c2`).
pub fn table7_table(fit: &FitTable) -> Table {
    table7_table_of(&|case| model_harmonics(fit, case))
}

/// The Mach number of the thesis's McAlister frames (8019-8023, `shared/data/mcalister1982`
/// `frames.csv`): where a Beddoes-Leishman fit's Table 7 is evaluated.
pub const THESIS_FRAMES_MACH: f64 = 0.035;

/// Table 7 for a Beddoes-Leishman fit, at [`THESIS_FRAMES_MACH`].
pub fn table7_table_beddoes_leishman(
    fit: &crate::aero::beddoes_leishman::BlFit,
) -> crate::error::Result<Table> {
    use crate::aero::beddoes_leishman::PitchRunSettings;
    let model = fit.model_at(THESIS_FRAMES_MACH)?;
    let mut cycles = Vec::new();
    for case in table6() {
        let m = &case.motion;
        let cycle = model.pitch_response(
            m.alpha0_rad,
            m.alphav_rad,
            m.reduced_frequency,
            &PitchRunSettings::default(),
        )?;
        cycles.push((case.case, cycle));
    }
    Ok(table7_table_of(&|case| {
        let (_, c) = cycles
            .iter()
            .find(|(n, _)| *n == case.case)
            .expect("every Table 6 case has its cycle");
        (c.harmonics(|l| l.c_l), c.harmonics(|l| l.c_m))
    }))
}

/// Table 7 with the model rows of `model_harmonics` (C_L, C_M of a case).
fn table7_table_of(model_harmonics: &dyn Fn(&PitchCase) -> (HarmonicSet, HarmonicSet)) -> Table {
    let mut t = Table::new(&[
        "case",
        "coefficient",
        "alpha0_deg",
        "alphav_deg",
        "k",
        "source",
        "c0",
        "s1",
        "c1",
        "s2",
        "c2",
    ]);
    t.digits = 3;
    let printed = table7();
    for case in table6() {
        let (cl, cm) = model_harmonics(&case);
        for (coefficient, model) in [(Coefficient::Cl, cl), (Coefficient::Cm, cm)] {
            let mut rows: Vec<(&str, HarmonicSet)> = printed
                .iter()
                .filter(|r| r.case == case.case && r.coefficient == coefficient)
                .map(|r| (source_name(r.source), r.harmonics))
                .collect();
            rows.push(("model", model));
            for (source, h) in rows {
                let mut row: Vec<Cell> = vec![
                    (case.case as usize).into(),
                    coefficient.name().into(),
                    case.motion.alpha0_rad.to_degrees().into(),
                    case.motion.alphav_rad.to_degrees().into(),
                    case.motion.reduced_frequency.into(),
                    source.into(),
                ];
                row.extend(h.to_array().map(Cell::from));
                t.push(row);
            }
        }
    }
    t
}

/// Table 1 layout for linear results (`method,theodorsen,k,flutter_speed_mps,
/// flutter_frequency_hz,divergence_speed_mps`), followed, when the results are for the thesis
/// wing (`thesis_wing`, see [`crate::structure::Wing::is_chen1993`]), by the printed Table 1
/// values of the same method (`table1_*` columns, empty where the thesis has no such row).
/// For another wing the printed values describe something else, and are left out.
pub fn table1_table(rows: &[crate::flutter::LinearFlutterResult], thesis_wing: bool) -> Table {
    let mut columns = vec![
        "method",
        "theodorsen",
        "k",
        "flutter_speed_mps",
        "flutter_frequency_hz",
        "divergence_speed_mps",
    ];
    if thesis_wing {
        columns.extend([
            "table1_k",
            "table1_flutter_speed_mps",
            "table1_flutter_frequency_hz",
            "table1_divergence_speed_mps",
        ]);
    }
    let mut t = Table::new(&columns);
    t.digits = 3;
    let printed = crate::reference::table1();
    for r in rows {
        let mut row: Vec<Cell> = vec![
            r.method.name().into(),
            r.theodorsen.name().into(),
            r.flutter.reduced_frequency.into(),
            r.flutter.speed_mps.into(),
            r.flutter.frequency_hz.into(),
            r.divergence_speed_mps.into(),
        ];
        if thesis_wing {
            let p = printed.iter().find(|p| {
                p.method == r.method
                    && matches!(
                        r.theodorsen,
                        crate::aero::theodorsen::TheodorsenModel::SingleLag { .. }
                    )
            });
            row.extend([
                p.map(|p| p.k).into(),
                p.map(|p| p.flutter_speed_mps).into(),
                p.map(|p| p.flutter_frequency_hz).into(),
                p.map(|p| p.divergence_speed_mps).into(),
            ]);
        }
        t.push(row);
    }
    t
}

/// Table 3: the modal integrals from the mode shapes (`integral,value,table3`).
pub fn table3_table() -> Table {
    let i = crate::structure::ModalIntegrals::cantilever();
    let mut t = Table::new(&["integral", "value", "table3"]);
    t.digits = 4;
    let printed = crate::reference::table3();
    for (name, v) in [
        ("I1", i.i1),
        ("I2", i.i2),
        ("I3", i.i3),
        ("I4", i.i4),
        ("I5", i.i5),
    ] {
        let p = printed
            .iter()
            .find(|p| p.parameter == name)
            .map(|p| p.value);
        t.push(vec![name.into(), v.into(), p.into()]);
    }
    t
}

/// Static equilibria (`speed_mps,mean_angle_deg,q1o,q2o`).
pub fn statics_table(points: &[crate::flutter::branches::StaticPoint]) -> Table {
    let mut t = Table::new(&["speed_mps", "mean_angle_deg", "q1o", "q2o"]);
    for p in points {
        t.push(vec![
            p.speed_mps.into(),
            p.mean_angle_deg.into(),
            p.q1o.into(),
            p.q2o.into(),
        ]);
    }
    t
}

/// The columns of a cycle's stability (docs/DESIGN.md: `stable`, `floquet_max_abs`; then how it is
/// unstable, where stability changes, and the time-domain orbit's amplitude beside the
/// harmonic balance's).
pub const STABILITY_COLUMNS: [&str; 5] = [
    "stable",
    "floquet_max_abs",
    "stability",
    "stability_change",
    "orbit_amplitude_deg",
];

/// Row `i`'s stability cells (empty where it was not found).
fn stability_cells(stability: &BranchStability, i: usize) -> [Cell; 5] {
    match stability.at(i) {
        // An orbit that is not the balance cycle's: its label says so, and no verdict.
        Some(s) if !s.is_of_the_balance_cycle() => [
            Cell::Empty,
            Cell::Empty,
            s.label().into(),
            Cell::Empty,
            s.orbit.amplitude_deg.into(),
        ],
        Some(s) => [
            s.stable().into(),
            s.max_abs().into(),
            s.label().into(),
            stability
                .changes
                .get(i)
                .copied()
                .flatten()
                .map_or(Cell::Empty, |c| c.name().into()),
            s.orbit.amplitude_deg.into(),
        ],
        None => std::array::from_fn(|_| Cell::Empty),
    }
}

/// A limit-cycle branch (`branch,amplitude_deg,speed_mps,frequency_hz,mean_angle_deg,k,
/// k_alpha,q1o,q2o,q1s,q1c,q2s,q2c,residual`, then the [`STABILITY_COLUMNS`] of each cycle).
pub fn lco_table(
    points: &[crate::flutter::branches::LimitCyclePoint],
    stability: &BranchStability,
) -> Table {
    let mut names = vec![
        "branch",
        "amplitude_deg",
        "speed_mps",
        "frequency_hz",
        "mean_angle_deg",
        "k",
        "k_alpha",
        "q1o",
        "q2o",
        "q1s",
        "q1c",
        "q2s",
        "q2c",
        "residual",
    ];
    names.extend(STABILITY_COLUMNS);
    let mut t = Table::new(&names);
    for (i, lp) in points.iter().enumerate() {
        let p = &lp.point;
        let mut row = vec![
            lp.family.name().into(),
            p.amplitude_deg.into(),
            p.speed_mps.into(),
            p.frequency_hz.into(),
            p.mean_angle_deg.into(),
            p.x[unknown::REDUCED_FREQUENCY].into(),
            p.x[unknown::K_ALPHA].into(),
            p.x[unknown::BENDING_MEAN].into(),
            p.x[unknown::TORSION_MEAN].into(),
            p.x[unknown::BENDING_SINE].into(),
            p.x[unknown::BENDING_COSINE].into(),
            p.q2s.into(),
            0.0.into(),
            p.residual.into(),
        ];
        row.extend(stability_cells(stability, i));
        t.push(row);
    }
    t
}

/// The flutter boundary (`root_angle_deg,branch,speed_mps,frequency_hz,mean_angle_deg`).
/// The boundary table with the band of each row (docs/DESIGN.md: `speed_p05_mps, speed_p50_mps,
/// speed_p95_mps, frequency_p05_hz, frequency_p50_hz, frequency_p95_hz, no_onset_share`, then
/// `family_share`: the share of the draws whose onset is of the row's own cycle family, which
/// the percentiles describe), `bands[i]` being row `i`'s (empty cells where a row has none).
pub fn boundary_table_with_bands(
    families: &[BoundaryRows],
    bands: &[Option<crate::flutter::branches::BoundaryBand>],
) -> Table {
    let base = boundary_table(families);
    // The band columns follow the contract's five, before the stability columns.
    let at = base.columns.len() - STABILITY_COLUMNS.len();
    let mut names: Vec<&str> = base.columns[..at].iter().map(String::as_str).collect();
    names.extend([
        "speed_p05_mps",
        "speed_p50_mps",
        "speed_p95_mps",
        "frequency_p05_hz",
        "frequency_p50_hz",
        "frequency_p95_hz",
        "no_onset_share",
        "family_share",
    ]);
    names.extend(base.columns[at..].iter().map(String::as_str));
    let mut t = Table::new(&names);
    for (row, band) in base.rows.into_iter().zip(bands) {
        let mut row = row;
        let stability = row.split_off(at);
        match band {
            Some(b) => {
                for v in b.speed_mps.iter().chain(&b.frequency_hz) {
                    row.push((*v).into());
                }
                row.push(b.no_onset_share.into());
                row.push(b.family_share.into());
            }
            None => row.extend((0..8).map(|_| Cell::Empty)),
        }
        row.extend(stability);
        t.push(row);
    }
    t
}

/// A boundary table with a last column `note` and a row for each root angle where a family
/// has no boundary point (`missing`: family name, root angle in radians, the reason), its
/// numbers empty and the reason in its note: an angle with no result is never a missing row.
/// `row_notes[i]` is the note of the table's row `i` (empty cells past its end or where empty).
pub fn with_missing_angles(
    table: Table,
    row_notes: &[String],
    missing: &[(String, f64, String)],
) -> Table {
    let mut names: Vec<&str> = table.columns.iter().map(String::as_str).collect();
    names.push("note");
    let width = table.columns.len();
    let mut t = Table::new(&names);
    t.digits = table.digits;
    for (i, mut row) in table.rows.into_iter().enumerate() {
        row.push(match row_notes.get(i) {
            Some(n) if !n.is_empty() => n.clone().into(),
            _ => Cell::Empty,
        });
        t.push(row);
    }
    for (family, root_angle_rad, reason) in missing {
        let mut row: Vec<Cell> = vec![root_angle_rad.to_degrees().into(), family.clone().into()];
        row.extend((2..width).map(|_| Cell::Empty));
        row.push(format!("no boundary point: {reason}").into());
        t.push(row);
    }
    t
}

/// One family's boundary points and their stability: rows of a boundary table.
pub type BoundaryRows<'a> = (
    &'a [crate::flutter::branches::RootAnglePoint],
    &'a BranchStability,
);

/// The boundary table (docs/DESIGN.md: `root_angle_deg,branch,speed_mps,frequency_hz,mean_angle_deg`,
/// then the [`STABILITY_COLUMNS`] of each boundary cycle), one family's rows after another.
pub fn boundary_table(families: &[BoundaryRows]) -> Table {
    let mut names = vec![
        "root_angle_deg",
        "branch",
        "speed_mps",
        "frequency_hz",
        "mean_angle_deg",
    ];
    names.extend(STABILITY_COLUMNS);
    let mut t = Table::new(&names);
    for (i, (p, stability)) in families
        .iter()
        .flat_map(|(points, s)| points.iter().enumerate().map(move |(i, p)| (i, (p, *s))))
    {
        let lp = &p.cycle;
        let mut row = vec![
            p.root_angle_rad.to_degrees().into(),
            lp.family.name().into(),
            lp.point.speed_mps.into(),
            // A static divergence has no frequency (its solve leaves ~1e-38 Hz).
            if lp.family == crate::flutter::branches::CycleKind::Divergence {
                0.0
            } else {
                lp.point.frequency_hz
            }
            .into(),
            lp.point.mean_angle_deg.into(),
        ];
        row.extend(stability_cells(stability, i));
        t.push(row);
    }
    t
}
