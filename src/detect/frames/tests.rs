//! Tests of the frames module on synthetic images.

use image::GrayImage;

use super::*;

/// The crate's seeded generator, for the synthetic frames.
pub(super) use crate::rng::Rng;

/// Fraction of pixel `(px, py)` (centre at integers) covered by a disk.
fn coverage(px: usize, py: usize, cx: f64, cy: f64, r: f64) -> f64 {
    let (dx, dy) = (px as f64 - cx, py as f64 - cy);
    let d = (dx * dx + dy * dy).sqrt();
    if d <= r - 0.75 {
        return 1.0;
    }
    if d >= r + 0.75 {
        return 0.0;
    }
    const N: usize = 16;
    let mut inside = 0;
    for i in 0..N {
        for j in 0..N {
            let sx = dx - 0.5 + (i as f64 + 0.5) / N as f64;
            let sy = dy - 0.5 + (j as f64 + 0.5) / N as f64;
            if sx * sx + sy * sy < r * r {
                inside += 1;
            }
        }
    }
    inside as f64 / (N * N) as f64
}

/// Floating-point scene: uneven light background with faint texture and
/// (optionally) dark anti-aliased grid dots.
pub(super) struct Scene {
    w: usize,
    h: usize,
    bg: Vec<f64>,
}

const DOT_SPACING: usize = 40;
const DOT_RADIUS: f64 = 3.0;

impl Scene {
    pub(super) fn new(w: usize, h: usize, dots: bool) -> Self {
        let mut bg = vec![0.0; w * h];
        for y in 0..h {
            for x in 0..w {
                let (xf, yf) = (x as f64, y as f64);
                bg[y * w + x] = 165.0
                    + 30.0 * xf / w as f64
                    + 10.0 * (yf / 37.0).sin()
                    + 2.0 * (xf * 0.71 + yf * 1.33).sin()
                    + 1.5 * (xf * 2.1 - yf * 0.57).cos();
            }
        }
        let mut s = Scene { w, h, bg };
        if dots {
            for gy in (DOT_SPACING / 2..h).step_by(DOT_SPACING) {
                for gx in (DOT_SPACING / 2..w).step_by(DOT_SPACING) {
                    let c = [gx as f64 + 0.3, gy as f64 - 0.2];
                    s.bg = s.paint(&s.bg, &[(c, DOT_RADIUS, 70.0)]);
                }
            }
        }
        s
    }

    /// `base` with disks `(centre, radius, gray)` composited over it.
    fn paint(&self, base: &[f64], disks: &[([f64; 2], f64, f64)]) -> Vec<f64> {
        let mut out = base.to_vec();
        for &(c, r, level) in disks {
            let x0 = (c[0] - r - 2.0).floor().max(0.0) as usize;
            let y0 = (c[1] - r - 2.0).floor().max(0.0) as usize;
            let x1 = ((c[0] + r + 2.0).ceil() as usize).min(self.w - 1);
            let y1 = ((c[1] + r + 2.0).ceil() as usize).min(self.h - 1);
            for y in y0..=y1 {
                for x in x0..=x1 {
                    let a = coverage(x, y, c[0], c[1], r);
                    let v = &mut out[y * self.w + x];
                    *v = *v * (1.0 - a) + level * a;
                }
            }
        }
        out
    }

    fn image(&self, data: &[f64], noise: f64, rng: &mut Rng) -> GrayImage {
        let px = data
            .iter()
            .map(|&v| (v + noise * rng.normal()).round().clamp(0.0, 255.0) as u8)
            .collect();
        GrayImage::from_raw(self.w as u32, self.h as u32, px).unwrap()
    }

    pub(super) fn background(&self) -> GrayImage {
        self.image(&self.bg, 0.0, &mut Rng::seed_from(0))
    }

    pub(super) fn frame(&self, disks: &[([f64; 2], f64, f64)], rng: &mut Rng) -> GrayImage {
        self.image(&self.paint(&self.bg, disks), 2.0, rng)
    }
}

pub(super) const OBJ: f64 = 40.0;

pub(super) fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

#[test]
fn centroid_accuracy_random_positions() {
    let scene = Scene::new(320, 240, true);
    let bg = scene.background();
    let mut rng = Rng::seed_from(42);
    let opts = ObjectOptions::default();
    let n = 150;
    let mut sq = 0.0;
    let mut worst: f64 = 0.0;
    for _ in 0..n {
        let r = rng.uniform_in(4.0, 20.0);
        let c = [rng.uniform_in(30.0, 290.0), rng.uniform_in(30.0, 210.0)];
        let frame = scene.frame(&[(c, r, OBJ)], &mut rng);
        let hit = detect_object(&frame, &bg, &opts).expect("one object");
        let e = dist(hit.centroid, c);
        worst = worst.max(e);
        sq += e * e;
    }
    let rms = (sq / n as f64).sqrt();
    eprintln!("centroid RMS error {rms:.4} px, worst {worst:.4} px over {n} disks");
    assert!(rms < 0.2, "RMS {rms}");
}

