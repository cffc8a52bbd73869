//! Forces on a non-spinning sphere: drag (study Eq. 3.10-3.13 with Eq. 2.14
//! for Re) and buoyancy (Eq. 3.15). The pressure force (Eq. 3.14, 3.17-3.21)
//! is in [`super::pressure_force`].

use super::drag_curve::DragCurve;
use crate::Vec3;
use std::f64::consts::PI;

/// Air density used by the study, kg/m³ (the default where none is given).
pub const AIR_DENSITY_KGPM3: f64 = 1.2;

/// Kinematic viscosity of air used by the study (21 °C, 1 atm), m²/s.
pub const AIR_KINEMATIC_VISCOSITY_M2PS: f64 = 1.52e-5;

/// Standard gravity as the study uses it, m/s².
pub const GRAVITY_MPS2: f64 = 9.81;

/// Reynolds number `Re = U D / nu` (Eq. 2.14).
pub fn reynolds(speed_mps: f64, diameter_m: f64, nu_m2ps: f64) -> f64 {
    speed_mps * diameter_m / nu_m2ps
}

/// Volume of a sphere of diameter `d`, m³: `pi d³ / 6`.
pub fn sphere_volume(diameter_m: f64) -> f64 {
    PI * diameter_m * diameter_m * diameter_m / 6.0
}

/// Drag on a sphere, N, in the frame of `u_rel`:
/// `F = ½ rho |U| U C_D(Re) pi D²/4`, `Re = |U| D / nu`, along the relative
/// wind `U = V_wind - v_object` (Eq. 3.10 with its components Eq. 3.11-3.13
/// taken as the vector itself, Eq. 3.16).
///
/// A zero or non-finite `u_rel` gives zero force. Sizes and fluid properties
/// are not checked here (check them once with
/// [`super::check_positive`]).
pub fn sphere_drag(
    u_rel: Vec3,
    diameter_m: f64,
    rho_kgpm3: f64,
    nu_m2ps: f64,
    curve: &dyn DragCurve,
) -> Vec3 {
    let speed = u_rel.norm();
    if !(speed > 0.0 && speed.is_finite()) {
        return Vec3::zeros();
    }
    let cd = curve.cd(reynolds(speed, diameter_m, nu_m2ps));
    let area = 0.25 * PI * diameter_m * diameter_m;
    u_rel * (0.5 * rho_kgpm3 * speed * cd * area)
}

/// Buoyancy of a body of volume `volume_m3` in a fluid of density `rho`,
/// N, pointing up (+z): `(0, 0, rho g V)` (Eq. 3.15; for a cylinder use its
/// own volume `pi D² L / 4`, not the sphere volume the study's Eq. 3.47
/// repeats).
pub fn buoyancy(volume_m3: f64, rho_kgpm3: f64, g_mps2: f64) -> Vec3 {
    Vec3::new(0.0, 0.0, rho_kgpm3 * g_mps2 * volume_m3)
}
