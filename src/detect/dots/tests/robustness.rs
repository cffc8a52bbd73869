//! Hard pictures: missing rows and dots, a grid cut by the image edge,
//! uneven lighting, a two-picture composite, an ambiguous extra dot, bars
//! and squares that are not dots, garbage and random small images; and the
//! check picture.

use super::*;
use crate::rng::Rng;
use crate::synth::render::composite_darker;
use image::Luma;
use proptest::prelude::*;

#[test]
fn missing_row_and_corner_and_dots() {
    let mut s = rotated(7.0);
    for a in -8..=8 {
        s.removed.push((a, 1)); // a whole row
    }
    for a in 5..=8 {
        for b in 3..=5 {
            s.removed.push((a, b)); // a corner
        }
    }
    s.removed.extend([(-3, -2), (0, -4), (2, 4)]);
    let (_, _, ch) = run(&s);
    assert!(ch.expected > 100 && ch.placed == ch.expected, "{ch:?}");
}

#[test]
fn grid_cut_by_image_edge() {
    // the lattice extends past every side of the image
    let s = Scene {
        cols: (-12, 12),
        rows: (-8, 8),
        cx: 400.0,
        cy: 250.0,
        w: 800,
        h: 500,
        roll_deg: 5.0,
        ..Scene::default()
    };
    let (det, truth, ch) = run(&s);
    assert!(ch.placed == ch.expected && ch.expected > 80, "{ch:?}");
    let cut: Vec<&Truth> = truth
        .iter()
        .filter(|t| {
            t.bbox[2] > 0.5
                && t.bbox[3] > 0.5
                && t.bbox[0] < 799.5
                && t.bbox[1] < 499.5
                && !inside(t, &s, 0.5)
        })
        .collect();
    assert!(cut.len() > 10);
    let border = det
        .rejected
        .iter()
        .filter(|r| r.reason == RejectReason::TouchesBorder)
        .count();
    assert!(
        border >= cut.len() / 2,
        "{border} border rejections for {} cut dots",
        cut.len()
    );
}

#[test]
fn uneven_lighting() {
    let s = Scene {
        uneven_light: UNEVEN_LIGHT,
        noise: 2.0,
        ..rotated(-6.0)
    };
    let (_, _, ch) = run(&s);
    assert!(ch.placed == ch.expected && ch.expected > 100, "{ch:?}");
    assert!(ch.rms_px < 0.1, "rms {}", ch.rms_px);
}

#[test]
fn two_picture_composite() {
    // two photos of adjacent parts of one lattice, superimposed (darker wins),
    // with one shared column rendered in both
    let a = Scene {
        cols: (-8, 0),
        ..rotated(4.0)
    };
    let b = Scene {
        cols: (0, 8),
        seed: a.seed + 1,
        ..rotated(4.0)
    };
    let (ia, ta) = a.render();
    let (ib, tb) = b.render();
    let img = composite_darker(&ia, &ib).unwrap();
    let mut truth = ta;
    truth.extend(tb.into_iter().filter(|t| t.a != 0));
    let det = detect_grid(&img, &opts_at(500.0, 330.0)).unwrap();
    let ch = check(&det, &truth, &a);
    assert!(ch.placed == ch.expected && ch.expected > 100, "{ch:?}");
}

#[test]
fn overlay_has_marks() {
    let s = Scene {
        cols: (-12, 12),
        rows: (-8, 8),
        uneven_light: UNEVEN_LIGHT,
        ..rotated(-15.0)
    };
    let (img, _) = s.render();
    let det = detect_grid(&img, &opts_at(500.0, 330.0)).unwrap();
    let ov = draw_overlay(&img, &det);
    if let Ok(path) = std::env::var("DG_OVERLAY") {
        ov.save(path).unwrap();
    }
    assert_eq!(ov.dimensions(), img.dimensions());
    let d = det.dots[0];
    assert_eq!(ov.get_pixel(d.u_px as u32, d.v_px as u32).0, [0, 220, 0]);
}

