//! `debristrack process` on a copy of the bundled rendered sample: one
//! command from images to report, a second run that does nothing, an anchor
//! change that reruns only what is downstream of it, a video camera, and
//! bad experiment files.

mod common;

use common::{copy_sample, have_ffmpeg, root, run, text};
use std::fs;
use std::path::Path;

/// Run `process` on `exp`; expect success and return standard output.
fn process(exp: &Path) -> String {
    let o = run(&["process", &exp.display().to_string()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    text(&o.stdout)
}

/// The stages a summary says ran.
fn ran(summary: &str) -> Vec<String> {
    summary
        .lines()
        .filter_map(|l| {
            let mut w = l.split_whitespace();
            let (name, what) = (w.next()?, w.next()?);
            (what == "ran").then(|| name.to_string())
        })
        .collect()
}

#[test]
fn one_command_reruns_only_what_changed() {
    let (_tmp, dir) = copy_sample();
    let exp = dir.join("experiment.toml");
    let first = process(&exp);
    assert_eq!(ran(&first).len(), 9, "{first}");
    assert!(first.contains("9 of 9 stages run"), "{first}");
    assert!(first.contains("12 rows"), "{first}");
    let out = dir.join("process-output");
    for f in [
        "grids/grid1.csv",
        "logs/log2.csv",
        "logs/sync1.csv",
        "track.csv",
        "comparison.md",
        "report/index.html",
    ] {
        assert!(out.join(f).is_file(), "{f} missing: {first}");
    }
    // The sync light is masked automatically: no frame is ambiguous, and
    // the logs match the bundled ones (found with a hand-drawn search region).
    assert!(first.contains("0 of them ambiguous"), "{first}");
    let log = fs::read_to_string(out.join("logs/log1.csv")).unwrap();
    assert_eq!(log.lines().count(), 13, "{log}");

    let second = process(&exp);
    assert!(ran(&second).is_empty(), "{second}");
    assert!(
        second.contains("nothing changed: 0 of 9 stages run"),
        "{second}"
    );

    let text = fs::read_to_string(&exp).unwrap();
    let moved = text.replace("anchor = \"484,269=", "anchor = \"485,270=");
    assert_ne!(moved, text);
    fs::write(&exp, moved).unwrap();
    let third = process(&exp);
    assert_eq!(
        ran(&third),
        ["grid1", "track", "compare", "report"],
        "{third}"
    );
    assert!(third.contains("4 of 9 stages run"), "{third}");
    // A deleted output is made again.
    fs::remove_file(out.join("logs/log2.csv")).unwrap();
    let fourth = process(&exp);
    assert_eq!(ran(&fourth), ["object2"], "{fourth}");
}

#[test]
fn a_camera_may_be_a_video() {
    if !have_ffmpeg() {
        return;
    }
    let (_tmp, dir) = copy_sample();
    let o = std::process::Command::new("ffmpeg")
        .args([
            "-v",
            "error",
            "-framerate",
            "30",
            "-start_number",
            "12",
            "-i",
        ])
        .arg(dir.join("frames1/frame_%05d.png"))
        .args(["-c:v", "libx264", "-qp", "0", "-pix_fmt", "gray"])
        .arg(dir.join("cam1.mp4"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o.stderr));
    fs::remove_dir_all(dir.join("frames1")).unwrap();
    let exp = dir.join("experiment.toml");
    let t = fs::read_to_string(&exp).unwrap().replacen(
        "frames = \"frames1\"",
        "frames = \"cam1.mp4\"\nfirst_frame = 12",
        1,
    );
    fs::write(&exp, t).unwrap();
    let s = process(&exp);
    assert!(
        s.contains("light off at frame 17.00") && s.contains("12 rows"),
        "{s}"
    );
}

#[test]
fn bad_experiment_files_are_clear() {
    let (_tmp, dir) = copy_sample();
    let exp = dir.join("experiment.toml");
    let good = fs::read_to_string(&exp).unwrap();
    let bad = dir.join("bad.toml");
    let check = |body: &str, code: i32, needle: &str| {
        fs::write(&bad, body).unwrap();
        let o = run(&["process", &bad.display().to_string()]);
        let e = text(&o.stderr);
        assert_eq!(o.status.code(), Some(code), "{e}");
        assert!(e.contains(needle), "{needle:?} not in {e}");
        assert!(!e.contains("panicked"), "{e}");
    };
    let one_camera = good.split("[camera2]").next().unwrap();
    check(one_camera, 2, "missing field `camera2`");
    check(
        &good.replace("sync_roi = \"8,8,12,12\"", "sync_roi = \"8,8,0,12\""),
        2,
        "bad.toml:11:12",
    );
    fs::write(dir.join("broken.mp4"), b"no video here").unwrap();
    let with_video = good.replacen("frames = \"frames1\"", "frames = \"broken.mp4\"", 1);
    if have_ffmpeg() {
        check(&with_video, 2, "ffmpeg cannot read video");
    }
    fs::write(&bad, &with_video).unwrap();
    let empty = tempfile::tempdir().unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_debristrack"))
        .env("PATH", empty.path())
        .args(["process", &bad.display().to_string()])
        .output()
        .unwrap();
    let e = text(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.contains("Debian package `ffmpeg`"), "{e}");
    // Nothing was written for the refused runs.
    assert!(!dir.join("process-output").exists());
}

#[test]
fn init_writes_a_template_once() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path().join("lab").display().to_string();
    let o = run(&["process", "--init", &d]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let t = fs::read_to_string(tmp.path().join("lab/experiment.toml")).unwrap();
    assert!(t.contains("[camera2]") && t.contains("sync_roi"), "{t}");
    let o = run(&["process", "--init", &d]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    // The template's placeholder anchors are refused until edited.
    let exp = tmp.path().join("lab/experiment.toml");
    let o = run(&["process", &exp.display().to_string()]);
    let e = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("experiment.toml:10:") && e.contains("still marked \"# EDIT\""),
        "{e}"
    );
}

/// `frame -> (x, y, z)` of a track or truth CSV (`#` lines skipped).
fn framed(path: &Path) -> std::collections::HashMap<i64, [f64; 3]> {
    let t = fs::read_to_string(path).unwrap();
    let mut lines = t.lines().filter(|l| !l.starts_with('#'));
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| head.iter().position(|h| *h == name).unwrap();
    let (f, x, y, z) = (col("frame"), col("x_m"), col("y_m"), col("z_m"));
    lines
        .map(|l| {
            let v: Vec<&str> = l.split(',').collect();
            let num = |i: usize| v[i].parse::<f64>().unwrap();
            (v[f].parse().unwrap(), [num(x), num(y), num(z)])
        })
        .collect()
}

/// RMS 3D error, mm, of the track at `track` against `truth`.
fn rms_error_mm(track: &Path, truth: &Path) -> f64 {
    let (a, t) = (framed(track), framed(truth));
    let e2: Vec<f64> = a
        .iter()
        .filter_map(|(k, p)| {
            let q = t.get(k)?;
            Some((0..3).map(|i| (p[i] - q[i]).powi(2)).sum::<f64>())
        })
        .collect();
    assert!(e2.len() >= 8, "{} rows matched", e2.len());
    (e2.iter().sum::<f64>() / e2.len() as f64).sqrt() * 1e3
}

#[test]
fn cameras_that_are_not_genlocked_pair_by_the_fractional_sync() {
    // Camera 2 exposes 0.37 frame early: its sync light's switch-off frame
    // is partly lit, and process reads the fraction from it.
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("offset");
    let d = dir.display().to_string();
    let o = run(&[
        "synth",
        "--path",
        "spiral",
        "--render",
        "--scale",
        "0.5",
        "--seed",
        "8",
        "--camera2-offset-frames",
        "0.37",
        "--out",
        &d,
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    for f in ["experiment.toml", "case.toml"] {
        fs::copy(root().join("samples/rendered").join(f), dir.join(f)).unwrap();
    }
    let s = process(&dir.join("experiment.toml"));
    assert!(s.contains("light off at frame 42.3"), "{s}");
    assert!(s.contains("0 exact") && s.contains("cubic"), "{s}");
    // The readings' uncertainty is in the track's sigmas.
    assert!(s.contains("light off at frame 42.375 ± 0.0"), "{s}");
    assert!(s.contains("offset ± 0.0"), "{s}");
    let fractional = rms_error_mm(
        &dir.join("process-output/track.csv"),
        &dir.join("truth.csv"),
    );
    // The same logs paired by the whole frames.
    let out = dir.join("whole.csv");
    let f = |n: &str| dir.join(n).display().to_string();
    let o = run(&[
        "track",
        "--rig",
        &f("rig.toml"),
        "--grid1",
        &f("process-output/grids/grid1.csv"),
        "--grid2",
        &f("process-output/grids/grid2.csv"),
        "--log1",
        &f("process-output/logs/log1.csv"),
        "--log2",
        &f("process-output/logs/log2.csv"),
        "--sync1",
        "17",
        "--sync2",
        "42",
        "-q",
        "-o",
        &out.display().to_string(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let whole = rms_error_mm(&out, &dir.join("truth.csv"));
    eprintln!("from images, camera 2 0.37 frame early: fractional sync {fractional:.2} mm, whole frames {whole:.2} mm");
    assert!(
        fractional < 2.0 && whole > 20.0 * fractional,
        "{fractional} {whole}"
    );
    // The other two sync modes rerun only the track and what follows it.
    let exp = dir.join("experiment.toml");
    let text = fs::read_to_string(&exp).unwrap();
    let track = dir.join("process-output/track.csv");
    fs::write(&exp, format!("{text}\n[track]\nsync = \"refine\"\n")).unwrap();
    let s = process(&exp);
    assert_eq!(ran(&s), ["track", "compare", "report"], "{s}");
    assert!(s.contains("refined sync2 42.37"), "{s}");
    let refined = rms_error_mm(&track, &dir.join("truth.csv"));
    assert!(refined < 2.0, "{refined}");
    fs::write(&exp, format!("{text}\n[track]\nsync = \"genlocked\"\n")).unwrap();
    let s = process(&exp);
    assert!(s.contains("genlocked: sync frames 17 and 42, exact"), "{s}");
    assert!(
        s.contains("camera 2's light reads 42.375") && s.contains("is the rig genlocked?"),
        "{s}"
    );
    let genlocked = rms_error_mm(&track, &dir.join("truth.csv"));
    assert!(
        (genlocked - whole).abs() < 1e-6 * whole,
        "{genlocked} {whole}"
    );
}
