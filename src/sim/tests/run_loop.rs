//! The run loop: ground impact, sampling, divergence and configuration errors.

use super::fixtures::*;
use crate::sim::{
    simulate, End, Integrator, RunConfig, Sample, SampleKind, SampleMode, SimError, State,
};
use crate::Vec3;
use approx::assert_abs_diff_eq;

fn collect<D: crate::sim::Dynamics>(
    d: &D,
    s0: State,
    cfg: &RunConfig,
) -> Result<(Vec<Sample>, crate::sim::Outcome), SimError> {
    let mut v = Vec::new();
    let out = simulate(d, s0, 0.0, cfg, &mut |s| v.push(*s))?;
    Ok((v, out))
}

fn cfg(integrator: Integrator, sample: SampleMode) -> RunConfig {
    RunConfig {
        integrator,
        t_max_s: 5.0,
        sample,
        ..RunConfig::default()
    }
}

#[test]
fn free_fall_impact_time_is_located_exactly() {
    let h = 1.2;
    let exact = (2.0 * h / G).sqrt();
    let frac = (exact / 0.0035).fract();
    assert!(
        (0.1..0.9).contains(&frac),
        "dt must not divide the impact time"
    );
    let d = LinearDrag {
        k: 0.0,
        floor: true,
    };
    for integ in [
        Integrator::thesis(),
        Integrator::rk4(),
        Integrator::adaptive(),
    ] {
        for mode in [SampleMode::EveryStep, SampleMode::Rate(30.0)] {
            let (samples, out) = collect(
                &d,
                State::at_rest(Vec3::new(0.1, 0.2, h)),
                &cfg(integ, mode),
            )
            .unwrap();
            let End::Ground { t_s, state } = out.end else {
                panic!("{} did not land: {:?}", integ.name(), out.end)
            };
            eprintln!(
                "{} {mode:?}: impact error {:.2e} s, clearance {:.2e} m",
                integ.name(),
                t_s - exact,
                state.position_m[2]
            );
            assert!(
                (t_s - exact).abs() < 1e-9,
                "{}: {t_s} vs {exact}",
                integ.name()
            );
            assert!(state.position_m[2].abs() < 1e-9);
            let last = samples.last().unwrap();
            assert_eq!(last.kind, SampleKind::Impact);
            assert_eq!(last.t_s, t_s);
            assert!(samples[..samples.len() - 1]
                .iter()
                .all(|s| s.kind != SampleKind::Impact));
            assert!(samples.windows(2).all(|w| w[0].t_s < w[1].t_s));
            assert!(samples.iter().all(|s| s.state.position_m[2] >= -1e-9));
            assert_eq!(out.samples, samples.len());
        }
    }
}

#[test]
fn drag_impact_matches_the_closed_form_root() {
    let (k, h) = (0.8, 1.5);
    // Newton on z(t) = 0 of the closed form.
    let mut t = (2.0 * h / G).sqrt();
    for _ in 0..50 {
        let (z, vz) = linear_drag_fall(k, h, t);
        t -= z / vz;
    }
    let d = LinearDrag { k, floor: true };
    let (_, out) = collect(
        &d,
        State::at_rest(Vec3::new(0.0, 0.0, h)),
        &cfg(Integrator::rk4(), SampleMode::EveryStep),
    )
    .unwrap();
    assert!(
        (out.end.t_s() - t).abs() < 1e-10,
        "{} vs {t}",
        out.end.t_s()
    );
    assert!(out.end.landed());
}

