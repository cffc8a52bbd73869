//! `debristrack compare`: a measured trajectory beside the simulator's.

use super::exit::usage;
use super::exit::Result;
use super::format::ReportFormat;
use super::model_args::FlightArgs;
use super::predictive_args::warn_if_unconverged;
use debristrack::compare::experiment::{MAX_FINAL_VELOCITY_MPS, MAX_TIME_S};
use debristrack::compare::format::{csv, json, markdown};
use debristrack::compare::job::build_comparison;
use debristrack::compare::{CompareRun, MeasuredFinals};
use debristrack::flight::settings::FlightSettings;
use debristrack::io::{Output, PathPlan};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

/// Compare a measured trajectory with the simulator's, in the layout of the
/// study's Tables 4.1-4.6.
///
/// The experiment is a track from `debristrack track` or a bare series
/// time_s,radial_location_m (or experimental_radial_location_m, as the
/// study's tables; a thesis_numerical_radial_location_m column is set beside
/// ours). The simulation starts at rest at the experiment's first point
/// (a bare series needs --r0/--h0 or a case file's start) and is
/// interpolated at the experimental times. Every experimental row is
/// compared: after a simulated landing the simulation is held at its impact
/// point and the row is marked "(landed)"; final time and final velocity
/// follow (measured ones with --final-time / --final-velocity, else read
/// off the frames). With
/// --ensemble N the 5-95 % band and the share of experimental points inside
/// it are added.
///
/// Uncertainties: a track from `track --pixel-sigma` (or a series with
/// sigma_radial_location_mm or sigma_radial_location_m) carries the
/// measurement's standard uncertainty sigma. The table then shows each
/// experimental value ± 1σ and whether the simulation lies within 2σ of it
/// (CSV columns experimental_sigma_radial_location_m and within_2_sigma,
/// 1/0, empty where a row has no sigma), and the summary counts those rows.
/// The test uses the measurement's uncertainty only, not the model's. A
/// negative sigma is refused (exit 2).
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  debristrack compare --experiment samples/thesis/test1.csv --case samples/thesis/test1.toml\n  debristrack compare --experiment hanging-track.csv --object sphere --diameter 25.4mm --mass 0.19g --format json\n  debristrack compare --experiment samples/thesis/test2.csv --case samples/thesis/test2.toml --ensemble 1000 --seed 7"
)]
pub struct Args {
    /// The measured trajectory (track CSV or radial-location series).
    #[arg(long, value_name = "E.csv")]
    pub experiment: PathBuf,
    #[command(flatten)]
    pub flight: FlightArgs,
    /// Output format (default: md on a terminal, csv otherwise): md, the
    /// tables with notes; csv, one row per experimental time; json, the
    /// rows, final figures, summary and models.
    #[arg(long, value_enum)]
    pub format: Option<ReportFormat>,
    /// Output file (default: standard output).
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: Option<PathBuf>,
    /// Draw no progress bar on stderr (one is drawn only when stderr is a
    /// terminal).
    #[arg(short, long)]
    pub quiet: bool,
    /// Measured landing time on the experiment's clock, s, when it was
    /// recorded apart from the frames (the study's finals table; default:
    /// the last frame's time).
    #[arg(long, value_name = "S", value_parser = parse_final_time)]
    pub final_time: Option<f64>,
    /// Measured landing speed, m/s (default: the speed between the last two
    /// points).
    #[arg(long, value_name = "M/S", value_parser = parse_final_velocity)]
    pub final_velocity: Option<f64>,
}

/// A measured final figure: positive and at most `max` `unit`.
fn parse_final(s: &str, max: f64, unit: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v > 0.0 && v <= max => Ok(v),
        Ok(_) => Err(format!(
            "{s} {unit} is out of range: must be positive and at most {max} {unit}"
        )),
        Err(_) => Err(format!("not a number: {s:?}")),
    }
}

/// `--final-time`: up to [`MAX_TIME_S`].
fn parse_final_time(s: &str) -> Result<f64, String> {
    parse_final(s, MAX_TIME_S, "s")
}

/// `--final-velocity`: up to [`MAX_FINAL_VELOCITY_MPS`].
fn parse_final_velocity(s: &str) -> Result<f64, String> {
    parse_final(s, MAX_FINAL_VELOCITY_MPS, "m/s")
}

/// Fly and compare one experiment with `settings`, warning on stderr when
/// the posterior draws are not converged (a progress bar when
/// `show_progress` and stderr is a terminal).
pub fn build_run(
    show_progress: bool,
    name: &str,
    exp_path: &Path,
    settings: &FlightSettings,
    finals: MeasuredFinals,
) -> Result<CompareRun> {
    let bar = super::progress::MemberBar::new(show_progress);
    let run = build_comparison(name, exp_path, settings, finals, &|d, n| bar.advance(d, n))?;
    warn_if_unconverged(run.predictive.as_ref().map(|p| p.converged));
    Ok(run)
}

/// Run `compare`.
pub fn run(a: Args) -> Result<()> {
    let settings = a.flight.settings();
    if !settings.object.is_given() {
        return Err(usage(
            "give the object: --case FILE, or --object with --diameter and --mass",
        ));
    }
    let mut plan = PathPlan::new();
    plan.read(&a.experiment).write(a.output.as_ref());
    settings.add_inputs(&mut plan);
    plan.check()?;
    let name = a
        .experiment
        .file_stem()
        .map_or("experiment".to_string(), |s| {
            s.to_string_lossy().into_owned()
        });
    let run = build_run(
        !a.quiet,
        &name,
        &a.experiment,
        &settings,
        MeasuredFinals {
            time_s: a.final_time,
            velocity_mps: a.final_velocity,
        },
    )?;
    let format = a.format.unwrap_or(if std::io::stdout().is_terminal() {
        ReportFormat::Md
    } else {
        ReportFormat::Csv
    });
    let text = match format {
        ReportFormat::Md => markdown(&run),
        ReportFormat::Csv => csv(&run),
        ReportFormat::Json => json(&run),
    };
    let mut out = Output::create(a.output.as_deref())?;
    out.writer().write_all(text.as_bytes())?;
    out.finish()?;
    Ok(())
}
