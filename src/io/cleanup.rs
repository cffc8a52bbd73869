//! Removal of what a run created when a signal stops it.
//!
//! Every file-system change a run makes to its outputs (a temporary made, a
//! folder created, a finished file renamed into place) goes through
//! [`change_files`], which holds one lock for the change and records the
//! path *before* making it (or, for a name only known once it is made, a
//! temporary's, in the same lock: the handler sees both or neither). The SIGINT/SIGTERM handler that
//! [`install_signal_cleanup`] installs (called once by the binary) takes the
//! same lock, sets [`is_interrupted`], and from then on keeps it: the run
//! stops at its next change (a safe point, between two whole changes), and
//! the handler removes exactly the recorded paths, newest first, prints
//! "interrupted" on standard error and exits with [`SIGNAL_EXIT_CODE`].
//!
//! Two kinds of record:
//!
//! - a temporary ([`Changes::record_temp`]) lives as long as its
//!   [`Registered`] token, which is dropped once the temporary is renamed
//!   into place or removed;
//! - a new output inside an open output folder ([`Changes::record_output`])
//!   belongs to that folder ([`OpenDir`]) until the folder commits (kept) or
//!   is dropped (removed, see [`super::output_dir`]). A new output outside
//!   any output folder is put in place complete and is not recorded.
//!
//! Files that existed before the run are never recorded, so never removed.
//! SIGKILL cannot be caught: a `.debristrack-*.part` left by it is safe to
//! delete. No thesis equation.

use super::paths::lexical_path;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, MutexGuard, PoisonError};

/// Exit status after cleanup on a signal (128 + SIGINT).
pub const SIGNAL_EXIT_CODE: i32 = 130;

/// What the signal handler prints on standard error.
pub const INTERRUPTED_MESSAGE: &str = "interrupted";

/// How a recorded path is removed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Removal {
    /// A file (or a link): unlinked.
    File,
    /// A folder this run created inside an output folder: removed only
    /// when empty, after the files in it.
    EmptyDir,
    /// A whole folder this run created (a temporary or a new output
    /// folder): removed with everything in it.
    Tree,
}

#[derive(Debug)]
struct Entry {
    token: u64,
    path: PathBuf,
    removal: Removal,
    /// The output folder that owns it (its token), or none for a temporary.
    owner: Option<u64>,
}

#[derive(Debug)]
struct Registry {
    next: u64,
    entries: Vec<Entry>,
    /// Output folders open now: token and absolute (unresolved) path.
    dirs: Vec<(u64, PathBuf)>,
}

static REGISTRY: Mutex<Registry> = Mutex::new(Registry {
    next: 0,
    entries: Vec::new(),
    dirs: Vec::new(),
});

/// Set by the signal handler, before it removes anything.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

fn lock() -> MutexGuard<'static, Registry> {
    REGISTRY.lock().unwrap_or_else(PoisonError::into_inner)
}

/// True once a signal asked the run to stop.
pub fn is_interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}

/// The error a change returns once the run is interrupted.
pub fn interrupted_error() -> std::io::Error {
    std::io::Error::new(std::io::ErrorKind::Interrupted, INTERRUPTED_MESSAGE)
}

/// A recorded temporary; its record goes when it is dropped.
#[derive(Debug)]
pub struct Registered(u64);

impl Drop for Registered {
    fn drop(&mut self) {
        lock().entries.retain(|e| e.token != self.0);
    }
}

/// The record of one change, inside [`change_files`]'s lock.
pub struct Changes<'a> {
    reg: &'a mut Registry,
}

impl Changes<'_> {
    fn push(&mut self, path: &Path, removal: Removal, owner: Option<u64>) -> u64 {
        self.reg.next += 1;
        let token = self.reg.next;
        self.reg.entries.push(Entry {
            token,
            path: path.to_path_buf(),
            removal,
            owner,
        });
        token
    }

    /// Record a temporary (removed on a signal until its token drops).
    pub fn record_temp(&mut self, path: &Path, removal: Removal) -> Registered {
        Registered(self.push(path, removal, None))
    }

    /// Record a new output; it belongs to the open output folder holding
    /// `path` (none: not recorded, see the module doc).
    pub fn record_output(&mut self, path: &Path, removal: Removal) {
        if let Some(owner) = owner_of(&self.reg.dirs, path) {
            self.push(path, removal, Some(owner));
        }
    }
}

