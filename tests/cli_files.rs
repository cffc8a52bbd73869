//! Regression tests of issue 10's data-loss defects (D1-D3, D6, D7, D14,
//! D16): the real binary in temp folders, asserting the exit code, the
//! message's key words and the files afterwards (inputs byte-identical,
//! special files untouched, no stray outputs or `.part` files).

mod common;

use common::{root, snapshot, text};
use std::fs;
use std::path::Path;
use std::process::{Command, Output};

fn bin() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_debristrack"));
    c.current_dir(root());
    c
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("run debristrack")
}

fn s(p: &Path) -> String {
    p.display().to_string()
}

/// Names of the `.part` files and folders anywhere under `dir`.
fn part_files(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in fs::read_dir(&d).unwrap() {
            let e = e.unwrap();
            if e.file_type().unwrap().is_dir() {
                stack.push(e.path());
            }
            let name = e.file_name().to_string_lossy().into_owned();
            if name.ends_with(".part") {
                out.push(name);
            }
        }
    }
    out
}

/// No `.part` file or folder is left under `dir`.
fn assert_no_part_files(dir: &Path) {
    let left = part_files(dir);
    assert!(left.is_empty(), "left behind: {left:?}");
}

/// Exit 2 with every word of `needles` in stderr, no panic.
fn expect_2(o: &Output, needles: &[&str]) {
    let e = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    for n in needles {
        assert!(e.contains(n), "{n:?} not in: {e}");
    }
    assert!(!e.contains("panicked"), "{e}");
}

/// The hanging sample's track arguments, with the output `-o out`.
fn track(out: &Path) -> Vec<String> {
    let h = |f: &str| s(&root().join("samples/hanging").join(f));
    let mut v: Vec<String> = vec!["track".into()];
    for (flag, f) in [
        ("--rig", "rig.toml"),
        ("--grid1", "grid1.csv"),
        ("--grid2", "grid2.csv"),
        ("--log1", "log1.csv"),
        ("--log2", "log2.csv"),
    ] {
        v.push(flag.into());
        v.push(h(f));
    }
    v.extend(["--sync1", "17", "--sync2", "42", "--quiet", "-o"].map(String::from));
    v.push(s(out));
    v
}

fn run_track(out: &Path) -> Output {
    let a = track(out);
    run(&a.iter().map(String::as_str).collect::<Vec<_>>())
}

#[cfg(unix)]
#[test]
fn d1_special_files_links_and_modes_are_respected() {
    use std::os::unix::fs::{FileTypeExt, PermissionsExt};
    let d = tempfile::tempdir().unwrap();
    // /dev/null and /dev/full: written in place, never replaced.
    let o = run_track(Path::new("/dev/null"));
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(fs::metadata("/dev/null")
        .unwrap()
        .file_type()
        .is_char_device());
    if Path::new("/dev/full").exists() {
        let o = run_track(Path::new("/dev/full"));
        assert_eq!(o.status.code(), Some(1), "a full disk is exit 1");
        assert!(
            text(&o.stderr).contains("No space left"),
            "{}",
            text(&o.stderr)
        );
        assert!(fs::metadata("/dev/full")
            .unwrap()
            .file_type()
            .is_char_device());
    }
    // A device node made by the user (root only): stays a device node.
    let node = d.path().join("null");
    let made = Command::new("mknod")
        .arg(&node)
        .args(["c", "1", "3"])
        .status();
    if made.is_ok_and(|st| st.success()) {
        let o = run_track(&node);
        assert!(o.status.success(), "{}", text(&o.stderr));
        assert!(fs::metadata(&node).unwrap().file_type().is_char_device());
    }
    // A FIFO: its reader gets the whole track and it stays a FIFO.
    let fifo = d.path().join("fifo");
    let made = Command::new("mkfifo").arg(&fifo).status();
    if made.is_ok_and(|st| st.success()) {
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || fs::read(&fifo).unwrap())
        };
        let o = run_track(&fifo);
        assert!(o.status.success(), "{}", text(&o.stderr));
        let got = reader.join().unwrap();
        assert!(
            got.len() > 1000 && text(&got).contains("frame"),
            "{}",
            text(&got)
        );
        assert!(fs::metadata(&fifo).unwrap().file_type().is_fifo());
    }
    // A symlink: followed, kept as a link, its target written.
    let real = d.path().join("real.csv");
    fs::write(&real, "old").unwrap();
    let link = d.path().join("link.csv");
    std::os::unix::fs::symlink(&real, &link).unwrap();
    assert!(run_track(&link).status.success());
    assert!(fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert!(fs::read_to_string(&real).unwrap().starts_with("time_s,"));
    // An existing 0600 file stays 0600.
    let private = d.path().join("private.csv");
    fs::write(&private, "old").unwrap();
    fs::set_permissions(&private, fs::Permissions::from_mode(0o600)).unwrap();
    assert!(run_track(&private).status.success());
    assert_eq!(
        fs::metadata(&private).unwrap().permissions().mode() & 0o777,
        0o600
    );
    assert_no_part_files(d.path());
}

