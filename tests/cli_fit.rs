//! `fit` as a user runs it: the hanging tables with leave-one-row-out, the
//! flights of the study's Tests 1 and 2, and refusals of bad input (exit 2).

mod common;

use common::{expect_2, run, text};
use std::fs;

#[test]
fn hanging_tables_leave_one_row_out_stay_within_ten_percent() {
    // Tables 3.2 and 3.3 fitted jointly per swirl ratio, each row predicted
    // by a fit without it.
    let o = run(&[
        "fit",
        "--hang",
        "samples/thesis/hang-spheres.csv",
        "--hang",
        "samples/thesis/hang-cylinders.csv",
        "--per-swirl",
        "--cross-validate",
        "loo",
        "--format",
        "csv",
        "--starts",
        "2",
    ]);
    let err = text(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("recommended set for hanging tables: rc,updraft_mps,updraft_radius_m"),
        "{err}"
    );
    let out = text(&o.stdout);
    let mut lines = out.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    for c in [
        "swirl_ratio",
        "measured_r_mm",
        "fitted_r_mm",
        "loo_r_mm",
        "loo_percent_difference",
    ] {
        assert!(header.contains(&c), "{c} not in {header:?}");
    }
    let col = header
        .iter()
        .position(|c| *c == "loo_percent_difference")
        .unwrap();
    let rows: Vec<f64> = lines
        .map(|l| {
            l.split(',')
                .nth(col)
                .unwrap_or("")
                .parse::<f64>()
                .unwrap_or(f64::NAN)
        })
        .collect();
    assert_eq!(rows.len(), 18);
    for (k, p) in rows.iter().enumerate() {
        assert!(p.abs() <= 10.0, "row {k}: {p} % ({out})");
    }
}

#[test]
fn bad_inputs_exit_2_and_name_the_culprit() {
    let hang = ["fit", "--hang", "samples/thesis/hang-spheres.csv"];
    let with = |extra: &[&str]| -> Vec<String> {
        hang.iter().chain(extra).map(|s| s.to_string()).collect()
    };
    let run2 = |args: Vec<String>, needle: &str| {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        expect_2(&a, needle);
    };
    run2(
        with(&["--free", "rc,nonsense"]),
        "\"nonsense\" is not a parameter name",
    );
    run2(
        with(&["--free", "rc", "--bound", "rc=0.5:0.2"]),
        "bounds of rc: min 0.5 must be below max 0.2",
    );
    run2(with(&["--free", "rc", "--bound", "rc=a:b"]), "NAME=MIN:MAX");
    run2(
        with(&["--free", "vr_scale_7"]),
        "\"vr_scale_7\" is not a parameter of this vortex",
    );
    run2(with(&["--free", "vmax"]), "vmax is set by each hanging row");
    run2(
        with(&["--swirl", "0.5"]),
        "hang-spheres.csv: no row has swirl ratio 0.5",
    );
    // A free parameter the vortex model does not have (Rankine has no Eq. 3.3).
    let dir = tempfile::tempdir().unwrap();
    let v = dir.path().join("vortex-r.toml");
    fs::write(
        &v,
        "model = \"rankine\"\ncore_radius_m = 0.3\nv_theta_max_mps = 5\nswirl_ratio = 0.08\n",
    )
    .unwrap();
    let d = dir.path().to_string_lossy().to_string();
    run2(
        with(&[
            "--vortex-dir",
            &d,
            "--swirl",
            "0.08",
            "--free",
            "decay_exponent",
        ]),
        "\"decay_exponent\" is not a parameter of this vortex",
    );
    // An experiment with fewer points than free parameters.
    let root = common::root();
    let exp = dir.path().join("short.csv");
    fs::write(&exp, "time_s,radial_location_m\n0,0.41\n0.033,0.42\n").unwrap();
    let batch = dir.path().join("b.toml");
    fs::write(
        &batch,
        format!(
            "[[experiment]]\nfile = \"short.csv\"\ncase = \"{}\"\n",
            root.join("samples/thesis/test1.toml").display()
        ),
    )
    .unwrap();
    let b = batch.to_string_lossy().to_string();
    expect_2(
        &[
            "fit",
            "--batch",
            &b,
            "--free",
            "updraft_mps,updraft_radius_m,cd_scale",
        ],
        "short.csv: 2 points, fewer than the 3 free parameters",
    );
    expect_2(&["fit"], "no data");
}

#[test]
fn flights_fit_writes_a_vortex_file_that_reads_back() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fitted.toml");
    let o = run(&[
        "fit",
        "--batch",
        "samples/thesis/tests.toml",
        "--free",
        "updraft_mps,updraft_radius_m",
        "--starts",
        "1",
        "--write-vortex",
        &out.to_string_lossy(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let md = text(&o.stdout);
    for needle in [
        "| updraft_mps |",
        "Correlation:",
        "final_time_s",
        "not a validation",
    ] {
        assert!(md.contains(needle), "{needle} not in {md}");
    }
    let v = fs::read_to_string(&out).unwrap();
    assert!(
        v.contains("[provenance]") && v.contains("samples/thesis/tests.toml"),
        "{v}"
    );
    let s = run(&[
        "simulate",
        "--case",
        "samples/thesis/test1.toml",
        "--vortex",
        &out.to_string_lossy(),
        "-o",
        &dir.path().join("t.csv").to_string_lossy(),
    ]);
    let e = text(&s.stderr);
    assert!(s.status.success(), "{e}");
    assert!(
        e.contains("updraft (added to the model's Vz)") && e.contains("provenance tool"),
        "{e}"
    );
}
