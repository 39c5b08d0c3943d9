//! Reports of a time-domain simulation: the summary row, the streamed history and its
//! figure.

use super::figures::{render_panels, Panel, Series, SeriesStyle};
use super::output::{AtomicFile, Table};
use crate::error::Result;
use crate::flutter::simulate::{HistorySample, SimulationResult};
use plotters::prelude::SeriesLabelPosition;
use std::path::Path;

/// The summary row of a simulation (docs/DESIGN.md: `amplitude_deg,frequency_hz,mean_angle_deg,
/// settled`, then `r_mode` and the details of the judgement).
pub fn simulation_table(results: &[SimulationResult]) -> Table {
    let mut t = Table::new(&[
        "amplitude_deg",
        "frequency_hz",
        "mean_angle_deg",
        "settled",
        "r_mode",
        "speed_mps",
        "root_angle_deg",
        "start",
        "growth_rate_per_s",
        "amplitude_spread",
        "period_spread",
        "cycles",
        "time_end_s",
    ]);
    for r in results {
        t.push(vec![
            r.amplitude_deg.into(),
            r.frequency_hz.into(),
            r.mean_angle_deg.into(),
            r.settlement.name().into(),
            r.r_mode.name().into(),
            r.speed_mps.into(),
            r.root_angle_deg.into(),
            r.start.name().into(),
            r.growth_rate_per_s.into(),
            r.amplitude_spread.into(),
            r.period_spread.into(),
            r.cycles.into(),
            r.time_end_s.into(),
        ]);
    }
    t
}

/// The time history as CSV, written sample by sample into a temporary file and renamed
/// into place when finished (memory does not grow with the length of the run).
pub struct HistoryWriter {
    file: AtomicFile,
    error: Option<crate::Error>,
}

impl HistoryWriter {
    /// Header of the history file.
    pub const HEADER: &'static str = "tau,time_s,q1,q2,q1_rate,q2_rate,alpha_deg,cl2,cm2\n";

    /// Starts the history file at `path` (an existing file only with `force`).
    pub fn create(path: &Path, force: bool) -> Result<Self> {
        let mut file = AtomicFile::create(path, force)?;
        file.write(Self::HEADER.as_bytes())?;
        Ok(Self { file, error: None })
    }

    /// Appends one sample (the first write error is kept and returned by `finish`).
    pub fn push(&mut self, h: &HistorySample) {
        if self.error.is_some() {
            return;
        }
        let line = format!(
            "{},{},{},{},{},{},{},{},{}\n",
            h.tau, h.time_s, h.q1, h.q2, h.q1_rate, h.q2_rate, h.alpha_deg, h.cl2, h.cm2
        );
        if let Err(e) = self.file.write(line.as_bytes()) {
            self.error = Some(e);
        }
    }

    /// Renames the file into place, or returns the first write error.
    pub fn finish(self) -> Result<()> {
        match self.error {
            Some(e) => Err(e),
            None => self.file.commit(),
        }
    }
}

/// The history of a simulation as SVG: the stall-station angle against time over the whole
/// run, and the phase portrait of the torsion coordinate over its last tenth.
pub fn simulation_figure(samples: &[HistorySample], result: &SimulationResult) -> Result<String> {
    let every = (samples.len() / 6000).max(1);
    let history: Vec<(f64, f64)> = samples
        .iter()
        .step_by(every)
        .map(|h| (h.time_s, h.alpha_deg))
        .collect();
    let tail = &samples[samples.len() - samples.len() / 10..];
    let portrait: Vec<(f64, f64)> = tail.iter().map(|h| (h.q2, h.q2_rate)).collect();
    let title = format!(
        "{:.2} m/s, root angle {:.2} deg, r {}: {} ({:.2} deg, {:.2} Hz)",
        result.speed_mps,
        result.root_angle_deg,
        result.r_mode.name(),
        result.settlement.name(),
        result.amplitude_deg,
        result.frequency_hz
    );
    render_panels(
        &[
            Panel {
                title,
                x_label: "time (s)".into(),
                y_label: "angle of attack at the stall station (deg)".into(),
                series: vec![Series {
                    name: "alpha".into(),
                    points: history,
                    style: SeriesStyle::Line,
                }],
                legend: SeriesLabelPosition::UpperRight,
            },
            Panel {
                title: "phase portrait of the torsion mode, last tenth of the run".into(),
                x_label: "torsion coordinate q2/b".into(),
                y_label: "d(q2/b)/d tau".into(),
                series: vec![Series {
                    name: "q2".into(),
                    points: portrait,
                    style: SeriesStyle::Line,
                }],
                legend: SeriesLabelPosition::UpperRight,
            },
        ],
        900,
        420,
    )
}
