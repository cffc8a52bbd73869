//! Tests of listing, folder runs, background files, sync light and JPEG
//! input, on synthetic files in temporary folders.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use image::GrayImage;

use super::tests::{dist, Rng, Scene, OBJ};
use super::*;

fn touch(dir: &Path, name: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, b"x").unwrap();
    p
}

#[test]
fn listing() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for name in [
        "frame_00010.png",
        "00123.jpg",
        "cam1-000045.PNG",
        "x_7.JPEG",
        "notes.txt",
        "log_3.csv",
    ] {
        touch(d, name);
    }
    std::fs::create_dir(d.join("sub_99.png")).unwrap();
    let frames = list_frames(d).unwrap();
    let nums: Vec<i64> = frames.iter().map(|f| f.frame).collect();
    assert_eq!(nums, vec![7, 10, 45, 123]);
    assert!(frames[3].path.ends_with("00123.jpg"));

    // Without a number.
    touch(d, "grid.png");
    let e = list_frames(d).unwrap_err();
    assert!(matches!(e, FramesError::NoFrameNumber { .. }));
    assert!(e.to_string().contains("grid.png"), "{e}");
    std::fs::remove_file(d.join("grid.png")).unwrap();

    // A number beyond i64; leading zeros are not.
    touch(d, "frame_99999999999999999999999.png");
    let e = list_frames(d).unwrap_err();
    assert!(matches!(e, FramesError::FrameNumberTooLarge { .. }));
    assert!(
        e.to_string()
            .contains("99999999999999999999999 is too large"),
        "{e}"
    );
    std::fs::remove_file(d.join("frame_99999999999999999999999.png")).unwrap();
    touch(d, "frame_0000000000000000000000000011.png");
    assert!(list_frames(d).unwrap().iter().any(|f| f.frame == 11));
    std::fs::remove_file(d.join("frame_0000000000000000000000000011.png")).unwrap();

    // Duplicate.
    touch(d, "other_0045.jpg");
    let e = list_frames(d).unwrap_err();
    assert!(matches!(e, FramesError::DuplicateFrame { frame: 45, .. }));
    let msg = e.to_string();
    assert!(
        msg.contains("cam1-000045.PNG") && msg.contains("other_0045.jpg"),
        "{msg}"
    );

    // Empty (only non-image files) and missing.
    let empty = tempfile::tempdir().unwrap();
    touch(empty.path(), "readme.md");
    assert!(matches!(
        list_frames(empty.path()),
        Err(FramesError::NoImages { .. })
    ));
    let missing = d.join("nope");
    let e = list_frames(&missing).unwrap_err();
    assert!(matches!(e, FramesError::DirMissing { .. }));
    assert!(e.to_string().contains("nope"));
}

/// Writes frames with a moving object as PNG; returns the background.
fn write_sequence(dir: &Path, n: usize, first: i64) -> (GrayImage, Vec<[f64; 2]>) {
    let scene = Scene::new(320, 240, true);
    let mut rng = Rng::seed_from(11);
    let mut truth = Vec::new();
    // Written in reverse order on purpose.
    for i in (0..n).rev() {
        let c = [40.0 + 20.3 * i as f64, 60.0 + 9.7 * i as f64];
        let img = scene.frame(&[(c, 7.0, OBJ)], &mut rng);
        img.save(dir.join(format!("cam0_{:05}.png", first + i as i64)))
            .unwrap();
        truth.push(c);
    }
    truth.reverse();
    (scene.background(), truth)
}

