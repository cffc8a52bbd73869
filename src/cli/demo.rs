//! `debristrack demo`: the main job on the bundled samples, end to end.

use super::exit::usage;
use super::exit::{Context, Result};
use debristrack::flight::settings::{FlightSettings, ObjectSettings};
use debristrack::io::{create_dirs, parse_source, Output, OutputDir, OutputKind, PathPlan};
use debristrack::synth::score::{read_framed_positions, read_truth, score, TruthScore};
use debristrack::track::job::{TrackJob, TrackSettings};
use debristrack::track::read_track_points;
use debristrack::track::TrackSummary;
use debristrack::validate::check_hanging;
use std::path::{Path, PathBuf};

/// Run the whole chain on the bundled samples and print a one-screen summary.
///
/// For each sample scene (synthetic cameras with k1 = -0.08 lens distortion
/// and 0.3 px pixel noise, made by `debristrack synth`): pixel logs -> 3D
/// track (midpoint triangulation, hybrid grid mapping), scored against the
/// scene's known truth. The hanging-object scene also gets the study's Table
/// 2.2 stereo check against its known height and radius. Outputs go to
/// --out.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Folder for the outputs (created; files in it are replaced).
    #[arg(long, value_name = "DIR", default_value = "demo-output")]
    pub out: PathBuf,
    /// Folder holding the sample scenes.
    #[arg(long, value_name = "DIR", default_value = "samples")]
    pub samples: PathBuf,
}

/// The sync frames recorded in a scene's `scene.toml`.
fn scene_syncs(dir: &Path) -> Result<(i64, i64)> {
    let p = dir.join("scene.toml");
    let text = debristrack::io::bounded::read_text(&p)
        .with_context(|| format!("cannot read {}", p.display()))?;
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
    use debristrack::process::stage_work::{
        region_at, run_grid, run_object, run_sync, run_track, TrackInputs,
    };
    use debristrack::process::{read_experiment, GridSource, SyncReading};
    let dir = samples.join("rendered");
    let exp = read_experiment(&dir.join("experiment.toml"))?;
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
                found.push(format!("grid {}", run_grid(path, anchor, &grids[i])?.1));
            }
            GridSource::Csv(path) => grids[i] = path.clone(),
        }
        let source = cam.open_frames()?;
        let sync_roi = region_at(&cam.sync_roi)?;
        let object_roi = cam.object_roi.as_ref().map(region_at).transpose()?;
        let (sync, line) = run_sync(&source, sync_roi, exp.exposure, &file("sync", n))?;
        syncs[i] =
            sync.ok_or_else(|| super::exit::Failure::system(format!("camera {n}: no sync frame")))?;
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
    };
    let (_, tracked) = run_track(&inputs, &track_path)?;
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

/// The as-printed vortex, compared beside the default (fitted) one.
const PRINTED_VORTEX: &str = super::model_args::PRINTED_VORTEX;

/// The low-swirl vortices fitted to Tables 3.2 and 3.3 per swirl ratio
/// (shipped in the binary).
const FITTED_LOW_SWIRL_DIR: &str = "built-in:calibration/fitted";

/// The title of the demo's synthetic free flight: made by the simulator
/// from the Test 2 case, rendered, tracked, and flown again (its own
/// title, not the case's, which names the study's Test 2).
const SIMFLIGHT_TITLE: &str =
    "Synthetic free flight: the Test 2 sphere simulated, rendered and tracked";

/// Members of the demo's turbulent ensembles.
const DEMO_ENSEMBLE: usize = 300;

/// Write `text` to `path` atomically.
fn write_text(path: &Path, text: &str) -> Result<()> {
    let mut o = Output::create(Some(path))?;
    o.writer().write_all(text.as_bytes())?;
    o.finish()?;
    Ok(())
}