#[test]
fn d2_no_command_overwrites_an_input() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    // Frames read from a folder.
    let frames = p.join("F");
    fs::create_dir(&frames).unwrap();
    for e in fs::read_dir(root().join("samples/rendered/frames1")).unwrap() {
        let e = e.unwrap();
        fs::copy(e.path(), frames.join(e.file_name())).unwrap();
    }
    // Model tables.
    fs::write(
        p.join("drag.csv"),
        "reynolds,cd\n1,24\n1000,0.47\n1000000,0.2\n",
    )
    .unwrap();
    fs::write(
        p.join("vz.csv"),
        "r_m,z_m,vz_mps\n0,0,0\n2,0,0\n0,2,0\n2,2,0\n",
    )
    .unwrap();
    fs::copy(
        root().join("calibration/cylinder-3to1-coefficients.csv"),
        p.join("coef.csv"),
    )
    .unwrap();
    // A vortex folder and a synth folder holding the user's own files.
    let cal = p.join("C");
    fs::create_dir(&cal).unwrap();
    for v in [
        "vortex-vane1.toml",
        "vortex-vane3.toml",
        "vortex-vane5.toml",
    ] {
        fs::copy(root().join("calibration").join(v), cal.join(v)).unwrap();
    }
    let sy = p.join("S");
    fs::create_dir(&sy).unwrap();
    fs::copy(root().join("samples/hanging/rig.toml"), sy.join("rig.toml")).unwrap();
    fs::copy(
        root().join("samples/thesis/test2.toml"),
        sy.join("scene.toml"),
    )
    .unwrap();
    let rep = p.join("R");
    fs::create_dir(&rep).unwrap();
    for f in ["test1.csv", "test1.toml"] {
        fs::copy(root().join("samples/thesis").join(f), rep.join(f)).unwrap();
    }
    let before = snapshot(p);
    let f = |n: &str| s(&p.join(n));
    let case = s(&root().join("samples/thesis/test1.toml"));
    let exp = s(&root().join("samples/thesis/test1.csv"));
    let table = s(&root().join("samples/thesis/hang-spheres.csv"));
    let cases: Vec<Vec<String>> = vec![
        vec![
            "detect-sync",
            "--frames",
            &f("F"),
            "--roi",
            "0,0,10,10",
            "--trace",
            &f("F/frame_00012.png"),
        ],
        vec![
            "detect-object",
            "--frames",
            &f("F"),
            "-o",
            &f("F/frame_00013.png"),
        ],
        vec![
            "simulate",
            "--case",
            &case,
            "--drag-table",
            &f("drag.csv"),
            "-o",
            &f("drag.csv"),
        ],
        vec![
            "simulate",
            "--case",
            &case,
            "--vz-table",
            &f("vz.csv"),
            "-o",
            &f("vz.csv"),
        ],
        vec![
            "simulate",
            "--case",
            &case,
            "--coefficients",
            &f("coef.csv"),
            "-o",
            &f("coef.csv"),
        ],
        vec![
            "compare",
            "--experiment",
            &exp,
            "--case",
            &case,
            "--drag-table",
            &f("drag.csv"),
            "-o",
            &f("drag.csv"),
        ],
        vec![
            "hang",
            "--table",
            &table,
            "--vortex-dir",
            &f("C"),
            "-o",
            &f("C/vortex-vane1.toml"),
        ],
        vec!["synth", "--rig", &f("S/rig.toml"), "--out", &f("S")],
        vec![
            "synth",
            "--path",
            "simulated",
            "--case",
            &f("S/scene.toml"),
            "--out",
            &f("S"),
        ],
        vec![
            "report",
            "--experiment",
            &f("R/test1.csv"),
            "--case",
            &f("R/test1.toml"),
            "--out",
            &f("R"),
            "--force",
        ],
    ]
    .into_iter()
    .map(|c| c.into_iter().map(String::from).collect())
    .collect();
    for c in &cases {
        let o = run(&c.iter().map(String::as_str).collect::<Vec<_>>());
        let e = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{c:?}: {e}");
        assert!(e.contains("input"), "{c:?}: {e}");
        assert_eq!(snapshot(p), before, "{c:?} changed a file");
    }
}

