//! The image front end end to end, as a lab would run it: render what the
//! synthetic cameras see (k1 = -0.08 distortion, pixel noise), find the grid
//! dots, the object and the sync light in the pictures, track, and score the
//! result against the scene's truth. Also the front end's refusals.

mod common;

use common::{expect_2, root, text};
use std::collections::HashMap;
use std::fs;
use std::path::Path;
use std::process::Command;

fn run_in(dir: &Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_debristrack"))
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap()
}

fn ok(dir: &Path, args: &[&str]) -> String {
    let o = run_in(dir, args);
    assert!(o.status.success(), "{args:?}: {}", text(&o.stderr));
    text(&o.stdout)
}

/// Rows of a CSV as maps from column name to field.
fn rows(path: &Path) -> Vec<HashMap<String, String>> {
    let s = fs::read_to_string(path).unwrap();
    let mut lines = s.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .map(|l| {
            header
                .iter()
                .cloned()
                .zip(l.split(',').map(String::from))
                .collect()
        })
        .collect()
}

fn f(r: &HashMap<String, String>, k: &str) -> f64 {
    r[k].parse().unwrap()
}

/// The anchor a user would give: the dot nearest the image centre and its
/// grid coordinates.
fn anchor(grid_truth: &Path) -> String {
    let rs = rows(grid_truth);
    let b = rs
        .iter()
        .min_by(|a, b| {
            let d = |r: &HashMap<String, String>| {
                (f(r, "centroid_u_px") - 960.0).powi(2) + (f(r, "centroid_v_px") - 540.0).powi(2)
            };
            d(a).total_cmp(&d(b))
        })
        .unwrap();
    format!(
        "{:.0},{:.0}={},{}",
        f(b, "centroid_u_px"),
        f(b, "centroid_v_px"),
        b["d_m"],
        b["h_m"]
    )
}

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
}

#[test]
fn rendered_frames_to_track_within_a_millimetre() {
    let d = tempfile::tempdir().unwrap();
    let s = d.path();
    ok(
        s,
        &[
            "synth",
            "--path",
            "spiral",
            "--render",
            "--render-noise",
            "1",
            "--seed",
            "4",
            "--out",
            ".",
        ],
    );
    let mut sync = Vec::new();
    for cam in ["1", "2"] {
        // Grid dots against the rendered truth.
        let grid = format!("det_grid{cam}.csv");
        let a = anchor(&s.join(format!("render_grid{cam}.csv")));
        ok(
            s,
            &[
                "detect-grid",
                "--image",
                &format!("grid{cam}.png"),
                "--anchor",
                &a,
                "-o",
                &grid,
            ],
        );
        let truth: HashMap<(i64, i64), (f64, f64)> = rows(&s.join(format!("render_grid{cam}.csv")))
            .iter()
            .map(|r| {
                let key = (
                    (f(r, "d_m") * 1000.0).round() as i64,
                    (f(r, "h_m") * 1000.0).round() as i64,
                );
                (key, (f(r, "centroid_u_px"), f(r, "centroid_v_px")))
            })
            .collect();
        let mut err = Vec::new();
        for r in rows(&s.join(&grid)) {
            let key = (
                (f(&r, "d_m") * 1000.0).round() as i64,
                (f(&r, "h_m") * 1000.0).round() as i64,
            );
            let (u, v) = truth[&key]; // a wrong assignment would miss or be far off
            err.push((f(&r, "u_px") - u).hypot(f(&r, "v_px") - v));
        }
        assert!(err.len() > 600, "{} dots", err.len());
        eprintln!(
            "camera {cam}: {} dots, centres {:.4} px RMS",
            err.len(),
            rms(&err)
        );
        assert!(
            rms(&err) <= 0.1,
            "camera {cam}: dot centres {} px RMS",
            rms(&err)
        );
        assert!(
            err.iter().all(|e| *e < 0.5),
            "a dot is off by more than half a pixel"
        );

        // The object, below the sync light's corner.
        let log = format!("det_log{cam}.csv");
        // Camera 1 searches below the light, camera 2 masks the light out.
        let keep_light_out: [&str; 2] = if cam == "1" {
            ["--roi", "0,60,1920,1020"]
        } else {
            ["--exclude", "0,0,60,60"]
        };
        ok(
            s,
            &[
                "detect-object",
                "--frames",
                &format!("frames{cam}"),
                keep_light_out[0],
                keep_light_out[1],
                "-o",
                &log,
            ],
        );
        let truth: HashMap<i64, (f64, f64)> = rows(&s.join(format!("render_truth{cam}.csv")))
            .iter()
            .map(|r| {
                (
                    f(r, "frame") as i64,
                    (f(r, "centroid_u_px"), f(r, "centroid_v_px")),
                )
            })
            .collect();
        let mut err = Vec::new();
        let mut sigma = Vec::new();
        for r in rows(&s.join(&log)) {
            let (u, v) = truth[&(f(&r, "frame") as i64)];
            err.push((f(&r, "u_px") - u).hypot(f(&r, "v_px") - v));
            sigma.push(f(&r, "sigma_px"));
        }
        assert!(err.len() >= 10);
        // Each row states its centroid's noise uncertainty: positive, and
        // (1 gray level of noise) far below the 0.2 px error bound.
        assert!(
            sigma.iter().all(|&s| s > 0.0 && s < 0.05),
            "camera {cam}: sigma_px {sigma:?}"
        );
        eprintln!(
            "camera {cam}: mean sigma_px {:.4}",
            sigma.iter().sum::<f64>() / sigma.len() as f64
        );
        eprintln!(
            "camera {cam}: {} frames, object centroids {:.4} px RMS",
            err.len(),
            rms(&err)
        );
        assert!(
            rms(&err) <= 0.2,
            "camera {cam}: object centroids {} px RMS",
            rms(&err)
        );

        let out = ok(
            s,
            &[
                "detect-sync",
                "--frames",
                &format!("frames{cam}"),
                "--roi",
                "16,16,24,24",
            ],
        );
        sync.push(out.trim().to_string());
    }
    // The fractional switch-off (the light goes off at a frame start here).
    for (got, want) in sync.iter().zip([17.0, 42.0]) {
        let v: f64 = got.parse().unwrap();
        assert!((v - want).abs() <= 0.05, "sync {got}, want {want}");
    }
    ok(
        s,
        &[
            "track",
            "--rig",
            "rig.toml",
            "--grid1",
            "det_grid1.csv",
            "--grid2",
            "det_grid2.csv",
            "--log1",
            "det_log1.csv",
            "--log2",
            "det_log2.csv",
            "--sync1",
            &sync[0],
            "--sync2",
            &sync[1],
            "-o",
            "track.csv",
            "-q",
        ],
    );
    let truth: HashMap<i64, [f64; 3]> = rows(&s.join("truth.csv"))
        .iter()
        .map(|r| {
            (
                f(r, "frame") as i64,
                [f(r, "x_m"), f(r, "y_m"), f(r, "z_m")],
            )
        })
        .collect();
    let err: Vec<f64> = rows(&s.join("track.csv"))
        .iter()
        .map(|r| {
            let t = truth[&(f(r, "frame") as i64)];
            ((f(r, "x_m") - t[0]).powi(2)
                + (f(r, "y_m") - t[1]).powi(2)
                + (f(r, "z_m") - t[2]).powi(2))
            .sqrt()
        })
        .collect();
    assert!(err.len() >= 10);
    // Without --pixel-sigma, track takes the logs' sigma_px.
    assert!(
        rows(&s.join("track.csv"))
            .iter()
            .all(|r| r["sigma_x_mm"].parse::<f64>().is_ok_and(|v| v > 0.0)),
        "track wrote no 3D sigma from the logs' sigma_px"
    );
    eprintln!(
        "images -> track: {} rows, 3D RMS {:.3} mm",
        err.len(),
        rms(&err) * 1e3
    );
    assert!(rms(&err) * 1e3 <= 1.0, "3D RMS {} mm", rms(&err) * 1e3);
}

