//! Fitting a [`LensModel`] to one camera's grid dots.
//!
//! 1. **Closed-form start** (Zhang's planar method with the centre known).
//!    With `X - C = M (d, h, 1)^T`, `M = [e_x, e_z, (0, l, 0) - C]`, the
//!    inverse of the global homography `G` (grid -> pixel) is `K R M` up to
//!    scale, so `A = G M^-1 ~ K R`. `A A^T ~ K K^T`, and the Cholesky factor
//!    of its inverse is `K^-T`; then `R` is `K^-1 A` scaled to determinant 1
//!    and made orthonormal by SVD. `f` is the mean of `K`'s two focal
//!    entries, distortion starts at 0.
//! 2. **Levenberg-Marquardt** (the `levenberg-marquardt` crate on nalgebra)
//!    on the pixel residuals of all dots, over `f`, `cx`, `cy`, a rotation
//!    vector `w` (`R = exp(w) R0`), `k1`, `k2`, `p1`, `p2`. The Jacobian is
//!    by central differences.
//!
//! Left to callers: deciding whether the fit is good enough to use.

use super::LensModel;
use crate::gridmap::{GridDot, Homography};
use crate::{Mat3, Vec3, SVD_MAX_ITERATIONS};
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{DMatrix, DVector, Dyn, Owned, Rotation3};
use thiserror::Error;

/// Fewest dots the lens model is fitted to: 10 parameters need 5 dots, and
/// a 4 x 4 patch is the least that shows the distortion's curvature.
pub const MIN_LENS_DOTS: usize = 16;
/// Central-difference step of the (unit-scaled) parameters.
const FD_STEP: f64 = 1e-7;
/// Residual, px, given to a dot that the trial model puts behind the camera.
pub(super) const BEHIND_RESIDUAL_PX: f64 = 1e6;
/// Levenberg-Marquardt evaluations per (parameter + 1).
const PATIENCE: usize = 200;

/// Why no lens model was fitted.
#[derive(Debug, Clone, Error, PartialEq)]
pub enum LensError {
    /// The map was built without the camera's centre.
    #[error("no camera centre was given, so no lens model was fitted")]
    NoCentre,
    /// Fewer dots than [`MIN_LENS_DOTS`].
    #[error(
        "{count} grid dots are too few for the lens model (it needs at least {MIN_LENS_DOTS})"
    )]
    TooFewDots {
        /// Dots given.
        count: usize,
    },
    /// The closed-form start failed.
    #[error("the lens model has no closed-form start: {what}")]
    Degenerate {
        /// What failed.
        what: &'static str,
    },
    /// The fitted model does not reproduce the dots (a dot maps to no
    /// grid point).
    #[error("the fitted lens model does not invert at a grid dot")]
    NotInvertible,
}

/// A fitted lens model and its residuals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LensFit {
    /// The model.
    pub model: LensModel,
    /// RMS reprojection error over the dots, px.
    pub rms_px: f64,
    /// Largest reprojection error, px.
    pub max_px: f64,
    /// RMS of the dots' pixels mapped back to the grid against their grid
    /// coordinates, mm.
    pub dot_rms_mm: f64,
    /// Largest such residual, mm.
    pub dot_max_mm: f64,
}

/// Fit the lens model of a camera at `centre_m` (rig frame) looking at the
/// grid plane `y = grid_distance_m`, from its dots and global homography
/// (pixel -> grid).
pub fn fit_lens(
    dots: &[GridDot],
    global: &Homography,
    centre_m: Vec3,
    grid_distance_m: f64,
) -> Result<LensFit, LensError> {
    if dots.len() < MIN_LENS_DOTS {
        return Err(LensError::TooFewDots { count: dots.len() });
    }
    let start = closed_form(global, centre_m, grid_distance_m)?;
    let problem = DotFit {
        dots,
        base: start,
        scale: start.f_px,
        layout: lens_layout,
        p: DVector::from_vec(vec![
            1.0,
            start.cx_px / start.f_px,
            start.cy_px / start.f_px,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ]),
    };
    let (done, _report) = minimize(problem);
    let model = done.model(&done.p);
    residuals_of(model, dots, global)
}

