//! Argument parsing and the wording of messages (issue 10: D10, D13, D15 and
//! the "also seen" items), each run on the real binary in a temporary
//! folder: the exit code, the message's key words, the inputs byte-identical
//! afterwards and no stray outputs.

mod common;

use common::{root, text};
use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Every file under `dir` with its bytes.
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                todo.push(p);
            } else {
                let bytes = fs::read(&p).unwrap();
                out.insert(p, bytes);
            }
        }
    }
    out
}

/// A temporary folder holding copies of repository files.
struct Scratch {
    dir: tempfile::TempDir,
}

impl Scratch {
    /// A folder with `files` (repository paths) copied in under their file names.
    fn with(files: &[&str]) -> Scratch {
        let dir = tempfile::tempdir().unwrap();
        for f in files {
            let name = Path::new(f).file_name().unwrap();
            fs::copy(root().join(f), dir.path().join(name)).unwrap();
        }
        Scratch { dir }
    }

    /// The path of `name` in the folder, as text.
    fn path(&self, name: &str) -> String {
        self.dir.path().join(name).display().to_string()
    }

    /// Write `name` with `bytes`.
    fn write(&self, name: &str, bytes: impl AsRef<[u8]>) -> String {
        let p = self.dir.path().join(name);
        if let Some(parent) = p.parent() {
            fs::create_dir_all(parent).unwrap();
        }
        fs::write(&p, bytes).unwrap();
        p.display().to_string()
    }

    /// Run the binary from the repository root, and check that no file of
    /// the folder changed and none appeared.
    fn run(&self, args: &[&str]) -> Output {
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
    fn expect(&self, args: &[&str], code: i32, needles: &[&str]) -> String {
        let o = self.run(args);
        let e = text(&o.stderr);
        assert_eq!(o.status.code(), Some(code), "{args:?}: {e}");
        for n in needles {
            assert!(e.contains(n), "{n:?} not in: {e}");
        }
        assert!(!e.contains("panicked"), "{e}");
        e
    }
}

/// `simulate` of Test 1 for a few steps, with `extra` flags.
fn simulate_args<'a>(s: &'a Scratch, extra: &[&'a str]) -> Vec<String> {
    let mut a: Vec<String> = [
        "simulate",
        "--case",
        &s.path("test1.toml"),
        "--t-max",
        "0.02",
    ]
    .iter()
    .map(|x| x.to_string())
    .collect();
    a.extend(extra.iter().map(|x| x.to_string()));
    a
}

fn strs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

#[test]
fn turbulence_flags_take_the_documented_in_out_form() {
    let s = Scratch::with(&["samples/thesis/test1.toml"]);
    for good in [
        &["--turbulence", "0.2,0.1"][..],
        &["--turbulence-time", "0.03,0.06"],
        &["--turbulence", "0.2,0.1", "--turbulence-time", "0.03,0.06"],
    ] {
        let o = s.run(&strs(&simulate_args(&s, good)));
        assert_eq!(o.status.code(), Some(0), "{good:?}: {}", text(&o.stderr));
        let e = text(&o.stderr);
        assert!(e.contains("turbulence"), "{e}");
    }
    let o = s.run(&strs(&simulate_args(&s, &["--turbulence", "0.25,0.15"])));
    assert!(
        text(&o.stdout).contains("intensity 0.25 inside rc / 0.15 outside")
            || text(&o.stderr).contains("intensity 0.25 inside rc / 0.15 outside"),
        "{}",
        text(&o.stderr)
    );
    for bad in [
        &["--turbulence", "0.2"][..],
        &["--turbulence", "0.2,0.1,0.3"],
        &["--turbulence", "0.2,x"],
        &["--turbulence", "0.2,inf"],
        &["--turbulence-time", "0.03"],
    ] {
        s.expect(
            &strs(&simulate_args(&s, bad)),
            2,
            &["IN,OUT", "e.g. 0.2,0.1"],
        );
    }
    // A second value is no longer swallowed and silently dropped.
    for bad in [
        &["--turbulence", "0.2,0.1", "0.9,0.9"][..],
        &["--turbulence", "0.2", "0.1"],
    ] {
        s.expect(&strs(&simulate_args(&s, bad)), 2, &["unexpected argument"]);
    }
}
