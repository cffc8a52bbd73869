//! An experiment file run from the cameras' frames to a report:
//! [`process_experiment`]. Stages: grid, sync and object log per camera,
//! then track, compare and report ([`super::stage_work`]). Each writes into
//! the output folder (grids/, logs/, track.csv, comparison.md and .csv,
//! report/) and is skipped when its key (file contents, settings, the
//! stages upstream) is unchanged since the last run ([`super::manifest`]).
//! The folder is an [`OutputDir`]: a failed run leaves the last good one.
//!
//! No thesis equation. Left to callers: printing the stage lines and the
//! warnings the outcome carries, and the template of `process --init`.

use super::stage_work::{
    compare_track, region_at, run_grid, run_object, run_sync, run_track, write_comparison,
    ProcessError, TrackInputs,
};
use super::stages::{StageLine, Stages};
use super::{
    hash_file, hash_frames, read_experiment, Experiment, GridSource, HashError, StageKey,
    STAGE_MANIFEST, SYNC_MASK_MARGIN_PX,
};
use crate::compare::job::unconverged_warning;
use crate::detect::frames::{plan_frames, FrameSource};
use crate::flight::settings::DEFAULT_VORTEX;
use crate::io::{
    create_dirs, parse_source, CalibrationSource, Output, OutputDir, OutputKind, PathPlan,
};
use crate::report::write_report;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Camera `cam`'s grid-dot file in the output folder.
pub fn grid_out(cam: usize) -> String {
    format!("grids/grid{cam}.csv")
}
/// Camera `cam`'s brightness trace in the output folder.
pub fn sync_out(cam: usize) -> String {
    format!("logs/sync{cam}.csv")
}
/// Camera `cam`'s pixel log in the output folder.
pub fn log_out(cam: usize) -> String {
    format!("logs/log{cam}.csv")
}
/// The sub-folders of the output folder.
const OUT_FOLDERS: [&str; 2] = ["grids", "logs"];
/// The track in the output folder.
pub const TRACK_OUT: &str = "track.csv";
/// The rig's health after the track, in the output folder.
pub const HEALTH_OUT: &str = "rig-health.txt";
/// The comparison in the output folder, Markdown.
pub const COMPARE_MD: &str = "comparison.md";
/// The comparison in the output folder, CSV.
pub const COMPARE_CSV: &str = "comparison.csv";
/// The report folder in the output folder.
pub const REPORT_OUT: &str = "report";
/// What the compare stage's key records of its settings: the case and
/// every flight default (as `compare --case FILE` with no other flag).
const COMPARE_FLAGS_KEY: &str = "compare --case ";

/// What a processed experiment did.
#[derive(Debug, Clone)]
pub struct ProcessOutcome {
    /// The experiment.
    pub experiment: Experiment,
    /// The output folder.
    pub out: PathBuf,
    /// One line per stage, in order.
    pub stages: Vec<StageLine>,
    /// How many stages ran (the others were unchanged).
    pub ran: usize,
    /// Time in the stages, s.
    pub stage_s: f64,
    /// Time in all, s.
    pub total_s: f64,
    /// Warnings for the user (an unconverged posterior; a rig the grids
    /// disagree with, an untrusted lens model).
    pub warnings: Vec<String>,
    /// The rig-health block of the track ([`crate::track::health`]), one
    /// line each.
    pub health: Vec<String>,
}

impl ProcessOutcome {
    /// The run's summary as `process` prints it: what ran, what each stage
    /// found, and the times, one line each.
    pub fn describe(&self) -> Vec<String> {
        let mut v = vec![format!(
            "debristrack process {} -> {}",
            self.experiment.path.display(),
            self.out.display()
        )];
        if let Some(abs) = self.experiment.outside_folder(&self.out) {
            v.push(format!(
                "  output is outside the experiment file's folder: {}",
                abs.display()
            ));
        }
        v.extend(self.stages.iter().map(StageLine::describe));
        let n = self.stages.len();
        if self.ran == 0 {
            v.push(format!(
                "nothing changed: 0 of {n} stages run ({:.3} s to check)",
                self.total_s
            ));
        } else {
            v.push(format!(
                "{} of {n} stages run: {:.3} s in the stages, {:.3} s in all",
                self.ran, self.stage_s, self.total_s
            ));
        }
        v.extend(self.health.iter().cloned());
        v
    }
}

