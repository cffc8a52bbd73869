//! Synthetic round trips of sub-frame sync: a scene whose camera 2 exposes
//! early, tracked with whole-frame and true fractional syncs, and the sync
//! refined from the ray miss.

use super::refine_sync::{refine_sync2, PixelSigmaSource, RefineSyncError};
use super::smooth_track::{SMOOTH_DEGREE, SMOOTH_HALF_WIDTH_FRAMES};
use super::*;
use crate::local_fit::estimate_scatter;
use crate::pixel_log::PixelObs;
use crate::synth::path::PathSpec;
use crate::synth::score::score;
use crate::synth::{generate_scene, true_sync2, Scene, SceneSpec};
use crate::track::PairKind;

fn spiral(offset: f64) -> (SceneSpec, Scene, [GridMapper; 2]) {
    let spec = SceneSpec {
        path: PathSpec::spiral_default(),
        camera2_offset_frames: offset,
        ..SceneSpec::default()
    };
    let scene = generate_scene(&spec).unwrap();
    let grids = maps(&scene);
    (spec, scene, grids)
}

/// Both cameras' maps of `scene`.
fn maps(scene: &Scene) -> [GridMapper; 2] {
    scene
        .grids
        .each_ref()
        .map(|g| GridMapper::build(g).unwrap())
}

/// [`refine_sync2`] on `logs` with `c` (the logs named `log1.csv`,
/// `log2.csv`).
fn refine(
    spec: &SceneSpec,
    grids: &[GridMapper; 2],
    logs: [&[PixelObs]; 2],
    c: &TrackConfig,
) -> Result<super::refine_sync::RefinedSync, RefineSyncError> {
    let paths = [PathBuf::from("log1.csv"), PathBuf::from("log2.csv")];
    refine_sync2(
        &spec.rig,
        [&grids[0], &grids[1]],
        logs,
        [&paths[0], &paths[1]],
        c,
    )
}

fn cfg(sync1: f64, sync2: f64) -> TrackConfig {
    TrackConfig {
        sync1,
        sync2,
        stride: 1,
        method: Method::Midpoint,
        map_mode: MapMode::Local,
        pixel_sigma_px: None,
        sync_sigma_frames: None,
    }
}

fn csv(obs: &[PixelObs]) -> String {
    let mut s = String::from("frame,u_px,v_px\n");
    for o in obs {
        s.push_str(&format!("{},{:.6},{:.6}\n", o.frame, o.u_px, o.v_px));
    }
    s
}

/// 3D RMS error, mm, and the summary of tracking `scene` with `c`.
fn track(
    scene: &Scene,
    spec: &SceneSpec,
    grids: &[GridMapper; 2],
    c: TrackConfig,
) -> (f64, TrackSummary) {
    let (t1, t2) = (csv(&scene.logs[0]), csv(&scene.logs[1]));
    let l1 = PixelLogReader::from_reader("log1.csv".as_ref(), t1.as_bytes()).unwrap();
    let l2 = PixelLogReader::from_reader("log2.csv".as_ref(), t2.as_bytes()).unwrap();
    let mut rows = Vec::new();
    let s = build_track(&spec.rig, [&grids[0], &grids[1]], l1, l2, &c, &mut |r| {
        rows.push((r.frame.unwrap(), r.position_m));
        Ok(())
    })
    .unwrap();
    (score(&rows, &scene.truth).rms_mm, s)
}

#[test]
fn true_fractional_sync_removes_the_offset_error() {
    let (spec, scene, grids) = spiral(0.37);
    let whole = cfg(spec.sync1 as f64, spec.sync2 as f64);
    let (e_whole, s_whole) = track(&scene, &spec, &grids, whole);
    let (e_frac, s_frac) = track(&scene, &spec, &grids, cfg(17.0, true_sync2(&spec)));
    eprintln!("no noise, camera 2 0.37 frame early: whole-frame {e_whole:.2} mm, true fractional {e_frac:.4} mm");
    assert!(e_whole > 20.0, "{e_whole}");
    assert!(e_frac < 0.5, "{e_frac}");
    assert_eq!(s_whole.rows_by_pairing, [s_whole.rows, 0, 0]);
    assert_eq!(s_frac.rows_by_pairing[0], 0);
    assert!(
        s_frac.rows_by_pairing[PairKind::Cubic as usize] >= 8,
        "{s_frac:?}"
    );
    assert_eq!(s_frac.rows_by_pairing.iter().sum::<usize>(), s_frac.rows);
}

