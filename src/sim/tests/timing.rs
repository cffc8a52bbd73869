//! Hand-run timings (no assertions on time): `cargo test --release -- --ignored --nocapture timing`.

use super::fixtures::{fly_member, SwirlSphere};
use crate::sim::{simulate, Accel, Dynamics, Integrator, RunConfig, SampleMode, State};
use crate::Vec3;
use std::hint::black_box;
use std::time::Instant;

/// Timing repeats; the best is reported.
const REPEATS: usize = 7;

/// A unit harmonic oscillator, no floor: the loop's own cost.
struct Trivial;

impl Dynamics for Trivial {
    fn accelerations(&self, _t: f64, s: &State) -> Accel {
        let x = s.position_m;
        Accel::linear(Vec3::new(-x[0], -x[1], -x[2]))
    }
    fn ground_clearance(&self, _s: &State) -> f64 {
        f64::INFINITY
    }
    fn rotates(&self) -> bool {
        false
    }
}

#[test]
#[ignore]
fn timing_loop_overhead_per_step() {
    for (integrator, sample) in [
        (Integrator::thesis(), SampleMode::EveryStep),
        (Integrator::rk4(), SampleMode::EveryStep),
        (Integrator::adaptive(), SampleMode::EveryStep),
        (Integrator::thesis(), SampleMode::Rate(30.0)),
        (Integrator::rk4(), SampleMode::Rate(30.0)),
        (Integrator::adaptive(), SampleMode::Rate(30.0)),
    ] {
        let cfg = RunConfig {
            integrator,
            t_max_s: 500.0,
            sample,
            ..RunConfig::default()
        };
        // Best of several runs: the machine is shared.
        let mut dt = f64::INFINITY;
        let mut out = None;
        for _ in 0..REPEATS {
            let mut n = 0usize;
            let t = Instant::now();
            let o = simulate(
                black_box(&Trivial),
                State::at_rest(Vec3::new(1.0, 0.0, 0.0)),
                0.0,
                &cfg,
                &mut |s| n += black_box(s).kind as usize,
            )
            .unwrap();
            dt = dt.min(t.elapsed().as_secs_f64());
            out = Some(o);
        }
        let out = out.unwrap();
        eprintln!(
            "{:>8}: {} steps, {:.1} ns/step ({sample:?})",
            integrator.name(),
            out.steps,
            dt * 1e9 / out.steps as f64
        );
    }
}

#[test]
#[ignore]
fn timing_sphere_to_ground() {
    let d = SwirlSphere::lab();
    let s0 = State::at_rest(Vec3::new(0.305, 0.0, 0.2795));
    for integrator in [
        Integrator::thesis(),
        Integrator::rk4(),
        Integrator::adaptive(),
    ] {
        let cfg = RunConfig {
            integrator,
            t_max_s: 5.0,
            sample: SampleMode::Rate(30.0),
            ..RunConfig::default()
        };
        let reps = 5_000;
        let mut last = None;
        let mut dt = f64::INFINITY;
        for _ in 0..REPEATS {
            let t = Instant::now();
            for _ in 0..reps {
                let mut z = 0.0;
                last = Some(
                    simulate(black_box(&d), black_box(s0), 0.0, &cfg, &mut |s| {
                        z += s.state.position_m[2]
                    })
                    .unwrap(),
                );
                black_box(z);
            }
            dt = dt.min(t.elapsed().as_secs_f64() / reps as f64);
        }
        let out = last.unwrap();
        eprintln!(
            "{:>8}: sphere to ground at t = {:.4} s in {} steps ({} rejected), {:.2} us/trajectory",
            integrator.name(),
            out.end.t_s(),
            out.steps,
            out.rejected_steps,
            dt * 1e6
        );
    }
}

#[test]
#[ignore]
fn timing_ensemble_10k_members_40_times() {
    use crate::sim::run_ensemble;
    let times: Vec<f64> = (0..40).map(|k| k as f64 / 30.0).collect();
    let d = SwirlSphere::lab();
    let cfg = RunConfig {
        integrator: Integrator::adaptive(),
        t_max_s: 1.5,
        sample: SampleMode::Rate(30.0),
        ..RunConfig::default()
    };
    let t = Instant::now();
    let s = run_ensemble(
        10_000,
        1,
        &times,
        |i, _, push| {
            let z0 = 0.2 + 0.5 * (i % 100) as f64 / 100.0;
            fly_member(&d, Vec3::new(0.305, 0.0, z0), &cfg, push)
        },
        false,
    )
    .unwrap();
    eprintln!(
        "ensemble 10,000 x 40 times: {:.3} s, landed at end {}, accumulator {} bytes",
        t.elapsed().as_secs_f64(),
        s.landed[39],
        crate::sim::EnsembleOptions::default().accumulator_bytes(times.len())
    );
}