#[test]
fn centroid_accuracy_plain_weights() {
    // fill_core = false: plain difference weights, background without dots.
    let scene = Scene::new(320, 240, false);
    let bg = scene.background();
    let mut rng = Rng::seed_from(43);
    let opts = ObjectOptions {
        fill_core: false,
        ..Default::default()
    };
    let n = 60;
    let mut sq = 0.0;
    for _ in 0..n {
        let r = rng.uniform_in(4.0, 20.0);
        let c = [rng.uniform_in(30.0, 290.0), rng.uniform_in(30.0, 210.0)];
        let frame = scene.frame(&[(c, r, OBJ)], &mut rng);
        let hit = detect_object(&frame, &bg, &opts).expect("one object");
        sq += dist(hit.centroid, c).powi(2);
    }
    let rms = (sq / n as f64).sqrt();
    eprintln!("plain weights: centroid RMS error {rms:.4} px over {n} disks");
    assert!(rms < 0.2, "RMS {rms}");
}

#[test]
fn centroid_accuracy_median_background_and_polarity() {
    // Background from the median of frames with the object moving; also a
    // lighter object with Polarity::Lighter and Either.
    let scene = Scene::new(320, 240, false);
    let mut rng = Rng::seed_from(7);
    let imgs: Vec<GrayImage> = (0..9)
        .map(|i| scene.frame(&[([30.0 + 30.0 * i as f64, 120.0], 8.0, OBJ)], &mut rng))
        .collect();
    let bg = median_of_images(&imgs).unwrap();
    for (level, pol) in [
        (OBJ, Polarity::Darker),
        (250.0, Polarity::Lighter),
        (250.0, Polarity::Either),
    ] {
        let opts = ObjectOptions {
            polarity: pol,
            ..Default::default()
        };
        let c = [151.37, 77.81];
        let frame = scene.frame(&[(c, 9.0, level)], &mut rng);
        let hit = detect_object(&frame, &bg, &opts).unwrap();
        assert!(dist(hit.centroid, c) < 0.2, "{pol:?}: {:?}", hit.centroid);
    }
    // Wrong polarity: a lighter object is not seen when looking for darker.
    let opts = ObjectOptions {
        polarity: Polarity::Darker,
        ..Default::default()
    };
    let frame = scene.frame(&[([100.0, 100.0], 9.0, 250.0)], &mut rng);
    assert_eq!(detect_object(&frame, &bg, &opts), Err(NoObject::Missing));
}

#[test]
fn object_over_grid_dot() {
    let scene = Scene::new(320, 240, true);
    let bg = scene.background();
    let mut rng = Rng::seed_from(3);
    let opts = ObjectOptions::default();
    let dot = [100.3, 99.8]; // a grid dot centre
    for (off, r) in [
        ([5.2, 3.1], 10.0),
        ([0.4, -0.3], 8.0),
        ([-9.0, 2.5], 10.5),
        ([7.5, 6.5], 12.0),
    ] {
        let c = [dot[0] + off[0], dot[1] + off[1]];
        let frame = scene.frame(&[(c, r, OBJ)], &mut rng);
        let hit = detect_object(&frame, &bg, &opts).expect("one hit over the dot");
        let e = dist(hit.centroid, c);
        eprintln!("over dot, offset {off:?}, r {r}: error {e:.3} px");
        assert!(e < 0.5, "error {e}");
    }
}

