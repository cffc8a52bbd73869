//! `debristrack process`: one experiment file run from the cameras' frames
//! to a report, skipping the stages whose inputs have not changed; and
//! `process --init DIR`, which writes a commented experiment template.

use super::exit::usage;
use super::exit::{Context, Result};
use super::process_stages::{
    build_comparison, region_at, run_grid, run_object, run_sync, run_track, write_comparison,
    StageLine, Stages, TrackInputs, COMPARE_FLAGS_KEY,
};
use debristrack::detect::frames::FrameSource;
use debristrack::io::CalibrationSource;
use debristrack::io::{create_dirs, Output, OutputDir, OutputKind, PathPlan};
use debristrack::process::{
    hash_file, hash_frames, read_experiment, Experiment, GridSource, StageKey, STAGE_MANIFEST,
    SYNC_MASK_MARGIN_PX,
};
use std::path::{Path, PathBuf};
use std::time::Instant;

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

/// Output names inside the folder.
fn grid_out(cam: usize) -> String {
    format!("grids/grid{cam}.csv")
}
fn sync_out(cam: usize) -> String {
    format!("logs/sync{cam}.csv")
}
fn log_out(cam: usize) -> String {
    format!("logs/log{cam}.csv")
}
/// The sub-folders of the output folder.
const OUT_FOLDERS: [&str; 2] = ["grids", "logs"];
const TRACK_OUT: &str = "track.csv";
const COMPARE_MD: &str = "comparison.md";
const COMPARE_CSV: &str = "comparison.csv";
const REPORT_OUT: &str = "report";

fn plan_inputs(exp: &Experiment, sources: &[FrameSource; 2], out: &Path) -> Result<()> {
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
        super::detect_object::plan_frames(&mut plan, source);
    }
    plan.write_dir(out).check()?;
    Ok(())
}

