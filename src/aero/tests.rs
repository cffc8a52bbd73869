//! Tests of the sphere models: drag curves, drag, buoyancy, pressure force.

use super::*;
use crate::{Mat3, Vec3};
use approx::assert_relative_eq;
use std::f64::consts::PI;
use std::path::Path;

/// Standard-curve points (smooth sphere), e.g. Morsi & Alexander (1972),
/// Lapple & Shepherd (1940): `(Re, C_D)`.
const STANDARD_POINTS: &[(f64, f64)] = &[
    (0.1, 240.0),
    (1.0, 26.5),
    (10.0, 4.1),
    (100.0, 1.07),
    (1000.0, 0.46),
    (1e4, 0.41),
    (5e4, 0.488),
];

#[test]
fn standard_curve_matches_published_points() {
    let c = StandardDragCurve;
    for &(re, cd) in STANDARD_POINTS {
        let got = c.cd(re);
        assert!((got - cd).abs() / cd < 0.06, "Re {re}: {got} vs {cd}");
    }
    assert!((26.0..=27.7).contains(&c.cd(1.0)), "{}", c.cd(1.0));
    assert!((1.05..=1.12).contains(&c.cd(100.0)));
    assert!((0.45..=0.48).contains(&c.cd(1000.0)));
}

#[test]
fn standard_curve_in_the_study_range_is_about_0_4() {
    let c = StandardDragCurve;
    for re in [2e3, 4e3, 6e3, 8e3, 1.1e4] {
        let cd = c.cd(re);
        assert!((0.38..=0.43).contains(&cd), "Re {re}: {cd}");
    }
    for re in [3e4, 1e5] {
        let cd = c.cd(re);
        assert!((0.44..=0.50).contains(&cd), "Re {re}: {cd}");
    }
}

#[test]
fn standard_curve_clamps_and_tends_to_stokes() {
    let c = StandardDragCurve;
    assert_eq!(c.cd(1e7), c.cd(CLIFT_GAUVIN_RE_MAX));
    assert_eq!(c.cd(0.0), c.cd(CLIFT_GAUVIN_RE_MIN));
    assert!(c.cd(0.0).is_finite());
    assert!(c.cd(f64::NAN).is_nan());
    let re = 1e-3;
    assert_relative_eq!(c.cd(re), 24.0 / re, max_relative = 1e-2);
    assert!(c.describe().contains("Clift"));
}

#[test]
fn table_curve_interpolates_in_log_re_and_clamps() {
    let t = parse_drag_table(Path::new("d.csv"), "# x\nreynolds,cd\n100,1.0\n10000,0.5\n").unwrap();
    assert_eq!(t.cd(1000.0), 0.75); // halfway in log10
    assert_eq!(t.cd(1.0), 1.0);
    assert_eq!(t.cd(1e9), 0.5);
    assert_eq!(t.cd(-5.0), 1.0);
    assert!(t.cd(f64::NAN).is_nan());
    assert_eq!(t.points().len(), 2);
    assert!(t.describe().contains("d.csv"));
}

#[test]
fn table_curve_faults_name_file_line_column() {
    let p = Path::new("drag.csv");
    let cases: &[(&str, &str)] = &[
        ("reynolds,cd\n100,1\n100,0.9\n", "drag.csv:3:1:"),
        ("reynolds,cd\n100,1\n50,0.9\n", "drag.csv:3:1:"),
        ("reynolds,cd\n100,1\n-5,0.9\n", "drag.csv:3:1:"),
        ("reynolds,cd\n100,1\n200,0\n", "drag.csv:3:5:"),
        ("reynolds,cd\n100,1\n200,inf\n", "drag.csv:3:5:"),
        ("reynolds,cd\n100,1\n200,0.4x\n", "drag.csv:3:5:"),
        ("reynolds,cd\n100,1\n", "drag.csv:2:1:"),
        ("reynolds,cd\n", "drag.csv:2:1:"),
        ("re,cd\n100,1\n200,1\n", "drag.csv:1:1:"),
        ("", "drag.csv:1:1:"),
    ];
    for (text, place) in cases {
        let e = parse_drag_table(p, text).unwrap_err().to_string();
        assert!(e.starts_with(place), "{text:?}: {e}");
    }
    let e = parse_drag_table(p, "reynolds,cd\n100,1\n50,0.9\n").unwrap_err();
    assert!(
        matches!(
            e,
            AeroError::Table {
                fault: TableFault::NotIncreasing {
                    previous_line: 2,
                    ..
                },
                ..
            }
        ),
        "{e:?}"
    );
}

