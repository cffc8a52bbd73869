//! Tests on synthetic pictures from a test-only renderer: a pinhole camera
//! with radial distortion looking along +y at a dot grid on a plane.

use super::*;
use image::{GrayImage, Luma};
use proptest::prelude::*;

const N_POLY: usize = 64;
const SUPER: usize = 8;

/// Camera + grid description.
#[derive(Clone)]
struct Scene {
    f: f64,
    k1: f64,
    cx: f64,
    cy: f64,
    w: u32,
    h: u32,
    dist: f64,
    roll_deg: f64,
    tilt_deg: f64,
    spacing: f64,
    diameter: f64,
    cols: (i32, i32),
    rows: (i32, i32),
    removed: Vec<(i32, i32)>,
    offset: [f64; 2],
    bg: f64,
    fg: f64,
    gradient: Option<(f64, f64)>,
    noise: f64,
}

impl Default for Scene {
    fn default() -> Self {
        Self {
            f: 1700.0,
            k1: -0.08,
            cx: 960.0,
            cy: 540.0,
            w: 1920,
            h: 1080,
            dist: 4.2,
            roll_deg: 0.0,
            tilt_deg: 0.0,
            spacing: 0.127,
            diameter: 0.05,
            cols: (-16, 16),
            rows: (-9, 9),
            removed: Vec::new(),
            offset: [0.013, -0.021],
            bg: 220.0,
            fg: 40.0,
            gradient: None,
            noise: 0.0,
        }
    }
}

/// One rendered dot: lattice index and true area centroid.
#[derive(Debug, Clone, Copy)]
struct Truth {
    a: i32,
    b: i32,
    u: f64,
    v: f64,
    bbox: [f64; 4],
}

impl Scene {
    fn project(&self, x: f64, z: f64) -> [f64; 2] {
        let (st, ct) = self.tilt_deg.to_radians().sin_cos();
        let (xc, yc, zc) = (x * ct, -z, self.dist + x * st);
        let (sr, cr) = self.roll_deg.to_radians().sin_cos();
        let (xr, yr) = (cr * xc - sr * yc, sr * xc + cr * yc);
        let (xn, yn) = (xr / zc, yr / zc);
        let fac = 1.0 + self.k1 * (xn * xn + yn * yn);
        [self.cx + self.f * xn * fac, self.cy + self.f * yn * fac]
    }

    fn render(&self) -> (GrayImage, Vec<Truth>) {
        let (w, h) = (self.w as usize, self.h as usize);
        let mut cover = vec![0.0f64; w * h];
        let mut truth = Vec::new();
        for a in self.cols.0..=self.cols.1 {
            for b in self.rows.0..=self.rows.1 {
                if self.removed.contains(&(a, b)) {
                    continue;
                }
                let (x0, z0) = (
                    self.offset[0] + f64::from(a) * self.spacing,
                    self.offset[1] + f64::from(b) * self.spacing,
                );
                let r = 0.5 * self.diameter;
                let poly: Vec<[f64; 2]> = (0..N_POLY)
                    .map(|k| {
                        let t = 2.0 * std::f64::consts::PI * k as f64 / N_POLY as f64;
                        self.project(x0 + r * t.cos(), z0 + r * t.sin())
                    })
                    .collect();
                let (mut ar, mut sx, mut sy) = (0.0, 0.0, 0.0);
                for k in 0..N_POLY {
                    let (p, q) = (poly[k], poly[(k + 1) % N_POLY]);
                    let c = p[0] * q[1] - q[0] * p[1];
                    ar += c;
                    sx += (p[0] + q[0]) * c;
                    sy += (p[1] + q[1]) * c;
                }
                let (u, v) = (sx / (3.0 * ar), sy / (3.0 * ar));
                let bbox = poly
                    .iter()
                    .fold([f64::MAX, f64::MAX, f64::MIN, f64::MIN], |m, p| {
                        [
                            m[0].min(p[0]),
                            m[1].min(p[1]),
                            m[2].max(p[0]),
                            m[3].max(p[1]),
                        ]
                    });
                truth.push(Truth { a, b, u, v, bbox });
                let rmin = poly
                    .iter()
                    .map(|p| (p[0] - u).hypot(p[1] - v))
                    .fold(f64::MAX, f64::min)
                    * (std::f64::consts::PI / N_POLY as f64).cos();
                let rmax = poly
                    .iter()
                    .map(|p| (p[0] - u).hypot(p[1] - v))
                    .fold(0.0, f64::max);
                let px0 = bbox[0].floor().max(0.0) as usize;
                let py0 = bbox[1].floor().max(0.0) as usize;
                let px1 = (bbox[2].ceil().max(0.0) as usize).min(w);
                let py1 = (bbox[3].ceil().max(0.0) as usize).min(h);
                for py in py0..py1 {
                    for px in px0..px1 {
                        let (fx, fy) = (px as f64 + 0.5, py as f64 + 0.5);
                        let dc = (fx - u).hypot(fy - v);
                        let c = if dc + 0.75 < rmin {
                            1.0
                        } else if dc - 0.75 > rmax {
                            0.0
                        } else {
                            let mut inside = 0;
                            for sy in 0..SUPER {
                                for sx in 0..SUPER {
                                    let x = px as f64 + (sx as f64 + 0.5) / SUPER as f64;
                                    let y = py as f64 + (sy as f64 + 0.5) / SUPER as f64;
                                    if point_in_poly(&poly, x, y) {
                                        inside += 1;
                                    }
                                }
                            }
                            f64::from(inside) / (SUPER * SUPER) as f64
                        };
                        let cell = &mut cover[py * w + px];
                        *cell = (*cell + c).min(1.0);
                    }
                }
            }
        }
        let mut rng = Lcg(0x9e37_79b9_7f4a_7c15);
        let img = GrayImage::from_fn(self.w, self.h, |x, y| {
            let c = cover[y as usize * w + x as usize];
            let mut val = self.bg - (self.bg - self.fg) * c;
            if let Some((g0, g1)) = self.gradient {
                let t = (f64::from(x) / f64::from(self.w) + f64::from(y) / f64::from(self.h)) * 0.5;
                val *= g0 + (g1 - g0) * t;
            }
            val += self.noise * rng.gauss();
            Luma([val.round().clamp(0.0, 255.0) as u8])
        });
        (img, truth)
    }
}

