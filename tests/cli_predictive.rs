//! `--predictive` and the in-sample/predicted labels as a user meets them:
//! vortex files with a `[posterior]` (and a `[provenance]` naming the data
//! they were fitted to) written in temp folders, flown by `compare`,
//! `report` and `simulate`; refusals exit 2 naming the flag.

mod common;

use std::fs;
use std::path::{Path, PathBuf};

use common::{expect_2, root, run, text};

const TEST1: &str = "samples/thesis/test1.csv";
const CASE1: &str = "samples/thesis/test1.toml";
const TEST2: &str = "samples/thesis/test2.csv";
const CASE2: &str = "samples/thesis/test2.toml";

/// The as-printed vortex with a 40-draw `[posterior]` of updraft and
/// cd_scale, and `extra` appended.
fn vortex_file(dir: &Path, name: &str, converged: bool, extra: &str) -> PathBuf {
    let base = fs::read_to_string(root().join("calibration/vortex-vane5.toml")).unwrap();
    let draws: Vec<String> = (0..40)
        .map(|i| {
            let u = 0.5 + 2.5 * f64::from(i) / 39.0;
            let c = 1.0 + 0.5 * f64::from((i * 7) % 40) / 39.0;
            format!("  [{u:.4}, {c:.4}],")
        })
        .collect();
    let text = format!(
        "{base}\n[posterior]\nparameters = [\"updraft_mps\", \"cd_scale\"]\ndraws = [\n{}\n]\nconverged = {converged}\nsampler = \"test fixture\"\n{extra}",
        draws.join("\n")
    );
    let path = dir.join(name);
    fs::write(&path, text).unwrap();
    path
}

/// A `[provenance]` recording `files` as the fitted data.
fn provenance(files: &[&str]) -> String {
    let hashes: Vec<String> = files
        .iter()
        .map(|f| {
            let bytes = fs::read(root().join(f)).unwrap();
            format!("\"{}\"", blake3::hash(&bytes).to_hex())
        })
        .collect();
    format!(
        "\n[provenance]\nfitted_data_blake3 = [{}]\n",
        hashes.join(", ")
    )
}

fn compare(exp: &str, case: &str, vortex: &Path, more: &[&str]) -> std::process::Output {
    let v = vortex.display().to_string();
    let mut args = vec![
        "compare",
        "--experiment",
        exp,
        "--case",
        case,
        "--vortex",
        &v,
    ];
    args.extend(more);
    run(&args)
}

/// The CSV's columns by name.
fn columns(csv: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = csv.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|c| c.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    (header, rows)
}

#[test]
fn predictive_csv_has_ordered_quantiles_and_the_median_as_numerical() {
    let dir = tempfile::tempdir().unwrap();
    let v = vortex_file(dir.path(), "post.toml", true, "");
    let o = compare(
        TEST1,
        CASE1,
        &v,
        &["--predictive", "200", "--format", "csv"],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let (header, rows) = columns(&text(&o.stdout));
    let col = |n: &str| header.iter().position(|h| h == n).expect(n);
    let (p5, p50, p95) = (
        col("predictive_5_m"),
        col("predictive_50_m"),
        col("predictive_95_m"),
    );
    let (num, inside) = (
        col("numerical_radial_location_m"),
        col("inside_predictive_5_95"),
    );
    assert!(rows.len() > 5);
    let mut spread = 0.0f64;
    for r in &rows {
        assert!(r[p5] <= r[p50] && r[p50] <= r[p95], "{r:?}");
        assert!(r[p5] > 0.0 && r[p95] < 3.0, "{r:?}");
        assert_eq!(r[num], r[p50]);
        assert!(r[inside] == 0.0 || r[inside] == 1.0);
        spread = spread.max(r[p95] - r[p5]);
    }
    assert!(spread > 0.01, "the draws differ, so the band has width");
    // Markdown and JSON show the band and its coverage.
    let o = compare(TEST1, CASE1, &v, &["--predictive", "50", "--format", "md"]);
    let md = text(&o.stdout);
    assert!(md.contains("posterior predictive 5-95 % (m)"), "{md}");
    assert!(
        md.contains("inside the posterior predictive 5-95 % band (50 draws)"),
        "{md}"
    );
    let o = compare(
        TEST1,
        CASE1,
        &v,
        &["--predictive", "50", "--format", "json"],
    );
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let cov = j["predictive_coverage"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&cov));
    assert_eq!(j["predictive_draws"], 50);
    assert_eq!(j["rows"][3]["predictive_m"].as_array().unwrap().len(), 5);
}

#[test]
fn bad_predictive_counts_and_vortices_without_posterior_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let v = vortex_file(dir.path(), "post.toml", true, "");
    let vs = v.display().to_string();
    let base = ["compare", "--experiment", TEST1, "--case", CASE1];
    for n in ["0", "10001"] {
        let mut a = base.to_vec();
        a.extend(["--vortex", &vs, "--predictive", n]);
        expect_2(&a, "--predictive");
    }
    let mut a = base.to_vec();
    a.extend(["--vortex", "built-in:vortex-vane5", "--predictive", "5"]);
    expect_2(&a, "--predictive needs a vortex with a [posterior]");
    expect_2(
        &[
            "simulate",
            "--case",
            CASE1,
            "--vortex",
            "built-in:vortex-vane5",
            "--predictive",
            "5",
        ],
        "fit --posterior N --write-vortex FILE",
    );
}

