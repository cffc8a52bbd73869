//! Regression tests of issue 20's points 1, 2, 3, 6, 10 and 11: the real
//! binary in temp folders, asserting the exit code, the message's key words
//! and the files afterwards (snapshots byte-identical where nothing may
//! change, no stray outputs or `.part` files).

mod common;

use common::{root, snapshot, text};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

/// Longest wait for a child to reach the point a test interrupts it at (a
/// bound on a hung child, never a timing assertion).
const MAX_WAIT_S: u64 = 300;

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

fn sample(rel: &str) -> String {
    s(&root().join("samples").join(rel))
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

fn expect_0(o: &Output) {
    let e = text(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{e}");
}

/// `report` of the thesis's Test 1 into `out`, with `--force`.
fn report_force(out: &Path) -> Output {
    run(&[
        "report",
        "--experiment",
        &sample("thesis/test1.csv"),
        "--case",
        &sample("thesis/test1.toml"),
        "--out",
        &s(out),
        "--force",
    ])
}

/// The hanging sample's track arguments (logs as given), output to stdout.
fn track_args(log1: &str, log2: &str) -> Vec<String> {
    let [rig, g1, g2] =
        ["rig.toml", "grid1.csv", "grid2.csv"].map(|f| sample(&format!("hanging/{f}")));
    let files = common::TrackFiles {
        rig: &rig,
        grids: [&g1, &g2],
        logs: [log1, log2],
    };
    let mut v = common::track_command(&files, ["17", "42"]);
    v.push("--quiet".into());
    v
}

/// Names of the `.part` files and folders directly in `dir`.
fn part_files(dir: &Path) -> Vec<String> {
    fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".part") || n.contains(".debristrack-old"))
        .collect()
}

#[test]
fn point_01_force_refuses_calibration_folder() {
    let d = tempfile::tempdir().unwrap();
    let cal = d.path().join("cal");
    expect_0(&run(&["calibration", "export", &s(&cal)]));
    let edited = fs::read_dir(&cal)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.extension().is_some_and(|x| x == "toml"))
        .expect("an exported toml");
    let mut f = fs::OpenOptions::new().append(true).open(&edited).unwrap();
    writeln!(f, "# my edits").unwrap();
    let before = snapshot(d.path());
    expect_2(&report_force(&cal), &["calibration export", "not a report"]);
    assert_eq!(
        snapshot(d.path()),
        before,
        "the calibration folder is untouched"
    );
    // A synth scene is refused the same way, and so by the other writers.
    let scene = d.path().join("scene");
    expect_0(&run(&["synth", "--out", &s(&scene)]));
    let before = snapshot(d.path());
    expect_2(&report_force(&scene), &["synth scene", "not a report"]);
    expect_2(
        &run(&["calibration", "export", &s(&scene), "--force"]),
        &["synth scene"],
    );
    expect_2(&run(&["synth", "--out", &s(&cal)]), &["calibration export"]);
    assert_eq!(snapshot(d.path()), before);
}

#[test]
fn point_01_a_replaced_report_keeps_user_made_folders() {
    let d = tempfile::tempdir().unwrap();
    let rep = d.path().join("rep");
    expect_0(&report_force(&rep));
    fs::create_dir_all(rep.join("my-empty/deeper")).unwrap();
    fs::create_dir(rep.join("notes")).unwrap();
    fs::write(rep.join("notes/todo.txt"), "check the fall").unwrap();
    expect_0(&report_force(&rep));
    assert!(
        rep.join("my-empty/deeper").is_dir(),
        "an empty folder survives"
    );
    assert_eq!(
        fs::read_to_string(rep.join("notes/todo.txt")).unwrap(),
        "check the fall"
    );
    assert!(rep.join("index.html").is_file());
    assert!(
        part_files(d.path()).is_empty(),
        "{:?}",
        part_files(d.path())
    );
}

