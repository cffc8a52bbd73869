//! The known-truth check of the whole calibration (docs/design.md §15,
//! `debristrack bench predict`): do the posterior predictive bands mean
//! what they say?
//!
//! For one truth (a parameter vector of a fit problem's free parameters):
//!
//! 1. **Observe.** Every flight of the problem is replaced by the truth's
//!    own flight at the same frame times, with Gaussian noise of
//!    `noise_m` on each observed coordinate (radial location for a bare
//!    series, x, y, z for a track); final times and velocities are dropped
//!    (the truth has no measured landing).
//! 2. **Calibrate.** The same steps as `fit --posterior`: multistart
//!    ([`super::solve::fit`]), basins ([`super::explore::find_basins`]),
//!    the sampler ([`super::sample::sample_posterior`]).
//! 3. **Predict.** Each launch is flown by the truth and by the posterior
//!    draws; at each output time until the truth lands (that time
//!    included) the truth's radial location is inside or outside the
//!    draws' 5-95 % band, and the band's median is the point prediction.
//!    The best basin's point is flown too, for the point error of a plain
//!    fit.
//!
//! No thesis equation. Choosing the truths, and printing, are the caller's.

use super::explore::find_basins;
use super::launch::{Launch, LaunchSetting};
use super::problem::{Item, Problem};
use super::sample::{sample_posterior, PosteriorRun, SampleOptions};
use super::solve::{fit, FitOptions};
use super::synthetic::observe;
use super::FitError;
use crate::sim::EnsembleSummary;
use crate::wind::VortexConfig;
use std::time::Instant;

/// Posterior draws flown for each launch's band (evenly spaced through
/// the draws kept).
pub const BAND_DRAWS: usize = 400;

/// How to run one check.
#[derive(Debug, Clone, Copy)]
pub struct CheckOptions {
    /// Observation noise per coordinate, m.
    pub noise_m: f64,
    /// Multistart options.
    pub fit: FitOptions,
    /// Sampler options.
    pub sample: SampleOptions,
}

/// One launch's verdict.
#[derive(Debug, Clone, PartialEq)]
pub struct LaunchCheck {
    /// The launch's name.
    pub name: String,
    /// Output times compared.
    pub times: usize,
    /// Of those, with the truth inside the 5-95 % band.
    pub inside: usize,
    /// Mean |band median - truth| over the times, m.
    pub median_error_m: f64,
    /// Mean |best basin's point - truth| over the times, m.
    pub point_error_m: f64,
    /// Mean width of the 5-95 % band over the times, m.
    pub band_width_m: f64,
}

/// One truth's check.
#[derive(Debug, Clone)]
pub struct TruthCheck {
    /// Basins found.
    pub basins: usize,
    /// The posterior run (its diagnostics say whether it converged).
    pub posterior: PosteriorRun,
    /// Per launch.
    pub launches: Vec<LaunchCheck>,
    /// Seconds of the multistart fit and basins.
    pub fit_s: f64,
    /// Seconds of the sampler.
    pub sample_s: f64,
    /// Seconds of the predictions.
    pub predict_s: f64,
}

/// Replace every flight of `p` by the flight at `truth` plus noise, its
/// final time and velocity dropped (module doc, step 1). Deterministic in
/// `seed`.
pub fn observe_truth(p: &mut Problem, truth: &[f64], noise_m: f64, seed: u64) {
    for item in &mut p.items {
        if let Item::Flight(f) = item {
            f.final_time_s = None;
            f.final_velocity_mps = None;
        }
    }
    observe(p, truth, noise_m, seed);
}

/// Run the check of `truth` on `template` (its flights give the launches
/// observed and their frame times) for `launches` (module doc).
pub fn check_truth(
    template: &Problem,
    truth: &[f64],
    launches: &[Launch],
    opts: &CheckOptions,
) -> Result<TruthCheck, FitError> {
    let mut p = template.clone();
    observe_truth(&mut p, truth, opts.noise_m, opts.fit.seed);
    let all: Vec<usize> = (0..p.items.len()).collect();
    let t0 = Instant::now();
    let result = fit(&p, &all, &opts.fit, None)?;
    let basins = find_basins(&p, &all, &result, opts.sample.noise);
    let fit_s = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let posterior = sample_posterior(&p, &all, &basins, &opts.sample)?;
    let sample_s = t1.elapsed().as_secs_f64();
    let t2 = Instant::now();
    let setting = LaunchSetting::of(&p, &all)?;
    let step = posterior.draws.len().div_ceil(BAND_DRAWS).max(1);
    let draws: Vec<VortexConfig> = posterior
        .draws
        .iter()
        .step_by(step)
        .map(|d| p.vortex_at(setting.base, d))
        .collect();
    let best = basins.first().map_or(&result.params, |b| &b.params);
    let truth_vortex = [p.vortex_at(setting.base, truth)];
    let point_vortex = [p.vortex_at(setting.base, best)];
    let mut checks = Vec::with_capacity(launches.len());
    for launch in launches {
        let seed = opts.fit.seed;
        let truth_run = setting.fly(launch, &truth_vortex, seed)?;
        let point_run = setting.fly(launch, &point_vortex, seed)?;
        let band = setting.fly(launch, &draws, seed)?;
        checks.push(compare_launch(&launch.name, &truth_run, &point_run, &band));
    }
    Ok(TruthCheck {
        basins: basins.len(),
        posterior,
        launches: checks,
        fit_s,
        sample_s,
        predict_s: t2.elapsed().as_secs_f64(),
    })
}

