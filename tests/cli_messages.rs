//! Argument parsing and the wording of messages (issue 10: D10, D13, D15 and
//! the "also seen" items), each run on the real binary in a temporary
//! folder: the exit code, the message's key words, the inputs byte-identical
//! afterwards and no stray outputs.

mod common;
mod scratch;

use common::{root, text};
use scratch::Scratch;
use std::fs;
use std::path::Path;
use std::process::Command;

/// `simulate` of Test 1 for a few steps, with `extra` flags.
fn simulate_args<'a>(s: &'a Scratch, extra: &[&'a str]) -> Vec<String> {
    let mut a: Vec<String> = [
        "simulate",
        "--case",
        &s.path("test1.toml"),
        "--t-max",
        "0.02",
    ]
    .iter()
    .map(|x| x.to_string())
    .collect();
    a.extend(extra.iter().map(|x| x.to_string()));
    a
}

fn strs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

#[test]
fn turbulence_flags_take_the_documented_in_out_form() {
    let s = Scratch::with(&["samples/thesis/test1.toml"]);
    for good in [
        &["--turbulence", "0.2,0.1"][..],
        &["--turbulence-time", "0.03,0.06"],
        &["--turbulence", "0.2,0.1", "--turbulence-time", "0.03,0.06"],
    ] {
        let o = s.run(&strs(&simulate_args(&s, good)));
        assert_eq!(o.status.code(), Some(0), "{good:?}: {}", text(&o.stderr));
        let e = text(&o.stderr);
        assert!(e.contains("turbulence"), "{e}");
    }
    let o = s.run(&strs(&simulate_args(&s, &["--turbulence", "0.25,0.15"])));
    assert!(
        text(&o.stdout).contains("intensity 0.25 inside rc / 0.15 outside")
            || text(&o.stderr).contains("intensity 0.25 inside rc / 0.15 outside"),
        "{}",
        text(&o.stderr)
    );
    for bad in [
        &["--turbulence", "0.2"][..],
        &["--turbulence", "0.2,0.1,0.3"],
        &["--turbulence", "0.2,x"],
        &["--turbulence", "0.2,inf"],
        &["--turbulence-time", "0.03"],
    ] {
        s.expect(
            &strs(&simulate_args(&s, bad)),
            2,
            &["IN,OUT", "e.g. 0.2,0.1"],
        );
    }
    // A second value is no longer swallowed and silently dropped.
    for bad in [
        &["--turbulence", "0.2,0.1", "0.9,0.9"][..],
        &["--turbulence", "0.2", "0.1"],
    ] {
        s.expect(&strs(&simulate_args(&s, bad)), 2, &["unexpected argument"]);
    }
}

/// The hanging sample's track flags, with the files of `s` (`g1`, `g2`
/// name its grid files for cameras 1 and 2).
fn track_args(s: &Scratch, g1: &str, g2: &str, log1: &str) -> Vec<String> {
    let [rig, g1, g2, log1, log2] = ["rig.toml", g1, g2, log1, "log2.csv"].map(|f| s.path(f));
    let files = common::TrackFiles {
        rig: &rig,
        grids: [&g1, &g2],
        logs: [&log1, &log2],
    };
    common::track_command(&files, ["17", "42"])
}

/// The hanging sample's files.
const HANGING: [&str; 5] = [
    "samples/hanging/rig.toml",
    "samples/hanging/grid1.csv",
    "samples/hanging/grid2.csv",
    "samples/hanging/log1.csv",
    "samples/hanging/log2.csv",
];