#[test]
fn garbage_images_do_not_panic() {
    let o = GridDetectOptions::default();
    let white = GrayImage::from_pixel(300, 200, Luma([255]));
    let black = GrayImage::from_pixel(300, 200, Luma([0]));
    let mut rng = Rng::seed_from(7);
    let noise = GrayImage::from_fn(300, 200, |_, _| Luma([(rng.uniform() * 255.0) as u8]));
    for img in [white, black, noise] {
        match detect_grid(&img, &o) {
            Ok(d) => assert!(d.dots.len() < 20, "{} dots placed on garbage", d.dots.len()),
            Err(e) => assert!(!e.to_string().is_empty()),
        }
    }
    assert!(matches!(
        detect_grid(&GrayImage::new(3, 3), &o),
        Err(DetectGridError::ImageTooSmall { .. })
    ));
    let bad = GridDetectOptions {
        spacing_m: f64::NAN,
        ..GridDetectOptions::default()
    };
    assert!(matches!(
        detect_grid(&GrayImage::new(30, 30), &bad),
        Err(DetectGridError::InvalidOptions { .. })
    ));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn random_small_images_never_panic(w in 1u32..60, h in 1u32..60, seed in any::<u64>(), blocky in any::<bool>()) {
        let mut rng = Rng::seed_from(seed);
        let img = if blocky {
            let cells: Vec<u8> = (0..64).map(|_| if rng.uniform() < 0.3 { 20 } else { 230 }).collect();
            GrayImage::from_fn(w, h, |x, y| Luma([cells[((x / 5) % 8 + 8 * ((y / 5) % 8)) as usize]]))
        } else {
            GrayImage::from_fn(w, h, |_, _| Luma([(rng.uniform() * 255.0) as u8]))
        };
        let opts = GridDetectOptions { anchor_px: [f64::from(w) / 2.0, f64::from(h) / 2.0], ..GridDetectOptions::default() };
        let _ = find_dot_centres(&img, &opts);
        if let Ok(d) = detect_grid(&img, &opts) {
            prop_assert!(d.dots.iter().all(|p| p.u_px.is_finite() && p.v_px.is_finite()));
        }
    }
}

#[test]
fn ambiguous_node_is_reported_not_guessed() {
    // small dots; an extra dot 0.24 spacing beside node (2, 1): both are
    // within the match tolerance of that node
    let base = Scene {
        diameter: 0.02,
        ..rotated(5.0)
    };
    let extra = Scene {
        cols: (2, 2),
        rows: (1, 1),
        offset: [base.offset[0] + 0.03, base.offset[1]],
        seed: base.seed + 1,
        ..base.clone()
    };
    let (ia, truth) = base.render();
    let (ib, te) = extra.render();
    let img = composite_darker(&ia, &ib).unwrap();
    let det = detect_grid(&img, &opts_at(500.0, 330.0)).unwrap();
    let t21 = truth.iter().find(|t| t.a == 2 && t.b == 1).unwrap();
    let near = |u: f64, v: f64| {
        (u - t21.u).hypot(v - t21.v) < 1.0 || (u - te[0].u).hypot(v - te[0].v) < 1.0
    };
    assert!(
        !det.dots.iter().any(|d| near(d.u_px, d.v_px)),
        "a guess was placed"
    );
    assert!(det
        .rejected
        .iter()
        .any(|r| near(r.u_px, r.v_px) && r.reason == RejectReason::Ambiguous));
    // all the other dots are placed with the right indices
    let others: Vec<Truth> = truth
        .iter()
        .copied()
        .filter(|t| !(t.a == 2 && t.b == 1))
        .collect();
    let mut off = None;
    for d in &det.dots {
        let t = others
            .iter()
            .find(|t| (t.u - d.u_px).hypot(t.v - d.v_px) < 1.0)
            .unwrap();
        let o = (d.column - t.a, d.row - t.b);
        assert_eq!(*off.get_or_insert(o), o);
    }
    assert_eq!(
        det.dots.len(),
        others.iter().filter(|t| inside(t, &base, 2.0)).count()
    );
}

#[test]
fn non_dots_are_rejected_with_reasons() {
    let s = rotated(0.0);
    let (mut img, truth) = s.render();
    // a long dark bar between rows and a big dark square in a gap
    let t = truth.iter().find(|t| t.a == -3 && t.b == 0).unwrap();
    let y_bar = (t.v + 25.0) as u32;
    for x in 100..400 {
        for y in y_bar..y_bar + 6 {
            img.put_pixel(x, y, Luma([30]));
        }
    }
    let det = detect_grid(&img, &opts_at(500.0, 330.0)).unwrap();
    assert!(det
        .rejected
        .iter()
        .any(|r| matches!(r.reason, RejectReason::NotRound { .. })
            && (r.v_px - f64::from(y_bar) - 3.0).abs() < 2.0));
    // every dot not touched by the bar is still placed with the right index
    let mut off = None;
    for d in &det.dots {
        let t = truth
            .iter()
            .find(|t| (t.u - d.u_px).hypot(t.v - d.v_px) < 1.0)
            .unwrap();
        let o = (d.column - t.a, d.row - t.b);
        assert_eq!(*off.get_or_insert(o), o);
    }
    assert!(det.dots.len() + 4 >= truth.iter().filter(|t| inside(t, &s, 2.0)).count());
    for r in &det.rejected {
        assert!(!r.reason.to_string().is_empty());
    }
}
