//! The library examples run as a user runs them, each beside the command
//! that does the same job: `examples/process.rs` writes what `debristrack
//! process` writes, byte for byte once the folder each names is put right
//! (comparisons and reports name their inputs); `examples/track.rs` writes
//! `debristrack track`'s track; `examples/compare.rs` makes `debristrack
//! compare`'s table.

mod common;

#[path = "../examples/process.rs"]
mod process_example;

#[path = "../examples/track.rs"]
mod track_example;

#[path = "../examples/compare.rs"]
mod compare_example;

use common::{copy_sample, root, run, text};
use std::fs;

/// The text of `dir/out/name` with `dir` written DIR (comparisons and
/// reports name their input files).
fn in_folder(dir: &std::path::Path, name: &str) -> String {
    fs::read_to_string(dir.join("out").join(name))
        .unwrap()
        .replace(&dir.display().to_string(), "DIR")
}

#[test]
fn the_process_example_writes_what_the_command_writes() {
    let (_a, lib_dir) = copy_sample();
    let (_b, cli_dir) = copy_sample();
    let lib_out = lib_dir.join("out");
    let outcome = process_example::run(&lib_dir.join("experiment.toml"), &lib_out).unwrap();
    assert_eq!(outcome.ran, outcome.stages.len(), "{:?}", outcome.stages);
    let cli_out = cli_dir.join("out");
    let o = run(&[
        "process",
        &cli_dir.join("experiment.toml").display().to_string(),
        "--out",
        &cli_out.display().to_string(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    for name in [
        "track.csv",
        "comparison.md",
        "comparison.csv",
        "grids/grid1.csv",
        "grids/grid2.csv",
        "logs/log1.csv",
        "logs/log2.csv",
        "logs/sync1.csv",
        "logs/sync2.csv",
    ] {
        assert_eq!(
            in_folder(&lib_dir, name),
            in_folder(&cli_dir, name),
            "{name} differs"
        );
    }
    assert_eq!(
        in_folder(&lib_dir, "report/index.html"),
        in_folder(&cli_dir, "report/index.html")
    );
    // A second run through the library finds nothing changed.
    let again = process_example::run(&lib_dir.join("experiment.toml"), &lib_out).unwrap();
    assert_eq!(again.ran, 0, "{:?}", again.stages);
}

#[test]
fn the_track_example_writes_what_the_command_writes() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = root().join("samples/hanging");
    let lib = tmp.path().join("lib.csv");
    let s = track_example::run(&scene, [17.0, 42.0], &lib).unwrap();
    assert!(s.rows > 100, "{s:?}");
    let cli = tmp.path().join("cli.csv");
    let mut args = common::track_folder(&scene, ["17", "42"]);
    args.extend(["-o".into(), cli.display().to_string()]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = run(&args);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert_eq!(fs::read(&lib).unwrap(), fs::read(&cli).unwrap());
}

#[test]
fn the_compare_example_makes_what_the_command_makes() {
    let thesis = root().join("samples/thesis");
    let (exp, case) = (thesis.join("test1.csv"), thesis.join("test1.toml"));
    let lib = compare_example::run(&exp, &case).unwrap();
    assert!(
        lib.predictive.is_some(),
        "the default vortex is flown as its posterior"
    );
    let o = run(&[
        "compare",
        "--experiment",
        &exp.display().to_string(),
        "--case",
        &case.display().to_string(),
        "--format",
        "md",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let md = debristrack::compare::format::markdown(&lib);
    // The command names the run after the case, as the example does.
    assert_eq!(text(&o.stdout), md);
}