#[test]
fn refined_sync_finds_the_offset_and_refuses_a_still_object() {
    let (spec, scene, grids) = spiral(0.37);
    let logs = [&scene.logs[0][..], &scene.logs[1][..]];
    let r = refine(&spec, &grids, logs, &cfg(17.0, 42.0)).unwrap();
    eprintln!("{}", r.describe());
    assert!((r.sync2 - 42.37).abs() < 0.01, "{r:?}");
    assert!(r.sigma_frames > 0.0 && r.sigma_frames < 0.01, "{r:?}");
    assert!(r.miss_after_mm < 0.1 * r.miss_before_mm, "{r:?}");
    // An object that does not move cannot tell the offset.
    let still: Vec<[PixelObs; 2]> = (0..30)
        .map(|k| {
            scene.logs.each_ref().map(|l| PixelObs {
                frame: l[0].frame + k,
                ..l[0]
            })
        })
        .collect();
    let logs = [0, 1].map(|c| still.iter().map(|p| p[c]).collect::<Vec<_>>());
    let e = refine(&spec, &grids, [&logs[0], &logs[1]], &cfg(17.0, 42.0));
    assert!(matches!(e, Err(RefineSyncError::TooSlow { .. })), "{e:?}");
}

/// Rows of tracking `scene` with `c`: frame, position (m), sigma (mm).
fn rows_with_sigma(
    scene: &Scene,
    spec: &SceneSpec,
    grids: &[GridMapper; 2],
    c: TrackConfig,
) -> Vec<(i64, crate::Vec3, Option<PointSigma>)> {
    let (t1, t2) = (csv(&scene.logs[0]), csv(&scene.logs[1]));
    let l1 = PixelLogReader::from_reader("log1.csv".as_ref(), t1.as_bytes()).unwrap();
    let l2 = PixelLogReader::from_reader("log2.csv".as_ref(), t2.as_bytes()).unwrap();
    let mut rows = Vec::new();
    build_track(&spec.rig, [&grids[0], &grids[1]], l1, l2, &c, &mut |r| {
        let sigma = r.stereo.as_ref().and_then(|s| s.sigma);
        rows.push((r.frame.unwrap(), r.position_m, sigma));
        Ok(())
    })
    .unwrap();
    rows
}

#[test]
fn sync_sigma_predicts_the_error_of_a_sync_offset() {
    // Noise-free scene: moving sync2 by DELTA moves each point by about
    // J v DELTA, which the sync term of a sigma DELTA should state.
    const DELTA: f64 = 0.05;
    let (spec, scene, grids) = spiral(0.37);
    let truth = true_sync2(&spec);
    let with = |sync2: f64, sync_sigma: Option<f64>| TrackConfig {
        pixel_sigma_px: Some(1e-9),
        sync_sigma_frames: sync_sigma,
        ..cfg(17.0, sync2)
    };
    let exact = rows_with_sigma(&scene, &spec, &grids, with(truth, None));
    let moved = rows_with_sigma(&scene, &spec, &grids, with(truth + DELTA, Some(DELTA)));
    let (mut err2, mut var, mut n) = (0.0, 0.0, 0);
    for (f, p, _) in &exact {
        let Some((_, q, Some(s))) = moved.iter().find(|r| r.0 == *f) else {
            continue;
        };
        err2 += ((q - p).norm() * 1e3).powi(2);
        var += s.xyz_mm.iter().map(|x| x * x).sum::<f64>();
        n += 1;
    }
    let ratio = (err2 / var).sqrt();
    eprintln!(
        "sync offset {DELTA} frame over {n} rows: RMS shift / stated sync sigma = {ratio:.3}"
    );
    assert!(n >= 10, "{n}");
    assert!((0.8..=1.2).contains(&ratio), "{ratio}");
    // Without the term the stated sigma is the (tiny) pixel one.
    assert!(exact
        .iter()
        .all(|r| r.2.unwrap().xyz_mm.iter().all(|x| *x < 1e-3)));
}

#[test]
fn a_sync_sigma_with_whole_syncs_still_pairs_exactly_and_widens_the_sigmas() {
    let (spec, scene, grids) = spiral(0.0);
    let with = |sync_sigma| TrackConfig {
        pixel_sigma_px: Some(0.2),
        sync_sigma_frames: sync_sigma,
        ..cfg(spec.sync1 as f64, spec.sync2 as f64)
    };
    let plain = rows_with_sigma(&scene, &spec, &grids, with(None));
    let wide = rows_with_sigma(&scene, &spec, &grids, with(Some(0.05)));
    assert_eq!(plain.len(), wide.len());
    let (_, s) = track(&scene, &spec, &grids, with(Some(0.05)));
    assert_eq!(s.rows_by_pairing, [s.rows, 0, 0], "{s:?}");
    let mut grew = 0;
    for (a, b) in plain.iter().zip(&wide) {
        assert_eq!(a.1, b.1, "positions do not depend on the sigma");
        let (sa, sb) = (
            a.2.unwrap().radial_location_mm,
            b.2.unwrap().radial_location_mm,
        );
        assert!(sb >= sa * (1.0 - 1e-9), "{sa} {sb}");
        grew += usize::from(sb > 1.5 * sa);
    }
    assert!(grew > plain.len() / 2, "{grew} of {}", plain.len());
}

