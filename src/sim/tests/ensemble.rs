//! Ensembles: determinism, quantiles of a known distribution, fill-forward
//! after landing, failures and coverage.

use super::fixtures::{fly_member, SwirlSphere};
use crate::rng::Rng;
use crate::sim::ensemble::{EnsembleOptions, MemberFailure};
use crate::sim::quantiles::{HistogramRange, QUANTILE_LEVELS};
use crate::sim::{
    member_seed, run_ensemble, run_ensemble_with, Accel, Dynamics, EnsembleSummary, Integrator,
    RunConfig, SampleMode, SimError, State, TurbulenceSpec, TurbulentWind,
};
use crate::Vec3;
use approx::assert_abs_diff_eq;

fn grid(n: usize, dt: f64) -> Vec<f64> {
    (0..n).map(|k| k as f64 * dt).collect()
}

/// The swirl sphere with a turbulent perturbation of its wind.
struct TurbulentSphere<'a> {
    base: SwirlSphere,
    turb: &'a TurbulentWind,
}

impl Dynamics for TurbulentSphere<'_> {
    fn accelerations(&self, t: f64, s: &State) -> Accel {
        let x = s.position_m;
        let mut w = self.base.wind(x);
        let r = x[0].hypot(x[1]);
        let p = self.turb.perturbation_mps(t, r / self.base.rc_m, w.norm());
        for c in 0..3 {
            w[c] += p[c];
        }
        let v = s.velocity_mps;
        let u: Vec3 = Vec3::new(w[0] - v[0], w[1] - v[1], w[2] - v[2]);
        let k = self.base.k * u.norm();
        Accel::linear(Vec3::new(k * u[0], k * u[1], k * u[2] - super::fixtures::G))
    }
    fn ground_clearance(&self, s: &State) -> f64 {
        self.base.ground_clearance(s)
    }
    fn rotates(&self) -> bool {
        false
    }
}

fn turbulent_member(
    _i: usize,
    seed: u64,
    push: &mut dyn FnMut(f64, [f64; 3]),
) -> Result<(), SimError> {
    let spec = TurbulenceSpec {
        intensity_inside: 0.3,
        intensity_outside: 0.15,
        time_scale_inside_s: 0.02,
        time_scale_outside_s: 0.05,
    };
    let t_max = 1.0;
    let turb = TurbulentWind::new(&spec, 0.0, t_max, seed)?;
    let d = TurbulentSphere {
        base: SwirlSphere::lab(),
        turb: &turb,
    };
    let cfg = RunConfig {
        integrator: Integrator::Adaptive {
            rtol: 1e-6,
            atol: 1e-9,
            dt_initial: 1e-3,
            dt_max: turb.tick_s(),
        },
        t_max_s: t_max,
        sample: SampleMode::Rate(30.0),
        ..RunConfig::default()
    };
    fly_member(&d, Vec3::new(0.305, 0.0, 0.2795), &cfg, push)
}

#[test]
fn results_do_not_depend_on_thread_count() {
    let times = grid(31, 1.0 / 30.0);
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                run_ensemble(
                    120,
                    2012,
                    &times,
                    turbulent_member,
                    &crate::sim::no_progress,
                )
            })
            .unwrap()
    };
    let one = run(1);
    let two = run(2);
    assert_eq!(one, two);
    assert_eq!(one.members, 120);
    assert_eq!(one.failed, 0);
    // Turbulence spreads the members; all start at the same point.
    assert_eq!(one.quantiles[0][0][0], one.quantiles[0][0][4]);
    assert_abs_diff_eq!(
        one.quantiles[0][0][2],
        (0.305f64).hypot(0.2795),
        epsilon = 1e-12
    );
    let last = one.quantiles.len() - 1;
    assert!(
        one.max[last][1] - one.min[last][1] > 1e-3,
        "{:?}",
        one.quantiles[last]
    );
    assert!(one.landed[last] > 0, "{:?}", one.landed);
    assert_ne!(member_seed(2012, 0), member_seed(2012, 1));
    assert_ne!(member_seed(2012, 0), member_seed(2013, 0));
}

