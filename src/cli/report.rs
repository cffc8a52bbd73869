//! `debristrack report`: one or more experiments flown and compared, written
//! as a self-contained HTML page with plots, a Markdown copy and the CSVs.

use super::compare::build_run;
use super::exit::usage;
use super::exit::{Context, Result};
use super::model_args::{FlightArgs, ObjectArgs};
use debristrack::compare::MeasuredFinals;
use debristrack::flight::settings::FlightSettings;
use debristrack::io::batch::read_batch;
use debristrack::io::PathPlan;
use debristrack::report::{check_output_dir, write_report, ReportError, ReportItem};
use std::path::{Path, PathBuf};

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

/// One experiment to fly: display name (None: as `build_run` chooses),
/// file, and the object flags (with the case file resolved).
struct Job {
    name: Option<String>,
    title: Option<String>,
    file: PathBuf,
    object: ObjectArgs,
    finals: MeasuredFinals,
}

fn read_jobs(path: &Path, object: &ObjectArgs) -> Result<(Option<String>, Vec<Job>)> {
    let batch = read_batch(path).map_err(|e| usage(e.to_string()))?;
    let jobs = batch
        .experiments
        .into_iter()
        .map(|e| {
            let mut o = object.clone();
            if let Some(c) = e.case {
                o.case = Some(c);
            }
            Job {
                name: e.name,
                title: e.title,
                file: e.file,
                object: o,
                finals: MeasuredFinals {
                    time_s: e.final_time_s,
                    velocity_mps: e.final_velocity_mps,
                },
            }
        })
        .collect();
    Ok((batch.title, jobs))
}

fn stem(p: &Path) -> String {
    p.file_stem()
        .map_or("experiment".into(), |s| s.to_string_lossy().into_owned())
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
    let (batch_title, jobs) = match &a.batch {
        Some(b) => read_jobs(b, &a.flight.object)?,
        None => {
            let jobs = a
                .experiment
                .iter()
                .map(|f| Job {
                    name: None,
                    title: None,
                    file: f.clone(),
                    object: a.flight.object.clone(),
                    finals: MeasuredFinals::default(),
                })
                .collect();
            (None, jobs)
        }
    };
    let mut plan = PathPlan::new();
    plan.read_opt(a.batch.as_ref())
        .read_opt(a.baseline_vortex.as_ref().and_then(|b| b.path()))
        .write_dir(&a.out);
    let shared = a.flight.settings();
    shared.add_inputs(&mut plan);
    for job in &jobs {
        plan.read(&job.file).read_opt(job.object.case.as_ref());
    }
    plan.check()?;
    check_output_dir(&a.out, a.force).map_err(report_err)?;
    let mut items: Vec<ReportItem> = Vec::with_capacity(jobs.len());
    let mut models = vec![(a.flight.model.clone(), None)];
    if let Some(b) = &a.baseline_vortex {
        let mut m = a.flight.model.clone();
        m.vortex = b.clone();
        models[0].1 = Some(a.flight.model.vortex.stem());
        models.push((m, Some(b.stem())));
    }
    let mut item_jobs: Vec<&Job> = Vec::new();
    for job in &jobs {
        for (model, label) in &models {
            if !job.object.is_given() {
                return Err(usage(format!(
                "{}: give the object: --case FILE, or --object with --diameter and --mass (or `case` in the batch file)",
                job.file.display()
            )));
            }
            let settings = FlightSettings {
                object: job.object.settings(),
                model: model.settings(),
                ..shared.clone()
            };
            let mut item = build_run(&stem(&job.file), &job.file, &settings, job.finals)
                .with_context(|| format!("experiment {}", job.file.display()))?;
            if let Some(n) = job.title.as_ref().or(job.name.as_ref()) {
                item.name = n.clone();
            }
            if let Some(l) = label {
                item.name = format!("{} [{l}]", item.name);
            }
            let mut extra = Vec::new();
            if let Some(c) = &job.object.case {
                extra.push(format!("case file: {}", c.display()));
            }
            extra.push(format!("vortex file: {}", model.vortex));
            if let Some(b) = &a.batch {
                extra.push(format!("batch file: {}", b.display()));
            }
            // Before the version line, which closes the inputs.
            let at = item.inputs.len().saturating_sub(1);
            item.inputs.splice(at..at, extra);
            items.push(item);
            item_jobs.push(job);
        }
    }
    // Tell repeated names apart by their files.
    for i in 0..items.len() {
        if items.iter().filter(|o| o.name == items[i].name).count() > 1 {
            items[i].name = format!("{} ({})", items[i].name, stem(&item_jobs[i].file));
        }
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
        let c = &it.comparison;
        errln!(
            "report: {} ({}): {} rows, mean |% diff| {:.1} %, max {:.1} %, RMS {:.4} m{}",
            it.name,
            it.fit_role.map_or("-", |r| r.label()),
            c.rows.len(),
            c.mean_abs_percent,
            c.max_abs_percent,
            c.rms_m,
            c.band_coverage.map_or(String::new(), |b| format!(
                ", {:.0} % inside the 5-95 % band",
                b * 100.0
            )) + &c.predictive_coverage.map_or(String::new(), |b| format!(
                ", {:.0} % inside the posterior predictive 5-95 % band",
                b * 100.0
            )) + &c.sigma_agreement.map_or(String::new(), |a| format!(
                ", {} of {} rows within 2σ of the measurement",
                a.within, a.rows
            ))
        );
    }
    outln!("{}", files.index().display())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::model_args::RotationArg;

    fn no_object() -> ObjectArgs {
        ObjectArgs {
            case: None,
            shape: Default::default(),
            rotation: RotationArg::Fixed,
        }
    }

    #[test]
    fn batch_paths_are_relative_to_the_batch_file() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("b.toml");
        std::fs::write(
            &path,
            "title = \"T\"\n[[experiment]]\nname = \"A\"\nfile = \"a.csv\"\ncase = \"sub/a.toml\"\n[[experiment]]\nfile = \"/abs/b.csv\"\n",
        )
        .expect("write");
        let (title, jobs) = read_jobs(&path, &no_object()).expect("batch");
        assert_eq!(title.as_deref(), Some("T"));
        assert_eq!(jobs.len(), 2);
        assert_eq!(jobs[0].name.as_deref(), Some("A"));
        assert_eq!(jobs[0].file, dir.path().join("a.csv"));
        assert_eq!(jobs[0].object.case, Some(dir.path().join("sub/a.toml")));
        assert_eq!(jobs[1].file, PathBuf::from("/abs/b.csv"));
        assert_eq!(jobs[1].object.case, None);
    }

    #[test]
    fn batch_errors_name_the_file_line_and_column() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("b.toml");
        std::fs::write(&path, "[[experiment]]\nfile = \"a.csv\"\ncolour = 1\n").expect("write");
        let e = read_jobs(&path, &no_object()).err().expect("unknown key");
        let msg = format!("{e:#}");
        assert!(
            msg.contains("b.toml:3:1") && msg.contains("colour"),
            "{msg}"
        );
        assert_eq!(crate::cli::exit::code_for(&e), 2);
        std::fs::write(&path, "title = \"x\"\n").expect("write");
        let e = read_jobs(&path, &no_object()).err().expect("no entries");
        assert!(format!("{e}").contains("no [[experiment]]"));
    }
}
