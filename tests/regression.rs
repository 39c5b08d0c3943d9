//! Regression tests on the real binary, one per fixed defect (issue "Never destroy a user's
//! files, never print a wrong number silently"). Each test is named after what it guards.

mod common;
use common::{stallfit, stderr, stdout};

use std::path::Path;
use std::process::{Command, Stdio};

/// Copies the bundled synthetic loops into `dir` (manifest and loop files).
fn copy_bundled_loops(dir: &Path) {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/synthetic");
    for e in std::fs::read_dir(src).unwrap() {
        let e = e.unwrap();
        let name = e.file_name();
        if name.to_string_lossy().ends_with(".csv") {
            std::fs::copy(e.path(), dir.join(name)).unwrap();
        }
    }
}

// --- Data loss and unsafe writes --------------------------------------------------------

#[test]
fn pipeline_force_never_deletes_a_folder_stallfit_did_not_write() {
    let dir = tempfile::tempdir().unwrap();
    let notes = dir.path().join("notes");
    std::fs::create_dir_all(notes.join(".git")).unwrap();
    std::fs::write(notes.join("todo.txt"), "mine").unwrap();
    let o = stallfit(&["pipeline", "--out-dir", "notes", "--force"], dir.path());
    assert!(!o.status.success());
    assert!(stderr(&o).contains("did not write"), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(notes.join("todo.txt")).unwrap(),
        "mine"
    );
    assert!(notes.join(".git").is_dir());
    // A plain file is not a report folder either.
    std::fs::write(dir.path().join("plain"), "x").unwrap();
    let o = stallfit(&["pipeline", "--out-dir", "plain", "--force"], dir.path());
    assert!(!o.status.success());
    assert!(stderr(&o).contains("not a folder"), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(dir.path().join("plain")).unwrap(),
        "x"
    );
    // Its own report folder it replaces.
    let o = stallfit(&["pipeline", "--out-dir", "rep"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.path().join("rep/.stallfit-report").is_file());
    let o = stallfit(&["pipeline", "--out-dir", "rep", "--force"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn pipeline_force_never_replaces_the_folder_holding_its_inputs() {
    let dir = tempfile::tempdir().unwrap();
    let loops = dir.path().join("loops");
    std::fs::create_dir(&loops).unwrap();
    copy_bundled_loops(&loops);
    // Even a folder carrying the mark is refused when it holds the manifest and loops.
    std::fs::write(loops.join(".stallfit-report"), "written by stallfit").unwrap();
    for target in ["loops", "."] {
        let o = stallfit(
            &[
                "pipeline",
                "loops/cases.csv",
                "--out-dir",
                target,
                "--force",
            ],
            dir.path(),
        );
        assert!(!o.status.success(), "{target}");
        assert!(
            stderr(&o).contains("an input of this run"),
            "{}",
            stderr(&o)
        );
        assert!(loops.join("cases.csv").is_file());
    }
}

#[test]
fn figures_force_never_deletes_a_folder_stallfit_did_not_write() {
    let dir = tempfile::tempdir().unwrap();
    let mine = dir.path().join("mine");
    std::fs::create_dir(&mine).unwrap();
    std::fs::write(mine.join("paper.tex"), "text").unwrap();
    let o = stallfit(&["figures", "--out", "mine", "--force"], dir.path());
    assert!(!o.status.success());
    assert!(stderr(&o).contains("did not write"), "{}", stderr(&o));
    assert!(mine.join("paper.tex").is_file());
    // A fresh folder is written with the mark, and replaced by a second run with --force.
    let o = stallfit(&["figures", "--out", "figs"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.path().join("figs/.stallfit-report").is_file());
    assert!(dir.path().join("figs/fig07_pade_root_locus.svg").is_file());
    let o = stallfit(&["figures", "--out", "figs"], dir.path());
    assert!(!o.status.success(), "an existing folder needs --force");
    let o = stallfit(&["figures", "--out", "figs", "--force"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
}

#[cfg(unix)]
#[test]
fn out_force_refuses_symlinks_fifos_and_devices() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("precious.txt");
    std::fs::write(&target, "keep").unwrap();
    std::os::unix::fs::symlink(&target, dir.path().join("link.csv")).unwrap();
    let fifo = dir.path().join("fifo.csv");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let model = [
        "model",
        "--alpha0-deg",
        "9.8",
        "--alphav-deg",
        "9.9",
        "--k",
        "0.104",
        "--force",
        "--out",
    ];
    for (out, what) in [
        ("link.csv", "symbolic link"),
        ("fifo.csv", "not a regular file"),
        ("/dev/null", "not a regular file"),
    ] {
        let mut args = model.to_vec();
        args.push(out);
        let o = stallfit(&args, dir.path());
        assert!(!o.status.success(), "{out}");
        assert!(stderr(&o).contains(what), "{out}: {}", stderr(&o));
    }
    assert!(std::fs::symlink_metadata(dir.path().join("link.csv"))
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "keep");
}

#[test]
fn out_force_never_overwrites_an_input_of_the_command() {
    let dir = tempfile::tempdir().unwrap();
    copy_bundled_loops(dir.path());
    let before = std::fs::read(dir.path().join("table6_case1.csv")).unwrap();
    let o = stallfit(
        &[
            "harmonics",
            "table6_case1.csv",
            "--out",
            "./table6_case1.csv",
            "--force",
        ],
        dir.path(),
    );
    assert!(!o.status.success());
    assert!(stderr(&o).contains("inputs"), "{}", stderr(&o));
    assert_eq!(
        std::fs::read(dir.path().join("table6_case1.csv")).unwrap(),
        before
    );
    // The fit file written over its own prior is refused too.
    std::fs::write(
        dir.path().join("prior.toml"),
        include_str!("../fits/chen1993-table5.toml"),
    )
    .unwrap();
    let o = stallfit(
        &[
            "harmonics",
            "table6_case1.csv",
            "table6_case2.csv",
            "--out",
            "h.csv",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = stallfit(
        &[
            "fit",
            "--harmonics",
            "h.csv",
            "--prior",
            "prior.toml",
            "--out",
            "prior.toml",
            "--force",
        ],
        dir.path(),
    );
    assert!(!o.status.success());
    assert!(stderr(&o).contains("inputs"), "{}", stderr(&o));
}

#[cfg(unix)]
#[test]
fn an_interrupted_pipeline_leaves_no_staging_folder() {
    let dir = tempfile::tempdir().unwrap();
    // SIGTERM while the run is under way: the handler removes the staging folder.
    let mut child = Command::new(env!("CARGO_BIN_EXE_stallfit"))
        .args(["pipeline", "--out-dir", "rep"])
        .current_dir(dir.path())
        .stderr(Stdio::piped())
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    // Wait until the staging folder exists.
    let staged = || {
        std::fs::read_dir(dir.path()).unwrap().flatten().any(|e| {
            e.file_name()
                .to_string_lossy()
                .starts_with(".stallfit-report-")
        })
    };
    let t0 = std::time::Instant::now();
    while !staged() && t0.elapsed().as_secs() < 20 {
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    let pid = child.id().to_string();
    Command::new("kill").args(["-TERM", &pid]).status().unwrap();
    let status = child.wait().unwrap();
    if status.success() {
        // The run finished before the signal arrived: nothing to check on this machine.
        eprintln!("the pipeline finished before SIGTERM; the handler was not exercised");
    } else {
        assert!(!staged(), "a staging folder was left after SIGTERM");
        assert!(!dir.path().join("rep").exists());
        // The exit status a shell gives a process ended by SIGTERM: 128 + 15.
        assert_eq!(status.code(), Some(143), "{status:?}");
    }

    // SIGKILL cannot be handled: the next run removes what the killed one left.
    let stale = dir.path().join(".stallfit-report-dead01");
    std::fs::create_dir(&stale).unwrap();
    // A process id that no process has (above the kernel's pid_max of 4194304).
    std::fs::write(stale.join(".stallfit-staging-pid"), "4194305\n").unwrap();
    let o = stallfit(&["pipeline", "--out-dir", "rep2"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stale.exists());
    assert!(stderr(&o).contains("killed"), "{}", stderr(&o));
}

#[test]
fn a_closed_pipe_ends_quietly() {
    let dir = tempfile::tempdir().unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_stallfit"))
        .args([
            "synth",
            "--alpha0-deg",
            "9.8",
            "--alphav-deg",
            "9.9",
            "--k",
            "0.104",
            "--cycles",
            "2000",
        ])
        .current_dir(dir.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Read one line, then close the pipe, as `| head -1` does.
    {
        use std::io::BufRead;
        let out = child.stdout.take().unwrap();
        let mut first = String::new();
        std::io::BufReader::new(out).read_line(&mut first).unwrap();
        assert!(first.starts_with("phase_deg"), "{first}");
    }
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "exit {:?}: {}", o.status, stderr(&o));
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
}

#[cfg(target_os = "linux")]
#[test]
fn a_full_disk_on_stdout_is_an_error_naming_the_output() {
    let dir = tempfile::tempdir().unwrap();
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_stallfit"))
        .args(["tables", "7"])
        .current_dir(dir.path())
        .stdout(full)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("standard output") && e.contains("space"), "{e}");
    assert!(!e.contains("panicked"), "{e}");
}

// --- Silent garbage ----------------------------------------------------------------------

#[test]
fn a_row_wider_or_narrower_than_the_header_is_refused_with_its_line() {
    let dir = tempfile::tempdir().unwrap();
    // Written with decimal commas: every row has one cell too many.
    std::fs::write(
        dir.path().join("comma.csv"),
        "phase_deg,cl\n0,0,25\n90,0,50\n180,0,25\n270,0,00\n",
    )
    .unwrap();
    let o = stallfit(&["harmonics", "comma.csv"], dir.path());
    assert!(!o.status.success(), "{}", stdout(&o));
    let e = stderr(&o);
    assert!(
        e.contains("comma.csv, line 2") && e.contains("3 cells"),
        "{e}"
    );
    std::fs::write(
        dir.path().join("short.csv"),
        "phase_deg,cl,cm\n0,0.1,0.0\n90,0.2\n",
    )
    .unwrap();
    let o = stallfit(&["harmonics", "short.csv"], dir.path());
    assert!(stderr(&o).contains("short.csv, line 3"), "{}", stderr(&o));
    // The same rule for manifests.
    copy_bundled_loops(dir.path());
    std::fs::write(
        dir.path().join("m.csv"),
        "case,file,alpha0_deg,alphav_deg,k\n1,table6_case1.csv,9,8,9.9,0.104\n",
    )
    .unwrap();
    let o = stallfit(&["pipeline", "m.csv", "--out-dir", "r"], dir.path());
    assert!(stderr(&o).contains("m.csv, line 2"), "{}", stderr(&o));
}

#[test]
fn a_duplicated_column_name_is_refused_naming_both_columns() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("dup.csv"),
        "phase_deg,cl,CL\n0,0.1,0.2\n90,0.2,0.3\n",
    )
    .unwrap();
    let o = stallfit(&["harmonics", "dup.csv"], dir.path());
    assert!(!o.status.success());
    assert!(stderr(&o).contains("columns 2 and 3"), "{}", stderr(&o));
}

#[test]
fn harmonics_that_overflow_are_an_error_not_nan() {
    let dir = tempfile::tempdir().unwrap();
    let mut text = String::from("phase_deg,cl\n");
    for i in 0..16 {
        let phase = 22.5 * f64::from(i);
        // Finite cells whose Fourier sums pass f64::MAX (1.8e308).
        text += &format!("{phase},{}\n", 1.5e308 * phase.to_radians().sin().signum());
    }
    std::fs::write(dir.path().join("big.csv"), text).unwrap();
    let o = stallfit(&["harmonics", "big.csv"], dir.path());
    assert!(!o.status.success(), "{}", stdout(&o));
    assert!(stderr(&o).contains("overflow"), "{}", stderr(&o));
}

// --- Messages ----------------------------------------------------------------------------

#[test]
fn messages_name_a_real_line_and_the_os_error_once() {
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in [
        ("header.csv", "phase_deg,cl\n"),
        ("traced.csv", "alpha_deg,cl\n"),
    ] {
        std::fs::write(dir.path().join(name), text).unwrap();
        let o = stallfit(&["harmonics", name], dir.path());
        let e = stderr(&o);
        assert!(!o.status.success());
        assert!(e.contains("line 1") && !e.contains("line 0"), "{e}");
    }
    let o = stallfit(&["harmonics", "missing.csv"], dir.path());
    let e = stderr(&o);
    assert_eq!(e.matches("os error 2").count(), 1, "{e}");
}

#[test]
fn negative_numbers_are_values_not_flags() {
    let dir = tempfile::tempdir().unwrap();
    copy_bundled_loops(dir.path());
    let o = stallfit(
        &["harmonics", "table6_case1.csv", "--k", "-0.1"],
        dir.path(),
    );
    let e = stderr(&o);
    assert!(e.contains("parameter `k` = -0.1"), "{e}");
}

#[test]
fn a_manifest_motion_that_conflicts_with_the_alpha_column_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    copy_bundled_loops(dir.path());
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("data/synthetic/case1_phase_exact.csv"),
        dir.path().join("case1.csv"),
    )
    .unwrap();
    // case1.csv's alpha column is 9.8 +/- 9.9 deg (data/synthetic/make.sh).
    std::fs::write(
        dir.path().join("m.csv"),
        "case,file,alpha0_deg,alphav_deg,k\n1,case1.csv,3,2,0.104\n",
    )
    .unwrap();
    let o = stallfit(&["pipeline", "m.csv", "--out-dir", "r"], dir.path());
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("3.000") && e.contains("9.800"), "{e}");
    assert!(!dir.path().join("r").exists());
}

#[test]
fn harmonics_motion_flags_that_conflict_with_the_alpha_column_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/synthetic/case1_phase_exact.csv");
    let file = file.to_str().unwrap();
    let o = stallfit(&["harmonics", file, "--alphav-deg", "5"], dir.path());
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("5.000") && e.contains("9.900"), "{e}");
    // Within the stated tolerance (0.5 deg + 5 % of the amplitude) the given motion is used.
    let o = stallfit(&["harmonics", file, "--alphav-deg", "10.2"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn a_reduced_frequency_that_conflicts_with_a_time_history_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/synthetic/case6_time_noisy.csv");
    let file = file.to_str().unwrap();
    // The history was made at k = 0.104 with b = 0.305 m and U = 12 m/s (make.sh).
    let flow = ["--semichord-m", "0.305", "--speed-mps", "12"];
    let mut args = vec!["harmonics", file, "--k", "0.5"];
    args.extend(flow);
    let o = stallfit(&args, dir.path());
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("k = 0.5") && e.contains("0.104"), "{e}");
    let mut args = vec!["harmonics", file, "--k", "0.104"];
    args.extend(flow);
    let o = stallfit(&args, dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn json_counts_are_numbers_and_tables_carry_no_float_noise() {
    let dir = tempfile::tempdir().unwrap();
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/synthetic/table6_case1.csv");
    let o = stallfit(
        &["harmonics", file.to_str().unwrap(), "--format", "json"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let j: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(j[0]["cycles"], serde_json::json!(4));
    // Root angles 0..15 deg pass through radians and back: the table says 15, not
    // 14.999999999999998, and 0, not -0.
    let o = stallfit(
        &["flutter", "boundary", "--root-angles-deg", "14:15:1"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let angles: Vec<&str> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(angles, ["14", "15"], "{text}");
}

#[test]
fn the_static_equilibrium_at_a_speed_does_not_depend_on_the_grid() {
    let dir = tempfile::tempdir().unwrap();
    let at_30 = |grid: &str| -> f64 {
        let o = stallfit(
            &[
                "flutter",
                "statics",
                "--root-angle-deg",
                "5",
                "--speeds-mps",
                grid,
            ],
            dir.path(),
        );
        assert!(o.status.success(), "{grid}: {}", stderr(&o));
        let text = stdout(&o);
        let last = text.lines().last().unwrap().to_string();
        let cells: Vec<f64> = last.split(',').map(|c| c.parse().unwrap()).collect();
        assert!((cells[0] - 30.0).abs() < 1e-12, "{last}");
        cells[1]
    };
    // The default grid (0.5 m/s steps), one coarse step, and a grid that starts at 25 m/s all
    // ask for 30 m/s: the equilibrium reached from wind-off is the same (before the fix:
    // +16.34, -6.35 and nothing).
    let reference = at_30("1:30:0.5");
    for grid in ["1:30:29", "25:30:5", "30:30:1"] {
        assert!((at_30(grid) - reference).abs() < 1e-9, "{grid}");
    }
}

/// The shared McAlister frames 8019, 8021 and 8023 (C_L and C_M phase histories) as a manifest
/// in `dir`, or `None` (said on stderr) when ../shared/data is absent.
fn mcalister_manifest(dir: &Path) -> Option<std::path::PathBuf> {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/mcalister1982");
    if !data.is_dir() {
        eprintln!("SKIPPED: {} is absent", data.display());
        return None;
    }
    // Motion from ../shared/data/mcalister1982/frames.csv.
    let mut text = String::from("case,file,alpha0_deg,alphav_deg,k\n");
    for (frame, k, av) in [(8019, 0.104, 9.9), (8021, 0.151, 10.0), (8023, 0.253, 9.9)] {
        for c in ["cl", "cm"] {
            text += &format!(
                "{frame},{}/frame_{frame}_{c}_phase.csv,10.0,{av},{k}\n",
                data.display()
            );
        }
    }
    let m = dir.join("mcalister.csv");
    std::fs::write(&m, text).unwrap();
    Some(m)
}

#[test]
fn a_static_divergence_is_labelled_so_not_called_a_limit_cycle() {
    let dir = tempfile::tempdir().unwrap();
    let Some(m) = mcalister_manifest(dir.path()) else {
        return;
    };
    // The fit of the defect's report: plain least squares with the thesis's one-hinge curve
    // and free set (the defaults since, a Gaussian prior, a hinge choice and the camber
    // constants, give another fit whose bending family at 0 deg has no static divergence to
    // label).
    let o = stallfit(
        &[
            "pipeline",
            m.to_str().unwrap(),
            "--out-dir",
            "rep",
            "--prior-width",
            "none",
            "--hinges",
            "prior",
            "--free",
            "alpha1,b1,r10,r12,r20,r22,r30,r32",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = stdout(&o);
    assert!(!summary.contains("0.00 Hz"), "{summary}");
    let o = stallfit(
        &[
            "flutter",
            "boundary",
            "--family",
            "bending",
            "--fit",
            "rep/fit.toml",
            "--root-angles-deg",
            "0:0:1",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let row: Vec<&str> = text.lines().nth(1).unwrap().split(',').collect();
    assert_eq!(row[1], "divergence", "{text}");
    // Its speed is the static divergence speed of the same fit (the HBM row of the report's
    // linear flutter table, eqs 3.144-3.145 at zero frequency) to 0.05 m/s.
    let linear = std::fs::read_to_string(dir.path().join("rep/linear_flutter.csv")).unwrap();
    let hbm: Vec<&str> = linear
        .lines()
        .find(|l| l.starts_with("hbm"))
        .unwrap()
        .split(',')
        .collect();
    let divergence: f64 = hbm[5].parse().unwrap();
    let speed: f64 = row[2].parse().unwrap();
    assert!((speed - divergence).abs() < 0.05, "{speed} vs {divergence}");
    assert_eq!(row[3], "0");
}

#[test]
fn table1_reference_columns_appear_only_for_the_thesis_wing() {
    let dir = tempfile::tempdir().unwrap();
    let thesis = include_str!("../data/wings/chen1993.toml");
    std::fs::write(dir.path().join("thesis.toml"), thesis).unwrap();
    // The same file with a stiffer torsion spring is another wing.
    let stiffer: String = thesis
        .lines()
        .map(|l| {
            if l.trim_start().starts_with("torsional_stiffness_n_rad") {
                let v: f64 = l.split('=').nth(1).unwrap().trim().parse().unwrap();
                format!("torsional_stiffness_n_rad = {}", 1.5 * v)
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(dir.path().join("other.toml"), stiffer).unwrap();
    for (wing, reference) in [("thesis.toml", true), ("other.toml", false)] {
        for cmd in [vec!["flutter", "linear"], vec!["tables", "1"]] {
            let mut args = cmd.clone();
            args.extend(["--wing", wing]);
            let o = stallfit(&args, dir.path());
            assert!(o.status.success(), "{}", stderr(&o));
            let text = stdout(&o);
            let header = text.lines().next().unwrap();
            assert_eq!(header.contains("table1_"), reference, "{wing}: {header}");
        }
    }
}

// --- Consistency -------------------------------------------------------------------------

#[test]
fn every_command_validates_a_fit_file_the_same_way() {
    let dir = tempfile::tempdir().unwrap();
    let table5 = include_str!("../fits/chen1993-table5.toml");
    // Each edit makes a set no airfoil has: b1 = 1e9, a negative lift slope, r20 < 0.
    for (from, to, key) in [
        (
            "post_stall_slope_per_rad = 8.30",
            "post_stall_slope_per_rad = 1e9",
            "lift.post_stall_slope_per_rad",
        ),
        (
            "slope_per_rad = 6.28",
            "slope_per_rad = -6.28",
            "lift.slope_per_rad",
        ),
        ("r20 = 0.246", "r20 = -0.246", "lift.r_parabolas.r20"),
    ] {
        assert!(table5.contains(from));
        std::fs::write(dir.path().join("bad.toml"), table5.replacen(from, to, 1)).unwrap();
        let runs: [&[&str]; 4] = [
            &[
                "model",
                "--fit",
                "bad.toml",
                "--alpha0-deg",
                "9.8",
                "--alphav-deg",
                "9.9",
                "--k",
                "0.104",
            ],
            &["tables", "7", "--fit", "bad.toml"],
            &[
                "flutter",
                "statics",
                "--fit",
                "bad.toml",
                "--root-angle-deg",
                "5",
            ],
            &["pipeline", "--prior", "bad.toml", "--out-dir", "r"],
        ];
        for args in runs {
            let o = stallfit(args, dir.path());
            assert!(!o.status.success(), "{args:?} accepted {key}");
            let e = stderr(&o);
            assert!(e.contains("bad.toml") && e.contains(key), "{args:?}: {e}");
        }
    }
}

#[test]
fn every_command_validates_angles_and_amplitudes_the_same_way() {
    let dir = tempfile::tempdir().unwrap();
    let runs: [(&[&str], &str); 6] = [
        (
            &[
                "model",
                "--alpha0-deg",
                "95",
                "--alphav-deg",
                "5",
                "--k",
                "0.1",
            ],
            "alpha0_deg",
        ),
        (
            &["flutter", "statics", "--root-angle-deg", "120"],
            "root_angle_deg",
        ),
        (
            &[
                "flutter",
                "lco",
                "--root-angle-deg",
                "5",
                "--max-amplitude-deg",
                "1000",
            ],
            "max_amplitude_deg",
        ),
        (
            &["flutter", "lco", "--root-angle-deg", "5", "--step-deg", "0"],
            "step_deg",
        ),
        (
            &["flutter", "boundary", "--root-angles-deg", "0:120:60"],
            "root_angles_deg",
        ),
        (
            &["simulate", "--root-angle-deg", "100", "--speed-mps", "10"],
            "root_angle_deg",
        ),
    ];
    for (args, name) in runs {
        let o = stallfit(args, dir.path());
        assert!(!o.status.success(), "{args:?}");
        let e = stderr(&o);
        assert!(e.contains(&format!("`{name}`")), "{args:?}: {e}");
    }
    // An amplitude of zero is one error, said once, not once per root angle.
    let o = stallfit(&["flutter", "boundary", "--amplitude-deg", "0"], dir.path());
    assert!(!o.status.success());
    assert_eq!(
        stderr(&o).matches("amplitude_deg").count(),
        1,
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_manifest_angle_out_of_range_names_the_manifest_line() {
    let dir = tempfile::tempdir().unwrap();
    copy_bundled_loops(dir.path());
    std::fs::write(
        dir.path().join("m.csv"),
        "case,file,alpha0_deg,alphav_deg,k\n1,table6_case1.csv,9.8,9.9,0.104\n2,table6_case2.csv,95,9.9,0.151\n",
    )
    .unwrap();
    let o = stallfit(&["pipeline", "m.csv", "--out-dir", "r"], dir.path());
    let e = stderr(&o);
    assert!(
        e.contains("m.csv, line 3") && e.contains("alpha0_deg"),
        "{e}"
    );
}

#[test]
fn synth_traced_refuses_cycles_it_cannot_make() {
    let dir = tempfile::tempdir().unwrap();
    let base = [
        "synth",
        "--alpha0-deg",
        "9.8",
        "--alphav-deg",
        "9.9",
        "--k",
        "0.151",
        "--layout",
        "traced",
    ];
    let o = stallfit(&base, dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let mut args = base.to_vec();
    args.extend(["--cycles", "5"]);
    let o = stallfit(&args, dir.path());
    assert!(!o.status.success());
    assert!(stderr(&o).contains("`cycles` = 5"), "{}", stderr(&o));
}

#[test]
fn model_loop_has_a_limit() {
    let dir = tempfile::tempdir().unwrap();
    let o = stallfit(
        &[
            "model",
            "--alpha0-deg",
            "9.8",
            "--alphav-deg",
            "9.9",
            "--k",
            "0.104",
            "--loop",
            "100000000",
        ],
        dir.path(),
    );
    assert!(!o.status.success());
    assert!(stderr(&o).contains("at most"), "{}", stderr(&o));
}

#[test]
fn the_pipeline_runs_on_its_built_in_loops_from_anywhere() {
    // No manifest: the bundled loops come from the binary, not from the source tree, and the
    // report names them as built in.
    let dir = tempfile::tempdir().unwrap();
    let o = stallfit(&["pipeline", "--out-dir", "r"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let index = std::fs::read_to_string(dir.path().join("r/index.md")).unwrap();
    assert!(
        index.contains("data/synthetic/table6_case1.csv (built in)"),
        "{index}"
    );
    assert!(!index.contains(env!("CARGO_MANIFEST_DIR")), "{index}");
    // Six loop files of six cases (data/synthetic/cases.csv); the manifest is no loop file.
    assert!(
        index.contains("from 6 loop file(s) of 6 case(s)"),
        "{index}"
    );
}

#[test]
fn a_manifest_given_twice_counts_its_cases_once() {
    let dir = tempfile::tempdir().unwrap();
    copy_bundled_loops(dir.path());
    let o = stallfit(
        &["pipeline", "cases.csv", "./cases.csv", "--out-dir", "r"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("fit: 6 cases"), "{}", stdout(&o));
    let h = std::fs::read_to_string(dir.path().join("r/harmonics.csv")).unwrap();
    // One cl and one cm row per case.
    assert_eq!(h.lines().count(), 1 + 12, "{h}");
}

#[test]
fn fit_weights_take_the_comma_form() {
    let dir = tempfile::tempdir().unwrap();
    copy_bundled_loops(dir.path());
    let o = stallfit(&["pipeline", "cases.csv", "--out-dir", "r"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    for weights in [vec!["1,1,1,0.5,0.5"], vec!["1", "1", "1", "0.5", "0.5"]] {
        let mut args = vec![
            "fit",
            "--harmonics",
            "r/harmonics.csv",
            "--out",
            "f.toml",
            "--force",
            "--weights",
        ];
        args.extend(weights.iter().copied());
        let o = stallfit(&args, dir.path());
        assert!(o.status.success(), "{weights:?}: {}", stderr(&o));
    }
    let o = stallfit(
        &[
            "fit",
            "--harmonics",
            "r/harmonics.csv",
            "--out",
            "g.toml",
            "--weights",
            "1,1",
        ],
        dir.path(),
    );
    assert!(!o.status.success());
    assert!(stderr(&o).contains("five are needed"), "{}", stderr(&o));
}

#[test]
fn a_manifest_row_naming_a_missing_loop_file_is_named_by_its_line() {
    let dir = tempfile::tempdir().unwrap();
    copy_bundled_loops(dir.path());
    std::fs::write(
        dir.path().join("m.csv"),
        "case,file,alpha0_deg,alphav_deg,k\n1,table6_case1.csv,9.8,9.9,0.104\n2,nowhere.csv,9.8,9.9,0.151\n",
    )
    .unwrap();
    let o = stallfit(&["pipeline", "m.csv", "--out-dir", "r"], dir.path());
    let e = stderr(&o);
    assert!(
        e.contains("m.csv, line 3, column `file`") && e.contains("nowhere.csv"),
        "{e}"
    );
}

#[test]
fn the_limit_cycle_onset_does_not_depend_on_the_amplitude_step() {
    // Issue: with steps of 0.05 deg or less the branch at root angle 1 deg started on another
    // root (HARM7d1: 34-38 m/s instead of ~21 m/s; Table 5: nothing found). The branch now
    // starts at 0.5 deg whatever the step: its 0.5-deg cycle is the same for steps 0.01, 0.05,
    // 0.1 and 0.5 deg within 0.01 m/s, with both the Table 5 and the HARM7d1 constants.
    let dir = tempfile::tempdir().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for fit in ["fits/chen1993-table5.toml", "fits/chen1993-harm7d1.toml"] {
        let fit = root.join(fit);
        let mut speeds = Vec::new();
        for step in ["0.01", "0.05", "0.1", "0.5"] {
            let o = stallfit(
                &[
                    "flutter",
                    "lco",
                    "--root-angle-deg",
                    "1",
                    "--step-deg",
                    step,
                    "--max-amplitude-deg",
                    "2",
                    "--fit",
                    fit.to_str().unwrap(),
                ],
                dir.path(),
            );
            assert!(o.status.success(), "{step}: {}", stderr(&o));
            let text = stdout(&o);
            let row = text
                .lines()
                .skip(1)
                .map(|l| l.split(',').collect::<Vec<_>>())
                .find(|c| (c[1].parse::<f64>().unwrap() - 0.5).abs() < 1e-6)
                .unwrap_or_else(|| panic!("{step}: no 0.5-deg row in {text}"));
            assert_eq!(row[0], "torsion");
            speeds.push(row[2].parse::<f64>().unwrap());
            // The smallest amplitude is the step: the branch is sampled on its grid.
            let first: Vec<&str> = text.lines().nth(1).unwrap().split(',').collect();
            let a: f64 = first[1].parse().unwrap();
            assert!(
                (a - step.parse::<f64>().unwrap()).abs() < 1e-6,
                "{step}: {a}"
            );
        }
        for s in &speeds {
            assert!(
                (s - speeds[3]).abs() < 0.01,
                "{}: {speeds:?}",
                fit.display()
            );
        }
    }
}

#[test]
fn simulate_detects_a_settled_bending_type_cycle() {
    // Issue: at root angle 6 deg and 15 m/s the motion settles into a ~3.1 Hz bending-type
    // cycle (7.9 torsion periods long) that the cycle cutter discarded ("not periodic"). The
    // independent check is the harmonic balance's bending-family branch at the same root
    // angle, interpolated to 15 m/s: the simulation must settle at its frequency (1 %) and
    // mean angle (0.1 deg), and at its amplitude within 6 % (the one-harmonic truncation).
    let dir = tempfile::tempdir().unwrap();
    let o = stallfit(
        &["simulate", "--root-angle-deg", "6", "--speed-mps", "15"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let row: Vec<String> = text
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(String::from)
        .collect();
    assert_eq!(row[3], "settled", "{text}");
    let (amplitude, frequency, mean): (f64, f64, f64) = (
        row[0].parse().unwrap(),
        row[1].parse().unwrap(),
        row[2].parse().unwrap(),
    );
    let o = stallfit(
        &[
            "flutter",
            "lco",
            "--root-angle-deg",
            "6",
            "--family",
            "bending",
            "--max-amplitude-deg",
            "3",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let branch: Vec<Vec<f64>> = stdout(&o)
        .lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .skip(1)
                .take(4)
                .map(|c| c.parse().unwrap())
                .collect()
        })
        .collect();
    let w = branch
        .windows(2)
        .find(|w| w[0][1] <= 15.0 && 15.0 <= w[1][1])
        .expect("the bending branch passes 15 m/s");
    let t = (15.0 - w[0][1]) / (w[1][1] - w[0][1]);
    let at = |j: usize| w[0][j] + t * (w[1][j] - w[0][j]);
    assert!(
        (frequency / at(2) - 1.0).abs() < 0.01,
        "{frequency} vs {}",
        at(2)
    );
    assert!((mean - at(3)).abs() < 0.1, "{mean} vs {}", at(3));
    assert!(
        (amplitude / at(0) - 1.0).abs() < 0.06,
        "{amplitude} vs {}",
        at(0)
    );
}

#[test]
fn synth_streams_its_output() {
    // The streamed CSV written through `--out` is byte for byte the bundled exact record that
    // make.sh wrote (data/synthetic/make.sh); the closed-pipe test covers standard output.
    let dir = tempfile::tempdir().unwrap();
    let args = [
        "synth",
        "--alpha0-deg",
        "9.8",
        "--alphav-deg",
        "9.9",
        "--k",
        "0.104",
        "--cycles",
        "3",
        "--samples-per-cycle",
        "64",
        "--out",
        "s.csv",
    ];
    let o = stallfit(&args, dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(dir.path().join("s.csv")).unwrap(),
        include_str!("../data/synthetic/case1_phase_exact.csv")
    );
}

#[test]
fn a_root_angle_branch_that_turns_back_says_so() {
    // HARM7d1 constants: the 1-deg cycle followed from 1 deg turns back near 4.9 deg (the
    // limit-cycle tests) and returns past 1 deg; the command says why it stops there.
    let dir = tempfile::tempdir().unwrap();
    let fit = Path::new(env!("CARGO_MANIFEST_DIR")).join("fits/chen1993-harm7d1.toml");
    let o = stallfit(
        &[
            "flutter",
            "boundary",
            "--fit",
            fit.to_str().unwrap(),
            "--root-angles-deg",
            "1:10:0.5",
            "--continuation",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("turns back"), "{}", stderr(&o));
    // Issue: with the unscaled arclength check, a corrector could land on the fold's other
    // sheet (35 m/s instead of 20.7 m/s at 2 deg) in a step that looked short, and the branch
    // turned back at 2 deg; which build did so depended on the last bits of the arithmetic.
    // The whole branch: up the slow sheet to the fold between 4.5 and 5 deg (grid angle 4.5
    // met twice), back down the fast sheet to 1 deg (limit-cycle tests: the fold lies between
    // 4 and 5 deg and the returning sheet is faster).
    let rows: Vec<(f64, f64)> = String::from_utf8_lossy(&o.stdout)
        .lines()
        .skip(1)
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            (c[0].parse().unwrap(), c[2].parse().unwrap())
        })
        .collect();
    let slow_at_2 = rows.iter().find(|r| (r.0 - 2.0).abs() < 1e-9).unwrap().1;
    // The slow sheet at 2 deg is the lowest-speed cycle there, which the boundary search
    // (onset from the static path, no continuation) finds on its own: the reference.
    let o2 = stallfit(
        &[
            "flutter",
            "boundary",
            "--fit",
            fit.to_str().unwrap(),
            "--root-angles-deg",
            "2:2:1",
        ],
        dir.path(),
    );
    assert!(o2.status.success(), "{}", stderr(&o2));
    let searched: f64 = String::from_utf8_lossy(&o2.stdout)
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .nth(2)
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        (slow_at_2 - searched).abs() < 0.05,
        "{rows:?} against {searched}"
    );
    assert_eq!(
        rows.iter().filter(|r| (r.0 - 4.5).abs() < 1e-9).count(),
        2,
        "{rows:?}"
    );
    let last = rows.last().unwrap();
    assert!((last.0 - 1.0).abs() < 1e-9 && last.1 > 30.0, "{rows:?}");
    // 1 to 4.5 deg up the slow sheet and 4.5 back to 1 down the fast one: 8 + 8 grid points.
    assert_eq!(rows.len(), 16, "{rows:?}");
}

#[test]
fn a_fit_input_with_coefficients_the_fit_has_no_section_for_says_so() {
    // Issue: `fit` refused cn rows with a garbled message. C_N is fitted now (issue "Refit from
    // the public dynamic-stall databases"); a table with only a coefficient the ONERA fit has
    // no section for (cd) is refused with its file and line; an unknown name lists the known
    // ones.
    let dir = tempfile::tempdir().unwrap();
    let header = "coefficient,alpha0_deg,alphav_deg,k,c0,s1,c1,s2,c2\n";
    let row = ",9.8,9.9,0.104,0.63,0.69,0.32,0.12,0.01\n";
    std::fs::write(dir.path().join("cd.csv"), format!("{header}cd{row}cd{row}")).unwrap();
    let o = stallfit(
        &["fit", "--harmonics", "cd.csv", "--out", "f.toml"],
        dir.path(),
    );
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("cd.csv, line 2") && e.contains("`cd` rows cannot be fitted"),
        "{e}"
    );
    std::fs::write(dir.path().join("cx.csv"), format!("{header}cx{row}")).unwrap();
    let o = stallfit(
        &["fit", "--harmonics", "cx.csv", "--out", "f.toml"],
        dir.path(),
    );
    let e = stderr(&o);
    assert!(
        e.contains("cx.csv, line 2") && e.contains("cl, cm, cn"),
        "{e}"
    );
    assert!(!dir.path().join("f.toml").exists());
}

#[test]
fn fit_takes_the_harmonics_commands_table_with_its_drag_rows_and_says_what_it_left_out() {
    // Issue: `stallfit harmonics` writes cd and ct rows for a Glasgow run beside cl, cn and
    // cm, and `fit --harmonics` refused the whole table for them, so its own output had to be
    // filtered by hand. The fit now takes the rows it has sections for, names the rows it
    // left out on stderr, and fits what it would fit without them: the same lift section as
    // the table without the drag rows (the bundled Table 7 harmonics).
    let dir = tempfile::tempdir().unwrap();
    let table = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("data/chen1993/table7_experimental.csv"),
    )
    .unwrap();
    std::fs::write(dir.path().join("plain.csv"), &table).unwrap();
    let with_drag = format!(
        "{table}7,cd,9.8,9.9,0.104,0.20,0.15,0.05,0.02,0.01\n8,ct,9.8,9.9,0.104,-0.1,0.02,0.01,0.0,0.0\n"
    );
    std::fs::write(dir.path().join("drag.csv"), with_drag).unwrap();
    let lift_of = |input: &str, out: &str| {
        let o = stallfit(
            &[
                "fit",
                "--harmonics",
                input,
                "--free",
                "r10,r20",
                "--out",
                out,
            ],
            dir.path(),
        );
        assert!(o.status.success(), "{}", stderr(&o));
        let t: toml::Table = std::fs::read_to_string(dir.path().join(out))
            .unwrap()
            .parse()
            .unwrap();
        (t["lift"].clone(), stderr(&o))
    };
    let (plain, quiet) = lift_of("plain.csv", "plain.toml");
    let (drag, said) = lift_of("drag.csv", "drag.toml");
    assert_eq!(plain, drag);
    assert!(!quiet.contains("left out"), "{quiet}");
    assert!(
        said.contains("drag.csv: left out 2 row(s) of `cd`, `ct`"),
        "{said}"
    );
}

#[test]
fn the_pipeline_states_the_fit_verdict_with_its_reasons() {
    // The fit's verdict per coefficient is printed on stderr and at the top of index.md, and
    // each parameter it names as not identified (or on a bound) is one the fit summary marks
    // free and not identified (relative standard error above 0.5, or on a bound).
    let dir = tempfile::tempdir().unwrap();
    let o = stallfit(&["pipeline", "--out-dir", "r"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("fit verdict cl: ") && e.contains("fit verdict cm: "),
        "{e}"
    );
    let index = std::fs::read_to_string(dir.path().join("r/index.md")).unwrap();
    let top = &index[..index.find("## Provenance").unwrap()];
    assert!(top.contains("- cl: ") && top.contains("- cm: "), "{top}");
    let summary = std::fs::read_to_string(dir.path().join("r/fit_summary.csv")).unwrap();
    let mut lines = summary.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    for line in lines {
        let c: Vec<&str> = line.split(',').collect();
        let named = top.lines().any(|l| {
            l.starts_with(&format!("- {}: ", c[col("coefficient")]))
                && (l.contains(&format!("{} not identified", c[col("parameter")]))
                    || l.contains(&format!("{} on a bound", c[col("parameter")])))
        });
        let flagged = c[col("free")] == "true" && c[col("identified")] == "false";
        assert_eq!(named, flagged, "{line}");
    }
}

// --- Trustworthy refits -------------------------------------------------------------------

/// A static polar of the Table 5 lift curve (a0 6.28 /rad, α1 10 deg, b1 8.3 /rad; Table 5),
/// noise-free, at the given angles (deg).
fn table5_polar(angles: impl Iterator<Item = f64>) -> String {
    let mut s = String::from("alpha_deg,cl\n");
    for d in angles {
        let a = d.to_radians();
        let dev = if d > 10.0 {
            8.3 * (a - 10f64.to_radians())
        } else if d < -10.0 {
            8.3 * (a + 10f64.to_radians())
        } else {
            0.0
        };
        s += &format!("{d},{}\n", 6.28 * a - dev);
    }
    s
}

#[test]
fn fit_and_pipeline_hold_a_polars_static_curve_alike() {
    // Issue: `fit --static` refitted alpha1 and b1 (the default --free holds them) while
    // `pipeline --static` held the polar's curve. One rule now: held unless
    // --static-curve refitted. Both must give the polar's own curve (Table 5's, to 0.05 deg
    // and 1 %).
    let dir = tempfile::tempdir().unwrap();
    copy_bundled_loops(dir.path());
    std::fs::write(
        dir.path().join("polar.csv"),
        table5_polar((-8..=24).map(|i| i as f64)),
    )
    .unwrap();
    let o = stallfit(
        &[
            "pipeline",
            "cases.csv",
            "--static",
            "polar.csv",
            "--out-dir",
            "rep",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = stallfit(
        &[
            "fit",
            "--harmonics",
            "rep/harmonics.csv",
            "--static",
            "polar.csv",
            "--out",
            "f.toml",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    for file in ["rep/fit.toml", "f.toml"] {
        let t: toml::Table = std::fs::read_to_string(dir.path().join(file))
            .unwrap()
            .parse()
            .unwrap();
        let lift = &t["lift"];
        let a1 = lift["stall_angle_deg"].as_float().unwrap();
        let b1 = lift["post_stall_slope_per_rad"].as_float().unwrap();
        let a0 = lift["slope_per_rad"].as_float().unwrap();
        assert!((a1 - 10.0).abs() < 0.05, "{file}: alpha1 {a1}");
        assert!((b1 - 8.3).abs() < 0.083, "{file}: b1 {b1}");
        assert!((a0 - 6.28).abs() < 0.0628, "{file}: a0 {a0}");
    }
}

#[test]
fn a_polar_of_post_stall_angles_only_is_refused_with_its_range() {
    // Issue: a polar covering only post-stall angles gave a0 = 54 /rad and a flutter report.
    let dir = tempfile::tempdir().unwrap();
    copy_bundled_loops(dir.path());
    std::fs::write(
        dir.path().join("polar.csv"),
        table5_polar((12..=30).map(|i| i as f64)),
    )
    .unwrap();
    let o = stallfit(
        &[
            "pipeline",
            "cases.csv",
            "--static",
            "polar.csv",
            "--out-dir",
            "rep",
        ],
        dir.path(),
    );
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("polar.csv") && e.contains("12.0 to 30.0 deg") && e.contains("missing"),
        "{e}"
    );
    assert!(!dir.path().join("rep").exists());
}

#[test]
fn zero_harmonic_weights_are_refused() {
    // Issue: zero weights reported every parameter identified with standard error 0.
    let dir = tempfile::tempdir().unwrap();
    let h = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/chen1993/table7_experimental.csv");
    let o = stallfit(
        &[
            "fit",
            "--harmonics",
            h.to_str().unwrap(),
            "--weights",
            "1,1,1,0,0",
            "--out",
            "f.toml",
        ],
        dir.path(),
    );
    assert!(!o.status.success());
    assert!(stderr(&o).contains("weights.s2"), "{}", stderr(&o));
    assert!(!dir.path().join("f.toml").exists());
}

#[test]
fn a_parameter_on_a_bound_is_never_reported_identified() {
    // Issue: the moment's r12, r22, r32 sat exactly on their bounds (-20, -20, -50) with the
    // McAlister frames and a polar, and some fits reported such parameters as identified.
    let mc = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/mcalister1982");
    if !mc.is_dir() {
        eprintln!(
            "SKIPPED: ../shared/data/mcalister1982 is not present; the bound check did not run"
        );
        return;
    }
    let mc = std::fs::canonicalize(mc).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let mut manifest = String::from("case,file,alpha0_deg,alphav_deg,k\n");
    for (frame, av, k) in [(8019, 9.9, 0.104), (8021, 10.0, 0.151), (8023, 9.9, 0.253)] {
        for c in ["cl", "cm"] {
            manifest += &format!(
                "{frame},{},10,{av},{k}\n",
                mc.join(format!("frame_{frame}_{c}_phase.csv")).display()
            );
        }
    }
    std::fs::write(dir.path().join("mc.csv"), manifest).unwrap();
    let polar = mc.join("frame_13205_cl_alpha.csv");
    // Plain least squares (--prior-width none) lets the undetermined r's wander to their
    // bounds, as in the issue; with the default Gaussian prior they stay near the prior
    // (checked at the end).
    let o = stallfit(
        &[
            "pipeline",
            "mc.csv",
            "--static",
            polar.to_str().unwrap(),
            "--out-dir",
            "rep",
            "--prior-width",
            "none",
            "--static-curve",
            "held",
        ],
        dir.path(),
    );
    // The frames determine none of the r's with the polar's curve held: the fit fails, and
    // the pipeline stops before flutter unless told to go on, then says so in the report.
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("the fit failed") && stderr(&o).contains("--accept-poor-fit"),
        "{}",
        stderr(&o)
    );
    assert!(!dir.path().join("rep").exists());
    let o = stallfit(
        &[
            "pipeline",
            "mc.csv",
            "--static",
            polar.to_str().unwrap(),
            "--out-dir",
            "rep",
            "--accept-poor-fit",
            "--prior-width",
            "none",
            "--static-curve",
            "held",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let index = std::fs::read_to_string(dir.path().join("rep/index.md")).unwrap();
    assert_eq!(
        index.matches("come from a failed fit").count(),
        2,
        "{index}"
    );
    let summary = std::fs::read_to_string(dir.path().join("rep/fit_summary.csv")).unwrap();
    let mut lines = summary.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let bounds = stallfit::aero::PARAMETER_RANGES;
    let mut on_bound = 0;
    for l in lines {
        let c: Vec<&str> = l.split(',').collect();
        let Some(i) = stallfit::fit::dynamic::parameter_index(c[col("parameter")]) else {
            continue;
        };
        if c[col("free")] != "true" || i == 0 || i == 1 {
            continue;
        }
        let v: f64 = c[col("value")].parse().unwrap();
        let (lo, hi) = bounds[i];
        if (v - lo).abs() < 1e-6 * (hi - lo) || (v - hi).abs() < 1e-6 * (hi - lo) {
            on_bound += 1;
            assert_eq!(c[col("identified")], "false", "{l}");
            assert_eq!(c[col("status")], "at a bound", "{l}");
        }
    }
    assert!(
        on_bound > 0,
        "the frames still drive some parameter to a bound: {summary}"
    );
    // With the default Gaussian prior no parameter ends on a bound.
    let o = stallfit(
        &[
            "pipeline",
            "mc.csv",
            "--static",
            polar.to_str().unwrap(),
            "--out-dir",
            "rep2",
            "--accept-poor-fit",
            "--static-curve",
            "held",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = std::fs::read_to_string(dir.path().join("rep2/fit_summary.csv")).unwrap();
    assert!(!summary.contains("at a bound"), "{summary}");
    // The default fits the static curve to the polar and the loops together: a physical
    // curve (issue: slope 5.5-7 /rad, stall 9-13 deg) from a fit that does not fail.
    let o = stallfit(
        &[
            "pipeline",
            "mc.csv",
            "--static",
            polar.to_str().unwrap(),
            "--out-dir",
            "rep3",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let t: toml::Table = std::fs::read_to_string(dir.path().join("rep3/fit.toml"))
        .unwrap()
        .parse()
        .unwrap();
    let a0 = t["lift"]["slope_per_rad"].as_float().unwrap();
    let a1 = t["lift"]["stall_angle_deg"].as_float().unwrap();
    assert!(
        (5.5..7.0).contains(&a0) && (9.0..13.0).contains(&a1),
        "{a0} {a1}"
    );
}

/// Issue 18.6: the linear rows ignored the fit (21.44 m/s whatever the fitted lift slope).
/// The typical section's divergence speed is `sqrt(2 Kα / (ρ b² a0))` for a mid-chord
/// centre of gravity and no aerodynamic moment slope (thesis section 2.2, `2π → a0`), so a fit
/// with lift slope 5.75 per rad must give `V_D(6.28) · sqrt(6.28 / 5.75)` (to 1e-9 relative),
/// and its flutter speed must rise (a smaller slope loads the section less).
#[test]
fn flutter_linear_uses_the_fitted_lift_slope() {
    let dir = tempfile::tempdir().unwrap();
    let table5 = include_str!("../fits/chen1993-table5.toml");
    let soft = table5.replacen("slope_per_rad = 6.28", "slope_per_rad = 5.75", 1);
    assert_ne!(soft, table5);
    std::fs::write(dir.path().join("soft.toml"), soft).unwrap();
    let rows = |args: &[&str]| -> Vec<(String, f64, f64)> {
        let o = stallfit(args, dir.path());
        assert!(o.status.success(), "{}", stderr(&o));
        stdout(&o)
            .lines()
            .skip(1)
            .map(|l| {
                let f: Vec<&str> = l.split(',').collect();
                (
                    f[0].to_string(),
                    f[3].parse().unwrap(),
                    f[5].parse().unwrap(),
                )
            })
            .collect()
    };
    let published = rows(&["flutter", "linear"]);
    let fitted = rows(&["flutter", "linear", "--fit", "soft.toml"]);
    for ((m, u0, vd0), (_, u1, vd1)) in published.iter().zip(&fitted) {
        let expected = vd0 * (6.28f64 / 5.75).sqrt();
        assert!(
            (vd1 - expected).abs() < 1e-9 * expected,
            "{m}: divergence {vd1} against {expected}"
        );
        assert!(u1 > &(u0 + 0.2), "{m}: flutter {u1} m/s against {u0} m/s");
    }
    // The published set gives Table 1 (21.44 m/s Padé, 0.05 m/s; docs/ERRATA.md).
    assert!((published[0].1 - 21.44).abs() < 0.05, "{published:?}");
    // The pipeline's report and `tables 1` use the same air loads.
    let tables = rows(&["tables", "1", "--fit", "soft.toml"]);
    for ((m, u, vd), (_, u1, vd1)) in tables.iter().zip(&fitted) {
        assert!((u - u1).abs() < 1e-9 && (vd - vd1).abs() < 1e-9, "{m}");
    }
}

/// Issue 18: holding a real polar's static curve made the prediction of loops it was not fitted
/// on worse (C_L harmonics rms 0.167 with a polar against 0.119 without). With frame 13205 as
/// the polar, fitted jointly with the loops at the default weight, leave-one-out prediction of
/// the three McAlister loops' C_L is no worse than without the polar (1 % allowance for the
/// optimiser). (That the curve is physical, slope 5.5-7 /rad and stall 9-13 deg, is
/// `a_parameter_on_a_bound_is_never_reported_identified`'s last check.)
#[test]
fn a_real_polar_does_not_make_loop_prediction_worse() {
    let dir = tempfile::tempdir().unwrap();
    let Some(m) = mcalister_manifest(dir.path()) else {
        return;
    };
    let polar = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/data/mcalister1982/frame_13205_cl_alpha.csv");
    let pooled_cl = |extra: &[&str]| -> f64 {
        // The defect was the thesis's (frozen) model's; with r at the instantaneous
        // deviation the same polar still costs C_L prediction (0.091 against 0.072,
        // docs/validation.md), which issue 41's polar work owns.
        let mut args = vec![
            "validate",
            m.to_str().unwrap(),
            "--folds",
            "3",
            "--pooled",
            "--r-mode",
            "frozen",
        ];
        args.extend_from_slice(extra);
        let o = stallfit(&args, dir.path());
        assert!(o.status.success(), "{}", stderr(&o));
        let text = stdout(&o);
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
        lines
            .map(|l| l.split(',').collect::<Vec<&str>>())
            .find(|c| c[col("coefficient")] == "cl" && c[col("regime")] == "all")
            .map(|c| c[col("prediction_harmonic_rms")].parse().unwrap())
            .unwrap()
    };
    let without = pooled_cl(&[]);
    let with = pooled_cl(&["--static", polar.to_str().unwrap()]);
    assert!(
        with <= 1.01 * without,
        "C_L prediction {with} with the polar against {without} without"
    );
}

/// A loop with none of the fitted coefficients (here a drag-only file) drew a fit figure of
/// its case with the model at k = NaN: the case had no fit case to take its motion from.
/// Such a loop is now left out of the fit figures (its harmonics are still in the report).
#[test]
fn a_loop_without_a_fitted_coefficient_draws_no_fit_figure_at_nan_k() {
    let dir = tempfile::tempdir().unwrap();
    copy_bundled_loops(dir.path());
    // The case 1 loop with its C_L column relabelled as drag and its C_M column dropped.
    let text = std::fs::read_to_string(dir.path().join("table6_case1.csv")).unwrap();
    let drag: String = text
        .lines()
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            let cd = if cells[0] == "phase_deg" {
                "cd"
            } else {
                cells[2]
            };
            format!("{},{},{cd}\n", cells[0], cells[1])
        })
        .collect();
    std::fs::write(dir.path().join("drag_only.csv"), drag).unwrap();
    let manifest = "case,file,alpha0_deg,alphav_deg,k\n\
        2,table6_case2.csv,9.8,9.9,0.151\n3,table6_case3.csv,9.8,9.9,0.253\n\
        4,table6_case4.csv,14.9,9.9,0.104\n9,drag_only.csv,9.8,9.9,0.104\n";
    std::fs::write(dir.path().join("m.csv"), manifest).unwrap();
    let o = stallfit(&["pipeline", "m.csv", "--out-dir", "report"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let figures = dir.path().join("report/figures");
    assert!(figures.join("fit_loop_case_2.svg").exists());
    assert!(!figures.join("fit_loop_case_9.svg").exists());
    for e in std::fs::read_dir(&figures).unwrap() {
        let svg = std::fs::read_to_string(e.unwrap().path()).unwrap();
        assert!(!svg.contains("k = NaN"));
    }
}

/// `flutter boundary --continuation` with its default angles (from 0 deg) stopped at once with
/// "did not converge". The reason is physical: the symmetric wing's 1-deg cycle lies at
/// Table 1's HBM flutter speed (21.70 m/s), above the static divergence speed (20.86 m/s
/// printed, 20.81-20.83 by careful implementations; docs/ERRATA.md), and off the symmetric angle
/// the equilibrium from low speed is lost at divergence. The stop now says so.
#[test]
fn root_angle_continuation_from_zero_says_why_it_cannot_leave_the_symmetric_wing() {
    let dir = tempfile::tempdir().unwrap();
    let o = stallfit(
        &["flutter", "boundary", "--continuation", "--no-stability"],
        dir.path(),
    );
    let err = stderr(&o);
    assert!(
        err.contains("above the static divergence speed") && err.contains("--root-angles-deg"),
        "{err}"
    );
    // The zero-angle point itself is still reported (Table 1 HBM row, 0.05 m/s).
    let first = stdout(&o).lines().nth(1).unwrap_or_default().to_string();
    let speed: f64 = first.split(',').nth(2).unwrap().parse().unwrap();
    assert!((speed - 21.70).abs() < 0.05, "{first}");
}