#[test]
fn quantiles_of_a_normal_population() {
    let (mu, sigma, n) = (1.0, 0.1, 20_000);
    let times = grid(3, 0.1);
    let s = run_ensemble(
        n,
        5,
        &times,
        |_, seed, push| {
            let mut r = Rng::seed_from(seed);
            let v = mu + sigma * r.normal();
            for &t in &times {
                push(t, [v, 2.0 * mu, 1.0 + t]);
            }
            Ok(())
        },
        &crate::sim::no_progress,
    )
    .unwrap();
    let z: [f64; 5] = [-1.644_853_6, -0.674_489_8, 0.0, 0.674_489_8, 1.644_853_6];
    for (k, &t) in times.iter().enumerate() {
        for j in 0..5 {
            let p = QUANTILE_LEVELS[j];
            let pdf = (-0.5 * z[j] * z[j]).exp() / (2.0 * std::f64::consts::PI).sqrt();
            let se = sigma * (p * (1.0 - p) / n as f64).sqrt() / pdf;
            let tol = 4.0 * se + s.resolution[0];
            assert_abs_diff_eq!(s.quantiles[k][0][j], mu + sigma * z[j], epsilon = tol);
            assert_eq!(s.quantiles[k][1][j], 2.0 * mu);
            assert_eq!(s.quantiles[k][2][j], 1.0 + t);
        }
        assert_abs_diff_eq!(s.mean[k][0], mu, epsilon = 4.0 * sigma / (n as f64).sqrt());
        assert_abs_diff_eq!(s.mean[k][1], 2.0 * mu, epsilon = 1e-9);
        assert_eq!(s.landed[k], 0);
    }
    assert_eq!(s.members, n);
    assert_abs_diff_eq!(s.resolution[0], 5e-4, epsilon = 1e-15);
}

#[test]
fn landed_members_hold_their_impact_point() {
    let times = grid(21, 0.05);
    let t_land = |i: usize| 0.1 + 0.8 * (i % 7) as f64 / 6.0 + 0.01;
    let n = 70;
    let s = run_ensemble(
        n,
        1,
        &times,
        |i, _, push| {
            let tl = t_land(i);
            for &t in times.iter().take_while(|&&t| t < tl) {
                push(t, [0.5, 0.2, 1.0 - t]);
            }
            push(tl, [0.6, 0.3, 0.0]);
            Ok(())
        },
        &crate::sim::no_progress,
    )
    .unwrap();
    for (k, &t) in times.iter().enumerate() {
        let expect = (0..n).filter(|&i| t_land(i) < t).count();
        assert_eq!(s.landed[k], expect, "t = {t}");
        if expect == n {
            assert_eq!(s.quantiles[k][2], [0.0; 5]);
            assert_eq!(s.quantiles[k][0], [0.6; 5]);
        }
        if expect > 0 {
            assert_eq!(s.min[k][2], 0.0);
        }
    }
    assert_eq!(s.landed[0], 0);
    assert_eq!(*s.landed.last().unwrap(), n);
}

#[test]
fn off_grid_samples_are_interpolated_onto_the_grid() {
    let times = grid(11, 0.1);
    let s = run_ensemble(
        8,
        3,
        &times,
        |_, _, push| {
            let mut t = -0.013;
            while t < 1.2 {
                push(t, [2.0 * t + 1.0, 0.5, 3.0 * t + 0.1]);
                t += 0.0371;
            }
            Ok(())
        },
        &crate::sim::no_progress,
    )
    .unwrap();
    for (k, &t) in times.iter().enumerate() {
        assert_abs_diff_eq!(s.quantiles[k][0][2], 2.0 * t + 1.0, epsilon = 1e-12);
        assert_abs_diff_eq!(s.mean[k][2], 3.0 * t + 0.1, epsilon = 1e-9);
        assert_eq!(s.landed[k], 0);
    }
}

#[test]
fn failed_members_are_counted_not_fatal() {
    let times = grid(5, 0.1);
    let s = run_ensemble(
        40,
        9,
        &times,
        |i, _, push| {
            match i % 4 {
                0 => {
                    return Err(SimError::StartBelowFloor {
                        clearance_m: -(i as f64),
                    })
                }
                1 if i == 5 => {
                    push(0.0, [1.0; 3]);
                    push(-0.1, [1.0; 3]); // decreasing
                }
                1 if i == 9 => push(0.05, [1.0; 3]), // starts after the grid
                _ => times.iter().for_each(|&t| push(t, [1.0; 3])),
            }
            Ok(())
        },
        &crate::sim::no_progress,
    )
    .unwrap();
    assert_eq!(s.failed, 12);
    assert_eq!(s.members, 28);
    let Some(MemberFailure { index, error, .. }) = &s.first_error else {
        panic!("no error kept")
    };
    assert_eq!(*index, 0);
    assert_eq!(*error, SimError::StartBelowFloor { clearance_m: -0.0 });

    let all = run_ensemble(
        6,
        9,
        &times,
        |i, _, _| {
            Err(SimError::StartBelowFloor {
                clearance_m: -(i as f64),
            })
        },
        &crate::sim::no_progress,
    );
    match all {
        Err(SimError::AllMembersFailed { n, index, first }) => {
            assert_eq!((n, index), (6, 0));
            assert_eq!(*first, SimError::StartBelowFloor { clearance_m: -0.0 });
        }
        other => panic!("{other:?}"),
    }
    let none = run_ensemble(3, 0, &times, |_, _, _| Ok(()), &crate::sim::no_progress).unwrap_err();
    assert!(none.to_string().contains("no samples"), "{none}");
}

