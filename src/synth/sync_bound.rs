//! How well camera 2's sub-frame offset can be known at all from a
//! synthetic scene's object pixels (`bench sync`, docs/design.md §13): a
//! joint fit of a smooth 3D trajectory and the offset to all four pixel
//! coordinates of every logged frame, through the scene's true cameras.
//!
//! **Model.** The path in view is one polynomial of degree `d` in time per
//! vortex coordinate, `X(t) = sum_j a_j tau^j` with `tau` the time scaled
//! to `[-1, 1]` over the exposures; camera 1's frame `k` sees `X(k / fps)`,
//! camera 2's sees `X((k - o) / fps)` ([`super::camera2_time_s`]). The
//! parameters `a` (`3 (d + 1)`) and the offset `o` are fitted by
//! Levenberg-Marquardt (the `levenberg-marquardt` crate) to the pixels,
//! every coordinate with the same noise.
//!
//! **What it gives, per degree.**
//! * The *bound*: `sigma sqrt([(J^T J)^-1]_oo)` at the noise-free fit, the
//!   Cramer-Rao bound on `o` for pixel noise `sigma` per axis when the
//!   path is such a polynomial. The camera-2 pixel's component along the
//!   epipolar line is traded against the depth along camera 1's ray (to
//!   first order a sync shift moves the fitted depth, not the rays'
//!   agreement), so only the rays' miss informs `o`, unless the degree is
//!   too low to make that trade: then the bound is small and the fit is
//!   biased.
//! * The *bias*: the noise-free fit's offset minus the truth, what the
//!   polynomial's misfit of the true path costs.
//! * [`fit_joint_offset`] on the noisy logs, the estimator itself.
//!
//! The true cameras make this an idealised estimator (no grid map, no lens
//! fit): what `track --refine-sync` could reach at best, not what it does.
//! No thesis equation (the study paired whole frames).

use super::{camera2_time_s, scene_frame, Scene, SceneSpec};
use crate::pixel_log::PixelObs;
use crate::Vec3;
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{DMatrix, DVector, Dyn, Owned};

/// Levenberg-Marquardt evaluations per (parameter + 1) of the joint fit
/// (it converges in a few: the start is the truth's polynomial).
const PATIENCE: usize = 100;
/// Step of the central differences of the Jacobian, m (coefficients) and
/// frames (offset).
const STEP_M: f64 = 1e-6;
const STEP_FRAMES: f64 = 1e-5;

/// One observation: camera, camera frame index since the path's start, and
/// the pixel.
#[derive(Debug, Clone, Copy)]
struct Obs {
    camera: usize,
    k: i64,
    px: [f64; 2],
}

/// The result of a joint fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointOffset {
    /// Degree of the path's polynomial.
    pub degree: usize,
    /// Fitted camera-2 offset, frames (camera 2 early when positive).
    pub offset_frames: f64,
    /// `sqrt([(J^T J)^-1]_oo)` at the fit, frames per px of noise.
    pub sigma_per_px: f64,
    /// RMS pixel residual of the fit, px.
    pub rms_px: f64,
}

/// Highest degree [`bound_unbiased_offset`] tries.
pub const MAX_BOUND_DEGREE: usize = 10;
/// A degree holds the path when its bias is below this share of its bound.
pub const UNBIASED_SHARE: f64 = 0.1;

/// The bound of the module at the lowest degree that holds the path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OffsetBound {
    /// The degree: the lowest from 1 up to [`MAX_BOUND_DEGREE`] whose bias
    /// is below [`UNBIASED_SHARE`] of its bound.
    pub degree: usize,
    /// The Cramer-Rao bound on the offset there, frames.
    pub bound_frames: f64,
    /// The noise-free fit's offset minus the truth there, frames.
    pub bias_frames: f64,
    /// The fit's offset on the scene's noisy logs minus the truth, frames.
    pub error_frames: f64,
}

