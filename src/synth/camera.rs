//! A pinhole camera with radial distortion, for synthetic scenes.
//!
//! Projection: the rig-frame point goes to camera coordinates
//! `(right, down, forward)`, to normalised image coordinates
//! `x = right / forward`, `y = down / forward`, is distorted radially by
//! `1 + k1 r^2 + k2 r^4` with `r^2 = x^2 + y^2`, and lands on pixel
//! `(cx + f x', cy + f y')`. `k1 < 0` is barrel distortion. A decentred
//! lens distorts about `(x0, y0)` instead of the principal point:
//! `x' = x + (x - x0) (k1 rc^2 + k2 rc^4)`, `rc` the distance from it, a
//! distortion the usual radial-tangential lens model only approximates.

use crate::{normalize_finite, Vec3};

/// A calibrated pinhole camera.
#[derive(Debug, Clone, PartialEq)]
pub struct PinholeCamera {
    /// Projection centre, rig frame, m.
    pub centre_m: Vec3,
    /// Camera axes in the rig frame: right, down, forward (rows of the
    /// world-to-camera rotation).
    pub axes: [Vec3; 3],
    /// Focal length, px.
    pub f_px: f64,
    /// Principal point column, px.
    pub cx_px: f64,
    /// Principal point row, px.
    pub cy_px: f64,
    /// First radial distortion coefficient (normalised coordinates).
    pub k1: f64,
    /// Second radial distortion coefficient.
    pub k2: f64,
    /// Centre of the radial distortion in normalised image coordinates
    /// (`[0, 0]`: the principal point).
    pub decentre: [f64; 2],
    /// Image width, px.
    pub width_px: u32,
    /// Image height, px.
    pub height_px: u32,
}

impl PinholeCamera {
    /// A camera at `centre` looking at `target` with `z` up, principal point
    /// at the image centre. `None` when the view direction is vertical or
    /// zero.
    #[allow(clippy::too_many_arguments)]
    pub fn look_at(
        centre: Vec3,
        target: Vec3,
        f_px: f64,
        width_px: u32,
        height_px: u32,
        k1: f64,
        k2: f64,
    ) -> Option<PinholeCamera> {
        let forward = normalize_finite(target - centre)?;
        let right = normalize_finite(forward.cross(&Vec3::z()))?;
        let down = forward.cross(&right);
        Some(PinholeCamera {
            centre_m: centre,
            axes: [right, down, forward],
            f_px,
            cx_px: f64::from(width_px) / 2.0,
            cy_px: f64::from(height_px) / 2.0,
            k1,
            k2,
            decentre: [0.0, 0.0],
            width_px,
            height_px,
        })
    }

    /// Pixel of a rig-frame point, or `None` behind the camera or outside the
    /// radius where the distortion model is one-to-one.
    pub fn project(&self, p: Vec3) -> Option<[f64; 2]> {
        let q = p - self.centre_m;
        let z = self.axes[2].dot(&q);
        if z <= 1e-9 {
            return None;
        }
        let x = self.axes[0].dot(&q) / z;
        let y = self.axes[1].dot(&q) / z;
        let [x0, y0] = self.decentre;
        let (xc, yc) = (x - x0, y - y0);
        let r2 = xc * xc + yc * yc;
        // Past the radius where r (1 + k1 r^2 + k2 r^4) stops growing, the
        // model folds far-off points back into the image: outside the lens.
        if 1.0 + 3.0 * self.k1 * r2 + 5.0 * self.k2 * r2 * r2 <= 0.0 {
            return None;
        }
        let k = self.k1 * r2 + self.k2 * r2 * r2;
        Some([
            self.cx_px + self.f_px * (x * (1.0 + k) - x0 * k),
            self.cy_px + self.f_px * (y * (1.0 + k) - y0 * k),
        ])
    }

    /// True when the pixel is inside the image, `margin` px from its edges.
    pub fn in_image(&self, px: [f64; 2], margin: f64) -> bool {
        px[0] >= margin
            && px[1] >= margin
            && px[0] <= f64::from(self.width_px) - margin
            && px[1] <= f64::from(self.height_px) - margin
    }
}

/// Focal length of [`hd_camera_at_origin`], px.
#[cfg(test)]
pub(crate) const TEST_FOCAL_PX: f64 = 1700.0;
/// Radial distortion `k1` of [`hd_camera_at_origin`].
#[cfg(test)]
pub(crate) const TEST_K1: f64 = -0.08;

/// A 1920x1080 test camera at the origin looking at `target`, with
/// [`TEST_FOCAL_PX`] and [`TEST_K1`] (tests only).
#[cfg(test)]
pub(crate) fn hd_camera_at_origin(target: Vec3) -> Option<PinholeCamera> {
    PinholeCamera::look_at(
        Vec3::zeros(),
        target,
        TEST_FOCAL_PX,
        1920,
        1080,
        TEST_K1,
        0.0,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn target_projects_to_the_principal_point_and_axes_are_orthonormal() {
        let cam = hd_camera_at_origin(Vec3::new(0.9, 3.0, 0.4)).unwrap();
        let px = cam.project(Vec3::new(0.9, 3.0, 0.4)).unwrap();
        assert_relative_eq!(px[0], 960.0, epsilon = 1e-9);
        assert_relative_eq!(px[1], 540.0, epsilon = 1e-9);
        for i in 0..3 {
            for j in 0..3 {
                let e = if i == j { 1.0 } else { 0.0 };
                assert_relative_eq!(cam.axes[i].dot(&cam.axes[j]), e, epsilon = 1e-12);
            }
        }
        // Up in the world is up in the image (smaller v).
        let above = cam.project(Vec3::new(0.9, 3.0, 0.6)).unwrap();
        assert!(above[1] < px[1]);
        // Right in the world (+x) is right in the image.
        let right = cam.project(Vec3::new(1.1, 3.0, 0.4)).unwrap();
        assert!(right[0] > px[0]);
        assert!(cam.project(Vec3::new(0.0, -1.0, 0.0)).is_none());
    }
}
