//! Output folders: a run's files appear only if the whole run succeeds, and
//! a folder debristrack did not write, or that another command wrote, is
//! never written into.
//!
//! [`OutputDir::open`] accepts a folder that is absent (it is created),
//! empty, or marked by a manifest ([`super::manifest`]) from an earlier run
//! of the same [`OutputKind`]; any other folder is refused (exit 2). It
//! records what the folder held. Callers then write their files into it,
//! each one atomically, through [`super::Output`], and make sub-folders with
//! [`create_dirs`]; both record each new file and folder before making it
//! ([`super::cleanup`]). No output is ever written through a symbolic link
//! inside the folder ([`refuse_links_inside`]). [`OutputDir::commit`] writes
//! the manifest: the earlier entries that still exist, plus every file this
//! run made or changed. Dropping an `OutputDir` without committing (an
//! error, a panic) removes exactly the files and folders this run created,
//! and the folder itself if the run created it; a signal does the same.
//! Files and folders that were there before (the user's own empty folders
//! too) are never removed, and files the run replaced keep their new
//! content: each file is replaced atomically, but a folder is not a
//! transaction.
//!
//! The report writer ([`crate::report::write_report`]) uses the same
//! manifest to decide what `--force` may replace. No thesis equation.

use super::cleanup::{change_files, OpenDir, Registered, Removal};
pub use super::manifest::OutputKind;
use super::manifest::{write_manifest, Manifest, MANIFEST_FILE};
use super::output::OutputError;
use super::paths::lexical_path;
use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

/// A file's identity for change detection: length and modification time.
type Stamp = (u64, Option<SystemTime>);

/// An output folder being written.
#[derive(Debug)]
pub struct OutputDir {
    dir: PathBuf,
    kind: OutputKind,
    before: BTreeMap<PathBuf, Stamp>,
    /// The records of what this run creates inside (dropped last).
    open: Option<OpenDir>,
    /// The folder itself when this run created it.
    created: Option<Registered>,
}