/// `text` with line `line` (1-based) replaced by `with`.
fn replace_line(text: &str, line: usize, with: &str) -> String {
    text.lines()
        .enumerate()
        .map(|(i, l)| if i + 1 == line { with } else { l })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

#[test]
fn a_bom_before_a_csv_header_is_accepted_and_never_printed() {
    let s = Scratch::with(&HANGING);
    let grid = fs::read(root().join("samples/hanging/grid1.csv")).unwrap();
    s.write("bom1.csv", [&b"\xef\xbb\xbf"[..], &grid].concat());
    let o = s.run(&[&["calibrate", "--grid"][..], &[&s.path("bom1.csv")]].concat());
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(text(&o.stdout).contains("| 770 |"), "{}", text(&o.stdout));
    // A BOM before a wrong header: the message shows the header, not the BOM.
    let body = String::from_utf8(grid).unwrap().replacen("d_m", "x_m", 1);
    s.write("bom2.csv", format!("\u{feff}{body}"));
    let e = s.expect(
        &["calibrate", "--grid", &s.path("bom2.csv")],
        2,
        &["bom2.csv:1", "x_m"],
    );
    assert!(!e.contains('\u{feff}'), "{e:?}");
}

#[test]
fn case_file_value_errors_name_the_file_line_and_table() {
    let s = Scratch::with(&["samples/thesis/test1.toml"]);
    let case = fs::read_to_string(root().join("samples/thesis/test1.toml")).unwrap();
    let mass_line = case.lines().position(|l| l.starts_with("mass")).unwrap() + 1;
    let d_line = case
        .lines()
        .position(|l| l.starts_with("diameter"))
        .unwrap()
        + 1;
    s.write(
        "neg.toml",
        replace_line(&case, mass_line, "mass = \"-0.19g\""),
    );
    s.write("type.toml", replace_line(&case, d_line, "diameter = true"));
    s.write("huge.toml", replace_line(&case, mass_line, "mass = -1e300"));
    let at = |f: &str, l: usize| format!("{f}:{l}:");
    s.expect(
        &["simulate", "--case", &s.path("neg.toml")],
        2,
        &[&at("neg.toml", mass_line), "[object]", "mass = -1.9e-4"],
    );
    s.expect(
        &["simulate", "--case", &s.path("type.toml")],
        2,
        &[
            &at("type.toml", d_line),
            "boolean `true`",
            "a number in SI units",
            "\"25.4mm\"",
        ],
    );
    // Huge values are shown in exponent form, not with 300 digits.
    let e = s.expect(
        &["simulate", "--case", &s.path("huge.toml")],
        2,
        &[&at("huge.toml", mass_line), "mass = -1e300"],
    );
    assert!(!e.contains("0000000000"), "{e}");
}

#[test]
fn hang_table_and_vortex_folder_errors_name_their_file() {
    let s = Scratch::with(&[
        "samples/thesis/hang-spheres.csv",
        "calibration/vortex-vane1.toml",
    ]);
    let table = fs::read_to_string(root().join("samples/thesis/hang-spheres.csv")).unwrap();
    let header = table
        .lines()
        .position(|l| l.starts_with("diameter_mm"))
        .unwrap()
        + 1;
    // A row with no equilibrium (Vmax far out of any range) names file:line.
    let rows: String = table.lines().take(header).collect::<Vec<_>>().join("\n");
    let bad = format!("{rows}\n25.4,0.26,0.08,1e200,749,889,478,460,3.80\n");
    s.write("bad-row.csv", &bad);
    s.expect(
        &["hang", "--table", &s.path("bad-row.csv")],
        2,
        &[&format!("bad-row.csv:{}", header + 1)],
    );
    // A broken vortex file in the folder is an error naming it, even when
    // another file matches the swirl ratio first.
    s.write(
        "v/vortex-vane1.toml",
        fs::read(s.path("vortex-vane1.toml")).unwrap(),
    );
    s.write("v/vortex-zz.toml", "this is [ broken\n");
    let single = [
        "hang",
        "--object",
        "sphere",
        "--diameter",
        "25.4mm",
        "--mass",
        "0.26g",
        "--string-length",
        "889mm",
        "--drop",
        "749mm",
        "--swirl",
        "0.08",
        "--vmax",
        "2.04",
    ];
    let dir = s.path("v");
    s.expect(
        &[&single[..], &["--vortex-dir", &dir]].concat(),
        2,
        &["vortex-zz.toml:1:"],
    );
    // A file without swirl_ratio is listed when no file matches.
    let vane1 = fs::read_to_string(s.path("vortex-vane1.toml")).unwrap();
    let no_swirl: String = vane1
        .lines()
        .filter(|l| !l.starts_with("swirl_ratio"))
        .map(|l| format!("{l}\n"))
        .collect();
    s.write("v/vortex-zz.toml", no_swirl);
    let mut other = single.to_vec();
    other[12] = "0.5";
    s.expect(
        &[&other[..], &["--vortex-dir", &dir]].concat(),
        2,
        &[
            "swirl ratio 0.5",
            "vortex-zz.toml (no swirl_ratio)",
            "vortex-vane1.toml (0.08)",
        ],
    );
}

#[test]
fn batch_unknown_key_is_named_on_the_first_line() {
    let s = Scratch::with(&[
        "samples/thesis/tests.toml",
        "samples/thesis/test1.csv",
        "samples/thesis/test1.toml",
    ]);
    let batch = fs::read_to_string(s.path("tests.toml")).unwrap();
    let case_line = batch.lines().position(|l| l.starts_with("case")).unwrap() + 1;
    s.write(
        "typo.toml",
        replace_line(&batch, case_line, "caze = \"test1.toml\""),
    );
    let out = s.path("out");
    let e = s.expect(
        &["report", "--batch", &s.path("typo.toml"), "--out", &out],
        2,
        &[],
    );
    let first = e.lines().next().unwrap_or("");
    for n in [
        &format!("typo.toml:{case_line}:1"),
        "unknown field `caze`",
        "`case`",
    ] {
        assert!(first.contains(n), "{n:?} not on the first line of: {e}");
    }
    assert!(!Path::new(&out).exists());
}

#[test]
fn a_huge_grid_coordinate_is_out_of_range_not_collinear() {
    let s = Scratch::with(&HANGING);
    let grid = fs::read_to_string(s.path("grid1.csv")).unwrap();
    let row: Vec<&str> = grid.lines().nth(2).unwrap().split(',').collect();
    let huge = format!("{},{},1e308,{}", row[0], row[1], row[3]);
    s.write("huge.csv", replace_line(&grid, 3, &huge));
    let e = s.expect(
        &["calibrate", "--grid", &s.path("huge.csv")],
        2,
        &["huge.csv:3:3", "u_px", "1e308 px is out of range", "1e6 px"],
    );
    assert!(!e.contains("collinear"), "{e}");
    // The same bound holds in pixel logs.
    let log = fs::read_to_string(s.path("log1.csv")).unwrap();
    let frame = log.lines().nth(1).unwrap().split(',').next().unwrap();
    s.write(
        "huge-log.csv",
        replace_line(&log, 2, &format!("{frame},-2e9,300,0.3")),
    );
    s.expect(
        &strs(
            &[
                track_args(&s, "grid1.csv", "grid2.csv", "huge-log.csv"),
                vec!["-o".into(), s.path("t.csv")],
            ]
            .concat(),
        ),
        2,
        &["huge-log.csv:2:2", "-2e9 px is out of range"],
    );
}

/// A folder of four rendered frames plus `extra` (name, source frame).
fn frames_with(s: &Scratch, extra: &[(&str, &str)]) -> String {
    for n in 12..16 {
        let name = format!("frame_{n:05}.png");
        s.write(
            &format!("f/{name}"),
            fs::read(root().join("samples/rendered/frames1").join(&name)).unwrap(),
        );
    }
    for (name, from) in extra {
        s.write(
            &format!("f/{name}"),
            fs::read(root().join("samples/rendered/frames1").join(from)).unwrap(),
        );
    }
    s.path("f")
}

#[test]
fn a_frame_number_beyond_i64_is_too_large_not_missing() {
    let s = Scratch::with(&[]);
    let big = "frame_99999999999999999999999.png";
    let dir = frames_with(&s, &[(big, "frame_00016.png")]);
    for cmd in [
        &["detect-object", "--frames", &dir][..],
        &["detect-sync", "--frames", &dir, "--roi", "8,8,12,12"],
    ] {
        let e = s.expect(
            cmd,
            2,
            &[big, "frame number 99999999999999999999999 is too large"],
        );
        assert!(!e.contains("no frame number"), "{e}");
    }
    // Leading zeros, however many, are fine.
    let s = Scratch::with(&[]);
    let dir = frames_with(
        &s,
        &[("frame_000000000000000000000000016.png", "frame_00016.png")],
    );
    s.expect(&["detect-object", "--frames", &dir], 0, &["5 frames"]);
}

#[test]
fn detect_object_states_the_real_background_frame_count() {
    let s = Scratch::with(&[]);
    s.write(
        "one/frame_00020.png",
        fs::read(root().join("samples/rendered/frames1/frame_00020.png")).unwrap(),
    );
    let e = s.expect(
        &["detect-object", "--frames", &s.path("one")],
        0,
        &["background median of 1 frame\n", "warning", "--background"],
    );
    assert!(!e.contains("median of 15"), "{e}");
    let dir = frames_with(&s, &[]);
    s.expect(
        &["detect-object", "--frames", &dir],
        0,
        &["median of 4 frames"],
    );
}

#[test]
fn detect_grid_spacing_takes_units() {
    let s = Scratch::with(&[]);
    let grid = "samples/rendered/grid1.png";
    let o = s.run(&[
        "detect-grid",
        "--image",
        grid,
        "--spacing",
        "127mm",
        "--anchor",
        "480,270=0.762,0.381",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(text(&o.stdout).starts_with("d_m,h_m,u_px,v_px\n"));
    s.expect(
        &[
            "detect-grid",
            "--image",
            grid,
            "--spacing",
            "127 furlongs",
            "--anchor",
            "480,270=0.762,0.381",
        ],
        2,
        &["invalid value '127 furlongs' for '--spacing"],
    );
    let help = text(&s.run(&["detect-grid", "--help"]).stdout);
    assert!(help.contains("e.g. 127mm"), "{help}");
}

#[test]
fn track_on_stdout_says_printed_rows_are_incomplete_after_an_error() {
    let s = Scratch::with(&HANGING);
    let log = fs::read_to_string(s.path("log1.csv")).unwrap();
    let frame = log.lines().nth(49).unwrap().split(',').next().unwrap();
    s.write(
        "late.csv",
        replace_line(&log, 50, &format!("{frame},abc,300,0.3")),
    );
    let args = track_args(&s, "grid1.csv", "grid2.csv", "late.csv");
    let o = s.run(&strs(&args));
    let e = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(!o.stdout.is_empty(), "rows stream before the fault");
    for n in ["late.csv:50:2", "incomplete track", "use -o"] {
        assert!(e.contains(n), "{n:?} not in: {e}");
    }
    // With -o nothing is written, and the message does not talk of stdout.
    let out = s.path("t.csv");
    let e = s.expect(
        &strs(&[args, vec!["-o".into(), out.clone()]].concat()),
        2,
        &["late.csv:50:2"],
    );
    assert!(!e.contains("incomplete"), "{e}");
    let help = text(&s.run(&["track", "--help"]).stdout);
    assert!(help.contains("incomplete track"), "{help}");
}

#[test]
fn track_warns_when_the_ray_miss_is_far_above_the_grid_residual() {
    let s = Scratch::with(&HANGING);
    let out = s.path("t.csv");
    let good = [
        track_args(&s, "grid1.csv", "grid2.csv", "log1.csv"),
        vec!["-o".into(), out.clone()],
    ]
    .concat();
    let o = Command::new(env!("CARGO_BIN_EXE_debristrack"))
        .args(&good)
        .output()
        .unwrap();
    let e = text(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{e}");
    assert!(
        e.contains("  ray miss: mean") && e.contains(" x grid residual ") && e.contains("))  ok"),
        "{e}"
    );
    assert!(!e.contains("warning"), "{e}");
    fs::remove_file(&out).unwrap();
    // Swapped grids: still written, but warned about.
    let swapped = [
        track_args(&s, "grid2.csv", "grid1.csv", "log1.csv"),
        vec!["-o".into(), out.clone()],
    ]
    .concat();
    let o = Command::new(env!("CARGO_BIN_EXE_debristrack"))
        .args(&swapped)
        .output()
        .unwrap();
    let e = text(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{e}");
    assert!(e.contains(" mm))  check"), "{e}");
    for n in [
        "warning: the mean ray miss",
        "far above the grid residual",
        "swapped",
    ] {
        assert!(e.contains(n), "{n:?} not in: {e}");
    }
    assert!(Path::new(&out).exists());
}
