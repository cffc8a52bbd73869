//! The stereo rig: camera positions, grid plane and frame rate (study
//! section 2.1.1-2.1.2, docs/design.md §2-§3).
//!
//! The rig frame has its origin at the canonical camera-1 position, `x`
//! along the baseline, `y` toward the grid plane `y = l`, `z` up. The study's
//! rig has camera 1 at the origin and camera 2 at `(d, 0, 0)`; a user's rig may
//! put each camera anywhere in front of the grid (`camera1_rig_m`,
//! `camera2_rig_m`). This module validates the values and converts between the
//! rig and vortex frames; reading the TOML file is [`crate::rig::read_rig`].

pub mod file;
pub use file::{read_rig, read_rig_source, RigFileError};

use crate::io::toml_error::{exact_three, exact_three_opt};
use crate::value_text::show_value;
use crate::Vec3;
use serde::Deserialize;
use thiserror::Error;

/// Smallest distance, m, between a camera and the grid plane, or between the
/// two cameras, that the rig accepts.
pub const MIN_RIG_DISTANCE_M: f64 = 1e-3;
/// Largest distance or coordinate, m, the rig accepts (100 m: a laboratory
/// rig is a few metres across).
pub const MAX_RIG_DISTANCE_M: f64 = 100.0;
/// Lowest camera frame rate accepted, Hz.
pub const MIN_FRAME_RATE_HZ: f64 = 1.0;
/// Highest camera frame rate accepted, Hz (1 MHz, beyond high-speed cameras).
pub const MAX_FRAME_RATE_HZ: f64 = 1e6;

/// A validated stereo rig.
#[derive(Debug, Clone, PartialEq)]
pub struct Rig {
    /// Camera frame rate, Hz (both cameras).
    pub frame_rate_hz: f64,
    /// The study's `d`: baseline between the cameras along `x`, m.
    pub baseline_m: f64,
    /// The study's `l`: distance from the rig origin to the grid plane, m.
    pub grid_distance_m: f64,
    /// Camera 1's position in the vortex frame, m.
    pub camera1_in_vortex_m: Vec3,
    /// Camera 1's projection centre in the rig frame, m.
    pub camera1_rig_m: Vec3,
    /// Camera 2's projection centre in the rig frame, m.
    pub camera2_rig_m: Vec3,
}

/// The TOML shape of a rig file (`calibration/rig.toml`). Unknown keys are
/// rejected.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigToml {
    /// Camera frame rate, Hz.
    pub frame_rate_hz: f64,
    /// Baseline `d`, m.
    pub baseline_m: f64,
    /// Grid distance `l`, m.
    pub grid_distance_m: f64,
    /// Camera 1 in the vortex frame, m.
    #[serde(deserialize_with = "exact_three")]
    pub camera1_in_vortex_m: [f64; 3],
    /// Camera 1 in the rig frame, m (default `[0, 0, 0]`).
    #[serde(default, deserialize_with = "exact_three_opt")]
    pub camera1_rig_m: Option<[f64; 3]>,
    /// Camera 2 in the rig frame, m (default `[baseline_m, 0, 0]`).
    #[serde(default, deserialize_with = "exact_three_opt")]
    pub camera2_rig_m: Option<[f64; 3]>,
}

