//! `debristrack validate-stereo`: the study's Table 2.2 from a track.

use super::exit::Result;
use super::format::TableFormat as Format;
use debristrack::io::{Output, PathPlan};
use debristrack::track::read_track_points;
use debristrack::units::parse_length_m;
use debristrack::validate::check_hanging;
use std::path::PathBuf;

/// Compare a hanging-object track with the hand-measured height and radius.
///
/// The object hangs from a string at the vortex centre and circles at a
/// steady height and radius. The stereo height is the mean z of the track;
/// the stereo radius is that of a circle fitted to the plan-view positions
/// (its centre's offset from the vortex axis is printed as well). Percent
/// differences are relative to the measurement, as in the study's Table 2.2.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Example:\n  debristrack validate-stereo --track hanging-track.csv --measured-height 965mm --measured-radius 363mm"
)]
pub struct Args {
    /// Track CSV from `debristrack track` (needs time_s,x_m,y_m,z_m).
    #[arg(long, value_name = "T.csv")]
    pub track: PathBuf,
    /// Measured height off the floor (e.g. 965mm; a bare number is metres).
    #[arg(long, value_name = "H", value_parser = parse_length_m)]
    pub measured_height: f64,
    /// Measured radius (e.g. 363mm; a bare number is metres).
    #[arg(long, value_name = "R", value_parser = parse_length_m)]
    pub measured_radius: f64,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Md)]
    pub format: Format,
    /// Output file (default: standard output).
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: Option<PathBuf>,
}

/// Run `validate-stereo`.
pub fn run(a: Args) -> Result<()> {
    let (h, r) = (a.measured_height, a.measured_radius);
    PathPlan::new()
        .read(&a.track)
        .write(a.output.as_ref())
        .check()?;
    let track = read_track_points(&a.track)?;
    let check = check_hanging(&track, h, r)?;
    let text = match a.format {
        Format::Md => check.markdown(),
        Format::Csv => check.csv(),
    };
    let mut out = Output::create(a.output.as_deref())?;
    out.writer().write_all(text.as_bytes())?;
    out.finish()?;
    Ok(())
}
