//! Property test of issue 10: random argument vectors drawn from every
//! command's documented flags, with values from pools of good, bad and
//! extreme ones, and paths that alias each other (outputs drawn from the
//! same pool as inputs, links to inputs, special files, folders). For each
//! run it checks that there is no panic (exit 101) or abort (134) or other
//! signal, that no input changed, that no `.part` file stays, and that the
//! run ends within [`RUN_LIMIT`] (a guard against unbounded runs, far above
//! what any of these short runs takes). The seed is fixed; set
//! `DEBRISTRACK_FUZZ_RUNS` for more runs and `DEBRISTRACK_FUZZ_SEED` for
//! another stream.

mod common;

use common::{root, snapshot as list, text};
use debristrack::rng::Rng;
use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Longest a single run may take before it counts as unbounded.
const RUN_LIMIT: Duration = Duration::from_secs(10);
/// Share of values taken from a flag's good value (the rest from the
/// hostile pools), so that runs also get past argument checking.
const GOOD_SHARE: f64 = 0.8;
/// Runs by default.
const DEFAULT_RUNS: usize = 160;

/// Every command's flags: `flag:kind[=good value]`, a leading `!` for a
/// required flag.
/// Kinds: f input file, o output file, d input folder, D output folder,
/// n number, i integer, k count of whole runs, e=a|b enum, b switch, r region, a anchor, p pair,
/// s free text. (`synth --render` is left out: a full-size render is long
/// but bounded; its size bounds have their own tests.)
const COMMANDS: &[(&str, &str)] = &[
    ("calibrate", "!--grid:f=grid1.csv --rig:f=rig.toml --format:e=md|csv"),
    ("track", "!--rig:f=rig.toml !--grid1:f=grid1.csv !--grid2:f=grid2.csv !--log1:f=log1.csv !--log2:f=log2.csv !--sync1:i=17 !--sync2:i=42 --stride:i=5 --method:e=midpoint|thesis --mapping:e=local|global -o:o --quiet:b"),
    ("detect-grid", "!--image:f=grid1.png --spacing:n=0.127 !--anchor:a=484,269=1.270,0.508 --min-area:n=4 --max-area:n=400 -o:o --overlay:o"),
    ("detect-object", "!--frames:d=F --first-frame:i=0 --background:f=F/frame_00012.png --roi:r=0,30,960,510 --exclude:r=8,8,12,12 --min-area:n=4 --max-area:n=4000 --strict:b --overlays:D -o:o"),
    ("detect-sync", "!--frames:d=F --first-frame:i=0 !--roi:r=8,8,12,12 --trace:o"),
    ("validate-stereo", "!--track:f=track.csv !--measured-height:n=0.97 !--measured-radius:n=0.37 --format:e=md|csv -o:o"),
    ("synth", "!--out:D --path:e=hanging|spiral|simulated --rig:f=rig.toml --k1:n=-0.08 --noise-px:n=0.3 --width:i=320 --height:i=240 --seed:i=3 --case:f=test2.toml --vortex:f=calibration/vortex-vane5.toml --dropout:n=0.1"),
    ("simulate", "--case:f=test1.toml --object:e=sphere|cylinder --diameter:s=25.4mm --mass:s=0.19g --length:s=38.1mm --r0:s=0.3 --h0:s=0.28 --vortex:f=calibration/vortex-vane5.toml --vz:e=file|continuity|zero --vz-table:f --drag-table:f=drag.csv --coefficients:f=calibration/cylinder-3to1-coefficients.csv --integrator:e=adaptive|rk4|thesis --dt:n=0.0035 --t-max:n=1 --rtol:n=1e-6 --ensemble:k=5 --turbulence:p=0.2,0.1 --turbulence-time:p=0.05,0.05 --sample-rate:n=30 -o:o --quiet:b"),
    ("compare", "!--experiment:f=test1.csv --case:f=test1.toml --object:e=sphere|cylinder --diameter:s=25.4mm --mass:s=0.19g --vortex:f=calibration/vortex-vane5.toml --drag-table:f=drag.csv --integrator:e=adaptive|rk4 --dt:n=0.0035 --t-max:n=1 --ensemble:k=5 --turbulence:p=0.2,0.1 --format:e=md|csv|json -o:o"),
    ("hang", "--table:f=hang-spheres.csv --object:e=sphere|cylinder --diameter:s=25.4mm --mass:s=0.19g --length:s=38.1mm --string-length:s=1m --drop:s=0.1m --swirl:n=0.08 --vmax:n=5 --vortex-dir:d=calibration --suspension-height:s=1.7m --drag-table:f=drag.csv --format:e=md|csv -o:o"),
    ("report", "--experiment:f=test1.csv --batch:f=tests.toml !--out:D --force:b --case:f=test1.toml --vortex:f=calibration/vortex-vane5.toml --baseline-vortex:f=calibration/vortex-vane5.toml --ensemble:k=3 --dt:n=0.0035 --t-max:n=1"),
    ("scale", "!--diameter:s=25.4mm --length:s=38.1mm !--mass:s=0.19g !--length-scale:n=100 !--velocity-scale:n=5 --speed:n=10"),
    ("swirl", "!--core-radius:s=0.4 !--vmax:n=9.7 !--flow-rate:n=7.6"),
    ("fit", "--hang:f=hang-spheres.csv --free:s=rc --bound:s=rc=0.1:0.6 --per-swirl:b --swirl:n=0.08 --vortex-dir:d=calibration --starts:k=1 --suspension-height:s=1.7m --write-vortex:o --format:e=md|csv|json -o:o"),
];

