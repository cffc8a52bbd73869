//! Synthetic round trips: make a scene with known truth, track it, score it.
#![allow(clippy::needless_range_loop)]

use super::*;
use crate::synth::path::PathSpec;
use crate::synth::score::{score, TruthScore};
use crate::synth::write::write_scene;
use crate::synth::{generate_scene, SceneSpec};
use crate::track::{write_track_row, TrackRow};
use std::path::{Path, PathBuf};

struct Run {
    rows: Vec<TrackRow>,
    summary: TrackSummary,
    score: TruthScore,
}

fn track_scene(spec: &SceneSpec, cfg: TrackConfig) -> Result<Run, TrackError> {
    let scene = generate_scene(spec).unwrap();
    let dir = tempfile::tempdir().unwrap();
    write_scene(dir.path(), spec, &scene).unwrap();
    let g1 = GridMapper::build(&scene.grids[0]).unwrap();
    let g2 = GridMapper::build(&scene.grids[1]).unwrap();
    let l1 = PixelLogReader::open(&dir.path().join("log1.csv")).unwrap();
    let l2 = PixelLogReader::open(&dir.path().join("log2.csv")).unwrap();
    let mut rows = Vec::new();
    let summary = build_track(&spec.rig, [&g1, &g2], l1, l2, &cfg, &mut |r| {
        rows.push(*r);
        Ok(())
    })?;
    let framed: Vec<(i64, crate::Vec3)> = rows
        .iter()
        .map(|r| (r.frame.unwrap(), r.position_m))
        .collect();
    let score = score(&framed, &scene.truth);
    Ok(Run {
        rows,
        summary,
        score,
    })
}

fn cfg(spec: &SceneSpec, map_mode: MapMode, method: Method) -> TrackConfig {
    TrackConfig {
        sync1: spec.sync1 as f64,
        sync2: spec.sync2 as f64,
        stride: 1,
        method,
        map_mode,
        pixel_sigma_px: None,
        sync_sigma_frames: None,
    }
}

#[test]
fn distorted_scene_without_noise_is_reconstructed_below_half_a_millimetre() {
    for path in [PathSpec::hanging_default(), PathSpec::spiral_default()] {
        let spec = SceneSpec {
            path,
            ..SceneSpec::default()
        };
        assert_eq!(spec.k1, -0.08);
        let local = track_scene(&spec, cfg(&spec, MapMode::Local, Method::Midpoint)).unwrap();
        let global = track_scene(&spec, cfg(&spec, MapMode::Global, Method::Midpoint)).unwrap();
        eprintln!(
            "{}: local RMS {:.4} mm (max {:.4}), global homography RMS {:.3} mm (max {:.3})",
            spec.path.name(),
            local.score.rms_mm,
            local.score.max_mm,
            global.score.rms_mm,
            global.score.max_mm
        );
        assert_eq!(local.score.matched, local.rows.len());
        assert!(local.rows.len() > 10);
        assert!(local.score.rms_mm <= 0.5, "local {:?}", local.score);
        assert!(global.score.rms_mm >= 2.0, "global {:?}", global.score);
        assert_eq!(local.summary.outside_grid, 0);
    }
}

#[test]
fn distortion_costs_almost_nothing_under_pixel_noise() {
    let noisy = SceneSpec {
        noise_px: 0.5,
        seed: 11,
        ..SceneSpec::default()
    };
    let ideal = SceneSpec {
        k1: 0.0,
        ..noisy.clone()
    };
    let d = track_scene(&noisy, cfg(&noisy, MapMode::Local, Method::Midpoint)).unwrap();
    let u = track_scene(&ideal, cfg(&ideal, MapMode::Local, Method::Midpoint)).unwrap();
    eprintln!(
        "0.5 px noise: distorted RMS {:.3} mm, undistorted {:.3} mm, ratio {:.3}",
        d.score.rms_mm,
        u.score.rms_mm,
        d.score.rms_mm / u.score.rms_mm
    );
    assert_eq!(d.score.matched, u.score.matched);
    assert!(d.score.rms_mm <= 1.15 * u.score.rms_mm);
}

