//! The `model` command's output: harmonics or reconstructed loops of the 2-D ONERA model.

use super::output::{Cell, Table};
use crate::aero::{FitTable, PitchOscillation};

/// C_L and C_M harmonics of `fit` for a pure-pitch oscillation
/// (`coefficient,c0,s1,c1,s2,c2`, one row each for `cl` and `cm`).
pub fn model_harmonics_table(fit: &FitTable, osc: &PitchOscillation) -> Table {
    let r = fit
        .model()
        .pitch_response(osc.alpha0_rad, osc.alphav_rad, osc.reduced_frequency);
    let mut t = Table::new(&["coefficient", "c0", "s1", "c1", "s2", "c2"]);
    for (name, h) in [("cl", r.lift.total), ("cm", r.moment.total)] {
        let mut row = vec![Cell::from(name)];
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

/// A synthetic record as a table: `phase_deg,alpha_deg,cl,cm` (phase layout),
/// `time_s,alpha_deg,cl,cm` (time layout) or `alpha_deg,cl,cm` (traced loop).
pub fn synth_table(
    samples: &[crate::aero::SynthSample],
    layout: crate::aero::SynthLayout,
) -> Table {
    use crate::aero::SynthLayout;
    let mut t = match layout {
        SynthLayout::Phase => Table::new(&["phase_deg", "alpha_deg", "cl", "cm"]),
        SynthLayout::Time { .. } => Table::new(&["time_s", "alpha_deg", "cl", "cm"]),
        SynthLayout::Traced => Table::new(&["alpha_deg", "cl", "cm"]),
    };
    t.digits = 6;
    for s in samples {
        let mut row: Vec<Cell> = match layout {
            SynthLayout::Phase => vec![s.phase_rad.to_degrees().into()],
            SynthLayout::Time { .. } => vec![s.time_s.into()],
            SynthLayout::Traced => vec![],
        };
        row.extend([s.alpha_rad.to_degrees().into(), s.cl.into(), s.cm.into()]);
        t.push(row);
    }
    t
}
