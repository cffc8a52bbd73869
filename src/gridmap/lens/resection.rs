//! Where the camera is, from its grid alone: a planar resection with the
//! projection centre free (docs/design.md §4), to check the rig file and
//! the grid's anchor against each other.
//!
//! [`super::fit_lens`] takes the centre from the rig file and frees the
//! principal point and the tangential distortion. For a camera facing the
//! grid nearly square on, moving the camera parallel to the grid and moving
//! the principal point shift the grid's image alike, so that fit absorbs a
//! wrong centre, or a grid anchored a few dots off, into the principal point
//! and still reproduces the dots. Here the centre is free and the principal
//! point is held by the radial distortion alone: the model is the lens
//! model's with `p1 = p2 = 0`, so the centre of the radial distortion is the
//! principal point. Levenberg-Marquardt (the `levenberg-marquardt` crate)
//! fits, from the lens fit, the centre `C`, a rotation vector, `f`, `cx`,
//! `cy`, `k1` and `k2` to the dots' pixels.
//!
//! The centre's covariance is `s^2 (J^T J)^-1` at the solution, with `s^2`
//! the residual variance (`SSR / (2N - 11)`), so a model that does not fit
//! the lens (a decentred or tangential lens) widens it rather than
//! pretending. A lens with little radial distortion cannot tell a moved
//! camera from a moved principal point: the covariance then is large (or
//! the normal matrix singular: [`Resection::sigma_m`] infinite) and the
//! check says so instead of warning. No thesis equation: the study measured
//! its camera positions by tape.
//!
//! Left to callers: comparing the centre with the rig file, and what to do
//! about a difference.

use super::fit::{minimize, DotFit, BEHIND_RESIDUAL_PX};
use super::{LensError, LensModel};
use crate::gridmap::GridDot;
use crate::Vec3;
use nalgebra::{DMatrix, DVector, Rotation3};

/// Parameters of the resection: centre (3), rotation vector (3), `f`,
/// `cx`, `cy` (scaled by the start's `f`), `k1`, `k2`.
const PARAMS: usize = 11;

/// A camera centre estimated from its grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Resection {
    /// The centre, rig frame, m.
    pub centre_m: Vec3,
    /// Its covariance, m^2 (every entry infinite when the dots cannot fix
    /// it).
    pub covariance_m2: nalgebra::Matrix3<f64>,
    /// Principal point of the free-centre model, px.
    pub principal_px: [f64; 2],
    /// RMS pixel residual of the free-centre model, px.
    pub rms_px: f64,
    /// Dots used.
    pub dots: usize,
}

impl Resection {
    /// Standard uncertainty of the centre per axis, m.
    pub fn sigma_m(&self) -> Vec3 {
        self.covariance_m2.diagonal().map(|v| v.max(0.0).sqrt())
    }

    /// Standard uncertainty of the centre along `direction` (any length;
    /// 0 for a zero vector), m.
    pub fn sigma_along_m(&self, direction: &Vec3) -> f64 {
        match crate::normalize_finite(*direction) {
            Some(u) => (u.transpose() * self.covariance_m2 * u)[0].max(0.0).sqrt(),
            None => 0.0,
        }
    }
}

/// The free-centre layout of the module: centre (m), rotation vector,
/// `f`, `cx`, `cy` (scaled), `k1`, `k2`; no tangential distortion.
fn free_centre_layout(base: &LensModel, scale: f64, p: &DVector<f64>) -> LensModel {
    let w = Rotation3::from_scaled_axis(Vec3::new(p[3], p[4], p[5]));
    LensModel {
        centre_m: Vec3::new(p[0], p[1], p[2]),
        rotation: w.matrix() * base.rotation,
        f_px: p[6] * scale,
        cx_px: p[7] * scale,
        cy_px: p[8] * scale,
        k1: p[9],
        k2: p[10],
        p1: 0.0,
        p2: 0.0,
        ..*base
    }
}

