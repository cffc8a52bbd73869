//! Issue 20's points on content, through the real binary in temporary
//! folders: producers refuse what their own readers would (point 8), no
//! content is silently ignored (point 9), and every message names its
//! place and quotes the user's number (point 12). Each refusal is exit 2
//! and leaves no file behind.

mod common;

use common::{assert_refused, root, run_in, snapshot, text};
use std::fs;
use std::path::Path;
use std::process::Output;

/// Expect success; standard output and error together.
fn assert_ok(o: &Output) -> String {
    let (out, e) = (text(&o.stdout), text(&o.stderr));
    assert_eq!(o.status.code(), Some(0), "{e}");
    out + &e
}

/// A path under the repository, as text.
fn repo(rel: &str) -> String {
    root().join(rel).display().to_string()
}

/// The study's rig file text.
const RIG: &str = "frame_rate_hz = 30.0\nbaseline_m = 1.5\ngrid_distance_m = 4.2\ncamera1_in_vortex_m = [-0.89, -3.0, 0.14]\n";

#[test]
fn point_08_producers_refuse_what_their_readers_reject() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    let grid = repo("samples/rendered/grid1.png");
    let before = snapshot(p);
    // detect-grid: a spacing or an anchor that puts dots beyond a grid
    // file's range.
    for (spacing, anchor) in [
        ("1km", "484,269=1.270,0.508"),
        ("0.127", "484,269=1e6,0.508"),
    ] {
        let o = run_in(
            p,
            &[
                "detect-grid",
                "--image",
                &grid,
                "--spacing",
                spacing,
                "--anchor",
                anchor,
                "-o",
                "g.csv",
            ],
        );
        assert_refused(&o, &["--spacing", "grid-dot file"]);
    }
    // synth: every setting whose scene its own track would refuse.
    for (flag, value, needle) in [
        ("--noise-px", "1e6", "noise_px"),
        ("--grid-noise-px", "1e6", "grid_noise_px"),
        ("--grid-bottom", "1e6", "grid_bottom_m"),
        ("--k1", "100", "k1"),
        ("--k2", "-100", "k2"),
    ] {
        let o = run_in(p, &["synth", flag, value, "--out", "s"]);
        assert_refused(&o, &[needle]);
    }
    let o = run_in(
        p,
        &[
            "synth",
            "--render",
            "--object-diameter",
            "1km",
            "--out",
            "s",
        ],
    );
    assert_refused(&o, &["object_diameter_m"]);
    // import: pixels beyond a pixel log's range, at their place; an image
    // height of 0.
    fs::write(
        p.join("x.csv"),
        "pt1_cam1_X,pt1_cam1_Y,pt1_cam2_X,pt1_cam2_Y\n10,10,20,20\n1e7,10,20,20\n",
    )
    .unwrap();
    let before_x = snapshot(p);
    let o = run_in(p, &["import", "dltdv8", "x.csv", "--out", "logs"]);
    assert_refused(&o, &["x.csv:3:1", "pt1_cam1_X"]);
    assert_eq!(snapshot(p), before_x);
    fs::write(
        p.join("a.csv"),
        "b_cam_1_x,b_cam_1_y,b_cam_2_x,b_cam_2_y\n10,10,20,20\n",
    )
    .unwrap();
    let o = run_in(
        p,
        &[
            "import",
            "argus",
            "a.csv",
            "--image-height",
            "0",
            "--out",
            "logs",
        ],
    );
    assert_refused(&o, &["--image-height"]);
    fs::remove_file(p.join("x.csv")).unwrap();
    fs::remove_file(p.join("a.csv")).unwrap();
    assert_eq!(snapshot(p), before, "nothing written");
}

