//! `import dltdv8|argus` and `export dltdv8` through the real binary: a
//! round trip export -> import is lossless (1e-6 px) for both header
//! styles and every pixel convention, a known pixel lands where each
//! convention puts it, a track exports with its frames and miss distance,
//! and malformed files exit 2 naming file:line:column.

mod common;

use common::{root, run_in, text};
use std::fs;
use std::path::Path;

/// A fixture's path, as text.
fn fixture(name: &str) -> String {
    root()
        .join("tests/data/interchange")
        .join(name)
        .display()
        .to_string()
}

/// Run in `dir`, expect success.
fn ok(dir: &Path, args: &[&str]) {
    let o = run_in(dir, args);
    assert_eq!(o.status.code(), Some(0), "{args:?}: {}", text(&o.stderr));
}

/// A wide CSV's header and values (`NaN` kept), skipping `#` lines.
fn table(path: &Path) -> (String, Vec<Vec<f64>>) {
    let t = fs::read_to_string(path).unwrap();
    let mut lines = t.lines().filter(|l| !l.starts_with('#'));
    let header = lines.next().unwrap().to_string();
    let rows = lines
        .map(|l| l.split(',').map(|f| f.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

/// Equal shapes, NaN where the other has NaN, values within 1e-6.
fn assert_same(a: &[Vec<f64>], b: &[Vec<f64>]) {
    assert_eq!(a.len(), b.len());
    for (ra, rb) in a.iter().zip(b) {
        assert_eq!(ra.len(), rb.len());
        for (x, y) in ra.iter().zip(rb) {
            assert!(
                (x.is_nan() && y.is_nan()) || (x - y).abs() <= 1e-6,
                "{ra:?} vs {rb:?}"
            );
        }
    }
}

#[test]
fn dltdv8_round_trips_in_each_header_style_and_convention() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    for (file, name, style) in [
        ("xypts-pt.csv", "pt1", "xy"),
        ("xypts-uv.csv", "ball", "uv"),
    ] {
        let (want_header, want) = table(Path::new(&fixture(file)));
        for conv in ["corner", "opencv", "matlab"] {
            let logs = format!("{name}-{conv}-logs");
            let dlt = format!("{name}-{conv}-dlt");
            ok(
                p,
                &[
                    "import",
                    "dltdv8",
                    &fixture(file),
                    "--pixel-convention",
                    conv,
                    "--out",
                    &logs,
                ],
            );
            ok(
                p,
                &[
                    "export",
                    "dltdv8",
                    "--log1",
                    &format!("{logs}/log1.csv"),
                    "--log2",
                    &format!("{logs}/log2.csv"),
                    "--name",
                    name,
                    "--header-style",
                    style,
                    "--pixel-convention",
                    conv,
                    "--out",
                    &dlt,
                ],
            );
            let (header, got) = table(&p.join(&dlt).join("xypts.csv"));
            assert_eq!(header, want_header);
            assert_same(&got, &want);
        }
    }
}

#[test]
fn each_convention_places_a_known_pixel() {
    // xypts-pt.csv: frame 2, camera 1 at MATLAB (101.25, 200.5).
    let d = tempfile::tempdir().unwrap();
    for (conv, u, v) in [
        ("corner", 100.75, 200.0),
        ("opencv", 100.25, 199.5),
        ("matlab", 101.25, 200.5),
    ] {
        ok(
            d.path(),
            &[
                "import",
                "dltdv8",
                &fixture("xypts-pt.csv"),
                "--pixel-convention",
                conv,
                "--out",
                conv,
            ],
        );
        let (header, rows) = table(&d.path().join(conv).join("log1.csv"));
        assert_eq!(header, "frame,u_px,v_px");
        assert_eq!(rows[0], vec![2.0, u, v], "{conv}");
        // A log not in debristrack's own convention says which it is.
        let log = fs::read_to_string(d.path().join(conv).join("log1.csv")).unwrap();
        let says = log.starts_with(&format!("# pixel convention: {conv}"));
        assert_eq!(says, conv != "corner", "{log}");
    }
    // Argus: lower-left origin, y up, in images 480 px tall.
    ok(
        d.path(),
        &[
            "import",
            "argus",
            &fixture("argus-points.csv"),
            "--image-height",
            "480",
            "--out",
            "argus",
        ],
    );
    let (_, rows) = table(&d.path().join("argus/log2.csv"));
    assert_eq!(rows, vec![vec![2.0, 20.25, 479.5]]);
}

#[test]
fn a_track_exports_as_xyzpts_with_its_miss_distance() {
    let d = tempfile::tempdir().unwrap();
    let track = "time_s,frame,x_m,y_m,z_m,radius_m,theta_rad,radial_location_m,vx_mps,vy_mps,vz_mps,speed_mps,miss_mm,z_spread_mm,extrapolated,gap_before\n\
        0.0,2,0.1,0.2,0.3,0,0,0,0,0,0,0,1.5,,false,false\n\
        0.1,4,0.4,0.5,0.6,0,0,0,0,0,0,0,2.0,,false,true\n";
    fs::write(d.path().join("t.csv"), track).unwrap();
    ok(
        d.path(),
        &[
            "export", "dltdv8", "t.csv", "--name", "ball", "--out", "dlt",
        ],
    );
    let (h, xyz) = table(&d.path().join("dlt/xyzpts.csv"));
    assert_eq!(h, "ball_X,ball_Y,ball_Z");
    let nan = vec![f64::NAN; 3];
    assert_same(
        &xyz,
        &[nan.clone(), vec![0.1, 0.2, 0.3], nan, vec![0.4, 0.5, 0.6]],
    );
    let (h, res) = table(&d.path().join("dlt/xyzres.csv"));
    assert_eq!(h, "ball_dltres");
    assert_same(
        &res,
        &[vec![f64::NAN], vec![0.0015], vec![f64::NAN], vec![0.002]],
    );
}

#[test]
fn malformed_dltdv8_files_exit_2_at_their_place() {
    let d = tempfile::tempdir().unwrap();
    for (file, place, words) in [
        (
            "odd-columns.csv",
            "odd-columns.csv:1:3",
            "odd number of camera columns",
        ),
        (
            "frame-mismatch.csv",
            "frame-mismatch.csv:3:3",
            "different numbers of frames",
        ),
    ] {
        let o = run_in(
            d.path(),
            &["import", "dltdv8", &fixture(file), "--out", "x"],
        );
        let e = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{e}");
        assert!(e.contains(place) && e.contains(words), "{e}");
        assert!(!d.path().join("x").exists());
    }
    let o = run_in(
        d.path(),
        &[
            "import",
            "argus",
            &fixture("argus-points.csv"),
            "--out",
            "y",
        ],
    );
    assert_eq!(o.status.code(), Some(2), "argus needs --image-height");
}

/// A pixel log or grid-dot file shifted from `corner` into `opencv` (0.5
/// px less on its `u_px` and `v_px` columns), declared on its first line
/// when `declare`.
fn shift_to_opencv(from: &Path, to: &Path, declare: bool) {
    let t = fs::read_to_string(from).unwrap();
    let mut out = String::from(if declare {
        "# pixel convention: opencv\n"
    } else {
        ""
    });
    let mut cols: Vec<usize> = Vec::new();
    for line in t.lines() {
        let mut f: Vec<String> = line.split(',').map(String::from).collect();
        if f.iter().any(|h| h == "u_px") {
            cols = ["u_px", "v_px"]
                .map(|c| f.iter().position(|h| h == c).unwrap())
                .to_vec();
        } else if f[0].parse::<f64>().is_ok() {
            for &i in &cols {
                f[i] = format!("{}", f[i].parse::<f64>().unwrap() - 0.5);
            }
        }
        out.push_str(&f.join(","));
        out.push('\n');
    }
    fs::write(to, out).unwrap();
}

#[test]
fn track_reads_logs_in_the_convention_it_is_told() {
    // The logs in opencv (not declared: as from another tool), the grids
    // as shipped: a pure shift of both would give the same track whatever
    // the flag.
    let d = tempfile::tempdir().unwrap();
    let sample = |n: &str| root().join("samples/hanging").join(n).display().to_string();
    let files = ["grid1.csv", "grid2.csv", "log1.csv", "log2.csv"];
    for n in &files[2..] {
        shift_to_opencv(Path::new(&sample(n)), &d.path().join(n), false);
        let declared = d.path().join(format!("declared-{n}"));
        shift_to_opencv(Path::new(&sample(n)), &declared, true);
    }
    let run = |paths: [String; 4], extra: &[&str], out: &str| {
        let mut v: Vec<String> = [
            "track", "--sync1", "17", "--sync2", "42", "--stride", "5", "--quiet",
        ]
        .map(String::from)
        .to_vec();
        for (flag, p) in ["--grid1", "--grid2", "--log1", "--log2"].iter().zip(paths) {
            v.extend([flag.to_string(), p]);
        }
        v.extend(extra.iter().map(|e| e.to_string()));
        v.extend(["-o".to_string(), out.to_string()]);
        ok(d.path(), &args(&v));
        fs::read_to_string(d.path().join(out)).unwrap()
    };
    let corner = run(files.map(sample), &[], "corner.csv");
    let shifted = [
        sample(files[0]),
        sample(files[1]),
        files[2].into(),
        files[3].into(),
    ];
    let told = run(
        shifted.clone(),
        &["--pixel-convention", "opencv"],
        "opencv.csv",
    );
    let untold = run(shifted, &[], "wrong.csv");
    // Declared on their first line, they need no flag.
    let declared = [
        sample(files[0]),
        sample(files[1]),
        format!("declared-{}", files[2]),
        format!("declared-{}", files[3]),
    ];
    let own = run(declared, &[], "declared.csv");
    assert!(corner.lines().count() > 10);
    assert_eq!(told, corner);
    assert_eq!(own, corner);
    assert_ne!(untold, corner);
}

/// Borrowed words.
fn args(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

#[test]
fn detect_object_writes_its_log_in_the_convention_it_is_told() {
    let d = tempfile::tempdir().unwrap();
    let frames = root()
        .join("samples/rendered/frames1")
        .display()
        .to_string();
    ok(
        d.path(),
        &["detect-object", "--frames", &frames, "-o", "corner.csv"],
    );
    ok(
        d.path(),
        &[
            "detect-object",
            "--frames",
            &frames,
            "--pixel-convention",
            "matlab",
            "-o",
            "matlab.csv",
        ],
    );
    let (_, corner) = table(&d.path().join("corner.csv"));
    let (_, matlab) = table(&d.path().join("matlab.csv"));
    // u and v move by half a pixel; sigma_px, a length, stays.
    let shifted: Vec<Vec<f64>> = corner
        .iter()
        .map(|r| vec![r[0], r[1] + 0.5, r[2] + 0.5, r[3]])
        .collect();
    assert!(!corner.is_empty());
    assert_same(&matlab, &shifted);
    let text = fs::read_to_string(d.path().join("matlab.csv")).unwrap();
    assert!(text.starts_with("# pixel convention: matlab"), "{text}");
}

/// A grid file written in another convention declares it, and every reader
/// takes it back to `corner`: the track is the same.
#[test]
fn grid_files_declare_their_convention() {
    let d = tempfile::tempdir().unwrap();
    let r = root().join("samples/rendered");
    let grid = |name: &str, conv: &str, anchor: &str| {
        let out = d.path().join(name);
        let o = run_in(
            d.path(),
            &[
                "detect-grid",
                "--image",
                r.join("grid1.png").to_str().unwrap(),
                "--anchor",
                anchor,
                "--pixel-convention",
                conv,
                "-o",
                out.to_str().unwrap(),
            ],
        );
        assert!(o.status.success(), "{}", text(&o.stderr));
        fs::read_to_string(out).unwrap()
    };
    let corner = grid("corner.csv", "corner", "484,269=1.270,0.508");
    // The same anchor pixel in MATLAB's 1-based convention.
    let matlab = grid("matlab.csv", "matlab", "484.5,269.5=1.270,0.508");
    assert!(matlab.starts_with("# pixel convention: matlab"), "{matlab}");
    assert!(!corner.starts_with('#'));
    let first = |s: &str| -> Vec<f64> {
        let line = s.lines().find(|l| !l.starts_with('#')).unwrap();
        let row = s.lines().filter(|l| !l.starts_with('#')).nth(1).unwrap();
        assert!(line.starts_with("d_m"));
        row.split(',').map(|v| v.parse().unwrap()).collect()
    };
    let (c, m) = (first(&corner), first(&matlab));
    assert_eq!(c[..2], m[..2]);
    assert!((m[2] - c[2] - 0.5).abs() < 1e-9 && (m[3] - c[3] - 0.5).abs() < 1e-9);
    // calibrate reads both to the same map.
    let cal = |name: &str| {
        let o = run_in(
            d.path(),
            &["calibrate", "--grid", d.path().join(name).to_str().unwrap()],
        );
        assert!(o.status.success(), "{}", text(&o.stderr));
        text(&o.stdout).replace(name, "G.csv")
    };
    assert_eq!(cal("corner.csv"), cal("matlab.csv"));
    // An unknown declared convention is refused at the file's first line.
    let bad = d.path().join("bad.csv");
    fs::write(
        &bad,
        corner.replacen("d_m", "# pixel convention: argus\nd_m", 1),
    )
    .unwrap();
    let o = run_in(d.path(), &["calibrate", "--grid", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(text(&o.stderr).contains("bad.csv:1: pixel convention comment \"argus\""));
}

/// A log that declares its convention is read in it by `track` with no
/// flag (and by `--refine-sync`); a flag that contradicts it is exit 2.
#[test]
fn track_reads_a_log_in_the_convention_it_declares() {
    let d = tempfile::tempdir().unwrap();
    let s = |n: &str| {
        root()
            .join("samples/rendered")
            .join(n)
            .display()
            .to_string()
    };
    for (cam, anchor) in [("1", "484,269=1.270,0.508"), ("2", "478,269=0.635,0.508")] {
        ok(
            d.path(),
            &[
                "detect-grid",
                "--image",
                &s(&format!("grid{cam}.png")),
                "--anchor",
                anchor,
                "-o",
                &format!("grid{cam}.csv"),
            ],
        );
        for conv in ["corner", "matlab"] {
            ok(
                d.path(),
                &[
                    "detect-object",
                    "--frames",
                    &s(&format!("frames{cam}")),
                    "--roi",
                    "0,30,960,510",
                    "--pixel-convention",
                    conv,
                    "-o",
                    &format!("{conv}{cam}.csv"),
                ],
            );
        }
    }
    let track = |conv: &str, extra: &[&str], out: &str| {
        let mut a: Vec<String> = [
            "track",
            "--rig",
            &s("rig.toml"),
            "--grid1",
            "grid1.csv",
            "--grid2",
            "grid2.csv",
            "--log1",
            &format!("{conv}1.csv"),
            "--log2",
            &format!("{conv}2.csv"),
            "--sync1",
            "17",
            "--sync2",
            "42",
            "-q",
            "-o",
            out,
        ]
        .iter()
        .map(|w| w.to_string())
        .collect();
        a.extend(extra.iter().map(|w| w.to_string()));
        run_in(d.path(), &args(&a))
    };
    for (extra, name) in [(&[][..], "plain"), (&["--refine-sync"][..], "refined")] {
        let c = track("corner", extra, &format!("corner-{name}.csv"));
        let m = track("matlab", extra, &format!("matlab-{name}.csv"));
        assert!(
            c.status.success() && m.status.success(),
            "{}",
            text(&m.stderr)
        );
        let read = |f: &str| fs::read_to_string(d.path().join(f)).unwrap();
        assert_eq!(
            read(&format!("corner-{name}.csv")),
            read(&format!("matlab-{name}.csv")),
            "{name}"
        );
    }
    let o = track("matlab", &["--pixel-convention", "opencv"], "bad.csv");
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(
        e.contains("matlab1.csv:1: the file declares pixel convention matlab"),
        "{e}"
    );
    assert!(!d.path().join("bad.csv").exists());
}
