//! No input panics the loop reader or the harmonic extraction (issue 8): arbitrary bytes and
//! CSV-shaped text with random headers and cells either give harmonics or a typed error.

use proptest::prelude::*;
use stallfit::signal::extract::{extract_harmonics, ExtractionSettings};

fn run(bytes: &[u8]) {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("f.csv");
    std::fs::write(&p, bytes).unwrap();
    for harmonics in [1, 2, 5] {
        let s = ExtractionSettings {
            harmonics,
            ..Default::default()
        };
        // Either outcome is fine; a panic fails the property.
        let _ = extract_harmonics(&p, &s);
    }
}

fn header() -> impl Strategy<Value = String> {
    let names = prop::sample::subsequence(
        vec![
            "phase_deg",
            "time_s",
            "alpha_deg",
            "alpha_rad",
            "cl",
            "cm",
            "cd",
            "x",
        ],
        1..5,
    );
    names.prop_map(|v| v.join(","))
}

fn cell() -> impl Strategy<Value = String> {
    prop_oneof![
        (-1e3f64..1e3).prop_map(|x| format!("{x}")),
        (0u32..400).prop_map(|x| format!("{x}")),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("".to_string()),
        Just("abc".to_string()),
        Just("1e308".to_string()),
        Just("-0".to_string()),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes_do_not_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        run(&bytes);
    }

    #[test]
    fn csv_shaped_text_does_not_panic(
        h in header(),
        rows in prop::collection::vec(prop::collection::vec(cell(), 0..6), 0..60),
    ) {
        let mut text = h;
        text.push('\n');
        for r in rows {
            text.push_str(&r.join(","));
            text.push('\n');
        }
        run(text.as_bytes());
    }

    #[test]
    fn numeric_loops_do_not_panic(
        kind in 0usize..3,
        values in prop::collection::vec((-50f64..50.0, -3f64..3.0), 0..80),
    ) {
        let head = ["phase_deg,alpha_deg,cl", "time_s,alpha_deg,cl", "alpha_deg,cl"][kind];
        let mut text = format!("{head}\n");
        for (i, (a, c)) in values.iter().enumerate() {
            match kind {
                0 => text.push_str(&format!("{},{a},{c}\n", i as f64 * 13.0)),
                1 => text.push_str(&format!("{},{a},{c}\n", i as f64 * 0.01)),
                _ => text.push_str(&format!("{a},{c}\n")),
            }
        }
        run(text.as_bytes());
    }
}
