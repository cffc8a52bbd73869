//! Closed-form sphere flights: the terminal velocity in still air with
//! buoyancy, a neutrally buoyant sphere at rest, and accelerating in a
//! uniform wind with a constant drag coefficient and no gravity.

use super::*;

// ---------------------------------------------------------------------------
// a. Terminal velocity in still air, with buoyancy.

#[test]
fn sphere_reaches_analytic_terminal_velocity_with_buoyancy() {
    let air = Air::default();
    let wind = still_air();
    let pressure = PressureForce::for_sphere(&wind, SPHERE_D_M / 2.0, SphereQuadrature::default());
    let d = sphere(&wind, &StandardDragCurve, &pressure, air, SPHERE_M_KG);
    let buoyancy_n = air.rho_kgpm3 * sphere_volume(SPHERE_D_M) * air.g_mps2;
    let weight_n = SPHERE_M_KG * air.g_mps2;
    let v_t = sphere_terminal_speed(air, SPHERE_D_M, weight_n - buoyancy_n, &StandardDragCurve);
    let v_t_no_buoyancy = sphere_terminal_speed(air, SPHERE_D_M, weight_n, &StandardDragCurve);
    // Time constant v_t / g ~ 0.37 s: 12 s is over 30 of them.
    let t_max = 12.0;
    let s0 = State::at_rest(Vec3::new(0.0, 0.0, 200.0));
    for cfg in [
        rk4(1e-3, t_max),
        RunConfig {
            integrator: Integrator::adaptive(),
            t_max_s: t_max,
            sample: SampleMode::EveryStep,
            ..RunConfig::default()
        },
    ] {
        let name = cfg.integrator.name();
        let (out, _) = run(&d, s0, &cfg);
        assert!(!out.end.landed(), "{name}: landed: {:?}", out.end);
        let s = out.end.state();
        let v = s.velocity_mps;
        assert!(v[2] < 0.0, "{name}: not falling: {v:?}");
        assert!(
            v[0].abs() < 1e-15 && v[1].abs() < 1e-15,
            "{name}: horizontal drift {v:?}"
        );
        let rel = (-v[2] - v_t).abs() / v_t;
        assert!(
            rel < 1e-6,
            "{name}: terminal speed {} m/s vs analytic {v_t} m/s (rel {rel:e})",
            -v[2]
        );
        // Buoyancy is counted: the speed is far from the no-buoyancy one.
        let rel_nb = (-v[2] - v_t_no_buoyancy).abs() / v_t_no_buoyancy;
        assert!(
            rel_nb > 1e-2,
            "{name}: speed {} m/s too close to the no-buoyancy {v_t_no_buoyancy} m/s",
            -v[2]
        );
    }
}

#[test]
fn neutrally_buoyant_sphere_stays_at_rest_in_still_air() {
    let air = Air::default();
    let wind = still_air();
    let pressure = PressureForce::Quadrature {
        radius_m: SPHERE_D_M / 2.0,
        quad: SphereQuadrature::default(),
    };
    let mass = air.rho_kgpm3 * sphere_volume(SPHERE_D_M);
    let d = sphere(&wind, &StandardDragCurve, &pressure, air, mass);
    let p0 = Vec3::new(0.1, -0.2, 1.0);
    let (out, samples) = run(&d, State::at_rest(p0), &rk4(1e-2, 5.0));
    assert!(!out.end.landed());
    for s in &samples {
        let dp = (s.state.position_m - p0).norm();
        let v = s.state.speed_mps();
        assert!(
            dp < 1e-12 && v < 1e-12,
            "t {} s: moved {dp:e} m, speed {v:e} m/s",
            s.t_s
        );
    }
}

// ---------------------------------------------------------------------------
// b. Accelerating in a uniform wind with constant C_D, no gravity.

#[test]
fn sphere_in_uniform_wind_matches_closed_form() {
    let air = Air {
        g_mps2: 0.0,
        ..Air::default()
    };
    let u_wind = 10.0;
    let cd = 0.47;
    let wind = UniformWind {
        velocity_mps: Vec3::new(u_wind, 0.0, 0.0),
    };
    let drag = ConstantDrag(cd);
    let pressure = PressureForce::Off;
    let d = sphere(&wind, &drag, &pressure, air, SPHERE_M_KG);
    // du/dt = k (U - u)^2, k = rho C_D A / (2 m).
    let k = air.rho_kgpm3 * cd * 0.25 * PI * SPHERE_D_M * SPHERE_D_M / (2.0 * SPHERE_M_KG);
    let exact = |t: f64| {
        let s = 1.0 + k * u_wind * t;
        (u_wind * t - s.ln() / k, u_wind - u_wind / s)
    };
    let p0 = Vec3::new(0.0, 0.0, 1.0);
    let t_max = 3.0;
    let cases = [
        (rk4(1e-3, t_max), 1e-8),
        (
            RunConfig {
                integrator: Integrator::Adaptive {
                    rtol: 1e-9,
                    atol: 1e-12,
                    dt_initial: 1e-4,
                    dt_max: 0.01,
                },
                t_max_s: t_max,
                sample: SampleMode::EveryStep,
                ..RunConfig::default()
            },
            1e-9,
        ),
    ];
    for (cfg, tol) in cases {
        let name = cfg.integrator.name();
        let (out, samples) = run(&d, State::at_rest(p0), &cfg);
        assert!(!out.end.landed());
        assert!(samples.len() > 100, "{name}: {} samples", samples.len());
        let (mut err_x, mut err_u) = (0.0f64, 0.0f64);
        for s in samples.iter().filter(|s| s.t_s >= 0.01) {
            let (x, u) = exact(s.t_s);
            let st = s.state;
            err_x = err_x.max((st.position_m[0] - p0[0] - x).abs() / x);
            err_u = err_u.max((st.velocity_mps[0] - u).abs() / u);
            assert!(
                st.position_m[1] == p0[1]
                    && st.position_m[2] == p0[2]
                    && st.velocity_mps[1] == 0.0
                    && st.velocity_mps[2] == 0.0,
                "{name}: left the x axis: {st}"
            );
        }
        assert!(
            err_x < tol && err_u < tol,
            "{name}: max relative error x {err_x:e}, u {err_u:e} (tolerance {tol:e})"
        );
    }
}
