//! Physical ranges of a vortex description: the scales every model takes,
//! a translation, the nodes of a Vz table, and the wind a built field may
//! give ([`check_field_speeds`]). They are generous for a laboratory
//! simulator (winds of tens of m/s, a core of tens of centimetres) and keep
//! every model's arithmetic finite.
//!
//! No thesis equation lives here.

use crate::value_text::show_value;
use crate::wind::error::ParamError;
use crate::wind::WindField;
use crate::Vec3;

/// Fastest wind speed a parameter may set, m/s (300 m/s: past the fastest
/// tornado winds measured, ten times any laboratory simulator's).
pub const MAX_WIND_SPEED_MPS: f64 = 300.0;
/// Smallest core radius, m (1 mm).
pub const MIN_CORE_RADIUS_M: f64 = 1e-3;
/// Largest core radius, translation start or table coordinate, m (100 m).
pub const MAX_VORTEX_EXTENT_M: f64 = 100.0;
/// Lowest air density, kg/m^3 (0.1: air at 15 km altitude is 0.19).
pub const MIN_AIR_DENSITY_KGPM3: f64 = 0.1;
/// Highest air density, kg/m^3 (10: eight times sea-level air).
pub const MAX_AIR_DENSITY_KGPM3: f64 = 10.0;
/// Fastest wind a built field may give at any of its probe points, m/s
/// (three times [`MAX_WIND_SPEED_MPS`]: radial and vertical components of
/// the thesis model may exceed its `v_theta_max_mps` several times).
pub const MAX_FIELD_SPEED_MPS: f64 = 3.0 * MAX_WIND_SPEED_MPS;
/// Probe radii of [`check_field_speeds`], in core radii.
const PROBE_R_OVER_RC: [f64; 7] = [0.0, 0.1, 0.5, 1.0, 1.5, 2.0, 4.0];
/// Probe heights of [`check_field_speeds`], in core radii.
const PROBE_Z_OVER_RC: [f64; 5] = [0.05, 0.25, 0.5, 1.0, 2.0];

/// `Ok` when `value` lies in `[lo, hi]` (so is finite), else a
/// [`ParamError`] for `key` naming the range in `unit`.
pub fn check_within(
    key: &str,
    value: f64,
    (lo, hi): (f64, f64),
    unit: &str,
) -> Result<(), ParamError> {
    if (lo..=hi).contains(&value) {
        Ok(())
    } else {
        Err(ParamError::new(
            key,
            show_value(value),
            format!(
                "out of range: must be in [{}, {}] {unit}",
                show_value(lo),
                show_value(hi)
            ),
        ))
    }
}

/// The first probe point (r, z, speed) where `field` gives a non-finite
/// wind or pressure, or a wind faster than [`MAX_FIELD_SPEED_MPS`]. Points
/// are on a grid of radii and heights scaled by `rc`, at `t = 0`, around
/// the field's centre.
pub fn check_field_speeds(field: &dyn WindField, rc: f64) -> Option<(f64, f64, f64)> {
    let c = field.centre_m(0.0);
    for &a in &PROBE_R_OVER_RC {
        for &b in &PROBE_Z_OVER_RC {
            let (r, z) = (a * rc, b * rc);
            let p = Vec3::new(c[0] + r, c[1], z);
            let v = field.velocity(p, 0.0);
            let speed = v.norm();
            let ok = speed.is_finite()
                && speed <= MAX_FIELD_SPEED_MPS
                && field.pressure(p, 0.0).is_finite();
            if !ok {
                return Some((r, z, speed));
            }
        }
    }
    None
}
