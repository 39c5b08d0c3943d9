//! The boundary's band per cycle family: draws of one fit whose onsets fall on different
//! cycles are summarised apart, and a row's percentiles describe its own cycle's draws.

mod common;
use common::stallfit;

use stallfit::flutter::branches::{cycle_families, CycleKind, DrawOnset, FAMILY_FREQUENCY_GAP};
use std::path::Path;

fn onset(kind: CycleKind, speed_mps: f64, frequency_hz: f64) -> DrawOnset {
    DrawOnset {
        kind,
        speed_mps,
        frequency_hz,
    }
}

#[test]
fn onsets_split_into_families_by_kind_and_frequency_gap() {
    use CycleKind::*;
    // Two torsion clusters (12.8-13.0 Hz and 14.9-15.2 Hz: a 14 % gap, above the 5 % rule)
    // and one divergence: three families, the largest first.
    let onsets = [
        onset(Torsion, 19.9, 15.0),
        onset(Torsion, 20.1, 15.2),
        onset(Torsion, 19.7, 14.9),
        onset(Torsion, 19.8, 15.1),
        onset(Torsion, 20.6, 12.8),
        onset(Torsion, 20.7, 13.0),
        onset(Divergence, 20.2, 0.0),
    ];
    let families = cycle_families(&onsets);
    let sizes: Vec<usize> = families.iter().map(Vec::len).collect();
    assert_eq!(sizes, [4, 2, 1]);
    assert!(families[0].iter().all(|o| o.frequency_hz > 14.0));
    assert!(families[1]
        .iter()
        .all(|o| (12.0..14.0).contains(&o.frequency_hz)));
    assert_eq!(families[2][0].kind, Divergence);
    // Neighbours closer than the gap stay together however far the ends lie apart: 10 Hz to
    // 12 Hz in steps of 4 % is one family.
    let chain: Vec<DrawOnset> = (0..5)
        .map(|i| onset(Torsion, 20.0, 10.0 * 1.04f64.powi(i)))
        .collect();
    const { assert!(1.04 - 1.0 < FAMILY_FREQUENCY_GAP) };
    assert_eq!(cycle_families(&chain).len(), 1);
}

/// The Glasgow runs in ../shared, when this checkout has them beside it.
fn glasgow_dir() -> Option<std::path::PathBuf> {
    let d = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/glasgow1991");
    if d.is_dir() {
        Some(d)
    } else {
        eprintln!("SKIPPED: ../shared/data/glasgow1991 is not here");
        None
    }
}

/// The shares a row's note gives to the other families ("0.01 of the draws: ...").
fn note_shares(note: &str) -> Vec<f64> {
    note.split("; ")
        .filter(|s| !s.is_empty())
        .map(|s| s.split(" of the draws").next().unwrap().parse().unwrap())
        .collect()
}

#[test]
fn every_band_row_describes_its_own_cycle_family_on_a_glasgow_refit() {
    let Some(glasgow) = glasgow_dir() else { return };
    let dir = tempfile::tempdir().unwrap();
    let glasgow = glasgow.to_str().unwrap();
    let o = stallfit(&["manifest", glasgow, "--out", "g.csv"], dir.path());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = stallfit(
        &["fit", "--harmonics", "g.csv", "--out", "g.toml"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // The bending family at 0.5 deg over 10-11 deg of root angle: on this refit one draw in
    // a hundred reaches a bending cycle near 2.5 Hz where the rest lie at 2.7-3.0 Hz.
    let o = stallfit(
        &[
            "flutter",
            "boundary",
            "--fit",
            "g.toml",
            "--family",
            "bending",
            "--amplitude-deg",
            "0.5",
            "--root-angles-deg",
            "1:11:1",
            "--samples",
            "100",
            "--no-stability",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut r = csv::Reader::from_reader(o.stdout.as_slice());
    let h = r.headers().unwrap().clone();
    let col = |name: &str| h.iter().position(|c| c == name).unwrap();
    let (f, p05, p95) = (
        col("frequency_hz"),
        col("frequency_p05_hz"),
        col("frequency_p95_hz"),
    );
    let (none, own, note) = (col("no_onset_share"), col("family_share"), col("note"));
    let mut rows = 0;
    for row in r.records().map(Result::unwrap) {
        if row[f].is_empty() {
            continue;
        }
        rows += 1;
        let num = |i: usize| row[i].parse::<f64>().unwrap();
        // Every draw is counted once: no onset, the row's family or another (the note's
        // shares are rounded to 0.01 each).
        let others = note_shares(&row[note]);
        let total = num(none) + num(own) + others.iter().sum::<f64>();
        assert!(
            (total - 1.0).abs() <= 0.005 * (others.len() as f64 + 1.0),
            "{row:?}"
        );
        // The percentiles are of the nominal cycle's family: its frequency lies within the
        // family's range widened by the family gap.
        if num(own) > 0.0 {
            let g = FAMILY_FREQUENCY_GAP;
            assert!(
                num(p05) * (1.0 - g) <= num(f) && num(f) <= num(p95) * (1.0 + g),
                "{row:?}"
            );
        }
    }
    assert!(rows >= 5, "{rows} rows with an onset");
}