/// Resect the camera whose grid dots are `dots`, starting from its lens
/// fit `start` (whose centre is the rig file's).
///
/// # Errors
/// [`LensError::TooFewDots`] below [`super::MIN_LENS_DOTS`];
/// [`LensError::NotInvertible`] when the solution puts a dot behind the
/// camera.
pub fn resect_camera(dots: &[GridDot], start: &LensModel) -> Result<Resection, LensError> {
    if dots.len() < super::MIN_LENS_DOTS {
        return Err(LensError::TooFewDots { count: dots.len() });
    }
    let scale = start.f_px;
    let c = start.centre_m;
    let problem = DotFit {
        dots,
        base: *start,
        scale,
        layout: free_centre_layout,
        p: DVector::from_vec(vec![
            c[0],
            c[1],
            c[2],
            0.0,
            0.0,
            0.0,
            1.0,
            start.cx_px / scale,
            start.cy_px / scale,
            start.k1,
            start.k2,
        ]),
    };
    let (done, _report) = minimize(problem);
    let model = done.model(&done.p);
    let r = done.residuals_at(&done.p);
    if r.iter().any(|e| e.abs() >= BEHIND_RESIDUAL_PX) {
        return Err(LensError::NotInvertible);
    }
    let m = r.len();
    let ssr = r.norm_squared();
    let j = done.jacobian_at(&done.p);
    Ok(Resection {
        centre_m: model.centre_m,
        covariance_m2: centre_covariance(&j, ssr, m),
        principal_px: [model.cx_px, model.cy_px],
        rms_px: (ssr / (m / 2) as f64).sqrt(),
        dots: dots.len(),
    })
}

/// `s^2 (J^T J)^-1` restricted to the centre (the first three parameters);
/// infinite when the normal matrix is singular.
fn centre_covariance(j: &DMatrix<f64>, ssr: f64, m: usize) -> nalgebra::Matrix3<f64> {
    let singular = nalgebra::Matrix3::repeat(f64::INFINITY);
    let dof = m.saturating_sub(PARAMS);
    if dof == 0 {
        return singular;
    }
    let s2 = ssr / dof as f64;
    let normal = j.transpose() * j;
    match normal.try_inverse() {
        Some(inv) if inv.iter().all(|v| v.is_finite()) => {
            nalgebra::Matrix3::from_fn(|r, c| s2 * inv[(r, c)])
        }
        _ => singular,
    }
}

/// Both cameras' maps of `spec`'s scene with every grid dot's `d` moved
/// by `shift_m` (the grid anchored `shift_m` off), for tests.
#[cfg(test)]
pub(crate) fn build_shifted_grids(
    spec: &crate::synth::SceneSpec,
    shift_m: f64,
) -> [crate::gridmap::GridMapper; 2] {
    let scene = crate::synth::generate_scene(spec).unwrap();
    let centres = [spec.rig.camera1_rig_m, spec.rig.camera2_rig_m];
    [0, 1].map(|k| {
        let dots: Vec<GridDot> = scene.grids[k]
            .iter()
            .map(|g| GridDot {
                d_m: g.d_m + shift_m,
                ..*g
            })
            .collect();
        crate::gridmap::GridMapper::build_for_camera(&dots, centres[k], spec.rig.grid_distance_m)
            .unwrap()
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synth::SceneSpec;
    use approx::assert_relative_eq;

    /// Each camera of `spec`'s scene resected from its grid with `d`
    /// shifted by `shift_m`, against the rig's centres.
    fn resect_scene(spec: &SceneSpec, shift_m: f64) -> [(Resection, Vec3); 2] {
        let centres = [spec.rig.camera1_rig_m, spec.rig.camera2_rig_m];
        let grids = build_shifted_grids(spec, shift_m);
        [0, 1].map(|k| (grids[k].report().resection.unwrap(), centres[k]))
    }

    #[test]
    fn noise_free_grids_give_the_true_centre_and_a_shifted_grid_a_shifted_one() {
        let spec = SceneSpec::default();
        for (r, c) in resect_scene(&spec, 0.0) {
            assert!((r.centre_m - c).norm() < 1e-6, "{r:?}");
            assert!(r.rms_px < 1e-6, "{r:?}");
        }
        // A grid anchored two dots (0.254 m) to the left of the truth reads
        // as a camera 0.254 m to the right, even though the lens fit with
        // the rig's centre bends to follow it.
        for (r, c) in resect_scene(&spec, 0.254) {
            let d = r.centre_m - c;
            assert_relative_eq!(d[0], 0.254, epsilon = 1e-6);
            assert!(d[1].abs() < 1e-6 && d[2].abs() < 1e-6, "{r:?}");
        }
    }

    #[test]
    fn noisy_dots_give_a_centre_within_its_stated_sigma() {
        let spec = SceneSpec {
            grid_noise_px: 0.05,
            ..SceneSpec::default()
        };
        for (r, c) in resect_scene(&spec, 0.0) {
            let d = r.centre_m - c;
            let sigma = r.sigma_m();
            // A few mm, and within 4 sigma on every axis.
            assert!(d.norm() < 0.01, "{r:?}");
            for k in 0..3 {
                assert!(sigma[k] > 0.0 && sigma[k] < 0.01, "{r:?}");
                assert!(d[k].abs() < 4.0 * sigma[k], "axis {k}: {r:?}");
            }
            assert_relative_eq!(r.rms_px, 0.05 * 2f64.sqrt(), max_relative = 0.25);
        }
    }
}
