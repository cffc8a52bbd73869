//! Tests of the grid-dot detector on pictures from the crate's renderer,
//! [`crate::synth::render::render_dots`]: a pinhole camera with radial
//! distortion looking along +y at a dot grid on the plane `y = dist`, turned
//! about the vertical (`tilt_deg`) and rolled about its axis (`roll_deg`).
//! This file holds the scene description and the comparison with the truth;
//! the cases are in [`accuracy`] and [`robustness`].

mod accuracy;
mod robustness;

use super::*;
use crate::synth::camera::PinholeCamera;
use crate::synth::render::raster::bounding_box;
use crate::synth::render::{dot_outline, render_dots, RenderSpec};
use crate::Vec3;
use image::GrayImage;

/// Illumination fall-off of the uneven-lighting cases (the darkest corner
/// gets half the light).
pub(super) const UNEVEN_LIGHT: f64 = 0.5;

/// Camera + grid description.
#[derive(Clone)]
pub(super) struct Scene {
    pub f: f64,
    pub k1: f64,
    pub cx: f64,
    pub cy: f64,
    pub w: u32,
    pub h: u32,
    pub dist: f64,
    pub roll_deg: f64,
    pub tilt_deg: f64,
    pub spacing: f64,
    pub diameter: f64,
    pub cols: (i32, i32),
    pub rows: (i32, i32),
    pub removed: Vec<(i32, i32)>,
    pub offset: [f64; 2],
    pub uneven_light: f64,
    pub noise: f64,
    pub seed: u64,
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
            uneven_light: 0.0,
            noise: 0.0,
            seed: 0x9e37_79b9,
        }
    }
}

/// One rendered dot: lattice index, true area centroid and bounding box.
#[derive(Debug, Clone, Copy)]
pub(super) struct Truth {
    pub a: i32,
    pub b: i32,
    pub u: f64,
    pub v: f64,
    pub bbox: [f64; 4],
}

impl Scene {
    /// The camera: it turns about the vertical through the grid point in
    /// front of it (the board turned by `tilt_deg`), then rolls.
    pub fn camera(&self) -> PinholeCamera {
        let (st, ct) = self.tilt_deg.to_radians().sin_cos();
        let (sr, cr) = self.roll_deg.to_radians().sin_cos();
        let (right, down, forward) = ([ct, -st, 0.0], [0.0, 0.0, -1.0], [st, ct, 0.0]);
        let mix = |p: f64, a: [f64; 3], q: f64, b: [f64; 3]| {
            [
                p * a[0] + q * b[0],
                p * a[1] + q * b[1],
                p * a[2] + q * b[2],
            ]
        };
        PinholeCamera {
            centre_m: Vec3::new(-self.dist * st, self.dist * (1.0 - ct), 0.0),
            axes: [
                Vec3::from(mix(cr, right, -sr, down)),
                Vec3::from(mix(sr, right, cr, down)),
                Vec3::from(forward),
            ],
            f_px: self.f,
            cx_px: self.cx,
            cy_px: self.cy,
            k1: self.k1,
            k2: 0.0,
            decentre: [0.0, 0.0],
            width_px: self.w,
            height_px: self.h,
        }
    }

    fn spec(&self) -> RenderSpec {
        RenderSpec {
            dot_diameter_m: self.diameter,
            background: 220,
            dot_level: 40,
            noise_sigma: self.noise,
            uneven_light: self.uneven_light,
            seed: self.seed,
            ..RenderSpec::default()
        }
    }

    /// Grid coordinates of lattice node `(a, b)`, m.
    fn grid_m(&self, a: i32, b: i32) -> [f64; 2] {
        [
            self.offset[0] + f64::from(a) * self.spacing,
            self.offset[1] + f64::from(b) * self.spacing,
        ]
    }

    pub fn render(&self) -> (GrayImage, Vec<Truth>) {
        let mut nodes = Vec::new();
        for a in self.cols.0..=self.cols.1 {
            for b in self.rows.0..=self.rows.1 {
                if !self.removed.contains(&(a, b)) {
                    nodes.push((a, b));
                }
            }
        }
        let dots: Vec<[f64; 2]> = nodes.iter().map(|&(a, b)| self.grid_m(a, b)).collect();
        let cam = self.camera();
        let (img, drawn) = render_dots(&cam, self.dist, &dots, &self.spec(), self.seed).unwrap();
        let truth = drawn
            .iter()
            .map(|d| {
                let k = dots
                    .iter()
                    .position(|g| g[0] == d.d_m && g[1] == d.h_m)
                    .unwrap();
                let poly = dot_outline(&cam, self.dist, d.d_m, d.h_m, self.diameter).unwrap();
                let bb = bounding_box(&poly);
                Truth {
                    a: nodes[k].0,
                    b: nodes[k].1,
                    u: d.centroid_px[0],
                    v: d.centroid_px[1],
                    bbox: bb,
                }
            })
            .collect();
        (img, truth)
    }
}

/// Summary of a comparison with the truth.
#[derive(Debug)]
pub(super) struct Check {
    pub rms_px: f64,
    #[allow(dead_code)] // printed through Debug
    pub max_px: f64,
    pub placed: usize,
    pub expected: usize,
}

/// Dots whose bbox lies at least `margin` px inside the image.
pub(super) fn inside(t: &Truth, s: &Scene, margin: f64) -> bool {
    t.bbox[0] >= margin
        && t.bbox[1] >= margin
        && t.bbox[2] <= f64::from(s.w) - margin
        && t.bbox[3] <= f64::from(s.h) - margin
}

/// The true dot nearest `(u, v)`.
pub(super) fn nearest(truth: &[Truth], u: f64, v: f64) -> Truth {
    *truth
        .iter()
        .min_by(|p, q| {
            (p.u - u)
                .hypot(p.v - v)
                .total_cmp(&(q.u - u).hypot(q.v - v))
        })
        .unwrap()
}

/// Matches every placed dot to its true dot, asserts no wrong (column, row)
/// and that every fully visible dot is placed.
pub(super) fn check(det: &GridDetection, truth: &[Truth], s: &Scene) -> Check {
    let mut offset: Option<(i32, i32)> = None;
    let (mut se, mut max) = (0.0, 0.0f64);
    for d in &det.dots {
        let t = nearest(truth, d.u_px, d.v_px);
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

pub(super) fn opts_at(u: f64, v: f64) -> GridDetectOptions {
    GridDetectOptions {
        anchor_px: [u, v],
        ..GridDetectOptions::default()
    }
}

pub(super) fn run(s: &Scene) -> (GridDetection, Vec<Truth>, Check) {
    let (img, truth) = s.render();
    let t = truth.iter().find(|t| inside(t, s, 2.0)).unwrap();
    let det = detect_grid(&img, &opts_at(t.u, t.v)).unwrap();
    let ch = check(&det, &truth, s);
    (det, truth, ch)
}

/// A rolled, turned (12 deg), noisy 1000 x 660 view of a 17 x 11 grid.
pub(super) fn rotated(roll: f64) -> Scene {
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