/// The bound at the lowest degree that holds the scene's path for pixel
/// noise `noise_px` (the lower the degree, the tighter the bound: a higher
/// one only adds freedom). `None` when no degree up to
/// [`MAX_BOUND_DEGREE`] holds it (the hung object's three circles).
pub fn bound_unbiased_offset(
    spec: &SceneSpec,
    scene: &Scene,
    noise_px: f64,
) -> Option<OffsetBound> {
    let truth = true_pixel_logs(spec, scene);
    (1..=MAX_BOUND_DEGREE).find_map(|degree| {
        let [bound_frames, bias_frames] = bound_from(spec, scene, &truth, degree, noise_px)?;
        if bias_frames.abs() >= UNBIASED_SHARE * bound_frames {
            return None;
        }
        let logs = [&scene.logs[0][..], &scene.logs[1][..]];
        let fit = fit_joint_offset(spec, scene, logs, degree)?;
        Some(OffsetBound {
            degree,
            bound_frames,
            bias_frames,
            error_frames: fit.offset_frames - spec.camera2_offset_frames,
        })
    })
}

/// The bound and the bias of degree `degree` on `scene`, frames: see the
/// module. `None` when the fit cannot be made (too few observations for
/// the degree, a point behind a camera, a singular fit).
pub fn bound_offset(
    spec: &SceneSpec,
    scene: &Scene,
    degree: usize,
    noise_px: f64,
) -> Option<[f64; 2]> {
    bound_from(spec, scene, &true_pixel_logs(spec, scene), degree, noise_px)
}

/// [`bound_offset`] with the scene's noise-free logs `truth` given.
fn bound_from(
    spec: &SceneSpec,
    scene: &Scene,
    truth: &[Vec<PixelObs>; 2],
    degree: usize,
    noise_px: f64,
) -> Option<[f64; 2]> {
    let fit = fit_joint_offset(spec, scene, [&truth[0], &truth[1]], degree)?;
    Some([
        noise_px * fit.sigma_per_px,
        fit.offset_frames - spec.camera2_offset_frames,
    ])
}

/// The scene's logs with each pixel replaced by its noise-free projection.
pub fn true_pixel_logs(spec: &SceneSpec, scene: &Scene) -> [Vec<PixelObs>; 2] {
    [0, 1].map(|c| {
        scene.logs[c]
            .iter()
            .filter_map(|o| {
                let k = frame_index(spec, c, o.frame)?;
                let p = spec
                    .rig
                    .vortex_to_rig(spec.path.position(exposure_s(spec, c, k)));
                let px = scene.cameras[c].project(p)?;
                Some(PixelObs {
                    u_px: px[0],
                    v_px: px[1],
                    ..*o
                })
            })
            .collect()
    })
}

/// Camera `c`'s frame index since the path's start of its frame `frame`.
fn frame_index(spec: &SceneSpec, c: usize, frame: i64) -> Option<i64> {
    let sync = if c == 0 { spec.sync1 } else { spec.sync2 };
    frame.checked_sub(scene_frame(sync, spec.lead_frames, 0)?)
}

/// Camera-1 time, s, of camera `c`'s frame `k` at the scene's true offset.
fn exposure_s(spec: &SceneSpec, c: usize, k: i64) -> f64 {
    if c == 0 {
        k as f64 / spec.rig.frame_rate_hz
    } else {
        camera2_time_s(spec, k)
    }
}

/// The polynomial path of the module.
struct PathModel {
    degree: usize,
    /// Centre and half-span of the exposures, s.
    t_mid: f64,
    half_span: f64,
    fps: f64,
}

impl PathModel {
    fn position(&self, a: &DVector<f64>, t: f64) -> Vec3 {
        let tau = (t - self.t_mid) / self.half_span;
        let mut p = Vec3::zeros();
        let mut power = 1.0;
        for j in 0..=self.degree {
            for i in 0..3 {
                p[i] += a[3 * j + i] * power;
            }
            power *= tau;
        }
        p
    }