#[test]
fn thesis_and_midpoint_tracks_agree_on_the_canonical_rig() {
    let spec = SceneSpec::default();
    let m = track_scene(&spec, cfg(&spec, MapMode::Local, Method::Midpoint)).unwrap();
    let t = track_scene(&spec, cfg(&spec, MapMode::Local, Method::Thesis)).unwrap();
    assert_eq!(m.rows.len(), t.rows.len());
    // Without noise the rays nearly meet, so the two estimates nearly agree.
    for (a, b) in m.rows.iter().zip(&t.rows) {
        for i in 0..3 {
            assert!((a.position_m[i] - b.position_m[i]).abs() < 1e-4);
        }
        assert!(b.stereo.unwrap().z_spread_mm.is_some());
    }
    assert!(t.summary.z_spread_max_mm.is_some());
}

#[test]
fn stride_gaps_and_counts_are_reported() {
    let spec = SceneSpec {
        dropout: 0.15,
        seed: 3,
        ..SceneSpec::default()
    };
    let mut c = cfg(&spec, MapMode::Local, Method::Midpoint);
    c.stride = 5;
    let run = track_scene(&spec, c).unwrap();
    let s = &run.summary;
    assert!(s.only_camera1 > 0 && s.only_camera2 > 0, "{s:?}");
    assert!(s.gaps > 0, "{s:?}");
    assert_eq!(
        s.gaps,
        run.rows
            .iter()
            .filter(|r| r.stereo.unwrap().gap_before)
            .count()
    );
    assert_eq!(s.rows, s.paired - s.skipped_by_stride);
    // Kept frames are on the stride from the first paired frame.
    let f0 = run.rows[0].frame.unwrap();
    for r in &run.rows {
        assert_eq!((r.frame.unwrap() - f0) % 5, 0);
        assert!((r.time_s - (r.frame.unwrap() - f0) as f64 / 30.0).abs() < 1e-12);
    }
    let text = s.describe(5);
    assert!(text.contains("no camera-2 partner"), "{text}");
}

#[test]
fn velocities_follow_the_true_path() {
    let spec = SceneSpec::default(); // circle: speed 2 pi r / T
    let run = track_scene(&spec, cfg(&spec, MapMode::Local, Method::Midpoint)).unwrap();
    let v_true = 2.0 * std::f64::consts::PI * 0.37 / 1.2;
    let inner = &run.rows[1..run.rows.len() - 1];
    for r in inner {
        let v = r.velocity_mps.norm();
        // The chord-based central difference underestimates a circle's speed
        // by ~(omega dt)^2 / 6.
        assert!((v - v_true).abs() / v_true < 0.01, "{v} vs {v_true}");
    }
    let mut buf = Vec::new();
    write_track_row(&mut buf, &run.rows[0]).unwrap();
    assert_eq!(String::from_utf8(buf).unwrap().split(',').count(), 22);
}

#[test]
fn wrong_sync_pairs_nothing() {
    let spec = SceneSpec::default();
    let mut c = cfg(&spec, MapMode::Local, Method::Midpoint);
    c.sync2 += 100_000.0;
    match track_scene(&spec, c) {
        Err(TrackError::NoPairs { .. }) => {}
        other => panic!("expected NoPairs, got {:?}", other.map(|r| r.summary)),
    }
}

#[test]
fn track_settings_default_to_the_shipped_rig_as_the_command_does() {
    let s = super::job::TrackSettings::new(
        [PathBuf::from("g1.csv"), PathBuf::from("g2.csv")],
        [PathBuf::from("l1.csv"), PathBuf::from("l2.csv")],
        [17.0, 42.0],
        Path::new("t.csv"),
    );
    assert!(matches!(s.rig, crate::io::CalibrationSource::Builtin(_)));
    assert_eq!(
        s.rig,
        crate::io::parse_source(super::job::DEFAULT_RIG).unwrap()
    );
}
