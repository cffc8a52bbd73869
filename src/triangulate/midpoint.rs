//! The general method: the shortest segment between the rays
//! camera 1 -> grid point 1 and camera 2 -> grid point 2; its midpoint is the
//! object, its length the `miss` figure (docs/design.md §5).

use super::{TriangulateError, MIN_RAY_ANGLE_RAD};
use crate::Vec3;

/// The common perpendicular of two rays.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosestPoints {
    /// Midpoint of the shortest segment, m.
    pub midpoint: Vec3,
    /// Its length, m.
    pub miss_m: f64,
}

/// Closest points of ray `c1 -> p1` and ray `c2 -> p2`.
pub fn closest_points(
    c1: Vec3,
    p1: Vec3,
    c2: Vec3,
    p2: Vec3,
) -> Result<ClosestPoints, TriangulateError> {
    let a = p1 - c1;
    let b = p2 - c2;
    let w0 = c1 - c2;
    let aa = a.dot(&a);
    let bb = b.dot(&b);
    let ab = a.dot(&b);
    let denom = aa * bb - ab * ab;
    // sin^2 of the angle between the rays.
    let sin2 = denom / (aa * bb);
    let min_sin = MIN_RAY_ANGLE_RAD.sin();
    if sin2.is_nan() || sin2 < min_sin * min_sin {
        let angle_deg = sin2.max(0.0).sqrt().asin().to_degrees();
        return Err(TriangulateError::NearParallel {
            angle_deg: if angle_deg.is_finite() {
                angle_deg
            } else {
                0.0
            },
            min_deg: MIN_RAY_ANGLE_RAD.to_degrees(),
        });
    }
    let d = a.dot(&w0);
    let e = b.dot(&w0);
    let s = (ab * e - bb * d) / denom;
    let t = (aa * e - ab * d) / denom;
    if s <= 0.0 {
        return Err(TriangulateError::BehindCamera { camera: 1 });
    }
    if t <= 0.0 {
        return Err(TriangulateError::BehindCamera { camera: 2 });
    }
    let q1 = c1 + (a * s);
    let q2 = c2 + (b * t);
    Ok(ClosestPoints {
        midpoint: (q1 + q2) * 0.5,
        miss_m: (q1 - q2).norm(),
    })
}
