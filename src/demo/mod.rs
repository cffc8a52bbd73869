//! The main job on the bundled samples, end to end ([`run_demo`]): the
//! rendered sample from images through `process`'s stages; the hanging,
//! free-flight and simulated-flight scenes tracked and scored against their
//! known truth; the study's Table 2.2 check on the hanging track; Tests 1
//! and 2 (and the simulated flight) compared with the simulator, fitted and
//! as-printed vortex, with a turbulent band; the hanging-object tables
//! solved; and a report of the comparisons.
//!
//! No thesis equation of its own: each step calls its stage's module with
//! that module's defaults. Left to callers: printing the summary lines.

use crate::io::{create_dirs, Output, OutputDir, OutputError, OutputKind, PathPlan};
use crate::synth::score::{read_framed_positions, read_truth, score, TruthScore};
use crate::track::job::{TrackJob, TrackSettings};
use crate::track::read_track_points;
use crate::track::TrackSummary;
use crate::validate::check_hanging;
use std::path::{Path, PathBuf};

/// Why the demo stopped.
#[derive(Debug, thiserror::Error)]
pub enum DemoError {
    /// The samples are not where they were looked for, or are malformed.
    #[error("{0}")]
    Invalid(String),
    /// A sample file that cannot be read.
    #[error("cannot read {}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A scene's sync light was not found.
    #[error("camera {camera}: no sync frame")]
    NoSync {
        /// The camera, 1 or 2.
        camera: usize,
    },
    /// A CSV.
    #[error(transparent)]
    Csv(Box<crate::io::CsvError>),
    /// An output.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A write.
    #[error(transparent)]
    Write(#[from] std::io::Error),
    /// A track.
    #[error(transparent)]
    Track(Box<crate::track::job::TrackJobError>),
    /// A stage of `process`.
    #[error(transparent)]
    Process(Box<crate::process::ProcessError>),
    /// The experiment file.
    #[error(transparent)]
    Experiment(#[from] crate::process::ExperimentError),
    /// A comparison.
    #[error(transparent)]
    Compare(Box<crate::compare::job::CompareJobError>),
    /// The hanging-object check.
    #[error(transparent)]
    Validate(#[from] crate::validate::ValidateError),
    /// A force table.
    #[error(transparent)]
    Aero(Box<crate::aero::AeroError>),
    /// The hanging-object tables.
    #[error(transparent)]
    Hang(Box<crate::equilibrium::rows::HangRowsError>),
    /// The report.
    #[error(transparent)]
    Report(#[from] crate::report::ReportError),
}

impl From<crate::io::CsvError> for DemoError {
    fn from(e: crate::io::CsvError) -> Self {
        DemoError::Csv(Box::new(e))
    }
}

impl From<crate::track::job::TrackJobError> for DemoError {
    fn from(e: crate::track::job::TrackJobError) -> Self {
        DemoError::Track(Box::new(e))
    }
}

impl From<crate::process::ProcessError> for DemoError {
    fn from(e: crate::process::ProcessError) -> Self {
        DemoError::Process(Box::new(e))
    }
}

impl From<crate::compare::job::CompareJobError> for DemoError {
    fn from(e: crate::compare::job::CompareJobError) -> Self {
        DemoError::Compare(Box::new(e))
    }
}

impl From<crate::aero::AeroError> for DemoError {
    fn from(e: crate::aero::AeroError) -> Self {
        DemoError::Aero(Box::new(e))
    }
}

impl From<crate::equilibrium::rows::HangRowsError> for DemoError {
    fn from(e: crate::equilibrium::rows::HangRowsError) -> Self {
        DemoError::Hang(Box::new(e))
    }
}

impl crate::error::InputFault for DemoError {
    fn is_input_fault(&self) -> bool {
        use crate::error::InputFault as F;
        match self {
            DemoError::Invalid(_) | DemoError::Csv(_) | DemoError::Experiment(_) => true,
            DemoError::Validate(_) | DemoError::Aero(_) => true,
            DemoError::Read { .. } | DemoError::NoSync { .. } | DemoError::Write(_) => false,
            DemoError::Output(e) => e.is_input_fault(),
            DemoError::Track(e) => e.is_input_fault(),
            DemoError::Process(e) => e.is_input_fault(),
            DemoError::Compare(e) => e.is_input_fault(),
            DemoError::Hang(e) => F::is_input_fault(e.as_ref()),
            DemoError::Report(e) => e.is_input_fault(),
        }
    }
}

mod flights;

use flights::{compare_experiments, hang_tables};

type Result<T> = std::result::Result<T, DemoError>;

fn usage(msg: impl Into<String>) -> DemoError {
    DemoError::Invalid(msg.into())
}

/// What the demo did.
#[derive(Debug, Clone, PartialEq)]
pub struct DemoOutcome {
    /// The summary, one line each.
    pub lines: Vec<String>,
    /// Warnings for the user (an unconverged posterior).
    pub warnings: Vec<String>,
}

/// The sync frames recorded in a scene's `scene.toml`.
fn scene_syncs(dir: &Path) -> Result<(i64, i64)> {
    let p = dir.join("scene.toml");
    let text = crate::io::bounded::read_text(&p).map_err(|source| DemoError::Read {
        path: p.clone(),
        source,
    })?;
    let t: toml::Table =
        toml::from_str(&text).map_err(|e| usage(format!("{}: {}", p.display(), e.message())))?;
    let get = |k: &str| {
        t.get(k)
            .and_then(toml::Value::as_integer)
            .ok_or_else(|| usage(format!("{}: no integer `{k}`", p.display())))
    };
    Ok((get("sync1")?, get("sync2")?))
}

fn track_scene(dir: &Path, out: &Path, stride: u32) -> Result<(TrackSummary, TruthScore)> {
    let (sync1, sync2) = scene_syncs(dir)?;
    let settings = TrackSettings {
        stride,
        ..TrackSettings::scene(dir, [sync1 as f64, sync2 as f64], out)
    };
    let summary = TrackJob::load(&settings)?.execute()?;
    let truth = read_truth(&dir.join("truth.csv"))?;
    let track = read_framed_positions(out)?;
    Ok((summary, score(&track, &truth)))
}

/// The rendered sample from images, through `process`'s stages (grid, sync
/// light and object per camera, then track; `rendered/experiment.toml`),
/// scored against the scene's truth.
fn track_from_images(samples: &Path, out: &Path) -> Result<String> {
    use crate::process::stage_work::{
        region_at, run_grid, run_object, run_sync, run_track, TrackInputs,
    };
    use crate::process::{read_experiment, GridSource, SyncReading};
    let dir = samples.join("rendered");
    let exp = read_experiment(&dir.join("experiment.toml"))?;
    let rig = crate::rig::read_rig_source(&exp.rig)
        .map_err(|e| DemoError::Process(Box::new(e.into())))?;
    let work = out.join("images");
    create_dirs(&work)?;
    let file = |name: &str, n: usize| work.join(format!("{name}{n}.csv"));
    let mut syncs = [SyncReading {
        frame: 0.0,
        sigma_frames: 0.0,
    }; 2];
    let mut grids = [file("grid", 1), file("grid", 2)];
    let mut found = Vec::new();
    for (i, cam) in exp.cameras.iter().enumerate() {
        let n = i + 1;
        match &cam.grid {
            GridSource::Image { path, anchor } => {
                found.push(format!(
                    "grid {}",
                    run_grid(path, anchor, &rig, &grids[i])?.1
                ));
            }
            GridSource::Csv(path) => grids[i] = path.clone(),
        }
        let source = cam.open_frames()?;
        let sync_roi = region_at(&cam.sync_roi)?;
        let object_roi = cam.object_roi.as_ref().map(region_at).transpose()?;
        let (sync, line) = run_sync(&source, sync_roi, exp.exposure, &file("sync", n))?;
        syncs[i] = sync.ok_or(DemoError::NoSync { camera: n })?;
        found.push(format!("sync {line}"));
        found.push(format!(
            "object {}",
            run_object(&source, sync_roi, object_roi, &file("log", n))?.1
        ));
    }
    let track_path = out.join("rendered-track.csv");
    let inputs = TrackInputs {
        rig: &exp.rig,
        grids,
        logs: [file("log", 1), file("log", 2)],
        syncs,
        stride: exp.stride,
        sync_mode: exp.sync,
        strict_rig: exp.strict_rig,
    };
    let health_path = out.join("rendered-rig-health.txt");
    let (_, tracked) = run_track(&inputs, &track_path, &health_path)?;
    let e = score(
        &read_framed_positions(&track_path)?,
        &read_truth(&dir.join("truth.csv"))?,
    );
    Ok(format!(
        "images (the stages of `process {}`):\n  camera 1: {}\n  camera 2: {}\n  track: {tracked}, 3D error vs truth RMS {:.2} mm -> {}",
        exp.path.display(),
        found[..3].join("; "),
        found[3..].join("; "),
        e.rms_mm,
        track_path.display()
    ))
}

/// Run the whole chain on the samples in `samples` (the repository's
/// `samples/`), writing into `out`, which appears (or is replaced) only if
/// every step succeeds. Returns the one-screen summary.
pub fn run_demo(samples: &Path, out: &Path) -> Result<DemoOutcome> {
    if !samples.is_dir() {
        return Err(usage(format!(
            "samples folder {} not found: run from the repository root or pass --samples",
            samples.display()
        )));
    }
    let mut plan = PathPlan::new();
    plan.read_tree(samples).write_dir(out);
    plan.check()?;
    // Outputs stay only if the whole demo succeeds.
    let guard = OutputDir::open(out, OutputKind::Demo)?;
    let mut lines = vec![format!(
        "debristrack {} demo: samples from {}, outputs in {}",
        env!("CARGO_PKG_VERSION"),
        samples.display(),
        out.display()
    )];
    lines.push("stereo models: hybrid grid mapping (per-cell projective map with a 4x4-dot correction inside the grid cells, the lens model fitted to the dots outside), midpoint triangulation, central-difference velocities".into());

    lines.push(track_from_images(samples, out)?);
    for (name, stride) in [("hanging", 5u32), ("freeflight", 1u32), ("simflight", 1u32)] {
        let dir = samples.join(name);
        let out = out.join(format!("{name}-track.csv"));
        let (s, e) = track_scene(&dir, &out, stride)?;
        lines.push(format!(
            "{name}: {} rows (stride {stride}), mean ray miss {:.2} mm, 3D error vs truth RMS {:.2} mm, max {:.2} mm -> {}",
            s.rows,
            s.miss_mean_mm,
            e.rms_mm,
            e.max_mm,
            out.display()
        ));
    }

    // The study's Table 2.2 on the hanging sample, against its known circle.
    let track = read_track_points(&out.join("hanging-track.csv"))?;
    let (h, r) = (0.97, 0.37);
    let check = check_hanging(&track, h, r)?;
    let table = check.markdown();
    let check_path = out.join("hanging-stereo-check.md");
    let mut o = Output::create(Some(&check_path))?;
    writeln!(o.writer(), "# Hanging-object stereo check (study Table 2.2 form)\n\nKnown circle of the synthetic scene: h = {h} m, r = {r} m.\n")?;
    o.writer().write_all(table.as_bytes())?;
    o.finish()?;
    lines.push(format!(
        "hanging check: height {:.1} mm vs {:.1} mm ({:+.2} %), radius {:.1} mm vs {:.1} mm ({:+.2} %) -> {}",
        check.rows[0].stereo_mm,
        check.rows[0].measured_mm,
        check.rows[0].percent_difference,
        check.rows[1].stereo_mm,
        check.rows[1].measured_mm,
        check.rows[1].percent_difference,
        check_path.display()
    ));
    lines.push("(the study's own check: height +0.83 %, radius +2.20 %)".into());
    let mut warnings = Vec::new();
    let (compared, runs) = compare_experiments(samples, out, &mut warnings)?;
    lines.extend(compared);
    lines.extend(hang_tables(samples, out)?);
    let report = crate::report::write_report(
        &out.join("report"),
        "debristrack demo: the study's Tests 1 and 2 and a synthetic free flight",
        &runs,
        true,
    )?;
    lines.push(format!("report: {}", report.index().display()));
    guard.commit()?;
    Ok(DemoOutcome { lines, warnings })
}
