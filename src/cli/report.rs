//! `debristrack report`: one or more experiments flown and compared, written
//! as a self-contained HTML page with plots, a Markdown copy and the CSVs.

use super::exit::usage;
use super::exit::Result;
use super::model_args::FlightArgs;
use debristrack::io::PathPlan;
use debristrack::report::job::{describe_item, jobs_from_batch, jobs_from_files, ReportRequest};
use debristrack::report::{check_output_dir, write_report, ReportError};
use std::path::PathBuf;

/// Write a report folder comparing measured trajectories with the
/// simulator's: DIR/index.html (one self-contained page: inputs and every
/// model choice, the study-style comparison table with final time and final
/// velocity rows and summary figures, and plots of radial location and
/// height against time, a plan view with the core radius and a 3D view),
/// DIR/report.md, DIR/summary.csv and, per experiment, the CSVs behind every
/// plot. With --ensemble N the plots show the 5-95 % and 25-75 % bands.
///
/// A track written with `track --pixel-sigma` carries the propagated
/// (first-order) uncertainties sigma_x_mm, sigma_y_mm, sigma_z_mm and
/// sigma_radial_location_mm: the plots then draw error bars of ±2σ on the
/// experimental points (radial location, height, plan view), the table shows
/// each experimental value ± 1σ and whether the simulation lies within 2σ of
/// it (the measurement's uncertainty only, no model uncertainty). Without
/// sigmas the plots have no bars.
///
/// The folder is written under a temporary name and renamed into place. An
/// existing report is replaced only with --force; a folder that is not a
/// report, or an existing file, is never replaced (exit 2). The page's path
/// is printed on standard output.
///
/// --batch FILE.toml runs several experiments into one report with a
/// summary table across them; its shape is shown below. The model flags
/// apply to every experiment of a batch. --baseline-vortex V.toml flies each
/// experiment a second time in that vortex, so a fitted and a default model
/// stand side by side (each item's name ends in its vortex file's name).
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Batch file (unknown keys are errors; paths are relative to the batch file's folder):\n  title = \"Crawford 2012 Tests 1 and 2\"\n  [[experiment]]\n  name = \"Test 1\"                     # optional: default the case's name\n  title = \"Test 1: 25.4 mm sphere\"     # optional: report heading (default: the name)\n  file = \"samples/thesis/test1.csv\"   # track CSV or radial-location series\n  case = \"test1.toml\"                 # optional: object and start (default: the flags)\n  final_time_s = 0.400                # optional: measured landing time, s (default: the last frame)\n  final_velocity_mps = 4.8            # optional: measured landing speed, m/s (default: the last two points)\n\nExamples:\n  debristrack report --experiment samples/thesis/test1.csv --case samples/thesis/test1.toml --out report-test1\n  debristrack report --experiment samples/thesis/test1.csv --case samples/thesis/test1.toml --ensemble 200 --seed 1 --out report-test1 --force\n  debristrack report --batch tests.toml --ensemble 500 --out report-tests\n  debristrack report --batch samples/thesis/tests.toml --baseline-vortex built-in:vortex-vane5 --out report-fitted"
)]
pub struct Args {
    /// A measured trajectory (track CSV or radial-location series); repeat for several.
    #[arg(
        long,
        value_name = "E.csv",
        required_unless_present = "batch",
        conflicts_with = "batch"
    )]
    pub experiment: Vec<PathBuf>,
    /// Several experiments from a TOML file (see above).
    #[arg(long, value_name = "FILE.toml")]
    pub batch: Option<PathBuf>,
    /// The report folder to write.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Replace an existing report folder.
    #[arg(long)]
    pub force: bool,
    /// Draw no progress bar on stderr (one is drawn only when stderr is a
    /// terminal).
    #[arg(short, long)]
    pub quiet: bool,
    /// Page title (default: the batch file's title, or the experiment's name).
    #[arg(long)]
    pub title: Option<String>,
    /// Also fly every experiment in this vortex and show it beside the
    /// --vortex model (e.g. the as-printed vortex beside a fitted one).
    /// A TOML file or `built-in:NAME` (e.g. built-in:vortex-vane5).
    #[arg(long, value_name = "V.toml", value_parser = debristrack::io::parse_source)]
    pub baseline_vortex: Option<debristrack::io::CalibrationSource>,
    #[command(flatten)]
    pub flight: FlightArgs,
}

/// Map a report error to the right exit code (usage faults exit 2).
fn report_err(e: ReportError) -> super::exit::Failure {
    if e.is_usage() {
        usage(e.to_string())
    } else {
        e.into()
    }
}

/// Run `report`.
pub fn run(a: Args) -> Result<()> {
    let shared = a.flight.settings();
    let (batch_title, jobs) = match &a.batch {
        Some(b) => jobs_from_batch(b, &shared.object)?,
        None => (None, jobs_from_files(&a.experiment, &shared.object)),
    };
    let request = ReportRequest {
        jobs,
        shared,
        baseline_vortex: a.baseline_vortex.clone(),
        batch: a.batch.clone(),
    };
    let mut plan = PathPlan::new();
    plan.write_dir(&a.out);
    request.add_inputs(&mut plan);
    plan.check()?;
    check_output_dir(&a.out, a.force).map_err(report_err)?;
    let bar = super::progress::MemberBar::new(!a.quiet);
    let (items, warnings) = request.fly(&|d, n| bar.advance(d, n))?;
    for w in warnings {
        errln!("{w}");
    }
    let title = a
        .title
        .clone()
        .or(batch_title)
        .unwrap_or_else(|| match items.as_slice() {
            [one] => format!("debristrack report: {}", one.name),
            many => format!("debristrack report: {} experiments", many.len()),
        });
    let files = write_report(&a.out, &title, &items, a.force).map_err(report_err)?;
    for it in &items {
        errln!("{}", describe_item(it));
    }
    outln!("{}", files.index().display())?;
    Ok(())
}
