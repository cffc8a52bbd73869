//! Fits to synthetic flights with known parameters: recovery within three
//! standard errors, standard errors against the scatter over noise seeds,
//! and the identifiability warning.

use super::data::free_params;
use super::problem::{FlightItem, Item, Problem};
use super::solve::{fit, FitOptions};
use crate::compare::Experiment;
use crate::object::{ObjectKind, ObjectSpec, RotationMode, StartSpec};
use crate::rng::Rng;
use crate::wind::VortexConfig;
use crate::Vec3;

/// Frame rate of the synthetic tracks, Hz (the study's cameras).
const FRAME_HZ: f64 = 30.0;
/// Frames per synthetic track (0.4 s).
const FRAMES: usize = 13;
/// Position noise, m.
const NOISE_M: f64 = 0.002;

fn sphere() -> ObjectSpec {
    ObjectSpec::new(
        ObjectKind::Sphere,
        0.0254,
        None,
        0.00019,
        RotationMode::Fixed,
    )
    .unwrap()
}

/// Flights from `starts` (r0, h0) with empty tracks, in the Vane-5 vortex.
fn flights(starts: &[(f64, f64)]) -> Vec<Item> {
    let o = sphere();
    starts
        .iter()
        .enumerate()
        .map(|(k, &(r0, h0))| {
            let times: Vec<f64> = (0..FRAMES).map(|i| i as f64 / FRAME_HZ).collect();
            Item::Flight(FlightItem {
                name: format!("synthetic {k}"),
                experiment: Experiment {
                    source: format!("synthetic-{k}.csv").into(),
                    radial_m: vec![0.0; times.len()],
                    positions_m: Some(vec![Vec3::zeros(); times.len()]),
                    times_s: times,
                    thesis_m: None,
                },
                object: o,
                start: StartSpec::new(&o, r0, h0, 0.0).unwrap(),
                final_time_s: None,
                final_velocity_mps: None,
                vortex: VortexConfig::thesis_vane5(),
            })
        })
        .collect()
}

fn problem(starts: &[(f64, f64)], free: &[&str]) -> Problem {
    let items = flights(starts);
    let names: Vec<String> = free.iter().map(|s| s.to_string()).collect();
    let free = free_params(&names, &[], &items).unwrap();
    Problem::new(items, free)
}

/// Fill `p`'s tracks with its own prediction at `truth` plus noise.
fn observe(p: &mut Problem, truth: &[f64], seed: u64) {
    let mut rng = Rng::seed_from(seed);
    for i in 0..p.items.len() {
        let e = p.eval_item(i, truth);
        assert!(e.failure.is_none(), "{:?}", e.failure);
        let Item::Flight(f) = &mut p.items[i] else {
            unreachable!()
        };
        let ps = f.experiment.positions_m.as_mut().unwrap();
        for (k, q) in ps.iter_mut().enumerate() {
            *q = Vec3::new(
                e.obs[3 * k].predicted + NOISE_M * rng.normal(),
                e.obs[3 * k + 1].predicted + NOISE_M * rng.normal(),
                e.obs[3 * k + 2].predicted + NOISE_M * rng.normal(),
            );
            f.experiment.radial_m[k] = q.norm();
        }
    }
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