#[test]
fn d3_report_force_replaces_only_a_manifested_report() {
    let d = tempfile::tempdir().unwrap();
    let exp = s(&root().join("samples/thesis/test1.csv"));
    let case = s(&root().join("samples/thesis/test1.toml"));
    // A folder with index.html and notes.txt but no manifest is refused.
    let look = d.path().join("look");
    fs::create_dir(&look).unwrap();
    fs::write(look.join("index.html"), "<html>").unwrap();
    fs::write(look.join("notes.txt"), "mine").unwrap();
    let args = |out: &Path| {
        vec![
            "report".to_string(),
            "--experiment".into(),
            exp.clone(),
            "--case".into(),
            case.clone(),
            "--out".into(),
            s(out),
            "--force".into(),
        ]
    };
    let a = args(&look);
    let o = run(&a.iter().map(String::as_str).collect::<Vec<_>>());
    expect_2(&o, &[".debristrack-manifest", "refusing"]);
    assert_eq!(fs::read_to_string(look.join("notes.txt")).unwrap(), "mine");
    // A real report, with the user's notes added, is replaced; the notes stay.
    let rep = d.path().join("rep");
    let a = args(&rep);
    let a: Vec<&str> = a.iter().map(String::as_str).collect();
    assert!(run(&a).status.success());
    fs::write(rep.join("notes.txt"), "mine").unwrap();
    let o = run(&a);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert_eq!(fs::read_to_string(rep.join("notes.txt")).unwrap(), "mine");
    assert!(rep.join("index.html").is_file() && rep.join(".debristrack-manifest").is_file());
    assert_no_part_files(d.path());
}

#[test]
fn d7_detect_object_failures_leave_no_outputs() {
    let d = tempfile::tempdir().unwrap();
    let frames = s(&root().join("samples/rendered/frames1"));
    let file = d.path().join("existing");
    fs::write(&file, "x").unwrap();
    let log = d.path().join("L.csv");
    let o = run(&[
        "detect-object",
        "--frames",
        &frames,
        "--overlays",
        &s(&file),
        "-o",
        &s(&log),
    ]);
    expect_2(&o, &["existing", "not a folder"]);
    assert!(!log.exists(), "no log after a failure");
    assert_eq!(fs::read_to_string(&file).unwrap(), "x");
    // An overlay folder that cannot be written (a file in the way of one
    // overlay) fails midway: neither the log nor any overlay stays.
    let ov = d.path().join("ov");
    fs::create_dir_all(ov.join("overlay_00014.png")).unwrap();
    fs::write(ov.join(".debristrack-manifest"), "#\n").unwrap();
    let o = run(&[
        "detect-object",
        "--frames",
        &frames,
        "--overlays",
        &s(&ov),
        "-o",
        &s(&log),
    ]);
    assert_ne!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(!text(&o.stderr).contains("panicked"));
    assert!(!log.exists());
    assert!(
        !ov.join("overlay_00012.png").exists(),
        "overlays written before the failure are removed"
    );
    assert_no_part_files(d.path());
}

#[test]
fn d14_two_outputs_at_one_path_are_refused() {
    let d = tempfile::tempdir().unwrap();
    let x = d.path().join("X");
    let img = s(&root().join("samples/rendered/grid1.png"));
    let o = run(&[
        "detect-grid",
        "--image",
        &img,
        "--anchor",
        "480,270=0,0",
        "-o",
        &s(&x),
        "--overlay",
        &s(&x),
    ]);
    expect_2(&o, &["two outputs"]);
    assert!(!x.exists());
    let alias = format!("{}/sub/../X", d.path().display());
    let o = run(&[
        "detect-grid",
        "--image",
        &img,
        "--anchor",
        "480,270=0,0",
        "-o",
        &s(&x),
        "--overlay",
        &alias,
    ]);
    expect_2(&o, &["same file"]);
    assert_eq!(fs::read_dir(d.path()).unwrap().count(), 0);
}

#[test]
fn d16_a_failing_demo_leaves_nothing() {
    let d = tempfile::tempdir().unwrap();
    let samples = d.path().join("samples");
    let copy = Command::new("cp")
        .arg("-r")
        .arg(root().join("samples"))
        .arg(&samples)
        .status()
        .unwrap();
    assert!(copy.success());
    // Break a file the demo reads late, after the images and tracks.
    fs::write(
        samples.join("thesis/test2.csv"),
        "time_s,radial_location_m\n0,x\n",
    )
    .unwrap();
    let out = d.path().join("out");
    let o = run(&["demo", "--samples", &s(&samples), "--out", &s(&out)]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(!out.exists(), "a failed demo leaves no output folder");
    assert_no_part_files(d.path());
}

#[cfg(unix)]
#[test]
fn d6_a_signal_removes_the_part_file() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("ens.csv");
    let case = s(&root().join("samples/thesis/test2.toml"));
    let mut child = bin()
        .args([
            "simulate",
            "--case",
            &case,
            "--ensemble",
            "50000",
            "--t-max",
            "3",
            "-o",
            &s(&out),
        ])
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Wait for the temporary to appear (the run takes far longer than this).
    let mut seen = false;
    for _ in 0..400 {
        if !part_files(d.path()).is_empty() {
            seen = true;
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(25));
    }
    let kill = Command::new("kill")
        .arg("-TERM")
        .arg(child.id().to_string())
        .status();
    let status = child.wait().unwrap();
    assert!(seen, "the run made no .part file");
    assert!(kill.is_ok_and(|k| k.success()));
    assert_eq!(status.code(), Some(130), "{status:?}");
    assert_no_part_files(d.path());
    assert!(!out.exists());
}
