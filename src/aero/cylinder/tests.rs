//! Tests of the cylinder frames, area, table, model and loads.

use super::*;
use crate::aero::tests::{axis_angle_matrix, is_rotation, orthogonality_error};
use crate::Mat3;
use crate::Vec3;
use approx::assert_relative_eq;
use std::f64::consts::{FRAC_PI_2, PI};
use std::path::Path;

const D: f64 = 0.0445;
const L: f64 = 0.1334;
const RHO: f64 = 1.2;

/// A spread of angles, radians, away from the grid lines and symmetry planes.
const ANGLES: &[(f64, f64)] = &[
    (0.31, 0.47),
    (1.2, 0.2),
    (0.05, 1.5),
    (0.8, 0.9),
    (1.4, 1.1),
];

fn close(a: Vec3, b: Vec3, tol: f64) -> bool {
    (a - b).norm() <= tol * (1.0 + b.norm())
}

#[test]
fn eq_2_17_is_the_product_of_eq_2_16_and_2_15_and_a_rotation() {
    for &(t, m) in ANGLES.iter().chain(&[(-2.0, 3.0), (4.0, -1.0)]) {
        let prod = r_y_prime(t) * r_z_star(m);
        let closed = r_y_prime_z_star(m, t);
        for i in 0..3 {
            assert!(close(
                prod.row(i).transpose(),
                closed.row(i).transpose(),
                1e-15
            ));
        }
        for r in [
            r_z_star(m),
            r_y_prime(t),
            closed,
            attitude_from_pitch_yaw(t, m),
        ] {
            assert!(is_rotation(&r, 1e-14));
        }
    }
}

#[test]
fn printed_eq_3_32_is_not_a_rotation() {
    // With the typo the matrix is orthogonal only by accident (theta_G = omega).
    let bad = eq_3_32_as_printed(0.4, 0.9, 0.2);
    assert!(orthogonality_error(&bad) > 1e-3);
    assert!(is_rotation(&eq_3_32_as_printed(0.4, 0.9, 0.9), 1e-14));
}

#[test]
fn global_attitude_reading() {
    let a0 = attitude_from_pitch_yaw(0.0, 0.0);
    assert_eq!(a0, Mat3::identity());
    let up = attitude_from_pitch_yaw(0.3, 0.0).column(0).into_owned();
    assert!(close(up, Vec3::new(0.3f64.cos(), 0.0, 0.3f64.sin()), 1e-15));
    let left = attitude_from_pitch_yaw(0.0, 0.3).column(0).into_owned();
    assert!(close(
        left,
        Vec3::new(0.3f64.cos(), 0.3f64.sin(), 0.0),
        1e-15
    ));
    let a = attitude_from_pitch_yaw(0.2, -0.7);
    assert!(close(end_point_a(&a, 2.0), a.column(0).into_owned(), 1e-15));
}

#[test]
fn wind_angles_round_trip() {
    assert!(close(
        wind_direction_in_body(0.0, 0.0),
        Vec3::new(0.0, 1.0, 0.0),
        0.0
    ));
    assert!(close(
        wind_direction_in_body(0.0, FRAC_PI_2),
        Vec3::new(-1.0, 0.0, 0.0),
        1e-16
    ));
    assert!(close(
        wind_direction_in_body(FRAC_PI_2, FRAC_PI_2),
        Vec3::new(0.0, 0.0, -1.0),
        1e-16
    ));
    assert_eq!(
        pitch_yaw_of_wind_in_body(Vec3::new(0.0, 2.0, 0.0)),
        Some((0.0, 0.0))
    );
    assert_eq!(pitch_yaw_of_wind_in_body(Vec3::zeros()), None);
    for &(t, m) in ANGLES {
        let u = wind_direction_in_body(t, m);
        let (t2, m2) = pitch_yaw_of_wind_in_body(u * 3.0).unwrap();
        assert_relative_eq!(t2, t, epsilon = 1e-12);
        assert_relative_eq!(m2, m, epsilon = 1e-12);
    }
}

