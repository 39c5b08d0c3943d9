//! Every command line in README.md and GUIDE.md runs, on the bundled data, as they write it:
//! the documentation cannot drift from the tool.
//!
//! A command line is a line of the README that starts with `stallfit ` or
//! `cargo run --release -- ` (run as `stallfit`), or `cargo run --release --example NAME`
//! (run as the example binary `cargo test` builds), without the synopsis's `[...]` or `...`
//! placeholders; a trailing `# comment` is dropped and a trailing `\` joins the next line.
//! The lines run in order, the README's and then the guide's, each with `sh -c`, in one
//! temporary folder holding copies of `data/` and `fits/`, so that what one line writes the
//! next can read.

use std::path::{Path, PathBuf};
use std::process::Command;

fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let target = to.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            copy_tree(&e.path(), &target);
        } else {
            std::fs::copy(e.path(), target).unwrap();
        }
    }
}

/// The README's command lines, in order.
fn readme_commands(readme: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut lines = readme.lines();
    while let Some(line) = lines.next() {
        let mut text = line.trim().to_string();
        while text.ends_with('\\') {
            text.pop();
            text += " ";
            text += lines.next().unwrap_or("").trim();
        }
        let runnable = [
            "stallfit ",
            "cargo run --release -- ",
            "cargo run --release --example ",
        ]
        .iter()
        .any(|p| text.starts_with(p));
        if !runnable || text.contains('[') || text.contains("...") {
            continue;
        }
        if let Some(i) = text.find(" #") {
            text.truncate(i);
        }
        out.push(text.trim().to_string());
    }
    out
}

#[test]
fn every_command_line_of_the_readme_and_the_guide_runs_on_the_bundled_data() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let guide = std::fs::read_to_string(root.join("GUIDE.md")).unwrap();
    let mut commands = readme_commands(&readme);
    // A README a newcomer reads in five minutes: at most about 150 lines.
    assert!(
        readme.lines().count() <= 150,
        "README.md has grown past 150 lines"
    );
    // The README shows the main job, the tests' tables and at least one line per command.
    for needed in [
        "pipeline",
        "model",
        "harmonics",
        "synth",
        "fit",
        "tables",
        "flutter",
        "simulate",
        "figures",
    ] {
        assert!(
            commands
                .iter()
                .any(|c| c.split_whitespace().any(|w| w == needed)),
            "the README shows no `{needed}` command line"
        );
    }
    commands.extend(readme_commands(&guide));
    let dir = tempfile::tempdir().unwrap();
    copy_tree(&root.join("data"), &dir.path().join("data"));
    copy_tree(&root.join("fits"), &dir.path().join("fits"));
    let bin = PathBuf::from(env!("CARGO_BIN_EXE_stallfit"));
    let bin_dir = bin.parent().unwrap();
    let path = format!(
        "{}:{}",
        bin_dir.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let shared = root.join("../shared/data");
    for c in &commands {
        // Lines on the shared databases run from the checkout's folder, when they are there.
        if c.contains("../shared/") || c.contains("glasgow.csv") {
            if !shared.is_dir() {
                eprintln!("SKIPPED {c}: ../shared/data is not present");
                continue;
            }
            let line = c
                .replacen("cargo run --release -- ", "stallfit ", 1)
                .replace(
                    "../shared/",
                    &format!("{}/", root.join("../shared").display()),
                );
            let o = Command::new("sh")
                .args(["-c", &line])
                .current_dir(dir.path())
                .env("PATH", &path)
                .output()
                .unwrap();
            assert!(
                o.status.success(),
                "documented command failed: {c}\n{}",
                String::from_utf8_lossy(&o.stderr)
            );
            continue;
        }
        let line = if let Some(rest) = c.strip_prefix("cargo run --release -- ") {
            format!("stallfit {rest}")
        } else if let Some(name) = c.strip_prefix("cargo run --release --example ") {
            // `cargo test` builds the examples beside the test binaries.
            let example = bin_dir.join("examples").join(name.trim());
            if !example.exists() {
                // A filtered run (`cargo test --test readme`) builds no examples.
                assert!(
                    root.join("examples")
                        .join(format!("{}.rs", name.trim()))
                        .is_file(),
                    "{c}: no such example"
                );
                eprintln!("SKIPPED running {c}: not built (the whole `cargo test` builds it)");
                continue;
            }
            example.display().to_string()
        } else {
            c.clone()
        };
        let o = Command::new("sh")
            .args(["-c", &line])
            .current_dir(dir.path())
            .env("PATH", &path)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "documented command failed: {c}\n{}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    eprintln!("ran {} documented command lines", commands.len());
}
