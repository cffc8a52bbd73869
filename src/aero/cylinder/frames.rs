//! Rotation matrices and frame changes of the cylinder model: Eq. 2.15-2.17
//! (wind tunnel), Eq. 3.30-3.33 and 3.38 (flight), and the wind direction in
//! body axes that defines pitch and yaw. See the [module docs](super) for the
//! reading of the angles.

use super::coefficients::SYMMETRY_PLANE_TOL;
use crate::{normalize_finite, Mat3, Vec3};

/// `R_{z*}(mu)`, Eq. 2.15: the yaw matrix, as printed.
pub fn r_z_star(yaw_rad: f64) -> Mat3 {
    let (s, c) = yaw_rad.sin_cos();
    Mat3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// `R_{y'}(theta)`, Eq. 2.16: the pitch matrix, as printed.
pub fn r_y_prime(pitch_rad: f64) -> Mat3 {
    let (s, c) = pitch_rad.sin_cos();
    Mat3::new(c, 0.0, -s, 0.0, 1.0, 0.0, s, 0.0, c)
}

/// `R_{y'z*}(mu, theta) = R_{y'}(theta) R_{z*}(mu)`, Eq. 2.17 (also Eq. 3.30
/// with the global angles and Eq. 3.32 with `(tau, omega)`), in closed form.
/// Note the argument order: yaw first, as in the study's notation.
///
/// In the wind tunnel (Eq. 2.18) it changes tunnel components into body
/// components: `x_p = R x*`.
pub fn r_y_prime_z_star(yaw_rad: f64, pitch_rad: f64) -> Mat3 {
    let (sm, cm) = yaw_rad.sin_cos();
    let (st, ct) = pitch_rad.sin_cos();
    Mat3::new(
        cm * ct,
        -ct * sm,
        -st, //
        sm,
        cm,
        0.0, //
        cm * st,
        -sm * st,
        ct,
    )
}

/// Eq. 3.32 exactly as printed, with its typo: the (3,2) entry reads
/// `-sin(tau) sin(theta_G)` where Eq. 2.17 gives `-sin(tau) sin(omega)`.
/// Kept only so a test can show the printed matrix is not a rotation;
/// use [`r_y_prime_z_star`]`(tau, omega)`.
pub fn eq_3_32_as_printed(tau_rad: f64, omega_rad: f64, pitch_g_rad: f64) -> Mat3 {
    let mut m = r_y_prime_z_star(tau_rad, omega_rad);
    m[(2, 1)] = -tau_rad.sin() * pitch_g_rad.sin();
    m
}

/// The attitude of the cylinder from the study's global pitch `theta_G` and
/// yaw `mu_G` (Eq. 3.30): the matrix maps body components to world
/// components, as Eq. 3.31 uses it. Its first column, the axis direction, is
/// `(cos mu_G cos theta_G, sin mu_G, cos mu_G sin theta_G)`: yaw turns the
/// axis from +x toward +y about z, pitch then tips it toward +z about the
/// world y axis. `(0, 0)` puts the axis along global x, as the study flew it.
pub fn attitude_from_pitch_yaw(pitch_g_rad: f64, yaw_g_rad: f64) -> Mat3 {
    r_y_prime_z_star(yaw_g_rad, pitch_g_rad)
}

/// World offset of the end point `a` (body `(l/2, 0, 0)`) from the centre,
/// Eq. 3.31.
pub fn end_point_a(attitude_body_to_world: &Mat3, length_m: f64) -> Vec3 {
    attitude_body_to_world * Vec3::new(0.5 * length_m, 0.0, 0.0)
}

/// The frame of the relative wind of Eq. 3.32-3.33, which plays the wind
/// tunnel's part in flight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindFrame {
    /// `R_{y'z*}(tau, omega)` (Eq. 3.32 with its typo fixed): maps
    /// wind-frame components to world components; its second column is the
    /// unit relative wind.
    pub matrix: Mat3,
    /// `gamma = asin(U_y / |U|)`, rad.
    pub gamma_rad: f64,
    /// `omega = atan2(U_z, U_x)`, rad.
    pub omega_rad: f64,
    /// `tau = -(pi/2 - gamma)`, rad.
    pub tau_rad: f64,
}

