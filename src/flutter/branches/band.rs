//! The uncertainty band of the flutter boundary: the onset at each root angle for many
//! parameter sets drawn from a fit's Gaussian ([`crate::fit::uncertainty`]), summarised by
//! percentiles, one set of percentiles for each cycle family the draws' onsets fall into.
//!
//! Draws of one fit can find their onset on different cycles at the same root angle: on a
//! refit of the Glasgow runs at 1 deg, some draws reach a stall cycle near 15 Hz and others a
//! cycle born of linear flutter near 13 Hz. Percentiles over both would describe neither, so
//! the onsets are first split into families: by their kind (torsion, bending, divergence) and,
//! within a kind, wherever two neighbouring frequencies lie more than
//! [`FAMILY_FREQUENCY_GAP`] apart.

use super::{flutter_boundary_observed, BranchFamily, BranchSettings, CycleKind, RootAnglePoint};
use crate::aero::AirfoilModel;
use crate::fit::uncertainty::quantile;
use crate::structure::Wing;

/// The relative gap between neighbouring onset frequencies (sorted) that separates two cycle
/// families of the draws: 5 % of the higher frequency. One family's draws vary smoothly with
/// the parameters; among 100 draws a 5 % jump with no draw between is another cycle.
pub const FAMILY_FREQUENCY_GAP: f64 = 0.05;

/// The spread of the onset over the draws of one cycle family at one root angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundaryBand {
    /// Root angle, radians.
    pub root_angle_rad: f64,
    /// The family searched.
    pub family: BranchFamily,
    /// The kind of the onsets in this family of draws.
    pub kind: CycleKind,
    /// 5th, 50th and 95th percentiles of the onset speed over this family's draws, m/s (NaN
    /// when the family has no draw).
    pub speed_mps: [f64; 3],
    /// The same of the onset frequency, Hz (a divergence counts as 0 Hz).
    pub frequency_hz: [f64; 3],
    /// Share of all the draws whose onset is in this family.
    pub family_share: f64,
    /// Share of all the draws with no onset at this angle.
    pub no_onset_share: f64,
}

/// One draw's onset: its kind, speed (m/s) and frequency (Hz, 0 for a divergence).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrawOnset {
    /// The kind of the onset cycle.
    pub kind: CycleKind,
    /// Onset speed, m/s.
    pub speed_mps: f64,
    /// Onset frequency, Hz (0 for a divergence).
    pub frequency_hz: f64,
}

/// The draws' onsets split into cycle families: by kind, then wherever neighbouring
/// frequencies lie more than [`FAMILY_FREQUENCY_GAP`] apart. The families come largest
/// first (then by frequency).
pub fn cycle_families(onsets: &[DrawOnset]) -> Vec<Vec<DrawOnset>> {
    let mut sorted = onsets.to_vec();
    sorted.sort_by(|a, b| {
        (a.kind as u8)
            .cmp(&(b.kind as u8))
            .then(a.frequency_hz.total_cmp(&b.frequency_hz))
    });
    let mut families: Vec<Vec<DrawOnset>> = Vec::new();
    for o in sorted {
        let joins = families.last().and_then(|f| f.last()).is_some_and(|last| {
            last.kind == o.kind
                && o.frequency_hz - last.frequency_hz <= FAMILY_FREQUENCY_GAP * o.frequency_hz
        });
        match families.last_mut() {
            Some(f) if joins => f.push(o),
            _ => families.push(vec![o]),
        }
    }
    families.sort_by_key(|f| std::cmp::Reverse(f.len()));
    families
}

