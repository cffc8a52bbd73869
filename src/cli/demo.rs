//! `debristrack demo`: the main job on the bundled samples, end to end
//! ([`debristrack::demo::run_demo`]).

use super::exit::Result;
use std::path::PathBuf;

/// Run the whole chain on the bundled samples and print a one-screen summary.
///
/// For each sample scene (synthetic cameras with k1 = -0.08 lens distortion
/// and 0.3 px pixel noise, made by `debristrack synth`): pixel logs -> 3D
/// track (midpoint triangulation, hybrid grid mapping), scored against the
/// scene's known truth. The hanging-object scene also gets the study's Table
/// 2.2 stereo check against its known height and radius. Outputs go to
/// --out.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Folder for the outputs (created; files in it are replaced).
    #[arg(long, value_name = "DIR", default_value = "demo-output")]
    pub out: PathBuf,
    /// Folder holding the sample scenes.
    #[arg(long, value_name = "DIR", default_value = "samples")]
    pub samples: PathBuf,
}

/// Run `demo`.
pub fn run(a: Args) -> Result<()> {
    let outcome = debristrack::demo::run_demo(&a.samples, &a.out)?;
    for w in &outcome.warnings {
        errln!("{w}");
    }
    for l in &outcome.lines {
        outln!("{l}")?;
    }
    Ok(())
}
