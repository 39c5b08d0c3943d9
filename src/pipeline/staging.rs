//! The report folder, written beside its target and renamed into place at the end.

use crate::error::{Error, Result};
use crate::report::{write_atomically, OutputFormat, Table};
use std::path::Path;

/// A report folder being written: files go into a staging folder beside the target.
pub(super) struct Staging {
    pub(super) dir: tempfile::TempDir,
    pub(super) files: Vec<String>,
}

impl Staging {
    pub(super) fn write(&mut self, name: &str, contents: &[u8]) -> Result<()> {
        let path = self.dir.path().join(name);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(|source| Error::Io {
                path: parent.to_path_buf(),
                source,
            })?;
        }
        write_atomically(&path, contents, false)?;
        self.files.push(name.to_string());
        Ok(())
    }

    pub(super) fn table(&mut self, stem: &str, t: &Table) -> Result<()> {
        self.write(
            &format!("{stem}.csv"),
            t.render(OutputFormat::Csv).as_bytes(),
        )?;
        self.write(&format!("{stem}.md"), t.render(OutputFormat::Md).as_bytes())
    }

    /// Moves the staging folder to `target`, replacing an earlier report when `force`.
    pub(super) fn finish(self, target: &Path, force: bool) -> Result<Vec<String>> {
        let io = |path: &Path, source| Error::Io {
            path: path.to_path_buf(),
            source,
        };
        let staged = self.dir.keep();
        let result = (|| {
            // Files are written 0600 by the temporary folder's creation mode: open it up.
            #[cfg(unix)]
            {
                use std::os::unix::fs::PermissionsExt;
                std::fs::set_permissions(&staged, std::fs::Permissions::from_mode(0o755))
                    .map_err(|e| io(&staged, e))?;
            }
            if target.exists() {
                if !force {
                    return Err(Error::WouldOverwrite {
                        path: target.to_path_buf(),
                    });
                }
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
        if result.is_err() && staged.exists() {
            let _ = std::fs::remove_dir_all(&staged);
        }
        result.map(|_| self.files)
    }
}
