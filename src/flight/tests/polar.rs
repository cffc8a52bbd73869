//! The polar form of the inertial equations of motion (docs/design.md §7),
//! `r'' - r theta'^2 = a_r` and `r theta'' + 2 r' theta' = a_theta`, checked
//! on a computed path in the thesis vortex.

use super::*;

// ---------------------------------------------------------------------------
// d. r'' - r theta'^2 = a_r (and r theta'' + 2 r' theta' = a_theta) on a
//    computed path.

/// Angle from the horizontal projection of `a` to that of `b`, rad, in (-pi, pi].
fn turn(a: Vec3, b: Vec3) -> f64 {
    let cross = a[0] * b[1] - a[1] * b[0];
    let dot = a[0] * b[0] + a[1] * b[1];
    cross.atan2(dot)
}

#[test]
fn polar_equations_hold_on_a_computed_thesis_path() {
    let wind = VortexConfig::thesis_vane5().build().unwrap();
    let wind: &dyn WindField = &*wind;
    let pressure = PressureForce::for_sphere(wind, SPHERE_D_M / 2.0, SphereQuadrature::default());
    let d = sphere(
        wind,
        &StandardDragCurve,
        &pressure,
        Air::default(),
        SPHERE_M_KG,
    );
    let dt = 1e-4;
    let s0 = State::at_rest(Vec3::new(TEST1_R0_M, 0.0, TEST1_H0_M));
    let (_, samples) = run(&d, s0, &rk4(dt, 2.0));
    // Step ends only, on the uniform grid t = k dt (no impact sample, no
    // shortened last step).
    let path: Vec<&Sample> = samples
        .iter()
        .enumerate()
        .filter(|(k, s)| s.kind == SampleKind::Step && (s.t_s - *k as f64 * dt).abs() < 1e-9)
        .map(|(_, s)| s)
        .collect();
    assert!(path.len() > 1000, "only {} steps", path.len());
    let h = dt;
    let (mut res_r, mut res_t) = (0.0f64, 0.0f64);
    let (mut scale_r, mut scale_t) = (0.0f64, 0.0f64);
    let (mut centripetal, mut coriolis) = (0.0f64, 0.0f64);
    for w in path.windows(3) {
        let (p0, p1, p2) = (
            w[0].state.position_m,
            w[1].state.position_m,
            w[2].state.position_m,
        );
        let r = |p: Vec3| p[0].hypot(p[1]);
        let (r0, r1, r2) = (r(p0), r(p1), r(p2));
        let r_dot = (r2 - r0) / (2.0 * h);
        let r_ddot = (r2 - 2.0 * r1 + r0) / (h * h);
        let (d01, d12) = (turn(p0, p1), turn(p1, p2));
        let th_dot = (d01 + d12) / (2.0 * h);
        let th_ddot = (d12 - d01) / (h * h);
        let a = d.accelerations(w[1].t_s, &w[1].state).linear;
        let e_r = Vec3::new(p1[0] / r1, p1[1] / r1, 0.0);
        let e_t = Vec3::new(-p1[1] / r1, p1[0] / r1, 0.0);
        let (a_r, a_t) = (a.dot(&e_r), a.dot(&e_t));
        res_r = res_r.max((r_ddot - r1 * th_dot * th_dot - a_r).abs());
        res_t = res_t.max((r1 * th_ddot + 2.0 * r_dot * th_dot - a_t).abs());
        scale_r = scale_r.max(a_r.abs());
        scale_t = scale_t.max(a_t.abs());
        centripetal = centripetal.max(r1 * th_dot * th_dot);
        coriolis = coriolis.max((2.0 * r_dot * th_dot).abs());
    }
    assert!(
        res_r < 1e-3 * scale_r,
        "radial: max |r'' - r theta'^2 - a_r| = {res_r:e} m/s^2, max |a_r| = {scale_r:e}"
    );
    assert!(
        res_t < 1e-3 * scale_t,
        "tangential: max |r theta'' + 2 r' theta' - a_theta| = {res_t:e} m/s^2, max |a_theta| = {scale_t:e}"
    );
    // The terms the study's polar equations get wrong are not negligible on
    // this path, so leaving them out would fail the checks above.
    assert!(
        centripetal > 0.1 * scale_r && coriolis > 0.1 * scale_t,
        "centripetal {centripetal:e} vs a_r {scale_r:e}, Coriolis {coriolis:e} vs a_theta {scale_t:e}"
    );
}