    /// Camera-1 time of camera `c`'s frame `k` at offset `o`, s.
    fn time_s(&self, c: usize, k: i64, o: f64) -> f64 {
        if c == 0 {
            k as f64 / self.fps
        } else {
            (k as f64 - o) / self.fps
        }
    }
}

/// Fit the path and camera 2's offset to `logs` through the scene's true
/// cameras (see the module) by Levenberg-Marquardt, starting from the true
/// offset and the polynomial through the true path. `None` as
/// [`bound_offset`].
pub fn fit_joint_offset(
    spec: &SceneSpec,
    scene: &Scene,
    logs: [&[PixelObs]; 2],
    degree: usize,
) -> Option<JointOffset> {
    let obs: Vec<Obs> = (0..2)
        .flat_map(|c| {
            logs[c].iter().filter_map(move |o| {
                Some(Obs {
                    camera: c,
                    k: frame_index(spec, c, o.frame)?,
                    px: [o.u_px, o.v_px],
                })
            })
        })
        .collect();
    let n_params = 3 * (degree + 1) + 1;
    if 2 * obs.len() <= n_params {
        return None;
    }
    let times: Vec<f64> = obs
        .iter()
        .map(|o| exposure_s(spec, o.camera, o.k))
        .collect();
    let (lo, hi) = times
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), t| {
            (l.min(*t), h.max(*t))
        });
    let model = PathModel {
        degree,
        t_mid: 0.5 * (lo + hi),
        half_span: (0.5 * (hi - lo)).max(f64::EPSILON),
        fps: spec.rig.frame_rate_hz,
    };
    let theta = start_parameters(spec, &model, &times)?;
    let problem = JointFit {
        spec,
        scene,
        obs: &obs,
        model,
        theta,
    };
    let (done, _) = LevenbergMarquardt::new()
        .with_patience(PATIENCE)
        .with_ftol(1e-15)
        .with_xtol(1e-15)
        .with_gtol(1e-15)
        .minimize(problem);
    let residual = done.predict(&done.theta)?;
    let jac = done.jacobian_at(&done.theta)?;
    let inverse = (jac.transpose() * &jac).cholesky()?.inverse();
    let sigma_per_px = inverse[(n_params - 1, n_params - 1)].sqrt();
    let rms_px = (residual.norm_squared() / residual.len() as f64).sqrt();
    let offset_frames = done.theta[n_params - 1];
    (offset_frames.is_finite() && sigma_per_px.is_finite()).then_some(JointOffset {
        degree,
        offset_frames,
        sigma_per_px,
        rms_px,
    })
}

/// The least-squares problem of [`fit_joint_offset`]: parameters the path's
/// coefficients (m) then the offset (frames); residuals predicted minus
/// logged pixels.
struct JointFit<'a> {
    spec: &'a SceneSpec,
    scene: &'a Scene,
    obs: &'a [Obs],
    model: PathModel,
    theta: DVector<f64>,
}

impl JointFit<'_> {
    /// Predicted minus logged pixels at `theta`; `None` when a point falls
    /// behind a camera.
    fn predict(&self, theta: &DVector<f64>) -> Option<DVector<f64>> {
        let n = theta.len();
        let a = theta.rows(0, n - 1).into_owned();
        let o = theta[n - 1];
        let mut out = DVector::zeros(2 * self.obs.len());
        for (r, ob) in self.obs.iter().enumerate() {
            let p = self
                .model
                .position(&a, self.model.time_s(ob.camera, ob.k, o));
            let px = self.scene.cameras[ob.camera].project(self.spec.rig.vortex_to_rig(p))?;
            out[2 * r] = px[0] - ob.px[0];
            out[2 * r + 1] = px[1] - ob.px[1];
        }
        Some(out)
    }

    /// The Jacobian of [`JointFit::predict`] by central differences.
    fn jacobian_at(&self, theta: &DVector<f64>) -> Option<DMatrix<f64>> {
        let n = theta.len();
        let mut jac = DMatrix::zeros(2 * self.obs.len(), n);
        for p in 0..n {
            let h = if p == n - 1 { STEP_FRAMES } else { STEP_M };
            let mut up = theta.clone();
            up[p] += h;
            let mut down = theta.clone();
            down[p] -= h;
            let col = (self.predict(&up)? - self.predict(&down)?) / (2.0 * h);
            jac.set_column(p, &col);
        }
        Some(jac)
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for JointFit<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, p: &DVector<f64>) {
        self.theta.copy_from(p);
    }

    fn params(&self) -> DVector<f64> {
        self.theta.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        self.predict(&self.theta)
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        self.jacobian_at(&self.theta)
    }
}

