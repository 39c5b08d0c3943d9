//! Every output column of every command is defined, with its unit, in docs/columns.md: the
//! headers the binary writes are checked against the document's tables.

use std::path::Path;
use std::process::Command;

fn header_of(args: &[&str], dir: &Path) -> Vec<String> {
    let o = Command::new(env!("CARGO_BIN_EXE_stallfit"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the binary runs");
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    header_line(text.lines().next().unwrap_or(""))
}

fn header_line(line: &str) -> Vec<String> {
    line.split(',').map(|c| c.trim().to_string()).collect()
}

/// The column names the document defines: the backquoted names in the first cell of each
/// table row (`c0_se` ... `c2_se` stands for the five standard-error columns).
fn documented() -> Vec<String> {
    let doc =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/columns.md"))
            .unwrap();
    let mut names = Vec::new();
    for line in doc.lines().filter(|l| l.starts_with("| `")) {
        let first = line.split('|').nth(1).unwrap_or("");
        let quoted: Vec<&str> = first.split('`').skip(1).step_by(2).collect();
        if first.contains("...") && quoted.len() == 2 {
            // `x0_y` ... `x2_y`: the harmonics c0, s1, c1, s2, c2 with that suffix.
            let suffix = quoted[0].trim_start_matches("c0");
            for h in ["c0", "s1", "c1", "s2", "c2"] {
                names.push(format!("{h}{suffix}"));
            }
        } else {
            names.extend(quoted.iter().map(|s| s.to_string()));
        }
    }
    names
}

#[test]
fn every_output_column_is_defined_in_the_docs() {
    let dir = tempfile::tempdir().unwrap();
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/synthetic");
    let case1 = data.join("table6_case1.csv");
    let cases = data.join("cases.csv");
    let (case1, cases) = (case1.to_str().unwrap(), cases.to_str().unwrap());
    let motion = ["--alpha0-deg", "10", "--alphav-deg", "5", "--k", "0.1"];
    let bl_fit = Path::new(env!("CARGO_MANIFEST_DIR")).join("fits/naca0012-bl-dsm2021.toml");
    let bl = ["--fit", bl_fit.to_str().unwrap(), "--mach", "0.1"];
    let runs: Vec<Vec<&str>> = vec![
        vec!["harmonics", case1],
        [&["model"][..], &motion].concat(),
        [&["model"][..], &motion, &["--loop", "8"]].concat(),
        [&["model"][..], &motion, &bl, &["--loop", "8"]].concat(),
        [&["synth"][..], &motion].concat(),
        [
            &["synth"][..],
            &motion,
            &[
                "--layout",
                "time",
                "--semichord-m",
                "0.3",
                "--speed-mps",
                "10",
            ],
        ]
        .concat(),
        vec!["tables", "1"],
        vec!["tables", "3"],
        vec!["tables", "5"],
        vec!["tables", "6"],
        vec!["tables", "7"],
        vec!["flutter", "linear"],
        vec!["flutter", "statics", "--root-angle-deg", "5"],
        vec![
            "flutter",
            "lco",
            "--root-angle-deg",
            "5",
            "--max-amplitude-deg",
            "2",
        ],
        vec!["flutter", "boundary", "--root-angles-deg", "5:5:1"],
        vec![
            "simulate",
            "--root-angle-deg",
            "5",
            "--speed-mps",
            "15",
            "--history",
            "h.csv",
            "--cycles",
            "20",
        ],
        vec!["fit", "--harmonics", cases, "--out", "f.toml"],
        vec!["validate", cases, "--folds", "3"],
        vec!["validate", cases, "--folds", "3", "--pooled"],
    ];
    let mut headers: Vec<(String, Vec<String>)> = runs
        .iter()
        .map(|a| (a.join(" "), header_of(a, dir.path())))
        .collect();
    let history = std::fs::read_to_string(dir.path().join("h.csv")).unwrap();
    headers.push((
        "simulate --history".into(),
        header_line(history.lines().next().unwrap()),
    ));
    let known = documented();
    let mut missing = Vec::new();
    for (command, header) in &headers {
        assert!(header.len() > 1, "{command}: {header:?}");
        for column in header {
            if !known.contains(column) {
                missing.push(format!("{column} ({command})"));
            }
        }
    }
    assert!(missing.is_empty(), "not in docs/columns.md: {missing:?}");
}