impl OutputDir {
    /// Open `dir` for a command of `kind` (see the module doc for what is
    /// accepted).
    pub fn open(dir: &Path, kind: OutputKind) -> Result<OutputDir, OutputError> {
        let create = |source| OutputError::Create {
            path: dir.to_path_buf(),
            source,
        };
        let mut created = None;
        match fs::symlink_metadata(dir) {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                created = Some(
                    // Made and recorded under one lock: a signal sees both
                    // or neither (and no token drops inside the change).
                    change_files(|c| {
                        fs::create_dir_all(dir)?;
                        Ok(c.record_temp(dir, Removal::Tree))
                    })
                    .map_err(create)?,
                );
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
        match Manifest::read(dir) {
            Some(m) => {
                m.check_kind(dir, kind)?;
                refuse_listed_links(dir, &m)?;
            }
            None if !before.is_empty() => {
                return Err(OutputError::NotOurs {
                    dir: dir.to_path_buf(),
                    why: format!(
                        "holds files that debristrack did not write (it has no {MANIFEST_FILE}); choose a new or empty folder"
                    ),
                })
            }
            None => {}
        }
        Ok(OutputDir {
            dir: dir.to_path_buf(),
            kind,
            before,
            open: Some(OpenDir::open(dir)),
            created,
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
        let mut listed: Vec<PathBuf> = Manifest::read(&self.dir)
            .map(|m| m.files)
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
        write_manifest(&self.dir, self.kind, &listed)?;
        if let Some(open) = self.open.take() {
            open.keep();
        }
        self.created = None;
        Ok(())
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        let Some(open) = self.open.take() else {
            return;
        };
        open.remove_created();
        if self.created.is_some() {
            let _ = change_files(|_| fs::remove_dir_all(&self.dir));
        }
    }
}

/// Refuse a folder where a file its manifest lists is now a symbolic link
/// (someone put it there): caught before anything is written.
fn refuse_listed_links(dir: &Path, m: &Manifest) -> Result<(), OutputError> {
    for f in &m.files {
        let p = dir.join(f);
        if fs::symlink_metadata(&p).is_ok_and(|md| md.file_type().is_symlink()) {
            return Err(OutputError::LinkInOutputDir {
                path: p.clone(),
                link: p,
            });
        }
    }
    Ok(())
}

/// Refuse `path` when, inside an open output folder, any part of it below
/// the folder is a symbolic link: an output is never written through one.
pub fn refuse_links_inside(path: &Path) -> Result<(), OutputError> {
    let Some(dir) = super::cleanup::enclosing_output_dir(path) else {
        return Ok(());
    };
    let full = lexical_path(path);
    let Ok(rest) = full.strip_prefix(&dir) else {
        return Ok(());
    };
    let mut p = dir.clone();
    for part in rest.components() {
        p.push(part);
        if fs::symlink_metadata(&p).is_ok_and(|m| m.file_type().is_symlink()) {
            return Err(OutputError::LinkInOutputDir {
                path: path.to_path_buf(),
                link: p,
            });
        }
    }
    Ok(())
}

/// Create the folder `dir` and its missing parents, each recorded before it
/// is made (inside an output folder, a link on the way is refused).
pub fn create_dirs(dir: &Path) -> Result<(), OutputError> {
    refuse_links_inside(dir)?;
    let missing: Vec<&Path> = dir
        .ancestors()
        .take_while(|p| !p.as_os_str().is_empty() && fs::symlink_metadata(p).is_err())
        .collect();
    for p in missing.into_iter().rev() {
        change_files(|c| {
            c.record_output(p, Removal::EmptyDir);
            match fs::create_dir(p) {
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && p.is_dir() => Ok(()),
                r => r,
            }
        })
        .map_err(|source| OutputError::Create {
            path: p.to_path_buf(),
            source,
        })?;
    }
    Ok(())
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

/// Every folder under `dir` (relative paths), links not followed.
pub fn list_dirs(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    let mut stack = vec![PathBuf::new()];
    while let Some(rel) = stack.pop() {
        for entry in fs::read_dir(dir.join(&rel))? {
            let entry = entry?;
            if entry.file_type()?.is_dir() {
                let path = rel.join(entry.file_name());
                stack.push(path.clone());
                out.push(path);
            }
        }
    }
    out.sort();
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_run_leaves_nothing_and_a_committed_one_is_listed() {
        let root = tempfile::tempdir().unwrap();
        let dir = root.path().join("out");
        let write = |p: &Path, text: &str| {
            let mut o = super::super::Output::create(Some(p)).unwrap();
            o.writer().write_all(text.as_bytes()).unwrap();
            o.finish().unwrap();
        };
        {
            let o = OutputDir::open(&dir, OutputKind::Synth).unwrap();
            create_dirs(&o.path().join("images")).unwrap();
            write(&o.path().join("images/a.csv"), "a");
        } // dropped: failure
        assert!(!dir.exists());
        let o = OutputDir::open(&dir, OutputKind::Synth).unwrap();
        write(&o.path().join("a.csv"), "a");
        o.commit().unwrap();
        let m = Manifest::read(&dir).unwrap();
        assert_eq!(m.files, vec![PathBuf::from("a.csv")]);
        assert!(m.is_kind(OutputKind::Synth));
        // A second run that fails keeps the first run's files and the
        // user's own empty folder, and removes its own.
        fs::create_dir(dir.join("mine")).unwrap();
        {
            let o = OutputDir::open(&dir, OutputKind::Synth).unwrap();
            write(&o.path().join("b.csv"), "b");
            create_dirs(&o.path().join("sub/deeper")).unwrap();
        }
        assert!(dir.join("a.csv").exists() && !dir.join("b.csv").exists());
        assert!(!dir.join("sub").exists() && dir.join("mine").is_dir());
        // Another kind is refused.
        let e = OutputDir::open(&dir, OutputKind::Calibration).unwrap_err();
        assert!(e.is_usage() && e.to_string().contains("synth scene"), "{e}");
    }

    #[test]
    fn a_folder_of_someone_elses_files_is_refused() {
        let root = tempfile::tempdir().unwrap();
        fs::write(root.path().join("notes.txt"), "mine").unwrap();
        let e = OutputDir::open(root.path(), OutputKind::Synth).unwrap_err();
        assert!(e.is_usage() && e.to_string().contains(MANIFEST_FILE), "{e}");
        let file = root.path().join("notes.txt");
        assert!(OutputDir::open(&file, OutputKind::Synth)
            .unwrap_err()
            .is_usage());
        assert_eq!(fs::read_to_string(&file).unwrap(), "mine");
        let empty = root.path().join("empty");
        fs::create_dir(&empty).unwrap();
        OutputDir::open(&empty, OutputKind::Synth)
            .unwrap()
            .commit()
            .unwrap();
        assert!(empty.join(MANIFEST_FILE).is_file());
    }

    #[cfg(unix)]
    #[test]
    fn a_link_inside_an_output_folder_is_never_written_through() {
        let root = tempfile::tempdir().unwrap();
        let victim = root.path().join("victim.csv");
        fs::write(&victim, "precious").unwrap();
        let dir = root.path().join("out");
        let o = OutputDir::open(&dir, OutputKind::Synth).unwrap();
        std::os::unix::fs::symlink(&victim, dir.join("truth.csv")).unwrap();
        std::os::unix::fs::symlink(root.path(), dir.join("sub")).unwrap();
        for p in ["truth.csv", "sub/x.csv"] {
            let e = super::super::Output::create(Some(&o.path().join(p))).err();
            assert!(
                matches!(e, Some(OutputError::LinkInOutputDir { .. })),
                "{p}"
            );
        }
        assert!(create_dirs(&o.path().join("sub/deeper")).is_err());
        assert_eq!(fs::read_to_string(&victim).unwrap(), "precious");
    }
}
