//! `debristrack process`: one experiment file run from the cameras' frames
//! to a report, skipping the stages whose inputs have not changed; and
//! `process --init DIR`, which writes a commented experiment template.

use super::exit::usage;
use super::exit::{Context, Result};
use debristrack::io::Output;
use debristrack::process::process_experiment;
use std::path::{Path, PathBuf};

/// Run an experiment from the cameras' frames to a report, in one command.
///
/// EXPERIMENT.toml names the rig, the simulator's case and, per camera, the
/// grid picture and its anchor dot (or a grid CSV), the frames (a folder of
/// numbered images, or a video file decoded by ffmpeg), the sync light's
/// region and the object's search region (optional). Stages: grid, sync and
/// object log per camera, then track, compare and report. Each writes into
/// the output folder (grids/, logs/, track.csv, comparison.md and .csv,
/// report/). A stage whose inputs (file contents, settings, the stages
/// upstream) have not changed since the last run is skipped (keys in
/// .debristrack-stages.toml). The sync light's region, grown by 4 px, is
/// left out of the object search. The sync light's switch-off is read to a
/// fraction of a frame from the partly lit frame ([track] exposure, default
/// the whole frame), so cameras that are not genlocked pair by
/// interpolation, with the readings' uncertainty in the track's sigmas;
/// [track] sync = "refine" refines camera 2's sync from the ray miss, and
/// sync = "genlocked" rounds the readings to whole frames, taken as exact. The summary on standard output states what ran,
/// what each stage found, and the times.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  debristrack process samples/rendered/experiment.toml\n  debristrack process lab/run3.toml --out lab/run3-output\n  debristrack process --init lab/run4     # writes lab/run4/experiment.toml"
)]
pub struct Args {
    /// The experiment file.
    #[arg(value_name = "EXPERIMENT.toml", required_unless_present = "init")]
    pub experiment: Option<PathBuf>,
    /// Output folder (default: the file's `output`, else process-output
    /// beside the file).
    #[arg(long, value_name = "DIR", conflicts_with = "init")]
    pub out: Option<PathBuf>,
    /// Write a commented experiment template DIR/experiment.toml instead.
    #[arg(long, value_name = "DIR")]
    pub init: Option<PathBuf>,
}

/// The template `--init` writes.
const TEMPLATE: &str = include_str!("process_template.toml");

/// The template's file name.
const TEMPLATE_FILE: &str = "experiment.toml";

fn write_template(dir: &Path) -> Result<()> {
    let path = dir.join(TEMPLATE_FILE);
    if path.exists() {
        return Err(usage(format!(
            "{} exists; it is not replaced",
            path.display()
        )));
    }
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let mut o = Output::create(Some(&path))?;
    o.writer().write_all(TEMPLATE.as_bytes())?;
    o.finish()?;
    outln!("{}", path.display())?;
    Ok(())
}

/// Run `process`.
pub fn run(a: Args) -> Result<()> {
    if let Some(dir) = &a.init {
        return write_template(dir);
    }
    let Some(path) = &a.experiment else {
        return Err(usage("give EXPERIMENT.toml, or --init DIR"));
    };
    let outcome = process_experiment(path, a.out.as_deref())?;
    for w in &outcome.warnings {
        errln!("{w}");
    }
    for line in outcome.describe() {
        outln!("{line}")?;
    }
    Ok(())
}
