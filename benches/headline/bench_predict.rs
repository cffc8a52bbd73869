//! `debristrack bench predict`: do the calibration's predictive bands mean
//! what they say, and how fast is it (issue acceptance: coverage of the
//! 90 % bands >= 85 % over the synthetic truths; a 64-start fit of Tests
//! 1-2 <= 20 s, 2,000 posterior draws <= 60 s and `compare --predictive
//! 200` <= 3 s on 2 cores).
//!
//! 1. The real fit of the batch (Tests 1-2) with its basins and posterior,
//!    timed: the speed figures, and the truths (the most probable basins'
//!    points).
//! 2. One more truth: the as-printed vortex with an updraft.
//! 3. Each truth through [`debristrack::fit::truth_check::check_truth`]:
//!    its flights at the batch's launches with noise, calibrated without
//!    being told the truth, then the launches file's launches predicted.
//! 4. `compare --predictive 200` of the batch's first experiment in the
//!    fitted vortex (this program, run as a child), timed.

use super::exit::usage;
use super::exit::{Context, Result};
use debristrack::fit::data::recommended_flight_problem;
use debristrack::fit::density::Noise;
use debristrack::fit::explore::find_basins;
use debristrack::fit::launch::{most_probable, read_launches, Launch};
use debristrack::fit::sample::{sample_posterior, SampleOptions, DEFAULT_STEPS};
use debristrack::fit::solve::{fit, FitOptions, DEFAULT_STARTS};
use debristrack::fit::truth_check::{check_truth, CheckOptions, LaunchCheck};
use debristrack::fit::Problem;
use debristrack::io::batch::{read_batch, Batch};
use debristrack::wind::VortexConfig;
use std::path::PathBuf;
use std::time::Instant;

/// Truths taken from the real fit's basins (the most probable ones).
pub const BASIN_TRUTHS: usize = 4;
/// The as-printed truth's updraft, m/s (positive: rising air).
pub const AS_PRINTED_UPDRAFT_MPS: f64 = 3.0;
/// Coverage goal of the 90 % bands.
pub const COVERAGE_GOAL: f64 = 0.85;
/// Posterior draws of the speed figure.
pub const SPEED_DRAWS: usize = 2000;

