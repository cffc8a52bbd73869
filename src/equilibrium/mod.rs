//! Hanging-object equilibria (study sections 3.2.2.2 and 3.2.3.2, Tables 3.2
//! and 3.3; docs/design.md §9).
//!
//! An object on a string from the vortex axis circles steadily. The string
//! pulls only radially and vertically, so the object moves with the wind
//! tangentially: its relative wind is `(Vr, 0, Vz)` and it feels the
//! centrifugal force `m Vtheta^2 / r`. With drag (sphere: Cd(Re); cylinder:
//! its coefficients with the axis along the string, as the study's
//! `theta_G = alpha`), the pressure force, buoyancy and weight, the balance
//! along the string's arc (Eq. 3.27 / 3.57) is solved for the string angle
//! with a bracketed root finder ([`solve`]), on the circle
//! `r^2 + h^2 = l^2`. Rows come from [`table`]; [`rows`] solves a list of
//! them, each in the vortex file matching its swirl ratio.
//!
//! The study does not give the suspension height (the object's height sets
//! `Vr` and `Vz`) nor the low-swirl vortices' profiles; both are inputs
//! (`HangSetup::suspension_height_m`, `calibration/vortex-vane*.toml`).
//! Choosing the vortex file for a single [`solve_hang`] is the caller's job.

pub mod render;
pub mod rows;
pub mod solve;
pub mod table;

use crate::aero::cylinder::{cylinder_loads, cylinder_volume, CylinderCoefficients};
use crate::aero::{sphere_drag, sphere_volume, DragCurve, SphereQuadrature};
use crate::flight::pressure::PressureForce;
use crate::flight::Air;
use crate::object::{ObjectKind, ObjectSpec};
use crate::wind::WindField;
use crate::{Mat3, Vec3};
use solve::{solve_string_angle, Equilibrium, PlaneForces, SolveError};

/// Default height of the suspension point above the floor, m. The study does
/// not state it; 1.7 m puts its hung objects 0.95-1.2 m above the floor, the
/// height range of its Table 2.2 stereo check (0.97 m).
pub const DEFAULT_SUSPENSION_HEIGHT_M: f64 = 1.7;

/// Model choices for equilibria.
#[derive(Debug)]
pub struct HangSetup<'a> {
    /// Height of the suspension point above the floor, m.
    pub suspension_height_m: f64,
    /// Air and gravity.
    pub air: Air,
    /// Sphere drag curve.
    pub drag: &'a dyn DragCurve,
    /// Cylinder coefficients.
    pub coefficients: &'a CylinderCoefficients,
    /// Include the pressure force.
    pub pressure_force: bool,
}

/// Net forces on a hung object at radius `r`, height `z`, string angle
/// `alpha`, moving with the wind tangentially.
pub fn hang_forces(
    object: &ObjectSpec,
    wind: &dyn WindField,
    setup: &HangSetup,
    pressure: &PressureForce,
    r: f64,
    z: f64,
    alpha: f64,
) -> Result<PlaneForces, String> {
    let p = Vec3::new(r, 0.0, z);
    let v = wind.velocity(p, 0.0);
    // At theta = 0 the tangential direction is +y.
    let u = Vec3::new(v[0], 0.0, v[2]);
    let air = &setup.air;
    let (aero, volume) = match object.kind {
        ObjectKind::Sphere => (
            sphere_drag(u, object.diameter_m, air.rho_kgpm3, air.nu_m2ps, setup.drag),
            sphere_volume(object.diameter_m),
        ),
        ObjectKind::Cylinder => {
            let l = object.length_m.unwrap_or(object.diameter_m);
            // Body x along the string, toward the suspension point.
            let xb = Vec3::new(-alpha.cos(), 0.0, alpha.sin());
            let yb = Vec3::y();
            let zb = xb.cross(&yb);
            let att = Mat3::from_columns(&[xb, yb, zb]);
            let loads = cylinder_loads(
                &att,
                u,
                object.diameter_m,
                l,
                air.rho_kgpm3,
                setup.coefficients,
            );
            (loads.force_world, cylinder_volume(object.diameter_m, l))
        }
    };
    let fp = pressure.force(wind, p, 0.0);
    let vt = v[1];
    let out = object.mass_kg * vt * vt / r + aero[0] + fp[0];
    let up = aero[2] + fp[2] + (air.rho_kgpm3 * volume - object.mass_kg) * air.g_mps2;
    if out.is_finite() && up.is_finite() {
        Ok(PlaneForces {
            outward_n: out,
            upward_n: up,
        })
    } else {
        Err(format!("non-finite forces at r = {r} m, z = {z} m"))
    }
}

/// Solve one hung object's equilibrium in `wind`.
pub fn solve_hang(
    object: &ObjectSpec,
    string_length_m: f64,
    wind: &dyn WindField,
    setup: &HangSetup,
) -> Result<Equilibrium, SolveError> {
    let pressure = if !setup.pressure_force {
        PressureForce::Off
    } else {
        match object.kind {
            // The solver asks for a few hundred points, fewer than a radial
            // table has nodes, so the quadrature is done at each.
            ObjectKind::Sphere => PressureForce::Quadrature {
                radius_m: object.diameter_m / 2.0,
                quad: SphereQuadrature::default(),
            },
            ObjectKind::Cylinder => PressureForce::Gradient {
                volume_m3: cylinder_volume(
                    object.diameter_m,
                    object.length_m.unwrap_or(object.diameter_m),
                ),
            },
        }
    };
    solve_string_angle(string_length_m, setup.suspension_height_m, &|r, z, a| {
        hang_forces(object, wind, setup, &pressure, r, z, a)
    })
}

#[cfg(test)]
mod tests;
