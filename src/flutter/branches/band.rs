//! The uncertainty band of the flutter boundary: the onset at each root angle for many
//! parameter sets drawn from a fit's Gaussian ([`crate::fit::uncertainty`]), summarised by
//! percentiles.

use super::{flutter_boundary_observed, BranchFamily, BranchSettings, CycleKind};
use crate::aero::AirfoilModel;
use crate::fit::uncertainty::quantile;
use crate::structure::Wing;

/// The spread of the onset at one root angle over the parameter draws.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundaryBand {
    /// Root angle, radians.
    pub root_angle_rad: f64,
    /// The family searched.
    pub family: BranchFamily,
    /// 5th, 50th and 95th percentiles of the onset speed over the draws with an onset, m/s.
    pub speed_mps: [f64; 3],
    /// The same of the onset frequency, Hz (a divergence counts as 0 Hz).
    pub frequency_hz: [f64; 3],
    /// Share of the draws with no onset at this angle.
    pub no_onset_share: f64,
}

/// The boundary's band: the onset of `family` at every root angle for every model (in
/// parallel, rayon), summarised per angle. Memory grows with the number of models only by
/// two numbers per angle.
pub fn boundary_band(
    wing: &Wing,
    models: &[AirfoilModel],
    root_angles_rad: &[f64],
    amplitude_rad: f64,
    family: BranchFamily,
    settings: &BranchSettings,
) -> Vec<BoundaryBand> {
    use rayon::prelude::*;
    let onsets: Vec<Vec<Option<(f64, f64)>>> = models
        .par_iter()
        .map(|m| {
            flutter_boundary_observed(
                wing,
                *m,
                root_angles_rad,
                amplitude_rad,
                family,
                settings,
                &|_, _| {},
            )
            .into_iter()
            .map(|(_, p)| {
                p.ok().map(|c| {
                    let f = if c.family == CycleKind::Divergence {
                        0.0
                    } else {
                        c.point.frequency_hz
                    };
                    (c.point.speed_mps, f)
                })
            })
            .collect()
        })
        .collect();
    root_angles_rad
        .iter()
        .enumerate()
        .map(|(i, &r)| {
            let found: Vec<(f64, f64)> = onsets.iter().filter_map(|o| o[i]).collect();
            let speeds: Vec<f64> = found.iter().map(|f| f.0).collect();
            let freqs: Vec<f64> = found.iter().map(|f| f.1).collect();
            let q = |v: &[f64]| [0.05, 0.5, 0.95].map(|p| quantile(v, p));
            BoundaryBand {
                root_angle_rad: r,
                family,
                speed_mps: q(&speeds),
                frequency_hz: q(&freqs),
                no_onset_share: 1.0 - found.len() as f64 / models.len().max(1) as f64,
            }
        })
        .collect()
}

/// The band row of each boundary point (by root angle), `None` where the band has none.
pub fn bands_for(
    points: &[super::RootAnglePoint],
    band: &[BoundaryBand],
) -> Vec<Option<BoundaryBand>> {
    points
        .iter()
        .map(|p| {
            band.iter()
                .find(|b| (b.root_angle_rad - p.root_angle_rad).abs() < 1e-12)
                .copied()
        })
        .collect()
}