#[test]
fn refined_sync_states_an_honest_sigma_at_the_information_bound() {
    // Seeds and settings apart from `bench sync`'s: 0.3 px noise, camera 2
    // half a frame early, the pixel noise estimated from the logs.
    let (mut err2, mut sigma2, mut bound2, mut noise2) = (0.0, 0.0, 0.0, 0.0);
    let mut quadratic2 = 0.0;
    let seeds = 101..=116;
    for seed in seeds.clone() {
        let spec = SceneSpec {
            path: PathSpec::spiral_default(),
            camera2_offset_frames: 0.5,
            noise_px: 0.3,
            seed,
            ..SceneSpec::default()
        };
        let mut scene = generate_scene(&spec).unwrap();
        // The logs state the true noise: leave it out, so it is estimated.
        for o in scene.logs.iter_mut().flatten() {
            o.sigma_px = None;
        }
        let grids = maps(&scene);
        let logs = [&scene.logs[0][..], &scene.logs[1][..]];
        let r = refine(&spec, &grids, logs, &cfg(17.0, 42.0)).unwrap();
        assert_eq!(r.pixel_sigma_source, [PixelSigmaSource::Scatter; 2]);
        noise2 += r.pixel_sigma_px.iter().map(|s| s * s).sum::<f64>() / 2.0;
        for log in &scene.logs {
            let samples = crate::pixel_log::track_samples(log);
            let s = estimate_scatter(&samples, SMOOTH_HALF_WIDTH_FRAMES, SMOOTH_DEGREE).unwrap();
            quadratic2 += s.rms_sigma.powi(2) / 2.0;
        }
        err2 += (r.sync2 - true_sync2(&spec)).powi(2);
        sigma2 += r.sigma_frames.powi(2);
        bound2 += r.bound_frames.powi(2);
    }
    let n = seeds.count() as f64;
    let [err, sigma, bound, noise, quadratic] =
        [err2, sigma2, bound2, noise2, quadratic2].map(|v| (v / n).sqrt());
    eprintln!("refined sync2 over {n} scenes: error RMS {err:.4} frame, stated sigma RMS {sigma:.4}, information bound RMS {bound:.4}; pixel noise estimated RMS {noise:.3} px (the smoothing's quadratic would read {quadratic:.3})");
    // The logs' quartic scatter reads the 0.3 px noise; the smoothing's
    // quadratic would count the curvature as noise.
    assert!((0.26..=0.34).contains(&noise), "{noise}");
    assert!(quadratic > 0.5, "{quadratic}");
    // 16 scenes: the RMS error is within about 20% of its expectation.
    assert!((0.65..=1.5).contains(&(err / sigma)), "{err} {sigma}");
    // The smoothed estimate is as good as its rows allow.
    assert!((0.85..=1.15).contains(&(sigma / bound)), "{sigma} {bound}");
}

#[test]
fn refined_sync_takes_its_pixel_noise_as_the_track_does() {
    // --pixel-sigma, else the logs' sigma_px column, else their scatter.
    let spec = SceneSpec {
        path: PathSpec::spiral_default(),
        camera2_offset_frames: 0.4,
        noise_px: 0.25,
        seed: 7,
        ..SceneSpec::default()
    };
    let mut scene = generate_scene(&spec).unwrap();
    let grids = maps(&scene);
    let refine_given = |scene: &Scene, given: Option<f64>| {
        let config = TrackConfig {
            pixel_sigma_px: given,
            ..cfg(17.0, 42.0)
        };
        let logs = [&scene.logs[0][..], &scene.logs[1][..]];
        refine(&spec, &grids, logs, &config).unwrap()
    };
    let column = refine_given(&scene, None);
    assert_eq!(column.pixel_sigma_source, [PixelSigmaSource::LogColumn; 2]);
    assert_eq!(column.pixel_sigma_px, [0.25, 0.25]);
    let given = refine_given(&scene, Some(0.5));
    assert_eq!(given.pixel_sigma_source, [PixelSigmaSource::Given; 2]);
    // Twice the noise, twice the sigma (it is linear in the noise).
    approx::assert_relative_eq!(
        given.sigma_frames,
        2.0 * column.sigma_frames,
        max_relative = 1e-9
    );
    for o in &mut scene.logs[1] {
        o.sigma_px = None;
    }
    let mixed = refine_given(&scene, None);
    assert_eq!(
        mixed.pixel_sigma_source,
        [PixelSigmaSource::LogColumn, PixelSigmaSource::Scatter]
    );
    assert!(mixed.describe().contains("(the sigma_px column), "));
}
