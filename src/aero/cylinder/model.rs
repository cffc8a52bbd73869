//! The physical model behind the shipped coefficient table (the study's
//! Appendix B plots are not in its text): cross-flow normal force, small
//! axial force, and a moment from a centre of pressure that moves upstream as
//! the cylinder turns end-on.
//!
//! With `u` the unit relative wind in body axes, `c = |u_x| = cos(alpha)`
//! (alpha: angle between wind and axis), `s = sin(alpha)`, `lambda = L/D`
//! and `a = A_p / D² = lambda s + (pi/4) c` (Eq. 2.30):
//!
//! ```text
//! C_Fx = C_A (pi/4) / a * u_x |u_x|          axial drag ∝ cos² alpha, end area
//! C_Fy = C_N lambda / a * s * u_y            normal force ∝ sin² alpha,
//! C_Fz = C_N lambda / a * s * u_z              along the wind's normal part
//! C_Mx = 0                                   no moment about the axis
//! C_My =  k lambda u_x C_Fz                  normal force acting k L c
//! C_Mz = -k lambda u_x C_Fy                    upstream of the centre
//! ```
//!
//! The formulas are covariant (rotating the wind about the axis rotates the
//! loads with it; mirroring it mirrors them), so they satisfy by
//! construction every symmetry the table's extension assumes, and vanish
//! where the symmetry says they must: no side force end-on, no axial force
//! or moment broadside. The moment turns the axis away from the wind, toward
//! broadside, the stable attitude of a tumbling short cylinder.

use super::coefficients::Coeffs;
use super::frames::wind_direction_in_body;
use crate::Vec3;
use std::f64::consts::FRAC_PI_4;

/// Parameters of the cross-flow model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrossflowModel {
    /// Length over diameter, `L/D`.
    pub length_over_diameter: f64,
    /// `C_N`: normal-force coefficient broadside, on `D L` (cross-flow drag).
    pub normal_broadside: f64,
    /// `C_A`: axial-force coefficient end-on, on the end area `pi D²/4`.
    pub axial_end_on: f64,
    /// `k`: distance of the centre of pressure upstream of the centre when
    /// nearly end-on, as a fraction of `L` (scaled by `cos alpha`).
    pub cp_shift: f64,
}

impl CrossflowModel {
    /// The shipped model of a 3:1 cylinder: `C_N = 1.01` (Eq. 2.34's
    /// broadside `C_Fy`), `C_A = 0.80` (end-on drag of a short flat-ended
    /// cylinder on its end area), `k = 1/4` (as a plate's centre of pressure
    /// moves to its quarter chord, here a quarter length from the centre).
    pub const CRAWFORD_3TO1: CrossflowModel = CrossflowModel {
        length_over_diameter: 3.0,
        normal_broadside: 1.01,
        axial_end_on: 0.80,
        cp_shift: 0.25,
    };

    /// Coefficients at wind-tunnel pitch and yaw (any angles, radians).
    pub fn coeffs(&self, pitch_rad: f64, yaw_rad: f64) -> Coeffs {
        self.coeffs_for_wind(wind_direction_in_body(pitch_rad, yaw_rad))
    }

    /// Coefficients for a unit relative wind in body axes. Zero for a model
    /// whose projected area is not positive.
    pub fn coeffs_for_wind(&self, u: Vec3) -> Coeffs {
        let lambda = self.length_over_diameter;
        let c = u[0].abs().min(1.0);
        let s = (1.0 - c * c).max(0.0).sqrt();
        let a = lambda * s + FRAC_PI_4 * c;
        if a.is_nan() || a <= 0.0 {
            return Coeffs::default();
        }
        let cfx = self.axial_end_on * FRAC_PI_4 / a * u[0] * c;
        let k = self.normal_broadside * lambda / a * s;
        let (cfy, cfz) = (k * u[1], k * u[2]);
        let arm = self.cp_shift * lambda * u[0];
        Coeffs {
            cf: Vec3::new(cfx, cfy, cfz),
            cm: Vec3::new(0.0, arm * cfz, -arm * cfy),
        }
    }
}
