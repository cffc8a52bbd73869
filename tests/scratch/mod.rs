//! A scratch folder for the CLI tests of bad input (tests/cli_bounds.rs,
//! tests/cli_messages.rs): inputs written or copied into it, and checks
//! that a run leaves it (and the repository's input files) exactly as they
//! were. Each test file uses only some of these helpers.

#![allow(dead_code)]

use super::common::{root, run, snapshot, text};
use std::fs;
use std::path::Path;
use std::process::{Command, Output};

/// A scratch folder for one test's inputs and (refused) outputs.
pub struct Scratch {
    dir: tempfile::TempDir,
}

impl Scratch {
    pub fn new() -> Self {
        Scratch {
            dir: tempfile::tempdir().unwrap(),
        }
    }

    /// Path of `name` in the folder, as text.
    pub fn path(&self, name: &str) -> String {
        self.dir.path().join(name).to_string_lossy().into_owned()
    }

    /// A folder with `files` (repository paths) copied in under their file
    /// names.
    pub fn with(files: &[&str]) -> Self {
        let s = Scratch::new();
        for f in files {
            let name = Path::new(f).file_name().unwrap();
            fs::copy(root().join(f), s.dir.path().join(name)).unwrap();
        }
        s
    }

    /// Write `bytes` to `name` (making its folder) and return its path.
    pub fn write(&self, name: &str, bytes: impl AsRef<[u8]>) -> String {
        let p = self.dir.path().join(name);
        if let Some(parent) = p.parent() {
            fs::create_dir_all(parent).unwrap();
        }
        fs::write(&p, bytes).unwrap();
        self.path(name)
    }

    /// Run the binary from the repository root, and check that no file of
    /// the folder changed and none appeared.
    pub fn run(&self, args: &[&str]) -> Output {
        let before = snapshot(self.dir.path());
        let o = Command::new(env!("CARGO_BIN_EXE_debristrack"))
            .current_dir(root())
            .args(args)
            .output()
            .unwrap();
        assert!(
            before == snapshot(self.dir.path()),
            "{args:?} changed or added files"
        );
        o
    }

    /// Run and expect exit code `code` with every needle in stderr.
    pub fn expect(&self, args: &[&str], code: i32, needles: &[&str]) -> String {
        let o = self.run(args);
        let e = text(&o.stderr);
        assert_eq!(o.status.code(), Some(code), "{args:?}: {e}");
        for n in needles {
            assert!(e.contains(n), "{n:?} not in: {e}");
        }
        assert!(!e.contains("panicked"), "{e}");
        e
    }

    /// A copy of the repository file `rel` with `from` replaced by `to`.
    pub fn edit(&self, name: &str, rel: &str, from: &str, to: &str) -> String {
        let t = fs::read_to_string(root().join(rel)).unwrap();
        assert!(t.contains(from), "{rel} has no {from:?}");
        self.write(name, t.replacen(from, to, 1))
    }

    /// Run `args` from the repository root; expect exit code 2 with every
    /// word of `needles` in stderr, no panic, the scratch folder and the
    /// repository files `repo_inputs` unchanged.
    pub fn refuse(&self, args: &[&str], needles: &[&str], repo_inputs: &[&str]) {
        let before = snapshot(self.dir.path());
        let repo: Vec<Vec<u8>> = repo_inputs
            .iter()
            .map(|p| fs::read(root().join(p)).unwrap())
            .collect();
        let o = run(args);
        let e = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        for n in needles {
            assert!(e.contains(n), "{n:?} not in: {e}");
        }
        assert!(!e.contains("panicked"), "{e}");
        assert_eq!(
            snapshot(self.dir.path()),
            before,
            "{args:?}: inputs changed or outputs left behind"
        );
        for (p, b) in repo_inputs.iter().zip(repo) {
            assert_eq!(fs::read(root().join(p)).unwrap(), b, "{p} changed");
        }
    }
}
