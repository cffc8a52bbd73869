//! The pressure force's sign: it supplies the centripetal force that keeps a
//! neutrally buoyant, co-rotating tracer on its radius in a Rankine swirl.

use super::*;

// ---------------------------------------------------------------------------
// c. The pressure force supplies the centripetal force of a co-rotating tracer.

const RANKINE_RC_M: f64 = 0.4;
const RANKINE_VMAX_MPS: f64 = 9.7;
const TRACER_Z_M: f64 = 1.0;

/// A neutrally buoyant tracer started co-rotating at radius `r0` in a pure
/// swirl, flown by rk4 at `dt` for one revolution period: (max |r - r0| /
/// r0 over the path, signed (r_end - r0) / r0, max |z - z0|, end azimuth).
fn tracer_orbit(wind: &RankineVortex, pressure: &PressureForce, r0: f64, dt: f64) -> [f64; 4] {
    let air = Air::default();
    let mass = air.rho_kgpm3 * sphere_volume(SPHERE_D_M);
    let d = sphere(wind, &StandardDragCurve, pressure, air, mass);
    let p0 = Vec3::new(r0, 0.0, TRACER_Z_M);
    let v0 = wind.velocity(p0, 0.0);
    let period = TAU * r0 / v0.norm();
    let s0 = State {
        velocity_mps: v0,
        ..State::at_rest(p0)
    };
    let (out, samples) = run(&d, s0, &rk4(dt, period));
    assert!(!out.end.landed());
    let radius = |s: &State| s.position_m[0].hypot(s.position_m[1]);
    let mut max_dr = 0.0f64;
    let mut max_dz = 0.0f64;
    for s in &samples {
        max_dr = max_dr.max((radius(&s.state) - r0).abs() / r0);
        max_dz = max_dz.max((s.state.position_m[2] - TRACER_Z_M).abs());
    }
    let end = out.end.state();
    let azimuth = end.position_m[1].atan2(end.position_m[0]);
    [max_dr, (radius(&end) - r0) / r0, max_dz, azimuth]
}

#[test]
fn pressure_force_keeps_corotating_tracer_on_its_radius() {
    let rho = Air::default().rho_kgpm3;
    let wind = RankineVortex::new(RANKINE_RC_M, RANKINE_VMAX_MPS, 0.0, rho).unwrap();
    let radius = SPHERE_D_M / 2.0;
    let quadrature = PressureForce::Quadrature {
        radius_m: radius,
        quad: SphereQuadrature::default(),
    };
    let tabulated = PressureForce::for_sphere(&wind, radius, SphereQuadrature::default());
    assert!(matches!(tabulated, PressureForce::Radial { .. }));
    let gradient = PressureForce::Gradient {
        volume_m3: sphere_volume(SPHERE_D_M),
    };
    // Inside the core the pressure is quadratic, so the surface quadrature
    // is exactly -V grad P = m omega^2 r inward (and its table, linear in r,
    // interpolates exactly). Outside, -V grad P is the point-tracer force;
    // the surface integral over a finite sphere differs from it by about
    // 0.8 (R/r)^2 (the gradient of the potential vortex's pressure is not
    // harmonic), a physical finite-size effect that would mask the
    // integrator's convergence.
    let cases: [(&str, &PressureForce, f64); 3] = [
        ("core, quadrature", &quadrature, 0.5 * RANKINE_RC_M),
        ("core, tabulated quadrature", &tabulated, 0.5 * RANKINE_RC_M),
        ("potential, -V grad P", &gradient, 1.5 * RANKINE_RC_M),
    ];
    for (name, pressure, r0) in cases {
        let drifts: Vec<[f64; 4]> = [1e-2, 5e-3, 2.5e-3]
            .iter()
            .map(|&dt| tracer_orbit(&wind, pressure, r0, dt))
            .collect();
        for w in drifts.windows(2) {
            assert!(
                w[1][0] < w[0][0],
                "{name}: radial drift does not shrink with dt: {drifts:?}"
            );
        }
        let last = drifts[drifts.len() - 1];
        assert!(
            last[0] < 1e-6,
            "{name}: radial drift {:e} of r at dt 2.5e-3 (all: {drifts:?})",
            last[0]
        );
        for d in &drifts {
            assert!(d[2] < 1e-12, "{name}: height changed by {:e} m", d[2]);
            // It went round once: back at the start azimuth.
            assert!(d[3].abs() < 1e-3, "{name}: end azimuth {} rad", d[3]);
        }
    }
    // Without the pressure force nothing holds the tracer in: it drifts
    // outward. With the force's sign reversed (-V grad P with a negative
    // volume) it is pushed out and drifts outward faster still; so the tight
    // orbits above pin the sign.
    let reversed = PressureForce::Gradient {
        volume_m3: -sphere_volume(SPHERE_D_M),
    };
    for r0 in [0.5 * RANKINE_RC_M, 1.5 * RANKINE_RC_M] {
        let [max_dr, end_dr, _, _] = tracer_orbit(&wind, &PressureForce::Off, r0, 2.5e-3);
        assert!(
            end_dr > 1e-2 && max_dr > 1e-2,
            "r0 {r0} m without pressure force: drift {end_dr:e} of r (max {max_dr:e})"
        );
        let [_, end_rev, _, _] = tracer_orbit(&wind, &reversed, r0, 2.5e-3);
        assert!(
            end_rev > end_dr,
            "r0 {r0} m, reversed pressure force: drift {end_rev:e} of r, not beyond {end_dr:e} without it"
        );
    }
}
