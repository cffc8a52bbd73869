//! Build a 3D track from a scene's two pixel logs through the library alone
//! (no command-line parser): the rig, both grid-dot files
//! and both logs of a folder as `debristrack synth` writes it, with its sync
//! frames, every other setting `debristrack track`'s default.
//!
//! ```text
//! cargo run --release --example track -- samples/hanging 17 42 OUT.csv
//! ```

use debristrack::error::{describe_chain, InputFault};
use debristrack::track::job::{TrackJob, TrackJobError, TrackSettings};
use debristrack::track::TrackSummary;
use std::path::Path;
use std::process::ExitCode;

/// Track the scene in `dir` with sync frames `sync` into `out`.
pub fn run(dir: &Path, sync: [f64; 2], out: &Path) -> Result<TrackSummary, TrackJobError> {
    let mut job = TrackJob::load(&TrackSettings::scene(dir, sync, out))?;
    let summary = job.run()?;
    eprintln!("{}", job.describe());
    eprintln!("{}", summary.describe(job.config.stride));
    Ok(summary)
}

#[allow(dead_code)] // Unused where a test includes this file for `run`.
fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [dir, s1, s2, out] = args.as_slice() else {
        eprintln!("usage: track SCENE_DIR SYNC1 SYNC2 OUT.csv");
        return ExitCode::from(2);
    };
    let (Ok(s1), Ok(s2)) = (s1.parse::<f64>(), s2.parse::<f64>()) else {
        eprintln!("error: the sync frames must be numbers");
        return ExitCode::from(2);
    };
    match run(Path::new(dir), [s1, s2], Path::new(out)) {
        Ok(_) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", describe_chain(&e));
            ExitCode::from(if e.is_input_fault() { 2 } else { 1 })
        }
    }
}