#[test]
fn point_01_a_failed_process_rerun_keeps_user_made_folders() {
    let d = tempfile::tempdir().unwrap();
    let exp = d.path().join("exp");
    let src = root().join("samples/rendered");
    fs::create_dir(&exp).unwrap();
    for e in fs::read_dir(&src).unwrap() {
        let e = e.unwrap();
        let to = exp.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            fs::create_dir(&to).unwrap();
            for f in fs::read_dir(e.path()).unwrap() {
                let f = f.unwrap();
                fs::copy(f.path(), to.join(f.file_name())).unwrap();
            }
        } else {
            fs::copy(e.path(), &to).unwrap();
        }
    }
    let toml = exp.join("experiment.toml");
    expect_0(&run(&["process", &s(&toml)]));
    let out = exp.join("process-output");
    fs::create_dir_all(out.join("mine/empty")).unwrap();
    // The rerun fails after the output folder is open (a grid image gone).
    fs::remove_file(exp.join("grid1.png")).unwrap();
    let before = snapshot(&out);
    let o = run(&["process", &s(&toml)]);
    expect_2(&o, &["grid1.png"]);
    assert!(
        out.join("mine/empty").is_dir(),
        "the user's folder survives"
    );
    assert_eq!(snapshot(&out), before);
    // A report --force onto the process folder is refused.
    expect_2(&report_force(&out), &["process output folder"]);
}

#[test]
fn point_02_dev_stdout_is_written_in_place() {
    let d = tempfile::tempdir().unwrap();
    let log = d.path().join("log.txt");
    let expected = {
        let args = track_args(&sample("hanging/log1.csv"), &sample("hanging/log2.csv"));
        let o = bin().args(&args).output().unwrap();
        expect_0(&o);
        o.stdout
    };
    assert!(!expected.is_empty());
    for target in ["/dev/stdout", "/dev/fd/1", "/proc/self/fd/1"] {
        // `>> log.txt`: appended after what was there.
        fs::write(&log, "earlier line\n").unwrap();
        let f = fs::OpenOptions::new().append(true).open(&log).unwrap();
        let mut args = track_args(&sample("hanging/log1.csv"), &sample("hanging/log2.csv"));
        args.extend(["-o".into(), target.into()]);
        let o = bin().args(&args).stdout(Stdio::from(f)).output().unwrap();
        expect_0(&o);
        let mut want = b"earlier line\n".to_vec();
        want.extend_from_slice(&expected);
        assert!(fs::read(&log).unwrap() == want, "{target} >> log.txt");
        // On a pipe.
        let o = bin().args(&args).output().unwrap();
        expect_0(&o);
        assert!(o.stdout == expected, "{target} | ...");
    }
    // A descriptor that is not open is refused.
    let mut args = track_args(&sample("hanging/log1.csv"), &sample("hanging/log2.csv"));
    args.extend(["-o".into(), "/dev/fd/9".into()]);
    expect_2(&bin().args(&args).output().unwrap(), &["not open"]);
}

#[cfg(unix)]
#[test]
fn point_03_a_link_inside_an_output_folder_is_never_written_through() {
    let d = tempfile::tempdir().unwrap();
    let scene = d.path().join("scene");
    expect_0(&run(&["synth", "--out", &s(&scene)]));
    let victim = d.path().join("victim.csv");
    fs::write(&victim, "precious\n").unwrap();
    fs::remove_file(scene.join("truth.csv")).unwrap();
    std::os::unix::fs::symlink("../victim.csv", scene.join("truth.csv")).unwrap();
    let before = snapshot(d.path());
    let o = run(&["synth", "--out", &s(&scene), "--seed", "2"]);
    expect_2(&o, &["truth.csv", "symbolic link"]);
    assert_eq!(
        snapshot(d.path()),
        before,
        "refused before anything is written"
    );
    // A linked folder inside is never written through either.
    let elsewhere = d.path().join("elsewhere");
    fs::create_dir(&elsewhere).unwrap();
    let other = d.path().join("other");
    expect_0(&run(&["synth", "--out", &s(&other)]));
    std::os::unix::fs::symlink(&elsewhere, other.join("frames1")).unwrap();
    let o = run(&["synth", "--render", "--out", &s(&other)]);
    expect_2(&o, &["frames1", "symbolic link"]);
    assert_eq!(fs::read_dir(&elsewhere).unwrap().count(), 0);
    assert!(part_files(&other).is_empty());
}

