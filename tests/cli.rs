//! The real binary on files in a temporary folder: success paths, every bad
//! input of the contract (exit code 2, file:line:column, no output file), and
//! a closed pipe.

mod common;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_debristrack"))
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A copy of the hanging sample in a fresh temp dir.
fn scene() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    for f in [
        "rig.toml",
        "grid1.csv",
        "grid2.csv",
        "log1.csv",
        "log2.csv",
        "truth.csv",
    ] {
        fs::copy(root().join("samples/hanging").join(f), dir.path().join(f)).unwrap();
    }
    dir
}

fn track_args(d: &Path) -> Vec<String> {
    common::track_folder(d, ["17", "42"])
}

fn run(args: &[String]) -> Output {
    bin().args(args).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Run `track -o out.csv` after `edit` breaks the scene; expect exit 2, a
/// message containing every `needle`, and no output file.
fn expect_bad(edit: impl FnOnce(&Path), needles: &[&str]) {
    let d = scene();
    edit(d.path());
    let out = d.path().join("out.csv");
    let mut args = track_args(d.path());
    args.extend(["-o".into(), out.display().to_string()]);
    let o = run(&args);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "stderr: {e}");
    for n in needles {
        assert!(e.contains(n), "expected {n:?} in: {e}");
    }
    assert!(!e.contains("panicked"), "{e}");
    assert!(!out.exists(), "a failed run left {out:?}");
    let leftovers: Vec<_> = fs::read_dir(d.path())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".part"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
}

fn replace_line(path: &Path, line: usize, text: &str) {
    let s = fs::read_to_string(path).unwrap();
    let mut lines: Vec<String> = s.lines().map(String::from).collect();
    lines[line - 1] = text.to_string();
    fs::write(path, lines.join("\n") + "\n").unwrap();
}

