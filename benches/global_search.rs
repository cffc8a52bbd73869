//! Global search for the vortex fit: the `cmaes` crate's BIPOP-restarted
//! CMA-ES against the plain multistart Levenberg-Marquardt that `fit` uses
//! (docs/design.md §15), on the study's Tests 1-2 with the recommended
//! free set and the default priors.
//!
//! Run: `cargo bench --bench global_search`. Prints, per method, the wall
//! time, the best cost found (sum of squared weighted residuals, flux-limit
//! penalty included) and what it leaves for the posterior: multistart
//! gives every converged start, grouped into basins with Laplace evidence;
//! the restarter gives one best point. CMA-ES gets the multistart's wall
//! time as its budget, and works in the unit box of the priors (a point
//! outside is clamped and pays a quadratic penalty).

use debristrack::fit::data::recommended_flight_problem;
use debristrack::fit::density::Noise;
use debristrack::fit::explore::find_basins;
use debristrack::fit::solve::{cost_of, fit, solver_residuals, FitOptions, DEFAULT_STARTS};
use debristrack::fit::Problem;
use debristrack::io::batch::read_batch;
use debristrack::wind::VortexConfig;
use std::path::Path;
use std::time::{Duration, Instant};

/// Penalty per unit squared distance outside the unit box.
const OUTSIDE_PENALTY: f64 = 1e4;
/// Seeds of the CMA-ES runs.
const SEEDS: [u64; 3] = [1, 2, 3];

fn problem() -> Problem {
    let batch = read_batch(Path::new("samples/thesis/tests.toml")).expect("the bundled batch");
    recommended_flight_problem(&batch, &VortexConfig::thesis_vane5()).expect("its flights")
}

fn main() {
    let p = problem();
    let all: Vec<usize> = (0..p.items.len()).collect();
    let n = p.free.len();
    let t = Instant::now();
    let r = fit(
        &p,
        &all,
        &FitOptions {
            starts: DEFAULT_STARTS,
            seed: 1,
        },
        None,
    )
    .expect("the fit");
    let basins = find_basins(&p, &all, &r, Noise::Scaled);
    let multistart_s = t.elapsed().as_secs_f64();
    println!(
        "global_search: multistart LM, {DEFAULT_STARTS} starts: {multistart_s:.1} s, best cost {:.2}, {} basins ({} with Laplace evidence) for the sampler",
        r.cost,
        basins.len(),
        basins.iter().filter(|b| b.log_evidence.is_some()).count()
    );
    let to_params = |u: &[f64]| -> (Vec<f64>, f64) {
        let mut outside = 0.0;
        let x = p
            .free
            .iter()
            .zip(u)
            .map(|(f, &v)| {
                let c = v.clamp(0.0, 1.0);
                outside += (v - c) * (v - c);
                f.min + (f.max - f.min) * c
            })
            .collect();
        (x, outside)
    };
    let objective = |u: &cmaes::DVector<f64>| {
        let (x, outside) = to_params(u.as_slice());
        let c = cost_of(&solver_residuals(&p, &all, &x, 1.0));
        if c.is_finite() {
            c + OUTSIDE_PENALTY * outside
        } else {
            f64::MAX
        }
    };
    for seed in SEEDS {
        let t = Instant::now();
        let restarter = cmaes::restart::RestartOptions::new(
            n,
            0.0..=1.0,
            cmaes::restart::RestartStrategy::BIPOP(Default::default()),
        )
        .max_time(Duration::from_secs_f64(multistart_s))
        .seed(seed)
        .build()
        .expect("restart options");
        let res = restarter.run_parallel(|| objective);
        let best = res.best.as_ref().map_or(f64::NAN, |b| b.value);
        let point = res
            .best
            .as_ref()
            .map(|b| to_params(b.point.as_slice()).0)
            .unwrap_or_default();
        println!(
            "global_search: CMA-ES BIPOP (cmaes crate), seed {seed}: {:.1} s, {} evaluations in {} runs, best cost {best:.2} at {:?}; one point for the sampler",
            t.elapsed().as_secs_f64(),
            res.function_evals,
            res.runs,
            point.iter().map(|v| (v * 1e4).round() / 1e4).collect::<Vec<_>>()
        );
    }
}
