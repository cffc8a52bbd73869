//! The cylinder's attitude: a fixed cylinder keeps it, a free one falls
//! broadside without turning in still air, and its rotation matrix stays a
//! rotation through the thesis vortex.

use super::*;

// ---------------------------------------------------------------------------
// e. Cylinder attitude.

/// `(max |Rᵀ R - I|, det R)` of the attitude's rotation matrix.
fn orthogonality_error(q: UnitQuaternion<f64>) -> (f64, f64) {
    let m = q.to_rotation_matrix().into_inner();
    let err = (m.transpose() * m - nalgebra::Matrix3::identity()).amax();
    (err, m.determinant())
}

#[test]
fn fixed_cylinder_keeps_its_attitude_in_the_thesis_vortex() {
    let wind = VortexConfig::thesis_vane5().build().unwrap();
    let coefficients = CylinderCoefficients::builtin();
    let pressure = PressureForce::Gradient {
        volume_m3: cylinder_volume(CYL_D_M, CYL_L_M),
    };
    let d = cylinder(&*wind, &coefficients, &pressure, false);
    let s0 = State::at_rest(Vec3::new(TEST1_R0_M, 0.0, TEST1_H0_M));
    let (_, samples) = run(&d, s0, &rk4(1e-4, 2.0));
    assert!(samples.len() > 100);
    for s in &samples {
        assert_eq!(
            s.state.attitude,
            UnitQuaternion::identity(),
            "t {} s",
            s.t_s
        );
        assert_eq!(s.state.omega_body_radps, Vec3::zeros(), "t {} s", s.t_s);
        let a = d.accelerations(s.t_s, &s.state);
        assert!(
            a.linear.iter().all(|v| v.is_finite()) && a.linear.norm() > 0.0,
            "t {} s: acceleration {:?}",
            s.t_s,
            a.linear
        );
    }
}

#[test]
fn free_cylinder_falls_broadside_without_turning_in_still_air() {
    let air = Air::default();
    let wind = still_air();
    let coefficients = CylinderCoefficients::builtin();
    let volume = cylinder_volume(CYL_D_M, CYL_L_M);
    let pressure = PressureForce::Gradient { volume_m3: volume };
    let d = cylinder(&wind, &coefficients, &pressure, true);
    // Axis horizontal, falling broadside: wind along +z_p, pitch/yaw 90/90,
    // C_F = 1.01 across the axis on A_p = D L, no moment.
    let net_weight = (CYL_M_KG - air.rho_kgpm3 * volume) * air.g_mps2;
    let v_t = (2.0 * net_weight / (air.rho_kgpm3 * 1.01 * CYL_D_M * CYL_L_M)).sqrt();
    let s0 = State::at_rest(Vec3::new(0.0, 0.0, 300.0));
    let (out, samples) = run(&d, s0, &rk4(1e-3, 12.0));
    assert!(!out.end.landed(), "{:?}", out.end);
    for s in &samples {
        let st = s.state;
        let turned = st.attitude.angle_to(&UnitQuaternion::identity());
        assert!(
            turned < 1e-12 && st.omega_body_radps.norm() < 1e-12,
            "t {} s: turned {turned:e} rad, omega {:?}",
            s.t_s,
            st.omega_body_radps
        );
        assert!(
            st.velocity_mps[0].abs() < 1e-12 && st.velocity_mps[1].abs() < 1e-12,
            "t {} s: horizontal velocity {:?}",
            s.t_s,
            st.velocity_mps
        );
    }
    let v = -out.end.state().velocity_mps[2];
    let rel = (v - v_t).abs() / v_t;
    assert!(
        rel < 1e-6,
        "terminal speed {v} m/s vs analytic {v_t} m/s (rel {rel:e})"
    );
}

#[test]
fn free_cylinder_attitude_stays_a_rotation_through_the_thesis_vortex() {
    let wind = VortexConfig::thesis_vane5().build().unwrap();
    let coefficients = CylinderCoefficients::builtin();
    let pressure = PressureForce::Gradient {
        volume_m3: cylinder_volume(CYL_D_M, CYL_L_M),
    };
    let d = cylinder(&*wind, &coefficients, &pressure, true);
    let s0 = State::at_rest(Vec3::new(TEST1_R0_M, 0.0, TEST1_H0_M));
    let (out, samples) = run(&d, s0, &rk4(1e-4, 2.0));
    for s in &samples {
        let (err, det) = orthogonality_error(s.state.attitude);
        assert!(
            err < 1e-12 && (det - 1.0).abs() < 1e-12,
            "t {} s: |R^T R - I| = {err:e}, det R = {det}",
            s.t_s
        );
    }
    let end = out.end.state();
    let (err, det) = orthogonality_error(end.attitude);
    assert!(
        err < 1e-12 && (det - 1.0).abs() < 1e-12,
        "final attitude: |R^T R - I| = {err:e}, det R = {det}"
    );
    // It did turn, so the check is not of the identity.
    let turned = end.attitude.angle_to(&UnitQuaternion::identity());
    assert!(
        turned > 0.1,
        "final attitude only {turned} rad from the start"
    );
}