#[test]
fn reads_a_drag_file_and_reports_missing_ones() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cd.csv");
    std::fs::write(&path, "reynolds,cd\n1e3,0.47\n1e4,0.41\n").unwrap();
    let t = read_drag_table(&path).unwrap();
    assert_relative_eq!(t.cd(1e3), 0.47);
    let e = read_drag_table(&dir.path().join("none.csv")).unwrap_err();
    assert!(matches!(e, AeroError::Io { .. }));
    assert!(e.to_string().contains("none.csv"));
}

#[test]
fn sphere_drag_is_half_rho_u2_cd_a_along_u() {
    let u = Vec3::new(3.0, -4.0, 12.0); // |u| = 13
    let d = 0.0254;
    let f = sphere_drag(
        u,
        d,
        AIR_DENSITY_KGPM3,
        AIR_KINEMATIC_VISCOSITY_M2PS,
        &StandardDragCurve,
    );
    let re = 13.0 * d / AIR_KINEMATIC_VISCOSITY_M2PS;
    let want = 0.5 * 1.2 * 169.0 * StandardDragCurve.cd(re) * PI * d * d / 4.0;
    assert_relative_eq!(f.norm(), want, max_relative = 1e-14);
    assert_relative_eq!(f.dot(&u) / (f.norm() * 13.0), 1.0, max_relative = 1e-14);
    assert_eq!(
        sphere_drag(Vec3::zeros(), d, 1.2, 1.52e-5, &StandardDragCurve),
        Vec3::zeros()
    );
    assert_eq!(
        sphere_drag(
            Vec3::new(f64::NAN, 0.0, 0.0),
            d,
            1.2,
            1.52e-5,
            &StandardDragCurve
        ),
        Vec3::zeros()
    );
    // Tiny winds stay finite (Stokes regime: force linear in U).
    let tiny = sphere_drag(
        Vec3::new(1e-9, 0.0, 0.0),
        d,
        1.2,
        1.52e-5,
        &StandardDragCurve,
    );
    let stokes = 3.0 * PI * 1.2 * 1.52e-5 * d * 1e-9;
    assert_relative_eq!(tiny[0], stokes, max_relative = 1e-3);
}

#[test]
fn buoyancy_points_up() {
    let v = sphere_volume(0.0508);
    assert_relative_eq!(v, PI * 0.0508f64.powi(3) / 6.0);
    let b = buoyancy(v, 1.2, GRAVITY_MPS2);
    assert_eq!(b[0], 0.0);
    assert_eq!(b[1], 0.0);
    assert_relative_eq!(b[2], 1.2 * 9.81 * v);
    assert!(check_positive("diameter_m", -1.0).is_err());
    assert!(check_positive("diameter_m", f64::NAN).is_err());
    assert_eq!(check_positive("diameter_m", 0.1).unwrap(), 0.1);
}

#[test]
fn gauss_legendre_integrates_polynomials() {
    for n in 1..12 {
        let rule = gauss_legendre(n);
        assert_relative_eq!(
            rule.iter().map(|r| r.1).sum::<f64>(),
            2.0,
            max_relative = 1e-13
        );
        for k in 0..(2 * n) {
            let exact = if k % 2 == 0 {
                2.0 / (k as f64 + 1.0)
            } else {
                0.0
            };
            let got: f64 = rule.iter().map(|(x, w)| w * x.powi(k as i32)).sum();
            assert!((got - exact).abs() < 1e-13, "n {n} k {k}: {got} vs {exact}");
        }
    }
}

#[test]
fn pressure_force_of_a_linear_field_is_minus_volume_gradient() {
    let centre = Vec3::new(0.31, -0.2, 0.28);
    let r = 0.0127;
    let grad = Vec3::new(-120.0, 45.0, 7.5);
    let p = |x: Vec3| 1013.0 + grad.dot(&x);
    let vol = 4.0 / 3.0 * PI * r * r * r;
    for quad in [
        SphereQuadrature::default(),
        SphereQuadrature::new(MIN_N_THETA, MIN_N_PHI).unwrap(),
    ] {
        let f = sphere_pressure_force(centre, r, &p, &quad);
        let want = grad * (-vol);
        for i in 0..3 {
            assert!(
                (f[i] - want[i]).abs() <= 1e-12 * want.norm(),
                "{f:?} vs {want:?}"
            );
        }
    }
}

#[test]
fn pressure_force_of_a_quadratic_field_is_minus_volume_gradient_at_centre() {
    let c = Vec3::new(0.5, 0.25, -0.1);
    let r = 0.05;
    let p =
        |x: Vec3| 3.0 * x[0] * x[0] - 2.0 * x[0] * x[1] + x[2] * x[2] + 4.0 * x[1] * x[2] - x[0];
    let g = Vec3::new(
        6.0 * c[0] - 2.0 * c[1] - 1.0,
        -2.0 * c[0] + 4.0 * c[2],
        2.0 * c[2] + 4.0 * c[1],
    );
    let vol = 4.0 / 3.0 * PI * r * r * r;
    let f = sphere_pressure_force(c, r, &p, &SphereQuadrature::default());
    for i in 0..3 {
        assert!((f[i] + vol * g[i]).abs() <= 1e-12 * vol * g.norm(), "{f:?}");
    }
}

