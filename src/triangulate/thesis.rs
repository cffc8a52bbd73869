//! The study's closed form, Eq. 2.1-2.10, for the canonical rig: camera 1 at
//! the origin, camera 2 at `(d, 0, 0)`, grid plane `y = l`.
//!
//! `theta1 = atan2(l, d1)` and `theta2 = atan2(l, d - d2)` replace the
//! study's `tan^-1` with its "add pi/2" patch (docs/design.md §5): atan2 is right for
//! `d1 < 0` and `d2 > d` alike. The horizontal distances `r1`, `r2` follow from
//! the sine rule in the triangle camera 1 - camera 2 - object (Eq. 2.3, 2.5,
//! 2.7); heights from the elevation angles `beta1`, `beta2` (Eq. 2.4, 2.6).
//! `x` and `y` from the two cameras coincide exactly; only `z` differs.

use super::{GridHit, TriangulateError, MIN_RAY_ANGLE_RAD};
use crate::Vec3;

/// Result of the closed form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosedForm {
    /// Averaged point (Eq. 2.9, 2.10 and the y equation), rig frame, m.
    pub point: Vec3,
    /// Height from camera 1's elevation, m.
    pub z1: f64,
    /// Height from camera 2's elevation, m.
    pub z2: f64,
}

/// Eq. 2.1-2.10 with baseline `d` and grid distance `l`.
pub fn closed_form(
    d: f64,
    l: f64,
    g1: GridHit,
    g2: GridHit,
) -> Result<ClosedForm, TriangulateError> {
    let (d1, h1, d2, h2) = (g1.d_m, g1.h_m, g2.d_m, g2.h_m);
    let theta1 = l.atan2(d1); // Eq. 2.1
    let theta2 = l.atan2(d - d2); // Eq. 2.2
    let theta_d = std::f64::consts::PI - (theta1 + theta2); // Eq. 2.3
    if theta_d.abs() < MIN_RAY_ANGLE_RAD || theta_d <= 0.0 {
        return Err(TriangulateError::NearParallel {
            angle_deg: theta_d.to_degrees(),
            min_deg: MIN_RAY_ANGLE_RAD.to_degrees(),
        });
    }
    let k = d / theta_d.sin();
    let r1 = k * theta2.sin(); // Eq. 2.5
    let r2 = k * theta1.sin(); // Eq. 2.7
                               // tan(beta1) = h1 / sqrt(l^2 + d1^2) (Eq. 2.4); likewise beta2 (Eq. 2.6).
    let z1 = r1 * h1 / l.hypot(d1);
    let z2 = r2 * h2 / l.hypot(d - d2);
    let x = (r1 * theta1.cos() + d - r2 * theta2.cos()) / 2.0; // Eq. 2.9
    let y = (r1 * theta1.sin() + r2 * theta2.sin()) / 2.0;
    let z = (z1 + z2) / 2.0; // Eq. 2.10
    Ok(ClosedForm {
        point: Vec3::new(x, y, z),
        z1,
        z2,
    })
}