/// What `exp` reads (the file, its case, rig, grids and frames) and the
/// output folder, checked: no output is an input.
fn plan_inputs(
    exp: &Experiment,
    sources: &[FrameSource; 2],
    out: &Path,
) -> Result<(), ProcessError> {
    let mut plan = PathPlan::new();
    plan.read(&exp.path).read(&exp.case);
    if let Some(rig) = exp.rig.path() {
        plan.read(rig);
    }
    for (cam, source) in exp.cameras.iter().zip(sources) {
        match &cam.grid {
            GridSource::Image { path, .. } => plan.read(path),
            GridSource::Csv(path) => plan.read(path),
        };
        plan_frames(&mut plan, source);
    }
    plan.write_dir(out).check()?;
    Ok(())
}

/// A stage key's hash of a calibration source: the file's contents, or the
/// built-in text (a changed built-in reruns the stage).
fn hash_source(source: &CalibrationSource) -> Result<String, HashError> {
    Ok(match source {
        CalibrationSource::File(p) => hash_file(p)?,
        CalibrationSource::Builtin(b) => blake3::hash(b.text.as_bytes()).to_hex().to_string(),
    })
}

/// The per-camera stages (grid, sync, object) of `exp`; returns the track
/// stage's inputs and the keys it depends on.
fn run_camera_stages<'a>(
    st: &mut Stages,
    exp: &'a Experiment,
    (rig, rig_hash): (&crate::rig::Rig, &str),
    sources: &[FrameSource; 2],
) -> Result<(TrackInputs<'a>, Vec<StageKey>), ProcessError> {
    // The track's key takes the grids, then the logs, then the syncs.
    let (mut grid_keys, mut log_keys, mut sync_keys) = (Vec::new(), Vec::new(), Vec::new());
    let mut grid_paths = Vec::new();
    let mut syncs = Vec::new();
    for (i, (cam, source)) in exp.cameras.iter().zip(sources).enumerate() {
        let n = i + 1;
        let mut key = StageKey::new(&format!("grid{n}"));
        match &cam.grid {
            GridSource::Image { path, anchor } => {
                key.text("image", &hash_file(path)?)
                    .text("anchor", &anchor.text)
                    .text("rig", rig_hash);
                let name = grid_out(n);
                st.run(&format!("grid{n}"), &key, &[&name], |s| {
                    run_grid(path, anchor, rig, &s.path(&name))
                })?;
                grid_paths.push(st.path(&name));
            }
            GridSource::Csv(path) => {
                key.text("csv", &hash_file(path)?);
                grid_paths.push(path.clone());
            }
        }
        grid_keys.push(key);
        let frames_hash = hash_frames(source)?;
        let sync_roi = region_at(&cam.sync_roi)?;
        let object_roi = cam.object_roi.as_ref().map(region_at).transpose()?;
        let mut key = StageKey::new(&format!("sync{n}"));
        key.text("frames", &frames_hash)
            .text("first_frame", &cam.first_frame.to_string())
            .text("sync_roi", &sync_roi.to_string())
            .text("exposure", &exp.exposure.to_string());
        let name = sync_out(n);
        let sync = st.run(&format!("sync{n}"), &key, &[&name], |s| {
            run_sync(source, sync_roi, exp.exposure, &s.path(&name))
        })?;
        let sync = sync.ok_or(ProcessError::NoSyncFrame { camera: n })?;
        syncs.push(sync);
        sync_keys.push(key);
        let mut key = StageKey::new(&format!("object{n}"));
        key.text("frames", &frames_hash)
            .text("first_frame", &cam.first_frame.to_string())
            .text("sync_roi", &sync_roi.to_string())
            .text("mask_margin_px", &SYNC_MASK_MARGIN_PX.to_string())
            .text("object_roi", &format!("{object_roi:?}"));
        let name = log_out(n);
        st.run(&format!("object{n}"), &key, &[&name], |s| {
            run_object(source, sync_roi, object_roi, &s.path(&name))
        })?;
        log_keys.push(key);
    }
    let inputs = TrackInputs {
        rig: &exp.rig,
        grids: [grid_paths[0].clone(), grid_paths[1].clone()],
        logs: [st.path(&log_out(1)), st.path(&log_out(2))],
        syncs: [syncs[0], syncs[1]],
        stride: exp.stride,
        sync_mode: exp.sync,
        strict_rig: exp.strict_rig,
    };
    grid_keys.extend(log_keys);
    grid_keys.extend(sync_keys);
    Ok((inputs, grid_keys))
}

