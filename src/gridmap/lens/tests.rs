use super::*;
use crate::gridmap::{GridDot, GridMapper};
use crate::synth::camera::PinholeCamera;
use approx::assert_relative_eq;

/// A truth model: camera 1 of the study's rig looking at the vortex, with
/// every distortion term nonzero.
pub(crate) fn truth_model(centre: Vec3) -> LensModel {
    let cam = PinholeCamera::look_at(
        centre,
        Vec3::new(0.89, 3.0, 0.36),
        1700.0,
        1920,
        1080,
        -0.08,
        0.0,
    )
    .unwrap();
    LensModel {
        centre_m: centre,
        grid_distance_m: 4.2,
        rotation: Mat3::from_rows(&[
            cam.axes[0].transpose(),
            cam.axes[1].transpose(),
            cam.axes[2].transpose(),
        ]),
        f_px: 1700.0,
        cx_px: 948.0,
        cy_px: 551.0,
        k1: -0.08,
        k2: 0.02,
        p1: 0.002,
        p2: -0.001,
    }
}

/// The model's dots on a 0.127 m lattice that land in the image.
pub(crate) fn dots_of(model: &LensModel) -> Vec<GridDot> {
    let mut dots = Vec::new();
    for j in -1..=14 {
        for i in -12..=25 {
            let (d, h) = (f64::from(i) * 0.127, f64::from(j) * 0.127 - 0.127);
            if let Some((p, _)) = model.project([d, h]) {
                if (4.0..1916.0).contains(&p[0]) && (4.0..1076.0).contains(&p[1]) {
                    dots.push(GridDot {
                        d_m: d,
                        h_m: h,
                        u_px: p[0],
                        v_px: p[1],
                    });
                }
            }
        }
    }
    dots
}

#[test]
fn fit_recovers_a_synthetic_camera_within_one_percent() {
    for centre in [Vec3::zeros(), Vec3::new(1.5, 0.0, 0.0)] {
        let truth = truth_model(centre);
        let dots = dots_of(&truth);
        let map = GridMapper::build(&dots).unwrap();
        let fit = fit_lens(&dots, map.global_homography(), centre, 4.2).unwrap();
        let m = fit.model;
        assert_relative_eq!(m.f_px, truth.f_px, max_relative = 1e-3);
        assert_relative_eq!(m.cx_px, truth.cx_px, max_relative = 1e-3);
        assert_relative_eq!(m.cy_px, truth.cy_px, max_relative = 1e-3);
        for (a, b) in [
            (m.k1, truth.k1),
            (m.k2, truth.k2),
            (m.p1, truth.p1),
            (m.p2, truth.p2),
        ] {
            assert_relative_eq!(a, b, max_relative = 1e-2);
        }
        assert!(fit.rms_px < 1e-6, "{}", fit.rms_px);
        assert!(fit.dot_rms_mm < 1e-5, "{}", fit.dot_rms_mm);
    }
}

#[test]
fn map_pixel_inverts_project_with_its_jacobian() {
    let m = truth_model(Vec3::zeros());
    let dh = [0.9, -0.3];
    let (p, j) = m.project(dh).unwrap();
    let hit = m.map_pixel(p[0], p[1], [0.7, -0.1]).unwrap();
    assert_relative_eq!(hit.dh[0], dh[0], epsilon = 1e-9);
    assert_relative_eq!(hit.dh[1], dh[1], epsilon = 1e-9);
    // Finite-difference check of the forward Jacobian.
    let e = 1e-6;
    let (q, _) = m.project([dh[0] + e, dh[1]]).unwrap();
    assert_relative_eq!((q[0] - p[0]) / e, j[(0, 0)], max_relative = 1e-4);
    assert_relative_eq!((q[1] - p[1]) / e, j[(1, 0)], max_relative = 1e-4);
    let inv = j.try_inverse().unwrap();
    assert_relative_eq!(hit.jacobian[0][1], inv[(0, 1)], max_relative = 1e-6);
    assert!(m.project([0.0, -10.0]).is_some());
    let behind = LensModel {
        grid_distance_m: -1.0,
        ..m
    };
    assert!(behind.project(dh).is_none());
}

#[test]
fn too_few_dots_are_refused() {
    let truth = truth_model(Vec3::zeros());
    let all = dots_of(&truth);
    let map = GridMapper::build(&all).unwrap();
    let dots = &all[..MIN_LENS_DOTS - 1];
    let e = fit_lens(dots, map.global_homography(), Vec3::zeros(), 4.2).unwrap_err();
    assert_eq!(
        e,
        LensError::TooFewDots {
            count: MIN_LENS_DOTS - 1
        }
    );
}