#[test]
fn bad_ensemble_settings_are_rejected() {
    let ok = |_: usize, _: u64, _: &mut dyn FnMut(f64, [f64; 3])| Ok(());
    assert!(matches!(
        run_ensemble(0, 0, &[0.0], ok, &crate::sim::no_progress),
        Err(SimError::Config { .. })
    ));
    assert!(matches!(
        run_ensemble(1, 0, &[], ok, &crate::sim::no_progress),
        Err(SimError::Config { .. })
    ));
    assert!(matches!(
        run_ensemble(1, 0, &[0.0, 0.0], ok, &crate::sim::no_progress),
        Err(SimError::Config { .. })
    ));
    assert!(matches!(
        run_ensemble(1, 0, &[0.0, f64::NAN], ok, &crate::sim::no_progress),
        Err(SimError::Config { .. })
    ));
    let bad = EnsembleOptions {
        ranges: [HistogramRange {
            lo: 1.0,
            hi: 0.0,
            bins: 10,
        }; 3],
    };
    assert!(matches!(
        run_ensemble_with(&bad, 1, 0, &[0.0], ok, &crate::sim::no_progress),
        Err(SimError::Config { .. })
    ));
    let huge = EnsembleOptions {
        ranges: [HistogramRange {
            lo: 0.0,
            hi: 1.0,
            bins: 1_000_000,
        }; 3],
    };
    assert!(matches!(
        run_ensemble_with(&huge, 1, 0, &grid(200, 0.1), ok, &crate::sim::no_progress),
        Err(SimError::Config { .. })
    ));
}

#[test]
fn memory_per_worker_is_small() {
    let bytes = EnsembleOptions::default().accumulator_bytes(40);
    assert_eq!(bytes, 40 * 3 * 6002 * 4);
    // Two workers on this machine: under 6 MB whatever the member count.
    assert!(2 * bytes < 6_000_000);
}

#[test]
fn coverage_counts_points_inside_the_band() {
    let band = |lo: f64, hi: f64| {
        let q = [lo, 0.0, 0.0, 0.0, hi];
        [q, q, q]
    };
    let s = EnsembleSummary {
        times: vec![0.0, 1.0],
        quantiles: vec![band(0.0, 1.0), band(1.0, 2.0)],
        mean: vec![[0.0; 3]; 2],
        min: vec![[0.0; 3]; 2],
        max: vec![[0.0; 3]; 2],
        landed: vec![0; 2],
        members: 1,
        failed: 0,
        first_error: None,
        resolution: [5e-4; 3],
    };
    let pts = [
        (0.5, 1.0),
        (0.5, 0.4),
        (0.5, 1.6),
        (1.0, 2.0),
        (2.0, 1.0),
        (0.0, f64::NAN),
    ];
    assert_abs_diff_eq!(s.coverage(0, &pts), 0.5, epsilon = 1e-15);
    assert_abs_diff_eq!(s.coverage(2, &pts[..1]), 1.0, epsilon = 1e-15);
    assert!(s.coverage(3, &pts).is_nan());
    assert!(s.coverage(0, &[(5.0, 1.0)]).is_nan());
}

#[test]
fn a_member_that_ends_at_its_start_is_held_at_its_last_state() {
    let times = grid(3, 0.1);
    let s = run_ensemble(
        4,
        1,
        &times,
        |_, _, push| {
            push(0.0, [1.0; 3]);
            push(0.0, [2.0; 3]);
            Ok(())
        },
        &crate::sim::no_progress,
    )
    .unwrap();
    assert_eq!((s.members, s.failed), (4, 0));
    for k in 0..times.len() {
        assert_abs_diff_eq!(s.mean[k][0], 2.0, epsilon = 1e-12);
    }
}