#[test]
fn projected_area_broadside_and_end_on() {
    let broad = D * L;
    let end = PI * D * D / 4.0;
    for t in [0.0, 0.5, 1.0, FRAC_PI_2, 2.5, -1.0] {
        assert_relative_eq!(projected_area(D, L, t, 0.0), broad, max_relative = 1e-15);
    }
    for m in [0.0, 0.5, 1.0, FRAC_PI_2, -2.0] {
        assert_relative_eq!(
            projected_area(D, L, FRAC_PI_2, m),
            broad,
            max_relative = 1e-15
        );
    }
    assert_relative_eq!(
        projected_area(D, L, 0.0, FRAC_PI_2),
        end,
        max_relative = 1e-15
    );
    assert_relative_eq!(
        projected_area(D, L, PI, -FRAC_PI_2),
        end,
        max_relative = 1e-15
    );
    // The exact silhouette D L sin(alpha) + pi D²/4 |cos(alpha)|.
    for &(t, m) in ANGLES {
        let ca = wind_direction_in_body(t, m).dot(&Vec3::x()).abs();
        let sa = (1.0 - ca * ca).sqrt();
        assert_relative_eq!(
            projected_area(D, L, t, m),
            broad * sa + end * ca,
            max_relative = 1e-14
        );
    }
}

#[test]
fn inertia_and_volume() {
    let [ix, iy, iz] = solid_cylinder_inertia(0.0114, D, L);
    assert_relative_eq!(ix, 0.0114 * D * D / 8.0);
    assert_relative_eq!(iy, 0.0114 * (3.0 * (D / 2.0).powi(2) + L * L) / 12.0);
    assert_eq!(iy, iz);
    assert_relative_eq!(cylinder_volume(D, L), PI * D * D * L / 4.0);
}

#[test]
fn builtin_table_is_the_stated_model_anchored_at_eq_2_34() {
    let t = CylinderCoefficients::builtin();
    assert!(t.describe().contains(BUILTIN_TABLE_NAME));
    let parsed = parse_cylinder_table(Path::new(BUILTIN_TABLE_NAME), BUILTIN_TABLE_TEXT).unwrap();
    assert_eq!(parsed, t, "builtin() must come from the shipped file");
    assert!(BUILTIN_TABLE_TEXT.contains("THIS FILE IS A MODEL, NOT MEASUREMENTS"));
    let grid = [0.0, 30.0, 60.0, 90.0];
    assert_eq!(t.pitch_grid_deg(), grid);
    assert_eq!(t.yaw_grid_deg(), grid);
    let model = CrossflowModel::CRAWFORD_3TO1;
    for (ip, p) in grid.iter().enumerate() {
        for (iy, y) in grid.iter().enumerate() {
            let got = t.node(ip, iy).unwrap();
            let want = if *y == 0.0 {
                EQ_2_34
            } else {
                model.coeffs(p.to_radians(), y.to_radians())
            };
            for k in 0..3 {
                assert!(
                    (got.cf[k] - want.cf[k]).abs() < 6e-5,
                    "{p}/{y} cf{k}: {got:?}"
                );
                assert!(
                    (got.cm[k] - want.cm[k]).abs() < 6e-5,
                    "{p}/{y} cm{k}: {got:?}"
                );
            }
        }
    }
    assert_eq!(t.node(0, 0), Some(EQ_2_34));
    assert_eq!(t.lookup(0.0, 0.0), EQ_2_34);
    assert_eq!(t.node(4, 0), None);
}

#[test]
fn lookup_is_bilinear_inside_the_first_quadrant() {
    let t = CylinderCoefficients::builtin();
    let n = |ip, iy| t.node(ip, iy).unwrap();
    let r = |d: f64| d.to_radians();
    assert_eq!(t.lookup(r(30.0), r(60.0)), n(1, 2));
    let mid = t.lookup(r(45.0), r(75.0));
    for k in 0..3 {
        let avg = (n(1, 2).cf[k] + n(1, 3).cf[k] + n(2, 2).cf[k] + n(2, 3).cf[k]) / 4.0;
        assert_relative_eq!(mid.cf[k], avg, epsilon = 1e-12);
    }
    // Pitch rows at yaw 0 come back as given.
    assert_eq!(t.lookup(r(60.0), 0.0), n(2, 0));
    assert!(t.lookup(f64::NAN, 0.0).cf[0].is_nan());
    assert!(t.lookup_wind(Vec3::zeros()).cm[2].is_nan());
}

