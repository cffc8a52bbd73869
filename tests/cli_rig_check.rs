//! The rig file checked against the grids by resection (issue 22): grids
//! anchored two dots off along the baseline are caught by `track` for both
//! cameras and refused with `--strict-rig`; the bundled samples' true grids
//! raise nothing.

mod common;

use common::{assert_refused, root, run_in, text};
use std::path::Path;

/// Grid spacing of the bundled grids, m.
const SPACING_M: f64 = 0.127;

/// Write `from`'s grid-dot CSV to `to` with every `d_m` moved by `shift_m`
/// (the same pixels read as other dots: a grid anchored on the wrong dot).
fn write_shifted_grid(from: &Path, to: &Path, shift_m: f64) {
    let body = std::fs::read_to_string(from).unwrap();
    let mut out = String::new();
    for (i, line) in body.lines().enumerate() {
        let mut cells: Vec<String> = line.split(',').map(str::to_string).collect();
        if i > 0 {
            let d: f64 = cells[0].parse().unwrap();
            cells[0] = format!("{:.6}", d + shift_m);
        }
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    std::fs::write(to, out).unwrap();
}

/// The hanging sample's two grids, anchored two dots off along the
/// baseline, written as `grid1.csv` and `grid2.csv` in `dir`.
fn write_shifted_grids(sample: &Path, dir: &Path) {
    for k in 1..=2 {
        let name = format!("grid{k}.csv");
        write_shifted_grid(&sample.join(&name), &dir.join(&name), 2.0 * SPACING_M);
    }
}

/// `track` on sample `name` with grids `g1`, `g2` (paths relative to
/// `dir`), writing `out`; extra flags after.
fn track(
    dir: &Path,
    name: &str,
    grids: [&str; 2],
    out: &str,
    extra: &[&str],
) -> std::process::Output {
    let s = root().join("samples").join(name);
    let p = |f: &str| s.join(f).to_string_lossy().into_owned();
    let (rig, log1, log2) = (p("rig.toml"), p("log1.csv"), p("log2.csv"));
    let mut args = vec![
        "track", "--rig", &rig, "--grid1", grids[0], "--grid2", grids[1], "--log1", &log1,
        "--log2", &log2, "--sync1", "17", "--sync2", "42", "-o", out,
    ];
    args.extend_from_slice(extra);
    run_in(dir, &args)
}

#[test]
fn true_grids_of_every_bundled_sample_raise_no_resection_warning() {
    for name in ["hanging", "freeflight", "simflight", "rendered"] {
        let dir = tempfile::tempdir().unwrap();
        let s = root().join("samples").join(name);
        let (g1, g2) = (s.join("grid1.csv"), s.join("grid2.csv"));
        let o = track(
            dir.path(),
            name,
            [&g1.to_string_lossy(), &g2.to_string_lossy()],
            "t.csv",
            &["--strict-rig"],
        );
        let e = text(&o.stderr);
        assert_eq!(o.status.code(), Some(0), "{name}: {e}");
        assert!(!e.contains("resection: camera"), "{name}: {e}");
    }
}

#[test]
fn grids_two_dots_off_along_the_baseline_are_caught_for_both_cameras() {
    let dir = tempfile::tempdir().unwrap();
    let s = root().join("samples/hanging");
    write_shifted_grids(&s, dir.path());
    let grids = ["grid1.csv", "grid2.csv"];
    let o = track(dir.path(), "hanging", grids, "t.csv", &[]);
    let e = text(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{e}");
    for k in 1..=2 {
        let needle = format!("warning: resection: camera {k} is at (");
        assert!(e.contains(&needle), "{needle:?} not in: {e}");
    }
    assert!(
        e.contains("254 mm apart; check the anchor dot, grid_distance and camera positions"),
        "{e}"
    );

    let o = track(
        dir.path(),
        "hanging",
        grids,
        "strict.csv",
        &["--strict-rig"],
    );
    assert_refused(
        &o,
        &["resection: camera 1", "resection: camera 2", "--strict-rig"],
    );
    assert!(
        !dir.path().join("strict.csv").exists(),
        "no output on refusal"
    );
}

#[test]
fn calibrate_warns_on_shifted_grids_and_strict_rig_refuses() {
    let dir = tempfile::tempdir().unwrap();
    let s = root().join("samples/hanging");
    write_shifted_grids(&s, dir.path());
    let rig = s.join("rig.toml").to_string_lossy().into_owned();
    let args = [
        "calibrate",
        "--grid",
        "grid1.csv",
        "--grid",
        "grid2.csv",
        "--rig",
        &rig,
    ];
    let o = run_in(dir.path(), &args);
    let (out, e) = (text(&o.stdout), text(&o.stderr));
    assert_eq!(o.status.code(), Some(0), "{e}");
    assert!(e.contains("calibrate: warning: resection: camera 1"), "{e}");
    assert!(e.contains("calibrate: warning: resection: camera 2"), "{e}");
    assert!(
        out.contains("camera 1 resection: 254.0 mm from the rig file's centre"),
        "{out}"
    );
    let mut csv = args.to_vec();
    csv.extend(["--format", "csv"]);
    let o = run_in(dir.path(), &csv);
    let table = text(&o.stdout);
    let mut lines = table.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = head.iter().position(|h| *h == "resection_mm").unwrap();
    for line in lines {
        let d: f64 = line.split(',').nth(col).unwrap().parse().unwrap();
        assert!((d - 254.0).abs() < 1.0, "{line}");
    }
    let mut strict = args.to_vec();
    strict.push("--strict-rig");
    assert_refused(
        &run_in(dir.path(), &strict),
        &["resection: camera 1", "--strict-rig"],
    );
    // The true grids: no warning, and the figure says how close.
    let g = |k: u8| {
        s.join(format!("grid{k}.csv"))
            .to_string_lossy()
            .into_owned()
    };
    let (g1, g2) = (g(1), g(2));
    let o = run_in(
        dir.path(),
        &[
            "calibrate",
            "--grid",
            &g1,
            "--grid",
            &g2,
            "--rig",
            &rig,
            "--strict-rig",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(
        !text(&o.stderr).contains("resection"),
        "{}",
        text(&o.stderr)
    );
}

#[test]
fn process_with_anchors_two_dots_off_warns_and_strict_rig_refuses() {
    let (_tmp, dir) = common::copy_sample();
    let exp = dir.join("experiment.toml");
    let body = std::fs::read_to_string(&exp)
        .unwrap()
        .replace("=1.270,0.508", "=1.524,0.508")
        .replace("=0.635,0.508", "=0.889,0.508");
    std::fs::write(&exp, &body).unwrap();
    let o = run_in(&dir, &["process", "experiment.toml", "--out", "out1"]);
    let (out, e) = (text(&o.stdout), text(&o.stderr));
    assert_eq!(o.status.code(), Some(0), "{e}");
    for k in 1..=2 {
        let needle = format!("warning: resection: camera {k} is at (");
        assert!(e.contains(&needle), "{needle:?} not in: {e}");
    }
    assert!(out.contains("rig health: "), "{out}");
    assert!(out.contains("resection: 254"), "{out}");
    std::fs::write(&exp, format!("{body}\n[track]\nstrict_rig = true\n")).unwrap();
    let o = run_in(&dir, &["process", "experiment.toml", "--out", "out2"]);
    assert_refused(&o, &["resection: camera 1", "--strict-rig"]);
    assert!(!dir.join("out2").exists(), "no output folder on refusal");
}

#[test]
fn detect_grid_warns_when_the_anchor_puts_dots_below_the_floor() {
    let dir = tempfile::tempdir().unwrap();
    let img = root().join("samples/rendered/grid1.png");
    let img = img.to_string_lossy();
    let detect = |anchor: &str, out: &str| {
        run_in(
            dir.path(),
            &[
                "detect-grid",
                "--image",
                &img,
                "--anchor",
                anchor,
                "-o",
                out,
            ],
        )
    };
    // The sample's anchor: the lowest row at h = -0.127 m, above the floor
    // (h = -0.14 m on the study's rig).
    let o = detect("484,269=1.270,0.508", "good.csv");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(!text(&o.stderr).contains("warning"), "{}", text(&o.stderr));
    // Two rows low: the bottom rows fall under the floor.
    let o = detect("484,269=1.270,0.254", "low.csv");
    let e = text(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{e}");
    assert!(e.contains("detect-grid: warning: "), "{e}");
    assert!(
        e.contains("dots lie below the floor (lowest h = -0.381 m; the floor is at h = -0.140 m"),
        "{e}"
    );
}
