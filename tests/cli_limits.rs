//! Issue 20's points on bounded work and checked numbers, through the real
//! binary in temporary folders: output sizes refused before the work
//! (points 4, 5), frame numbers that would overflow (point 7), and
//! physical ranges of compare's measured figures and process's output
//! folder outside the experiment (point 13). Each refusal is exit 2, names
//! its place, and leaves no file behind.

mod common;

use common::{assert_refused, copy_tree, have_ffmpeg, root, run_in, snapshot, text};
use std::fs;

/// A sample's path, as text.
fn sample(name: &str) -> String {
    root().join("samples").join(name).display().to_string()
}

#[test]
fn point_04_dltdv8_export_refuses_huge_frame_span() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    for (frame, line) in [
        ("9223372036854775807", 3),
        ("900000000", 3),
        ("100000000", 3),
    ] {
        let track = format!("time_s,frame,x_m,y_m,z_m\n0,1,0.1,0.2,0.3\n1,{frame},0.1,0.2,0.3\n");
        fs::write(p.join("t.csv"), track).unwrap();
        let before = snapshot(p);
        let o = run_in(p, &["export", "dltdv8", "t.csv", "--out", "dlt"]);
        assert_refused(
            &o,
            &[&format!("t.csv:{line}"), "--max-frames", "max_frames"],
        );
        assert_eq!(snapshot(p), before, "nothing written");
    }
    // The same for pixel logs, at the log's line.
    fs::write(
        p.join("l1.csv"),
        "frame,u_px,v_px\n1,10,10\n5000000,11,11\n",
    )
    .unwrap();
    fs::write(p.join("l2.csv"), "frame,u_px,v_px\n1,10,10\n").unwrap();
    let before = snapshot(p);
    let o = run_in(
        p,
        &[
            "export", "dltdv8", "--log1", "l1.csv", "--log2", "l2.csv", "--out", "dlt",
        ],
    );
    assert_refused(&o, &["l1.csv:3", "--max-frames"]);
    assert_eq!(snapshot(p), before);
    // The flag raises the limit.
    fs::write(
        p.join("t.csv"),
        "time_s,frame,x_m,y_m,z_m\n0,1,0.1,0.2,0.3\n1,2000,0.1,0.2,0.3\n",
    )
    .unwrap();
    let o = run_in(
        p,
        &[
            "export",
            "dltdv8",
            "t.csv",
            "--max-frames",
            "1000",
            "--out",
            "dlt",
        ],
    );
    assert_refused(&o, &["t.csv:3"]);
    let o = run_in(
        p,
        &[
            "export",
            "dltdv8",
            "t.csv",
            "--max-frames",
            "2000",
            "--out",
            "dlt",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let rows = fs::read_to_string(p.join("dlt/xyzpts.csv")).unwrap();
    assert_eq!(rows.lines().count(), 2001);
}

#[test]
fn point_05_simulate_refuses_too_many_output_rows() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    let case = sample("thesis/test1.toml");
    let base = [
        "simulate", "--case", &case, "--t-max", "1e4", "--dt", "1", "-o", "out.csv",
    ];
    let mut args = base.to_vec();
    args.extend(["--sample-rate", "1e6"]);
    let o = run_in(p, &args);
    assert_refused(&o, &["max_rows", "--max-rows", "--sample-rate"]);
    assert!(!p.join("out.csv").exists());
    // An ensemble's band is refused the same way.
    let mut args = base.to_vec();
    args.extend(["--sample-rate", "1000", "--ensemble", "3"]);
    let o = run_in(p, &args);
    assert_refused(&o, &["max_rows"]);
    // The flag raises the limit (and a lower one refuses a small run).
    let o = run_in(
        p,
        &[
            "simulate",
            "--case",
            &case,
            "--sample-rate",
            "30",
            "--max-rows",
            "10",
            "-o",
            "out.csv",
        ],
    );
    assert_refused(&o, &["max_rows = 10"]);
    // A synthetic scene has its own frame limit: a rig at 1 MHz.
    fs::write(
        p.join("rig.toml"),
        "frame_rate_hz = 1e6\nbaseline_m = 1.5\ngrid_distance_m = 4.2\ncamera1_in_vortex_m = [-0.89, -3.0, 0.14]\n",
    )
    .unwrap();
    let o = run_in(p, &["synth", "--rig", "rig.toml", "--out", "scene"]);
    assert_refused(&o, &["more than the limit", "lower frame_rate_hz"]);
    assert!(!p.join("scene").exists());
}

#[test]
fn point_07_frame_numbers_never_overflow() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    for flag in ["--sync1", "--sync2"] {
        let o = run_in(p, &["synth", flag, "9223372036854775807", "--out", "s"]);
        assert_refused(&o, &[&flag[2..], "largest frame number"]);
        assert!(!p.join("s").exists());
    }
    // Near the end: the sync itself fits, the path's last frame would not.
    let o = run_in(
        p,
        &["synth", "--sync2", "9223372036854775757", "--out", "s"],
    );
    assert_refused(&o, &["sync2", "largest frame number"]);
    if !have_ffmpeg() {
        return;
    }
    let v = p.join("v.avi");
    let made = std::process::Command::new("ffmpeg")
        .args(["-v", "error", "-y", "-f", "lavfi", "-i"])
        .arg("color=c=gray:s=64x48:r=30:d=0.6")
        .args(["-c:v", "mjpeg"])
        .arg(&v)
        .output()
        .unwrap();
    assert!(made.status.success(), "{}", text(&made.stderr));
    let o = run_in(
        p,
        &[
            "detect-object",
            "--frames",
            "v.avi",
            "--first-frame",
            "9223372036854775807",
            "-o",
            "log.csv",
        ],
    );
    assert_refused(&o, &["v.avi", "largest frame number"]);
    assert!(!p.join("log.csv").exists());
}

#[test]
fn point_13_compare_ranges_and_process_output_outside() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    let case = sample("thesis/test1.toml");
    fs::write(
        p.join("e.csv"),
        "time_s,radial_location_m\n0,0.3\n1e9,0.31\n",
    )
    .unwrap();
    let o = run_in(p, &["compare", "--experiment", "e.csv", "--case", &case]);
    assert_refused(&o, &["e.csv:3", "time_s", "out of range"]);
    fs::write(
        p.join("e.csv"),
        "time_s,radial_location_m\n0,0.3\n0.5,0.31\n",
    )
    .unwrap();
    for (flag, unit) in [("--final-velocity", "m/s"), ("--final-time", "s")] {
        let o = run_in(
            p,
            &[
                "compare",
                "--experiment",
                "e.csv",
                "--case",
                &case,
                flag,
                "1e9",
            ],
        );
        assert_refused(&o, &[flag, unit, "out of range"]);
    }
    // process: the experiment file's folder is the base of its paths; an
    // output outside it is allowed, and the summary says where it went.
    let exp_dir = p.join("a/b/rendered");
    copy_tree(&root().join("samples/rendered"), &exp_dir);
    let exp = exp_dir.join("experiment.toml");
    let text0 = fs::read_to_string(&exp).unwrap();
    fs::write(&exp, text0.replace("\"process-output\"", "\"../../x\"")).unwrap();
    let o = run_in(p, &["process", "a/b/rendered/experiment.toml"]);
    let out = text(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let abs = std::path::absolute(p.join("a/x")).unwrap();
    assert!(abs.join("track.csv").is_file() || abs.is_dir(), "{out}");
    assert!(
        out.contains("outside the experiment file's folder")
            && out.contains(&abs.display().to_string()),
        "{out}"
    );
}
