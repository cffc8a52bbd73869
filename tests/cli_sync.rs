//! Sub-frame synchronisation through the real binary: the acceptance ratios
//! of `bench sync` (accuracy, not timing), fractional `--sync2` with the
//! `pairing` column, `--refine-sync` and its refusals, and `detect-sync`'s
//! fractional frame and `--exposure`.

mod common;
mod scratch;

use common::{expect_2, run, text};
use scratch::Scratch;

/// The number after `label` in `out`, up to the next space.
fn figure(out: &str, label: &str) -> f64 {
    let at = out
        .find(label)
        .unwrap_or_else(|| panic!("{label:?} not in {out}"))
        + label.len();
    out[at..]
        .trim_start()
        .split(|c: char| c.is_whitespace() || "x,;)".contains(c))
        .next()
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no number after {label:?} in {out}"))
}

#[test]
fn bench_sync_meets_the_acceptance_ratios() {
    let o = run(&["bench", "sync", "--seeds", "4"]);
    let out = text(&o.stdout);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let whole = figure(&out, "whole-frame syncs (17, 42):");
    let genlocked = figure(&out, "genlocked (no offset):");
    let fractional = figure(&out, "true fractional sync2:");
    let refined = figure(&out, "from the whole-frame syncs:");
    let detect = figure(&out, "error max");
    assert!(whole > 10.0 * genlocked, "{out}");
    assert!(fractional <= 1.2 * genlocked, "{out}");
    // The spiral's 12 frames do not hold the information for 1.2x (the
    // refined error is at the bound, see below; docs/design.md §13): 2x
    // here, 1.2x on the long hanging flight below.
    assert!(refined <= 2.0 * genlocked, "{out}");
    assert!(detect <= 0.05, "{out}");
    // The stated sigma neither understates the bound of its rows nor
    // leaves information unused.
    let sigma = figure(&out, "stated sigma RMS");
    let estimated = figure(&out, "estimated from the logs:");
    let bound = figure(&out, "information bound of its rows RMS");
    assert!((0.9 * bound..=1.1 * bound).contains(&sigma), "{out}");
    assert!((0.7 * bound..=1.4 * bound).contains(&estimated), "{out}");
    // The refined sync's uncertainty brings the stated sigmas to the
    // scatter in x (the axis the sync error moves most); without it they
    // understate it.
    // No estimator can reach 1.2x on these scenes: the idealised joint fit
    // of a smooth path and the offset to all four pixel coordinates
    // (true cameras) has a Cramer-Rao bound whose 3D error is above it,
    // and the refinement's stated sigma is within 15 % of that bound.
    let joint = figure(&out, "all four pixel coordinates of every frame): RMS");
    let at_bound = figure(&out, "by the bound either way:");
    assert!(at_bound > 1.2 * genlocked, "{out}");
    assert!(sigma <= 1.15 * joint && joint <= sigma, "{out}");
    let without = figure(&out, "pixel term only");
    let with = figure(&out, "with the refined sync's uncertainty");
    assert!(without > 1.3, "{out}");
    assert!((0.8..=1.25).contains(&with), "{out}");
}

#[test]
fn bench_sync_refines_to_the_genlocked_floor_on_a_long_flight() {
    let o = run(&["bench", "sync", "--path", "hanging", "--seeds", "4"]);
    let out = text(&o.stdout);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let genlocked = figure(&out, "genlocked (no offset):");
    let refined = figure(&out, "from the whole-frame syncs:");
    assert!(refined <= 1.2 * genlocked, "{out}");
}