/// Numbers: ordinary, edge and nonsense.
const NUMBERS: &[&str] = &[
    "0", "1", "-1", "0.5", "2.5", "1e-12", "1e-300", "5e-324", "1e308", "1e6", "nan", "inf",
    "-inf", "abc", "", "0.0035", "3", "10",
];
/// Integers.
const INTEGERS: &[&str] = &[
    "0",
    "1",
    "2",
    "5",
    "17",
    "42",
    "-1",
    "1000000000",
    "4294967295",
    "100000",
    "x",
    "3",
];
/// Counts of whole runs (starts, ensemble members): small ones, and ones
/// so large that they must be refused.
const COUNTS: &[&str] = &[
    "0",
    "1",
    "2",
    "-1",
    "x",
    "1000000000",
    "18446744073709551615",
];
/// Free text: lengths, masses, names.
const TEXTS: &[&str] = &[
    "25.4mm",
    "0.19g",
    "1m",
    "0",
    "-1m",
    "5m",
    "1e6",
    "5e-324",
    "abc",
    "",
    "rc,updraft_mps",
    "vmax",
    "rc=0.1:0.5",
    "rc=1:0",
    "38.1mm",
    "0.3",
    "1e308kg",
];
/// Regions, anchors and pairs.
const REGIONS: &[&str] = &[
    "8,8,12,12",
    "0,0,10,10",
    "0,0,0,0",
    "-5,-5,10,10",
    "1,2,3",
    "0,30,960,510",
    "99999,99999,5,5",
];
const ANCHORS: &[&str] = &["484,269=1.270,0.508", "0,0=0,0", "1e308,1=0,0", "bad"];
const PAIRS: &[&str] = &[
    "0.2,0.1",
    "0.1",
    "0.2,0.1,0.3",
    "x,y",
    "1e-300,1e-300",
    "-1,2",
    "0.05,0.05",
];

/// A scratch copy of the inputs every command can read.
struct Workspace {
    dir: tempfile::TempDir,
    files: Vec<PathBuf>,
    dirs: Vec<PathBuf>,
}

fn copy(from: &Path, to: &Path) {
    if let Some(p) = to.parent() {
        fs::create_dir_all(p).unwrap();
    }
    fs::copy(from, to).unwrap();
}

fn workspace() -> Workspace {
    let dir = tempfile::tempdir().unwrap();
    let w = dir.path();
    let r = root();
    for f in ["rig.toml", "grid1.csv", "grid2.csv", "log1.csv", "log2.csv"] {
        copy(&r.join("samples/hanging").join(f), &w.join(f));
    }
    copy(
        &r.join("tests/data/hanging-track-stride5.csv"),
        &w.join("track.csv"),
    );
    for f in [
        "test1.csv",
        "test1.toml",
        "test2.csv",
        "test2.toml",
        "tests.toml",
        "hang-spheres.csv",
    ] {
        copy(&r.join("samples/thesis").join(f), &w.join(f));
    }
    for e in fs::read_dir(r.join("calibration")).unwrap() {
        let e = e.unwrap();
        if e.path().is_file() {
            copy(&e.path(), &w.join("calibration").join(e.file_name()));
        }
    }
    for f in [
        "frame_00012.png",
        "frame_00013.png",
        "frame_00014.png",
        "frame_00015.png",
    ] {
        copy(
            &r.join("samples/rendered/frames1").join(f),
            &w.join("F").join(f),
        );
    }
    copy(&r.join("samples/rendered/grid1.png"), &w.join("grid1.png"));
    fs::write(
        w.join("drag.csv"),
        "reynolds,cd\n1,24\n1000,0.47\n1000000,0.2\n",
    )
    .unwrap();
    #[cfg(unix)]
    std::os::unix::fs::symlink(w.join("test1.csv"), w.join("link.csv")).unwrap();
    let files = list(w).into_keys().collect();
    let dirs = vec![w.join("F"), w.join("calibration"), w.to_path_buf()];
    Workspace { dir, files, dirs }
}