/// Run one file-system change under the lock (see the module doc); once the
/// run is interrupted it is not run ([`interrupted_error`]). `change` must
/// not drop a [`Registered`] or call back into this module.
pub fn change_files<T>(
    change: impl FnOnce(&mut Changes<'_>) -> std::io::Result<T>,
) -> std::io::Result<T> {
    let mut reg = lock();
    if is_interrupted() {
        return Err(interrupted_error());
    }
    change(&mut Changes { reg: &mut reg })
}

/// The innermost open output folder holding `path`.
fn owner_of(dirs: &[(u64, PathBuf)], path: &Path) -> Option<u64> {
    let path = lexical_path(path);
    dirs.iter()
        .filter(|(_, d)| path.starts_with(d) && path != *d)
        .max_by_key(|(_, d)| d.components().count())
        .map(|(t, _)| *t)
}

/// The innermost open output folder holding `path` (absolute), if any.
pub fn enclosing_output_dir(path: &Path) -> Option<PathBuf> {
    let reg = lock();
    let token = owner_of(&reg.dirs, path)?;
    reg.dirs
        .iter()
        .find(|(t, _)| *t == token)
        .map(|(_, d)| d.clone())
}

/// An output folder open for writing: new outputs inside it are its own
/// until [`OpenDir::keep`] or [`OpenDir::remove_created`].
#[derive(Debug)]
pub struct OpenDir(u64);

impl OpenDir {
    /// Open `dir` (already there) as an output folder.
    pub fn open(dir: &Path) -> OpenDir {
        let mut reg = lock();
        reg.next += 1;
        let token = reg.next;
        reg.dirs.push((token, lexical_path(dir)));
        OpenDir(token)
    }

    /// Keep what the folder's run created: forget the records.
    pub fn keep(self) {}

    /// Remove what the folder's run created (newest first), then forget it.
    pub fn remove_created(self) {
        let mut reg = lock();
        let mut mine = Vec::new();
        reg.entries.retain(|e| {
            let own = e.owner == Some(self.0);
            if own {
                mine.push((e.path.clone(), e.removal));
            }
            !own
        });
        remove_paths(mine.iter().rev());
    }
}

impl Drop for OpenDir {
    fn drop(&mut self) {
        let mut reg = lock();
        reg.entries.retain(|e| e.owner != Some(self.0));
        reg.dirs.retain(|(t, _)| *t != self.0);
    }
}

/// Remove every recorded path now, newest first, and stop later changes.
/// Library users who install their own signal handler call this from it.
pub fn remove_registered() {
    let mut reg = lock();
    INTERRUPTED.store(true, Ordering::SeqCst);
    remove_recorded(&mut reg);
}

fn remove_recorded(reg: &mut Registry) {
    let all: Vec<(PathBuf, Removal)> = reg.entries.drain(..).map(|e| (e.path, e.removal)).collect();
    remove_paths(all.iter().rev());
}

/// Remove paths as recorded; missing ones are skipped.
fn remove_paths<'a>(paths: impl Iterator<Item = &'a (PathBuf, Removal)>) {
    for (p, removal) in paths {
        let Ok(meta) = std::fs::symlink_metadata(p) else {
            continue;
        };
        let _ = match removal {
            _ if !meta.is_dir() => std::fs::remove_file(p),
            Removal::Tree => std::fs::remove_dir_all(p),
            Removal::EmptyDir | Removal::File => std::fs::remove_dir(p),
        };
    }
}

/// Paths recorded now (for tests and diagnostics).
pub fn registered_paths() -> Vec<PathBuf> {
    lock().entries.iter().map(|e| e.path.clone()).collect()
}

/// What the handler does: take the lock for good, remove, say so, exit.
fn on_signal() {
    let mut reg = lock();
    INTERRUPTED.store(true, Ordering::SeqCst);
    remove_recorded(&mut reg);
    let _ = writeln!(std::io::stderr(), "{INTERRUPTED_MESSAGE}");
    // The lock is never released: the run stops at its next change.
    std::process::exit(SIGNAL_EXIT_CODE);
}

/// Install the SIGINT/SIGTERM handler (see the module doc). Call it once,
/// early in `main`; a second call fails, as does a platform without
/// signals.
pub fn install_signal_cleanup() -> Result<(), ctrlc::Error> {
    ctrlc::set_handler(on_signal)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_go_with_their_tokens_and_outputs_with_their_folder() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("a.part");
        let open = OpenDir::open(dir.path());
        let a = change_files(|c| {
            std::fs::write(&f, "x")?;
            Ok(c.record_temp(&f, Removal::File))
        })
        .unwrap();
        assert!(registered_paths().contains(&f));
        drop(a);
        assert!(!registered_paths().contains(&f));
        let sub = dir.path().join("sub");
        let g = sub.join("g.csv");
        change_files(|c| {
            c.record_output(&sub, Removal::EmptyDir);
            std::fs::create_dir(&sub)?;
            c.record_output(&g, Removal::File);
            std::fs::write(&g, "y")
        })
        .unwrap();
        assert_eq!(
            enclosing_output_dir(&g),
            Some(super::super::paths::lexical_path(dir.path()))
        );
        open.remove_created();
        assert!(!g.exists() && !sub.exists() && f.exists());
        assert_eq!(enclosing_output_dir(&g), None);
    }
}