/// `(transform of the angles, signs of cf, signs of cm)` from the module docs.
type Sym = (fn(f64, f64) -> (f64, f64), [f64; 3], [f64; 3]);

const SYMMETRIES: &[Sym] = &[
    (|t, m| (-t, m), [1.0, 1.0, -1.0], [-1.0, -1.0, 1.0]),
    (|t, m| (PI - t, m), [-1.0, 1.0, 1.0], [1.0, -1.0, -1.0]),
    (|t, m| (t, PI - m), [1.0, -1.0, 1.0], [-1.0, 1.0, -1.0]),
    (|t, m| (t, -m), [-1.0, 1.0, -1.0], [-1.0, 1.0, -1.0]),
    (|t, m| (t + PI, m), [-1.0, 1.0, -1.0], [-1.0, 1.0, -1.0]),
    (|t, m| (t + PI, -m), [1.0, 1.0, 1.0], [1.0, 1.0, 1.0]),
];

#[test]
fn lookup_extends_the_table_by_the_documented_sign_flips() {
    let t = CylinderCoefficients::builtin();
    for &(p, y) in ANGLES {
        let base = t.lookup(p, y);
        for (f, scf, scm) in SYMMETRIES {
            let (p2, y2) = f(p, y);
            let got = t.lookup(p2, y2);
            for k in 0..3 {
                assert_relative_eq!(got.cf[k], scf[k] * base.cf[k], epsilon = 1e-12);
                assert_relative_eq!(got.cm[k], scm[k] * base.cm[k], epsilon = 1e-12);
            }
        }
        // Lookup by wind vector agrees with lookup by angles.
        let w = t.lookup_wind(wind_direction_in_body(p, y) * 2.5);
        for k in 0..3 {
            assert_relative_eq!(w.cf[k], base.cf[k], epsilon = 1e-12);
            assert_relative_eq!(w.cm[k], base.cm[k], epsilon = 1e-12);
        }
    }
}

#[test]
fn crossflow_model_is_covariant_and_zero_where_symmetry_demands() {
    let m = CrossflowModel::CRAWFORD_3TO1;
    let end_on = m.coeffs(0.0, FRAC_PI_2);
    assert!(close(end_on.cf, Vec3::new(-0.8, 0.0, 0.0), 1e-15) && end_on.cm.norm() < 1e-15);
    let broad = m.coeffs(0.7, 0.0);
    assert!(close(broad.cf, Vec3::new(0.0, 1.01, 0.0), 1e-15) && broad.cm.norm() < 1e-15);
    for &(p, y) in ANGLES {
        let u = wind_direction_in_body(p, y);
        let c = m.coeffs_for_wind(u);
        // Roll about the axis rotates loads with the wind.
        let roll = axis_angle_matrix(Vec3::x(), 0.83);
        let cr = m.coeffs_for_wind(roll * u);
        assert!(close(cr.cf, roll * c.cf, 1e-13) && close(cr.cm, roll * c.cm, 1e-13));
        // The moment turns the axis away from the wind (toward broadside).
        let turn = c.cm.cross(&Vec3::x());
        assert!(turn.dot(&u) * u[0].signum() <= 1e-15);
        assert_eq!(c.cm[0], 0.0);
    }
}

#[test]
fn broadside_wind_returns_eq_2_34() {
    let t = CylinderCoefficients::builtin();
    for &(pg, yg) in &[(0.0, 0.0), (0.4, -1.1), (-0.2, 2.5)] {
        let a = attitude_from_pitch_yaw(pg, yg);
        let u = a.column(1).into_owned() * 7.0; // along +y_p
        let loads = cylinder_loads(&a, u, D, L, RHO, &t);
        let q_a = 0.5 * RHO * 49.0 * D * L;
        assert_relative_eq!(loads.area_m2, D * L, max_relative = 1e-14);
        assert!(loads.pitch_rad.abs() < 1e-12 && loads.yaw_rad.abs() < 1e-12);
        let cf = a.tr_mul(&loads.force_world) * (1.0 / q_a);
        let cm = loads.moment_body * (1.0 / (q_a * D));
        assert!(close(cf, EQ_2_34.cf, 1e-12), "{cf:?}");
        assert!(close(cm, EQ_2_34.cm, 1e-12), "{cm:?}");
    }
}