#[test]
fn a_posterior_makes_the_median_the_default_and_point_estimate_undoes_it() {
    let dir = tempfile::tempdir().unwrap();
    let v = vortex_file(dir.path(), "post.toml", true, "");
    let o = compare(TEST1, CASE1, &v, &["--format", "md"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let md = text(&o.stdout);
    assert!(
        md.contains(
            "numerical: posterior predictive median of 200 draws of the vortex's [posterior]"
        ),
        "{md}"
    );
    assert!(md.contains("debristrack predictive median (m)"), "{md}");
    // --point-estimate: the file's point values, as a file without a
    // posterior gives them.
    let point = compare(TEST1, CASE1, &v, &["--point-estimate", "--format", "csv"]);
    let plain = compare(
        TEST1,
        CASE1,
        &root().join("calibration/vortex-vane5.toml"),
        &["--format", "csv"],
    );
    assert!(point.status.success(), "{}", text(&point.stderr));
    assert_eq!(text(&point.stdout), text(&plain.stdout));
    assert!(!text(&point.stdout).contains("predictive"));
}

#[test]
fn unconverged_draws_are_used_with_a_warning_and_said_in_the_header() {
    let dir = tempfile::tempdir().unwrap();
    let v = vortex_file(dir.path(), "nc.toml", false, "");
    let o = compare(TEST1, CASE1, &v, &["--predictive", "20", "--format", "md"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains("NOT converged"),
        "{}",
        text(&o.stderr)
    );
    assert!(text(&o.stdout).contains("NOT converged"));
}

#[test]
fn the_in_sample_label_follows_the_recorded_data_hashes() {
    let dir = tempfile::tempdir().unwrap();
    let fitted = vortex_file(dir.path(), "fitted.toml", true, &provenance(&[TEST1]));
    let args = ["--point-estimate", "--format", "md"];
    let md1 = text(&compare(TEST1, CASE1, &fitted, &args).stdout);
    assert!(
        md1.contains("in-sample: the vortex was fitted to this flight"),
        "{md1}"
    );
    let md2 = text(&compare(TEST2, CASE2, &fitted, &args).stdout);
    assert!(
        md2.contains("predicted: the vortex was not fitted"),
        "{md2}"
    );
    // A fitted file that does not record its data cannot tell.
    let unknown = vortex_file(
        dir.path(),
        "unknown.toml",
        true,
        "\n[provenance]\nobjective = \"x\"\n",
    );
    let md = text(&compare(TEST1, CASE1, &unknown, &args).stdout);
    assert!(
        md.contains("whether this flight was in its data is not recorded"),
        "{md}"
    );
    // The as-printed vortex was never fitted: every flight is predicted.
    let o = run(&[
        "compare",
        "--experiment",
        TEST1,
        "--case",
        CASE1,
        "--vortex",
        "built-in:vortex-vane5",
        "--format",
        "json",
    ]);
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["fit_role"], "predicted");
}

#[test]
fn report_draws_the_predictive_band_and_labels_its_figures() {
    let dir = tempfile::tempdir().unwrap();
    let fitted = vortex_file(dir.path(), "fitted.toml", true, &provenance(&[TEST1]));
    let out = dir.path().join("rep");
    let o = run(&[
        "report",
        "--experiment",
        TEST1,
        "--case",
        CASE1,
        "--vortex",
        &fitted.display().to_string(),
        "--predictive",
        "40",
        "--out",
        &out.display().to_string(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let html = fs::read_to_string(out.join("index.html")).unwrap();
    assert!(html.contains("posterior predictive 5-95 %"), "legend");
    assert!(
        html.contains("flights through 40 draws of the vortex"),
        "caption"
    );
    assert!(html.contains(">in-sample<"), "card / summary label");
    let md = fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("in-sample"), "{md}");
    let summary = fs::read_to_string(out.join("summary.csv")).unwrap();
    let header = summary.lines().next().unwrap();
    assert!(header.contains("fit_role") && header.contains("predictive_coverage"));
    assert!(summary.lines().nth(1).unwrap().contains(",in-sample,"));
}

#[test]
fn simulate_predictive_writes_the_ensemble_band_csv() {
    let dir = tempfile::tempdir().unwrap();
    let v = vortex_file(dir.path(), "post.toml", true, "");
    let vs = v.display().to_string();
    let pred = run(&[
        "simulate",
        "--case",
        CASE1,
        "--vortex",
        &vs,
        "--predictive",
        "20",
        "-q",
    ]);
    assert!(pred.status.success(), "{}", text(&pred.stderr));
    let ens = run(&[
        "simulate",
        "--case",
        CASE1,
        "--vortex",
        &vs,
        "--ensemble",
        "5",
        "-q",
    ]);
    let head = |o: &std::process::Output| text(&o.stdout).lines().next().unwrap_or("").to_string();
    assert_eq!(head(&pred), head(&ens));
    let (header, rows) = columns(&text(&pred.stdout));
    let p05 = header.iter().position(|h| h == "height_p05_m").unwrap();
    let p95 = header.iter().position(|h| h == "height_p95_m").unwrap();
    assert!(
        rows.iter().any(|r| r[p95] - r[p05] > 0.01),
        "the draws spread"
    );
}
