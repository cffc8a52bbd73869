//! `debristrack bench process`: the time of `process EXPERIMENT.toml` from
//! scratch beside the time of the separate commands it replaces
//! (detect-grid, detect-sync and detect-object per camera, then track,
//! compare and report), each run as this binary in a fresh temporary folder
//! (issue acceptance: process within 10 % of the separate stages).

use super::exit::usage;
use super::exit::{Context, Result};
use debristrack::process::{read_experiment, sync_mask, Experiment, GridSource};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// Options of `bench process`.
#[derive(Debug, clap::Args)]
pub struct ProcessBenchArgs {
    /// The experiment file.
    #[arg(
        long,
        value_name = "EXPERIMENT.toml",
        default_value = "samples/rendered/experiment.toml"
    )]
    pub experiment: PathBuf,
    /// Repetitions (the best of each is reported).
    #[arg(long, default_value_t = 3)]
    pub repeats: usize,
}

/// Run this binary with `args`; its standard output, or an error naming the
/// command and its message.
fn run_self(args: &[String]) -> Result<String> {
    let exe = std::env::current_exe().context("cannot find this program's path")?;
    let o = Command::new(exe)
        .args(args)
        .output()
        .context("cannot run debristrack")?;
    if !o.status.success() {
        return Err(super::exit::Failure::system(format!(
            "`debristrack {}` failed: {}",
            args.join(" "),
            String::from_utf8_lossy(&o.stderr).trim()
        )));
    }
    Ok(String::from_utf8_lossy(&o.stdout).into_owned())
}

fn text(p: &Path) -> String {
    p.display().to_string()
}

fn words(list: &[&str]) -> Vec<String> {
    list.iter().map(|s| s.to_string()).collect()
}

/// The separate commands of `exp`, run one after another in `dir`.
fn run_separately(exp: &Experiment, dir: &Path) -> Result<()> {
    let mut grids = Vec::new();
    let mut logs = Vec::new();
    let mut syncs = Vec::new();
    for (i, cam) in exp.cameras.iter().enumerate() {
        let n = i + 1;
        let grid = match &cam.grid {
            GridSource::Image { path, anchor } => {
                let out = dir.join(format!("grid{n}.csv"));
                let mut w = words(&["detect-grid", "--anchor", &anchor.text, "-o"]);
                w.extend([text(&out), "--image".into(), text(path)]);
                run_self(&w)?;
                out
            }
            GridSource::Csv(path) => path.clone(),
        };
        grids.push(grid);
        let first = match cam.first_frame {
            0 => Vec::new(),
            f => vec!["--first-frame".to_string(), f.to_string()],
        };
        let mut w = words(&["detect-sync", "--roi", &cam.sync_roi.text, "--frames"]);
        w.push(text(&cam.frames));
        w.extend(first.clone());
        syncs.push(run_self(&w)?.trim().to_string());
        let roi = debristrack::process::stage_work::region_at(&cam.sync_roi)?;
        let mask = sync_mask(roi);
        let log = dir.join(format!("log{n}.csv"));
        let exclude = format!("{},{},{},{}", mask.x, mask.y, mask.w, mask.h);
        let mut w = words(&["detect-object", "--exclude", &exclude, "-o"]);
        w.extend([text(&log), "--frames".into(), text(&cam.frames)]);
        w.extend(first);
        if let Some(r) = &cam.object_roi {
            w.extend(["--roi".into(), r.text.clone()]);
        }
        run_self(&w)?;
        logs.push(log);
    }
    let track = dir.join("track.csv");
    let mut w = words(&["track", "--rig"]);
    w.extend([
        text(&exp.rig.path_for_errors()),
        "--grid1".into(),
        text(&grids[0]),
    ]);
    w.extend([
        "--grid2".into(),
        text(&grids[1]),
        "--log1".into(),
        text(&logs[0]),
    ]);
    w.extend([
        "--log2".into(),
        text(&logs[1]),
        "--sync1".into(),
        syncs[0].clone(),
    ]);
    w.extend(["--sync2".into(), syncs[1].clone(), "--stride".into()]);
    w.extend([
        exp.stride.to_string(),
        "--quiet".into(),
        "-o".into(),
        text(&track),
    ]);
    run_self(&w)?;
    let case = text(&exp.case);
    let mut w = words(&["compare", "--format", "md", "--case", &case, "--experiment"]);
    w.extend([text(&track), "-o".into(), text(&dir.join("comparison.md"))]);
    run_self(&w)?;
    let mut w = words(&["report", "--case", &case, "--experiment"]);
    w.extend([text(&track), "--out".into(), text(&dir.join("report"))]);
    run_self(&w)?;
    Ok(())
}

/// Best wall time of `repeats` runs of `job` in fresh folders, s.
fn best_of(repeats: usize, job: &dyn Fn(&Path) -> Result<()>) -> Result<f64> {
    let mut best = f64::INFINITY;
    for _ in 0..repeats.max(1) {
        let tmp = tempfile::tempdir()?;
        let t0 = Instant::now();
        job(tmp.path())?;
        best = best.min(t0.elapsed().as_secs_f64());
    }
    Ok(best)
}

/// Run `bench process`.
pub fn run(a: &ProcessBenchArgs) -> Result<()> {
    if !a.experiment.is_file() {
        return Err(usage(format!(
            "experiment file {} not found: run from the repository root or pass --experiment",
            a.experiment.display()
        )));
    }
    let exp = read_experiment(&a.experiment)?;
    let one = best_of(a.repeats, &|dir| {
        let mut w = words(&["process", &text(&a.experiment), "--out"]);
        w.push(text(&dir.join("out")));
        run_self(&w).map(|_| ())
    })?;
    let separate = best_of(a.repeats, &|dir| run_separately(&exp, dir))?;
    outln!(
        "bench process {}: best of {} runs each, from scratch",
        a.experiment.display(),
        a.repeats.max(1)
    )?;
    outln!("  process (one command, 9 stages): {one:.3} s")?;
    outln!("  separate commands (9, outputs joined by hand): {separate:.3} s")?;
    outln!(
        "  process / separate: {:.2} (acceptance: at most 1.10)",
        one / separate
    )?;
    Ok(())
}