#[test]
fn missing_ambiguous_dark_overexposed() {
    let scene = Scene::new(320, 240, true);
    let bg = scene.background();
    let mut rng = Rng::seed_from(5);
    let opts = ObjectOptions::default();
    let empty = scene.frame(&[], &mut rng);
    assert_eq!(detect_object(&empty, &bg, &opts), Err(NoObject::Missing));
    let two = scene.frame(
        &[([80.0, 80.0], 8.0, OBJ), ([200.0, 150.0], 6.0, OBJ)],
        &mut rng,
    );
    assert_eq!(
        detect_object(&two, &bg, &opts),
        Err(NoObject::Ambiguous { count: 2 })
    );
    let dark = GrayImage::from_pixel(320, 240, image::Luma([5]));
    let e = detect_object(&dark, &bg, &opts).unwrap_err();
    assert!(matches!(e, NoObject::TooDark { .. }), "{e}");
    assert!(e.to_string().contains("too dark"));
    let white = GrayImage::from_pixel(320, 240, image::Luma([255]));
    let e = detect_object(&white, &bg, &opts).unwrap_err();
    assert!(matches!(e, NoObject::Overexposed { .. }), "{e}");
    assert!(e.to_string().contains("overexposed"));
    // ROI: the second object outside the ROI is ignored.
    let opts_roi = ObjectOptions {
        roi: Some(Roi::new(40, 40, 100, 100)),
        ..Default::default()
    };
    let hit = detect_object(&two, &bg, &opts_roi).unwrap();
    assert!(dist(hit.centroid, [80.0, 80.0]) < 0.3);
    assert!(!hit.touches_edge);
    let cut = ObjectOptions {
        roi: Some(Roi::new(80, 40, 100, 100)),
        ..Default::default()
    };
    assert!(detect_object(&two, &bg, &cut).unwrap().touches_edge);
    let bad_roi = ObjectOptions {
        roi: Some(Roi::new(300, 0, 100, 10)),
        ..Default::default()
    };
    assert!(matches!(
        detect_object(&two, &bg, &bad_roi),
        Err(NoObject::RoiOutside { .. })
    ));
    // Size mismatch.
    let small = GrayImage::new(10, 10);
    assert!(matches!(
        detect_object(&small, &bg, &opts),
        Err(NoObject::SizeMismatch { .. })
    ));
    // Fixed thresholds, including an absurd one (no panic).
    let one = scene.frame(&[([120.0, 70.0], 6.0, OBJ)], &mut rng);
    for (level, found) in [(30.0, Some(true)), (1e9, Some(false)), (-5.0, None)] {
        let o = ObjectOptions {
            threshold: Threshold::Fixed(level),
            ..Default::default()
        };
        let r = detect_object(&one, &bg, &o);
        if let Some(found) = found {
            assert_eq!(r.is_ok(), found, "level {level}");
        }
    }
    // Area filter: a tiny speck is not an object.
    let speck = scene.frame(&[([150.0, 150.0], 1.5, OBJ)], &mut rng);
    assert_eq!(detect_object(&speck, &bg, &opts), Err(NoObject::Missing));
}

#[test]
fn non_convex_blob_is_one_component() {
    // A "U" (and a "W") made of overlapping small disks: its arms only join
    // at the bottom, which exercises run merging in the labelling.
    let scene = Scene::new(320, 240, false);
    let bg = scene.background();
    let mut rng = Rng::seed_from(21);
    let mut disks = Vec::new();
    for i in 0..30 {
        let t = i as f64;
        disks.push(([100.0, 60.0 + t], 2.5, OBJ));
        disks.push(([130.0, 60.0 + t], 2.5, OBJ));
        disks.push(([100.0 + t, 90.0], 2.5, OBJ));
    }
    let frame = scene.frame(&disks, &mut rng);
    let hit = detect_object(&frame, &bg, &ObjectOptions::default()).unwrap();
    assert!(hit.area > 300, "{hit:?}");
    assert!((57..=58).contains(&hit.bbox.y), "{hit:?}");
    for i in 0..30 {
        let t = i as f64;
        disks.push(([200.0 + t, 60.0 + (t - 15.0).abs() * 2.0], 2.5, OBJ));
    }
    let frame = scene.frame(&disks, &mut rng);
    assert_eq!(
        detect_object(&frame, &bg, &ObjectOptions::default()),
        Err(NoObject::Ambiguous { count: 2 })
    );
}

/// The interpolated MAD of rounded normal noise recovers its sigma where
/// the integer MAD cannot (2 gray levels: the integer MAD reads 1).
#[test]
fn interpolated_mad_reads_a_small_noise() {
    use super::object::{hist_median, interpolated_median};
    use approx::assert_relative_eq;
    assert_relative_eq!(interpolated_median(&[10, 0], 10), 0.25);
    assert_relative_eq!(interpolated_median(&[10, 20, 10], 40), 1.0);
    let sigma = 2.0;
    let mut rng = Rng::seed_from(9);
    let mut dev = vec![0u32; 64];
    let n = 200_000u64;
    for _ in 0..n {
        dev[(sigma * rng.normal()).round().abs() as usize] += 1;
    }
    // Rounding adds a uniform error of variance 1/12.
    let want = (sigma * sigma + 1.0 / 12.0).sqrt();
    let interpolated = 1.4826 * interpolated_median(&dev, n);
    let integer = 1.4826 * hist_median(&dev, n) as f64;
    eprintln!("sigma {want:.3}: interpolated MAD {interpolated:.3}, integer MAD {integer:.3}");
    // (Uniform spreading within a bin reads a few per cent high.)
    assert_relative_eq!(interpolated, want, max_relative = 0.06);
    assert!((integer - want).abs() > 0.1 * want);
}
