//! The binary works from any folder: the shipped calibration files are
//! built in (`simulate`, `compare`, `report` and `hang` with their defaults,
//! run from a fresh temporary folder outside the checkout), and
//! `calibration export` writes them out byte for byte (compared with the
//! files on disk, so a refitted file stays covered).

mod common;

use common::{root, run_in, text};
use std::fs;
use std::path::{Path, PathBuf};

/// A fresh folder outside the checkout with `files` (repository paths)
/// copied in under their file names.
fn away_with(files: &[&str]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    assert!(!dir.path().starts_with(root()));
    for f in files {
        let name = Path::new(f).file_name().unwrap();
        fs::copy(root().join(f), dir.path().join(name)).unwrap();
    }
    dir
}

/// Run and expect success, returning stdout and stderr.
fn ok_in(dir: &Path, args: &[&str]) -> String {
    let o = run_in(dir, args);
    assert_eq!(o.status.code(), Some(0), "{args:?}: {}", text(&o.stderr));
    text(&o.stdout) + &text(&o.stderr)
}

#[test]
fn flight_commands_run_from_any_folder_with_builtin_defaults() {
    let d = away_with(&["samples/thesis/test1.toml", "samples/thesis/test1.csv"]);
    let p = d.path();
    let sim = ok_in(p, &["simulate", "--case", "test1.toml", "--t-max", "0.1"]);
    assert!(sim.contains("built-in: vortex-vane5-fitted"), "{sim}");
    let cmp = ok_in(
        p,
        &[
            "compare",
            "--experiment",
            "test1.csv",
            "--case",
            "test1.toml",
            "--format",
            "md",
        ],
    );
    assert!(cmp.contains("Mean |% diff|"), "{cmp}");
    ok_in(
        p,
        &[
            "report",
            "--experiment",
            "test1.csv",
            "--case",
            "test1.toml",
            "--baseline-vortex",
            "built-in:vortex-vane5",
            "--out",
            "rep",
        ],
    );
    let index = fs::read_to_string(p.join("rep/report.md")).unwrap();
    assert!(index.contains("built-in: vortex-vane5-fitted"), "{index}");
    assert!(index.contains("[vortex-vane5]"), "{index}");
}

#[test]
fn hang_finds_its_vortices_built_in() {
    let d = away_with(&["samples/thesis/hang-spheres.csv"]);
    let out = ok_in(d.path(), &["hang", "--table", "hang-spheres.csv"]);
    assert!(out.contains("built-in: vortex-vane1"), "{out}");
}

/// Every file under `dir`, relative to it.
fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p.strip_prefix(dir).unwrap().to_path_buf());
            }
        }
    }
    out.sort();
    out
}

#[test]
fn export_reproduces_the_shipped_files_byte_for_byte() {
    let d = away_with(&[]);
    ok_in(d.path(), &["calibration", "export", "cal"]);
    let shipped = root().join("calibration");
    let exported = d.path().join("cal");
    let names = files_under(&shipped);
    assert!(names.len() >= 8, "{names:?}");
    for name in &names {
        let want = fs::read(shipped.join(name)).unwrap();
        let got = fs::read(exported.join(name)).unwrap_or_default();
        assert!(
            got == want,
            "{} differs from the shipped file",
            name.display()
        );
    }
    // Every exported file is a shipped one (besides the folder's manifest).
    let extra: Vec<_> = files_under(&exported)
        .into_iter()
        .filter(|n| !names.contains(n) && !n.starts_with(".debristrack-manifest"))
        .collect();
    assert!(extra.is_empty(), "{extra:?}");
    let list = ok_in(d.path(), &["calibration", "list"]);
    for name in &names {
        let stem = name.file_stem().unwrap().to_string_lossy();
        assert!(
            list.contains(&format!("built-in:{stem} ")),
            "{stem}: {list}"
        );
    }
    // A second export refuses to replace them unless told to.
    let o = run_in(d.path(), &["calibration", "export", "cal"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("--force"), "{}", text(&o.stderr));
    ok_in(d.path(), &["calibration", "export", "cal", "--force"]);
}

#[test]
fn an_unknown_builtin_name_is_a_usage_error_listing_them() {
    let d = away_with(&["samples/thesis/test1.toml"]);
    let o = run_in(
        d.path(),
        &[
            "simulate",
            "--case",
            "test1.toml",
            "--vortex",
            "built-in:vane9",
        ],
    );
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(
        e.contains("vortex-vane5-fitted") && e.contains("calibration list"),
        "{e}"
    );
}

#[test]
fn track_uses_the_builtin_rig_when_none_is_given() {
    let d = away_with(&[
        "samples/hanging/grid1.csv",
        "samples/hanging/grid2.csv",
        "samples/hanging/log1.csv",
        "samples/hanging/log2.csv",
        "samples/hanging/rig.toml",
    ]);
    let common = [
        "track",
        "--grid1",
        "grid1.csv",
        "--grid2",
        "grid2.csv",
        "--log1",
        "log1.csv",
        "--log2",
        "log2.csv",
        "--sync1",
        "17",
        "--sync2",
        "42",
        "--stride",
        "5",
        "--quiet",
    ];
    let mut builtin = common.to_vec();
    builtin.extend(["-o", "builtin.csv"]);
    ok_in(d.path(), &builtin);
    let mut file = common.to_vec();
    file.extend(["--rig", "rig.toml", "-o", "file.csv"]);
    ok_in(d.path(), &file);
    let read = |n: &str| fs::read_to_string(d.path().join(n)).unwrap();
    assert_eq!(read("builtin.csv"), read("file.csv"));
    assert!(read("file.csv").lines().count() > 10);
}