/// Every stage of `exp`, run or skipped, into `out`.
fn run_stages(exp: &Experiment, sources: &[FrameSource; 2], out: &Path) -> Result<Stages> {
    let mut st = Stages::new(out);
    let mut grid_keys = Vec::new();
    let mut grid_paths = Vec::new();
    let mut log_keys = Vec::new();
    let mut syncs = Vec::new();
    for (i, (cam, source)) in exp.cameras.iter().zip(sources).enumerate() {
        let n = i + 1;
        let mut key = StageKey::new(&format!("grid{n}"));
        match &cam.grid {
            GridSource::Image { path, anchor } => {
                key.text("image", &hash_file(path)?)
                    .text("anchor", &anchor.text);
                let name = grid_out(n);
                st.run(&format!("grid{n}"), &key, &[&name], |s| {
                    run_grid(path, anchor, &s.path(&name))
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
        syncs.push((sync, key));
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
    let sync_frame = |i: usize| {
        syncs[i].0.ok_or_else(|| {
            super::exit::Failure::system(format!(
                "the stage manifest holds no sync frame for camera {}",
                i + 1
            ))
        })
    };
    let inputs = TrackInputs {
        rig: &exp.rig,
        grids: [grid_paths[0].clone(), grid_paths[1].clone()],
        logs: [st.path(&log_out(1)), st.path(&log_out(2))],
        syncs: [sync_frame(0)?, sync_frame(1)?],
        stride: exp.stride,
        sync_mode: exp.sync,
    };
    let mut track_key = StageKey::new("track");
    track_key
        .text(
            "rig",
            &match &exp.rig {
                CalibrationSource::File(p) => hash_file(p)?,
                // The shipped text: a changed built-in rig reruns the track.
                CalibrationSource::Builtin(b) => {
                    blake3::hash(b.text.as_bytes()).to_hex().to_string()
                }
            },
        )
        .text("stride", &exp.stride.to_string())
        .text("sync", exp.sync.name());
    for k in grid_keys
        .iter()
        .chain(&log_keys)
        .chain(syncs.iter().map(|s| &s.1))
    {
        track_key.upstream(k);
    }
    st.run("track", &track_key, &[TRACK_OUT], |s| {
        run_track(&inputs, &s.path(TRACK_OUT))
    })?;
    let mut compare_key = StageKey::new("compare");
    compare_key
        .upstream(&track_key)
        .text("case", &hash_file(&exp.case)?)
        .text("flags", COMPARE_FLAGS_KEY);
    // The vortex the comparison flies in: the built-in default's text, or
    // the file's contents.
    match debristrack::io::parse_source(debristrack::flight::settings::DEFAULT_VORTEX) {
        Ok(debristrack::io::CalibrationSource::Builtin(f)) => {
            compare_key.text("vortex", f.text);
        }
        Ok(debristrack::io::CalibrationSource::File(p)) if p.is_file() => {
            compare_key.text("vortex", &hash_file(&p)?);
        }
        _ => {}
    }
    let track = st.path(TRACK_OUT);
    let mut run = None;
    st.run("compare", &compare_key, &[COMPARE_MD, COMPARE_CSV], |s| {
        let r = build_comparison(&exp.case, &track)?;
        let done = write_comparison(&r, &s.path(COMPARE_MD), &s.path(COMPARE_CSV))?;
        run = Some(r);
        Ok(done)
    })?;
    let mut report_key = StageKey::new("report");
    report_key.upstream(&compare_key);
    let index = format!("{REPORT_OUT}/index.html");
    st.run("report", &report_key, &[&index], |s| {
        let r = match run.take() {
            Some(r) => r,
            None => build_comparison(&exp.case, &track)?,
        };
        let title = format!("debristrack process: {}", exp.path.display());
        let files = debristrack::report::write_report(&s.path(REPORT_OUT), &title, &[r], true)?;
        Ok((None, format!("{}", files.index().display())))
    })?;
    Ok(st)
}

fn describe_stage(line: &StageLine) -> String {
    match line.seconds {
        Some(s) => format!(
            "  {:<8} ran       {:>7.3} s  {}",
            line.name, s, line.summary
        ),
        None => format!("  {:<8} unchanged            {}", line.name, line.summary),
    }
}

/// Run `process`.
pub fn run(a: Args) -> Result<()> {
    if let Some(dir) = &a.init {
        return write_template(dir);
    }
    let Some(path) = &a.experiment else {
        return Err(usage("give EXPERIMENT.toml, or --init DIR"));
    };
    let t0 = Instant::now();
    let exp = read_experiment(path)?;
    let out = a.out.clone().unwrap_or_else(|| exp.output.clone());
    let sources = [exp.cameras[0].open_frames()?, exp.cameras[1].open_frames()?];
    plan_inputs(&exp, &sources, &out)?;
    // The rig and the case are checked before any stage runs.
    debristrack::rig::read_rig_source(&exp.rig)?;
    debristrack::object::case_toml::read_case(&exp.case)?;
    let dir = OutputDir::open(&out, OutputKind::Process)?;
    for sub in OUT_FOLDERS {
        create_dirs(&out.join(sub))?;
    }
    let st = run_stages(&exp, &sources, &out)?;
    let mut o = Output::create(Some(&out.join(STAGE_MANIFEST)))?;
    o.writer().write_all(st.new.to_text().as_bytes())?;
    o.finish()?;
    dir.commit()?;
    let total = t0.elapsed().as_secs_f64();
    let stage_s: f64 = st.lines.iter().filter_map(|l| l.seconds).sum();
    outln!(
        "debristrack process {} -> {}",
        exp.path.display(),
        out.display()
    )?;
    if let Some(abs) = exp.outside_folder(&out) {
        outln!(
            "  output is outside the experiment file's folder: {}",
            abs.display()
        )?;
    }
    for l in &st.lines {
        outln!("{}", describe_stage(l))?;
    }
    let n = st.lines.len();
    if st.ran() == 0 {
        outln!("nothing changed: 0 of {n} stages run ({total:.3} s to check)")?;
    } else {
        outln!(
            "{} of {n} stages run: {stage_s:.3} s in the stages, {total:.3} s in all",
            st.ran()
        )?;
    }
    Ok(())
}