#[test]
fn track_writes_a_csv_and_a_summary() {
    let d = scene();
    let out = d.path().join("track.csv");
    let mut args = track_args(d.path());
    args.extend([
        "--stride".into(),
        "5".into(),
        "-o".into(),
        out.display().to_string(),
    ]);
    let o = run(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = fs::read_to_string(&out).unwrap();
    let header = csv.lines().next().unwrap();
    for col in [
        "time_s",
        "x_m",
        "y_m",
        "z_m",
        "radius_m",
        "theta_rad",
        "radial_location_m",
        "speed_mps",
        "vx_mps",
        "vy_mps",
        "vz_mps",
        "miss_mm",
        "outside_grid",
        "outside_cells",
        "gap_before",
    ] {
        assert!(
            header.split(',').any(|c| c == col),
            "{col} missing from {header}"
        );
    }
    assert_eq!(csv.lines().count(), 1 + 22);
    let e = stderr(&o);
    assert!(e.contains("frames paired") && e.contains("ray miss"), "{e}");
    assert!(e.contains("method midpoint"), "{e}");
    // Without -o the CSV goes to stdout.
    let o = run(&track_args(d.path()));
    assert!(o.status.success());
    assert_eq!(String::from_utf8_lossy(&o.stdout).lines().count(), 1 + 108);
    // The thesis method adds the z spread.
    let mut args = track_args(d.path());
    args.extend(["--method".into(), "thesis".into()]);
    let o = run(&args);
    assert!(o.status.success());
    let s = String::from_utf8_lossy(&o.stdout).into_owned();
    let second = s.lines().nth(1).unwrap();
    assert!(!second.split(',').nth(13).unwrap().is_empty(), "{second}");
}

#[test]
fn malformed_numbers_columns_and_non_finite_values() {
    expect_bad(
        |d| replace_line(&d.join("log1.csv"), 3, "29,12x.5,400.0,0.3"),
        &["log1.csv:3:2", "u_px", "12x.5"],
    );
    expect_bad(
        |d| replace_line(&d.join("log2.csv"), 4, "45,100.0"),
        &["log2.csv:4", "2 fields", "the header has 4"],
    );
    expect_bad(
        |d| replace_line(&d.join("log2.csv"), 5, "46,100.0,200.0,0.3,7"),
        &["log2.csv:5", "5 fields"],
    );
    expect_bad(
        |d| replace_line(&d.join("log1.csv"), 2, "27,NaN,400.0,0.3"),
        &["log1.csv:2:2", "not finite"],
    );
    expect_bad(
        |d| replace_line(&d.join("grid1.csv"), 10, "0.1,0.2,inf,3"),
        &["grid1.csv:10:3", "not finite"],
    );
    expect_bad(
        |d| replace_line(&d.join("log1.csv"), 1, "frame,u_px"),
        &["log1.csv:1", "v_px", "missing"],
    );
    expect_bad(
        |d| replace_line(&d.join("grid2.csv"), 1, "d_m,h_m,u_px,v_px,w"),
        &["grid2.csv:1", "`w`"],
    );
    expect_bad(
        |d| replace_line(&d.join("log1.csv"), 2, "27.5,100,400.0,0.3"),
        &["log1.csv:2:1", "integer"],
    );
}

#[test]
fn duplicate_and_unsorted_frames() {
    expect_bad(
        |d| {
            let s = fs::read_to_string(d.join("log1.csv")).unwrap();
            let line2 = s.lines().nth(1).unwrap().to_string();
            replace_line(&d.join("log1.csv"), 3, &line2);
        },
        &["log1.csv:3", "frame 27 appears again", "line 2"],
    );
    expect_bad(
        |d| replace_line(&d.join("log2.csv"), 5, "3,100,100,0.3"),
        &["log2.csv:5", "sorted"],
    );
}

#[test]
fn grids_that_are_too_small_or_no_mesh() {
    expect_bad(
        |d| {
            fs::write(
                d.join("grid1.csv"),
                "d_m,h_m,u_px,v_px\n0,0,10,10\n0.127,0,60,10\n0,0.127,10,-40\n",
            )
            .unwrap()
        },
        &["grid1.csv", "3 grid dots", "at least 4"],
    );
    // Four dots in a row: no cell.
    expect_bad(
        |d| {
            fs::write(
                d.join("grid2.csv"),
                "d_m,h_m,u_px,v_px\n0,0,10,10\n0.127,0,60,10\n0.254,0,110,10\n0.381,0,160,10\n",
            )
            .unwrap()
        },
        &["grid2.csv"],
    );
    // Dots off any lattice.
    expect_bad(
        |d| {
            fs::write(
                d.join("grid2.csv"),
                "d_m,h_m,u_px,v_px\n0,0,10,10\n0.127,0,60,10\n0,0.127,10,-40\n0.2,0.05,60,-40\n0.127,0.127,70,-50\n",
            )
            .unwrap()
        },
        &["grid2.csv"],
    );
}

#[test]
fn rig_with_missing_or_unknown_keys() {
    expect_bad(
        |d| {
            let s = fs::read_to_string(d.join("rig.toml")).unwrap();
            let s: String = s
                .lines()
                .filter(|l| !l.starts_with("baseline_m"))
                .map(|l| format!("{l}\n"))
                .collect();
            fs::write(d.join("rig.toml"), s).unwrap();
        },
        &["rig.toml", "baseline_m"],
    );
    expect_bad(
        |d| {
            let mut s = fs::read_to_string(d.join("rig.toml")).unwrap();
            s.push_str("focal_length = 12\n");
            fs::write(d.join("rig.toml"), s).unwrap();
        },
        &["rig.toml:", "focal_length"],
    );
}

#[test]
fn empty_logs() {
    expect_bad(
        |d| fs::write(d.join("log1.csv"), "frame,u_px,v_px\n").unwrap(),
        &["log1.csv", "no data rows"],
    );
    expect_bad(
        |d| fs::write(d.join("log2.csv"), "").unwrap(),
        &["log2.csv", "empty"],
    );
}

#[test]
fn output_onto_an_input_is_refused() {
    let d = scene();
    let before = fs::read(d.path().join("log1.csv")).unwrap();
    let mut args = track_args(d.path());
    args.extend([
        "-o".into(),
        d.path().join(".").join("log1.csv").display().to_string(),
    ]);
    let o = run(&args);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("refusing to overwrite an input"),
        "{}",
        stderr(&o)
    );
    assert_eq!(fs::read(d.path().join("log1.csv")).unwrap(), before);
}