/// A rig value that is out of range.
#[derive(Debug, Error, PartialEq)]
pub enum RigError {
    /// A value that must be finite and positive is not.
    #[error("key `{key}` = {} must be a finite number greater than zero", show_value(*value))]
    NotPositive {
        /// TOML key.
        key: &'static str,
        /// Offending value.
        value: f64,
    },
    /// A value outside its physical range.
    #[error(transparent)]
    OutOfRange(#[from] crate::error::OutOfRange),
    /// A non-finite coordinate.
    #[error("key `{key}` has a non-finite component {}", show_value(*value))]
    NotFinite {
        /// TOML key.
        key: &'static str,
        /// Offending value.
        value: f64,
    },
    /// A camera on or behind the grid plane.
    #[error("camera {camera} is at y = {} m, not in front of the grid plane y = {} m", show_value(*y_m), show_value(*grid_m))]
    CameraBehindGrid {
        /// 1 or 2.
        camera: u8,
        /// Camera depth.
        y_m: f64,
        /// Grid distance.
        grid_m: f64,
    },
    /// Two cameras at one place.
    #[error("the two cameras are {} m apart; a stereo rig needs them apart", show_value(*distance_m))]
    CamerasCoincide {
        /// Their distance.
        distance_m: f64,
    },
}

impl RigError {
    /// The key whose value is at fault, when one is.
    pub fn key(&self) -> Option<&'static str> {
        match self {
            RigError::NotPositive { key, .. } | RigError::NotFinite { key, .. } => Some(key),
            RigError::OutOfRange(r) => Some(r.what),
            RigError::CameraBehindGrid { .. } | RigError::CamerasCoincide { .. } => None,
        }
    }
}

fn check_positive(key: &'static str, value: f64) -> Result<f64, RigError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(RigError::NotPositive { key, value })
    }
}

/// `value` within `[min, max]` `unit`, else [`RigError::OutOfRange`].
fn check_range(
    key: &'static str,
    value: f64,
    range: (f64, f64),
    unit: &'static str,
) -> Result<f64, RigError> {
    Ok(crate::error::check_range(key, value, range, unit)?)
}

/// A distance, checked positive and at most [`MAX_RIG_DISTANCE_M`].
fn check_distance(key: &'static str, value: f64) -> Result<f64, RigError> {
    check_positive(key, value)?;
    check_range(key, value, (MIN_RIG_DISTANCE_M, MAX_RIG_DISTANCE_M), "m")
}

fn check_finite(key: &'static str, v: [f64; 3]) -> Result<Vec3, RigError> {
    match v.iter().find(|x| !x.is_finite()) {
        Some(&value) => Err(RigError::NotFinite { key, value }),
        None => {
            for &c in &v {
                check_range(key, c, (-MAX_RIG_DISTANCE_M, MAX_RIG_DISTANCE_M), "m")?;
            }
            Ok(v.into())
        }
    }
}

impl Rig {
    /// The rig in one line: rate, baseline, grid distance, the cameras in
    /// both frames, and whether it is the study's canonical layout.
    pub fn describe(&self) -> String {
        format!(
            "{} Hz, baseline d = {} m, grid distance l = {} m, camera 1 at {:?} m (vortex frame), camera 1 {:?} m and camera 2 {:?} m (rig frame){}",
            self.frame_rate_hz,
            self.baseline_m,
            self.grid_distance_m,
            self.camera1_in_vortex_m,
            self.camera1_rig_m,
            self.camera2_rig_m,
            if self.is_canonical() { ", canonical" } else { ", general (midpoint triangulation only)" }
        )
    }
}

impl Rig {
    /// The study's rig: d = 1.5 m, l = 4.2 m, 30 Hz, camera 1 at
    /// (-0.89, -3.0, 0.14) m in the vortex frame.
    pub fn thesis() -> Rig {
        Rig {
            frame_rate_hz: 30.0,
            baseline_m: 1.5,
            grid_distance_m: 4.2,
            camera1_in_vortex_m: Vec3::new(-0.89, -3.0, 0.14),
            camera1_rig_m: Vec3::new(0.0, 0.0, 0.0),
            camera2_rig_m: Vec3::new(1.5, 0.0, 0.0),
        }
    }