#[test]
fn end_on_wind_gives_axial_drag_along_the_wind() {
    let t = CylinderCoefficients::builtin();
    let a = attitude_from_pitch_yaw(0.3, 0.9);
    let u = a.column(0).into_owned() * (-5.0); // onto end a
    let loads = cylinder_loads(&a, u, D, L, RHO, &t);
    let want = u * (0.5 * RHO * 5.0 * 0.8 * PI * D * D / 4.0);
    // 1e-16 of rounding across the axis is ~1e-8 rad of angle: A_p moves by ~1e-7.
    assert!(
        close(loads.force_world, want, 1e-6),
        "{:?}",
        loads.force_world
    );
    assert!(loads.moment_body.norm() < 1e-15);
    assert_relative_eq!(loads.yaw_rad, FRAC_PI_2, epsilon = 1e-12);
}

#[test]
fn zero_wind_gives_zero_loads() {
    let t = CylinderCoefficients::builtin();
    let l = cylinder_loads(&Mat3::identity(), Vec3::zeros(), D, L, RHO, &t);
    assert_eq!(l, Loads::default());
    let l = cylinder_loads(
        &Mat3::identity(),
        Vec3::new(f64::INFINITY, 0.0, 0.0),
        D,
        L,
        RHO,
        &t,
    );
    assert_eq!(l, Loads::default());
}

#[test]
fn study_route_through_the_wind_frame_agrees_for_a_symmetric_model() {
    let m = CrossflowModel::CRAWFORD_3TO1;
    let winds = [
        Vec3::new(3.0, -1.0, 0.5),
        Vec3::new(-0.2, 4.0, -2.0),
        Vec3::new(1.0, 1.0, 3.0),
    ];
    for (i, &(pg, yg)) in ANGLES.iter().enumerate() {
        let a = attitude_from_pitch_yaw(pg - 0.5, 2.0 * yg);
        let u = winds[i % winds.len()];
        // Direct: body-frame wind.
        let ub = a.tr_mul(&(u * (1.0 / u.norm())));
        let (pb, yb) = pitch_yaw_of_wind_in_body(ub).unwrap();
        let cb = m.coeffs(pb, yb);
        // Study: end point a in the wind frame (Eq. 3.31-3.33), then Eq. 3.38.
        let w = wind_frame(u).unwrap();
        assert!(is_rotation(&w.matrix, 1e-14));
        assert!(close(
            w.matrix.column(1).into_owned(),
            u * (1.0 / u.norm()),
            1e-14
        ));
        assert_relative_eq!(w.tau_rad, w.gamma_rad - FRAC_PI_2, epsilon = 1e-15);
        let xa = axis_in_wind_frame(&w, end_point_a(&a, L));
        let (pt, yt) = pitch_yaw_from_axis_in_wind_frame(xa).unwrap();
        // Same angle between wind and axis.
        assert_relative_eq!(
            (yb.sin() * pb.cos()).abs(),
            (yt.sin() * pt.cos()).abs(),
            epsilon = 1e-12
        );
        assert_relative_eq!(
            projected_area(D, L, pb, yb),
            projected_area(D, L, pt, yt),
            max_relative = 1e-12
        );
        let ct = m.coeffs(pt, yt);
        let f_direct = a * cb.cf;
        let f_study = tunnel_body_to_world(&w, pt, yt, ct.cf);
        assert!(
            close(f_direct, f_study, 1e-12),
            "{f_direct:?} vs {f_study:?}"
        );
        let m_study = tunnel_body_to_world(&w, pt, yt, ct.cm);
        assert!(close(a * cb.cm, m_study, 1e-12));
    }
}