/// The boundary's band: the onset of `family` at every root angle for every model (in
/// parallel, rayon), summarised per angle and cycle family ([`cycle_families`]). An angle
/// where no draw finds an onset has one band of no draws (NaN percentiles).
pub fn boundary_band(
    wing: &Wing,
    models: &[AirfoilModel],
    root_angles_rad: &[f64],
    amplitude_rad: f64,
    family: BranchFamily,
    settings: &BranchSettings,
) -> Vec<BoundaryBand> {
    use rayon::prelude::*;
    let onsets: Vec<Vec<Option<DrawOnset>>> = models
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
            .map(|(_, p)| p.ok().map(|c| draw_onset(&c)))
            .collect()
        })
        .collect();
    let mut bands = Vec::new();
    for (i, &root_angle_rad) in root_angles_rad.iter().enumerate() {
        let found: Vec<DrawOnset> = onsets.iter().filter_map(|o| o[i]).collect();
        let draws = models.len().max(1) as f64;
        let no_onset_share = 1.0 - found.len() as f64 / draws;
        let families = cycle_families(&found);
        if families.is_empty() {
            bands.push(BoundaryBand {
                root_angle_rad,
                family,
                kind: CycleKind::from(family),
                speed_mps: [f64::NAN; 3],
                frequency_hz: [f64::NAN; 3],
                family_share: 0.0,
                no_onset_share,
            });
        }
        for f in families {
            let speeds: Vec<f64> = f.iter().map(|o| o.speed_mps).collect();
            let frequencies: Vec<f64> = f.iter().map(|o| o.frequency_hz).collect();
            let q = |v: &[f64]| [0.05, 0.5, 0.95].map(|p| quantile(v, p));
            bands.push(BoundaryBand {
                root_angle_rad,
                family,
                kind: f[0].kind,
                speed_mps: q(&speeds),
                frequency_hz: q(&frequencies),
                family_share: f.len() as f64 / draws,
                no_onset_share,
            });
        }
    }
    bands
}

fn draw_onset(c: &super::LimitCyclePoint) -> DrawOnset {
    DrawOnset {
        kind: c.family,
        speed_mps: c.point.speed_mps,
        frequency_hz: if c.family == CycleKind::Divergence {
            0.0
        } else {
            c.point.frequency_hz
        },
    }
}

/// The band of each boundary point's own cycle family (by root angle): of the bands at its
/// angle with the point's kind, the one whose frequency range holds the point's frequency,
/// else the one with the nearest median. Where no draw found a cycle of the point's family
/// the band has no draws (NaN percentiles, share 0). `None` where the band has no angle.
pub fn bands_for(points: &[RootAnglePoint], band: &[BoundaryBand]) -> Vec<Option<BoundaryBand>> {
    points
        .iter()
        .map(|p| {
            let at: Vec<&BoundaryBand> = band
                .iter()
                .filter(|b| (b.root_angle_rad - p.root_angle_rad).abs() < 1e-12)
                .collect();
            let first = at.first()?;
            let f = draw_onset(&p.cycle).frequency_hz;
            let own = at
                .iter()
                .filter(|b| b.kind == p.cycle.family && b.family_share > 0.0)
                .min_by(|a, b| distance(a, f).total_cmp(&distance(b, f)));
            Some(match own {
                Some(b) => **b,
                None => BoundaryBand {
                    kind: p.cycle.family,
                    speed_mps: [f64::NAN; 3],
                    frequency_hz: [f64::NAN; 3],
                    family_share: 0.0,
                    ..**first
                },
            })
        })
        .collect()
}

/// How far frequency `f` lies from a band's 5-95 % frequency range (0 inside it).
fn distance(b: &BoundaryBand, f: f64) -> f64 {
    let [lo, median, hi] = b.frequency_hz;
    if (lo..=hi).contains(&f) {
        0.0
    } else {
        (f - median).abs()
    }
}

/// The other cycle families of the draws at each boundary point's angle, in words ("0.33 of
/// the draws: torsion cycles at 12.6-13.1 Hz, 20.1-20.9 m/s"), empty where there are none;
/// `own`: each point's own band, as [`bands_for`] gives it.
pub fn other_families(
    points: &[RootAnglePoint],
    band: &[BoundaryBand],
    own: &[Option<BoundaryBand>],
) -> Vec<String> {
    points
        .iter()
        .zip(own)
        .map(|(p, &own)| {
            band.iter()
                .filter(|b| (b.root_angle_rad - p.root_angle_rad).abs() < 1e-12)
                .filter(|b| b.family_share > 0.0 && Some(**b) != own)
                .map(|b| {
                    format!(
                        "{:.2} of the draws: {} onsets at {:.1}-{:.1} Hz, {:.2}-{:.2} m/s",
                        b.family_share,
                        b.kind.name(),
                        b.frequency_hz[0],
                        b.frequency_hz[2],
                        b.speed_mps[0],
                        b.speed_mps[2]
                    )
                })
                .collect::<Vec<_>>()
                .join("; ")
        })
        .collect()
}
