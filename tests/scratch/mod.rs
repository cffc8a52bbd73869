//! A scratch folder for the bounds tests (tests/cli_bounds.rs): inputs
//! written or copied into it, and a check that a refused run leaves it and
//! the repository's input files exactly as they were.

use super::common::{root, run, text};
use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

/// Every file under `dir` (recursively) with its bytes.
pub fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.insert(p.clone(), fs::read(&p).unwrap());
            }
        }
    }
    out
}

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

    /// Write `text` to `name` and return its path.
    pub fn write(&self, name: &str, text: &str) -> String {
        fs::write(self.dir.path().join(name), text).unwrap();
        self.path(name)
    }

    /// A copy of the repository file `rel` with `from` replaced by `to`.
    pub fn edit(&self, name: &str, rel: &str, from: &str, to: &str) -> String {
        let t = fs::read_to_string(root().join(rel)).unwrap();
        assert!(t.contains(from), "{rel} has no {from:?}");
        self.write(name, &t.replacen(from, to, 1))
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
