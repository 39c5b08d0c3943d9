//! Mach-dependent fit files (issue 41, item 2): nodes fitted to the cases nearest each, the
//! table evaluated between them, and the cases' own Mach numbers carried through `validate`.

mod common;
use common::{stallfit, stderr, stdout};
use std::path::Path;

/// The pitch motions of each Mach number: mean angle, amplitude (deg) and k, from attached
/// to deep stall.
const MOTIONS: [(f64, f64, f64); 8] = [
    (4.0, 5.0, 0.1),
    (8.0, 4.0, 0.05),
    (9.0, 6.0, 0.1),
    (10.0, 5.0, 0.15),
    (11.0, 6.0, 0.05),
    (12.0, 6.0, 0.1),
    (13.0, 4.0, 0.2),
    (14.0, 8.0, 0.1),
];

fn table5() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("fits/chen1993-table5.toml"))
        .unwrap()
}

/// Table 5's set with the stall angle of both sections at `stall_deg` (the published 10 deg
/// at M 0.1; a stall 1.5 deg earlier at M 0.3, as the NACA 0012's static stall falls with
/// Mach number).
fn truth(stall_deg: f64) -> String {
    table5().replace(
        "stall_angle_deg = 10.0",
        &format!("stall_angle_deg = {stall_deg}"),
    )
}

/// The harmonics of the fit file `fit` for every motion at `mach`, as fit-case rows (by
/// `stallfit model`), cases numbered from `first`.
fn rows(dir: &Path, fit: &str, mach: f64, first: usize) -> String {
    common::model_case_rows(dir, fit, &MOTIONS, first, &format!("{mach},"))
}

/// Table 5's set whose static curves are the interpolation, a fraction `t` of the way, of
/// Table 5's curves with stall angles `stall_a` and `stall_b` (deg; b1 8.30 lift, 0.40
/// moment): the break at each stall angle with its slope weighted, `1 - t` and `t`
/// (docs of `FitTable::at_mach`).
fn blended(stall_a: f64, stall_b: f64, t: f64) -> String {
    let mut hinges = [(stall_a, 1.0 - t), (stall_b, t)];
    hinges.sort_by(|x, y| x.0.total_cmp(&y.0));
    let [(lo, w_lo), (hi, w_hi)] = hinges;
    let mut text = table5().replace("schema_version = 1", "schema_version = 2");
    for b1 in ["8.30", "0.40"] {
        let slope: f64 = b1.parse().unwrap();
        text = text.replace(
            &format!("stall_angle_deg = 10.0\npost_stall_slope_per_rad = {b1}"),
            &format!(
                "stall_angle_deg = {lo}\npost_stall_slope_per_rad = {}\nfurther_break_points = [{{ angle_deg = {hi}, slope_per_rad = {} }}]",
                w_lo * slope,
                w_hi * slope
            ),
        );
    }
    text
}

const HEADER: &str = "case,coefficient,alpha0_deg,alphav_deg,k,mach,c0,s1,c1,s2,c2\n";

fn node_stall_angles(fit: &toml::Table) -> Vec<(f64, f64)> {
    fit["mach_nodes"]
        .as_array()
        .expect("the fit has Mach nodes")
        .iter()
        .map(|n| {
            (
                n["mach"].as_float().unwrap(),
                n["lift"]["stall_angle_deg"].as_float().unwrap(),
            )
        })
        .collect()
}

