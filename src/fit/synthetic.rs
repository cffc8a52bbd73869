//! Synthetic flights with known parameters, for tests, `bench fit` and
//! `bench predict`: flights flown by the fit's own model at known parameter
//! values (tracks sampled at 30 Hz, or a problem's own frame times), with
//! Gaussian position noise.
//!
//! Left to callers: choosing the parameters and checking the estimates.

use super::data::free_params;
use super::problem::{FlightItem, Item, Problem};
use super::FitError;
use crate::compare::Experiment;
use crate::object::{ObjectKind, ObjectSpec, RotationMode, StartSpec};
use crate::rng::Rng;
use crate::wind::VortexConfig;
use crate::Vec3;

/// Frame rate of the synthetic tracks, Hz (the study's cameras).
pub const FRAME_HZ: f64 = 30.0;
/// Frames per synthetic track (0.4 s).
pub const FRAMES: usize = 13;

/// The study's Test-1 sphere (25.4 mm, 0.19 g).
pub fn test_sphere() -> Result<ObjectSpec, FitError> {
    ObjectSpec::new(
        ObjectKind::Sphere,
        0.0254,
        None,
        0.00019,
        RotationMode::Fixed,
    )
    .map_err(|e| FitError::Param {
        name: "object".into(),
        reason: e.to_string(),
    })
}

/// A problem of flights of the test sphere from `starts` (r0, h0, m) in the
/// Vane-5 vortex, with `free` free, and empty tracks ([`observe`] fills them).
pub fn synthetic_problem(starts: &[(f64, f64)], free: &[&str]) -> Result<Problem, FitError> {
    let o = test_sphere()?;
    let mut items = Vec::new();
    for (k, &(r0, h0)) in starts.iter().enumerate() {
        let times: Vec<f64> = (0..FRAMES).map(|i| i as f64 / FRAME_HZ).collect();
        items.push(Item::Flight(FlightItem {
            name: format!("synthetic {k}"),
            experiment: Experiment {
                source: format!("synthetic-{k}.csv").into(),
                radial_m: vec![0.0; times.len()],
                positions_m: Some(vec![Vec3::zeros(); times.len()]),
                times_s: times,
                thesis_m: None,
                sigma_radial_m: None,
                sigma_xyz_m: None,
            },
            object: o,
            start: StartSpec::new(&o, r0, h0, 0.0).map_err(|e| FitError::Param {
                name: "start".into(),
                reason: e.to_string(),
            })?,
            final_time_s: None,
            final_velocity_mps: None,
            vortex: VortexConfig::thesis_vane5(),
        }));
    }
    let names: Vec<String> = free.iter().map(|s| s.to_string()).collect();
    let free = free_params(&names, &[], &items)?;
    Ok(Problem::new(items, free))
}

/// Fill `p`'s flights with its own prediction at `truth` plus Gaussian
/// noise of `noise_m` per observed coordinate (x, y, z for a track, the
/// radial location for a bare series; seeded). A flight that fails keeps
/// NaNs.
pub fn observe(p: &mut Problem, truth: &[f64], noise_m: f64, seed: u64) {
    let mut rng = Rng::seed_from(seed);
    for i in 0..p.items.len() {
        let e = p.eval_item(i, truth);
        let Item::Flight(f) = &mut p.items[i] else {
            continue;
        };
        match f.experiment.positions_m.as_mut() {
            Some(ps) => {
                for (k, q) in ps.iter_mut().enumerate() {
                    let at = |a: usize| e.obs.get(3 * k + a).map_or(f64::NAN, |o| o.predicted);
                    *q = Vec3::new(
                        at(0) + noise_m * rng.normal(),
                        at(1) + noise_m * rng.normal(),
                        at(2) + noise_m * rng.normal(),
                    );
                    f.experiment.radial_m[k] = q.norm();
                }
            }
            None => {
                for (k, r) in f.experiment.radial_m.iter_mut().enumerate() {
                    let truth_r = e.radial.get(k).map_or(f64::NAN, |x| x.2);
                    *r = truth_r + noise_m * rng.normal();
                }
            }
        }
    }
}
