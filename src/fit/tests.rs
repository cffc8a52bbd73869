//! Fits to synthetic flights with known parameters: recovery within three
//! standard errors, standard errors against the scatter over noise seeds,
//! and the identifiability warning.

use super::problem::Problem;
use super::solve::{fit, FitOptions};
use super::synthetic::{self, synthetic_problem};

/// Position noise, m.
const NOISE_M: f64 = 0.002;

fn problem(starts: &[(f64, f64)], free: &[&str]) -> Problem {
    synthetic_problem(starts, free).unwrap()
}

fn observe(p: &mut Problem, truth: &[f64], seed: u64) {
    for i in 0..p.items.len() {
        assert!(p.eval_item(i, truth).failure.is_none());
    }
    synthetic::observe(p, truth, NOISE_M, seed);
}

const STARTS: [(f64, f64); 3] = [(0.305, 0.2795), (0.381, 0.2795), (0.381, 0.1525)];
const FREE: [&str; 3] = ["updraft_mps", "updraft_radius_m", "cd_scale"];
const TRUTH: [f64; 3] = [3.0, 0.30, 1.2];

#[test]
fn recovers_known_parameters_within_three_standard_errors() {
    let mut p = problem(&STARTS, &FREE);
    observe(&mut p, &TRUTH, 11);
    let all: Vec<usize> = (0..p.items.len()).collect();
    let r = fit(&p, &all, &FitOptions { starts: 3, seed: 5 }, None).unwrap();
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
    for k in 0..FREE.len() {
        let se = r.std_errors[k].expect("a standard error");
        let z = (r.params[k] - TRUTH[k]) / se;
        assert!(
            z.abs() <= 3.0,
            "{}: {} vs {} (se {se})",
            FREE[k],
            r.params[k],
            TRUTH[k]
        );
    }
    // Noise of 2 mm against a sigma of 10 mm: the residual scale says so.
    assert!(
        (r.residual_scale - 0.2).abs() < 0.05,
        "{}",
        r.residual_scale
    );
}

#[test]
fn standard_errors_match_the_scatter_over_twenty_seeds() {
    let mut p = problem(&STARTS, &FREE);
    let all: Vec<usize> = (0..p.items.len()).collect();
    let mut est: Vec<Vec<f64>> = Vec::new();
    let mut ses: Vec<Vec<f64>> = Vec::new();
    for seed in 0..20 {
        observe(&mut p, &TRUTH, 100 + seed);
        let r = fit(&p, &all, &FitOptions { starts: 1, seed: 1 }, Some(&TRUTH)).unwrap();
        est.push(r.params.clone());
        ses.push(r.std_errors.iter().map(|s| s.expect("se")).collect());
    }
    for k in 0..FREE.len() {
        let n = est.len() as f64;
        let mean = est.iter().map(|e| e[k]).sum::<f64>() / n;
        let sd = (est.iter().map(|e| (e[k] - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        let se = ses.iter().map(|s| s[k]).sum::<f64>() / n;
        let ratio = se / sd;
        assert!(
            (1.0 / 1.5..=1.5).contains(&ratio),
            "{}: mean se {se}, scatter {sd}",
            FREE[k]
        );
    }
}

#[test]
fn warns_about_what_the_data_cannot_determine() {
    // The annulus' width does nothing while the updraft is off.
    let mut p = problem(&STARTS[..1], &["cd_scale", "updraft_width_m"]);
    observe(&mut p, &[1.1, 0.2], 3);
    let r = fit(&p, &[0], &FitOptions { starts: 1, seed: 1 }, None).unwrap();
    assert!(
        r.warnings
            .iter()
            .any(|w| w.contains("updraft_width_m is not determined")),
        "{:?}",
        r.warnings
    );
    assert!(r.std_errors[1].is_none());
    // Two identical starts with vmax and cd_scale both free.
    let mut p = problem(&[STARTS[0], STARTS[0]], &["vmax", "cd_scale"]);
    observe(&mut p, &[9.7, 1.0], 4);
    let r = fit(&p, &[0, 1], &FitOptions { starts: 1, seed: 1 }, None).unwrap();
    assert!(
        r.warnings
            .iter()
            .any(|w| w.contains("vmax") && w.contains("cd_scale")),
        "{:?} (correlation {:?})",
        r.warnings,
        r.correlation
    );
}

#[test]
fn a_bound_hit_is_reported() {
    // Data made with cd_scale 1.0, fitted inside 1.02..1.05.
    let mut p = problem(&STARTS[..2], &["cd_scale"]);
    observe(&mut p, &[1.0], 9);
    p.free[0].min = 1.02;
    p.free[0].max = 1.05;
    let r = fit(&p, &[0, 1], &FitOptions { starts: 1, seed: 1 }, None).unwrap();
    assert!(
        r.warnings
            .iter()
            .any(|w| w.contains("ends on its bound 1.02")),
        "{:?}",
        r.warnings
    );
    assert!(r.std_errors[0].is_none());
}