#[test]
fn usage_errors_exit_2_and_help_exits_0() {
    let o = bin().args(["track", "--rig"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    let o = bin().args(["track", "--help"]).output().unwrap();
    assert_eq!(o.status.code(), Some(0));
    let help = String::from_utf8_lossy(&o.stdout);
    for flag in [
        "--rig", "--grid1", "--grid2", "--log1", "--log2", "--sync1", "--sync2", "--stride",
        "--method", "-o",
    ] {
        assert!(help.contains(flag), "{flag} missing from help");
    }
    let d = scene();
    let mut args = track_args(d.path());
    args.extend(["--stride".into(), "0".into()]);
    assert_eq!(run(&args).status.code(), Some(2));
    let o = bin()
        .args([
            "track",
            "--rig",
            "/nonexistent/rig.toml",
            "--grid1",
            "a",
            "--grid2",
            "b",
            "--log1",
            "c",
            "--log2",
            "d",
            "--sync1",
            "0",
            "--sync2",
            "0",
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn a_closed_pipe_is_not_an_error() {
    let d = scene();
    // A long log, so the output overflows the pipe after the reader is gone.
    let (l1, l2) = (
        fs::read_to_string(d.path().join("log1.csv")).unwrap(),
        fs::read_to_string(d.path().join("log2.csv")).unwrap(),
    );
    let mut s = format!("{}\n", l1.lines().next().unwrap());
    let row = |l: &str| {
        l.lines()
            .nth(1)
            .unwrap()
            .split(',')
            .skip(1)
            .collect::<Vec<_>>()
            .join(",")
    };
    let (r1, r2) = (row(&l1), row(&l2));
    let mut s2 = s.clone();
    for f in 0..200_000 {
        s.push_str(&format!("{},{r1}\n", f + 17));
        s2.push_str(&format!("{},{r2}\n", f + 42));
    }
    fs::write(d.path().join("log1.csv"), s).unwrap();
    fs::write(d.path().join("log2.csv"), s2).unwrap();
    let mut child = bin()
        .args(track_args(d.path()))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // close the reading end at once
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(!stderr(&o).contains("error"), "{}", stderr(&o));
}

#[test]
fn calibrate_shows_local_and_global_residuals() {
    let d = scene();
    let o = bin()
        .args(["calibrate", "--grid"])
        .arg(d.path().join("grid1.csv"))
        .arg("--grid")
        .arg(d.path().join("grid2.csv"))
        .arg("--rig")
        .arg(d.path().join("rig.toml"))
        .args(["--format", "csv"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let s = String::from_utf8_lossy(&o.stdout).into_owned();
    let mut lines = s.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        let local: f64 = f[col("local_loo_rms_mm")].parse().unwrap();
        let global: f64 = f[col("global_rms_mm")].parse().unwrap();
        assert!(local < 0.5 && global > 2.0, "{line}");
    }
}

#[test]
fn validate_stereo_reports_table_2_2() {
    let d = scene();
    let track = d.path().join("t.csv");
    let mut args = track_args(d.path());
    args.extend([
        "--stride".into(),
        "5".into(),
        "-o".into(),
        track.display().to_string(),
    ]);
    assert!(run(&args).status.success());
    let o = bin()
        .args(["validate-stereo", "--track"])
        .arg(&track)
        .args([
            "--measured-height",
            "970mm",
            "--measured-radius",
            "370mm",
            "--format",
            "csv",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let s = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(s.starts_with("quantity,measured_mm,stereo_photogrammetry_mm,percent_difference"));
    for line in s.lines().skip(1) {
        let pct: f64 = line.rsplit(',').next().unwrap().parse().unwrap();
        assert!(pct.abs() < 1.0, "{line}");
    }
    let o = bin()
        .args(["validate-stereo", "--track"])
        .arg(&track)
        .args(["--measured-height", "tall", "--measured-radius", "370mm"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn synth_then_track_round_trip_and_refusals() {
    let d = tempfile::tempdir().unwrap();
    let scene = d.path().join("s");
    let o = bin()
        .args(["synth", "--path", "spiral", "--seed", "3", "--out"])
        .arg(&scene)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "rig.toml",
        "grid1.csv",
        "grid2.csv",
        "log1.csv",
        "log2.csv",
        "truth.csv",
        "scene.toml",
    ] {
        assert!(scene.join(f).exists(), "{f}");
    }
    let file = d.path().join("f");
    fs::write(&file, "x").unwrap();
    let o = bin().args(["synth", "--out"]).arg(&file).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn demo_runs_on_the_bundled_samples() {
    let d = tempfile::tempdir().unwrap();
    let o = bin()
        .current_dir(root())
        .args(["demo", "--out"])
        .arg(d.path().join("demo"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let s = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(s.contains("hanging check"), "{s}");
    assert!(d.path().join("demo/hanging-track.csv").exists());
    assert!(d.path().join("demo/hanging-stereo-check.md").exists());
    // Each experiment is titled for what it is, each in its own folder.
    let report = fs::read_to_string(d.path().join("demo/report/report.md")).unwrap();
    let headings: Vec<&str> = report.lines().filter(|l| l.starts_with("## ")).collect();
    assert!(
        headings
            .iter()
            .any(|h| h.starts_with("## Synthetic free flight:")),
        "{headings:?}"
    );
    assert_eq!(
        headings
            .iter()
            .filter(|h| h.starts_with("## Test 2:"))
            .count(),
        2,
        "{headings:?}"
    );
    assert!(d
        .path()
        .join("demo/report/synthetic-free-flight-as-printed-vortex")
        .is_dir());
    assert!(!d.path().join("demo/report/test-2-2").exists());
}