/// The verdict of one launch from the truth's, the point's and the band's
/// summaries on one time grid (module doc, step 3).
fn compare_launch(
    name: &str,
    truth: &EnsembleSummary,
    point: &EnsembleSummary,
    band: &EnsembleSummary,
) -> LaunchCheck {
    let (mut n, mut inside) = (0usize, 0usize);
    let (mut median_err, mut point_err, mut width) = (0.0, 0.0, 0.0);
    for k in 0..truth.times.len() {
        let r = truth.quantiles[k][0][2];
        let q = band.quantiles.get(k).map(|q| q[0]);
        let pr = point.quantiles.get(k).map(|q| q[0][2]);
        let (Some(q), Some(pr)) = (q, pr) else { break };
        if !(r.is_finite() && q.iter().all(|v| v.is_finite()) && pr.is_finite()) {
            break;
        }
        n += 1;
        if (q[0]..=q[4]).contains(&r) {
            inside += 1;
        }
        median_err += (q[2] - r).abs();
        point_err += (pr - r).abs();
        width += q[4] - q[0];
        if truth.landed.get(k).is_some_and(|&l| l > 0) {
            break;
        }
    }
    let mean = |s: f64| if n > 0 { s / n as f64 } else { f64::NAN };
    LaunchCheck {
        name: name.to_string(),
        times: n,
        inside,
        median_error_m: mean(median_err),
        point_error_m: mean(point_err),
        band_width_m: mean(width),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fit::synthetic::synthetic_problem;

    #[test]
    fn observing_the_truth_without_noise_fits_it_exactly() {
        let mut p = synthetic_problem(&[(0.305, 0.2795)], &["cd_scale"]).unwrap();
        observe_truth(&mut p, &[1.3], 0.0, 1);
        let all = [0];
        let r = p.residuals(&all, &[1.3]);
        assert!(r.iter().all(|v| v.abs() < 1e-9), "{r:?}");
        let off = p.residuals(&all, &[1.0]);
        assert!(off.iter().any(|v| v.abs() > 1e-3));
    }

    #[test]
    fn a_band_around_the_truth_covers_it_and_one_beside_it_does_not() {
        let times = vec![0.0, 0.1, 0.2];
        let summary = |r: [f64; 3], spread: f64, landed_at: usize| EnsembleSummary {
            times: times.clone(),
            quantiles: r
                .iter()
                .map(|&v| {
                    let q = [
                        v - spread,
                        v - spread / 2.0,
                        v,
                        v + spread / 2.0,
                        v + spread,
                    ];
                    [q, q, q]
                })
                .collect(),
            mean: vec![[0.0; 3]; 3],
            min: vec![[0.0; 3]; 3],
            max: vec![[0.0; 3]; 3],
            landed: (0..3).map(|k| usize::from(k >= landed_at)).collect(),
            members: 1,
            failed: 0,
            first_error: None,
            resolution: [0.0; 3],
        };
        let truth = summary([0.4, 0.5, 0.6], 0.0, 1);
        let near = summary([0.41, 0.5, 0.9], 0.02, 9);
        let c = compare_launch("t", &truth, &near, &near);
        // Compared up to and including the truth's landing at 0.1 s.
        assert_eq!((c.times, c.inside), (2, 2));
        approx::assert_relative_eq!(c.median_error_m, 0.005, epsilon = 1e-12);
        approx::assert_relative_eq!(c.band_width_m, 0.04, epsilon = 1e-12);
        let beside = summary([0.5, 0.6, 0.7], 0.02, 9);
        assert_eq!(compare_launch("t", &truth, &beside, &beside).inside, 0);
    }
}
