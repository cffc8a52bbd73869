//! Ornstein-Uhlenbeck statistics and the precomputed turbulence path.

use crate::sim::turbulence::{TurbulenceProcess, TurbulenceSpec, TurbulentWind, CORE_BLEND_WIDTH};
use crate::sim::SimError;
use crate::Vec3;
use approx::assert_abs_diff_eq;

/// Sample variance and lag-`lag` autocorrelation of each component.
fn stats(path: &[Vec3], lag: usize) -> ([f64; 3], [f64; 3]) {
    let n = path.len();
    let mut var = [0.0; 3];
    let mut acf = [0.0; 3];
    for c in 0..3 {
        let mean = path.iter().map(|u| u[c]).sum::<f64>() / n as f64;
        let v = path.iter().map(|u| (u[c] - mean).powi(2)).sum::<f64>() / n as f64;
        let cov = (0..n - lag)
            .map(|i| (path[i][c] - mean) * (path[i + lag][c] - mean))
            .sum::<f64>()
            / (n - lag) as f64;
        var[c] = v;
        acf[c] = cov / v;
    }
    (var, acf)
}

#[test]
fn ou_variance_and_autocorrelation_match_the_spec() {
    let (sigma, tau, dt) = (2.0, 0.05, 0.005);
    let mut p = TurbulenceProcess::new(sigma, tau, 12345).unwrap();
    let path: Vec<Vec3> = (0..400_000).map(|_| p.advance(dt)).collect();
    let lag = (tau / dt).round() as usize;
    let (var, acf) = stats(&path, lag);
    // ~20,000 independent time scales: variance to ~1 %, correlation to ~0.01.
    for c in 0..3 {
        assert_abs_diff_eq!(var[c], sigma * sigma, epsilon = 0.05 * sigma * sigma);
        assert_abs_diff_eq!(acf[c], (-1.0f64).exp(), epsilon = 0.03);
    }
    assert_eq!(p.sigma(), sigma);
    assert_eq!(p.time_scale_s(), tau);
    // A non-positive step changes nothing.
    let before = p.value();
    assert_eq!(p.advance(0.0), before);
    assert_eq!(p.advance(f64::NAN), before);
}

#[test]
fn same_seed_same_path_other_seed_other_path() {
    let spec = TurbulenceSpec {
        intensity_inside: 0.3,
        intensity_outside: 0.1,
        time_scale_inside_s: 0.02,
        time_scale_outside_s: 0.08,
    };
    let a = TurbulentWind::new(&spec, 0.0, 2.0, 7).unwrap();
    let b = TurbulentWind::new(&spec, 0.0, 2.0, 7).unwrap();
    let c = TurbulentWind::new(&spec, 0.0, 2.0, 8).unwrap();
    let ts: Vec<f64> = (0..500).map(|i| i as f64 * 0.00377).collect();
    assert!(ts.iter().all(|&t| a.unit(t, 0.5) == b.unit(t, 0.5)));
    assert!(ts.iter().all(|&t| a.unit(t, 3.0) == b.unit(t, 3.0)));
    assert!(ts.iter().any(|&t| a.unit(t, 0.5) != c.unit(t, 0.5)));
    assert_abs_diff_eq!(a.tick_s(), 0.002, epsilon = 1e-15);
    assert_eq!(a.ticks(), 1002);
}

