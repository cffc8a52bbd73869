//! Output folders: a run's files appear only if the whole run succeeds, and
//! a folder debristrack did not write is never written into.
//!
//! [`OutputDir::open`] accepts a folder that is absent (it is created), empty,
//! or marked by a [`MANIFEST_FILE`] from an earlier run. It records what the
//! folder held. Callers then write their files into it (each one atomically,
//! through [`super::Output`]). [`OutputDir::commit`] writes the manifest:
//! the earlier entries that still exist, plus every file this run made or
//! changed. Dropping an `OutputDir` without committing (an error, a panic)
//! removes the files this run created, and the folder itself if the run
//! created it. A signal removes a folder the run created (see
//! [`super::cleanup`]). Files that were there before are never removed, and
//! files the run replaced keep their new content: each file is replaced
//! atomically, but a folder is not a transaction.
//!
//! The report writer ([`crate::report::write_report`]) uses the same
//! manifest to decide what `--force` may replace. No thesis equation.

use super::cleanup::{register, Registered};
use super::output::OutputError;
use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

/// The file that marks a folder as written by debristrack: one relative
/// path per line, after a comment line.
pub const MANIFEST_FILE: &str = ".debristrack-manifest";

/// The manifest's first line.
const MANIFEST_HEADER: &str =
    "# files debristrack wrote into this folder: it replaces only these (and `report --force` removes only these)";

/// A file's identity for change detection: length and modification time.
type Stamp = (u64, Option<SystemTime>);

/// An output folder being written.
#[derive(Debug)]
pub struct OutputDir {
    dir: PathBuf,
    created: bool,
    before: BTreeMap<PathBuf, Stamp>,
    committed: bool,
    registered: Option<Registered>,
}

impl OutputDir {
    /// Open `dir` for writing (see the module doc for what is accepted).
    pub fn open(dir: &Path) -> Result<OutputDir, OutputError> {
        let create = |source| OutputError::Create {
            path: dir.to_path_buf(),
            source,
        };
        match fs::symlink_metadata(dir) {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                fs::create_dir_all(dir).map_err(create)?;
                return Ok(OutputDir {
                    dir: dir.to_path_buf(),
                    created: true,
                    before: BTreeMap::new(),
                    committed: false,
                    registered: Some(register(dir)),
                });
            }
            Err(e) => return Err(create(e)),
            Ok(_) if !dir.is_dir() => {
                return Err(OutputError::NotOurs {
                    dir: dir.to_path_buf(),
                    why: "exists and is not a folder".into(),
                })
            }
            Ok(_) => {}
        }
        let before = list_files(dir).map_err(create)?;
        if !before.is_empty() && read_manifest(dir).is_none() {
            return Err(OutputError::NotOurs {
                dir: dir.to_path_buf(),
                why: format!(
                    "holds files that debristrack did not write (it has no {MANIFEST_FILE}); choose a new or empty folder"
                ),
            });
        }
        Ok(OutputDir {
            dir: dir.to_path_buf(),
            created: false,
            before,
            committed: false,
            registered: None,
        })
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.dir
    }

    /// Keep what was written and write the manifest.
    pub fn commit(mut self) -> Result<(), OutputError> {
        let now = list_files(&self.dir).map_err(|source| OutputError::Commit {
            path: self.dir.clone(),
            source,
        })?;
        let mut listed: Vec<PathBuf> = read_manifest(&self.dir)
            .unwrap_or_default()
            .into_iter()
            .filter(|p| now.contains_key(p))
            .collect();
        for (p, stamp) in &now {
            if self.before.get(p) != Some(stamp) && !listed.contains(p) {
                listed.push(p.clone());
            }
        }
        listed.sort();
        write_manifest(&self.dir, &listed)?;
        self.committed = true;
        self.registered = None;
        Ok(())
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        if self.committed {
            return;
        }
        if self.created {
            let _ = fs::remove_dir_all(&self.dir);
            return;
        }
        let Ok(now) = list_files(&self.dir) else {
            return;
        };
        for p in now.keys().filter(|p| !self.before.contains_key(*p)) {
            let _ = fs::remove_file(self.dir.join(p));
        }
        remove_empty_dirs(&self.dir);
    }
}

