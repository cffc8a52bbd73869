//! Aerodynamic loads on a cylinder in flight (Eq. 3.34-3.35, 3.44-3.46),
//! from its attitude, the relative wind and a coefficient table.

use super::coefficients::CylinderCoefficients;
use super::frames::pitch_yaw_of_unit_wind;
use super::geometry::projected_area_from_axial;
use crate::{Mat3, Vec3};
use std::f64::consts::PI;

/// The loads of one evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Loads {
    /// Aerodynamic force in the world frame, N.
    pub force_world: Vec3,
    /// Aerodynamic moment about the cylinder centre in body axes, N m.
    pub moment_body: Vec3,
    /// Wind-tunnel pitch `theta` of the relative wind, rad, in `(-pi, pi]`.
    pub pitch_rad: f64,
    /// Wind-tunnel yaw `mu` of the relative wind, rad, in `[0, pi]`.
    pub yaw_rad: f64,
    /// Projected area `A_p`, m².
    pub area_m2: f64,
}

/// Loads on a cylinder of diameter `D` and length `L` whose attitude maps
/// body to world components, in the relative wind `u_rel_world`
/// (`V_wind - v_object`, world frame):
///
/// 1. the unit wind in body axes, `u_b = Aᵀ U / |U|` (this replaces the
///    study's detour through the end point `a` and the wind frame,
///    Eq. 3.31-3.33, and gives the same angle between wind and axis);
/// 2. pitch and yaw from `u_b` ([`super::pitch_yaw_of_wind_in_body`]) and
///    `A_p` (Eq. 2.30-2.31);
/// 3. coefficients from `table` (bilinear, symmetry-extended);
/// 4. `F_b = C_F q A_p`, `M_b = C_M q A_p D`, `q = rho |U|² / 2`
///    (Eq. 3.34-3.35), and `F_world = A F_b` (the frame change back,
///    Eq. 3.38).
///
/// A zero or non-finite wind gives all-zero loads. Sizes are not checked
/// here (check them once with [`crate::aero::check_positive`]). The table is
/// for one aspect ratio; the builtin one is for `L/D = 3`.
pub fn cylinder_loads(
    attitude_body_to_world: &Mat3,
    u_rel_world: Vec3,
    diameter_m: f64,
    length_m: f64,
    rho_kgpm3: f64,
    table: &CylinderCoefficients,
) -> Loads {
    let speed = u_rel_world.norm();
    if !(speed > 0.0 && speed.is_finite()) {
        return Loads::default();
    }
    let u = attitude_body_to_world.tr_mul(&(u_rel_world / speed));
    let (pitch, yaw) = pitch_yaw_of_unit_wind(u);
    let c = table.lookup_unit(u, pitch, yaw);
    let area = projected_area_from_axial(diameter_m, length_m, u[0]);
    let f = 0.5 * rho_kgpm3 * speed * speed * area;
    let fd = f * diameter_m;
    let force_body = c.cf * f;
    Loads {
        force_world: attitude_body_to_world * force_body,
        moment_body: c.cm * fd,
        pitch_rad: pitch,
        yaw_rad: yaw.clamp(0.0, PI),
        area_m2: area,
    }
}
