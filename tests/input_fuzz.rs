//! No input panics the readers of fit files, wing files, fit cases, manifests and polars
//! (issue 7's robustness sweep; the loop reader has its own in reader_fuzz.rs): arbitrary
//! bytes and mutated copies of the shipped files give a value or a typed error that names
//! the file.

use proptest::prelude::*;
use stallfit::aero::FitTable;
use stallfit::fit::cases::parse_fit_cases;
use stallfit::fit::polar::read_polar;
use stallfit::pipeline::parse_manifest;
use stallfit::structure::Wing;
use std::path::Path;

const TABLE5: &str = include_str!("../fits/chen1993-table5.toml");
const HARM7D1: &str = include_str!("../fits/chen1993-harm7d1.toml");
const WING: &str = include_str!("../data/wings/chen1993.toml");
const CASES: &str = include_str!("../data/chen1993/table7_experimental.csv");
const MANIFEST: &str = include_str!("../data/synthetic/cases.csv");

fn token() -> impl Strategy<Value = String> {
    prop_oneof![
        (-1e4f64..1e4).prop_map(|x| format!("{x}")),
        Just("0".to_string()),
        Just("-1".to_string()),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("1e308".to_string()),
        Just("\"text\"".to_string()),
        Just("[1, 2]".to_string()),
        Just("{ a = 1 }".to_string()),
        Just("".to_string()),
        Just("\"lift\"".to_string()),
        Just("\"scaled_by_r2\"".to_string()),
    ]
}

/// The text with some `key = value` lines given other values and some lines dropped.
fn mutate(text: &str, edits: &[(usize, String, bool)]) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    for (i, value, drop) in edits {
        if lines.is_empty() {
            break;
        }
        let i = i % lines.len();
        if *drop {
            lines.remove(i);
        } else if let Some((key, _)) = lines[i].split_once('=') {
            lines[i] = format!("{key}= {value}");
        }
    }
    lines.join("\n")
}

fn edits() -> impl Strategy<Value = Vec<(usize, String, bool)>> {
    prop::collection::vec((0usize..200, token(), prop::bool::weighted(0.2)), 1..6)
}

/// A mutated CSV: cells replaced by tokens, rows dropped or repeated.
fn mutate_csv(text: &str, edits: &[(usize, usize, String)]) -> String {
    let mut rows: Vec<Vec<String>> = text
        .lines()
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    for (r, c, value) in edits {
        if rows.is_empty() {
            break;
        }
        let r = r % rows.len();
        if rows[r].is_empty() {
            continue;
        }
        let c = c % rows[r].len();
        rows[r][c] = value.trim_matches('"').to_string();
    }
    rows.iter()
        .map(|r| r.join(","))
        .collect::<Vec<_>>()
        .join("\n")
}

fn csv_edits() -> impl Strategy<Value = Vec<(usize, usize, String)>> {
    prop::collection::vec((0usize..40, 0usize..12, token()), 1..6)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn fit_files_never_panic(e in edits(), which in 0usize..2) {
        let text = mutate([TABLE5, HARM7D1][which], &e);
        if let Err(err) = FitTable::from_toml_str(&text, Path::new("f.toml")) {
            prop_assert!(err.to_string().contains("f.toml"), "{err}");
        } else {
            // A file that reads must give a model that evaluates without panicking.
            let t = FitTable::from_toml_str(&text, Path::new("f.toml")).unwrap();
            let _ = t.model().pitch_response(0.17, 0.17, 0.1);
        }
    }

    #[test]
    fn wing_files_never_panic(e in edits()) {
        let text = mutate(WING, &e);
        match Wing::from_toml_str(&text, Path::new("w.toml")) {
            Err(err) => prop_assert!(err.to_string().contains("w.toml"), "{err}"),
            Ok(w) => {
                // A wing that reads is physical enough for the flutter equations.
                let model = stallfit::flutter::harmonic_balance::FlutterModel::new(
                    &w,
                    FitTable::chen1993_table5().model(),
                    0.1,
                );
                prop_assert!(model.is_ok());
            }
        }
    }

    #[test]
    fn fit_cases_never_panic(e in csv_edits()) {
        let text = mutate_csv(CASES, &e);
        if let Err(err) = parse_fit_cases(&text, Path::new("h.csv")) {
            prop_assert!(err.to_string().contains("h.csv"), "{err}");
        }
    }

    #[test]
    fn manifests_never_panic(e in csv_edits()) {
        let text = mutate_csv(MANIFEST, &e);
        if let Err(err) = parse_manifest(&text, Path::new("/m/cases.csv")) {
            prop_assert!(err.to_string().contains("cases.csv"), "{err}");
        }
    }

    #[test]
    fn arbitrary_bytes_never_panic_any_reader(bytes in prop::collection::vec(any::<u8>(), 0..300)) {
        let text = String::from_utf8_lossy(&bytes);
        let _ = FitTable::from_toml_str(&text, Path::new("f.toml"));
        let _ = Wing::from_toml_str(&text, Path::new("w.toml"));
        let _ = parse_fit_cases(&text, Path::new("h.csv"));
        let _ = parse_manifest(&text, Path::new("m.csv"));
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("polar.csv");
        std::fs::write(&p, &bytes).unwrap();
        if let Err(err) = read_polar(&p) {
            prop_assert!(err.to_string().contains("polar.csv"), "{err}");
        }
    }
}