/// Every regular file under `dir` (relative paths, the manifest left out),
/// with its stamp. Links are listed, not followed.
pub fn list_files(dir: &Path) -> std::io::Result<BTreeMap<PathBuf, Stamp>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![PathBuf::new()];
    while let Some(rel) = stack.pop() {
        for entry in fs::read_dir(dir.join(&rel))? {
            let entry = entry?;
            let path = rel.join(entry.file_name());
            let meta = entry.metadata()?;
            if meta.is_dir() {
                stack.push(path);
            } else if path != Path::new(MANIFEST_FILE) {
                out.insert(path, (meta.len(), meta.modified().ok()));
            }
        }
    }
    Ok(out)
}

/// The manifest's entries, or `None` when there is no manifest.
pub fn read_manifest(dir: &Path) -> Option<Vec<PathBuf>> {
    let text = fs::read_to_string(dir.join(MANIFEST_FILE)).ok()?;
    Some(
        text.lines()
            .map(str::trim)
            .filter(|l| !l.is_empty() && !l.starts_with('#'))
            .map(PathBuf::from)
            .filter(|p| p.is_relative() && !p.components().any(|c| c.as_os_str() == ".."))
            .collect(),
    )
}

/// Write the manifest of `files` (relative paths) into `dir`.
pub fn write_manifest(dir: &Path, files: &[PathBuf]) -> Result<(), OutputError> {
    let mut text = format!("{MANIFEST_HEADER}\n");
    for f in files {
        text.push_str(&f.to_string_lossy());
        text.push('\n');
    }
    let path = dir.join(MANIFEST_FILE);
    let mut out = super::Output::create(Some(&path))?;
    out.writer()
        .write_all(text.as_bytes())
        .map_err(|source| OutputError::Commit {
            path: path.clone(),
            source,
        })?;
    out.finish()
}

/// Remove folders under `dir` that are empty (deepest first).
pub fn remove_empty_dirs(dir: &Path) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if e.file_type().is_ok_and(|t| t.is_dir()) {
            remove_empty_dirs(&p);
            let _ = fs::remove_dir(&p);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_run_leaves_nothing_and_a_committed_one_is_listed() {
        let root = tempfile::tempdir().unwrap();
        let dir = root.path().join("out");
        {
            let o = OutputDir::open(&dir).unwrap();
            fs::create_dir_all(o.path().join("images")).unwrap();
            fs::write(o.path().join("images/a.csv"), "a").unwrap();
        } // dropped: failure
        assert!(!dir.exists());
        let o = OutputDir::open(&dir).unwrap();
        fs::write(o.path().join("a.csv"), "a").unwrap();
        o.commit().unwrap();
        assert_eq!(read_manifest(&dir).unwrap(), vec![PathBuf::from("a.csv")]);
        // A second run that fails keeps the first run's files.
        {
            let o = OutputDir::open(&dir).unwrap();
            fs::write(o.path().join("b.csv"), "b").unwrap();
            fs::create_dir(o.path().join("sub")).unwrap();
        }
        assert!(dir.join("a.csv").exists() && !dir.join("b.csv").exists());
        assert!(!dir.join("sub").exists());
    }

    #[test]
    fn a_folder_of_someone_elses_files_is_refused() {
        let root = tempfile::tempdir().unwrap();
        fs::write(root.path().join("notes.txt"), "mine").unwrap();
        let e = OutputDir::open(root.path()).unwrap_err();
        assert!(e.is_usage() && e.to_string().contains(MANIFEST_FILE), "{e}");
        let file = root.path().join("notes.txt");
        assert!(OutputDir::open(&file).unwrap_err().is_usage());
        assert_eq!(fs::read_to_string(&file).unwrap(), "mine");
        let empty = root.path().join("empty");
        fs::create_dir(&empty).unwrap();
        OutputDir::open(&empty).unwrap().commit().unwrap();
        assert!(empty.join(MANIFEST_FILE).is_file());
    }
}
