//! Helpers shared by the CLI test files: run the real binary from the
//! repository root and read its output.

#![allow(dead_code)]

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Expect exit 2 with every `needle` in stderr and no panic.
pub fn assert_refused(o: &Output, needles: &[&str]) {
    let e = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(!e.contains("panicked"), "{e}");
    for n in needles {
        assert!(e.contains(n), "{n:?} not in: {e}");
    }
}

/// The files of a `track` run: rig, the two grids, the two logs.
pub struct TrackFiles<'a> {
    /// Rig file.
    pub rig: &'a str,
    /// Camera 1's and camera 2's grid files.
    pub grids: [&'a str; 2],
    /// Camera 1's and camera 2's pixel logs.
    pub logs: [&'a str; 2],
}

/// `track` with `files` and the syncs `sync1`, `sync2`: the one place the
/// tests spell out its flags.
pub fn track_command(files: &TrackFiles, syncs: [&str; 2]) -> Vec<String> {
    let TrackFiles { rig, grids, logs } = files;
    [
        "track", "--rig", rig, "--grid1", grids[0], "--grid2", grids[1], "--log1", logs[0],
        "--log2", logs[1], "--sync1", syncs[0], "--sync2", syncs[1],
    ]
    .map(String::from)
    .to_vec()
}

/// [`track_command`] on a folder holding `rig.toml`, `grid1.csv`,
/// `grid2.csv`, `log1.csv` and `log2.csv` (a sample, or what `synth` writes).
pub fn track_folder(dir: &Path, syncs: [&str; 2]) -> Vec<String> {
    let f = |n: &str| dir.join(n).display().to_string();
    let names = ["rig.toml", "grid1.csv", "grid2.csv", "log1.csv", "log2.csv"].map(f);
    let files = TrackFiles {
        rig: &names[0],
        grids: [&names[1], &names[2]],
        logs: [&names[3], &names[4]],
    };
    track_command(&files, syncs)
}

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Run `debristrack` with `args` from the repository root.
pub fn run(args: &[&str]) -> Output {
    run_in(&root(), args)
}

/// Run `debristrack` with `args` from the folder `dir`.
pub fn run_in(dir: &std::path::Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_debristrack"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("run debristrack")
}

/// Bytes as text.
pub fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Run, expect exit code 2 and `needle` in stderr, and no panic.
pub fn expect_2(args: &[&str], needle: &str) {
    let o = run(args);
    let e = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
    assert!(e.contains(needle), "{needle:?} not in: {e}");
    assert!(!e.contains("panicked"), "{e}");
}

/// Every file under `dir` (recursively) with its bytes; a symbolic link as
/// `-> target` and a special file as `<special>`, neither followed. Two
/// snapshots are equal when no file changed, appeared or went.
pub fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in fs::read_dir(&d).expect("read_dir") {
            let p = e.expect("entry").path();
            let m = fs::symlink_metadata(&p).expect("metadata");
            if m.file_type().is_symlink() {
                let t = fs::read_link(&p).expect("read_link");
                out.insert(p, format!("-> {}", t.display()).into_bytes());
            } else if m.is_dir() {
                stack.push(p);
            } else if m.is_file() {
                let bytes = fs::read(&p).expect("read");
                out.insert(p, bytes);
            } else {
                out.insert(p, b"<special>".to_vec());
            }
        }
    }
    out
}

/// True when ffmpeg runs; under CI (`CI` set) its absence fails the test,
/// otherwise the caller skips with the printed note.
pub fn have_ffmpeg() -> bool {
    let ok = Command::new("ffmpeg")
        .arg("-version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        let how = "install the Debian package `ffmpeg` (apt-get install -y ffmpeg)";
        assert!(
            std::env::var_os("CI").is_none(),
            "ffmpeg is not installed, and CI is set: {how}"
        );
        eprintln!("note: skipping a video test: ffmpeg not found; {how}");
    }
    ok
}

/// A copy of samples/rendered (without its process-output) in a temporary
/// folder: the folder and the copy's path.
pub fn copy_sample() -> (tempfile::TempDir, PathBuf) {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("rendered");
    copy_tree(&root().join("samples/rendered"), &dir);
    (tmp, dir)
}

/// Copy the folder `from` to `to` (files only, no `process-output`).
pub fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap();
        if name == "process-output" {
            continue;
        }
        if p.is_dir() {
            copy_tree(&p, &to.join(name));
        } else {
            std::fs::copy(&p, to.join(name)).unwrap();
        }
    }
}