#[test]
fn rate_samples_fall_on_exact_frame_times_and_interpolate_well() {
    let (k, h) = (1.1, 2.0);
    let d = LinearDrag { k, floor: true };
    for (integ, tol) in [
        (Integrator::rk4(), 1e-9),
        (Integrator::adaptive(), 1e-6),
        (Integrator::thesis(), 2e-2),
    ] {
        let (samples, out) = collect(
            &d,
            State::at_rest(Vec3::new(0.0, 0.0, h)),
            &cfg(integ, SampleMode::Rate(30.0)),
        )
        .unwrap();
        let n = samples.len() - 1;
        assert!(n > 10);
        for (kk, s) in samples[..n].iter().enumerate() {
            assert_eq!(s.kind, SampleKind::Rate);
            assert_eq!(s.t_s, kk as f64 / 30.0, "sample {kk} of {}", integ.name());
            let (z, vz) = linear_drag_fall(k, h, s.t_s);
            assert_abs_diff_eq!(s.state.position_m[2], z, epsilon = tol);
            assert_abs_diff_eq!(s.state.velocity_mps[2], vz, epsilon = tol * 10.0);
        }
        assert!(samples[n - 1].t_s < out.end.t_s());
        assert!(out.end.t_s() - samples[n - 1].t_s <= 1.0 / 30.0);
    }
}

#[test]
fn time_limit_ends_exactly_and_includes_the_last_frame() {
    let omega = 3.0;
    let d = Oscillator { omega };
    for integ in [
        Integrator::thesis(),
        Integrator::rk4(),
        Integrator::adaptive(),
    ] {
        let c = RunConfig {
            integrator: integ,
            t_max_s: 1.0,
            sample: SampleMode::Rate(30.0),
            ..RunConfig::default()
        };
        let (samples, out) = collect(&d, orbit_start(omega), &c).unwrap();
        assert!(matches!(out.end, End::TimeLimit { t_s, .. } if t_s == 1.0));
        assert_eq!(samples.len(), 31, "{}", integ.name());
        assert_eq!(samples[30].t_s, 1.0);
        let c = RunConfig {
            t_max_s: 0.37,
            sample: SampleMode::EveryStep,
            ..c
        };
        let (samples, out) = collect(&d, orbit_start(omega), &c).unwrap();
        assert_eq!(out.end.t_s(), 0.37);
        assert_eq!(samples.last().unwrap().t_s, 0.37);
        assert_eq!(samples.len(), out.steps + 1);
    }
}

#[test]
fn nan_acceleration_stops_with_the_time() {
    let d = NanAfter { t_nan: 0.1 };
    for integ in [
        Integrator::thesis(),
        Integrator::rk4(),
        Integrator::adaptive(),
    ] {
        let e = collect(
            &d,
            State::at_rest(Vec3::new(0.0, 0.0, 2.0)),
            &cfg(integ, SampleMode::EveryStep),
        )
        .unwrap_err();
        let SimError::Diverged {
            t_s,
            ref what,
            ref state,
        } = e
        else {
            panic!("{e:?}")
        };
        assert!((0.1..0.12).contains(&t_s), "{}: {t_s}", integ.name());
        assert!(what.contains("non-finite acceleration"), "{what}");
        assert!(state.contains("x = ["), "{state}");
        assert!(e.to_string().contains(&format!("t = {t_s} s")), "{e}");
    }
}