#[test]
fn pressure_force_of_the_study_profile_pulls_inward() {
    // Eq. 3.18 (Pa, r in m), valid where it rises (r < ~1.8 m).
    let p = |x: Vec3| {
        let r = x[0].hypot(x[1]);
        29.3 * r.powi(3) - 157.29 * r * r + 281.658 * r - 176.81
    };
    let centre = Vec3::new(0.3, 0.4, 0.2); // r = 0.5
    let radius = 0.0254;
    let f = sphere_pressure_force(centre, radius, &p, &SphereQuadrature::default());
    let fine = sphere_pressure_force(centre, radius, &p, &SphereQuadrature::new(40, 80).unwrap());
    for i in 0..3 {
        assert!(
            (f[i] - fine[i]).abs() < 1e-9 * fine.norm(),
            "{f:?} vs {fine:?}"
        );
    }
    let dpdr = 3.0 * 29.3 * 0.25 - 2.0 * 157.29 * 0.5 + 281.658;
    let vol = 4.0 / 3.0 * PI * radius.powi(3);
    let radial = (f[0] * 0.3 + f[1] * 0.4) / 0.5;
    assert!(radial < 0.0);
    assert_relative_eq!(radial, -vol * dpdr, max_relative = 1e-2);
    assert!(f[2].abs() < 1e-12 * f.norm());
    // A constant field has no net force.
    let c = sphere_pressure_force(centre, radius, &|_| 101_325.0, &SphereQuadrature::default());
    assert!(c.norm() < 1e-12 * 101_325.0 * radius * radius);
}

#[test]
fn quadrature_rejects_bad_shapes() {
    assert!(SphereQuadrature::new(1, 8).is_err());
    assert!(SphereQuadrature::new(6, 2).is_err());
    assert!(SphereQuadrature::new(MAX_QUAD_POINTS_PER_AXIS + 1, 8).is_err());
    let q = SphereQuadrature::default();
    assert_eq!(q.len(), DEFAULT_N_THETA * DEFAULT_N_PHI);
    assert_eq!(q.shape(), (DEFAULT_N_THETA, DEFAULT_N_PHI));
    assert!(!q.is_empty());
    // Surface area and ∮ n n dA = (4 pi / 3) I.
    let xx = q.integrate_times_normal(&|n| n[0]);
    assert_relative_eq!(xx[0], 4.0 * PI / 3.0, max_relative = 1e-14);
    assert!(xx[1].abs() < 1e-14 && xx[2].abs() < 1e-14);
}

/// Largest entry of `|mᵀ m - I|`: zero for an orthogonal matrix.
pub(super) fn orthogonality_error(m: &Mat3) -> f64 {
    (m.transpose() * m - Mat3::identity()).amax()
}

/// Whether `m` is a proper rotation (orthogonal, determinant +1) to within
/// `tol`.
pub(super) fn is_rotation(m: &Mat3, tol: f64) -> bool {
    orthogonality_error(m) <= tol && (m.determinant() - 1.0).abs() <= tol
}

/// Right-handed rotation by `angle_rad` about `axis` (any length); a zero
/// axis gives the identity.
pub(super) fn axis_angle_matrix(axis: Vec3, angle_rad: f64) -> Mat3 {
    nalgebra::Unit::try_new(axis, 0.0).map_or(Mat3::identity(), |u| {
        nalgebra::Rotation3::from_axis_angle(&u, angle_rad).into_inner()
    })
}

#[test]
fn mat3_basics() {
    let r = axis_angle_matrix(Vec3::new(1.0, 2.0, -0.5), 0.7);
    assert!(is_rotation(&r, 1e-14));
    let v = Vec3::new(0.3, -1.0, 2.0);
    let back = r.tr_mul(&(r * v));
    for i in 0..3 {
        assert_relative_eq!(back[i], v[i], epsilon = 1e-14);
    }
    assert_eq!(r.tr_mul(&v), r.transpose() * v);
    assert_eq!(r.transpose().transpose(), r);
    assert_eq!(
        Mat3::from_columns(&[r.column(0), r.column(1), r.column(2)]),
        r
    );
    // `Mat3::new` takes the entries rows first, as the study prints them.
    let m = Mat3::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0);
    assert_eq!(m.row(1).transpose(), Vec3::new(4.0, 5.0, 6.0));
    assert_eq!(m.column(1).into_owned(), Vec3::new(2.0, 5.0, 8.0));
    assert_eq!(axis_angle_matrix(Vec3::zeros(), 1.0), Mat3::identity());
    assert!(orthogonality_error(&(m * 0.0)) == 1.0);
}