#[test]
fn point_09_no_content_is_silently_ignored() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    // An extra element in a rig vector, at its place.
    fs::write(p.join("rig.toml"), RIG.replace("0.14]", "0.14, \"junk\"]")).unwrap();
    let o = run_in(p, &["synth", "--rig", "rig.toml", "--out", "s"]);
    assert_refused(&o, &["rig.toml:4:"]);
    fs::write(p.join("rig.toml"), RIG.replace("0.14]", "0.14, 7]")).unwrap();
    let o = run_in(p, &["synth", "--rig", "rig.toml", "--out", "s"]);
    assert_refused(&o, &["rig.toml:4:", "3"]);
    // compare's experiment: unknown columns, a partial track, both radial
    // columns, bad outside_grid and pairing values.
    let case = repo("samples/thesis/test1.toml");
    let stereo = "time_s,x_m,y_m,z_m,outside_grid,pairing\n";
    for (csv, needles) in [
        (
            "time_s,radial_location_m,junk\n0,0.3,1\n1,0.31,1\n",
            vec!["e.csv:1:", "junk"],
        ),
        (
            "time_s,x_m,y_m\n0,0.3,0.1\n1,0.31,0.1\n",
            vec!["e.csv:1:", "z_m"],
        ),
        (
            "time_s,radial_location_m,experimental_radial_location_m\n0,0.3,0.3\n1,0.31,0.31\n",
            vec!["e.csv:1:3", "experimental_radial_location_m"],
        ),
        (
            &format!("{stereo}0,0.3,0.1,0.2,maybe,exact\n1,0.31,0.1,0.2,false,exact\n"),
            vec!["e.csv:2:5", "outside_grid", "maybe"],
        ),
        (
            &format!("{stereo}0,0.3,0.1,0.2,false,exact\n1,0.31,0.1,0.2,false,linear\n"),
            vec!["e.csv:3:6", "pairing", "linear"],
        ),
    ] {
        fs::write(p.join("e.csv"), csv).unwrap();
        let o = run_in(p, &["compare", "--experiment", "e.csv", "--case", &case]);
        assert_refused(&o, &needles);
    }
    // fit --free with a name twice.
    let hang = repo("samples/thesis/hang-spheres.csv");
    let o = run_in(p, &["fit", "--hang", &hang, "--free", "rc,rc"]);
    assert_refused(&o, &["--free", "`rc` twice"]);
    // import dltdv8 of a three-camera file says which cameras it read, and
    // --cameras chooses the pair.
    fs::write(
        p.join("x3.csv"),
        "pt1_cam1_X,pt1_cam1_Y,pt1_cam2_X,pt1_cam2_Y,pt1_cam3_X,pt1_cam3_Y\n10,10,20,20,30,30\n11,11,21,21,31,31\n",
    )
    .unwrap();
    let said = assert_ok(&run_in(p, &["import", "dltdv8", "x3.csv", "--out", "a"]));
    assert!(
        said.contains("cameras 1 and 2") && said.contains("1, 2, 3"),
        "{said}"
    );
    let said = assert_ok(&run_in(
        p,
        &[
            "import",
            "dltdv8",
            "x3.csv",
            "--cameras",
            "3,1",
            "--out",
            "b",
        ],
    ));
    assert!(said.contains("cameras 3 and 1"), "{said}");
    let log1 = fs::read_to_string(p.join("b/log1.csv")).unwrap();
    assert!(log1.contains("29.5") || log1.contains("29.50"), "{log1}");
    let o = run_in(
        p,
        &[
            "import",
            "dltdv8",
            "x3.csv",
            "--cameras",
            "1,4",
            "--out",
            "c",
        ],
    );
    assert_refused(&o, &["x3.csv:1", "cameras 1 and 4"]);
    // process: first_frame on a folder of frames, as detect-object refuses.
    let exp = write_process_copy(p);
    let t = fs::read_to_string(&exp).unwrap();
    fs::write(
        &exp,
        t.replace(
            "frames = \"frames1\"",
            "frames = \"frames1\"\nfirst_frame = 5",
        ),
    )
    .unwrap();
    let o = run_in(p, &["process", "r/experiment.toml"]);
    assert_refused(&o, &["r/experiment.toml:", "first_frame", "folder"]);
}

/// A copy of samples/rendered at `dir/r` (frames, grids, rig and case);
/// its experiment file.
fn write_process_copy(dir: &Path) -> std::path::PathBuf {
    let to = dir.join("r");
    let from = root().join("samples/rendered");
    for sub in ["frames1", "frames2"] {
        fs::create_dir_all(to.join(sub)).unwrap();
        for e in fs::read_dir(from.join(sub)).unwrap() {
            let f = e.unwrap().path();
            fs::copy(&f, to.join(sub).join(f.file_name().unwrap())).unwrap();
        }
    }
    for f in [
        "experiment.toml",
        "rig.toml",
        "case.toml",
        "grid1.png",
        "grid2.png",
    ] {
        fs::copy(from.join(f), to.join(f)).unwrap();
    }
    to.join("experiment.toml")
}

