//! Removal of unfinished outputs when the process is stopped by a signal.
//!
//! An output is written under a temporary name (a `.debristrack-*.part`
//! file or folder) and put in place only when it is complete; dropping it
//! removes the temporary. A run stopped by SIGINT or SIGTERM runs no
//! destructor, so every temporary is also registered here, and
//! [`install_signal_cleanup`] (called once by the binary) installs a handler
//! that removes whatever is still registered and exits with 128 + the signal
//! number (130 for SIGINT, the shell's convention). SIGKILL cannot be caught:
//! a `.debristrack-*.part` left by it is safe to delete.
//!
//! No thesis equation. Library users who install their own handler can call
//! [`remove_registered`] from it.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

/// Temporaries alive now, by token.
static REGISTRY: Mutex<Vec<(u64, PathBuf)>> = Mutex::new(Vec::new());
/// The last token handed out.
static NEXT: AtomicU64 = AtomicU64::new(0);

/// Exit status after cleanup on a signal (128 + SIGINT).
pub const SIGNAL_EXIT_CODE: i32 = 130;

/// A registered temporary; unregisters itself when dropped.
#[derive(Debug)]
pub struct Registered(u64);

/// Register `path` (a file or folder) for removal on a signal.
pub fn register(path: &Path) -> Registered {
    let token = NEXT.fetch_add(1, Ordering::Relaxed) + 1;
    REGISTRY
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
        .push((token, path.to_path_buf()));
    Registered(token)
}

impl Drop for Registered {
    fn drop(&mut self) {
        REGISTRY
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .retain(|(t, _)| *t != self.0);
    }
}

/// Remove every registered temporary now (files and whole folders).
pub fn remove_registered() {
    let paths: Vec<PathBuf> = REGISTRY
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
        .drain(..)
        .map(|(_, p)| p)
        .collect();
    remove_paths(&paths);
}

/// Remove files and whole folders; missing ones are skipped.
fn remove_paths(paths: &[PathBuf]) {
    for p in paths {
        match std::fs::symlink_metadata(p) {
            Ok(m) if m.is_dir() => {
                let _ = std::fs::remove_dir_all(p);
            }
            Ok(_) => {
                let _ = std::fs::remove_file(p);
            }
            Err(_) => {}
        }
    }
}

/// Paths registered now (for tests and diagnostics).
pub fn registered_paths() -> Vec<PathBuf> {
    REGISTRY
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
        .iter()
        .map(|(_, p)| p.clone())
        .collect()
}

/// Install the SIGINT/SIGTERM handler that removes registered temporaries
/// and exits with [`SIGNAL_EXIT_CODE`]. Call it once, early in `main`; a
/// second call fails, as does a platform without signals.
pub fn install_signal_cleanup() -> Result<(), ctrlc::Error> {
    ctrlc::set_handler(|| {
        remove_registered();
        std::process::exit(SIGNAL_EXIT_CODE);
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn registration_is_dropped_with_its_token_and_removal_takes_folders() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("a.part");
        let d = dir.path().join("b.part");
        std::fs::write(&f, "x").unwrap();
        std::fs::create_dir(&d).unwrap();
        std::fs::write(d.join("inner"), "y").unwrap();
        let a = register(&f);
        let b = register(&d);
        assert!(registered_paths().contains(&f) && registered_paths().contains(&d));
        drop(a);
        assert!(!registered_paths().contains(&f));
        drop(b);
        // Other tests run in this process: remove only our own paths.
        remove_paths(&[f.clone(), d.clone(), dir.path().join("missing")]);
        assert!(!f.exists() && !d.exists());
    }
}
