//! Fly the simulator from a case file and compare the flight with a
//! measured trajectory, through the library alone (no command-line parser):
//! every flight setting `debristrack compare`'s default
//! (the shipped fitted vortex, flown as its posterior), the comparison
//! printed as Markdown.
//!
//! ```text
//! cargo run --release --example compare -- samples/thesis/test1.csv samples/thesis/test1.toml
//! ```

use debristrack::compare::job::{build_comparison, CompareJobError};
use debristrack::compare::{format, CompareRun, MeasuredFinals};
use debristrack::error::{describe_chain, InputFault};
use debristrack::flight::settings::{FlightSettings, ObjectSettings};
use std::path::Path;
use std::process::ExitCode;

/// Compare the trajectory in `experiment` with the flight of `case`.
pub fn run(experiment: &Path, case: &Path) -> Result<CompareRun, CompareJobError> {
    let settings = FlightSettings {
        object: ObjectSettings::from_case(case),
        ..FlightSettings::default()
    };
    build_comparison(
        "experiment",
        experiment,
        &settings,
        MeasuredFinals::default(),
        &debristrack::sim::no_progress,
    )
}

#[allow(dead_code)] // Unused where a test includes this file for `run`.
fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [experiment, case] = args.as_slice() else {
        eprintln!("usage: compare EXPERIMENT.csv CASE.toml");
        return ExitCode::from(2);
    };
    match run(Path::new(experiment), Path::new(case)) {
        Ok(run) => {
            print!("{}", format::markdown(&run));
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {}", describe_chain(&e));
            ExitCode::from(if e.is_input_fault() { 2 } else { 1 })
        }
    }
}
