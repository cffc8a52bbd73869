//! Regression tests of issue 10's stream defects (D4, D17): a closed
//! stdout is success (exit 0), a full one is exit 1 with a message, and a
//! closed stderr never panics (no exit 101), for every command that prints.

mod common;

use common::{root, text};
use std::fs;
use std::process::{Command, Output, Stdio};

/// The write end of a pipe whose read end is already closed: every write
/// to it fails with EPIPE.
fn closed_pipe() -> Stdio {
    let (reader, writer) = std::io::pipe().expect("pipe");
    drop(reader);
    Stdio::from(writer)
}

fn full() -> Option<Stdio> {
    fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .ok()
        .map(Stdio::from)
}

fn run(args: &[String], stdout: Stdio, stderr: Stdio) -> Output {
    Command::new(env!("CARGO_BIN_EXE_debristrack"))
        .current_dir(root())
        .args(args)
        .stdout(stdout)
        .stderr(stderr)
        .output()
        .expect("run debristrack")
}

fn words(s: &str) -> Vec<String> {
    s.split_whitespace().map(String::from).collect()
}

/// Commands that print their result on stdout.
fn printing_commands() -> Vec<Vec<String>> {
    let h = |f: &str| root().join("samples/hanging").join(f).display().to_string();
    let frames = root()
        .join("samples/rendered/frames1")
        .display()
        .to_string();
    let out = std::env::temp_dir().join(format!("debristrack-streams-{}", std::process::id()));
    vec![
        words(&format!("calibrate --grid {}", h("grid1.csv"))),
        words("swirl --core-radius 0.4 --vmax 9.7 --flow-rate 7.6"),
        words("scale --diameter 25.4mm --mass 0.19g --length-scale 100 --velocity-scale 5"),
        words(&format!("detect-sync --frames {frames} --roi 8,8,12,12")),
        words(&format!(
            "report --experiment samples/thesis/test1.csv --case samples/thesis/test1.toml --force --out {}",
            out.display()
        )),
        // Small runs: the streams are under test, not the figures.
        words("bench sim --repeats 10 --members 200"),
        words("bench fit --repeats 1 --starts 4"),
    ]
}

#[test]
fn d4_a_closed_or_full_stdout_never_panics() {
    for args in printing_commands() {
        let o = run(&args, closed_pipe(), Stdio::piped());
        let e = text(&o.stderr);
        assert_eq!(o.status.code(), Some(0), "{args:?} | closed: {e}");
        assert!(!e.contains("panicked"), "{args:?}: {e}");
        if let Some(f) = full() {
            let o = run(&args, f, Stdio::piped());
            let e = text(&o.stderr);
            assert_eq!(o.status.code(), Some(1), "{args:?} > /dev/full: {e}");
            assert!(
                e.contains("standard output") || e.contains("No space"),
                "{args:?}: {e}"
            );
            assert!(!e.contains("panicked"), "{args:?}: {e}");
        }
        if args[0] == "report" {
            let out = args.last().cloned().unwrap_or_default();
            let _ = fs::remove_dir_all(out);
        }
    }
}

#[test]
fn d17_a_closed_stderr_never_panics() {
    let d = tempfile::tempdir().unwrap();
    let h = |f: &str| root().join("samples/hanging").join(f).display().to_string();
    let track = words(&format!(
        "track --rig {} --grid1 {} --grid2 {} --log1 {} --log2 {} --sync1 17 --sync2 42 -o {}",
        h("rig.toml"),
        h("grid1.csv"),
        h("grid2.csv"),
        h("log1.csv"),
        h("log2.csv"),
        d.path().join("x.csv").display()
    ));
    let synth = words(&format!("synth --out {}", d.path().join("scene").display()));
    for args in [track, synth] {
        let o = run(&args, Stdio::null(), closed_pipe());
        assert_eq!(o.status.code(), Some(0), "{args:?} 2>&-");
    }
    assert!(d.path().join("x.csv").is_file());
    assert!(d.path().join("scene/rig.toml").is_file());
    // A failing run with stderr closed still exits 2, not 101.
    let bad = words(
        "track --rig /nonexistent.toml --grid1 a --grid2 b --log1 c --log2 d --sync1 1 --sync2 1",
    );
    let o = run(&bad, Stdio::null(), closed_pipe());
    assert_eq!(o.status.code(), Some(2));
}