    /// Validate a parsed TOML rig.
    pub fn from_toml(t: &RigToml) -> Result<Rig, RigError> {
        let baseline_m = check_distance("baseline_m", t.baseline_m)?;
        let grid_distance_m = check_distance("grid_distance_m", t.grid_distance_m)?;
        check_positive("frame_rate_hz", t.frame_rate_hz)?;
        let rate = (MIN_FRAME_RATE_HZ, MAX_FRAME_RATE_HZ);
        let rig = Rig {
            frame_rate_hz: check_range("frame_rate_hz", t.frame_rate_hz, rate, "Hz")?,
            baseline_m,
            grid_distance_m,
            camera1_in_vortex_m: check_finite("camera1_in_vortex_m", t.camera1_in_vortex_m)?,
            camera1_rig_m: check_finite("camera1_rig_m", t.camera1_rig_m.unwrap_or([0.0; 3]))?,
            camera2_rig_m: check_finite(
                "camera2_rig_m",
                t.camera2_rig_m.unwrap_or([baseline_m, 0.0, 0.0]),
            )?,
        };
        for (camera, c) in [(1u8, rig.camera1_rig_m), (2u8, rig.camera2_rig_m)] {
            if c[1] > grid_distance_m - MIN_RIG_DISTANCE_M {
                return Err(RigError::CameraBehindGrid {
                    camera,
                    y_m: c[1],
                    grid_m: grid_distance_m,
                });
            }
        }
        let distance_m = (rig.camera2_rig_m - rig.camera1_rig_m).norm();
        if distance_m < MIN_RIG_DISTANCE_M {
            return Err(RigError::CamerasCoincide { distance_m });
        }
        Ok(rig)
    }

    /// True when the rig is the study's canonical layout (camera 1 at the
    /// origin, camera 2 at `(d, 0, 0)`), where its closed form holds.
    pub fn is_canonical(&self) -> bool {
        const TOL_M: f64 = 1e-12;
        let c2 = [self.baseline_m, 0.0, 0.0];
        (0..3).all(|i| {
            self.camera1_rig_m[i].abs() <= TOL_M && (self.camera2_rig_m[i] - c2[i]).abs() <= TOL_M
        })
    }

    /// The point of the grid plane with grid coordinates `(d, h)`, rig frame.
    pub fn grid_point_rig(&self, d_m: f64, h_m: f64) -> Vec3 {
        Vec3::new(d_m, self.grid_distance_m, h_m)
    }

    /// Rig-frame point to the vortex frame.
    pub fn rig_to_vortex(&self, p: Vec3) -> Vec3 {
        (p - self.camera1_rig_m) + self.camera1_in_vortex_m
    }

    /// Vortex-frame point to the rig frame.
    pub fn vortex_to_rig(&self, p: Vec3) -> Vec3 {
        (p - self.camera1_in_vortex_m) + self.camera1_rig_m
    }

    /// The TOML text of this rig, with comments, as `calibration/rig.toml`.
    pub fn to_toml_string(&self) -> String {
        let v = |a: Vec3| format!("[{}, {}, {}]", a[0], a[1], a[2]);
        let mut s = format!(
            "# Stereo rig (debristrack). Rig frame: origin at camera 1's canonical position,\n\
             # x along the baseline toward camera 2, y toward the grid plane y = l, z up.\n\
             frame_rate_hz = {}\n\
             baseline_m = {}          # d\n\
             grid_distance_m = {}     # l\n\
             camera1_in_vortex_m = {}\n",
            self.frame_rate_hz,
            self.baseline_m,
            self.grid_distance_m,
            v(self.camera1_in_vortex_m)
        );
        if !self.is_canonical() {
            s.push_str(&format!(
                "camera1_rig_m = {}\ncamera2_rig_m = {}\n",
                v(self.camera1_rig_m),
                v(self.camera2_rig_m)
            ));
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn frames_round_trip() {
        let rig = Rig::thesis();
        let p = [0.3, -0.2, 0.9];
        let q = rig.rig_to_vortex(rig.vortex_to_rig(p.into()));
        for i in 0..3 {
            assert_relative_eq!(p[i], q[i], epsilon = 1e-15);
        }
        // Camera 1 lands where the study puts it.
        let c1 = rig.rig_to_vortex(Vec3::zeros());
        assert_relative_eq!(c1[0], -0.89);
        assert_relative_eq!(c1[1], -3.0);
        assert_relative_eq!(c1[2], 0.14);
        assert!(rig.is_canonical());
    }
}
