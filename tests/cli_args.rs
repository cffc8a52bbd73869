//! Flag values checked by clap as a user meets them: lengths, masses,
//! anchors and regions with their units, bad ones refused with the flag's
//! name (exit code 2), and `hang`'s help worded for its single case.

mod common;

use common::{expect_2, run, run_in, text};

/// Run in a temporary folder (the samples are given by absolute path) and
/// expect clap's refusal of `value` for `flag`.
fn expect_invalid(args: &[&str], value: &str, flag: &str) {
    let dir = tempfile::tempdir().unwrap();
    let o = run_in(dir.path(), args);
    let e = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
    let want = format!("error: invalid value '{value}' for '{flag} <");
    assert!(e.starts_with(&want), "{want:?} not at the start of: {e}");
    assert!(!e.contains("panicked"), "{e}");
    assert!(o.stdout.is_empty());
}

#[test]
fn bad_lengths_and_masses_are_clap_errors_naming_the_flag() {
    let sphere = ["--object", "sphere", "--r0", "305mm", "--h0", "279.5mm"];
    let simulate = [&["simulate"][..], &sphere].concat();
    expect_invalid(
        &[&simulate[..], &["--diameter", "25.4xx", "--mass", "0.19g"]].concat(),
        "25.4xx",
        "--diameter",
    );
    expect_invalid(
        &[
            &simulate[..],
            &["--diameter", "25.4mm", "--mass", "0.19gram"],
        ]
        .concat(),
        "0.19gram",
        "--mass",
    );
    expect_invalid(
        &[
            "compare",
            "--experiment",
            "e.csv",
            "--case",
            "c.toml",
            "--r0",
            "3o5mm",
        ],
        "3o5mm",
        "--r0",
    );
    let hang = [
        "hang",
        "--object",
        "sphere",
        "--diameter",
        "25.4mm",
        "--mass",
        "0.26g",
        "--swirl",
        "0.08",
        "--vmax",
        "2.04",
    ];
    expect_invalid(
        &[
            &hang[..],
            &["--string-length", "889 furlongs", "--drop", "749mm"],
        ]
        .concat(),
        "889 furlongs",
        "--string-length",
    );
    expect_invalid(
        &[&hang[..], &["--suspension-height", "high"]].concat(),
        "high",
        "--suspension-height",
    );
    expect_invalid(
        &[
            "validate-stereo",
            "--track",
            "t.csv",
            "--measured-height",
            "965mx",
            "--measured-radius",
            "363mm",
        ],
        "965mx",
        "--measured-height",
    );
    expect_invalid(
        &[
            "swirl",
            "--core-radius",
            "0.3q",
            "--vmax",
            "9.7",
            "--flow-rate",
            "11.5",
        ],
        "0.3q",
        "--core-radius",
    );
}

#[test]
fn bad_anchors_and_regions_are_clap_errors_naming_the_flag() {
    let grid = common::root().join("samples/rendered/grid1.png");
    let grid = grid.to_str().unwrap();
    expect_invalid(
        &["detect-grid", "--image", grid, "--anchor", "480,270"],
        "480,270",
        "--anchor",
    );
    expect_invalid(
        &[
            "detect-grid",
            "--image",
            grid,
            "--anchor",
            "480,270=0.7xx,0.381",
        ],
        "480,270=0.7xx,0.381",
        "--anchor",
    );
    expect_invalid(
        &[
            "detect-grid",
            "--image",
            grid,
            "--anchor",
            "480,270=0.762,0.381",
            "--spacing",
            "5in",
        ],
        "5in",
        "--spacing",
    );
    expect_invalid(
        &["detect-object", "--frames", ".", "--roi", "1,2,0,4"],
        "1,2,0,4",
        "--roi",
    );
    expect_invalid(
        &["detect-object", "--frames", ".", "--exclude", "1,2,x,4"],
        "1,2,x,4",
        "--exclude",
    );
    expect_invalid(
        &["detect-sync", "--frames", ".", "--roi", "1,2,3,4.5"],
        "1,2,3,4.5",
        "--roi",
    );
}

#[test]
fn detect_grid_lengths_may_carry_units() {
    let grid = "samples/rendered/grid1.png";
    let metres = run(&[
        "detect-grid",
        "--image",
        grid,
        "--spacing",
        "0.127",
        "--anchor",
        "480,270=0.762,0.381",
    ]);
    assert!(metres.status.success(), "{}", text(&metres.stderr));
    assert!(text(&metres.stdout).starts_with("d_m,h_m,u_px,v_px\n"));
    for (spacing, anchor) in [
        ("127mm", "480,270=762mm,381mm"),
        ("12.7cm", "480,270=0.762,38.1cm"),
        ("0.127m", "480,270=0.762m,0.381"),
    ] {
        let o = run(&[
            "detect-grid",
            "--image",
            grid,
            "--spacing",
            spacing,
            "--anchor",
            anchor,
        ]);
        assert!(
            o.status.success(),
            "{spacing} {anchor}: {}",
            text(&o.stderr)
        );
        assert_eq!(o.stdout, metres.stdout, "{spacing} {anchor}");
    }
    // A bare number is metres, as the help says; zero is still refused.
    expect_2(
        &[
            "detect-grid",
            "--image",
            grid,
            "--spacing",
            "0mm",
            "--anchor",
            "480,270=0,0",
        ],
        "--spacing must be a positive length",
    );
}

#[test]
fn hang_words_the_shared_object_flags_for_its_single_case() {
    let o = run(&["hang", "--help"]);
    assert!(o.status.success());
    let help = text(&o.stdout);
    let at = |s: &str| {
        help.find(s)
            .unwrap_or_else(|| panic!("{s:?} not in: {help}"))
    };
    let order = [
        "Single case: object shape",
        "Single case: diameter (e.g. 25.4mm)",
        "Single case: length, cylinders (e.g. 133.4mm)",
        "Single case: mass (e.g. 0.26g)",
        "Single case: string length l",
    ];
    for w in order.windows(2) {
        assert!(at(w[0]) < at(w[1]), "{w:?} out of order: {help}");
    }
    let o = run(&["simulate", "--help"]);
    let help = text(&o.stdout);
    let d = help.find("Diameter (e.g. 25.4mm)").unwrap();
    let m = help.find("Mass (e.g. 0.19g)").unwrap();
    let l = help.find("Length, cylinders only (e.g. 38.1mm)").unwrap();
    assert!(d < m && m < l, "{help}");
}

/// Issue 22's anchor sanity: an anchor pixel more than half a spacing from
/// every dot is refused naming the nearest dot's pixel; a good one names
/// the dot it anchored.
#[test]
fn detect_grid_refuses_an_anchor_far_from_every_dot() {
    let grid = "samples/rendered/grid1.png";
    let base = ["detect-grid", "--image", grid, "--spacing", "0.127"];
    let o = run(&[&base[..], &["--anchor", "5,5=0,0"]].concat());
    let e = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("grid1.png") && e.contains("nearest placed dot, at (22.9, 14.3) px"),
        "{e}"
    );
    assert!(o.stdout.is_empty());
    let o = run(&[&base[..], &["--anchor", "480,270=0.762,0.381"]].concat());
    let e = text(&o.stderr);
    assert!(o.status.success(), "{e}");
    assert!(
        e.contains("anchored the dot at (484.4, 269.4) px") && e.contains("(0.762, 0.381) m"),
        "{e}"
    );
}
