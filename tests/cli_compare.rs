//! `compare` as a user runs it: the study's Tests 1 and 2, formats, the
//! ensemble band, and refusals of bad input (exit code 2).

mod common;

use std::fs;

use common::{expect_2, run, text};

#[test]
fn thesis_tests_print_three_columns_and_final_rows() {
    for t in ["test1", "test2"] {
        let exp = format!("samples/thesis/{t}.csv");
        let case = format!("samples/thesis/{t}.toml");
        let o = run(&[
            "compare",
            "--experiment",
            &exp,
            "--case",
            &case,
            "--format",
            "md",
        ]);
        assert!(o.status.success(), "{}", text(&o.stderr));
        let s = text(&o.stdout);
        for needle in [
            "experimental (m)",
            "thesis numerical (m)",
            // The shipped default carries a [posterior]: its median is the
            // numerical column, and the header says so.
            "debristrack predictive median (m)",
            "numerical: posterior predictive median of 200 draws",
            "| time (s), from the frames |",
            "| velocity (m/s), from the last two frames (simulated: over the same two frame times) |",
            "Mean |% diff|",
            "Models:",
            "integrator:",
        ] {
            assert!(s.contains(needle), "{needle} missing:\n{s}");
        }
    }
    let o = run(&[
        "compare",
        "--experiment",
        "samples/thesis/test1.csv",
        "--case",
        "samples/thesis/test1.toml",
        "--format",
        "csv",
    ]);
    let s = text(&o.stdout);
    let header = s.lines().next().unwrap();
    for c in [
        "time_s",
        "experimental_radial_location_m",
        "numerical_radial_location_m",
        "percent_difference",
        "thesis_numerical_radial_location_m",
    ] {
        assert!(header.split(',').any(|h| h == c), "{c}: {header}");
    }
    // Interpolated at the experimental times, not snapped to steps.
    let times: Vec<&str> = s
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(times[1], "0.035000");
    let o = run(&[
        "compare",
        "--experiment",
        "samples/thesis/test1.csv",
        "--case",
        "samples/thesis/test1.toml",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["final_time_s"]["numerical"].as_f64().unwrap() > 0.1);
    assert!(v["models"].as_array().unwrap().len() > 5);
}

#[test]
fn ensemble_band_and_coverage() {
    let o = run(&[
        "compare",
        "--experiment",
        "samples/thesis/test2.csv",
        "--case",
        "samples/thesis/test2.toml",
        "--ensemble",
        "300",
        "--seed",
        "3",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let cov = v["band_coverage"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&cov));
    let row = &v["rows"][3]["band_m"];
    let (lo, hi) = (row[0].as_f64().unwrap(), row[4].as_f64().unwrap());
    assert!(lo < hi, "{lo} {hi}");
}

#[test]
fn bad_experiments_exit_2() {
    let d = tempfile::tempdir().unwrap();
    let p = |n: &str| d.path().join(n).display().to_string();
    let sphere = [
        "--object",
        "sphere",
        "--diameter",
        "25.4mm",
        "--mass",
        "0.19g",
    ];
    fs::write(p("one.csv"), "time_s,radial_location_m\n0,0.4\n").unwrap();
    expect_2(
        &[
            &[
                "compare",
                "--experiment",
                &p("one.csv"),
                "--r0",
                "0.3",
                "--h0",
                "0.3",
            ],
            &sphere[..],
        ]
        .concat(),
        "at least 2",
    );
    fs::write(
        p("back.csv"),
        "time_s,radial_location_m\n0,0.4\n0.1,0.41\n0.1,0.42\n",
    )
    .unwrap();
    expect_2(
        &[
            &[
                "compare",
                "--experiment",
                &p("back.csv"),
                "--r0",
                "0.3",
                "--h0",
                "0.3",
            ],
            &sphere[..],
        ]
        .concat(),
        "back.csv:4",
    );
    fs::write(p("ok.csv"), "time_s,radial_location_m\n0,0.4\n0.1,0.41\n").unwrap();
    expect_2(
        &[&["compare", "--experiment", &p("ok.csv")], &sphere[..]].concat(),
        "--r0 and --h0",
    );
    expect_2(
        &[
            &[
                "compare",
                "--experiment",
                &p("ok.csv"),
                "--r0",
                "0.3",
                "--h0",
                "12.7mm",
            ],
            &sphere[..],
        ]
        .concat(),
        "never leaves the floor",
    );
    fs::write(p("odd.csv"), "time_s,speed_mps\n0,1\n1,2\n").unwrap();
    expect_2(
        &[
            &[
                "compare",
                "--experiment",
                &p("odd.csv"),
                "--r0",
                "0.3",
                "--h0",
                "0.3",
            ],
            &sphere[..],
        ]
        .concat(),
        "neither a track",
    );
}

#[test]
fn report_refuses_a_file_or_an_existing_report_without_force() {
    let d = tempfile::tempdir().unwrap();
    let file = d.path().join("file");
    fs::write(&file, "x").unwrap();
    let base = [
        "report",
        "--experiment",
        "samples/thesis/test1.csv",
        "--case",
        "samples/thesis/test1.toml",
        "--out",
    ];
    let f = file.display().to_string();
    expect_2(&[&base[..], &[f.as_str()]].concat(), "");
    let out = d.path().join("rep").display().to_string();
    let o = run(&[&base[..], &[out.as_str()]].concat());
    assert!(o.status.success(), "{}", text(&o.stderr));
    for f in ["index.html", "report.md", "summary.csv"] {
        assert!(d.path().join("rep").join(f).exists(), "{f}");
    }
    expect_2(&[&base[..], &[out.as_str()]].concat(), "--force");
    let o = run(&[&base[..], &[out.as_str(), "--force"]].concat());
    assert!(o.status.success(), "{}", text(&o.stderr));
    let o = run(&[
        "report",
        "--batch",
        "samples/thesis/tests.toml",
        "--out",
        &out,
        "--force",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let html = fs::read_to_string(d.path().join("rep/index.html")).unwrap();
    assert!(html.contains("Test 1") && html.contains("Test 2"));
    // Self-contained: nothing is loaded from anywhere (SVG namespaces aside).
    for needle in [" src=", "<link", "@import", "url(http"] {
        assert!(!html.contains(needle), "the page loads something: {needle}");
    }
}

#[test]
fn measured_finals_replace_the_last_frame() {
    let args = |extra: &[&str]| {
        let mut v = vec![
            "compare",
            "--experiment",
            "samples/thesis/test2.csv",
            "--case",
            "samples/thesis/test2.toml",
            "--format",
            "md",
        ];
        v.extend_from_slice(extra);
        run(&v)
    };
    let o = args(&["--final-time", "0.433", "--final-velocity", "4.839"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let s = text(&o.stdout);
    assert!(s.contains("| time (s), measured | 0.433 |"), "{s}");
    assert!(
        s.contains("| velocity (m/s), measured (simulated: impact speed) | 4.839 |"),
        "{s}"
    );
    assert!(s.contains("final time measured, 0.433 s"), "{s}");
    // Without them the figures are read off the frames (last frame 0.399 s).
    let s = text(&args(&[]).stdout);
    assert!(s.contains("| time (s), from the frames | 0.399 |"), "{s}");
    for bad in ["0", "-1", "nan", "x"] {
        let flag = format!("--final-time={bad}");
        let o = args(&[&flag]);
        assert_eq!(o.status.code(), Some(2), "{bad}: {}", text(&o.stderr));
        assert!(text(&o.stderr).contains("--final-time"), "{bad}");
    }
}

/// `track` on the bundled simulated flight (the study's Test 2 sphere) into
/// `out`, with `extra` flags.
fn track_simflight(out: &std::path::Path, extra: &[&str]) {
    let logs = ["samples/simflight/log1.csv", "samples/simflight/log2.csv"];
    track_simflight_logs(out, logs, extra);
}

/// `track` of the simflight sample with pixel logs `logs`, written to `out`.
fn track_simflight_logs(out: &std::path::Path, logs: [&str; 2], extra: &[&str]) {
    let s = "samples/simflight";
    let f = |n: &str| format!("{s}/{n}");
    let out = out.display().to_string();
    let (rig, g1, g2) = (f("rig.toml"), f("grid1.csv"), f("grid2.csv"));
    let mut args = vec![
        "track", "--rig", &rig, "--grid1", &g1, "--grid2", &g2, "--log1", logs[0], "--log2",
        logs[1], "--sync1", "17", "--sync2", "42", "--quiet", "-o", &out,
    ];
    args.extend_from_slice(extra);
    let o = run(&args);
    assert!(o.status.success(), "{}", text(&o.stderr));
}

/// The simflight sample's pixel logs without their `sigma_px` column, in
/// `dir`, as a tool that states no uncertainty writes them.
fn logs_without_sigma(dir: &std::path::Path) -> [String; 2] {
    ["log1.csv", "log2.csv"].map(|n| {
        let t = fs::read_to_string(format!("samples/simflight/{n}")).unwrap();
        let out: String = t
            .lines()
            .map(|l| l.split(',').take(3).collect::<Vec<_>>().join(",") + "\n")
            .collect();
        let p = dir.join(n);
        fs::write(&p, out).unwrap();
        p.display().to_string()
    })
}

/// The column `name` of a CSV as numbers (empty cells as NaN).
fn column(csv: &str, name: &str) -> Vec<f64> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let i = header
        .iter()
        .position(|h| *h == name)
        .unwrap_or_else(|| panic!("{name}: {header:?}"));
    lines
        .map(|l| l.split(',').nth(i).unwrap().parse().unwrap_or(f64::NAN))
        .collect()
}

#[test]
fn a_track_with_pixel_sigma_gets_sigmas_and_error_bars() {
    let d = tempfile::tempdir().unwrap();
    let with = d.path().join("sigma-track.csv");
    track_simflight(&with, &["--pixel-sigma", "0.3"]);
    let exp = with.display().to_string();
    let case = ["--case", "samples/thesis/test2.toml"];
    let cmp = |exp: &str, format: &str| {
        let o = run(&[
            &["compare", "--experiment", exp, "--format", format],
            &case[..],
        ]
        .concat());
        assert!(o.status.success(), "{}", text(&o.stderr));
        text(&o.stdout)
    };
    let csv = cmp(&exp, "csv");
    let sigma = column(&csv, "experimental_sigma_radial_location_m");
    assert!(sigma.iter().all(|s| *s > 0.0 && *s < 0.01), "{sigma:?}");
    // The flag is exactly |numerical - experimental| <= 2 sigma.
    let (e, n) = (
        column(&csv, "experimental_radial_location_m"),
        column(&csv, "numerical_radial_location_m"),
    );
    for (k, w) in column(&csv, "within_2_sigma").iter().enumerate() {
        let inside = (n[k] - e[k]).abs() <= 2.0 * sigma[k];
        assert_eq!(*w == 1.0, inside, "row {k}: {csv}");
    }
    let md = cmp(&exp, "md");
    for needle in [
        "experimental ± 1σ (m)",
        " ± 0.00",
        "within 2σ |",
        "rows with a measurement uncertainty",
        "measurement's uncertainty only",
    ] {
        assert!(md.contains(needle), "{needle} missing:\n{md}");
    }
    let v: serde_json::Value = serde_json::from_str(&cmp(&exp, "json")).unwrap();
    assert_eq!(v["rows_with_sigma"].as_u64(), Some(sigma.len() as u64));
    assert!(
        v["rows"][0]["experimental_sigma_radial_location_m"]
            .as_f64()
            .unwrap()
            > 0.0
    );
    // The report draws the bars (lines in their own colour) and says why.
    let out = d.path().join("rep").display().to_string();
    let o = run(&[&["report", "--experiment", &exp, "--out", &out], &case[..]].concat());
    assert!(o.status.success(), "{}", text(&o.stderr));
    let bar = "<line opacity=\"1\" stroke=\"#404040\"";
    let html = fs::read_to_string(d.path().join("rep/index.html")).unwrap();
    // Radial location and height: a bar per point; plan view: two.
    assert_eq!(html.matches(bar).count(), 3 * 4 * sigma.len(), "bars");
    assert!(
        html.contains("measurement ±2σ")
            && html.contains("propagated from the pixel sigma by `track`")
    );
    // With no pixel sigma (logs without sigma_px, no --pixel-sigma) the
    // sigma columns are empty: no bars, no columns.
    let without = d.path().join("track.csv");
    let [l1, l2] = logs_without_sigma(d.path());
    track_simflight_logs(&without, [&l1, &l2], &[]);
    let exp = without.display().to_string();
    let csv = cmp(&exp, "csv");
    assert!(!csv.contains("sigma"), "{csv}");
    let out = d.path().join("rep0").display().to_string();
    let o = run(&[&["report", "--experiment", &exp, "--out", &out], &case[..]].concat());
    assert!(o.status.success(), "{}", text(&o.stderr));
    let html = fs::read_to_string(d.path().join("rep0/index.html")).unwrap();
    assert_eq!(html.matches(bar).count(), 0);
    assert!(!html.contains("±2σ"));
    // A negative sigma is refused at its line.
    let text_with = fs::read_to_string(&with).unwrap();
    let mut lines: Vec<String> = text_with.lines().map(String::from).collect();
    lines[3] = format!("{},-0.5", lines[3].rsplit_once(',').unwrap().0);
    let bad = d.path().join("bad.csv");
    fs::write(&bad, lines.join("\n") + "\n").unwrap();
    let bad = bad.display().to_string();
    expect_2(
        &[&["compare", "--experiment", &bad], &case[..]].concat(),
        "bad.csv:4:",
    );
}
