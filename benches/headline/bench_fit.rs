//! `debristrack bench fit`: the time of a 4-parameter vortex fit to two
//! flights with leave-one-out (issue acceptance: at most 2 s on the
//! project's 2-core machine).

use super::exit::Result;
use debristrack::fit::cross::leave_one_out;
use debristrack::fit::synthetic::{observe, synthetic_problem};
use debristrack::fit::{fit, FitOptions};
use std::time::Instant;

/// Options of `bench fit`.
#[derive(Debug, clap::Args)]
pub struct FitBenchArgs {
    /// Repetitions (the best is reported).
    #[arg(long, default_value_t = 3)]
    pub repeats: usize,
    /// Starts of each fit.
    #[arg(long, default_value_t = debristrack::fit::solve::DEFAULT_STARTS)]
    pub starts: usize,
}

/// Free parameters of the benchmark.
const FREE: [&str; 4] = ["vr_scale_1", "updraft_mps", "updraft_radius_m", "cd_scale"];
/// Their true values.
const TRUTH: [f64; 4] = [-1.0, 2.5, 0.35, 1.1];
/// The two starts (r0, h0), m: the study's Tests 1 and 2.
const STARTS: [(f64, f64); 2] = [(0.305, 0.2795), (0.381, 0.2795)];
/// Position noise, m.
const NOISE_M: f64 = 0.002;

/// Run `bench fit`.
pub fn run(a: &FitBenchArgs) -> Result<()> {
    let mut p = synthetic_problem(&STARTS, &FREE)?;
    observe(&mut p, &TRUTH, NOISE_M, 1);
    let opts = FitOptions {
        starts: a.starts.max(1),
        seed: 1,
    };
    let all = [0, 1];
    let mut best = f64::INFINITY;
    let mut last = None;
    for _ in 0..a.repeats.max(1) {
        let t = Instant::now();
        let r = fit(&p, &all, &opts, None)?;
        let loo = leave_one_out(&p, &all, &r.params, &opts)?;
        best = best.min(t.elapsed().as_secs_f64());
        last = Some((r, loo));
    }
    outln!(
        "fit: 4 free parameters ({}), 2 synthetic 30 Hz tracks of 13 frames (the study's Test 1 and 2 starts, Vane-5 vortex, 2 mm noise), {} starts, with leave-one-out",
        FREE.join(", "),
        opts.starts
    )?;
    outln!(
        "fit: full fit + leave-one-out in {best:.3} s (best of {}); target <= 2 s",
        a.repeats.max(1)
    )?;
    if let Some((r, loo)) = last {
        for (k, name) in FREE.iter().enumerate() {
            outln!(
                "fit:   {name} = {:.4} {} (true {})",
                r.params[k],
                r.std_errors[k].map_or("(no std error)".into(), |e| format!("+- {e:.4}")),
                TRUTH[k]
            )?;
        }
        outln!(
            "fit:   leave-one-out fits: {}",
            loo.iter().filter(|h| h.params.is_some()).count()
        )?;
    }
    Ok(())
}
