//! `debristrack import dltdv8|argus`: another tool's 2D points as the two
//! pixel logs `track` reads ([`debristrack::interchange`]).

use super::exit::Result;
use super::pixel_args::PixelConventionArgs;
use clap::Subcommand;
use debristrack::interchange::import::{imported_logs, write_imported_logs};
use debristrack::interchange::{argus, dltdv8, join_numbers, WideTrack, DEFAULT_CAMERAS};
use debristrack::io::PathPlan;
use std::path::PathBuf;

/// Read another digitising tool's 2D points into DIR/log1.csv and
/// DIR/log2.csv (pixel logs `frame,u_px,v_px`, frames as the tool numbers
/// them: the first data row is frame 1; undigitised frames left out).
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  debristrack import dltdv8 trial1xypts.csv --out trial1\n  debristrack import dltdv8 trial1xypts.csv --track ball --pixel-convention opencv --out trial1\n  debristrack import argus trial1-xypts.csv --image-height 720 --out trial1"
)]
pub struct Args {
    #[command(subcommand)]
    pub format: Format,
}

/// The tool whose export is read.
#[derive(Debug, Subcommand)]
pub enum Format {
    /// A DLTdv8 `xypts.csv` (`pt1_cam1_X,pt1_cam1_Y,...` or
    /// `<name>_cam1_U,<name>_cam1_V,...`; MATLAB pixels: 1-based, y down).
    #[command(
        after_help = "Examples:\n  debristrack import dltdv8 trial1xypts.csv --out trial1\n  debristrack import dltdv8 trial1xypts.csv --track ball --pixel-convention opencv --out trial1"
    )]
    Dltdv8(ImportArgs),
    /// An Argus 2D points file (`<track>_cam_<n>_x,_y`; origin at the
    /// lower-left corner, y up: needs --image-height).
    #[command(
        after_help = "Example:\n  debristrack import argus trial1-xypts.csv --image-height 720 --out trial1"
    )]
    Argus(ArgusArgs),
}

/// The flags both formats share.
#[derive(Debug, clap::Args)]
pub struct ImportArgs {
    /// The exported 2D points file.
    pub file: PathBuf,
    /// Track (point) to read (default: the file's first).
    #[arg(long, value_name = "NAME")]
    pub track: Option<String>,
    /// The file's two cameras to read, as camera 1 and camera 2 (a file
    /// may have more; the message says which were read).
    #[arg(long, value_name = "A,B", value_delimiter = ',', default_values_t = DEFAULT_CAMERAS)]
    pub cameras: Vec<u32>,
    #[command(flatten)]
    pub pixels: PixelConventionArgs,
    /// Folder to write log1.csv and log2.csv into: new, empty, or written
    /// earlier by debristrack.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// `import argus`.
#[derive(Debug, clap::Args)]
pub struct ArgusArgs {
    #[command(flatten)]
    pub common: ImportArgs,
    /// Height of the cameras' images, px (Argus counts y up from the
    /// bottom edge; e.g. 720).
    #[arg(long, value_name = "PX", value_parser = clap::value_parser!(u32).range(1..=MAX_IMAGE_HEIGHT_PX))]
    pub image_height: u32,
}

/// Tallest image `import argus --image-height` takes, px: the pixel logs'
/// coordinate limit ([`debristrack::gridmap::grid_csv::MAX_PIXEL_COORD_PX`]).
const MAX_IMAGE_HEIGHT_PX: i64 = debristrack::gridmap::grid_csv::MAX_PIXEL_COORD_PX as i64;

/// The two cameras of `--cameras`.
fn chosen_cameras(c: &ImportArgs) -> Result<[u32; 2]> {
    match c.cameras[..] {
        [a, b] => Ok([a, b]),
        _ => Err(super::exit::usage("--cameras takes two camera numbers A,B")),
    }
}

/// Run `import`.
pub fn run(a: Args) -> Result<()> {
    let (common, read): (&ImportArgs, Box<dyn Fn() -> Result<WideTrack>>) = match &a.format {
        Format::Dltdv8(c) => (
            c,
            Box::new(move || {
                Ok(dltdv8::read_xypts(
                    &c.file,
                    c.track.as_deref(),
                    chosen_cameras(c)?,
                    c.pixels.pixel_convention,
                )?)
            }),
        ),
        Format::Argus(g) => (
            &g.common,
            Box::new(move || {
                Ok(argus::read_points(
                    &g.common.file,
                    g.common.track.as_deref(),
                    chosen_cameras(&g.common)?,
                    f64::from(g.image_height),
                    g.common.pixels.pixel_convention,
                )?)
            }),
        ),
    };
    let logs = imported_logs(&common.out);
    let mut plan = PathPlan::new();
    plan.read(&common.file).write_dir(&common.out);
    for l in &logs {
        plan.write(Some(l));
    }
    plan.check()?;
    let track = read()?;
    let c = common.pixels.pixel_convention;
    write_imported_logs(&track, &common.file, &common.out, c)?;
    let [c1, c2] = track.cameras;
    outln!(
        "track {}: file cameras {c1} and {c2} read (of {}) as camera 1 ({} frames) and camera 2 ({} frames) ({} pixels) -> {}, {}",
        track.track,
        join_numbers(&track.cameras_in_file),
        track.camera1.len(),
        track.camera2.len(),
        c,
        logs[0].display(),
        logs[1].display()
    )?;
    Ok(())
}