/// Levenberg-Marquardt on `problem` to the tightest tolerances, at most
/// [`PATIENCE`] evaluations per (parameter + 1).
pub(super) fn minimize(
    problem: DotFit<'_>,
) -> (DotFit<'_>, levenberg_marquardt::MinimizationReport<f64>) {
    LevenbergMarquardt::new()
        .with_patience(PATIENCE)
        .with_ftol(1e-15)
        .with_xtol(1e-15)
        .with_gtol(1e-15)
        .minimize(problem)
}

/// Reprojection and back-mapped residuals of `model` at the dots.
fn residuals_of(
    model: LensModel,
    dots: &[GridDot],
    global: &Homography,
) -> Result<LensFit, LensError> {
    let (mut px2, mut px_max, mut mm2, mut mm_max) = (0.0, 0.0_f64, 0.0, 0.0_f64);
    for g in dots {
        let (p, _) = model
            .project([g.d_m, g.h_m])
            .ok_or(LensError::NotInvertible)?;
        let e = (p[0] - g.u_px).hypot(p[1] - g.v_px);
        px2 += e * e;
        px_max = px_max.max(e);
        let guess = global
            .apply([g.u_px, g.v_px])
            .ok_or(LensError::NotInvertible)?;
        let hit = model
            .map_pixel(g.u_px, g.v_px, guess)
            .ok_or(LensError::NotInvertible)?;
        let e = (hit.dh[0] - g.d_m).hypot(hit.dh[1] - g.h_m) * 1e3;
        mm2 += e * e;
        mm_max = mm_max.max(e);
    }
    let n = dots.len() as f64;
    Ok(LensFit {
        model,
        rms_px: (px2 / n).sqrt(),
        max_px: px_max,
        dot_rms_mm: (mm2 / n).sqrt(),
        dot_max_mm: mm_max,
    })
}

/// The distortion-free model that reproduces the global homography.
fn closed_form(
    global: &Homography,
    centre_m: Vec3,
    grid_distance_m: f64,
) -> Result<LensModel, LensError> {
    let degenerate = |what| LensError::Degenerate { what };
    let h = Mat3::from_row_slice(&global.matrix());
    let g = h
        .try_inverse()
        .ok_or(degenerate("the global homography is singular"))?;
    let c = centre_m;
    let m = Mat3::new(
        1.0,
        0.0,
        -c[0],
        0.0,
        0.0,
        grid_distance_m - c[1],
        0.0,
        1.0,
        -c[2],
    );
    let minv = m
        .try_inverse()
        .ok_or(degenerate("the camera centre lies on the grid plane"))?;
    let a = g * minv;
    let s_inv = (a * a.transpose())
        .try_inverse()
        .ok_or(degenerate("the homography has rank below 3"))?;
    let l = s_inv
        .cholesky()
        .ok_or(degenerate("the homography gives no positive intrinsics"))?
        .l();
    let k_inv = l.transpose();
    let mut k = k_inv
        .try_inverse()
        .ok_or(degenerate("the intrinsics are singular"))?;
    k /= k[(2, 2)];
    let b = k
        .try_inverse()
        .ok_or(degenerate("the intrinsics are singular"))?
        * a;
    let lambda = b.determinant().cbrt();
    if !(lambda.is_finite() && lambda != 0.0) {
        return Err(degenerate("the rotation has zero scale"));
    }
    let svd = (b / lambda)
        .try_svd(true, true, f64::EPSILON, SVD_MAX_ITERATIONS)
        .ok_or(degenerate("the rotation's SVD did not converge"))?;
    let (Some(u), Some(vt)) = (svd.u, svd.v_t) else {
        return Err(degenerate("the rotation's SVD did not converge"));
    };
    let rotation = u * vt;
    let f_px = 0.5 * (k[(0, 0)] + k[(1, 1)]);
    if !(f_px > 0.0 && f_px.is_finite()) {
        return Err(degenerate("the focal length is not positive"));
    }
    Ok(LensModel {
        centre_m,
        grid_distance_m,
        rotation,
        f_px,
        cx_px: k[(0, 2)],
        cy_px: k[(1, 2)],
        k1: 0.0,
        k2: 0.0,
        p1: 0.0,
        p2: 0.0,
    })
}

