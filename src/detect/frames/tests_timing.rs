//! The measurement in the docs of `super::runs`: the
//! run-length labeller against `imageproc`'s connected components on
//! rendered 1920x1080 frames. Ignored by default (timing, not a check):
//! `cargo test --release --lib run_labeller_timing -- --ignored --nocapture`.

use super::runs::label_runs;
use super::Roi;
use crate::synth::camera::hd_camera_at_origin;
use crate::synth::render::{FrameRenderer, RenderSpec};
use crate::Vec3;
use image::{GrayImage, Luma};
use imageproc::region_labelling::{connected_components, Connectivity};
use std::time::Instant;

/// Frames timed.
const FRAMES: usize = 40;
/// Hit threshold, grey levels (the default `min_level`).
const LEVEL: i16 = 10;

#[test]
#[ignore = "timing; run with --release -- --ignored --nocapture"]
fn run_labeller_timing() {
    let cam = hd_camera_at_origin(Vec3::new(0.0, 3.0, 0.0)).unwrap();
    let spec = RenderSpec {
        noise_sigma: 2.0,
        ..RenderSpec::default()
    };
    let r = FrameRenderer::new(&cam, &spec, 3).unwrap();
    let (bg, _) = r.render(None, false, 1);
    let frames: Vec<GrayImage> = (0..FRAMES)
        .map(|k| {
            let x = -0.5 + k as f64 / FRAMES as f64;
            r.render(Some(Vec3::new(x, 3.0, 0.1)), false, 10 + k as u64)
                .0
        })
        .collect();
    let (w, h) = bg.dimensions();
    let roi = Roi::full(w, h);
    let hit = |f: u8, b: u8| (i16::from(f) - i16::from(b)).abs() >= LEVEL;
    let t0 = Instant::now();
    let mut rle_blobs = 0;
    for f in &frames {
        let l = label_runs(f.as_raw(), bg.as_raw(), w as usize, roi, hit);
        rle_blobs += l.area.iter().filter(|&&a| a > 0).count();
    }
    let rle = t0.elapsed().as_secs_f64() / FRAMES as f64;
    let t0 = Instant::now();
    let mut ip_blobs = 0;
    for f in &frames {
        let mask = GrayImage::from_fn(w, h, |x, y| {
            Luma([u8::from(hit(f.get_pixel(x, y)[0], bg.get_pixel(x, y)[0]))])
        });
        let labels = connected_components(&mask, Connectivity::Eight, Luma([0]));
        let n = labels.as_raw().iter().copied().max().unwrap_or(0) as usize;
        let mut area = vec![0usize; n + 1];
        for &l in labels.as_raw() {
            area[l as usize] += 1;
        }
        ip_blobs += area[1..].iter().filter(|&&a| a > 0).count();
    }
    let ip = t0.elapsed().as_secs_f64() / FRAMES as f64;
    println!(
        "per frame: RLE {:.2} ms, imageproc {:.2} ms ({:.1}x); blobs {rle_blobs} / {ip_blobs}",
        rle * 1e3,
        ip * 1e3,
        ip / rle
    );
    assert_eq!(rle_blobs, ip_blobs);
}