fn point_in_poly(poly: &[[f64; 2]], x: f64, y: f64) -> bool {
    let mut inside = false;
    let n = poly.len();
    let mut j = n - 1;
    for i in 0..n {
        let (pi, pj) = (poly[i], poly[j]);
        if (pi[1] > y) != (pj[1] > y) && x < (pj[0] - pi[0]) * (y - pi[1]) / (pj[1] - pi[1]) + pi[0]
        {
            inside = !inside;
        }
        j = i;
    }
    inside
}

struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn gauss(&mut self) -> f64 {
        let (a, b) = (self.next(), self.next());
        (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
    }
}

/// Summary of a comparison with the truth.
#[derive(Debug)]
struct Check {
    rms_px: f64,
    #[allow(dead_code)] // printed through Debug
    max_px: f64,
    placed: usize,
    expected: usize,
}

/// Dots whose bbox lies at least `margin` px inside the image.
fn inside(t: &Truth, s: &Scene, margin: f64) -> bool {
    t.bbox[0] >= margin
        && t.bbox[1] >= margin
        && t.bbox[2] <= f64::from(s.w) - margin
        && t.bbox[3] <= f64::from(s.h) - margin
}

/// Matches every placed dot to its true dot, asserts no wrong (column, row)
/// and that every fully visible dot is placed.
fn check(det: &GridDetection, truth: &[Truth], s: &Scene) -> Check {
    let mut offset: Option<(i32, i32)> = None;
    let (mut se, mut max) = (0.0, 0.0f64);
    for d in &det.dots {
        let t = truth
            .iter()
            .min_by(|p, q| {
                (p.u - d.u_px)
                    .hypot(p.v - d.v_px)
                    .total_cmp(&(q.u - d.u_px).hypot(q.v - d.v_px))
            })
            .unwrap();
        let e = (t.u - d.u_px).hypot(t.v - d.v_px);
        assert!(
            e < 1.0,
            "dot at ({:.1},{:.1}) is {e:.2} px from the truth",
            d.u_px,
            d.v_px
        );
        se += e * e;
        max = max.max(e);
        let o = (d.column - t.a, d.row - t.b);
        match offset {
            None => offset = Some(o),
            Some(o0) => assert_eq!(
                o, o0,
                "wrong lattice index at ({:.1},{:.1})",
                d.u_px, d.v_px
            ),
        }
    }
    let expected: Vec<&Truth> = truth.iter().filter(|t| inside(t, s, 2.0)).collect();
    for t in &expected {
        assert!(
            det.dots
                .iter()
                .any(|d| (t.u - d.u_px).hypot(t.v - d.v_px) < 1.0),
            "visible dot ({},{}) at ({:.1},{:.1}) not placed; rejected near: {:?}",
            t.a,
            t.b,
            t.u,
            t.v,
            det.rejected
                .iter()
                .filter(|r| (r.u_px - t.u).hypot(r.v_px - t.v) < 5.0)
                .collect::<Vec<_>>()
        );
    }
    let n = det.dots.len().max(1) as f64;
    Check {
        rms_px: (se / n).sqrt(),
        max_px: max,
        placed: det.dots.len(),
        expected: expected.len(),
    }
}

