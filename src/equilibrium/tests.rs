//! Equilibria against closed forms.

use super::*;
use crate::aero::StandardDragCurve;
use crate::object::RotationMode;
use crate::wind::{ModelKind, VortexConfig};
use approx::assert_relative_eq;

#[test]
fn rankine_solid_body_core_matches_the_conical_pendulum() {
    // Inside a Rankine core with no inflow the wind is solid-body rotation
    // (Vr = Vz = 0), so there is no drag and the balance is a conical
    // pendulum with omega = Vmax / rc, corrected for buoyancy and the
    // pressure force (-V rho omega^2 r, inward).
    let (rc, vmax) = (2.0, 8.0);
    let wind = VortexConfig::new(ModelKind::Rankine, rc, vmax)
        .build()
        .unwrap();
    let object = ObjectSpec::new(
        ObjectKind::Sphere,
        0.0254,
        None,
        0.26e-3,
        RotationMode::Fixed,
    )
    .unwrap();
    let setup = HangSetup {
        suspension_height_m: DEFAULT_SUSPENSION_HEIGHT_M,
        air: Air::default(),
        drag: &StandardDragCurve,
        coefficients: &CylinderCoefficients::builtin(),
        pressure_force: true,
    };
    let l = 0.9;
    let eq = solve_hang(&object, l, wind.as_ref(), &setup).unwrap();
    let w = vmax / rc;
    let m = object.mass_kg;
    let rho_v = 1.2 * sphere_volume(0.0254);
    // outward (m - rho V) w^2 r, upward (rho V - m) g  =>  sin(alpha) = g / (w^2 l).
    assert!(m > rho_v);
    assert_relative_eq!(eq.alpha_rad.sin(), 9.81 / (w * w * l), max_relative = 1e-6);
    assert_relative_eq!(
        eq.r_m.powi(2) + (DEFAULT_SUSPENSION_HEIGHT_M - eq.z_m).powi(2),
        l * l,
        max_relative = 1e-12
    );
}