/// Every stage of `exp`, run or skipped, into `out`; the warnings for the
/// user.
fn run_stages(
    exp: &Experiment,
    rig: &crate::rig::Rig,
    sources: &[FrameSource; 2],
    out: &Path,
) -> Result<(Stages, Vec<String>, Vec<String>), ProcessError> {
    let mut st = Stages::new(out);
    let rig_hash = hash_source(&exp.rig)?;
    let (inputs, upstream) = run_camera_stages(&mut st, exp, (rig, &rig_hash), sources)?;
    let mut track_key = StageKey::new("track");
    track_key
        .text("rig", &rig_hash)
        .text("stride", &exp.stride.to_string())
        .text("sync", exp.sync.name())
        .text("strict_rig", &exp.strict_rig.to_string());
    for k in &upstream {
        track_key.upstream(k);
    }
    st.run("track", &track_key, &[TRACK_OUT, HEALTH_OUT], |s| {
        run_track(&inputs, &s.path(TRACK_OUT), &s.path(HEALTH_OUT))
    })?;
    let health = std::fs::read_to_string(st.path(HEALTH_OUT))?;
    let mut compare_key = StageKey::new("compare");
    compare_key
        .upstream(&track_key)
        .text("case", &hash_file(&exp.case)?)
        .text("flags", COMPARE_FLAGS_KEY);
    // The vortex the comparison flies in: the built-in default's text, or
    // the file's contents.
    match parse_source(DEFAULT_VORTEX) {
        Ok(CalibrationSource::Builtin(f)) => {
            compare_key.text("vortex", f.text);
        }
        Ok(CalibrationSource::File(p)) if p.is_file() => {
            compare_key.text("vortex", &hash_file(&p)?);
        }
        _ => {}
    }
    let track = st.path(TRACK_OUT);
    let mut run = None;
    let mut warnings: Vec<String> = health
        .lines()
        .filter(|l| l.starts_with("warning: "))
        .map(String::from)
        .collect();
    let mut flown = |run: crate::compare::CompareRun| {
        warnings.extend(unconverged_warning(&run).map(String::from));
        run
    };
    st.run("compare", &compare_key, &[COMPARE_MD, COMPARE_CSV], |s| {
        let r = flown(compare_track(&exp.case, &track)?);
        let done = write_comparison(&r, &s.path(COMPARE_MD), &s.path(COMPARE_CSV))?;
        run = Some(r);
        Ok::<_, ProcessError>(done)
    })?;
    let mut report_key = StageKey::new("report");
    report_key.upstream(&compare_key);
    let index = format!("{REPORT_OUT}/index.html");
    st.run("report", &report_key, &[&index], |s| {
        let r = match run.take() {
            Some(r) => r,
            None => flown(compare_track(&exp.case, &track)?),
        };
        let title = format!("debristrack process: {}", exp.path.display());
        let files = write_report(&s.path(REPORT_OUT), &title, &[r], true)?;
        Ok::<_, ProcessError>((None, format!("{}", files.index().display())))
    })?;
    let block = health
        .lines()
        .filter(|l| !l.starts_with("warning: "))
        .map(String::from)
        .collect();
    Ok((st, warnings, block))
}

/// Run the experiment file `path` into `out` (default: the file's
/// `output`, else `process-output` beside it), skipping unchanged stages.
/// The rig and the case are checked before any stage runs; the output
/// folder appears (or is replaced) only when every stage succeeded.
pub fn process_experiment(path: &Path, out: Option<&Path>) -> Result<ProcessOutcome, ProcessError> {
    let t0 = Instant::now();
    let exp = read_experiment(path)?;
    let out = out.map_or_else(|| exp.output.clone(), Path::to_path_buf);
    let sources = [exp.cameras[0].open_frames()?, exp.cameras[1].open_frames()?];
    plan_inputs(&exp, &sources, &out)?;
    let rig = crate::rig::read_rig_source(&exp.rig)?;
    crate::object::case_toml::read_case(&exp.case)?;
    let dir = OutputDir::open(&out, OutputKind::Process)?;
    for sub in OUT_FOLDERS {
        create_dirs(&out.join(sub))?;
    }
    let (st, warnings, health) = run_stages(&exp, &rig, &sources, &out)?;
    let mut o = Output::create(Some(&out.join(STAGE_MANIFEST)))?;
    o.writer().write_all(st.new.to_text().as_bytes())?;
    o.finish()?;
    dir.commit()?;
    let total_s = t0.elapsed().as_secs_f64();
    let stage_s: f64 = st.lines.iter().filter_map(|l| l.seconds).sum();
    Ok(ProcessOutcome {
        experiment: exp,
        out,
        ran: st.ran(),
        stages: st.lines,
        stage_s,
        total_s,
        warnings,
        health,
    })
}
