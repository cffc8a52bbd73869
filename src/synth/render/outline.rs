//! Projected outline polygons: a grid dot's circle on the grid plane and a
//! sphere's limb circle, each as [`OUTLINE_POINTS`] points through
//! [`PinholeCamera::project`] (distortion included).
//!
//! No thesis equation: the limb circle is plain geometry (the tangent cone
//! from the camera centre). Rasterising the polygons is the caller's
//! ([`super::raster`]).

use super::super::camera::PinholeCamera;
use crate::{normalize_finite, Vec3};
use std::f64::consts::PI;

/// Points on each projected outline.
pub const OUTLINE_POINTS: usize = 128;

/// Projected outline of a circle of `radius_m` centred at `centre` in the
/// plane spanned by the unit vectors `e1`, `e2`; `None` when a point does not
/// project.
fn circle_outline(
    cam: &PinholeCamera,
    centre: Vec3,
    e1: Vec3,
    e2: Vec3,
    radius_m: f64,
) -> Option<Vec<[f64; 2]>> {
    (0..OUTLINE_POINTS)
        .map(|k| {
            let t = 2.0 * PI * k as f64 / OUTLINE_POINTS as f64;
            let p = centre + (e1 * (radius_m * t.cos()) + e2 * (radius_m * t.sin()));
            cam.project(p)
        })
        .collect()
}

/// Projected outline of a grid dot of diameter `diameter_m` at grid
/// coordinates `(d, h)` on the plane `y = l` (rig frame), or `None` when any
/// of it does not project.
pub fn dot_outline(
    cam: &PinholeCamera,
    grid_distance_m: f64,
    d_m: f64,
    h_m: f64,
    diameter_m: f64,
) -> Option<Vec<[f64; 2]>> {
    circle_outline(
        cam,
        Vec3::new(d_m, grid_distance_m, h_m),
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(0.0, 0.0, 1.0),
        0.5 * diameter_m,
    )
}

/// Projected silhouette of a sphere of diameter `diameter_m` centred at
/// `centre_rig_m`: the image of its limb circle, where the tangent cone from
/// the camera centre `C` touches it. With `d = |P - C|` and `R` the radius
/// the limb circle is centred at `P - R^2/d w` (`w` the unit view direction)
/// with radius `R sqrt(1 - R^2/d^2)`, perpendicular to `w`. `None` when the
/// camera is inside the sphere or a point does not project.
pub fn sphere_outline(
    cam: &PinholeCamera,
    centre_rig_m: Vec3,
    diameter_m: f64,
) -> Option<Vec<[f64; 2]>> {
    let r = 0.5 * diameter_m;
    let v = centre_rig_m - cam.centre_m;
    let d = v.norm();
    if d.is_nan() || d <= r {
        return None;
    }
    let w = normalize_finite(v)?;
    // Any axis not along w seeds the perpendicular pair.
    let seed = if w[2].abs() < 0.9 {
        Vec3::z()
    } else {
        Vec3::x()
    };
    let e1 = normalize_finite(w.cross(&seed))?;
    let e2 = w.cross(&e1);
    let q = centre_rig_m - w * (r * r / d);
    let rho = r * (1.0 - (r * r) / (d * d)).sqrt();
    circle_outline(cam, q, e1, e2, rho)
}
