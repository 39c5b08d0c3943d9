//! Output folders (a pipeline report, a set of figures): written into a staging folder beside
//! the target and renamed into place at the end, and replaced only when they are stallfit's.
//!
//! The rules that keep a user's files safe:
//! - every folder stallfit writes carries a mark, the file [`REPORT_MARK`] holding the tool's
//!   name and version;
//! - an existing target is replaced only with `force`, and then only when it is a folder that
//!   carries the mark (or is empty), is not a symbolic link, and neither is, contains nor lies
//!   inside one of the command's inputs;
//! - a staging folder is registered while it is being written, so that a SIGINT or SIGTERM
//!   handler can remove it ([`remove_active_staging`]), and it holds a file with the writing
//!   process's id, so that the next run can remove the ones a killed process left
//!   ([`remove_stale_staging`]).

use crate::error::{Error, Result};
use crate::report::{write_atomically, OutputFormat, Table};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Name of the file that marks a folder as written by stallfit.
pub const REPORT_MARK: &str = ".stallfit-report";

/// Name prefix of staging folders.
const STAGING_PREFIX: &str = ".stallfit-report-";

/// Name of the file in a staging folder that holds the writing process's id.
const STAGING_OWNER: &str = ".stallfit-staging-pid";

/// Staging folders being written by this process.
static ACTIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn io(path: &Path, source: std::io::Error) -> Error {
    Error::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn refuse(path: &Path, reason: String) -> Error {
    Error::UnsafeOutput {
        path: path.to_path_buf(),
        reason,
    }
}

/// The absolute form of `p` with symbolic links resolved as far as the path exists (a
/// missing tail is appended as written).
pub fn resolved(p: &Path) -> PathBuf {
    let abs = if p.is_absolute() {
        p.to_path_buf()
    } else {
        std::env::current_dir().map_or_else(|_| p.to_path_buf(), |d| d.join(p))
    };
    let mut tail = Vec::new();
    let mut head = abs.as_path();
    loop {
        if let Ok(c) = head.canonicalize() {
            let mut out = c;
            for t in tail.iter().rev() {
                out.push(t);
            }
            return out;
        }
        match (head.parent(), head.file_name()) {
            (Some(parent), Some(name)) => {
                tail.push(name.to_os_string());
                head = parent;
            }
            _ => return abs,
        }
    }
}

/// Checks that `target` may be written as a whole folder: missing or empty, or (with `force`)
/// a folder stallfit wrote that holds none of `inputs`.
pub fn check_folder_target(target: &Path, force: bool, inputs: &[PathBuf]) -> Result<()> {
    let meta = match std::fs::symlink_metadata(target) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(io(target, e)),
    };
    if meta.file_type().is_symlink() {
        return Err(refuse(
            target,
            "is a symbolic link; stallfit replaces only a report folder it wrote".into(),
        ));
    }
    if !meta.is_dir() {
        return Err(refuse(
            target,
            "is not a folder; stallfit replaces only a report folder it wrote".into(),
        ));
    }
    let empty = std::fs::read_dir(target)
        .map_err(|e| io(target, e))?
        .next()
        .is_none();
    if empty {
        // Nothing to lose: an empty folder is replaced as if it were missing.
        return Ok(());
    }
    if !force {
        return Err(Error::WouldOverwrite {
            path: target.to_path_buf(),
        });
    }
    let resolved_target = resolved(target);
    for input in inputs {
        let input = resolved(input);
        if input.starts_with(&resolved_target) {
            return Err(refuse(
                target,
                format!(
                    "holds `{}`, an input of this run; choose another folder",
                    input.display()
                ),
            ));
        }
    }
    if !target.join(REPORT_MARK).is_file() {
        return Err(refuse(
            target,
            format!(
                "is a folder stallfit did not write (it has no `{REPORT_MARK}` file); \
                 --force replaces only stallfit's own report folders"
            ),
        ));
    }
    Ok(())
}

