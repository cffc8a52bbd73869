//! `debristrack export dltdv8`: a 3D track as DLTdv8's `xyzpts.csv` and
//! `xyzres.csv`, and two pixel logs as its 2D `xypts.csv`
//! ([`debristrack::interchange::dltdv8`]).

use super::exit::usage;
use super::exit::Result;
use super::pixel_args::LogConventionArgs;
use clap::{Subcommand, ValueEnum};
use debristrack::interchange::dltdv8::{
    read_track_rows, write_xypts, write_xyzpts, xypts_rows, HeaderStyle, DEFAULT_MAX_FRAMES,
};
use debristrack::io::pixel_convention::PixelConvention;
use debristrack::io::{Output, OutputDir, OutputKind, PathPlan};
use debristrack::pixel_log::{PixelLogReader, PixelObs};
use std::path::{Path, PathBuf};

/// Write debristrack's files in another tool's layout.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  debristrack export dltdv8 hanging-track.csv --out dlt\n  debristrack export dltdv8 --log1 log1.csv --log2 log2.csv --name ball --header-style uv --out dlt\n  debristrack export dltdv8 track.csv --log1 log1.csv --log2 log2.csv --out dlt"
)]
pub struct Args {
    #[command(subcommand)]
    pub format: Format,
}

/// The tool whose layout is written.
#[derive(Debug, Subcommand)]
pub enum Format {
    /// DLTdv8: TRACK.csv as DIR/xyzpts.csv (`<name>_X,_Y,_Z`, m) and
    /// DIR/xyzres.csv (`<name>_dltres`: the rays' miss distance, m), and/or
    /// --log1/--log2 as DIR/xypts.csv (MATLAB pixels); a row per frame
    /// from 1, NaN where there is none.
    #[command(
        after_help = "Examples:\n  debristrack export dltdv8 hanging-track.csv --out dlt\n  debristrack export dltdv8 --log1 log1.csv --log2 log2.csv --name ball --header-style uv --out dlt"
    )]
    Dltdv8(Dltdv8Args),
}

/// Header style of the written xypts.csv.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum StyleArg {
    /// `<name>_cam1_X,<name>_cam1_Y,...` (classic DLTdv).
    Xy,
    /// `<name>_cam1_U,<name>_cam1_V,...` (newer DLTdv8).
    Uv,
}

/// `export dltdv8`.
#[derive(Debug, clap::Args)]
pub struct Dltdv8Args {
    /// A track CSV (from `track`; each row needs its frame).
    #[arg(value_name = "TRACK.csv")]
    pub track: Option<PathBuf>,
    /// Camera 1's pixel log, for xypts.csv (with --log2).
    #[arg(long, value_name = "FILE", requires = "log2")]
    pub log1: Option<PathBuf>,
    /// Camera 2's pixel log, for xypts.csv (with --log1).
    #[arg(long, value_name = "FILE", requires = "log1")]
    pub log2: Option<PathBuf>,
    /// Track (point) name in the column names.
    #[arg(long, value_name = "NAME", default_value = "pt1")]
    pub name: String,
    /// Header style of xypts.csv.
    #[arg(long, value_enum, default_value_t = StyleArg::Xy)]
    pub header_style: StyleArg,
    #[command(flatten)]
    pub pixels: LogConventionArgs,
    /// Most frames written: DLTdv8 has a row per frame from 1 to the last,
    /// so a frame number above this is refused (exit 2) before anything is
    /// written.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_FRAMES)]
    pub max_frames: usize,
    /// Folder to write into: new, empty, or written earlier by debristrack.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// Run `export`.
pub fn run(a: Args) -> Result<()> {
    match a.format {
        Format::Dltdv8(d) => export_dltdv8(&d),
    }
}

/// Read a whole pixel log, in `corner` (from its declared convention or
/// `convention`).
fn read_log(path: &Path, convention: Option<PixelConvention>) -> Result<Vec<PixelObs>> {
    let mut r = PixelLogReader::open(path)?.with_convention(convention)?;
    let mut out = Vec::new();
    while let Some(o) = r.next_obs()? {
        out.push(o);
    }
    Ok(out)
}

/// Write `export dltdv8`'s files.
fn export_dltdv8(a: &Dltdv8Args) -> Result<()> {
    let logs = a.log1.as_ref().zip(a.log2.as_ref());
    if a.track.is_none() && logs.is_none() {
        return Err(usage("give TRACK.csv, or --log1 and --log2, or both"));
    }
    let (xyz, res, xy) = (
        a.out.join("xyzpts.csv"),
        a.out.join("xyzres.csv"),
        a.out.join("xypts.csv"),
    );
    let mut plan = PathPlan::new();
    plan.read_opt(a.track.as_ref())
        .read_opt(a.log1.as_ref())
        .read_opt(a.log2.as_ref())
        .write_dir(&a.out);
    if a.track.is_some() {
        plan.write(Some(&xyz)).write(Some(&res));
    }
    if logs.is_some() {
        plan.write(Some(&xy));
    }
    plan.check()?;
    let rows = a
        .track
        .as_deref()
        .map(|t| read_track_rows(t, a.max_frames))
        .transpose()?;
    let pixel_rows = match logs {
        Some((p1, p2)) => {
            let obs = [
                read_log(p1, a.pixels.pixel_convention)?,
                read_log(p2, a.pixels.pixel_convention)?,
            ];
            let logs = [(p1.as_path(), &obs[0][..]), (p2.as_path(), &obs[1][..])];
            Some(xypts_rows(logs, PixelConvention::Corner, a.max_frames)?)
        }
        None => None,
    };
    let guard = OutputDir::open(&a.out, OutputKind::Export)?;
    if let Some(rows) = &rows {
        let mut o1 = Output::create(Some(&xyz))?;
        let mut o2 = Output::create(Some(&res))?;
        write_xyzpts(o1.writer(), o2.writer(), &a.name, rows)?;
        o1.finish()?;
        o2.finish()?;
        outln!(
            "{} track rows -> {}, {}",
            rows.len(),
            xyz.display(),
            res.display()
        )?;
    }
    if let Some(xy_rows) = &pixel_rows {
        let style = match a.header_style {
            StyleArg::Xy => HeaderStyle::Xy,
            StyleArg::Uv => HeaderStyle::Uv,
        };
        let mut o = Output::create(Some(&xy))?;
        write_xypts(o.writer(), &a.name, style, xy_rows)?;
        o.finish()?;
        outln!(
            "pixel logs ({} pixels) -> {}",
            a.pixels
                .pixel_convention
                .map_or_else(|| "as each declares".to_string(), |c| c.to_string()),
            xy.display()
        )?;
    }
    guard.commit()?;
    Ok(())
}