/// The wind frame of the relative wind `u_world` (Eq. 3.32), or `None` for
/// a zero or non-finite wind.
///
/// Figure 3.11, which defines the angles `gamma` and `omega`, is not in the
/// text. They are defined here so that the wind frame's +y axis is the
/// wind, as the tunnel's +y* axis is: with `tau = gamma - pi/2` the second
/// column of `R_{y'z*}(tau, omega)` is
/// `(cos gamma cos omega, sin gamma, cos gamma sin omega)`, the unit wind.
pub fn wind_frame(u_world: Vec3) -> Option<WindFrame> {
    let u = normalize_finite(u_world)?;
    let gamma = u[1].clamp(-1.0, 1.0).asin();
    let omega = u[2].atan2(u[0]);
    let tau = -(std::f64::consts::FRAC_PI_2 - gamma);
    Some(WindFrame {
        matrix: r_y_prime_z_star(tau, omega),
        gamma_rad: gamma,
        omega_rad: omega,
        tau_rad: tau,
    })
}

/// Components in the wind frame of a world vector, such as the end point
/// `a` (Eq. 3.33): `R_{y'z*}(tau, omega)⁻¹ x_a`.
pub fn axis_in_wind_frame(wind: &WindFrame, point_a_world: Vec3) -> Vec3 {
    wind.matrix.tr_mul(&point_a_world)
}

/// The study's route to the angles (Figure 3.12): pitch and yaw from the
/// axis direction in the wind frame, reading that frame as the tunnel frame
/// of Eq. 2.18, where the axis is the first row of `R_{y'z*}(mu, theta)`,
/// `(cos mu cos theta, -sin mu cos theta, -sin theta)`. Returns
/// `(pitch, yaw)` with pitch in `[-pi/2, pi/2]`, or `None` for a zero axis.
pub fn pitch_yaw_from_axis_in_wind_frame(axis: Vec3) -> Option<(f64, f64)> {
    let a = normalize_finite(axis)?;
    let pitch = (-a[2]).clamp(-1.0, 1.0).asin();
    // `+ 0.0` turns -0 into +0 so that atan2 gives 0, not ±pi, on the axis.
    let yaw = (-a[1] + 0.0).atan2(a[0]);
    Some((pitch, yaw))
}

/// Eq. 3.38, the way back from the tunnel-like body frame of the study's
/// route to the world: `x_world = R_{y'z*}(tau, omega) R_{y'z*}(mu, theta)ᵀ x_p`
/// (undoing Eq. 2.18 in the wind frame, then Eq. 3.33).
///
/// As printed, Eq. 3.38 is `R_{y'z*}⁻¹(mu_G, theta_G) R_{y'z*}(tau, omega)`:
/// the inverse of the chain body -> world -> wind frame of Eq. 3.31 and 3.33,
/// so it turns wind-frame components into body components. Applied to
/// body-axis forces it does not give world components; the attitude itself
/// does that (the direction Eq. 3.31 uses it in), and from the study's
/// tunnel-like body frame this composition does.
pub fn tunnel_body_to_world(wind: &WindFrame, pitch_rad: f64, yaw_rad: f64, v_p: Vec3) -> Vec3 {
    let r = r_y_prime_z_star(yaw_rad, pitch_rad);
    wind.matrix * r.tr_mul(&v_p)
}

/// The unit relative wind in body axes at wind-tunnel pitch `theta` and yaw
/// `mu`: `R_{y'z*}(mu, theta) (0, 1, 0)` =
/// `(-sin mu cos theta, cos mu, -sin mu sin theta)`.
pub fn wind_direction_in_body(pitch_rad: f64, yaw_rad: f64) -> Vec3 {
    let (sm, cm) = yaw_rad.sin_cos();
    let (st, ct) = pitch_rad.sin_cos();
    Vec3::new(-sm * ct, cm, -sm * st)
}

/// Pitch and yaw of a relative wind given in body axes (any length), the
/// inverse of [`wind_direction_in_body`]: yaw `mu = atan2(sqrt(u_x² + u_z²),
/// u_y)` in `[0, pi]` (the angle between the wind and +y_p), pitch
/// `theta = atan2(-u_z, -u_x)` in `(-pi, pi]`, set to 0 when the wind is
/// within [`SYMMETRY_PLANE_TOL`] of ±y_p (where pitch is undefined). `None`
/// for a zero or non-finite wind.
pub fn pitch_yaw_of_wind_in_body(u_body: Vec3) -> Option<(f64, f64)> {
    let u = normalize_finite(u_body)?;
    Some(pitch_yaw_of_unit_wind(u))
}

/// [`pitch_yaw_of_wind_in_body`] for a unit wind: `(pitch, yaw)`.
pub(crate) fn pitch_yaw_of_unit_wind(u: Vec3) -> (f64, f64) {
    let off = u[0].hypot(u[2]);
    let yaw = off.atan2(u[1]);
    let pitch = if off <= SYMMETRY_PLANE_TOL {
        0.0
    } else {
        // `+ 0.0` turns -0 into +0: pitch pi, not -pi, for a wind along +x_p.
        (-u[2] + 0.0).atan2(-u[0])
    };
    (pitch, yaw)
}