/// Removes the staging folders this process is writing (for a SIGINT or SIGTERM handler).
///
/// The registry stays locked when this returns, so that no write of this process recreates a
/// removed folder: call it only just before the process ends.
pub fn remove_active_staging() {
    let mut active = ACTIVE.lock().unwrap_or_else(|p| p.into_inner());
    for d in active.drain(..) {
        let _ = std::fs::remove_dir_all(d);
    }
    std::mem::forget(active);
}

fn register(dir: &Path, active: bool) {
    let mut a = ACTIVE.lock().unwrap_or_else(|p| p.into_inner());
    if active {
        a.push(dir.to_path_buf());
    } else {
        a.retain(|d| d != dir);
    }
}

/// Whether the process `pid` still runs (on Linux by `/proc`; elsewhere assumed so).
fn process_alive(pid: u32) -> bool {
    if cfg!(target_os = "linux") {
        Path::new("/proc").join(pid.to_string()).exists()
    } else {
        true
    }
}

/// Removes the staging folders in `parent` that a stallfit process left when it was killed
/// (its id recorded inside and no such process running), returning what was removed.
pub fn remove_stale_staging(parent: &Path) -> Vec<PathBuf> {
    let mut removed = Vec::new();
    let Ok(entries) = std::fs::read_dir(parent) else {
        return removed;
    };
    for e in entries.flatten() {
        let name = e.file_name();
        if !name.to_string_lossy().starts_with(STAGING_PREFIX) {
            continue;
        }
        let path = e.path();
        let Ok(text) = std::fs::read_to_string(path.join(STAGING_OWNER)) else {
            continue;
        };
        let Ok(pid) = text.trim().parse::<u32>() else {
            continue;
        };
        if pid != std::process::id()
            && !process_alive(pid)
            && std::fs::remove_dir_all(&path).is_ok()
        {
            removed.push(path);
        }
    }
    removed
}

/// An output folder being written: files go into a staging folder beside the target, which
/// [`Staging::finish`] renames into place. Dropping it unfinished removes the staging folder.
pub struct Staging {
    dir: Option<tempfile::TempDir>,
    files: Vec<String>,
    stale_removed: Vec<PathBuf>,
}

impl Staging {
    /// Starts a folder that will replace `target`, after checking (before any work) that
    /// `target` may be replaced ([`check_folder_target`]). Stale staging folders of killed
    /// runs beside the target are removed first ([`Staging::stale_removed`] lists them).
    pub fn begin(target: &Path, force: bool, inputs: &[PathBuf]) -> Result<Self> {
        check_folder_target(target, force, inputs)?;
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        std::fs::create_dir_all(&parent).map_err(|e| io(&parent, e))?;
        let stale_removed = remove_stale_staging(&parent);
        let dir = tempfile::Builder::new()
            .prefix(STAGING_PREFIX)
            .tempdir_in(&parent)
            .map_err(|e| io(&parent, e))?;
        register(dir.path(), true);
        let s = Self {
            dir: Some(dir),
            files: Vec::new(),
            stale_removed,
        };
        s.put(
            STAGING_OWNER,
            format!("{}\n", std::process::id()).as_bytes(),
        )?;
        s.put(
            REPORT_MARK,
            format!(
                "written by stallfit {}; `--force` may replace this folder\n",
                env!("CARGO_PKG_VERSION")
            )
            .as_bytes(),
        )?;
        Ok(s)
    }

    /// Stale staging folders removed when this one began.
    pub fn stale_removed(&self) -> &[PathBuf] {
        &self.stale_removed
    }

    /// The files written so far, relative to the folder (the mark left out).
    pub fn files(&self) -> &[String] {
        &self.files
    }

    fn path(&self) -> &Path {
        self.dir.as_ref().expect("staging folder present").path()
    }