#[test]
fn bench_sync_refines_within_the_acceptance_on_a_longer_spiral() {
    // Started at 0.5 m the fall is 16 frames in view, not 12: there the
    // refinement (and the joint-fit bound) is within 1.2x genlocked.
    let o = run(&["bench", "sync", "--h0", "500mm", "--seeds", "4"]);
    let out = text(&o.stdout);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(out.contains("spiral flight from h0 0.5 m,"), "{out}");
    let genlocked = figure(&out, "genlocked (no offset):");
    let refined = figure(&out, "from the whole-frame syncs:");
    let at_bound = figure(&out, "by the bound either way:");
    assert!(refined <= 1.2 * genlocked, "{out}");
    assert!(at_bound <= 1.2 * genlocked, "{out}");
    expect_2(
        &["bench", "sync", "--path", "hanging", "--h0", "1m"],
        "does not go with --path hanging",
    );
}

/// Synthesise a spiral scene with camera 2 `offset` frames early.
fn spiral(s: &Scratch, offset: &str) -> String {
    let dir = s.path("scene");
    let o = run(&[
        "synth",
        "--path",
        "spiral",
        "--noise-px",
        "0.2",
        "--camera2-offset-frames",
        offset,
        "--out",
        &dir,
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    dir
}

fn track_args(dir: &str, sync2: &str) -> Vec<String> {
    common::track_folder(std::path::Path::new(dir), ["17", sync2])
}

/// The `pairing` field of every row of a track CSV.
fn pairing_column(csv: &str) -> Vec<String> {
    let mut lines = csv.lines();
    let header = lines.next().unwrap_or("");
    let at = header.split(',').position(|h| h == "pairing").unwrap();
    lines
        .map(|l| l.split(',').nth(at).unwrap().to_string())
        .collect()
}

#[test]
fn fractional_sync_interpolates_and_refine_finds_the_offset() {
    let s = Scratch::new();
    let dir = spiral(&s, "0.37");
    let toml = std::fs::read_to_string(format!("{dir}/scene.toml")).unwrap();
    assert!(toml.contains("sync2_true = 42.37"), "{toml}");
    let args = track_args(&dir, "42.37");
    let o = run(&args.iter().map(String::as_str).collect::<Vec<_>>());
    let out = text(&o.stdout);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let header = out.lines().next().unwrap();
    assert!(header.contains(",gap_before,pairing,"), "{header}");
    let kinds = pairing_column(&out);
    assert!(
        kinds.iter().filter(|k| k.as_str() == "cubic").count() >= 8,
        "{kinds:?}"
    );
    assert!(
        kinds
            .iter()
            .all(|k| ["cubic", "quadratic"].contains(&k.as_str())),
        "{kinds:?}"
    );

    let mut args = track_args(&dir, "42");
    args.push("--refine-sync".into());
    let o = run(&args.iter().map(String::as_str).collect::<Vec<_>>());
    let e = text(&o.stderr);
    assert!(o.status.success(), "{e}");
    let sync2 = figure(&e, "refined sync2");
    let sigma = figure(&e, "±");
    assert!((sync2 - 42.37).abs() < 0.03, "{e}");
    assert!(sigma > 0.0 && sigma < 0.05, "{e}");
    assert!(e.contains("ray miss RMS"), "{e}");

    // With a pixel sigma, the refined sync's uncertainty widens the stated
    // sigmas (stated on stderr); --sync-sigma 0 takes the sync as exact.
    args.extend(["--pixel-sigma".into(), "0.2".into()]);
    let o = run(&args.iter().map(String::as_str).collect::<Vec<_>>());
    let e = text(&o.stderr);
    assert!(o.status.success(), "{e}");
    assert!(e.contains("sync2 sigma 0.0"), "{e}");
    let wide = sigma_radial_column(&text(&o.stdout));
    args.extend(["--sync-sigma".into(), "0".into()]);
    let o = run(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(
        text(&o.stderr).contains("sync2 sigma none"),
        "{}",
        text(&o.stderr)
    );
    let narrow = sigma_radial_column(&text(&o.stdout));
    assert_eq!(wide.len(), narrow.len());
    assert!(
        wide.iter().zip(&narrow).all(|(w, n)| w >= n),
        "{wide:?} {narrow:?}"
    );
    assert!(
        wide.iter().sum::<f64>() > 1.1 * narrow.iter().sum::<f64>(),
        "{wide:?} {narrow:?}"
    );
    let n = args.len();
    args[n - 1] = "-0.1".into();
    expect_2(
        &args.iter().map(String::as_str).collect::<Vec<_>>(),
        "sync-sigma -0.1 is out of range",
    );
}

/// The `sigma_radial_location_mm` field of every row of a track CSV.
fn sigma_radial_column(csv: &str) -> Vec<f64> {
    let mut lines = csv.lines();
    let header = lines.next().unwrap_or("");
    let at = header
        .split(',')
        .position(|h| h == "sigma_radial_location_mm")
        .unwrap();
    lines
        .map(|l| l.split(',').nth(at).unwrap().parse().unwrap())
        .collect()
}

#[test]
fn whole_frame_syncs_pair_exactly_and_refine_refuses_what_it_cannot_tell() {
    let s = Scratch::new();
    let dir = spiral(&s, "0");
    let args = track_args(&dir, "42");
    let o = run(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success());
    let kinds = pairing_column(&text(&o.stdout));
    assert!(
        !kinds.is_empty() && kinds.iter().all(|k| k == "exact"),
        "{kinds:?}"
    );
    // A still object: the miss does not depend on the offset.
    let still: String = std::iter::once("frame,u_px,v_px\n".to_string())
        .chain((0..40).map(|f| format!("{},900.5,400.25\n", f + 30)))
        .collect();
    let still2: String = std::iter::once("frame,u_px,v_px\n".to_string())
        .chain((0..40).map(|f| format!("{},1000.5,400.25\n", f + 55)))
        .collect();
    let (l1, l2) = (s.write("still1.csv", still), s.write("still2.csv", still2));
    let mut args = track_args(&dir, "42");
    args[8] = l1;
    args[10] = l2;
    args.push("--refine-sync".into());
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    s.expect(
        &a,
        2,
        &[
            "cannot refine sync2",
            "too slow",
            "px per frame (median; need",
        ],
    );
    // Too short: five frames.
    let short: String = std::fs::read_to_string(format!("{dir}/log1.csv"))
        .unwrap()
        .lines()
        .take(6)
        .map(|l| format!("{l}\n"))
        .collect();
    let mut args = track_args(&dir, "42");
    args[8] = s.write("short1.csv", short);
    args.push("--refine-sync".into());
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    s.expect(&a, 2, &["cannot refine sync2", "too short", "(need 6)"]);
    let mut args = track_args(&dir, "nan");
    args.push("-q".into());
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    s.expect(&a, 2, &["sync2", "out of range"]);
}

#[test]
fn detect_sync_prints_a_fractional_frame_and_checks_exposure() {
    let s = Scratch::new();
    let dir = s.path("r");
    let o = run(&[
        "synth",
        "--path",
        "spiral",
        "--camera2-offset-frames",
        "0.2",
        "--render",
        "--scale",
        "0.25",
        "--exposure",
        "0.5",
        "--out",
        &dir,
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    // Camera 2 switches off at 42.2: frame 42, exposed over [42, 42.5), is
    // lit for 0.4 of its exposure.
    let frames2 = format!("{dir}/frames2");
    let o = run(&[
        "detect-sync",
        "--frames",
        &frames2,
        "--roi",
        "4,4,6,6",
        "--exposure",
        "0.5",
    ]);
    let out = text(&o.stdout);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: f64 = out.split_whitespace().next().unwrap().parse().unwrap();
    assert!((v - 42.2).abs() <= 0.05, "{out}");
    assert!(text(&o.stderr).contains("exposure 0.5 of a frame assumed"));
    let frames1 = format!("{dir}/frames1");
    for bad in ["0", "1.5", "nan", "-0.2"] {
        let flag = format!("--exposure={bad}");
        expect_2(
            &[
                "detect-sync",
                "--frames",
                &frames1,
                "--roi",
                "4,4,6,6",
                &flag,
            ],
            "--exposure",
        );
    }
}
