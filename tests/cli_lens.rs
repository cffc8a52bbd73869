//! The real binary on synthetic scenes that leave the grid or bend the lens:
//! the hybrid map below the grid, the untrusted-lens warning, the fallback
//! for a grid too small for the lens model, and calibrate's lens figures.

mod common;

use common::{run_in, text};
use std::collections::HashMap;
use std::fs;
use std::path::Path;

fn synth(dir: &Path, extra: &[&str]) {
    let mut args = vec!["synth", "--out", "scene", "--path", "spiral"];
    args.extend_from_slice(extra);
    let o = run_in(dir, &args);
    assert!(o.status.success(), "{}", text(&o.stderr));
}

fn track(dir: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "track",
        "--rig",
        "scene/rig.toml",
        "--grid1",
        "scene/grid1.csv",
        "--grid2",
        "scene/grid2.csv",
        "--log1",
        "scene/log1.csv",
        "--log2",
        "scene/log2.csv",
        "--sync1",
        "17",
        "--sync2",
        "42",
    ];
    args.extend_from_slice(extra);
    run_in(dir, &args)
}

/// Rows of a CSV as column -> text maps.
fn rows(csv: &str) -> Vec<HashMap<String, String>> {
    let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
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

fn num(r: &HashMap<String, String>, c: &str) -> f64 {
    r[c].parse().unwrap()
}

#[test]
fn a_fall_below_the_grid_keeps_its_accuracy_outside() {
    let d = tempfile::tempdir().unwrap();
    synth(d.path(), &["--grid-bottom", "160mm"]);
    let truth: HashMap<String, [f64; 3]> =
        rows(&fs::read_to_string(d.path().join("scene/truth.csv")).unwrap())
            .iter()
            .map(|r| {
                (
                    r["frame"].clone(),
                    [num(r, "x_m"), num(r, "y_m"), num(r, "z_m")],
                )
            })
            .collect();
    for (mapping, limit_mm) in [("hybrid", 0.5), ("global", f64::INFINITY)] {
        let o = track(d.path(), &["--mapping", mapping]);
        assert!(o.status.success(), "{}", text(&o.stderr));
        let (mut outside, mut worst) = (0, 0.0_f64);
        for r in rows(&text(&o.stdout)) {
            if r["outside_grid"] == "true" {
                outside += 1;
                assert!(num(&r, "outside_cells") > 0.0);
                let t = truth[&r["frame"]];
                let e = ((num(&r, "x_m") - t[0]).powi(2)
                    + (num(&r, "y_m") - t[1]).powi(2)
                    + (num(&r, "z_m") - t[2]).powi(2))
                .sqrt()
                    * 1e3;
                worst = worst.max(e);
            }
        }
        assert!(outside >= 3, "{mapping}: {outside} rows outside");
        assert!(worst <= limit_mm, "{mapping}: {worst} mm");
        if mapping == "global" {
            assert!(worst > 2.0, "global homography only {worst} mm off outside");
        }
    }
}

#[test]
fn a_decentred_lens_is_reported_as_not_trusted() {
    let d = tempfile::tempdir().unwrap();
    synth(d.path(), &["--decentre", "0.12,-0.08"]);
    let o = track(d.path(), &[]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains("lens model is not trusted"),
        "{}",
        text(&o.stderr)
    );
    let o = run_in(
        d.path(),
        &[
            "calibrate",
            "--grid",
            "scene/grid1.csv",
            "--rig",
            "scene/rig.toml",
            "--format",
            "csv",
        ],
    );
    let r = &rows(&text(&o.stdout))[0];
    assert_eq!(r["lens_trusted"], "false");
    assert!(num(r, "lens_dot_rms_mm") > 3.0 * num(r, "local_loo_rms_mm"));
}

#[test]
fn a_small_grid_falls_back_to_the_global_homography_with_a_message() {
    let d = tempfile::tempdir().unwrap();
    synth(d.path(), &[]);
    // Keep a 3 x 4 patch of dots: cells, but too few dots for the lens.
    let grid = fs::read_to_string(d.path().join("scene/grid1.csv")).unwrap();
    let mut lines = grid.lines();
    let mut small = vec![lines.next().unwrap().to_string()];
    for l in lines {
        let f: Vec<f64> = l.split(',').map(|v| v.parse().unwrap()).collect();
        let (i, j) = ((f[0] / 0.127).round() as i64, (f[1] / 0.127).round() as i64);
        if (5..8).contains(&i) && (1..5).contains(&j) {
            small.push(l.to_string());
        }
    }
    assert_eq!(small.len(), 13);
    fs::write(d.path().join("scene/grid1.csv"), small.join("\n") + "\n").unwrap();
    let o = track(d.path(), &[]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let e = text(&o.stderr);
    assert!(
        e.contains("grid1.csv") && e.contains("too few for the lens model"),
        "{e}"
    );
    let o = track(d.path(), &["--mapping", "lens"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains("--mapping lens"),
        "{}",
        text(&o.stderr)
    );
}

#[test]
fn calibrate_prints_the_lens_fit_of_the_bundled_grids() {
    let root = common::root();
    let o = run_in(
        &root,
        &[
            "calibrate",
            "--grid",
            "samples/hanging/grid1.csv",
            "--grid",
            "samples/hanging/grid2.csv",
            "--rig",
            "calibration/rig.toml",
            "--format",
            "csv",
        ],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    for r in rows(&text(&o.stdout)) {
        assert!((num(&r, "f_px") - 1700.0).abs() < 17.0, "{r:?}");
        assert!((num(&r, "k1") + 0.08).abs() < 0.0008, "{r:?}");
        assert!(num(&r, "lens_rms_px") < 0.1, "{r:?}");
        for c in ["cx_px", "cy_px", "k2", "p1", "p2"] {
            assert!(num(&r, c).is_finite(), "{c}");
        }
    }
    let o = run_in(&root, &["calibrate", "--grid", "samples/hanging/grid1.csv"]);
    let s = text(&o.stdout);
    assert!(
        s.contains("reprojection RMS (px)") && s.contains("no --rig given"),
        "{s}"
    );
}

#[test]
fn pixel_sigma_gives_error_bars_and_bad_sigmas_are_refused() {
    let d = tempfile::tempdir().unwrap();
    synth(d.path(), &[]);
    let o = track(d.path(), &["--pixel-sigma", "0.5"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    for r in rows(&text(&o.stdout)) {
        for c in [
            "sigma_x_mm",
            "sigma_y_mm",
            "sigma_z_mm",
            "sigma_radial_location_mm",
        ] {
            let s = num(&r, c);
            assert!(s > 0.05 && s < 20.0, "{c} = {s}");
        }
    }
    for bad in ["0", "-1", "NaN"] {
        let o = track(d.path(), &["--pixel-sigma", bad]);
        assert_eq!(o.status.code(), Some(2), "{bad}: {}", text(&o.stderr));
        assert!(
            text(&o.stderr).contains("--pixel-sigma"),
            "{}",
            text(&o.stderr)
        );
    }
    // A log with a sigma_px column: its values are the default; a negative
    // one is refused with its file, line and column.
    let log = fs::read_to_string(d.path().join("scene/log1.csv")).unwrap();
    let mut lines: Vec<String> = log.lines().map(String::from).collect();
    lines[0].push_str(",sigma_px");
    for l in lines.iter_mut().skip(1) {
        l.push_str(",0.4");
    }
    let good = lines.join("\n") + "\n";
    fs::write(d.path().join("scene/log1.csv"), &good).unwrap();
    let log2 = fs::read_to_string(d.path().join("scene/log2.csv")).unwrap();
    let with = log2
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == 0 {
                format!("{l},sigma_px")
            } else {
                format!("{l},0.4")
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n";
    fs::write(d.path().join("scene/log2.csv"), with).unwrap();
    let o = track(d.path(), &[]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(rows(&text(&o.stdout))
        .iter()
        .all(|r| num(r, "sigma_z_mm") > 0.0));
    lines[3] = lines[3].replace(",0.4", ",-0.4");
    fs::write(d.path().join("scene/log1.csv"), lines.join("\n") + "\n").unwrap();
    let o = track(d.path(), &[]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    let e = text(&o.stderr);
    assert!(e.contains("log1.csv:4:4") && e.contains("sigma_px"), "{e}");
}