fn pick<'a, T>(rng: &mut Rng, xs: &'a [T]) -> &'a T {
    &xs[(rng.next_u64() % xs.len() as u64) as usize]
}

fn show(p: &Path) -> String {
    p.display().to_string()
}

/// One value for a flag of `kind`.
fn value(rng: &mut Rng, kind: &str, ws: &Workspace) -> Option<String> {
    let w = ws.dir.path();
    let v = match kind {
        "b" => return None,
        "f" => match rng.next_u64() % 8 {
            0 => show(&w.join("missing.csv")),
            1 => "/dev/null".into(),
            2 => show(pick::<PathBuf>(rng, &ws.dirs)),
            _ => show(pick::<PathBuf>(rng, &ws.files)),
        },
        "o" => match rng.next_u64() % 8 {
            0 | 1 => show(pick::<PathBuf>(rng, &ws.files)),
            2 => "/dev/null".into(),
            3 => show(pick::<PathBuf>(rng, &ws.dirs)),
            4 => show(&w.join("F/../out.csv")),
            _ => show(&w.join("out.csv")),
        },
        "d" => match rng.next_u64() % 5 {
            0 => show(&w.join("missing")),
            1 => show(pick::<PathBuf>(rng, &ws.files)),
            _ => show(pick::<PathBuf>(rng, &ws.dirs)),
        },
        "D" => match rng.next_u64() % 5 {
            0 => show(pick::<PathBuf>(rng, &ws.dirs)),
            1 => show(pick::<PathBuf>(rng, &ws.files)),
            _ => show(&w.join("outdir")),
        },
        "n" => pick(rng, NUMBERS).to_string(),
        "i" => pick(rng, INTEGERS).to_string(),
        "k" => pick(rng, COUNTS).to_string(),
        "r" => pick(rng, REGIONS).to_string(),
        "a" => pick(rng, ANCHORS).to_string(),
        "p" => pick(rng, PAIRS).to_string(),
        "s" => pick(rng, TEXTS).to_string(),
        e if e.starts_with("e=") => {
            let mut choices: Vec<&str> = e[2..].split('|').collect();
            choices.push("bogus");
            pick(rng, &choices).to_string()
        }
        other => panic!("unknown kind {other}"),
    };
    Some(v)
}

/// One random command line, and the workspace files it reads: those given
/// to input flags and the files of input folders (the defaults are built
/// in: no file).
fn argv(rng: &mut Rng, ws: &Workspace) -> (Vec<String>, Vec<PathBuf>) {
    let w = ws.dir.path();
    let (cmd, spec) = pick(rng, COMMANDS);
    let mut args = vec![cmd.to_string()];
    let mut reads = Vec::new();
    let mut given = Vec::new();
    for item in spec.split_whitespace() {
        let (flag, kind) = item.split_once(':').unwrap();
        let flag = flag.trim_start_matches('!');
        let (kind, good) = match kind.split_once('=') {
            Some((k, g)) if !k.starts_with('e') => (k, Some(g)),
            _ => (kind, None),
        };
        let keep = if item.starts_with('!') { 0.95 } else { 0.3 };
        if rng.uniform() >= keep {
            continue;
        }
        args.push(flag.to_string());
        given.push(flag);
        let v = match good {
            Some(g) if rng.uniform() < GOOD_SHARE => Some(match kind {
                "f" | "d" => show(&w.join(g)),
                _ => g.to_string(),
            }),
            _ => value(rng, kind, ws),
        };
        if let Some(v) = v {
            match kind {
                "f" => reads.push(PathBuf::from(&v)),
                "d" => reads.extend(files_in(Path::new(&v))),
                _ => {}
            }
            args.push(v);
        }
    }
    if *cmd == "fit" {
        // A hanging fit is bounded but slow (the default four starts of
        // three parameters take 10-25 s on a loaded 2-core machine), so the
        // random runs fit one parameter from one start unless drawn.
        for (flag, v) in [("--starts", "1"), ("--free", "rc")] {
            if !given.contains(&flag) {
                args.push(flag.into());
                args.push(v.into());
            }
        }
    }
    // The default vortices and vortex folders are built in: no file read.
    // A batch names its experiments and cases.
    if args.iter().any(|a| a.ends_with("tests.toml")) {
        for f in ["test1.csv", "test1.toml", "test2.csv", "test2.toml"] {
            reads.push(w.join(f));
        }
    }
    // A link read is its target read.
    let links: Vec<PathBuf> = reads
        .iter()
        .filter_map(|p| fs::canonicalize(p).ok())
        .collect();
    reads.extend(links);
    (args, reads)
}

