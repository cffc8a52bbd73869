//! Accuracy and lattice indices on clean and noisy pictures: full frame, dot
//! sizes from 8 to 120 px, +-15 deg roll, strong perspective, the anchor.

use super::*;

#[test]
fn clean_full_frame_accuracy_and_indices() {
    let s = Scene::default();
    let (det, _, ch) = run(&s);
    println!("clean: {ch:?} spacing {:.2}", det.spacing_px_median);
    assert_eq!(ch.placed, ch.expected);
    assert!(ch.rms_px < 0.1, "rms {}", ch.rms_px);
}

#[test]
fn noisy_full_frame_accuracy_and_speed() {
    let s = Scene {
        noise: 2.0,
        ..Scene::default()
    };
    let (img, truth) = s.render();
    // CPU time of this thread (Linux /proc, 100 Hz ticks), robust to a
    // loaded machine; wall time printed too
    let cpu_ticks = || -> Option<u64> {
        let st = std::fs::read_to_string("/proc/thread-self/stat").ok()?;
        let rest = st.rsplit_once(')')?.1;
        let f: Vec<&str> = rest.split_whitespace().collect();
        Some(f.get(11)?.parse::<u64>().ok()? + f.get(12)?.parse::<u64>().ok()?)
    };
    const RUNS: u32 = 5;
    let (c0, t0) = (cpu_ticks(), std::time::Instant::now());
    let mut det = None;
    for _ in 0..RUNS {
        det = Some(detect_grid(&img, &opts_at(960.0, 540.0)).unwrap());
    }
    let wall_ms = t0.elapsed().as_secs_f64() * 1e3 / f64::from(RUNS);
    let cpu_ms = cpu_ticks()
        .zip(c0)
        .map(|(a, b)| (a - b) as f64 * 10.0 / f64::from(RUNS));
    let det = det.unwrap();
    let ch = check(&det, &truth, &s);
    println!("noise 2: {ch:?}; 1920x1080: wall {wall_ms:.1} ms, cpu {cpu_ms:?} ms per call");
    assert_eq!(ch.placed, ch.expected);
    assert!(ch.rms_px < 0.1, "rms {}", ch.rms_px);
}

#[test]
fn small_dots_8px() {
    // 0.02 m dots at 4.2 m: 8 px; 0.075 m spacing: 30 px; upper-left crop of
    // the full frame (strong barrel distortion there)
    let s = Scene {
        diameter: 0.02,
        spacing: 0.075,
        cols: (-14, 2),
        rows: (0, 9),
        noise: 2.0,
        w: 1000,
        h: 560,
        ..Scene::default()
    };
    let (_, _, ch) = run(&s);
    println!("8 px: {ch:?}");
    assert!(ch.expected > 100 && ch.placed == ch.expected, "{ch:?}");
    assert!(ch.rms_px < 0.1, "rms {}", ch.rms_px);
}

#[test]
fn big_dots_120px() {
    // 0.3 m dots: ~120 px; 0.6 m spacing: ~240 px; centred crop
    let s = Scene {
        diameter: 0.3,
        spacing: 0.6,
        cols: (-2, 2),
        rows: (-1, 1),
        cx: 600.0,
        cy: 400.0,
        w: 1200,
        h: 800,
        noise: 2.0,
        ..Scene::default()
    };
    let (_, _, ch) = run(&s);
    println!("120 px: {ch:?}");
    assert_eq!(ch.placed, 15);
    assert!(ch.rms_px < 0.1, "rms {}", ch.rms_px);
}

#[test]
fn rotation_plus_15() {
    let (_, _, ch) = run(&rotated(15.0));
    assert!(ch.expected > 100 && ch.placed == ch.expected, "{ch:?}");
}

#[test]
fn rotation_minus_15() {
    let (_, _, ch) = run(&rotated(-15.0));
    assert!(ch.expected > 100 && ch.placed == ch.expected, "{ch:?}");
}

#[test]
fn strong_perspective_and_many_small_dots() {
    // 8 px dots every 30 px over the whole frame, tilted 20 deg, rolled 10 deg
    let s = Scene {
        diameter: 0.02,
        spacing: 0.075,
        cols: (-30, 30),
        rows: (-16, 16),
        noise: 2.0,
        roll_deg: 10.0,
        tilt_deg: 20.0,
        ..Scene::default()
    };
    let (_, _, ch) = run(&s);
    assert!(
        ch.placed >= ch.expected && ch.expected > 1500 && ch.rms_px < 0.1,
        "{ch:?}"
    );
    // 20 px dots, tilt 30 deg, roll -15 deg
    let s = Scene {
        tilt_deg: 30.0,
        roll_deg: -15.0,
        noise: 2.0,
        cols: (-20, 20),
        rows: (-12, 12),
        ..Scene::default()
    };
    let (_, _, ch) = run(&s);
    assert!(
        ch.placed >= ch.expected && ch.expected > 600 && ch.rms_px < 0.1,
        "{ch:?}"
    );
}

#[test]
fn anchor_gives_grid_coordinates() {
    let s = rotated(3.0);
    let (img, truth) = s.render();
    let t = truth.iter().find(|t| t.a == 2 && t.b == -1).unwrap();
    let opts = GridDetectOptions {
        anchor_px: [t.u + 3.0, t.v - 2.0],
        anchor_grid_m: [0.5, 1.25],
        ..GridDetectOptions::default()
    };
    let det = detect_grid(&img, &opts).unwrap();
    for d in &det.dots {
        let tr = nearest(&truth, d.u_px, d.v_px);
        let want_d = 0.5 + f64::from(tr.a - 2) * 0.127;
        let want_h = 1.25 + f64::from(tr.b + 1) * 0.127;
        approx::assert_abs_diff_eq!(d.d_m, want_d, epsilon = 1e-9);
        approx::assert_abs_diff_eq!(d.h_m, want_h, epsilon = 1e-9);
    }
    let far = GridDetectOptions {
        anchor_px: [-500.0, -500.0],
        ..GridDetectOptions::default()
    };
    assert!(matches!(
        detect_grid(&img, &far),
        Err(DetectGridError::AnchorOutside { .. })
    ));
}
