//! Do the propagated 3D uncertainties cover the truth? Random points in the
//! volume both synthetic cameras see get Gaussian pixel noise; each is
//! mapped (hybrid map), triangulated (midpoint) and given its covariance by
//! [`crate::triangulate::uncertainty`] with the true pixel sigma. The share
//! of true points inside their 95 % error ellipsoid, and the ratio of the
//! actual scatter to the stated sigmas per axis, measure the propagation.
//! Left to callers: judging the figures.

use super::lens_check::LensCheckError;
use super::score::sample_pixel_pairs;
use super::{generate_scene, SceneSpec};
use crate::gridmap::{GridMapper, MapMode};
use crate::rng::Rng;
use crate::triangulate::uncertainty::{grid_covariance_m2, point_covariance_m2};
use crate::triangulate::{triangulate, GridHit, Method};
use nalgebra::Matrix2;

/// 95 % quantile of the chi-square distribution with 3 degrees of freedom.
pub const CHI2_3DOF_95: f64 = 7.814_727_903_251_178;

/// Coverage figures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coverage {
    /// Points scored.
    pub points: usize,
    /// Share of true points inside their 95 % ellipsoid.
    pub inside_95: f64,
    /// Per axis (x, y, z): RMS error / RMS stated sigma.
    pub scatter_over_sigma: [f64; 3],
}

/// Coverage of `n` random points of `spec`'s volume with `noise_px` pixel
/// noise (seeded).
pub fn measure_coverage(
    spec: &SceneSpec,
    n: usize,
    noise_px: f64,
    seed: u64,
) -> Result<Coverage, LensCheckError> {
    let scene = generate_scene(spec)?;
    let rig = &spec.rig;
    let grids = [
        GridMapper::build_for_camera(&scene.grids[0], rig.camera1_rig_m, rig.grid_distance_m)?,
        GridMapper::build_for_camera(&scene.grids[1], rig.camera2_rig_m, rig.grid_distance_m)?,
    ];
    let mut rng = Rng::seed_from(seed);
    let pairs = sample_pixel_pairs(&scene.cameras, rig, n, seed);
    let px = Matrix2::identity() * noise_px * noise_px;
    let hit = |p: &crate::gridmap::GridPoint| GridHit {
        d_m: p.d_m,
        h_m: p.h_m,
    };
    let (mut inside, mut err2, mut var) = (0usize, [0.0; 3], [0.0; 3]);
    for (a, b) in &pairs {
        let clean = [
            grids[0].map(MapMode::Hybrid, a[0], a[1])?,
            grids[1].map(MapMode::Hybrid, b[0], b[1])?,
        ];
        let truth = triangulate(rig, Method::Midpoint, hit(&clean[0]), hit(&clean[1]))?.point_rig_m;
        let noisy = [a, b].map(|p| {
            [
                p[0] + noise_px * rng.normal(),
                p[1] + noise_px * rng.normal(),
            ]
        });
        let mut covs = [Matrix2::zeros(); 2];
        let mut hits = [hit(&clean[0]); 2];
        for k in 0..2 {
            let (g, j) = grids[k].map_with_jacobian(MapMode::Hybrid, noisy[k][0], noisy[k][1])?;
            covs[k] = grid_covariance_m2(&j, &px, grids[k].model_variance_m2(MapMode::Hybrid, &g));
            hits[k] = hit(&g);
        }
        let p = triangulate(rig, Method::Midpoint, hits[0], hits[1])?.point_rig_m;
        let c = point_covariance_m2(rig, Method::Midpoint, hits, covs)?;
        let e = p - truth;
        if let Some(ci) = c.try_inverse() {
            inside += usize::from((e.transpose() * ci * e)[(0, 0)] <= CHI2_3DOF_95);
        }
        for k in 0..3 {
            err2[k] += e[k] * e[k];
            var[k] += c[(k, k)];
        }
    }
    let m = pairs.len().max(1) as f64;
    Ok(Coverage {
        points: pairs.len(),
        inside_95: inside as f64 / m,
        scatter_over_sigma: [0, 1, 2].map(|k| (err2[k] / var[k]).sqrt()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stated_sigmas_cover_the_truth() {
        let c = measure_coverage(&SceneSpec::default(), 200, 0.5, 3).unwrap();
        println!("coverage: {c:?}");
        assert_eq!(c.points, 200);
        assert!((0.90..=0.99).contains(&c.inside_95), "{c:?}");
        for r in c.scatter_over_sigma {
            assert!((0.8..=1.2).contains(&r), "{c:?}");
        }
    }
}