/// The lens fit's parameter layout: unit-scaled
/// `[f, cx, cy] / scale, w, k1, k2, p1, p2`, the rotation `exp(w) R0`.
fn lens_layout(base: &LensModel, scale: f64, p: &DVector<f64>) -> LensModel {
    let w = Rotation3::from_scaled_axis(Vec3::new(p[3], p[4], p[5]));
    LensModel {
        rotation: w.matrix() * base.rotation,
        f_px: p[0] * scale,
        cx_px: p[1] * scale,
        cy_px: p[2] * scale,
        k1: p[6],
        k2: p[7],
        p1: p[8],
        p2: p[9],
        ..*base
    }
}

/// A lens model fitted to grid dots by their pixel residuals: the dots,
/// the start, the parameters, and the layout that turns parameters into a
/// model ([`lens_layout`] for [`fit_lens`]; the free-centre one of
/// [`super::resection`]). Residuals and their central-difference Jacobian
/// are the same for every layout.
pub(super) struct DotFit<'a> {
    /// The dots fitted.
    pub dots: &'a [GridDot],
    /// The start model (what the layout leaves fixed).
    pub base: LensModel,
    /// Scale of the pixel-sized parameters (the start's `f`).
    pub scale: f64,
    /// The current parameters.
    pub p: DVector<f64>,
    /// Parameters to model.
    pub layout: fn(&LensModel, f64, &DVector<f64>) -> LensModel,
}

impl DotFit<'_> {
    /// The model of parameters `p`.
    pub fn model(&self, p: &DVector<f64>) -> LensModel {
        (self.layout)(&self.base, self.scale, p)
    }

    /// Pixel residuals `(u, v)` per dot of the model of `p`
    /// ([`BEHIND_RESIDUAL_PX`] for a dot behind the camera).
    pub fn residuals_at(&self, p: &DVector<f64>) -> DVector<f64> {
        let model = self.model(p);
        let mut r = DVector::zeros(2 * self.dots.len());
        for (k, g) in self.dots.iter().enumerate() {
            let (e0, e1) = match model.project([g.d_m, g.h_m]) {
                Some((q, _)) => (q[0] - g.u_px, q[1] - g.v_px),
                None => (BEHIND_RESIDUAL_PX, BEHIND_RESIDUAL_PX),
            };
            r[2 * k] = e0;
            r[2 * k + 1] = e1;
        }
        r
    }

    /// Central-difference Jacobian of the residuals at `p`.
    pub fn jacobian_at(&self, p: &DVector<f64>) -> DMatrix<f64> {
        let n = p.len();
        let mut j = DMatrix::zeros(2 * self.dots.len(), n);
        for c in 0..n {
            let (mut hi, mut lo) = (p.clone(), p.clone());
            hi[c] += FD_STEP;
            lo[c] -= FD_STEP;
            let d = (self.residuals_at(&hi) - self.residuals_at(&lo)) / (2.0 * FD_STEP);
            j.set_column(c, &d);
        }
        j
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for DotFit<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, p: &DVector<f64>) {
        self.p.copy_from(p);
    }

    fn params(&self) -> DVector<f64> {
        self.p.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        Some(self.residuals_at(&self.p))
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        Some(self.jacobian_at(&self.p))
    }
}