/// The least-squares polynomial through the true path at `times`, then the
/// true offset.
fn start_parameters(spec: &SceneSpec, model: &PathModel, times: &[f64]) -> Option<DVector<f64>> {
    let cols = model.degree + 1;
    let a = DMatrix::from_fn(times.len(), cols, |r, j| {
        ((times[r] - model.t_mid) / model.half_span).powi(j as i32)
    });
    let b = DMatrix::from_fn(times.len(), 3, |r, i| spec.path.position(times[r])[i]);
    let coef = crate::solve_least_squares(a, &b, 1e-12)?;
    let mut theta = DVector::zeros(3 * cols + 1);
    for j in 0..cols {
        for i in 0..3 {
            theta[3 * j + i] = coef[(j, i)];
        }
    }
    theta[3 * cols] = spec.camera2_offset_frames;
    Some(theta)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synth::generate_scene;
    use crate::synth::path::PathSpec;

    fn spiral(seed: u64, noise_px: f64) -> (SceneSpec, Scene) {
        let spec = SceneSpec {
            path: PathSpec::spiral_default(),
            noise_px,
            seed,
            camera2_offset_frames: 0.37,
            ..SceneSpec::default()
        };
        let scene = generate_scene(&spec).unwrap();
        (spec, scene)
    }

    #[test]
    fn noise_free_pixels_of_a_path_the_model_holds_give_the_true_offset() {
        // The spiral's height is quadratic in time but its turn is not: a
        // high degree holds it to far below a pixel.
        let (spec, scene) = spiral(1, 0.0);
        let [bound, bias] = bound_offset(&spec, &scene, 8, 0.2).unwrap();
        assert!(bias.abs() < 1e-4, "bias {bias}");
        assert!(bound > 0.0 && bound < 0.05, "bound {bound}");
    }

    #[test]
    fn the_lowest_degree_that_holds_the_spiral_is_found_and_a_line_is_refused() {
        let (spec, scene) = spiral(2, 0.2);
        let b = bound_unbiased_offset(&spec, &scene, 0.2).unwrap();
        // Height is quadratic in time and the turn is not: a line or a
        // parabola is biased by far more than the bound.
        assert!(b.degree > 2, "degree {}", b.degree);
        let [bound1, bias1] = bound_offset(&spec, &scene, 1, 0.2).unwrap();
        assert!(bias1.abs() > bound1, "bias {bias1}, bound {bound1}");
        assert!(b.bias_frames.abs() < UNBIASED_SHARE * b.bound_frames);
        assert!(b.error_frames.abs() < 5.0 * b.bound_frames);
    }

    #[test]
    fn the_fit_on_noisy_logs_scatters_about_the_truth_as_the_bound_says() {
        let degree = 7;
        let mut sum2 = 0.0;
        let mut bound2 = 0.0;
        let seeds = 30;
        for seed in 1..=seeds {
            let (spec, scene) = spiral(seed, 0.2);
            let logs = [&scene.logs[0][..], &scene.logs[1][..]];
            let fit = fit_joint_offset(&spec, &scene, logs, degree).unwrap();
            sum2 += (fit.offset_frames - 0.37).powi(2);
            bound2 += (0.2 * fit.sigma_per_px).powi(2);
        }
        let ratio = (sum2 / bound2).sqrt();
        assert!((0.6..1.5).contains(&ratio), "error / bound {ratio}");
    }
}
