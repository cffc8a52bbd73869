//! Round trips: project known 3D points onto the grid and triangulate back.
#![allow(clippy::needless_range_loop)]

use super::*;
use approx::assert_abs_diff_eq;
use proptest::prelude::*;

/// Where the ray from camera `c` through `p` meets the grid plane.
fn grid_hit(rig: &Rig, c: Vec3, p: Vec3) -> GridHit {
    let s = (rig.grid_distance_m - c[1]) / (p[1] - c[1]);
    GridHit {
        d_m: c[0] + s * (p[0] - c[0]),
        h_m: c[2] + s * (p[2] - c[2]),
    }
}

fn hits(rig: &Rig, p: Vec3) -> (GridHit, GridHit) {
    (
        grid_hit(rig, rig.camera1_rig_m, p),
        grid_hit(rig, rig.camera2_rig_m, p),
    )
}

#[test]
fn both_methods_recover_points_on_both_sides_of_the_cameras() {
    let rig = Rig::thesis();
    // Includes d1 < 0 (left of camera 1) and d2 > d (right of camera 2).
    let points = [
        [0.89, 3.0, 0.83],
        [-0.6, 1.0, 0.3],
        [2.4, 1.2, -0.1],
        [-1.5, 3.9, 1.4],
        [3.1, 0.5, 0.05],
        [0.75, 2.0, 0.0],
    ];
    let mut saw_left = false;
    let mut saw_right = false;
    for p in points {
        let (g1, g2) = hits(&rig, p.into());
        saw_left |= g1.d_m < 0.0;
        saw_right |= g2.d_m > rig.baseline_m;
        let m = triangulate(&rig, Method::Midpoint, g1, g2).unwrap();
        let t = triangulate(&rig, Method::Thesis, g1, g2).unwrap();
        for i in 0..3 {
            assert_abs_diff_eq!(m.point_rig_m[i], p[i], epsilon = 1e-9);
            assert_abs_diff_eq!(t.point_rig_m[i], m.point_rig_m[i], epsilon = 1e-9);
        }
        assert_abs_diff_eq!(m.miss_m, 0.0, epsilon = 1e-9);
        assert_abs_diff_eq!(t.z_spread_m.unwrap(), 0.0, epsilon = 1e-9);
    }
    assert!(saw_left && saw_right);
}

#[test]
fn the_studys_pi_over_2_patch_would_be_wrong() {
    // For d1 < 0 the study added pi/2 to atan(l/d1); atan2 is what is right.
    let (l, d1) = (4.2_f64, -0.5_f64);
    let patched = (l / d1).atan() + std::f64::consts::FRAC_PI_2;
    let right = l.atan2(d1);
    assert!((patched - right).abs() > 0.1);
    assert_abs_diff_eq!(
        right,
        (l / d1).atan() + std::f64::consts::PI,
        epsilon = 1e-15
    );
}

#[test]
fn general_rig_with_cameras_at_their_own_height_and_depth() {
    let mut rig = Rig::thesis();
    rig.camera1_rig_m = Vec3::new(-0.2, 0.4, 0.3);
    rig.camera2_rig_m = Vec3::new(1.7, -0.3, -0.1);
    let p = [0.9, 2.7, 0.9];
    let (g1, g2) = hits(&rig, p.into());
    let m = triangulate(&rig, Method::Midpoint, g1, g2).unwrap();
    for i in 0..3 {
        assert_abs_diff_eq!(m.point_rig_m[i], p[i], epsilon = 1e-9);
    }
    assert_eq!(
        triangulate(&rig, Method::Thesis, g1, g2),
        Err(TriangulateError::NotCanonical)
    );
}

#[test]
fn near_parallel_rays_are_rejected() {
    let rig = Rig::thesis();
    // Both cameras see the same grid point far to the side: rays nearly parallel.
    let g = GridHit { d_m: 1e6, h_m: 0.0 };
    for m in [Method::Midpoint, Method::Thesis] {
        let e = triangulate(&rig, m, g, g).unwrap_err();
        assert!(matches!(e, TriangulateError::NearParallel { .. }), "{e}");
    }
    // Diverging rays meet only behind the cameras.
    let g1 = GridHit {
        d_m: 0.42,
        h_m: 0.0,
    };
    let g2 = GridHit { d_m: 3.6, h_m: 0.0 };
    let e = triangulate(&rig, Method::Midpoint, g1, g2);
    assert!(
        matches!(e, Err(TriangulateError::BehindCamera { .. })),
        "{e:?}"
    );
    let nan = GridHit {
        d_m: f64::NAN,
        h_m: 0.0,
    };
    assert!(matches!(
        triangulate(&rig, Method::Midpoint, nan, g1),
        Err(TriangulateError::NotFinite { .. })
    ));
}

proptest! {
    #[test]
    fn thesis_and_midpoint_agree_on_exact_data(
        x in -2.0f64..3.5, y in 0.3f64..4.0, z in -0.2f64..1.8
    ) {
        let rig = Rig::thesis();
        let p = [x, y, z];
        let (g1, g2) = hits(&rig, p.into());
        let m = triangulate(&rig, Method::Midpoint, g1, g2).unwrap();
        let t = triangulate(&rig, Method::Thesis, g1, g2).unwrap();
        for i in 0..3 {
            prop_assert!((m.point_rig_m[i] - p[i]).abs() < 1e-9);
            prop_assert!((t.point_rig_m[i] - p[i]).abs() < 1e-9);
        }
    }

    #[test]
    fn miss_matches_the_skew_line_distance(
        x in -1.0f64..2.5, y in 1.0f64..3.8, z in 0.0f64..1.5,
        e1 in -0.05f64..0.05, e2 in -0.05f64..0.05
    ) {
        // Deliberately simple reference: |(c1 - c2) . (a x b)| / |a x b|.
        let rig = Rig::thesis();
        let (mut g1, g2) = hits(&rig, Vec3::new(x, y, z));
        g1.d_m += e1;
        g1.h_m += e2;
        let m = triangulate(&rig, Method::Midpoint, g1, g2).unwrap();
        let a = rig.grid_point_rig(g1.d_m, g1.h_m) - rig.camera1_rig_m;
        let b = rig.grid_point_rig(g2.d_m, g2.h_m) - rig.camera2_rig_m;
        let n = a.cross(&b);
        let reference = (rig.camera1_rig_m - rig.camera2_rig_m).dot(&n).abs() / n.norm();
        prop_assert!((m.miss_m - reference).abs() < 1e-12);
    }
}
