//! The library examples run as a user runs them: `examples/process.rs`
//! through the library alone writes what `debristrack process` writes, byte
//! for byte (the report's page names its experiment file, so it is compared
//! with the path put right).

mod common;

#[path = "../examples/process.rs"]
mod process_example;

use common::{copy_sample, run, text};
use std::fs;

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
        let (a, b) = (lib_out.join(name), cli_out.join(name));
        assert_eq!(
            fs::read(&a).unwrap(),
            fs::read(&b).unwrap(),
            "{name} differs"
        );
    }
    let page = |d: &std::path::Path| {
        fs::read_to_string(d.join("out/report/index.html"))
            .unwrap()
            .replace(&d.display().to_string(), "DIR")
    };
    assert_eq!(page(&lib_dir), page(&cli_dir));
    // A second run through the library finds nothing changed.
    let again = process_example::run(&lib_dir.join("experiment.toml"), &lib_out).unwrap();
    assert_eq!(again.ran, 0, "{:?}", again.stages);
}
