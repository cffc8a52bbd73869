//! Propagating grid-point uncertainty through triangulation to a 3D
//! covariance (first order; not in the study, docs/design.md §5).
//!
//! Each camera's pixel covariance `S_px` (isotropic `sigma^2 I` from
//! `--pixel-sigma` or the log's `sigma_px`, plus any extra term such as
//! [`sync_covariance_px2`]) becomes a grid covariance `J S_px J^T + m I`
//! through the map's Jacobian `J` and model variance `m`
//! ([`crate::gridmap::GridMapper::map_with_jacobian`]). The two grid
//! covariances then pass through the triangulation: `C = T G T^T` with `T`
//! the 3x4 Jacobian of the triangulated point in `(d1, h1, d2, h2)`, by
//! central differences of [`GRID_STEP_M`]. The rig-to-vortex transform is a
//! translation, so `C` holds in the vortex frame too.
//!
//! **Uncertain sync.** A fractional sync offset known to `sigma_frames`
//! moves a camera's pixel along its image velocity `v` (px/frame); its
//! covariance is `sigma_frames^2 v v^T` ([`sync_covariance_px2`]), added to
//! that camera's `S_px`. `track` adds it to camera 2 with the refined
//! sync's uncertainty (or `--sync-sigma`), `v` from the interpolant's
//! derivative ([`crate::track::interpolate::Interpolated`]).
//!
//! Left to callers: choosing the pixel sigmas and reporting the result.

use super::{triangulate, GridHit, Method, TriangulateError};
use crate::rig::Rig;
use crate::Mat3;
use nalgebra::{Matrix2, Matrix3x4, Matrix4};

/// Central-difference step of the triangulation Jacobian, m.
pub const GRID_STEP_M: f64 = 1e-6;

/// The pixel covariance of a sync offset known to `sigma_frames` for a
/// pixel moving at `velocity_px_per_frame`: `sigma^2 v v^T`, px^2.
pub fn sync_covariance_px2(sigma_frames: f64, velocity_px_per_frame: [f64; 2]) -> Matrix2<f64> {
    let v = nalgebra::Vector2::from(velocity_px_per_frame);
    v * v.transpose() * sigma_frames * sigma_frames
}

/// Grid covariance, m^2, of a pixel covariance `pixel_px2` through the map
/// Jacobian `j` (m/px), plus `model_m2` per axis.
pub fn grid_covariance_m2(
    j: &Matrix2<f64>,
    pixel_px2: &Matrix2<f64>,
    model_m2: f64,
) -> Matrix2<f64> {
    j * pixel_px2 * j.transpose() + Matrix2::identity() * model_m2
}

/// Covariance of the triangulated point, m^2, from the two grid hits and
/// their grid covariances.
pub fn point_covariance_m2(
    rig: &Rig,
    method: Method,
    hits: [GridHit; 2],
    grid_m2: [Matrix2<f64>; 2],
) -> Result<Mat3, TriangulateError> {
    let x = [hits[0].d_m, hits[0].h_m, hits[1].d_m, hits[1].h_m];
    let at = |x: [f64; 4]| {
        triangulate(
            rig,
            method,
            GridHit {
                d_m: x[0],
                h_m: x[1],
            },
            GridHit {
                d_m: x[2],
                h_m: x[3],
            },
        )
        .map(|t| t.point_rig_m)
    };
    let mut t = Matrix3x4::zeros();
    for k in 0..4 {
        let (mut hi, mut lo) = (x, x);
        hi[k] += GRID_STEP_M;
        lo[k] -= GRID_STEP_M;
        let d = (at(hi)? - at(lo)?) / (2.0 * GRID_STEP_M);
        t.set_column(k, &d);
    }
    let mut g = Matrix4::zeros();
    g.fixed_view_mut::<2, 2>(0, 0).copy_from(&grid_m2[0]);
    g.fixed_view_mut::<2, 2>(2, 2).copy_from(&grid_m2[1]);
    Ok(t * g * t.transpose())
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn depth_uncertainty_grows_as_the_baseline_shrinks_relative_to_range() {
        let rig = Rig::thesis();
        let p = crate::Vec3::new(0.75, 3.0, 0.4);
        let hit = |c: crate::Vec3| {
            let t = (rig.grid_distance_m - c[1]) / (p[1] - c[1]);
            let q = c + (p - c) * t;
            GridHit {
                d_m: q[0],
                h_m: q[2],
            }
        };
        let hits = [hit(rig.camera1_rig_m), hit(rig.camera2_rig_m)];
        let s = Matrix2::identity() * 1e-6; // 1 mm per grid axis
        let c = point_covariance_m2(&rig, Method::Midpoint, hits, [s, s]).unwrap();
        // Monte Carlo: the scatter of points from perturbed hits matches.
        let mut rng = crate::rng::Rng::seed_from(5);
        let t0 = triangulate(&rig, Method::Midpoint, hits[0], hits[1])
            .unwrap()
            .point_rig_m;
        let n = 4000;
        let mut var = [0.0; 3];
        for _ in 0..n {
            let mut h = hits;
            for g in &mut h {
                g.d_m += 1e-3 * rng.normal();
                g.h_m += 1e-3 * rng.normal();
            }
            let q = triangulate(&rig, Method::Midpoint, h[0], h[1])
                .unwrap()
                .point_rig_m
                - t0;
            for k in 0..3 {
                var[k] += q[k] * q[k] / f64::from(n);
            }
        }
        for k in 0..3 {
            assert_relative_eq!(var[k].sqrt(), c[(k, k)].sqrt(), max_relative = 0.05);
        }
        // Depth is worse than sideways.
        assert!(c[(1, 1)] > 4.0 * c[(0, 0)]);
        let v = sync_covariance_px2(0.5, [2.0, 0.0]);
        assert_relative_eq!(v[(0, 0)], 1.0);
        assert_relative_eq!(v[(1, 1)], 0.0);
    }
}
