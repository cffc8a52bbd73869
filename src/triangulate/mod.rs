//! Two grid points, one per camera, to one 3D point (study Eq. 2.1-2.10,
//! docs/design.md §5).
//!
//! Each camera's ray runs from its projection centre through the grid point
//! where it sees the object. Two methods:
//!
//! * [`Method::Midpoint`] (default): the midpoint of the shortest segment
//!   between the two rays, for any rig ([`midpoint`]).
//! * [`Method::Thesis`]: the study's closed form, which solves with
//!   `(d1, d2, h1)` and `(d1, d2, h2)` and averages, with its `d1 < 0` /
//!   `d2 > d` patch replaced by `atan2` ([`thesis`]). It holds only on the
//!   canonical rig (cameras at one height and depth).
//!
//! Both report the rays' closest distance (`miss`); the closed form also
//! reports `z1 - z2`. Near-parallel rays and rays that meet behind a camera are
//! errors. Mapping pixels to grid points is [`crate::gridmap`]'s job; frames and
//! vortex coordinates are [`crate::track`]'s.

pub mod midpoint;
pub mod thesis;
pub mod uncertainty;

use crate::rig::Rig;
use crate::Vec3;
use thiserror::Error;

/// Smallest angle between the two rays, rad, that is accepted (0.1°).
/// Below it depth is ill-conditioned: a 0.1 px error moves the point by metres.
pub const MIN_RAY_ANGLE_RAD: f64 = 1.745e-3;

/// Triangulation method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// Midpoint of the common perpendicular of the two rays.
    #[default]
    Midpoint,
    /// The study's closed form (Eq. 2.1-2.10 with atan2), canonical rig only.
    Thesis,
}

impl Method {
    /// The name used on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            Method::Midpoint => "midpoint",
            Method::Thesis => "thesis",
        }
    }
}

/// One grid point seen by one camera: `(d_g, h_g)`, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridHit {
    /// Grid coordinate along the baseline, m.
    pub d_m: f64,
    /// Grid coordinate upward, m.
    pub h_m: f64,
}

/// A triangulated point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Triangulated {
    /// The point, rig frame, m.
    pub point_rig_m: Vec3,
    /// Closest distance between the rays, m.
    pub miss_m: f64,
    /// `z1 - z2` of the closed form, m (None for the midpoint method).
    pub z_spread_m: Option<f64>,
}

/// Why two rays give no point.
#[derive(Debug, Error, PartialEq)]
pub enum TriangulateError {
    /// The rays are (nearly) parallel.
    #[error("the two rays are {angle_deg:.4}° apart (minimum {min_deg:.2}°): the object is too far away or on the baseline")]
    NearParallel {
        /// Angle between them, degrees.
        angle_deg: f64,
        /// The threshold, degrees.
        min_deg: f64,
    },
    /// The closest points lie behind a camera.
    #[error("the rays come closest behind camera {camera}: the grid points do not see one object")]
    BehindCamera {
        /// 1 or 2.
        camera: u8,
    },
    /// The closed form was asked for on a rig it does not hold for.
    #[error("the study's closed form needs the canonical rig (camera 1 at the origin, camera 2 at (d, 0, 0)); use the midpoint method")]
    NotCanonical,
    /// A non-finite input or result.
    #[error("non-finite grid coordinates or result (d1 {d1}, h1 {h1}, d2 {d2}, h2 {h2})")]
    NotFinite {
        /// Camera 1 d.
        d1: f64,
        /// Camera 1 h.
        h1: f64,
        /// Camera 2 d.
        d2: f64,
        /// Camera 2 h.
        h2: f64,
    },
}

crate::error::input_fault_always!(TriangulateError);

/// Triangulate the grid hits of camera 1 and camera 2 with `method`.
pub fn triangulate(
    rig: &Rig,
    method: Method,
    g1: GridHit,
    g2: GridHit,
) -> Result<Triangulated, TriangulateError> {
    if ![g1.d_m, g1.h_m, g2.d_m, g2.h_m]
        .iter()
        .all(|v| v.is_finite())
    {
        return Err(TriangulateError::NotFinite {
            d1: g1.d_m,
            h1: g1.h_m,
            d2: g2.d_m,
            h2: g2.h_m,
        });
    }
    let ray = midpoint::closest_points(
        rig.camera1_rig_m,
        rig.grid_point_rig(g1.d_m, g1.h_m),
        rig.camera2_rig_m,
        rig.grid_point_rig(g2.d_m, g2.h_m),
    )?;
    match method {
        Method::Midpoint => Ok(Triangulated {
            point_rig_m: ray.midpoint,
            miss_m: ray.miss_m,
            z_spread_m: None,
        }),
        Method::Thesis => {
            if !rig.is_canonical() {
                return Err(TriangulateError::NotCanonical);
            }
            let t = thesis::closed_form(rig.baseline_m, rig.grid_distance_m, g1, g2)?;
            Ok(Triangulated {
                point_rig_m: t.point,
                miss_m: ray.miss_m,
                z_spread_m: Some(t.z1 - t.z2),
            })
        }
    }
}

#[cfg(test)]
mod tests;
