//! The bundled synthetic loops: the six Table 6 cases, in the source tree and built into
//! the binary.

use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// The manifest of the bundled synthetic loops in the source tree (`data/synthetic/cases.csv`:
/// the six Table 6 cases synthesized from `fits/chen1993-table5.toml`). An installed binary
/// does not have the source tree: it uses [`BundledLoops`], the same files built in.
pub fn bundled_manifest() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data/synthetic/cases.csv")
}

/// The bundled loops' files, built into the binary (name, contents).
const BUNDLED_FILES: [(&str, &str); 7] = [
    ("cases.csv", include_str!("../../data/synthetic/cases.csv")),
    (
        "table6_case1.csv",
        include_str!("../../data/synthetic/table6_case1.csv"),
    ),
    (
        "table6_case2.csv",
        include_str!("../../data/synthetic/table6_case2.csv"),
    ),
    (
        "table6_case3.csv",
        include_str!("../../data/synthetic/table6_case3.csv"),
    ),
    (
        "table6_case4.csv",
        include_str!("../../data/synthetic/table6_case4.csv"),
    ),
    (
        "table6_case5.csv",
        include_str!("../../data/synthetic/table6_case5.csv"),
    ),
    (
        "table6_case6.csv",
        include_str!("../../data/synthetic/table6_case6.csv"),
    ),
];

/// The bundled synthetic loops (the six Table 6 cases), built into the binary and written
/// to a private temporary folder for as long as the value lives, so that the pipeline runs
/// on them wherever the binary is installed.
pub struct BundledLoops {
    dir: tempfile::TempDir,
}

impl BundledLoops {
    /// Writes the built-in files to a fresh temporary folder.
    pub fn unpack() -> Result<Self> {
        let dir = tempfile::Builder::new()
            .prefix("stallfit-bundled-")
            .tempdir()
            .map_err(|source| Error::Io {
                path: std::env::temp_dir(),
                source,
            })?;
        for (name, text) in BUNDLED_FILES {
            let path = dir.path().join(name);
            std::fs::write(&path, text).map_err(|source| Error::Io { path, source })?;
        }
        Ok(Self { dir })
    }

    /// The manifest of the unpacked loops.
    pub fn manifest(&self) -> PathBuf {
        self.dir.path().join("cases.csv")
    }

    /// The folder the files are unpacked in.
    pub fn folder(&self) -> &Path {
        self.dir.path()
    }
}
