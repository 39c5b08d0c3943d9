//! The `model` command's output: harmonics or loops of the 2-D ONERA or Beddoes-Leishman model.

use super::output::{Cell, Table};
use crate::aero::beddoes_leishman::{BlLoads, PitchCycle};
use crate::aero::{FitTable, PitchOscillation};
use crate::signal::Coefficient;

/// C_L and C_M harmonics of `fit` for a pure-pitch oscillation
/// (`coefficient,c0,s1,c1,s2,c2`, one row each for `cl` and `cm`).
pub fn model_harmonics_table(fit: &FitTable, osc: &PitchOscillation) -> Table {
    let r = fit
        .model()
        .pitch_response(osc.alpha0_rad, osc.alphav_rad, osc.reduced_frequency);
    let mut t = Table::new(&["coefficient", "c0", "s1", "c1", "s2", "c2"]);
    for (coefficient, h) in [
        (Coefficient::Cl, r.lift.total),
        (Coefficient::Cm, r.moment.total),
    ] {
        let mut row = vec![Cell::from(coefficient.name())];
        row.extend(h.to_array().map(Cell::from));
        t.push(row);
    }
    t
}

/// Most points of a reconstructed loop (`model --loop`): a million points draw any loop.
pub const MAX_LOOP_POINTS: usize = 1_000_000;

/// `n` points of the reconstructed loop over one cycle (`phase_deg,alpha_deg,cl,cm`).
pub fn model_loop_table(fit: &FitTable, osc: &PitchOscillation, n: usize) -> Table {
    let r = fit
        .model()
        .pitch_response(osc.alpha0_rad, osc.alphav_rad, osc.reduced_frequency);
    let mut t = Table::new(&["phase_deg", "alpha_deg", "cl", "cm"]);
    for p in r.loop_points(n) {
        t.push(vec![
            p.phase_deg.into(),
            p.alpha_deg.into(),
            p.cl.into(),
            p.cm.into(),
        ]);
    }
    t
}

/// The columns of a synthetic record: `phase_deg,alpha_deg,cl,cm` (phase layout),
/// `time_s,alpha_deg,cl,cm` (time layout) or `alpha_deg,cl,cm` (traced loop).
pub fn synth_columns(layout: crate::aero::SynthLayout) -> &'static [&'static str] {
    use crate::aero::SynthLayout;
    match layout {
        SynthLayout::Phase => &["phase_deg", "alpha_deg", "cl", "cm"],
        SynthLayout::Time { .. } => &["time_s", "alpha_deg", "cl", "cm"],
        SynthLayout::Traced => &["alpha_deg", "cl", "cm"],
    }
}

/// One sample of a synthetic record as a row of [`synth_columns`].
pub fn synth_row(s: &crate::aero::SynthSample, layout: crate::aero::SynthLayout) -> Vec<Cell> {
    use crate::aero::SynthLayout;
    let mut row: Vec<Cell> = match layout {
        SynthLayout::Phase => vec![s.phase_rad.to_degrees().into()],
        SynthLayout::Time { .. } => vec![s.time_s.into()],
        SynthLayout::Traced => vec![],
    };
    row.extend([s.alpha_rad.to_degrees().into(), s.cl.into(), s.cm.into()]);
    row
}

/// A synthetic record as a table (see [`synth_columns`]).
pub fn synth_table(
    samples: &[crate::aero::SynthSample],
    layout: crate::aero::SynthLayout,
) -> Table {
    let mut t = Table::new(synth_columns(layout));
    t.digits = 6;
    for s in samples {
        t.push(synth_row(s, layout));
    }
    t
}

/// Which load of a Beddoes-Leishman sample a row holds.
type LoadOf = fn(&BlLoads) -> f64;

/// The rows of a Beddoes-Leishman cycle's tables: lift, moment, normal and chord force.
const BL_LOADS: [(Coefficient, LoadOf); 4] = [
    (Coefficient::Cl, |l| l.c_l),
    (Coefficient::Cm, |l| l.c_m),
    (Coefficient::Cn, |l| l.c_n),
    (Coefficient::Cc, |l| l.c_c),
];

/// The harmonics of a Beddoes-Leishman periodic cycle (`coefficient,c0,s1,c1,s2,c2`, rows
/// `cl`, `cm`, then `cn`, `cc`).
pub fn bl_harmonics_table(cycle: &PitchCycle) -> Table {
    let mut t = Table::new(&["coefficient", "c0", "s1", "c1", "s2", "c2"]);
    for (coefficient, load) in BL_LOADS {
        let mut row = vec![Cell::from(coefficient.name())];
        row.extend(cycle.harmonics(load).to_array().map(Cell::from));
        t.push(row);
    }
    t
}

/// `n` points of a Beddoes-Leishman periodic cycle at the uniform phases `360 j / n`
/// (`phase_deg,alpha_deg,cl,cm,cn,cc`): the model's own loop, every harmonic in it.
pub fn bl_loop_table(cycle: &PitchCycle, n: usize) -> Table {
    let mut t = Table::new(&["phase_deg", "alpha_deg", "cl", "cm", "cn", "cc"]);
    for j in 0..n {
        let phase = std::f64::consts::TAU * j as f64 / n as f64;
        let s = cycle.at_phase(phase);
        let mut row = vec![phase.to_degrees().into(), s.alpha.to_degrees().into()];
        row.extend(BL_LOADS.map(|(_, load)| Cell::from(load(&s.loads))));
        t.push(row);
    }
    t
}
