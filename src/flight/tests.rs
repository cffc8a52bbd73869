//! Physics acceptance tests of the Newton force models: closed-form flights,
//! the pressure force's sign, the polar form of the inertial equations of
//! motion on a computed path (docs/design.md §7), and the cylinder's attitude.

use super::cylinder::CylinderDynamics;
use super::pressure::PressureForce;
use super::sphere::SphereDynamics;
use super::{Air, Flow};
use crate::aero::cylinder::cylinder_volume;
use crate::aero::{
    reynolds, sphere_volume, CylinderCoefficients, DragCurve, SphereQuadrature, StandardDragCurve,
};
use crate::sim::{
    simulate, Dynamics, Integrator, Outcome, RunConfig, Sample, SampleKind, SampleMode, State,
};
use crate::wind::uniform::{still_air, UniformWind};
use crate::wind::{RankineVortex, VortexConfig, WindField};
use crate::Vec3;
use nalgebra::UnitQuaternion;
use std::f64::consts::{PI, TAU};

/// The study's Test-1 sphere: 25.4 mm, 0.19 g.
const SPHERE_D_M: f64 = 0.0254;
const SPHERE_M_KG: f64 = 0.19e-3;
/// Its release point in the thesis vortex.
const TEST1_R0_M: f64 = 0.305;
const TEST1_H0_M: f64 = 0.2795;
/// A 3:1 cylinder, 12.7 mm x 38.1 mm, 2 g.
const CYL_D_M: f64 = 0.0127;
const CYL_L_M: f64 = 0.0381;
const CYL_M_KG: f64 = 2.0e-3;

/// A drag coefficient independent of the Reynolds number (tests only).
#[derive(Debug, Clone, Copy)]
struct ConstantDrag(f64);

impl DragCurve for ConstantDrag {
    fn cd(&self, _re: f64) -> f64 {
        self.0
    }
    fn describe(&self) -> String {
        format!("constant C_D = {}", self.0)
    }
}

fn rk4(dt: f64, t_max_s: f64) -> RunConfig {
    RunConfig {
        integrator: Integrator::Rk4 { dt },
        t_max_s,
        sample: SampleMode::EveryStep,
    }
}

/// Run and keep every sample.
fn run<D: Dynamics>(d: &D, s0: State, cfg: &RunConfig) -> (Outcome, Vec<Sample>) {
    let mut samples = Vec::new();
    let out = simulate(d, s0, 0.0, cfg, &mut |s| samples.push(*s))
        .unwrap_or_else(|e| panic!("simulate failed: {e}"));
    (out, samples)
}

fn sphere<'a>(
    wind: &'a dyn WindField,
    drag: &'a dyn DragCurve,
    pressure: &'a PressureForce,
    air: Air,
    mass_kg: f64,
) -> SphereDynamics<'a> {
    SphereDynamics {
        flow: Flow {
            wind,
            turbulence: None,
        },
        drag,
        pressure,
        air,
        diameter_m: SPHERE_D_M,
        mass_kg,
    }
}

fn cylinder<'a>(
    wind: &'a dyn WindField,
    coefficients: &'a CylinderCoefficients,
    pressure: &'a PressureForce,
    free: bool,
) -> CylinderDynamics<'a> {
    CylinderDynamics {
        flow: Flow {
            wind,
            turbulence: None,
        },
        coefficients,
        pressure,
        air: Air::default(),
        diameter_m: CYL_D_M,
        length_m: CYL_L_M,
        mass_kg: CYL_M_KG,
        free,
    }
}

/// Root of the increasing `f` on `[lo, hi]` by bisection, to rounding.
fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    assert!(f(lo) < 0.0 && f(hi) > 0.0, "root not bracketed");
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if f(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Terminal speed of a sphere whose net weight is `weight_n`:
/// `weight = ½ rho v² C_D(Re(v)) pi D²/4`.
fn sphere_terminal_speed(air: Air, d: f64, weight_n: f64, curve: &dyn DragCurve) -> f64 {
    let area = 0.25 * PI * d * d;
    bisect(
        |v| 0.5 * air.rho_kgpm3 * v * v * curve.cd(reynolds(v, d, air.nu_m2ps)) * area - weight_n,
        0.0,
        1.0e3,
    )
}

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