#[test]
fn each_node_recovers_the_stall_angle_of_its_own_mach_number() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("low.toml"), truth(10.0)).unwrap();
    std::fs::write(dir.path().join("high.toml"), truth(8.5)).unwrap();
    let cases = format!(
        "{HEADER}{}{}",
        rows(dir.path(), "low.toml", 0.1, 1),
        rows(dir.path(), "high.toml", 0.3, 101)
    );
    std::fs::write(dir.path().join("cases.csv"), cases).unwrap();
    let o = stallfit(
        &[
            "fit",
            "--harmonics",
            "cases.csv",
            "--mach-nodes",
            "0.1,0.3",
            "--r-mode",
            "frozen",
            "--hinges",
            "1",
            "--out",
            "fit.toml",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(dir.path().join("fit.toml")).unwrap();
    let fit: toml::Table = toml::from_str(&text).unwrap();
    assert_eq!(fit["schema_version"].as_integer(), Some(5));
    let nodes = node_stall_angles(&fit);
    // The truths written into low.toml and high.toml, noise-free: to 0.05 deg.
    assert_eq!(nodes.len(), 2);
    assert!((nodes[0].0 - 0.1).abs() < 1e-12 && (nodes[1].0 - 0.3).abs() < 1e-12);
    assert!((nodes[0].1 - 10.0).abs() < 0.05, "{nodes:?}");
    assert!((nodes[1].1 - 8.5).abs() < 0.05, "{nodes:?}");
    // The pooled fit of both lies between them: neither truth.
    let pooled = fit["lift"]["stall_angle_deg"].as_float().unwrap();
    assert!(pooled > 8.6 && pooled < 9.9, "{pooled}");

    // Predicted at each case's own Mach number, the nodes leave no error; the pooled fit
    // alone (the same cases without their Mach numbers) does.
    let o = stallfit(
        &[
            "validate",
            "--train",
            "cases.csv",
            "--test",
            "cases.csv",
            "--mach-nodes",
            "0.1,0.3",
            "--r-mode",
            "frozen",
            "--hinges",
            "1",
            "--pooled",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    let line = err.lines().find(|l| l.starts_with("cl:")).expect(&err);
    let rms: f64 = line
        .split("(c0, s1, c1 rms) ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|s| s.parse().ok())
        .expect(line);
    assert!(rms < 2e-3, "{line}");
}

/// Table 5's set with two nodes written by hand: its sections with the stall angle at 10 deg
/// (M 0.1) and at 8 deg (M 0.3).
fn two_node_file() -> String {
    node_file([(0.1, 10.0), (0.3, 8.0)])
}

/// Table 5's set with a node at each `(mach, stall angle deg)`.
fn node_file(nodes: [(f64, f64); 2]) -> String {
    let at = |stall: f64| {
        move |sections: &str| {
            sections.replace(
                "stall_angle_deg = 10.0",
                &format!("stall_angle_deg = {stall}"),
            )
        }
    };
    nodes_file([
        (nodes[0].0, Box::new(at(nodes[0].1))),
        (nodes[1].0, Box::new(at(nodes[1].1))),
    ])
}

/// An edit of Table 5's sections' text.
type SectionEdit = Box<dyn Fn(&str) -> String>;

/// Table 5's set (schema 5) with a node at each Mach number, its sections Table 5's with
/// the node's edit.
fn nodes_file(nodes: [(f64, SectionEdit); 2]) -> String {
    let base = table5().replace("schema_version = 1", "schema_version = 5");
    let (_, lift_on) = base.split_at(base.find("[lift]").unwrap());
    let node = |(mach, edit): &(f64, SectionEdit)| {
        let sections = edit(lift_on)
            .replace("[lift", "[mach_nodes.lift")
            .replace("[moment", "[mach_nodes.moment");
        format!("[[mach_nodes]]\nmach = {mach}\n{sections}")
    };
    format!("{base}\n{}\n{}", node(&nodes[0]), node(&nodes[1]))
}

#[test]
fn a_mach_dependent_prior_lends_its_sections_not_its_nodes() {
    // Before the fix the refit kept the prior's nodes: a single-Mach fit file with the
    // prior's Mach nodes, which `model --mach` would then have used instead of the fit.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("nodes.toml"), two_node_file()).unwrap();
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/chen1993/table7_experimental.csv");
    let o = stallfit(
        &[
            "fit",
            "--harmonics",
            data.to_str().unwrap(),
            "--prior",
            "nodes.toml",
            "--r-mode",
            "frozen",
            "--out",
            "fit.toml",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let fit: toml::Table =
        toml::from_str(&std::fs::read_to_string(dir.path().join("fit.toml")).unwrap()).unwrap();
    assert!(fit.get("mach_nodes").is_none());
    assert!(fit["schema_version"].as_integer().unwrap() < 5);
}

#[test]
fn model_between_nodes_is_the_model_of_the_interpolated_set() {
    let dir = tempfile::tempdir().unwrap();
    // Two nodes written by hand: stall at 10 deg (M 0.1) and 8 deg (M 0.3); at M 0.15 the
    // set is a quarter of the way from the first curve to the second, written as a
    // single-Mach file.
    std::fs::write(dir.path().join("nodes.toml"), two_node_file()).unwrap();
    std::fs::write(dir.path().join("mid.toml"), blended(10.0, 8.0, 0.25)).unwrap();
    let model = |fit: &str, mach: Option<&str>| {
        let mut args = vec![
            "model",
            "--fit",
            fit,
            "--alpha0-deg",
            "12",
            "--alphav-deg",
            "6",
            "--k",
            "0.1",
        ];
        if let Some(m) = mach {
            args.extend(["--mach", m]);
        }
        let o = stallfit(&args, dir.path());
        assert!(o.status.success(), "{}", stderr(&o));
        stdout(&o)
    };
    let numbers = |text: String| -> Vec<f64> {
        text.lines()
            .skip(1)
            .flat_map(|l| {
                l.split(',')
                    .skip(1)
                    .map(|v| v.parse::<f64>().unwrap())
                    .collect::<Vec<_>>()
            })
            .collect()
    };
    let (between, by_hand) = (
        numbers(model("nodes.toml", Some("0.15"))),
        numbers(model("mid.toml", None)),
    );
    for (x, y) in between.iter().zip(&by_hand) {
        assert!((x - y).abs() < 1e-12, "{between:?} {by_hand:?}");
    }
    // Beyond the nodes the end node holds.
    assert_eq!(
        model("nodes.toml", Some("0.5")),
        model("nodes.toml", Some("0.3"))
    );
    assert_ne!(
        model("nodes.toml", Some("0.3")),
        model("nodes.toml", Some("0.1"))
    );
    // Without --mach, the pooled sections, said so.
    let o = stallfit(
        &[
            "model",
            "--fit",
            "nodes.toml",
            "--alpha0-deg",
            "12",
            "--alphav-deg",
            "6",
            "--k",
            "0.1",
        ],
        dir.path(),
    );
    assert!(
        stderr(&o).contains("has Mach nodes from M 0.100 to 0.300"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_mach_node_fit_refuses_a_case_without_a_mach_number() {
    let dir = tempfile::tempdir().unwrap();
    let o = stallfit(
        &[
            "fit",
            "--harmonics",
            common::bundled("../chen1993/table7_experimental.csv")
                .to_str()
                .unwrap(),
            "--mach-nodes",
            "0.1,0.3",
            "--out",
            "fit.toml",
        ],
        dir.path(),
    );
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("needs every case's Mach number"),
        "{}",
        stderr(&o)
    );
    assert!(!dir.path().join("fit.toml").exists());
}

#[test]
fn a_held_out_mach_number_between_nodes_is_predicted_by_interpolation() {
    // Truths whose stall angle is linear in Mach number: 10 deg at M 0.1, 9.625 at 0.15,
    // 8.5 at 0.3. Held out, M 0.15 lies a quarter of the way between the other two nodes,
    // where their interpolation is its truth; a single fit of M 0.1 and 0.3 together is
    // neither.
    let dir = tempfile::tempdir().unwrap();
    let mut cases = String::from(HEADER);
    for (i, (mach, stall)) in [(0.1, 10.0), (0.15, 9.625), (0.3, 8.5)].iter().enumerate() {
        let name = format!("truth{i}.toml");
        std::fs::write(dir.path().join(&name), truth(*stall)).unwrap();
        cases.push_str(&rows(dir.path(), &name, *mach, 100 * (i + 1)));
    }
    std::fs::write(dir.path().join("cases.csv"), cases).unwrap();
    let o = stallfit(
        &[
            "validate",
            "cases.csv",
            "--mach-groups",
            "0.1,0.15,0.3",
            "--r-mode",
            "frozen",
            "--hinges",
            "1",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let table = stdout(&o);
    let error = |fit: &str| -> f64 {
        table
            .lines()
            .find(|l| l.starts_with("0.15,") && l.contains(&format!(",{fit},cl,")))
            .expect(&table)
            .split(',')
            .nth(6)
            .unwrap()
            .parse()
            .unwrap()
    };
    let (single, nodes) = (error("single-mach"), error("mach-nodes"));
    assert!(nodes < 2e-3, "{table}");
    assert!(single > 5.0 * nodes, "{table}");
    assert!(
        stderr(&o).contains("held-out Mach group 0.15"),
        "{}",
        stderr(&o)
    );
}

/// The three NACA 0012 folders of ../shared/data (M 0.035, 0.117, 0.18-0.30), or `None`
/// (said on stderr) when any is absent.
fn naca0012_folders() -> Option<Vec<std::path::PathBuf>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data");
    let folders: Vec<_> = ["mcalister1982", "glasgow1991", "mcalister1982_naca0012_m03"]
        .iter()
        .map(|d| root.join(d))
        .collect();
    if let Some(missing) = folders.iter().find(|d| !d.is_dir()) {
        eprintln!("SKIPPED: {} is absent", missing.display());
        return None;
    }
    Some(folders)
}

#[test]
fn the_naca0012_fit_across_three_databases_is_the_shipped_one() {
    let Some(folders) = naca0012_folders() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let mut manifests = Vec::new();
    for d in &folders {
        let rel = pathdiff::diff_paths(d, dir.path()).unwrap();
        let name = format!("{}.csv", d.file_name().unwrap().to_str().unwrap());
        let o = stallfit(
            &["manifest", rel.to_str().unwrap(), "--out", &name],
            dir.path(),
        );
        assert!(o.status.success(), "{}", stderr(&o));
        manifests.push(name);
    }
    // The command of docs/validation.md.
    let mut args = vec!["fit", "--harmonics"];
    args.extend(manifests.iter().map(String::as_str));
    args.extend([
        "--mach-nodes",
        "0.035,0.09,0.27",
        "--out",
        "naca0012-mach.toml",
    ]);
    let o = stallfit(&args, dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let made = stallfit::aero::FitTable::from_path(&dir.path().join("naca0012-mach.toml")).unwrap();
    let shipped = stallfit::aero::FitTable::from_path(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("fits/naca0012-mach.toml"),
    )
    .unwrap();
    assert_eq!(made.mach_nodes, shipped.mach_nodes);
    assert_eq!((made.lift, made.moment), (shipped.lift, shipped.moment));
    // One node per database, at its frames' mean Mach number (frames.csv and the Glasgow
    // headers: 0.035-0.036; 0.115-0.119; 0.184-0.302).
    let machs: Vec<f64> = made.mach_nodes.iter().map(|n| n.mach).collect();
    assert!((machs[0] - 0.035).abs() < 0.001, "{machs:?}");
    assert!(machs[1] > 0.115 && machs[1] < 0.119, "{machs:?}");
    assert!(machs[2] > 0.184 && machs[2] < 0.302, "{machs:?}");
    // The NACA 0012's static stall comes earlier at M 0.3 than at M 0.12 (McCroskey, "The
    // phenomenon of dynamic stall", NASA TM-81264, 1981: the maximum lift falls with Mach
    // number from about M 0.2).
    let stall = |i: usize| made.mach_nodes[i].lift.stall_angle_deg;
    assert!(stall(2) < stall(1) - 0.5, "{} {}", stall(1), stall(2));
}

#[test]
fn a_boundary_point_is_flown_at_the_mach_number_of_its_own_speed() {
    // Nodes at M 0 (stall 10 deg) and M 0.1 (stall 8 deg) around the thesis wing's onset
    // speeds (M 0.03-0.06 at the default 340.3 m/s speed of sound). The matched onset at
    // speed U must be the onset of the single-Mach set interpolated by hand at M = U / 340.3,
    // and differ from the onsets of the two end sets.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("nodes.toml"),
        node_file([(0.0, 10.0), (0.1, 8.0)]),
    )
    .unwrap();
    let onset = |fit: &str| -> f64 {
        let o = stallfit(
            &[
                "flutter",
                "boundary",
                "--fit",
                fit,
                "--root-angles-deg",
                "6:6:1",
                "--no-stability",
            ],
            dir.path(),
        );
        assert!(o.status.success(), "{}", stderr(&o));
        stdout(&o)
            .lines()
            .nth(1)
            .unwrap()
            .split(',')
            .nth(2)
            .unwrap()
            .parse()
            .unwrap()
    };
    let u = onset("nodes.toml");
    let mach = u / 340.3;
    std::fs::write(
        dir.path().join("matched.toml"),
        blended(10.0, 8.0, mach / 0.1),
    )
    .unwrap();
    std::fs::write(dir.path().join("low.toml"), truth(10.0)).unwrap();
    std::fs::write(dir.path().join("high.toml"), truth(8.0)).unwrap();
    let single = onset("matched.toml");
    assert!(
        (single - u).abs() < 0.01,
        "matched {u} m/s, set at M {mach}: {single} m/s"
    );
    // Between the nodes, where the two sets are interpolated (not an end node held), and
    // neither end set's onset.
    assert!(mach > 0.0 && mach < 0.1, "{mach}");
    for end in ["low.toml", "high.toml"] {
        assert!((onset(end) - u).abs() > 0.02, "{end}");
    }
}

#[test]
fn a_linear_flutter_row_is_solved_at_the_mach_number_of_its_speed() {
    // Nodes with the lift slope 6.28 /rad at M 0 and 5.0 at M 0.2: each row's speed U must
    // be that of the single set with the slope interpolated by hand at M = U / 340.3.
    let dir = tempfile::tempdir().unwrap();
    let slope = |value: f64| -> SectionEdit {
        Box::new(move |sections: &str| {
            sections.replacen(
                "slope_per_rad = 6.28",
                &format!("slope_per_rad = {value}"),
                1,
            )
        })
    };
    let file = nodes_file([(0.0, slope(6.28)), (0.2, slope(5.0))]);
    std::fs::write(dir.path().join("nodes.toml"), file).unwrap();
    let speeds = |fit: &str| -> Vec<f64> {
        let o = stallfit(&["flutter", "linear", "--fit", fit], dir.path());
        assert!(o.status.success(), "{}", stderr(&o));
        stdout(&o)
            .lines()
            .skip(1)
            .map(|l| l.split(',').nth(3).unwrap().parse().unwrap())
            .collect()
    };
    let matched = speeds("nodes.toml");
    for (row, u) in matched.iter().enumerate() {
        let slope = 6.28 + (5.0 - 6.28) * (u / 340.3) / 0.2;
        let single = table5().replacen(
            "slope_per_rad = 6.28",
            &format!("slope_per_rad = {slope}"),
            1,
        );
        std::fs::write(dir.path().join("single.toml"), single).unwrap();
        let at = speeds("single.toml")[row];
        assert!(
            (at - u).abs() < 0.01,
            "row {row}: matched {u} m/s, set at its Mach {at} m/s"
        );
    }
    // Not the published set's speeds (21.44 m/s for the Pade row, Table 1).
    assert!((matched[0] - 21.44).abs() > 0.05, "{matched:?}");
}