fn opts_at(u: f64, v: f64) -> GridDetectOptions {
    GridDetectOptions {
        anchor_px: [u, v],
        ..GridDetectOptions::default()
    }
}

fn run(s: &Scene) -> (GridDetection, Vec<Truth>, Check) {
    let (img, truth) = s.render();
    let t = truth.iter().find(|t| inside(t, s, 2.0)).unwrap();
    let det = detect_grid(&img, &opts_at(t.u, t.v)).unwrap();
    let ch = check(&det, &truth, s);
    (det, truth, ch)
}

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

/// Upper-left crop of the full frame (strong barrel distortion there).
fn crop(s: Scene, w: u32, h: u32) -> Scene {
    Scene { w, h, ..s }
}

#[test]
fn small_dots_8px() {
    // 0.02 m dots at 4.2 m: 8 px; 0.075 m spacing: 30 px
    let s = crop(
        Scene {
            diameter: 0.02,
            spacing: 0.075,
            cols: (-14, 2),
            rows: (0, 9),
            noise: 2.0,
            ..Scene::default()
        },
        1000,
        560,
    );
    let (_, _, ch) = run(&s);
    println!("8 px: {ch:?}");
    assert!(ch.expected > 100 && ch.placed == ch.expected);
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

fn rotated(roll: f64) -> Scene {
    Scene {
        roll_deg: roll,
        tilt_deg: 12.0,
        cols: (-8, 8),
        rows: (-5, 5),
        cx: 500.0,
        cy: 330.0,
        w: 1000,
        h: 660,
        noise: 2.0,
        ..Scene::default()
    }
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
        gradient: Some((0.5, 1.2)),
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
        ..rotated(4.0)
    };
    let (ia, ta) = a.render();
    let (ib, tb) = b.render();
    let img = GrayImage::from_fn(ia.width(), ia.height(), |x, y| {
        Luma([ia.get_pixel(x, y)[0].min(ib.get_pixel(x, y)[0])])
    });
    let mut truth = ta;
    truth.extend(tb.into_iter().filter(|t| t.a != 0));
    let det = detect_grid(&img, &opts_at(500.0, 330.0)).unwrap();
    let ch = check(&det, &truth, &a);
    assert!(ch.placed == ch.expected && ch.expected > 100, "{ch:?}");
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
        let tr = truth
            .iter()
            .min_by(|p, q| {
                (p.u - d.u_px)
                    .hypot(p.v - d.v_px)
                    .total_cmp(&(q.u - d.u_px).hypot(q.v - d.v_px))
            })
            .unwrap();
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

#[test]
fn overlay_has_marks() {
    let s = Scene {
        cols: (-12, 12),
        rows: (-8, 8),
        gradient: Some((0.5, 1.2)),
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
    let mut rng = Lcg(7);
    let noise = GrayImage::from_fn(300, 200, |_, _| Luma([(rng.next() * 255.0) as u8]));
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
        let mut rng = Lcg(seed);
        let img = if blocky {
            let cells: Vec<u8> = (0..64).map(|_| if rng.next() < 0.3 { 20 } else { 230 }).collect();
            GrayImage::from_fn(w, h, |x, y| Luma([cells[((x / 5) % 8 + 8 * ((y / 5) % 8)) as usize]]))
        } else {
            GrayImage::from_fn(w, h, |_, _| Luma([(rng.next() * 255.0) as u8]))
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
        ..base.clone()
    };
    let (ia, truth) = base.render();
    let (ib, te) = extra.render();
    let img = GrayImage::from_fn(ia.width(), ia.height(), |x, y| {
        Luma([ia.get_pixel(x, y)[0].min(ib.get_pixel(x, y)[0])])
    });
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