/// The study's Tests 1 and 2 against the simulator (with an ensemble band),
/// and the synthetic free flight made by the simulator, tracked and compared.
fn compare_experiments(
    samples: &Path,
    out: &Path,
) -> Result<(Vec<String>, Vec<debristrack::compare::CompareRun>)> {
    use debristrack::compare::format::markdown;
    use debristrack::compare::MeasuredFinals;
    let mut lines = Vec::new();
    let mut runs = Vec::new();
    let thesis = samples.join("thesis");
    let sim_track = out.join("simflight-track.csv");
    let printed = Some(PRINTED_VORTEX);
    let cases = [
        (
            "test1",
            thesis.join("test1.csv"),
            thesis.join("test1.toml"),
            true,
            None,
            None,
        ),
        (
            "test1-printed",
            thesis.join("test1.csv"),
            thesis.join("test1.toml"),
            false,
            printed,
            None,
        ),
        (
            "test2",
            thesis.join("test2.csv"),
            thesis.join("test2.toml"),
            true,
            None,
            None,
        ),
        (
            "test2-printed",
            thesis.join("test2.csv"),
            thesis.join("test2.toml"),
            false,
            printed,
            None,
        ),
        // Made by the simulator in the as-printed vortex: flown in it again.
        (
            "simflight",
            sim_track,
            thesis.join("test2.toml"),
            false,
            printed,
            Some(SIMFLIGHT_TITLE),
        ),
    ];
    // The study's finals (measured landing time and speed) from its batch.
    let batch = debristrack::io::batch::read_batch(&thesis.join("tests.toml"))
        .map_err(|e| usage(e.to_string()))?;
    let finals_of = |exp: &Path| {
        batch
            .experiments
            .iter()
            .find(|e| e.file == exp)
            .map_or(MeasuredFinals::default(), |e| MeasuredFinals {
                time_s: e.final_time_s,
                velocity_mps: e.final_velocity_mps,
            })
    };
    for (name, exp, case, band, vortex, title) in cases {
        let mut settings = FlightSettings {
            object: ObjectSettings::from_case(case),
            ..FlightSettings::default()
        };
        if let Some(v) = vortex {
            settings.model.vortex = parse_source(v).map_err(usage)?;
        }
        if band {
            settings.ensemble.members = Some(DEMO_ENSEMBLE);
            settings.ensemble.seed = 1;
        }
        let run = super::compare::build_run(name, &exp, &settings, finals_of(&exp))?;
        let mut run = run;
        if let Some(t) = title {
            run.name = t.to_string();
        }
        if vortex.is_some() {
            run.name = format!("{} [as-printed vortex]", run.name);
        }
        let path = out.join(format!("{name}-compare.md"));
        write_text(&path, &markdown(&run))?;
        let c = &run.comparison;
        lines.push(format!(
            "{name} ({}): mean |% diff| {:.1} % (study {}), final time {:.3} s vs {:.3} s {} ({:+.1} %){} -> {}",
            run.fit_role.map_or("-", |r| r.label()),
            c.mean_abs_percent,
            c.thesis_mean_abs_percent
                .map_or("-".into(), |t| format!("{t:.1} %")),
            c.final_time.numerical,
            c.final_time.experimental,
            if c.final_time.measured {
                "measured"
            } else {
                "last frame"
            },
            c.final_time.percent,
            c.band_coverage.map_or(String::new(), |v| format!(
                ", {:.0} % of points in the 5-95 % band",
                v * 100.0
            )),
            path.display()
        ));
        runs.push(run);
    }
    Ok((lines, runs))
}

/// The study's hanging-object tables solved for their equilibria.
fn hang_tables(samples: &Path, out: &Path) -> Result<Vec<String>> {
    let mut lines = Vec::new();
    // As printed (the default folder), then the low-swirl vortices fitted
    // to both tables (in-sample: see the README for the cross-validated figures).
    for (dir, suffix, note) in [
        (
            super::model_args::DEFAULT_VORTEX_DIR,
            "",
            "as-printed low-swirl vortices",
        ),
        (
            FITTED_LOW_SWIRL_DIR,
            "-fitted",
            "fitted low-swirl vortices, in-sample",
        ),
    ] {
        for name in ["hang-spheres", "hang-cylinders"] {
            let table = samples.join("thesis").join(format!("{name}.csv"));
            let run = super::hang::solve_table(&table, Path::new(dir))?;
            let solved = &run.solved;
            let path = out.join(format!("{name}{suffix}.md"));
            write_text(
                &path,
                &debristrack::equilibrium::render::markdown_table(solved, &run.models),
            )?;
            let worst = solved.iter().map(|s| s.percent().abs()).fold(0.0, f64::max);
            lines.push(format!(
                "{name}{suffix}: {} rows, largest |% diff| of the equilibrium radius {worst:.1} % ({note}; study: 7.4 %; see README) -> {}",
                solved.len(),
                path.display()
            ));
        }
    }
    Ok(lines)
}

/// Run `demo`.
pub fn run(a: Args) -> Result<()> {
    if !a.samples.is_dir() {
        return Err(usage(format!(
            "samples folder {} not found: run from the repository root or pass --samples",
            a.samples.display()
        )));
    }
    let mut plan = PathPlan::new();
    plan.read_tree(&a.samples).write_dir(&a.out);
    plan.check()?;
    // Outputs stay only if the whole demo succeeds.
    let guard = OutputDir::open(&a.out, OutputKind::Demo)?;
    let mut lines = vec![format!(
        "debristrack {} demo: samples from {}, outputs in {}",
        env!("CARGO_PKG_VERSION"),
        a.samples.display(),
        a.out.display()
    )];
    lines.push("stereo models: hybrid grid mapping (per-cell projective map with a 4x4-dot correction inside the grid cells, the lens model fitted to the dots outside), midpoint triangulation, central-difference velocities".into());

    lines.push(track_from_images(&a.samples, &a.out)?);
    for (name, stride) in [("hanging", 5u32), ("freeflight", 1u32), ("simflight", 1u32)] {
        let dir = a.samples.join(name);
        let out = a.out.join(format!("{name}-track.csv"));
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
    let track = read_track_points(&a.out.join("hanging-track.csv"))?;
    let (h, r) = (0.97, 0.37);
    let check = check_hanging(&track, h, r)?;
    let table = check.markdown();
    let check_path = a.out.join("hanging-stereo-check.md");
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
    let (compared, runs) = compare_experiments(&a.samples, &a.out)?;
    lines.extend(compared);
    lines.extend(hang_tables(&a.samples, &a.out)?);
    let report = debristrack::report::write_report(
        &a.out.join("report"),
        "debristrack demo: the study's Tests 1 and 2 and a synthetic free flight",
        &runs,
        true,
    )?;
    lines.push(format!("report: {}", report.index().display()));
    guard.commit()?;
    for l in lines {
        outln!("{l}")?;
    }
    Ok(())
}
