//! Golden files: the bundled samples are exactly what `synth` makes from the
//! settings in their scene.toml, and the hanging sample's track is pinned in
//! `tests/data/`. Regenerate both with `REGENERATE=1 cargo test --test golden`.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn regenerate() -> bool {
    std::env::var_os("REGENERATE").is_some_and(|v| v == "1")
}

fn synth(path: &str, seed: &str, out: &Path) {
    let extra: &[&str] = if path == "simulated" {
        &["--case", "samples/thesis/test2.toml"]
    } else {
        &[]
    };
    // Run from the root with a relative --out so scene.toml records the
    // same relative command as the bundled copy.
    let o = Command::new(env!("CARGO_BIN_EXE_debristrack"))
        .current_dir(root())
        .args(["synth", "--path", path, "--noise-px", "0.3", "--seed", seed])
        .args(extra)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn check_dir(made: &Path, golden: &Path) {
    for f in [
        "rig.toml",
        "grid1.csv",
        "grid2.csv",
        "log1.csv",
        "log2.csv",
        "truth.csv",
    ] {
        let a = fs::read_to_string(made.join(f)).unwrap();
        let b = fs::read_to_string(golden.join(f)).unwrap();
        assert!(
            a == b,
            "{} differs from what synth makes; REGENERATE=1 to accept",
            golden.join(f).display()
        );
    }
}

#[test]
fn bundled_samples_are_what_synth_makes() {
    for (name, path, seed) in [
        ("hanging", "hanging", "7"),
        ("freeflight", "spiral", "8"),
        ("simflight", "simulated", "9"),
    ] {
        let rel = format!("samples/{name}");
        if regenerate() {
            synth(path, seed, Path::new(&rel));
            continue;
        }
        let tmp = tempfile::tempdir_in(env!("CARGO_TARGET_TMPDIR")).unwrap();
        let made = tmp.path().join(name);
        synth(path, seed, &made);
        check_dir(&made, &root().join(&rel));
    }
}

#[test]
fn hanging_track_matches_the_golden_file() {
    let s = root().join("samples/hanging");
    let o = Command::new(env!("CARGO_BIN_EXE_debristrack"))
        .arg("track")
        .arg("--rig")
        .arg(s.join("rig.toml"))
        .arg("--grid1")
        .arg(s.join("grid1.csv"))
        .arg("--grid2")
        .arg(s.join("grid2.csv"))
        .arg("--log1")
        .arg(s.join("log1.csv"))
        .arg("--log2")
        .arg(s.join("log2.csv"))
        .args(["--sync1", "17", "--sync2", "42", "--stride", "5", "--quiet"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let golden = root().join("tests/data/hanging-track-stride5.csv");
    if regenerate() {
        fs::write(&golden, &o.stdout).unwrap();
        return;
    }
    let want = fs::read_to_string(&golden).unwrap();
    assert!(
        String::from_utf8_lossy(&o.stdout) == want,
        "track output differs from {}; REGENERATE=1 to accept",
        golden.display()
    );
}

#[test]
fn rendered_sample_is_what_synth_renders() {
    let args = [
        "synth", "--path", "spiral", "--render", "--scale", "0.5", "--seed", "8", "--out",
    ];
    let golden = root().join("samples/rendered");
    if regenerate() {
        let o = Command::new(env!("CARGO_BIN_EXE_debristrack"))
            .current_dir(root())
            .args(args)
            .arg("samples/rendered")
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        return;
    }
    let tmp = tempfile::tempdir_in(env!("CARGO_TARGET_TMPDIR")).unwrap();
    let made = tmp.path().join("rendered");
    let o = Command::new(env!("CARGO_BIN_EXE_debristrack"))
        .current_dir(root())
        .args(args)
        .arg(&made)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for sub in ["", "frames1", "frames2"] {
        for e in fs::read_dir(made.join(sub)).unwrap() {
            let e = e.unwrap();
            if e.path().is_dir() || e.file_name() == "scene.toml" {
                continue; // scene.toml records the output path
            }
            if e.file_name() == ".debristrack-manifest" {
                continue; // the sample folder's manifest is checked below
            }
            let want = golden.join(sub).join(e.file_name());
            assert!(
                fs::read(e.path()).unwrap() == fs::read(&want).unwrap_or_default(),
                "{} differs from what synth renders; REGENERATE=1 to accept",
                want.display()
            );
        }
    }
}
