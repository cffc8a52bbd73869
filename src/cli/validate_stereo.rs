//! `debristrack validate-stereo`: the study's Table 2.2 from a track.

use super::exit::Result;
use super::format::TableFormat as Format;
use debristrack::io::{Output, PathPlan};
use debristrack::track::read_track_points;
use debristrack::units::parse_length_m;
use debristrack::validate::{check_hanging, StereoCheck};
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

/// Render the check as Markdown.
pub fn markdown(c: &StereoCheck) -> String {
    let mut s = String::from(
        "| quantity | measured (mm) | stereo photogrammetry (mm) | percent difference |\n|---|---|---|---|\n",
    );
    for r in &c.rows {
        s.push_str(&format!(
            "| {} | {:.1} | {:.1} | {:.2} |\n",
            r.quantity, r.measured_mm, r.stereo_mm, r.percent_difference
        ));
    }
    s.push_str(&format!(
        "\n{} track points; height std {:.1} mm; circle centre ({:.1}, {:.1}) mm from the vortex axis, fit RMS {:.2} mm.\n",
        c.points,
        c.height_std_m * 1e3,
        c.circle.cx_m * 1e3,
        c.circle.cy_m * 1e3,
        c.circle.rms_m * 1e3
    ));
    s
}

/// Render the check as CSV.
pub fn csv(c: &StereoCheck) -> String {
    let mut s = String::from("quantity,measured_mm,stereo_photogrammetry_mm,percent_difference\n");
    for r in &c.rows {
        s.push_str(&format!(
            "{},{:.2},{:.2},{:.3}\n",
            r.quantity, r.measured_mm, r.stereo_mm, r.percent_difference
        ));
    }
    s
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
        Format::Md => markdown(&check),
        Format::Csv => csv(&check),
    };
    let mut out = Output::create(a.output.as_deref())?;
    out.writer().write_all(text.as_bytes())?;
    out.finish()?;
    Ok(())
}
