//! Aerodynamic and static loads on debris: the force models of the study's
//! §2.2 and §3.2 (Crawford 2012), as pure functions of the relative wind.
//!
//! SI units, `f64`, world (vortex) frame with `z` up. The relative wind is
//! `U = V_wind - v_object` (Eq. 3.16); every function takes it ready-made.
//!
//! # What is here, by study equation
//!
//! | equations | what | where |
//! |---|---|---|
//! | 2.14 | `Re = U D / nu`, `nu = 1.52e-5 m²/s` | [`reynolds`], [`AIR_KINEMATIC_VISCOSITY_M2PS`] |
//! | Fig. 2.13-2.14 | sphere `C_D(Re)`: standard curve or user table | [`StandardDragCurve`], [`TableDragCurve`] |
//! | 3.10-3.13, 3.16 | sphere drag as a vector along `U` | [`sphere_drag`] |
//! | 3.14, 3.17-3.21 | pressure force `-∮ P n dA`, 3D quadrature | [`sphere_pressure_force`] |
//! | 3.15, 3.47 | buoyancy `rho g V` | [`buoyancy`] |
//! | 2.15-2.18, 3.30-3.33, 3.38 | rotations and frame changes | [`cylinder`] |
//! | 2.30-2.31, 3.36-3.37 | projected area | [`cylinder::projected_area`] |
//! | 2.32-2.33, 3.34-3.35, 3.44-3.46 | cylinder coefficients and loads | [`cylinder::cylinder_loads`] |
//! | 2.34 | coefficients at pitch 0, yaw 0 | [`cylinder::EQ_2_34`] |
//! | 3.48-3.49 | moments of inertia | [`cylinder::solid_cylinder_inertia`] |
//!
//! # Choices where the study is silent or wrong
//!
//! * **Sphere `C_D`.** The study's digitised curve is not in its text; the
//!   default is the Clift & Gauvin (1970) correlation of the standard curve,
//!   with `Re` clamped to `[1e-12, 2e5]` ([`StandardDragCurve`]). A user's
//!   `reynolds,cd` table is interpolated linearly in `log10 Re` and clamped
//!   at its ends.
//! * **Pressure force.** The study integrates only the radial component and
//!   measures each patch's distance along the radial line (Eq. 3.19). Here
//!   the field is sampled at the true 3D surface points (Gauss-Legendre in
//!   `cos` polar x uniform azimuth), so the full vector comes out, and a
//!   linear field gives exactly `-Volume ∇P`.
//! * **Cylinder angles.** The figures defining pitch and yaw are not in the
//!   text; they are read from Eq. 2.17-2.18, 2.31 and 2.34 (the wind blows
//!   along tunnel `+y*`; yaw 0 is broadside for every pitch). See
//!   [`cylinder`] for the reading, a sketch, and the symmetry rules that
//!   extend a first-quadrant table to every wind direction.
//! * **Cylinder coefficients.** Only the 0/0 values (Eq. 2.34) are given as
//!   numbers. The shipped table `calibration/cylinder-3to1-coefficients.csv`
//!   is a stated model anchored there ([`cylinder::CrossflowModel`]), not
//!   measurements; users should supply measured tables.
//! * **Printed typos and slips.** Eq. 3.32's (3,2) entry has `sin theta_G`
//!   for `sin omega`; Eq. 3.38 as printed inverts Eq. 3.31 then 3.33, which
//!   maps wind-frame components to body axes, not body-axis forces to the
//!   world; Eq. 3.47 gives the cylinder a sphere's volume for buoyancy. Each
//!   is corrected here and named where it is used.
//!
//! # Left to callers
//!
//! The wind and pressure fields, the equations of motion (gravity, the
//! integrator, ground impact), turbulence, and checking sizes and fluid
//! properties once at setup ([`check_positive`]): the per-step functions do
//! not check them, and they never panic; a zero wind gives zero loads.

pub mod cylinder;
mod drag_curve;
pub mod drag_fast;
mod error;
mod pressure_force;
#[cfg(test)]
mod proptests;
mod sphere;
#[cfg(test)]
mod tests;

pub use cylinder::{
    attitude_from_pitch_yaw, cylinder_loads, read_cylinder_table, solid_cylinder_inertia, Coeffs,
    CylinderCoefficients, Loads,
};
pub use drag_curve::{
    parse_drag_table, read_drag_table, DragCurve, StandardDragCurve, TableDragCurve,
    CLIFT_GAUVIN_RE_MAX, CLIFT_GAUVIN_RE_MIN, DRAG_TABLE_HEADER, DRAG_TABLE_MIN_ROWS,
};
pub use error::{check_positive, AeroError, TableFault};
pub use pressure_force::{
    gauss_legendre, sphere_pressure_force, SphereQuadrature, DEFAULT_N_PHI, DEFAULT_N_THETA,
    MAX_QUAD_POINTS_PER_AXIS, MIN_N_PHI, MIN_N_THETA,
};
pub use sphere::{
    buoyancy, reynolds, sphere_drag, sphere_volume, AIR_DENSITY_KGPM3,
    AIR_KINEMATIC_VISCOSITY_M2PS, GRAVITY_MPS2,
};
