//! Run an experiment file from the cameras' frames to a report through the
//! library alone, with no command-line parser.
//!
//! ```text
//! cargo run --release --example process -- samples/rendered/experiment.toml OUT_DIR
//! ```
//!
//! OUT_DIR receives what `debristrack process EXPERIMENT.toml --out OUT_DIR`
//! writes: grids/, logs/, track.csv, comparison.md and .csv, report/. A
//! second run skips the stages whose inputs have not changed.

use debristrack::error::{describe_chain, InputFault};
use debristrack::process::{process_experiment, ProcessError, ProcessOutcome};
use std::path::Path;
use std::process::ExitCode;

/// Process `experiment` into `out` and print what ran.
pub fn run(experiment: &Path, out: &Path) -> Result<ProcessOutcome, ProcessError> {
    let outcome = process_experiment(experiment, Some(out))?;
    for w in &outcome.warnings {
        eprintln!("{w}");
    }
    for line in outcome.describe() {
        println!("{line}");
    }
    Ok(outcome)
}

#[allow(dead_code)] // Unused where a test includes this file for `run`.
fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [experiment, out] = args.as_slice() else {
        eprintln!("usage: process EXPERIMENT.toml OUT_DIR");
        return ExitCode::from(2);
    };
    match run(Path::new(experiment), Path::new(out)) {
        Ok(_) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", describe_chain(&e));
            ExitCode::from(if e.is_input_fault() { 2 } else { 1 })
        }
    }
}