#[test]
fn bad_images_and_folders_exit_2() {
    let d = tempfile::tempdir().unwrap();
    let p = |n: &str| d.path().join(n).display().to_string();
    fs::write(p("junk.png"), b"not a png at all").unwrap();
    expect_2(
        &[
            "detect-grid",
            "--image",
            &p("junk.png"),
            "--anchor",
            "1,1=0,0",
        ],
        "junk.png",
    );
    fs::create_dir(p("empty")).unwrap();
    expect_2(&["detect-object", "--frames", &p("empty")], "empty");
    fs::create_dir(p("nonum")).unwrap();
    fs::copy(
        root().join("samples/rendered/frames1/frame_00020.png"),
        p("nonum/first.png"),
    )
    .ok();
    if Path::new(&p("nonum/first.png")).exists() {
        expect_2(&["detect-object", "--frames", &p("nonum")], "first.png");
        fs::create_dir(p("roi")).unwrap();
        fs::copy(
            root().join("samples/rendered/frames1/frame_00020.png"),
            p("roi/frame_00001.png"),
        )
        .unwrap();
        expect_2(
            &[
                "detect-sync",
                "--frames",
                &p("roi"),
                "--roi",
                "5000,10,20,20",
            ],
            "5000",
        );
    }
    // One truncated frame in a sequence: reported and skipped, or fatal with --strict.
    fs::create_dir(p("seq")).unwrap();
    for e in fs::read_dir(root().join("samples/rendered/frames1")).unwrap() {
        let e = e.unwrap();
        fs::copy(e.path(), d.path().join("seq").join(e.file_name())).unwrap();
    }
    let bad = d.path().join("seq/frame_00030.png");
    let bytes = fs::read(&bad).unwrap();
    fs::write(&bad, &bytes[..bytes.len() / 3]).unwrap();
    let o = common::run(&[
        "detect-object",
        "--frames",
        &p("seq"),
        "--roi",
        "0,30,960,510",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains("frame_00030.png"),
        "{}",
        text(&o.stderr)
    );
    assert!(!text(&o.stdout).lines().any(|l| l.starts_with("30,")));
    expect_2(
        &["detect-object", "--frames", &p("seq"), "--strict"],
        "frame_00030.png",
    );
}
