//! Tests of the flight settings and their defaults.

use super::*;
use crate::io::parse_source;
use crate::sim::Integrator;

#[test]
fn the_defaults_are_the_commands_defaults() {
    let s = FlightSettings::default();
    assert_eq!(s.model.vortex, parse_source(DEFAULT_VORTEX).unwrap());
    assert!(matches!(
        s.model.vortex,
        crate::io::CalibrationSource::Builtin(_)
    ));
    assert_eq!(s.model.t_max_s, DEFAULT_FLIGHT_T_MAX_S);
    assert_eq!(s.ensemble.seed, 1);
    assert!(s.ensemble.turbulence().unwrap().is_none());
    assert!(matches!(s.model.integrator(), Integrator::Adaptive { .. }));
}

#[test]
fn an_object_by_shape_needs_its_size_and_start() {
    let mut s = FlightSettings::default();
    assert!(s.case(false).unwrap_err().to_string().contains("--object"));
    s.object.kind = Some(ObjectKind::Sphere);
    s.object.diameter_m = Some(0.0254);
    assert!(s.case(false).unwrap_err().to_string().contains("--mass"));
    s.object.mass_kg = Some(0.19e-3);
    let c = s.case(false).unwrap();
    assert_eq!(c.start.r0_m, 0.0);
    assert!(s.case(true).unwrap_err().to_string().contains("--r0"));
    s.start.r0_m = Some(0.305);
    s.start.h0_m = Some(0.2795);
    assert_eq!(s.case(true).unwrap().start.h0_m, 0.2795);
}

#[test]
fn draws_are_checked_and_need_a_posterior() {
    assert!(PredictiveSettings::check_draws(0).is_err());
    assert!(PredictiveSettings::check_draws(MAX_PREDICTIVE + 1).is_err());
    let printed = ModelSettings {
        vortex: parse_source(PRINTED_VORTEX).unwrap(),
        ..ModelSettings::default()
    };
    let v = printed.vortex_config().unwrap();
    let none = PredictiveSettings::default();
    assert!(none.plan(&v).unwrap().is_none());
    let some = PredictiveSettings {
        draws: Some(5),
        point_estimate: false,
    };
    assert_eq!(some.plan(&v).unwrap_err().to_string(), NO_POSTERIOR);
}
