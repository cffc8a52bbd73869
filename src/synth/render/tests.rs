use super::write::{frame_name, write_rendered, FrameFormat};
use super::*;
use crate::synth::camera::PinholeCamera;
use crate::synth::{generate_scene, make_cameras, SceneSpec};
use image::GrayImage;

fn default_cams() -> (SceneSpec, [PinholeCamera; 2]) {
    let s = SceneSpec::default();
    let c = make_cameras(&s).unwrap();
    (s, c)
}

/// Intensity-weighted centroid of `bg - img` over a rectangle, pixel centres
/// at half-integers.
fn weighted_centroid(bg: &GrayImage, img: &GrayImage, r: [u32; 4]) -> ([f64; 2], f64) {
    let (mut s, mut sx, mut sy) = (0.0, 0.0, 0.0);
    for j in r[1]..r[3] {
        for i in r[0]..r[2] {
            let w = f64::from(bg.get_pixel(i, j)[0]) - f64::from(img.get_pixel(i, j)[0]);
            s += w;
            sx += w * (f64::from(i) + 0.5);
            sy += w * (f64::from(j) + 0.5);
        }
    }
    ([sx / s, sy / s], s)
}

#[test]
fn dot_centroids_are_near_the_projected_centres() {
    let (s, cams) = default_cams();
    let spec = RenderSpec {
        scale: 0.5,
        ..RenderSpec::default()
    };
    for cam in &cams {
        let (img, dots) = render_grid(&s, cam, &spec, 3).unwrap();
        assert_eq!((img.width(), img.height()), (960, 540));
        let complete: Vec<_> = dots.iter().filter(|d| d.complete).collect();
        assert!(complete.len() > 50, "{} dots", complete.len());
        let worst = complete
            .iter()
            .map(|d| (d.centroid_px[0] - d.centre_px[0]).hypot(d.centroid_px[1] - d.centre_px[1]))
            .fold(0.0, f64::max);
        assert!(worst < 0.05, "worst {worst}");
        // The dots' centres match the scene's grid file (scaled).
        let full = scaled_camera(cam, 1.0).unwrap();
        let d = complete[0];
        let p = full.project(s.rig.grid_point_rig(d.d_m, d.h_m)).unwrap();
        assert!((p[0] * 0.5 - d.centre_px[0]).abs() < 1e-9);
        // Dark dots on a light board.
        let [u, v] = d.centroid_px;
        assert_eq!(img.get_pixel(u as u32, v as u32)[0], DOT_LEVEL);
        assert_eq!(img.get_pixel(1, 1)[0], BACKGROUND_LEVEL);
    }
}

#[test]
fn coverage_sums_to_the_polygon_area() {
    let (s, cams) = default_cams();
    let spec = RenderSpec {
        scale: 0.5,
        texture_gray: 0.0,
        ..RenderSpec::default()
    };
    let (img, dots) = render_grid(&s, &cams[0], &spec, 3).unwrap();
    let d = dots.iter().find(|d| d.complete).unwrap();
    let poly = dot_outline(
        &scaled_camera(&cams[0], 0.5).unwrap(),
        s.rig.grid_distance_m,
        d.d_m,
        d.h_m,
        spec.dot_diameter_m,
    )
    .unwrap();
    let b = raster::bounding_box(&poly);
    let r = [
        b[0] as u32 - 1,
        b[1] as u32 - 1,
        b[2] as u32 + 2,
        b[3] as u32 + 2,
    ];
    let bg = GrayImage::from_pixel(img.width(), img.height(), image::Luma([BACKGROUND_LEVEL]));
    let (c, sum) = weighted_centroid(&bg, &img, r);
    let area = sum / f64::from(BACKGROUND_LEVEL - DOT_LEVEL);
    assert!(
        (area / d.area_px - 1.0).abs() < 0.005,
        "{area} vs {}",
        d.area_px
    );
    assert!((c[0] - d.centroid_px[0]).hypot(c[1] - d.centroid_px[1]) < 0.05);
}

#[test]
fn frame_centroid_matches_the_true_area_centroid() {
    let (s, cams) = default_cams();
    let scene = generate_scene(&s).unwrap();
    for (blur, uneven) in [(0.0, 0.0), (0.8, 0.3)] {
        let spec = RenderSpec {
            scale: 0.5,
            blur_sigma_px: blur,
            uneven_light: uneven,
            ..RenderSpec::default()
        };
        let r = FrameRenderer::new(&cams[0], &spec, 9).unwrap();
        let (bg, none) = r.render(None, false, 1);
        assert!(none.is_none());
        for row in scene.truth.iter().step_by(17) {
            let p = s.rig.vortex_to_rig(row.position_m);
            let (img, truth) = r.render(Some(p), false, 1);
            let t = truth.unwrap();
            assert!(t.complete);
            let poly = sphere_outline(r.camera(), p, spec.object_diameter_m).unwrap();
            let b = raster::bounding_box(&poly);
            let m = 1 + (3.0 * blur).ceil() as u32;
            let rect = [
                b[0] as u32 - m,
                b[1] as u32 - m,
                b[2] as u32 + m + 1,
                b[3] as u32 + m + 1,
            ];
            let (c, _) = weighted_centroid(&bg, &img, rect);
            let err = (c[0] - t.centroid_px[0]).hypot(c[1] - t.centroid_px[1]);
            assert!(err < 0.05, "blur {blur}: err {err} px");
            // The centroid and the projected centre differ, but little.
            let dc = (t.centre_px[0] - t.centroid_px[0]).hypot(t.centre_px[1] - t.centroid_px[1]);
            assert!(dc < 0.1, "{dc}");
            // About a 1 in sphere at ~3.6 m: ~6 px across at half scale.
            assert!(t.area_px > 15.0 && t.area_px < 60.0, "{}", t.area_px);
        }
    }
}