/// Options of `bench predict`.
#[derive(Debug, clap::Args)]
pub struct PredictBenchArgs {
    /// The fitted flights (their launches and frame times are the truths'
    /// observations).
    #[arg(long, default_value = "samples/thesis/tests.toml")]
    pub batch: PathBuf,
    /// The launches predicted.
    #[arg(long, default_value = "samples/thesis/launches.toml")]
    pub launches: PathBuf,
    /// The vortex `compare --predictive` is timed with (it needs a
    /// [posterior]).
    #[arg(long, default_value = "calibration/vortex-vane5-fitted.toml")]
    pub fitted_vortex: PathBuf,
    /// Observation noise of the synthetic flights, mm.
    #[arg(long, default_value_t = 10.0)]
    pub noise_mm: f64,
    /// Starts of every fit.
    #[arg(long, default_value_t = DEFAULT_STARTS)]
    pub starts: usize,
    /// Steps of every posterior chain.
    #[arg(long, default_value_t = DEFAULT_STEPS)]
    pub steps: usize,
    /// Truths checked: up to 4 basins of the real fit, then the as-printed
    /// vortex with an updraft (0: the speed figures alone).
    #[arg(long, default_value_t = BASIN_TRUTHS + 1)]
    pub truths: usize,
    /// Seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

/// Run `bench predict`.
pub fn run(a: &PredictBenchArgs) -> Result<()> {
    if !(a.noise_mm.is_finite() && a.noise_mm > 0.0 && a.noise_mm <= 1000.0) {
        return Err(usage(format!(
            "--noise-mm {} must be in (0, 1000]",
            a.noise_mm
        )));
    }
    if a.starts == 0 || a.steps < 10 {
        return Err(usage("--starts must be at least 1 and --steps at least 10"));
    }
    let batch = read_batch(&a.batch)?;
    let problem = recommended_flight_problem(&batch, &VortexConfig::thesis_vane5())?;
    let launches = distinct_launches(read_launches(&a.launches)?);
    let all: Vec<usize> = (0..problem.items.len()).collect();
    let fit_opts = FitOptions {
        starts: a.starts,
        seed: a.seed,
    };
    let sample = SampleOptions {
        draws: SPEED_DRAWS,
        walkers: 0,
        steps: a.steps,
        seed: a.seed,
        noise: Noise::Scaled,
    };
    let names: Vec<&str> = problem.free.iter().map(|f| f.spec.name.as_str()).collect();
    outln!(
        "predict: free {} (the recommended set), batch {}, launches {} ({} distinct)",
        names.join(", "),
        a.batch.display(),
        a.launches.display(),
        launches.len()
    )?;
    // 1. The real fit: speed, and the truths.
    let t0 = Instant::now();
    let real = fit(&problem, &all, &fit_opts, None)?;
    let basins = find_basins(&problem, &all, &real, Noise::Scaled);
    let fit_s = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let posterior = sample_posterior(&problem, &all, &basins, &sample)?;
    let sample_s = t1.elapsed().as_secs_f64();
    outln!(
        "predict: speed: {}-start fit of the batch with its basins in {fit_s:.1} s (target <= 20 s); {} posterior draws ({} walkers x {} steps, {}) in {sample_s:.1} s (target <= 60 s); {} threads",
        a.starts,
        posterior.draws.len(),
        posterior.walkers,
        posterior.steps,
        if posterior.diagnostics.converged { "converged" } else { "NOT converged" },
        rayon::current_num_threads()
    )?;
    let mut truths: Vec<(String, Vec<f64>)> = most_probable(&basins, BASIN_TRUTHS)
        .into_iter()
        .filter(|&b| basins[b].log_evidence.is_some())
        .map(|b| {
            (
                format!("basin {} of the real fit", b + 1),
                basins[b].params.clone(),
            )
        })
        .collect();
    truths.push((
        "as printed, with an updraft".into(),
        as_printed_truth(&problem, &all),
    ));
    truths.truncate(a.truths);
    if truths.is_empty() {
        return time_compare(a, &batch);
    }
    // 3. Each truth.
    let opts = CheckOptions {
        noise_m: a.noise_mm * 1e-3,
        fit: fit_opts,
        sample,
    };
    let (mut inside, mut times) = (0usize, 0usize);
    let mut median_err = Vec::new();
    let mut point_err = Vec::new();
    for (k, (label, truth)) in truths.iter().enumerate() {
        let shown: Vec<String> = names
            .iter()
            .zip(truth)
            .map(|(n, v)| format!("{n} = {v:.4}"))
            .collect();
        outln!("predict: truth {} ({label}): {}", k + 1, shown.join(", "))?;
        let c = check_truth(
            &problem,
            truth,
            &launches,
            &CheckOptions {
                fit: FitOptions {
                    seed: a.seed + 1 + k as u64,
                    ..opts.fit
                },
                ..opts
            },
        )?;
        outln!(
            "predict:   {} basins; posterior {} (max R-hat {:.3}, min ESS {:.0}); fit {:.1} s, sample {:.1} s, predict {:.1} s",
            c.basins,
            if c.posterior.diagnostics.converged { "converged" } else { "NOT converged" },
            c.posterior.diagnostics.rhat.iter().copied().fold(f64::NAN, f64::max),
            c.posterior.diagnostics.ess.iter().copied().fold(f64::NAN, f64::min),
            c.fit_s,
            c.sample_s,
            c.predict_s
        )?;
        for l in &c.launches {
            print_launch(l)?;
            inside += l.inside;
            times += l.times;
            median_err.push(l.median_error_m);
            point_err.push(l.point_error_m);
        }
    }
    let share = inside as f64 / times.max(1) as f64;
    outln!(
        "predict: coverage of the 90 % predictive bands: {inside} of {times} truth points inside = {:.1} % (goal >= {:.0} %) over {} truths x {} launches; predicted (no data of these launches was fitted)",
        100.0 * share,
        100.0 * COVERAGE_GOAL,
        truths.len(),
        launches.len()
    )?;
    outln!(
        "predict: point error (mean |prediction - truth| of the radial location, predicted): posterior median {:.1} mm, best basin's point {:.1} mm",
        1e3 * mean(&median_err),
        1e3 * mean(&point_err)
    )?;
    time_compare(a, &batch)
}

/// One launch's line.
fn print_launch(l: &LaunchCheck) -> Result<()> {
    outln!(
        "predict:   {}: {} of {} times inside the 90 % band; |median - truth| {:.1} mm, |best point - truth| {:.1} mm, band width {:.1} mm",
        l.name,
        l.inside,
        l.times,
        1e3 * l.median_error_m,
        1e3 * l.point_error_m,
        1e3 * l.band_width_m
    )?;
    Ok(())
}

fn mean(v: &[f64]) -> f64 {
    let f: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    f.iter().sum::<f64>() / f.len().max(1) as f64
}

/// Launches with distinct object and start (a repeated launch, as the
/// study's Tests 5 and 6, is one prediction: counted twice it would weigh
/// twice in the coverage).
fn distinct_launches(launches: Vec<Launch>) -> Vec<Launch> {
    let mut out: Vec<Launch> = Vec::new();
    for l in launches {
        match out
            .iter_mut()
            .find(|o| o.object == l.object && o.start == l.start)
        {
            Some(o) => o.name = format!("{} = {}", o.name, l.name),
            None => out.push(l),
        }
    }
    out
}

/// The vortex file's own values with an updraft of
/// [`AS_PRINTED_UPDRAFT_MPS`], halved until it keeps the flux limit.
fn as_printed_truth(problem: &Problem, all: &[usize]) -> Vec<f64> {
    let mut p = problem.initial(all);
    let Some(k) = problem
        .free
        .iter()
        .position(|f| f.spec.name == "updraft_mps")
    else {
        return p;
    };
    p[k] = AS_PRINTED_UPDRAFT_MPS;
    while problem.violation(all, &p).is_some() && p[k] > 0.1 {
        p[k] *= 0.5;
    }
    p
}

/// Time `compare --predictive 200` (this program as a child).
fn time_compare(a: &PredictBenchArgs, batch: &Batch) -> Result<()> {
    let Some(first) = batch.experiments.first() else {
        return Ok(());
    };
    let Some(case) = &first.case else {
        return Ok(());
    };
    let exe = std::env::current_exe().context("cannot find this program's path")?;
    let t = Instant::now();
    let out = std::process::Command::new(exe)
        .arg("compare")
        .arg("--experiment")
        .arg(&first.file)
        .arg("--case")
        .arg(case)
        .arg("--vortex")
        .arg(&a.fitted_vortex)
        .args(["--predictive", "200", "--format", "csv"])
        .output()
        .context("cannot run compare")?;
    let s = t.elapsed().as_secs_f64();
    if !out.status.success() {
        outln!(
            "predict: compare --predictive 200 failed: {}",
            String::from_utf8_lossy(&out.stderr).trim()
        )?;
        return Ok(());
    }
    outln!(
        "predict: speed: compare --predictive 200 of {} in {} in {s:.2} s (target <= 3 s)",
        first.file.display(),
        a.fitted_vortex.display()
    )?;
    Ok(())
}