    fn put(&self, name: &str, contents: &[u8]) -> Result<()> {
        // Writes happen under the registry's lock, so a signal handler that removes the
        // folder (and ends the process holding the lock) never races a write recreating it.
        let active = ACTIVE.lock().unwrap_or_else(|p| p.into_inner());
        if !active.iter().any(|d| d == self.path()) {
            return Err(Error::Io {
                path: self.path().to_path_buf(),
                source: std::io::Error::new(
                    std::io::ErrorKind::Interrupted,
                    "the run was interrupted",
                ),
            });
        }
        let path = self.path().join(name);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(|e| io(parent, e))?;
        }
        write_atomically(&path, contents, false)
    }

    /// Writes the file `name` (a path relative to the folder).
    pub fn write(&mut self, name: &str, contents: &[u8]) -> Result<()> {
        self.put(name, contents)?;
        self.files.push(name.to_string());
        Ok(())
    }

    /// Writes a table as `stem.csv` and `stem.md`.
    pub fn table(&mut self, stem: &str, t: &Table) -> Result<()> {
        self.write(
            &format!("{stem}.csv"),
            t.render(OutputFormat::Csv).as_bytes(),
        )?;
        self.write(&format!("{stem}.md"), t.render(OutputFormat::Md).as_bytes())
    }

    /// Moves the staging folder to `target`, replacing an earlier stallfit folder when
    /// `force` (checked again: the target may have changed during the run).
    pub fn finish(mut self, target: &Path, force: bool, inputs: &[PathBuf]) -> Result<Vec<String>> {
        let staged = self.dir.take().expect("staging folder present").keep();
        let result = (|| {
            check_folder_target(target, force, inputs)?;
            std::fs::remove_file(staged.join(STAGING_OWNER)).map_err(|e| io(&staged, e))?;
            // Files are written 0600 by the temporary folder's creation mode: open it up.
            #[cfg(unix)]
            {
                use std::os::unix::fs::PermissionsExt;
                std::fs::set_permissions(&staged, std::fs::Permissions::from_mode(0o755))
                    .map_err(|e| io(&staged, e))?;
            }
            if std::fs::symlink_metadata(target).is_ok() {
                let parent = staged.parent().unwrap_or(Path::new("."));
                let old = tempfile::Builder::new()
                    .prefix(".stallfit-old-")
                    .tempdir_in(parent)
                    .map_err(|e| io(parent, e))?
                    .keep();
                std::fs::remove_dir(&old).map_err(|e| io(&old, e))?;
                std::fs::rename(target, &old).map_err(|e| io(target, e))?;
                std::fs::rename(&staged, target).map_err(|e| io(target, e))?;
                std::fs::remove_dir_all(&old).map_err(|e| io(&old, e))?;
            } else {
                std::fs::rename(&staged, target).map_err(|e| io(target, e))?;
            }
            Ok(())
        })();
        register(&staged, false);
        if result.is_err() && staged.exists() {
            let _ = std::fs::remove_dir_all(&staged);
        }
        result.map(|_| std::mem::take(&mut self.files))
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        if let Some(d) = self.dir.take() {
            register(d.path(), false);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_only_marked_folders() {
        let root = tempfile::tempdir().unwrap();
        let target = root.path().join("report");
        let mut s = Staging::begin(&target, false, &[]).unwrap();
        s.write("a.txt", b"a").unwrap();
        assert_eq!(s.finish(&target, false, &[]).unwrap(), vec!["a.txt"]);
        assert!(target.join(REPORT_MARK).is_file());
        // A second run replaces its own folder with --force.
        let s = Staging::begin(&target, true, &[]).unwrap();
        s.finish(&target, true, &[]).unwrap();
        assert!(!target.join("a.txt").exists());
        // A user's folder is refused.
        let user = root.path().join("notes");
        std::fs::create_dir(&user).unwrap();
        std::fs::write(user.join("n.txt"), b"mine").unwrap();
        let e = Staging::begin(&user, true, &[]).err().unwrap().to_string();
        assert!(e.contains("did not write"), "{e}");
        // Only the target and the user's folder are left: no staging folders.
        assert_eq!(std::fs::read_dir(root.path()).unwrap().count(), 2);
    }

    #[test]
    fn refuses_a_folder_holding_an_input() {
        let root = tempfile::tempdir().unwrap();
        let target = root.path().join("report");
        Staging::begin(&target, false, &[])
            .unwrap()
            .finish(&target, false, &[])
            .unwrap();
        let input = target.join("cases.csv");
        std::fs::write(&input, b"x").unwrap();
        let e = Staging::begin(&target, true, &[input]).err().unwrap();
        assert!(e.to_string().contains("an input of this run"), "{e}");
    }
}