#[test]
fn sync_light_and_noise() {
    let (_, cams) = default_cams();
    let spec = RenderSpec {
        scale: 0.25,
        noise_sigma: 2.0,
        texture_gray: 0.0,
        ..RenderSpec::default()
    };
    let roi = default_sync_roi(0.25);
    let spec = RenderSpec {
        sync_roi: roi,
        ..spec
    };
    let (on, _) = render_frame(&cams[1], None, true, &spec, 5).unwrap();
    let (off, _) = render_frame(&cams[1], None, false, &spec, 5).unwrap();
    let (off2, _) = render_frame(&cams[1], None, false, &spec, 6).unwrap();
    let mean = |img: &GrayImage| {
        let mut s = 0.0;
        for j in roi[1]..roi[1] + roi[3] {
            for i in roi[0]..roi[0] + roi[2] {
                s += f64::from(img.get_pixel(i, j)[0]);
            }
        }
        s / f64::from(roi[2] * roi[3])
    };
    assert!((mean(&on) - f64::from(SYNC_LEVEL)).abs() < 1.5);
    assert!((mean(&off) - f64::from(BACKGROUND_LEVEL)).abs() < 1.5);
    assert_ne!(off, off2);
    let diff: Vec<f64> = off
        .pixels()
        .zip(off2.pixels())
        .map(|(a, b)| f64::from(a[0]) - f64::from(b[0]))
        .collect();
    let var = diff.iter().map(|d| d * d).sum::<f64>() / diff.len() as f64;
    // Two independent draws: variance 2 sigma^2 (+ rounding).
    assert!((var / 8.0 - 1.0).abs() < 0.1, "{var}");
    assert!(RenderSpec {
        uneven_light: 1.0,
        ..RenderSpec::default()
    }
    .validate()
    .is_err());
    assert!(scaled_camera(&cams[0], 0.001).is_err());
}

#[test]
fn written_folder_holds_the_images_and_render_toml() {
    let s = SceneSpec {
        sync1: 3,
        sync2: 8,
        ..SceneSpec::default()
    };
    let scene = generate_scene(&s).unwrap();
    let spec = RenderSpec {
        scale: 0.25,
        sync_roi: default_sync_roi(0.25),
        ..RenderSpec::default()
    };
    let dir = tempfile::tempdir().unwrap();
    let sum = write_rendered(dir.path(), &s, &scene, &spec, FrameFormat::Png).unwrap();
    assert_eq!(sum.image_px, [480, 270]);
    // Camera 1: frames 0 (sync 3 - 5 clipped) to the path's end.
    let n = scene.truth.len() as i64;
    assert_eq!(sum.frame_range[0], [0, 3 + 10 + n - 1]);
    assert_eq!(sum.frame_range[1], [3, 8 + 10 + n - 1]);
    for n in [
        "grid1.png",
        "grid2.png",
        "render.toml",
        "render_truth1.csv",
        "render_grid2.csv",
    ] {
        assert!(dir.path().join(n).is_file(), "{n}");
    }
    let toml = std::fs::read_to_string(dir.path().join("render.toml")).unwrap();
    let v: toml::Value = toml::from_str(&toml).unwrap();
    assert_eq!(v["sync_roi2"].as_array().unwrap().len(), 4);
    assert_eq!(v["dot_diameter_m"].as_float(), Some(0.025));
    let roi = spec.sync_roi;
    let px = |c: usize, f: i64| {
        let img = image::open(
            dir.path()
                .join(format!("frames{c}"))
                .join(frame_name(f, FrameFormat::Png)),
        )
        .unwrap()
        .into_luma8();
        assert_eq!((img.width(), img.height()), (480, 270));
        img.get_pixel(roi[0] + 1, roi[1] + 1)[0]
    };
    assert_eq!(px(1, 2), SYNC_LEVEL);
    assert_ne!(px(1, 3), SYNC_LEVEL);
    assert_eq!(px(2, 7), SYNC_LEVEL);
    assert_ne!(px(2, 8), SYNC_LEVEL);
    // No object before the path starts; the truth file lists drawn frames.
    let truth = std::fs::read_to_string(dir.path().join("render_truth2.csv")).unwrap();
    let first: i64 = truth
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert_eq!(first, 18);
    assert_eq!(truth.lines().count() - 1, sum.object_frames[1]);
    let leftovers = std::fs::read_dir(dir.path())
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .file_name()
                .to_string_lossy()
                .ends_with(".part")
        })
        .count();
    assert_eq!(leftovers, 0);
}
