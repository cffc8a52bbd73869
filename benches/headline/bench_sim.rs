//! `debristrack bench sim`: the simulator's headline figures.

use super::bench::peak_rss_mb;
use super::exit::Result;
use super::model_args::{DEFAULT_TURBULENCE, DEFAULT_TURBULENCE_TIME_S};
use debristrack::flight::{Flight, FlightModel};
use debristrack::object::{ObjectKind, ObjectSpec, RotationMode, StartSpec};
use debristrack::sim::{Integrator, RunConfig, SampleMode, TurbulenceSpec};
use debristrack::wind::VortexConfig;
use std::hint::black_box;
use std::time::Instant;

/// Options of `bench sim`.
#[derive(Debug, clap::Args)]
pub struct SimArgs {
    /// Repetitions of the single flight (the best is reported).
    #[arg(long, default_value_t = 2000)]
    pub repeats: usize,
    /// Members of the turbulent ensemble.
    #[arg(long, default_value_t = 10_000)]
    pub members: usize,
}

/// The study's Test 1: 25.4 mm, 0.19 g sphere from r0 305 mm, h0 279.5 mm.
pub fn test1() -> Result<(ObjectSpec, StartSpec)> {
    let o = ObjectSpec::new(
        ObjectKind::Sphere,
        0.0254,
        None,
        0.19e-3,
        RotationMode::Fixed,
    )?;
    let s = StartSpec::new(&o, 0.305, 0.2795, 0.0)?;
    Ok((o, s))
}

/// Run `bench sim`.
pub fn run(a: &SimArgs) -> Result<()> {
    let wind = VortexConfig::thesis_vane5().build()?;
    let (object, start) = test1()?;
    let model = FlightModel {
        run: RunConfig {
            integrator: Integrator::Rk4 { dt: 0.0035 },
            t_max_s: 3.0,
            sample: SampleMode::EveryStep,
            ..RunConfig::default()
        },
        ..FlightModel::default()
    };
    let t_build = Instant::now();
    let flight = Flight::new(object, wind.as_ref(), &model)?;
    let build_s = t_build.elapsed().as_secs_f64();
    let mut best = f64::INFINITY;
    let mut steps = 0;
    let mut t_end = 0.0;
    for _ in 0..a.repeats.max(1) {
        let t0 = Instant::now();
        let o = flight.fly(&start, 0, &mut |s| {
            black_box(s);
        })?;
        best = best.min(t0.elapsed().as_secs_f64());
        steps = o.steps;
        t_end = o.end.t_s();
    }
    outln!("sim: Test-1 sphere (25.4 mm, 0.19 g, r0 305 mm, h0 279.5 mm), thesis vortex vane 5, rk4 dt 0.0035 s")?;
    outln!(
        "  one flight to ground impact at t = {t_end:.4} s ({steps} steps): {:.1} us (best of {}; target <= 30 us); one-off setup {:.1} ms",
        best * 1e6,
        a.repeats.max(1),
        build_s * 1e3
    )?;

    let turbulent = FlightModel {
        turbulence: Some(TurbulenceSpec {
            intensity_inside: DEFAULT_TURBULENCE[0],
            intensity_outside: DEFAULT_TURBULENCE[1],
            time_scale_inside_s: DEFAULT_TURBULENCE_TIME_S[0],
            time_scale_outside_s: DEFAULT_TURBULENCE_TIME_S[1],
        }),
        run: RunConfig {
            integrator: Integrator::Rk4 { dt: 0.0035 },
            t_max_s: 1.5,
            sample: SampleMode::Rate(30.0),
            ..RunConfig::default()
        },
        ..FlightModel::default()
    };
    let flight = Flight::new(object, wind.as_ref(), &turbulent)?;
    let times: Vec<f64> = (0..=45).map(|k| f64::from(k) / 30.0).collect();
    let t0 = Instant::now();
    let summary =
        flight.run_ensemble(&start, a.members, 7, &times, &debristrack::sim::no_progress)?;
    let secs = t0.elapsed().as_secs_f64();
    outln!(
        "  turbulent ensemble of {} members (rk4 dt 0.0035 s, intensity {}/{} inside/outside rc, {} threads): {:.2} s (target <= 1.5 s on 2 cores); {} failed",
        summary.members + summary.failed,
        DEFAULT_TURBULENCE[0],
        DEFAULT_TURBULENCE[1],
        rayon::current_num_threads(),
        secs,
        summary.failed
    )?;
    outln!(
        "  peak RSS of this process: {} (target <= 50 MB)",
        peak_rss_mb().map_or("n/a".into(), |m| format!("{m:.1} MB"))
    )?;
    Ok(())
}
