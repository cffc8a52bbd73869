//! Physics acceptance tests of the Newton force models: closed-form flights,
//! the pressure force's sign, the polar form of the inertial equations of
//! motion on a computed path (docs/design.md §7), and the cylinder's attitude.
//!
//! Shared here: the study's test bodies, a constant drag curve, the run
//! helpers and the analytic terminal speed; the tests are by topic in
//! [`terminal`] (still air and uniform wind), [`pressure`] (the co-rotating
//! tracer), [`polar`] (the polar equations on a computed path) and
//! [`attitude`] (the cylinder).

mod attitude;
mod polar;
mod pressure;
mod terminal;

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
        ..RunConfig::default()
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