/// The files directly in `dir` (none if it is no folder).
fn files_in(dir: &Path) -> Vec<PathBuf> {
    fs::read_dir(dir)
        .map(|it| {
            it.flatten()
                .map(|e| e.path())
                .filter(|p| p.is_file())
                .collect()
        })
        .unwrap_or_default()
}

/// Put the workspace back as it was: new paths removed, changed files
/// (outputs the run was allowed to write) restored.
fn restore(w: &Path, before: &BTreeMap<PathBuf, Vec<u8>>) {
    remove_new(w, before);
    let now = list(w);
    for (p, bytes) in before {
        if now.get(p) != Some(bytes)
            && !fs::symlink_metadata(p).is_ok_and(|m| m.file_type().is_symlink())
        {
            if let Some(d) = p.parent() {
                let _ = fs::create_dir_all(d);
            }
            fs::write(p, bytes).unwrap();
        }
    }
}

/// Remove everything the run added, so the next run sees the same inputs.
fn remove_new(w: &Path, before: &BTreeMap<PathBuf, Vec<u8>>) {
    for p in list(w).keys().filter(|p| !before.contains_key(*p)) {
        let _ = fs::remove_file(p);
    }
    let mut stack = vec![w.to_path_buf()];
    let mut dirs = Vec::new();
    while let Some(d) = stack.pop() {
        for e in fs::read_dir(&d).unwrap().flatten() {
            if e.file_type().is_ok_and(|t| t.is_dir()) {
                stack.push(e.path());
                dirs.push(e.path());
            }
        }
    }
    for d in dirs.iter().rev() {
        if !before.keys().any(|k| k.starts_with(d)) {
            let _ = fs::remove_dir_all(d);
        }
    }
}

#[test]
fn random_argument_vectors_never_panic_change_an_input_or_run_unbounded() {
    let runs = std::env::var("DEBRISTRACK_FUZZ_RUNS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(DEFAULT_RUNS);
    let seed = std::env::var("DEBRISTRACK_FUZZ_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(10);
    let mut rng = Rng::seed_from(seed);
    let ws = workspace();
    let w = fs::canonicalize(ws.dir.path()).unwrap();
    let before = list(&w);
    let mut codes = BTreeMap::new();
    for _ in 0..runs {
        let (args, reads) = argv(&mut rng, &ws);
        let mut child = Command::new(env!("CARGO_BIN_EXE_debristrack"))
            .current_dir(&w)
            .args(&args)
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let start = Instant::now();
        let status = loop {
            if let Some(s) = child.try_wait().unwrap() {
                break Some(s);
            }
            if start.elapsed() > RUN_LIMIT {
                let _ = child.kill();
                let _ = child.wait();
                break None;
            }
            std::thread::sleep(Duration::from_millis(5));
        };
        let mut err = String::new();
        if let Some(mut e) = child.stderr.take() {
            use std::io::Read;
            let _ = e.read_to_string(&mut err);
        }
        let status = status.unwrap_or_else(|| panic!("{args:?} ran over {RUN_LIMIT:?}"));
        let code = status.code();
        assert!(
            code.is_some(),
            "{args:?} died by a signal: {status:?}\n{err}"
        );
        assert!(
            !matches!(code, Some(101 | 134)) && !err.contains("panicked"),
            "{args:?} panicked: {err}"
        );
        assert!(matches!(code, Some(0..=2)), "{args:?} exit {code:?}: {err}");
        let after = list(&w);
        for p in &reads {
            let p = fs::canonicalize(p).unwrap_or_else(|_| p.clone());
            let Some(b) = before.get(&p) else {
                continue; // not a workspace file (/dev/null, a missing path)
            };
            assert!(
                after.get(&p) == Some(b),
                "{args:?} changed or removed the input {}\n{}",
                p.display(),
                text(err.as_bytes())
            );
        }
        let parts: Vec<_> = after
            .keys()
            .filter(|p| p.to_string_lossy().ends_with(".part"))
            .collect();
        assert!(parts.is_empty(), "{args:?} left {parts:?}");
        *codes.entry(code.unwrap_or(-1)).or_insert(0usize) += 1;
        restore(&w, &before);
        assert!(fs::metadata("/dev/null").is_ok_and(|m| !m.is_file()));
    }
    // The pools must reach both success and refusal, or the test is blind.
    assert!(codes.get(&0).is_some_and(|n| *n > 0), "{codes:?}");
    assert!(codes.get(&2).is_some_and(|n| *n > 0), "{codes:?}");
    eprintln!("random argv: {runs} runs, exit codes {codes:?}");
}