#[test]
fn precomputed_paths_have_the_spec_statistics_and_blend_across_the_core() {
    let spec = TurbulenceSpec {
        intensity_inside: 0.25,
        intensity_outside: 0.05,
        time_scale_inside_s: 0.01,
        time_scale_outside_s: 0.04,
    };
    let w = TurbulentWind::new(&spec, 1.0, 400.0, 99).unwrap();
    let tick = w.tick_s();
    let n = w.ticks() - 2;
    let inside: Vec<Vec3> = (0..n)
        .map(|i| w.unit_inside(1.0 + i as f64 * tick))
        .collect();
    let (var, acf) = stats(&inside, 10);
    for c in 0..3 {
        assert_abs_diff_eq!(var[c], 1.0, epsilon = 0.04);
        assert_abs_diff_eq!(acf[c], (-1.0f64).exp(), epsilon = 0.03);
    }
    // Outside path: time scale 0.04 s = 40 ticks.
    let outside: Vec<Vec3> = (0..n)
        .map(|i| w.unit_outside(1.0 + i as f64 * tick))
        .collect();
    let (var, acf) = stats(&outside, 40);
    for c in 0..3 {
        assert_abs_diff_eq!(var[c], 1.0, epsilon = 0.08);
        assert_abs_diff_eq!(acf[c], (-1.0f64).exp(), epsilon = 0.05);
    }
    // Blend: pure inside well inside, pure outside well outside, unit variance between.
    let t = 3.21;
    assert_eq!(w.unit(t, 0.3), w.unit_inside(t));
    let out = w.unit(t, 1.0 + CORE_BLEND_WIDTH);
    let pure = w.unit_outside(t);
    for c in 0..3 {
        assert_abs_diff_eq!(out[c], pure[c], epsilon = 1e-15);
    }
    let edge: Vec<Vec3> = (0..n).map(|i| w.unit(1.0 + i as f64 * tick, 1.0)).collect();
    let (var, _) = stats(&edge, 10);
    for v in var {
        assert_abs_diff_eq!(v, 1.0, epsilon = 0.06);
    }
    // Intensity and reference speed scale the perturbation.
    assert_abs_diff_eq!(spec.intensity(0.2), 0.25, epsilon = 1e-15);
    assert_abs_diff_eq!(spec.intensity(1.0), 0.15, epsilon = 1e-15);
    assert_abs_diff_eq!(spec.intensity(4.0), 0.05, epsilon = 1e-15);
    let p = w.perturbation_mps(t, 0.2, 8.0);
    let u = w.unit_inside(t);
    for c in 0..3 {
        assert_abs_diff_eq!(p[c], 0.25 * 8.0 * u[c], epsilon = 1e-14);
    }
}

#[test]
fn path_is_continuous_in_time_and_held_beyond_its_ends() {
    let spec = TurbulenceSpec {
        intensity_inside: 0.2,
        intensity_outside: 0.2,
        time_scale_inside_s: 0.05,
        time_scale_outside_s: 0.05,
    };
    let w = TurbulentWind::new(&spec, 0.0, 1.0, 3).unwrap();
    let tick = w.tick_s();
    for i in 1..50 {
        let t = i as f64 * tick;
        let (a, b) = (w.unit(t - 1e-12, 0.0), w.unit(t + 1e-12, 0.0));
        for c in 0..3 {
            assert!((a[c] - b[c]).abs() < 1e-8);
        }
    }
    assert_eq!(w.unit(-5.0, 0.0), w.unit(0.0, 0.0));
    assert_eq!(w.unit(50.0, 0.0), w.unit(1e9, 0.0));
}

#[test]
fn bad_turbulence_settings_are_rejected() {
    let good = TurbulenceSpec {
        intensity_inside: 0.2,
        intensity_outside: 0.1,
        time_scale_inside_s: 0.05,
        time_scale_outside_s: 0.1,
    };
    assert!(good.validate().is_ok());
    let bad = [
        TurbulenceSpec {
            intensity_inside: -0.1,
            ..good
        },
        TurbulenceSpec {
            intensity_outside: f64::NAN,
            ..good
        },
        TurbulenceSpec {
            time_scale_inside_s: 0.0,
            ..good
        },
        TurbulenceSpec {
            time_scale_outside_s: f64::INFINITY,
            ..good
        },
    ];
    for s in bad {
        assert!(
            matches!(s.validate(), Err(SimError::Config { .. })),
            "{s:?}"
        );
        assert!(TurbulentWind::new(&s, 0.0, 1.0, 1).is_err());
    }
    assert!(TurbulentWind::new(&good, 0.0, 0.0, 1).is_err());
    assert!(TurbulentWind::new(&good, f64::NAN, 1.0, 1).is_err());
    let tiny = TurbulenceSpec {
        time_scale_inside_s: 1e-9,
        ..good
    };
    let e = TurbulentWind::new(&tiny, 0.0, 10.0, 1).unwrap_err();
    assert!(e.to_string().contains("time_scale_inside_s (1e-4"), "{e}");
    let short = TurbulenceSpec {
        time_scale_inside_s: crate::sim::turbulence::MIN_TIME_SCALE_S,
        ..good
    };
    let e = TurbulentWind::new(&short, 0.0, 1e4, 1).unwrap_err();
    assert!(e.to_string().contains("ticks"), "{e}");
    assert!(TurbulenceProcess::new(-1.0, 1.0, 0).is_err());
    assert!(TurbulenceProcess::new(1.0, 0.0, 0).is_err());
}