#[test]
fn run_truncated_strict_parallel() {
    let dir = tempfile::tempdir().unwrap();
    let (bg, truth) = write_sequence(dir.path(), 12, 100);
    // Truncate frame 105.
    let bad = dir.path().join("cam0_00105.png");
    let bytes = std::fs::read(&bad).unwrap();
    std::fs::write(&bad, &bytes[..bytes.len() / 2]).unwrap();
    let frames = list_frames(dir.path()).unwrap();
    let opts = ObjectOptions::default();
    let count = AtomicUsize::new(0);
    let progress = |_: usize| {
        count.fetch_add(1, Ordering::Relaxed);
    };
    let run = detect_objects(&frames, &bg, &opts, false, &progress).unwrap();
    assert_eq!(count.load(Ordering::Relaxed), 12);
    assert_eq!(run.bad_files.len(), 1);
    assert_eq!(run.bad_files[0].0, bad);
    assert_eq!(run.hits.len(), 11);
    assert!(run.skipped.is_empty());
    for h in &run.hits {
        let (f, t) = (h.frame, truth[(h.frame - 100) as usize]);
        let e = dist(h.uv_px, [t[0] + 0.5, t[1] + 0.5]);
        assert!(e < 0.2, "frame {f}: error {e}");
    }
    assert!(run.hits.windows(2).all(|w| w[0].frame < w[1].frame));
    let seq = detect_objects_sequential(&frames, &bg, &opts, false, &|_| {}).unwrap();
    assert_eq!(run, seq);

    let e = detect_objects(&frames, &bg, &opts, true, &|_| {}).unwrap_err();
    assert!(matches!(e, FramesError::Decode { .. }));
    assert!(e.to_string().contains("cam0_00105.png"), "{e}");

    // A truncated frame is left out of the median background; only the
    // truncated frame alone gives an error naming it.
    assert!(median_background(&frames, DEFAULT_BACKGROUND_SAMPLES).is_ok());
    let only_bad: Vec<_> = frames
        .iter()
        .filter(|f| f.path.to_string_lossy().contains("cam0_00105.png"))
        .cloned()
        .collect();
    let e = median_background(&only_bad, DEFAULT_BACKGROUND_SAMPLES).unwrap_err();
    assert!(e.to_string().contains("cam0_00105.png"), "{e}");
}

#[test]
fn median_background_from_files() {
    let dir = tempfile::tempdir().unwrap();
    let (bg, _) = write_sequence(dir.path(), 11, 0);
    let frames = list_frames(dir.path()).unwrap();
    let med = median_background(&frames, DEFAULT_BACKGROUND_SAMPLES).unwrap();
    let worst = med
        .as_raw()
        .iter()
        .zip(bg.as_raw())
        .map(|(&a, &b)| (i16::from(a) - i16::from(b)).abs())
        .max()
        .unwrap();
    assert!(worst <= 8, "worst {worst}");
    let run = detect_objects(&frames, &med, &ObjectOptions::default(), true, &|_| {}).unwrap();
    assert_eq!(run.hits.len(), 11);
    assert!(matches!(
        median_background(&[], 15),
        Err(FramesError::NoFrames)
    ));
}

#[test]
fn sync_switch_off() {
    let mut rng = Rng::seed_from(9);
    let trace: Vec<(i64, f64)> = (0..120)
        .map(|i| {
            let f = 1000 + i;
            let base = if f < 1057 { 200.0 } else { 40.0 };
            let glitch = if f == 1020 { -150.0 } else { 0.0 }; // one-frame dip
            (f, base + glitch + 3.0 * rng.normal())
        })
        .collect();
    let s = find_switch_off(&trace).unwrap();
    assert_eq!(s.frame, 1057);
    assert!((s.on_level - 200.0).abs() < 2.0 && (s.off_level - 40.0).abs() < 2.0);
    assert!((s.threshold - 120.0).abs() < 2.0);
    // With hold = 1 the glitch counts.
    assert_eq!(find_switch_off_with(&trace, 1).unwrap().frame, 1020);

    // Never off / never on / constant / off then never on.
    let on: Vec<(i64, f64)> = (0..50).map(|i| (i, 200.0 + 3.0 * rng.normal())).collect();
    assert!(matches!(
        find_switch_off(&on),
        Err(FramesError::NoSwitchOff { .. })
    ));
    let flat: Vec<(i64, f64)> = (0..50).map(|i| (i, 10.0)).collect();
    assert!(find_switch_off(&flat).is_err());
    let rising: Vec<(i64, f64)> = (0..50)
        .map(|i| (i, if i < 25 { 40.0 } else { 200.0 }))
        .collect();
    let e = find_switch_off(&rising).unwrap_err();
    assert!(e.to_string().contains("never stays off"), "{e}");
    let off_first: Vec<(i64, f64)> = (0..50)
        .map(|i| (i, if i < 49 { 40.0 } else { 200.0 }))
        .collect();
    assert!(find_switch_off(&off_first).is_err());
}