#[test]
fn point_12_messages_name_their_place() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    // A rig range error at its line and column.
    fs::write(
        p.join("rig.toml"),
        RIG.replace("frame_rate_hz = 30.0", "frame_rate_hz = 0"),
    )
    .unwrap();
    let o = run_in(p, &["synth", "--rig", "rig.toml", "--out", "s"]);
    assert_refused(&o, &["rig.toml:1:17", "frame_rate_hz"]);
    // detect-grid's "too few dots" names the image.
    image::GrayImage::from_pixel(64, 48, image::Luma([255u8]))
        .save(p.join("blank.png"))
        .unwrap();
    let o = run_in(
        p,
        &[
            "detect-grid",
            "--image",
            "blank.png",
            "--spacing",
            "0.127",
            "--anchor",
            "10,10=0,0",
            "-o",
            "g.csv",
        ],
    );
    let e = text(&o.stderr);
    assert!(e.contains("blank.png") && !e.contains("panicked"), "{e}");
    assert_eq!(o.status.code(), Some(2), "{e}");
    // hang's row message names the table.
    let table = "diameter_mm,mass_g,swirl_ratio,v_theta_max_mps,h_mm,string_length_mm\n25.4,0.26,0.08,2.04,749,889\n";
    fs::write(p.join("t.csv"), table).unwrap();
    let o = run_in(
        p,
        &[
            "hang",
            "--table",
            "t.csv",
            "--suspension-height",
            "0.5",
            "--vortex-dir",
            &repo("calibration"),
        ],
    );
    assert_refused(&o, &["t.csv:2"]);
    // process's missing frame folder names the experiment file's line.
    let exp = write_process_copy(p);
    let t = fs::read_to_string(&exp).unwrap();
    fs::write(&exp, t.replace("frames = \"frames2\"", "frames = \"nope\"")).unwrap();
    let o = run_in(p, &["process", "r/experiment.toml"]);
    assert_refused(&o, &["r/experiment.toml:", "camera2", "nope"]);
    // -o /dev/full names the output, also when the write fails midway.
    if Path::new("/dev/full").exists() {
        let o = run_in(
            p,
            &[
                "simulate",
                "--case",
                &repo("samples/thesis/test1.toml"),
                "-o",
                "/dev/full",
            ],
        );
        let e = text(&o.stderr);
        assert!(e.contains("/dev/full") && !e.contains("panicked"), "{e}");
        assert_ok(&run_in(p, &["synth", "--out", "scene"]));
        let o = run_in(
            p,
            &[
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
                "-o",
                "/dev/full",
            ],
        );
        let e = text(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{e}");
        assert!(e.contains("cannot write /dev/full"), "{e}");
        // Every command's output names itself once (the writer names it,
        // io::output::NamedWriter), small outputs and large alike.
        for args in [
            vec![
                "compare",
                "--experiment",
                &repo("samples/thesis/test1.csv") as &str,
                "--case",
                &repo("samples/thesis/test1.toml"),
                "--point-estimate",
            ],
            vec!["hang", "--table", &repo("samples/thesis/hang-spheres.csv")],
        ] {
            let mut args = args;
            args.extend(["-o", "/dev/full"]);
            let o = run_in(p, &args);
            let e = text(&o.stderr);
            assert_eq!(o.status.code(), Some(1), "{args:?}: {e}");
            assert_eq!(
                e.matches("cannot write /dev/full").count(),
                1,
                "{args:?}: {e}"
            );
        }
    }
    // Numbers as the user wrote them, not the noise of a unit conversion.
    let o = run_in(
        p,
        &[
            "simulate",
            "--object",
            "sphere",
            "--diameter",
            "1001mm",
            "--mass",
            "1g",
            "--r0",
            "0.3",
            "--h0",
            "0.3",
        ],
    );
    let e = text(&o.stderr);
    assert_refused(&o, &["1.001"]);
    assert!(!e.contains("1.0010000000000001"), "{e}");
}