/// Start `synth --render` into `out`, wait until it has written a frame,
/// interrupt it with SIGINT, and return its output.
fn interrupt_render(out: &Path) -> Output {
    let child = bin()
        .args(["synth", "--render", "--out", &s(out)])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn synth");
    let frames = out.join("frames1");
    let t0 = std::time::Instant::now();
    let has_frame = || {
        fs::read_dir(&frames).is_ok_and(|mut it| it.any(|e| e.is_ok_and(|e| e.path().is_file())))
    };
    while !has_frame() {
        assert!(
            t0.elapsed().as_secs() < MAX_WAIT_S,
            "synth --render never wrote a frame"
        );
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("kill");
    assert!(kill.success());
    child.wait_with_output().expect("wait")
}

#[cfg(unix)]
#[test]
fn point_06_ctrl_c_removes_exactly_what_the_run_created() {
    let d = tempfile::tempdir().unwrap();
    // A new folder: nothing stays.
    let fresh = d.path().join("fresh");
    let o = interrupt_render(&fresh);
    let e = text(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{e}");
    assert!(e.contains("interrupted"), "{e}");
    assert!(
        !fresh.exists(),
        "{:?}",
        fs::read_dir(&fresh).map(|i| i.count())
    );
    assert!(
        part_files(d.path()).is_empty(),
        "{:?}",
        part_files(d.path())
    );
    // An earlier scene: the interrupted run's new files go, the earlier
    // ones and the user's own stay.
    let scene = d.path().join("scene");
    expect_0(&run(&["synth", "--out", &s(&scene)]));
    fs::create_dir(scene.join("mine")).unwrap();
    let names = |dir: &Path| -> Vec<PathBuf> { snapshot(dir).into_keys().collect() };
    let before = names(&scene);
    let manifest = fs::read(scene.join(".debristrack-manifest")).unwrap();
    let o = interrupt_render(&scene);
    let e = text(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{e}");
    assert!(e.contains("interrupted"), "{e}");
    assert_eq!(
        names(&scene),
        before,
        "only the run's new files are removed"
    );
    assert!(scene.join("mine").is_dir() && !scene.join("frames1").exists());
    assert_eq!(
        fs::read(scene.join(".debristrack-manifest")).unwrap(),
        manifest
    );
    assert!(part_files(&scene).is_empty(), "{:?}", part_files(&scene));
    // The interrupted folder is not refused afterwards.
    expect_0(&run(&["synth", "--out", &s(&scene)]));
}

/// Run with `input` written into the child's stdin through a pipe.
fn run_piped(args: &[String], input: Vec<u8>) -> Output {
    let mut child = bin()
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    let mut stdin = child.stdin.take().expect("stdin");
    let writer = std::thread::spawn(move || {
        let _ = stdin.write_all(&input);
    });
    let o = child.wait_with_output().expect("wait");
    writer.join().expect("writer");
    o
}

#[test]
fn point_10_pipes_are_read_once() {
    let log1 = sample("hanging/log1.csv");
    let log2 = sample("hanging/log2.csv");
    let from_files = bin().args(track_args(&log1, &log2)).output().unwrap();
    expect_0(&from_files);
    let piped = run_piped(
        &track_args("/dev/stdin", &log2),
        fs::read(root().join("samples/hanging/log1.csv")).unwrap(),
    );
    expect_0(&piped);
    assert!(
        piped.stdout == from_files.stdout,
        "a piped log reads the same"
    );
    // A declared convention on a piped log's first line is seen, not lost
    // to a second open.
    let mut centre = b"# pixel convention: opencv\n".to_vec();
    centre.extend(fs::read(root().join("samples/hanging/log1.csv")).unwrap());
    let d = tempfile::tempdir().unwrap();
    let centre_file = d.path().join("log1-centre.csv");
    fs::write(&centre_file, &centre).unwrap();
    let want = bin()
        .args(track_args(&s(&centre_file), &log2))
        .output()
        .unwrap();
    expect_0(&want);
    assert!(want.stdout != from_files.stdout, "the declaration matters");
    let got = run_piped(&track_args("/dev/stdin", &log2), centre);
    expect_0(&got);
    assert!(got.stdout == want.stdout, "{}", text(&got.stderr));
    // compare reads its experiment from a pipe too.
    let compare = |exp: &str| {
        vec![
            "compare".to_string(),
            "--experiment".into(),
            exp.into(),
            "--case".into(),
            sample("thesis/test1.toml"),
        ]
    };
    let from_file = bin()
        .args(compare(&sample("thesis/test1.csv")))
        .output()
        .unwrap();
    expect_0(&from_file);
    let piped = run_piped(
        &compare("/dev/stdin"),
        fs::read(root().join("samples/thesis/test1.csv")).unwrap(),
    );
    expect_0(&piped);
    assert!(piped.stdout == from_file.stdout, "{}", text(&piped.stderr));
}

#[test]
fn point_11_input_faults_exit_2_and_a_full_help_exits_1() {
    let d = tempfile::tempdir().unwrap();
    if let Ok(full) = fs::OpenOptions::new().write(true).open("/dev/full") {
        let o = bin()
            .arg("--help")
            .stdout(Stdio::from(full))
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(1), "{}", text(&o.stderr));
    }
    let file = d.path().join("a-file");
    fs::write(&file, "mine").unwrap();
    for target in [s(&file), "/dev/null".into()] {
        let o = run(&["calibration", "export", &target]);
        expect_2(&o, &["not a folder"]);
    }
    assert_eq!(fs::read_to_string(&file).unwrap(), "mine");
    let o = run(&[
        "hang",
        "--table",
        &sample("thesis/hang-spheres.csv"),
        "--vortex-dir",
        &s(&d.path().join("nope")),
    ]);
    expect_2(&o, &["nope"]);
    // report checks its folder's parent before any work.
    let deep = d.path().join("a/b/c/rep");
    let o = run(&[
        "report",
        "--experiment",
        &sample("thesis/test1.csv"),
        "--case",
        &sample("thesis/test1.toml"),
        "--out",
        &s(&deep),
    ]);
    expect_2(&o, &["does not exist"]);
    assert!(!text(&o.stderr).contains("report: "), "no work was done");
    assert!(!d.path().join("a").exists());
    // process with a grid image missing.
    let exp = d.path().join("experiment.toml");
    let text_in = fs::read_to_string(root().join("samples/rendered/experiment.toml")).unwrap();
    let rendered = root().join("samples/rendered");
    let mut lines = String::new();
    for line in text_in.lines() {
        let l = match line.split_once('=') {
            Some((k, v)) if ["rig", "case", "frames", "grid_image"].contains(&k.trim()) => {
                let rel = v.split('"').nth(1).unwrap_or("");
                let rel = if rel == "grid1.png" {
                    "missing.png"
                } else {
                    rel
                };
                format!("{k}= \"{}\"", s(&rendered.join(rel)))
            }
            _ => line.to_string(),
        };
        lines.push_str(&l);
        lines.push('\n');
    }
    fs::write(&exp, lines).unwrap();
    let o = run(&["process", &s(&exp)]);
    expect_2(&o, &["missing.png"]);
    assert!(!d.path().join("process-output").exists());
}