#[test]
fn sync_trace_from_files() {
    let dir = tempfile::tempdir().unwrap();
    for f in 0..10 {
        let level = if f < 6 { 220 } else { 30 };
        let mut img = GrayImage::from_pixel(64, 48, image::Luma([128]));
        for y in 5..15 {
            for x in 40..60 {
                img.put_pixel(x, y, image::Luma([level]));
            }
        }
        img.save(dir.path().join(format!("{f:04}.png"))).unwrap();
    }
    let frames = list_frames(dir.path()).unwrap();
    let trace = brightness_trace(&frames, Roi::new(40, 5, 20, 10)).unwrap();
    assert_eq!(trace.len(), 10);
    assert_eq!(trace[0], (0, 220.0));
    assert_eq!(find_switch_off(&trace).unwrap().frame, 6);
    let e = brightness_trace(&frames, Roi::new(50, 40, 20, 10)).unwrap_err();
    assert!(matches!(e, FramesError::RoiOutside { .. }));
    let msg = e.to_string();
    assert!(
        msg.contains("x=50,y=40,w=20,h=10") && msg.contains("64x48"),
        "{msg}"
    );
}

#[test]
fn decode_errors_name_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let p = touch(dir.path(), "broken_1.png");
    let e = decode_frame(&p).unwrap_err();
    assert!(e.to_string().contains("broken_1.png"));
    assert!(load_background(&dir.path().join("none.png")).is_err());
}

/// Saves as JPEG quality 95 (a camera's usual setting).
fn save_jpeg(img: &GrayImage, path: &Path) {
    let file = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    image::codecs::jpeg::JpegEncoder::new_with_quality(file, 95)
        .encode_image(img)
        .unwrap();
}

#[test]
fn jpeg_frames_decode_and_detect() {
    // The background picture is a JPEG from the same camera too, so the
    // compression artefacts around the grid dots largely cancel.
    let scene = Scene::new(320, 240, true);
    let dir = tempfile::tempdir().unwrap();
    let bg_path = dir.path().join("grid.jpeg.bg");
    save_jpeg(&scene.background(), &bg_path);
    let bg = load_background(&bg_path).unwrap();
    let c = [161.3, 117.6];
    let img = scene.frame(&[(c, 10.0, OBJ)], &mut Rng::seed_from(4));
    let p = dir.path().join("cam2-000077.JPG");
    save_jpeg(&img, &p);
    let frames = list_frames(dir.path()).unwrap();
    assert_eq!(frames[0].frame, 77);
    let run = detect_objects(&frames, &bg, &ObjectOptions::default(), true, &|_| {}).unwrap();
    assert_eq!(run.hits.len(), 1, "{run:?}");
    let e = dist(run.hits[0].uv_px, [c[0] + 0.5, c[1] + 0.5]);
    eprintln!("JPEG q95 frame: error {e:.3} px");
    assert!(e < 0.3, "{:?}", run.hits);
}

mod prop {
    use super::super::listing::{frame_number, FrameName};
    use super::super::*;
    use proptest::prelude::*;
    use std::path::Path;

    proptest! {
        #[test]
        fn last_digit_run_is_the_frame(
            prefix in "[a-z_\\-]{0,6}([0-9][a-z_\\-]{1,3})?",
            n in 0i64..10_000_000,
            width in 1usize..9,
            ext in prop::sample::select(vec!["png", "PNG", "jpg", "Jpeg"]),
        ) {
            let name = format!("{prefix}{n:0width$}.{ext}");
            prop_assert_eq!(frame_number(Path::new(&name)), FrameName::Number(n));
        }

        #[test]
        fn switch_off_found_at_any_frame(
            switch in 3usize..97,
            start in -50i64..5000,
            seed in any::<u64>(),
        ) {
            let mut rng = super::Rng::seed_from(seed);
            let trace: Vec<(i64, f64)> = (0..100)
                .map(|i| {
                    let lvl = if i < switch { 180.0 } else { 25.0 };
                    (start + i as i64, lvl + 4.0 * rng.normal())
                })
                .collect();
            prop_assert_eq!(find_switch_off(&trace).unwrap().frame, start + switch as i64);
        }
    }
}
