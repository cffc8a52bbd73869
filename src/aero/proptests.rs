//! Property tests: rotations, rotational consistency of the loads, and
//! fuzzing of both table readers.

use super::cylinder::*;
use super::tests::{axis_angle_matrix, is_rotation, orthogonality_error};
use super::*;
use crate::Vec3;
use proptest::prelude::*;
use std::path::Path;

const TOL: f64 = 1e-13;

fn angle() -> impl Strategy<Value = f64> {
    -10.0f64..10.0
}

fn vec3(r: f64) -> impl Strategy<Value = Vec3> {
    [-r..r, -r..r, -r..r].prop_map(Vec3::from)
}

fn close(a: Vec3, b: Vec3, tol: f64) -> bool {
    (a - b).norm() <= tol * (1.0 + b.norm())
}

/// Text made of the characters tables are made of, plus some noise.
fn table_like_text() -> impl Strategy<Value = String> {
    let piece = prop_oneof![
        Just("pitch_deg,yaw_deg,cfx,cfy,cfz,cmx,cmy,cmz\n".to_string()),
        Just("reynolds,cd\n".to_string()),
        Just("#".to_string()),
        Just(",".to_string()),
        Just("\n".to_string()),
        Just("\r\n".to_string()),
        Just("-".to_string()),
        Just(".".to_string()),
        Just("e".to_string()),
        Just("NaN".to_string()),
        Just("inf".to_string()),
        Just("0".to_string()),
        Just("30".to_string()),
        Just("90".to_string()),
        "[0-9]{1,4}",
        "[ -~]{0,6}",
        "\\PC{0,3}",
    ];
    prop::collection::vec(piece, 0..60).prop_map(|v| v.concat())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn every_rotation_matrix_is_proper_orthogonal(a in angle(), b in angle(), axis in vec3(2.0)) {
        for m in [
            r_z_star(a),
            r_y_prime(b),
            r_y_prime_z_star(a, b),
            attitude_from_pitch_yaw(a, b),
            r_y_prime_z_star(a, b).transpose(),
            axis_angle_matrix(axis, a),
        ] {
            prop_assert!(orthogonality_error(&m) < TOL, "{m:?}");
            prop_assert!((m.determinant() - 1.0).abs() < TOL, "{m:?}");
        }
        let u = [a.cos(), b.sin(), 0.3];
        let w = wind_frame(u.into()).unwrap();
        prop_assert!(is_rotation(&w.matrix, TOL));
    }

    #[test]
    fn loads_rotate_with_the_whole_configuration(
        pg in angle(), yg in angle(), u in vec3(12.0), spin in angle(), tilt in vec3(1.0),
    ) {
        prop_assume!(u.norm() > 1e-3);
        let t = CylinderCoefficients::builtin();
        let a = attitude_from_pitch_yaw(pg, yg);
        let base = cylinder_loads(&a, u, 0.0445, 0.1334, 1.2, &t);
        // About z (the vortex axis), and about an arbitrary axis.
        for q in [axis_angle_matrix(Vec3::z(), spin), axis_angle_matrix(tilt, spin)] {
            let rotated = cylinder_loads(&(q * a), q * u, 0.0445, 0.1334, 1.2, &t);
            prop_assert!(close(rotated.force_world, q * base.force_world, 1e-12));
            prop_assert!(close(rotated.moment_body, base.moment_body, 1e-12));
            prop_assert!((rotated.area_m2 - base.area_m2).abs() < 1e-15);
        }
        prop_assert!(base.force_world.iter().chain(&base.moment_body).all(|v| v.is_finite()));
        prop_assert!((0.0..=std::f64::consts::PI).contains(&base.yaw_rad));
    }

    #[test]
    fn lookup_is_finite_everywhere(p in angle(), y in angle()) {
        let c = CylinderCoefficients::builtin().lookup(p, y);
        prop_assert!(c.cf.iter().chain(&c.cm).all(|v| v.is_finite()));
    }

    #[test]
    fn sphere_drag_is_along_the_wind_and_finite(u in vec3(60.0), d in 1e-3f64..1.0) {
        let f = sphere_drag(u, d, AIR_DENSITY_KGPM3, AIR_KINEMATIC_VISCOSITY_M2PS, &StandardDragCurve);
        prop_assert!(f.iter().all(|v| v.is_finite()));
        prop_assert!(f.dot(&u) >= 0.0);
    }

    #[test]
    fn readers_never_panic_on_table_like_text(text in table_like_text()) {
        let _ = parse_drag_table(Path::new("f.csv"), &text);
        let _ = parse_cylinder_table(Path::new("f.csv"), &text);
    }

    #[test]
    fn readers_reject_arbitrary_text(text in "\\PC*") {
        // Without the exact header line no text can be a table.
        prop_assume!(!text.contains("reynolds"));
        prop_assert!(parse_drag_table(Path::new("f.csv"), &text).is_err());
        prop_assume!(!text.contains("pitch_deg"));
        prop_assert!(parse_cylinder_table(Path::new("f.csv"), &text).is_err());
    }

    #[test]
    fn drag_table_is_within_its_points(
        mut pts in prop::collection::vec((1e-2f64..1e7, 0.05f64..50.0), 2..12),
        re in 1e-4f64..1e9,
    ) {
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        pts.dedup_by(|a, b| a.0 == b.0);
        prop_assume!(pts.len() >= 2);
        let text: String = std::iter::once("reynolds,cd\n".to_string())
            .chain(pts.iter().map(|(r, c)| format!("{r:e},{c:e}\n")))
            .collect();
        let t = parse_drag_table(Path::new("f.csv"), &text).unwrap();
        let cd = t.cd(re);
        let lo = pts.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
        let hi = pts.iter().map(|p| p.1).fold(0.0, f64::max);
        prop_assert!(cd >= lo * (1.0 - 1e-12) && cd <= hi * (1.0 + 1e-12));
    }
}
