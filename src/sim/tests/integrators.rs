//! Accuracy and measured convergence orders of the three integrators.

use super::fixtures::*;
use crate::sim::{simulate, Integrator, Outcome, RunConfig, SampleMode, State};
use crate::Vec3;
use approx::assert_abs_diff_eq;
use nalgebra::{Unit, UnitQuaternion};

fn run<D: crate::sim::Dynamics>(d: &D, s0: State, integrator: Integrator, t_max_s: f64) -> Outcome {
    let cfg = RunConfig {
        integrator,
        t_max_s,
        sample: SampleMode::EveryStep,
        ..RunConfig::default()
    };
    simulate(d, s0, 0.0, &cfg, &mut |_| {}).unwrap()
}

fn adaptive(rtol: f64) -> Integrator {
    Integrator::Adaptive {
        rtol,
        atol: rtol * 1e-3,
        dt_initial: 1e-3,
        dt_max: 0.05,
    }
}

/// Least-squares slope of log(err) against log(x).
fn slope(x: &[f64], err: &[f64]) -> f64 {
    let lx: Vec<f64> = x.iter().map(|v| v.ln()).collect();
    let ly: Vec<f64> = err.iter().map(|v| v.ln()).collect();
    let n = lx.len() as f64;
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let sxy: f64 = lx.iter().zip(&ly).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = lx.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

#[test]
fn linear_drag_matches_closed_form() {
    let d = LinearDrag {
        k: 1.3,
        floor: false,
    };
    let s0 = State::at_rest(Vec3::new(0.0, 0.0, 5.0));
    let t = 0.8;
    let (z, vz) = linear_drag_fall(1.3, 5.0, t);
    for (integ, tol) in [
        (Integrator::thesis(), 2e-2),
        (Integrator::rk4(), 1e-10),
        (adaptive(1e-9), 1e-8),
    ] {
        let end = run(&d, s0, integ, t).end;
        assert_eq!(end.t_s(), t);
        let s = end.state();
        assert_abs_diff_eq!(s.position_m[2], z, epsilon = tol);
        assert_abs_diff_eq!(s.velocity_mps[2], vz, epsilon = tol);
    }
}

#[test]
fn quadratic_drag_reaches_terminal_velocity() {
    let k = 0.2;
    let d = QuadDrag { k };
    let vt = (G / k).sqrt();
    let s0 = State::at_rest(Vec3::new(0.0, 0.0, 0.0));
    for t in [0.3, 1.0, 8.0] {
        // v(t) = -vt tanh(g t / vt), z(t) = -(vt²/g) ln cosh(g t / vt)
        let vz = -vt * (G * t / vt).tanh();
        let z = -(vt * vt / G) * (G * t / vt).cosh().ln();
        for (integ, tol) in [(Integrator::rk4(), 1e-9), (adaptive(1e-10), 1e-7)] {
            let s = run(&d, s0, integ, t).end.state();
            assert_abs_diff_eq!(s.velocity_mps[2], vz, epsilon = tol);
            assert_abs_diff_eq!(s.position_m[2], z, epsilon = tol * 10.0);
        }
    }
    let s = run(&d, s0, Integrator::rk4(), 8.0).end.state();
    assert_abs_diff_eq!(s.velocity_mps[2], -vt, epsilon = 1e-6 * vt);
}

/// Position error after one period of the circular orbit.
fn orbit_error(integ: Integrator) -> (f64, Outcome) {
    let omega = 2.0 * std::f64::consts::PI;
    let d = Oscillator { omega };
    let s0 = orbit_start(omega);
    let out = run(&d, s0, integ, 1.0);
    ((out.end.state().position_m - s0.position_m).norm(), out)
}

pub(crate) fn measured_orders() -> (f64, f64, f64) {
    let dts = [1.0 / 200.0, 1.0 / 400.0, 1.0 / 800.0, 1.0 / 1600.0];
    let thesis: Vec<f64> = dts
        .iter()
        .map(|&dt| orbit_error(Integrator::Thesis { dt }).0)
        .collect();
    let dts4 = [1.0 / 25.0, 1.0 / 50.0, 1.0 / 100.0, 1.0 / 200.0];
    let rk4: Vec<f64> = dts4
        .iter()
        .map(|&dt| orbit_error(Integrator::Rk4 { dt }).0)
        .collect();
    let tols = [1e-5, 1e-6, 1e-7, 1e-8, 1e-9];
    let ad: Vec<f64> = tols.iter().map(|&r| orbit_error(adaptive(r)).0).collect();
    (slope(&dts, &thesis), slope(&dts4, &rk4), slope(&tols, &ad))
}

#[test]
fn convergence_orders_are_as_designed() {
    let (thesis, rk4, adaptive_tol) = measured_orders();
    eprintln!("measured orders: thesis {thesis:.3}, rk4 {rk4:.3}, adaptive error vs rtol {adaptive_tol:.3}");
    assert!((0.9..1.1).contains(&thesis), "thesis order {thesis}");
    assert!((3.8..4.2).contains(&rk4), "rk4 order {rk4}");
    assert!(
        (0.7..1.3).contains(&adaptive_tol),
        "adaptive slope {adaptive_tol}"
    );
}

#[test]
fn adaptive_error_falls_with_tolerance_and_counts_rejections() {
    let mut last = f64::INFINITY;
    for r in [1e-4, 1e-6, 1e-8, 1e-10] {
        let (e, out) = orbit_error(adaptive(r));
        assert!(e < last, "rtol {r}: error {e} not below {last}");
        assert!(e < 100.0 * r, "rtol {r}: error {e}");
        last = e;
        assert!(out.steps > 0);
    }
    // A first trial step far too long must be rejected and retried.
    let (e, out) = orbit_error(Integrator::Adaptive {
        rtol: 1e-8,
        atol: 1e-11,
        dt_initial: 0.5,
        dt_max: 0.5,
    });
    assert!(out.rejected_steps > 0, "{out:?}");
    assert!(e < 1e-6);
}

#[test]
fn constant_spin_matches_analytic_rotation() {
    let w = Vec3::new(0.3, -1.2, 2.0);
    let q0 = UnitQuaternion::from_axis_angle(&Unit::new_normalize(Vec3::new(1.0, 1.0, 0.0)), 0.4);
    let s0 = State {
        attitude: q0,
        omega_body_radps: w,
        ..State::at_rest(Vec3::zeros())
    };
    let d = Spin {
        alpha_body: Vec3::zeros(),
        rotates: true,
    };
    let t = 2.0;
    let exact = q0 * UnitQuaternion::from_scaled_axis(w * t);
    for (integ, tol) in [
        (Integrator::thesis(), 1e-12),
        (Integrator::rk4(), 1e-9),
        (adaptive(1e-9), 1e-7),
    ] {
        let s = run(&d, s0, integ, t).end.state();
        let err = s.attitude.angle_to(&exact);
        assert!(err < tol, "{}: angle error {err}", integ.name());
        assert_abs_diff_eq!(s.attitude.quaternion().norm(), 1.0, epsilon = 1e-14);
    }
}

#[test]
fn spin_up_about_a_fixed_axis_and_fixed_attitude_when_not_rotating() {
    let axis = Unit::new_normalize(Vec3::new(0.0, 0.6, 0.8));
    let (w0, alpha) = (1.5, -0.7);
    let s0 = State {
        omega_body_radps: Vec3::new(0.0, 0.6 * w0, 0.8 * w0),
        ..State::at_rest(Vec3::zeros())
    };
    let d = Spin {
        alpha_body: Vec3::new(0.0, 0.6 * alpha, 0.8 * alpha),
        rotates: true,
    };
    let t = 1.3;
    let exact = UnitQuaternion::from_axis_angle(&axis, w0 * t + 0.5 * alpha * t * t);
    for (integ, tol) in [(Integrator::thesis(), 1e-12), (Integrator::rk4(), 1e-10)] {
        let s = run(&d, s0, integ, t).end.state();
        assert!(s.attitude.angle_to(&exact) < tol, "{}", integ.name());
        assert_abs_diff_eq!(
            s.omega_body_radps[2],
            0.8 * (w0 + alpha * t),
            epsilon = 1e-12
        );
    }
    let held = Spin {
        alpha_body: Vec3::new(1.0, 2.0, 3.0),
        rotates: false,
    };
    for integ in [
        Integrator::thesis(),
        Integrator::rk4(),
        Integrator::adaptive(),
    ] {
        let s = run(&held, s0, integ, t).end.state();
        assert_eq!(s.attitude, UnitQuaternion::identity());
        assert_eq!(s.omega_body_radps, s0.omega_body_radps);
    }
}

#[test]
fn names_and_descriptions() {
    for name in Integrator::NAMES {
        let i = Integrator::from_name(name).unwrap();
        assert_eq!(i.name(), name);
        assert!(i.describe().starts_with(name));
        assert!(i.validate().is_ok());
    }
    assert!(Integrator::from_name("euler").is_none());
    assert_eq!(Integrator::default().name(), "adaptive");
    assert!(Integrator::thesis().describe().contains("0.0035"));
}