#[test]
fn runaway_speed_is_divergence() {
    let d = Kick { a: 1e5, t_on: 0.0 };
    let e = collect(
        &d,
        State::at_rest(Vec3::zeros()),
        &cfg(Integrator::rk4(), SampleMode::EveryStep),
    )
    .unwrap_err();
    match e {
        SimError::Diverged { t_s, what, .. } => {
            assert!(what.contains("speed"), "{what}");
            assert!((0.01..0.0135).contains(&t_s), "{t_s}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn adaptive_step_floor_is_an_error() {
    let d = Kick {
        a: 1e12,
        t_on: 0.05,
    };
    let e = collect(
        &d,
        State::at_rest(Vec3::zeros()),
        &cfg(Integrator::adaptive(), SampleMode::EveryStep),
    )
    .unwrap_err();
    match e {
        SimError::StepTooSmall {
            t_s,
            dt_s,
            min_dt_s,
        } => {
            assert!((t_s - 0.05).abs() < 1e-6, "{t_s}");
            assert!(dt_s < min_dt_s);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn start_below_floor_is_an_error() {
    let d = LinearDrag {
        k: 0.0,
        floor: true,
    };
    let e = collect(
        &d,
        State::at_rest(Vec3::new(0.0, 0.0, -0.01)),
        &RunConfig::default(),
    )
    .unwrap_err();
    assert_eq!(e, SimError::StartBelowFloor { clearance_m: -0.01 });
    // Exactly on the floor and falling lands at once, at t0.
    let (samples, out) = collect(&d, State::at_rest(Vec3::zeros()), &RunConfig::default()).unwrap();
    assert_eq!(out.end.t_s(), 0.0);
    assert_eq!(samples.last().unwrap().kind, SampleKind::Impact);
}

#[test]
fn bad_configurations_are_rejected_up_front() {
    let ok = RunConfig::default();
    assert!(ok.validate().is_ok());
    let ad = |rtol, atol, dt_initial, dt_max| Integrator::Adaptive {
        rtol,
        atol,
        dt_initial,
        dt_max,
    };
    let bad_integrators = [
        Integrator::Thesis { dt: 0.0 },
        Integrator::Thesis { dt: -0.0035 },
        Integrator::Thesis { dt: f64::NAN },
        Integrator::Rk4 { dt: 2.0 },
        Integrator::Rk4 { dt: f64::INFINITY },
        ad(0.0, 1e-9, 1e-3, 0.01),
        ad(f64::NAN, 1e-9, 1e-3, 0.01),
        ad(1e-6, -1.0, 1e-3, 0.01),
        ad(1e-6, 1e-9, 0.1, 0.01),
        ad(1e-6, 1e-9, 1e-3, 5.0),
        ad(1e-6, 1e-9, 0.0, 0.01),
    ];
    let d = LinearDrag {
        k: 0.0,
        floor: true,
    };
    let s0 = State::at_rest(Vec3::new(0.0, 0.0, 1.0));
    for integrator in bad_integrators {
        let c = RunConfig { integrator, ..ok };
        assert!(
            matches!(c.validate(), Err(SimError::Config { .. })),
            "{integrator:?}"
        );
        assert!(matches!(collect(&d, s0, &c), Err(SimError::Config { .. })));
    }
    for t_max_s in [0.0, -1.0, f64::NAN, 1e9] {
        let c = RunConfig { t_max_s, ..ok };
        assert!(
            matches!(c.validate(), Err(SimError::Config { .. })),
            "{t_max_s}"
        );
    }
    for hz in [0.0, -30.0, f64::NAN, f64::INFINITY] {
        let c = RunConfig {
            sample: SampleMode::Rate(hz),
            ..ok
        };
        let e = c.validate().unwrap_err();
        assert!(e.to_string().contains("sample rate"), "{e}");
    }
    let e = simulate(&d, s0, f64::NAN, &ok, &mut |_| {}).unwrap_err();
    assert!(matches!(e, SimError::Config { what, .. } if what.contains("t0")));
    let mut nan = s0;
    nan.velocity_mps[1] = f64::NAN;
    assert!(matches!(
        simulate(&d, nan, 0.0, &ok, &mut |_| {}),
        Err(SimError::Config { .. })
    ));
    let mut zero_q = s0;
    zero_q.attitude =
        nalgebra::UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(0.0, 0.0, 0.0, 0.0));
    assert!(matches!(
        simulate(&d, zero_q, 0.0, &ok, &mut |_| {}),
        Err(SimError::Config { .. })
    ));
}

#[test]
fn nonzero_start_time_shifts_the_sample_grid() {
    let d = LinearDrag {
        k: 0.5,
        floor: true,
    };
    let c = cfg(Integrator::rk4(), SampleMode::Rate(30.0));
    let mut times = Vec::new();
    let out = simulate(
        &d,
        State::at_rest(Vec3::new(0.0, 0.0, 1.0)),
        2.5,
        &c,
        &mut |s| times.push(s.t_s),
    )
    .unwrap();
    assert_eq!(times[0], 2.5);
    assert_eq!(times[3], 2.5 + 3.0 / 30.0);
    let (_, ref_out) = collect(&d, State::at_rest(Vec3::new(0.0, 0.0, 1.0)), &c).unwrap();
    assert_abs_diff_eq!(out.end.t_s() - 2.5, ref_out.end.t_s(), epsilon = 1e-9);
}
