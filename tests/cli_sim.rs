//! The simulator commands as a user runs them: simulate, ensembles, hang,
//! scale, swirl, and their refusals of bad input (exit code 2).

mod common;

use std::fs;

use common::{expect_2, root, run, text};

const TEST1: [&str; 11] = [
    "simulate",
    "--object",
    "sphere",
    "--diameter",
    "25.4mm",
    "--mass",
    "0.19g",
    "--r0",
    "305mm",
    "--h0",
    "279.5mm",
];

#[test]
fn simulate_flies_test_1_to_the_floor() {
    let o = run(&[&TEST1[..], &["--sample-rate", "30"]].concat());
    assert!(o.status.success(), "{}", text(&o.stderr));
    let csv = text(&o.stdout);
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for c in [
        "time_s",
        "x_m",
        "y_m",
        "z_m",
        "radius_m",
        "theta_rad",
        "radial_location_m",
        "speed_mps",
    ] {
        assert!(header.contains(&c), "{c}");
    }
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            l.split(',')
                .map(|f| f.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    // Camera-frame times, then the impact with the centre one radius up.
    for (k, r) in rows[..rows.len() - 1].iter().enumerate() {
        assert!((r[0] - k as f64 / 30.0).abs() < 1e-6);
    }
    let last = rows.last().unwrap();
    assert!((last[4] - 0.0127).abs() < 1e-6, "impact height {}", last[4]);
    let e = text(&o.stderr);
    for needle in [
        "integrator: adaptive",
        "drag: standard drag curve",
        "pressure force",
        "Vz",
        "ground impact",
    ] {
        assert!(
            e.contains(needle),
            "{needle} missing from the run header:\n{e}"
        );
    }
}

#[test]
fn case_files_and_integrators() {
    for integ in ["thesis", "rk4", "adaptive"] {
        let o = run(&[
            "simulate",
            "--case",
            "samples/thesis/test1.toml",
            "--integrator",
            integ,
            "-q",
        ]);
        assert!(o.status.success(), "{integ}: {}", text(&o.stderr));
    }
    let o = run(&[
        "simulate",
        "--object",
        "cylinder",
        "--diameter",
        "12.7mm",
        "--length",
        "38.1mm",
        "--mass",
        "0.09g",
        "--r0",
        "254mm",
        "--h0",
        "152.5mm",
        "--rotation",
        "free",
        // The printed vortex, so the case does not move when the default is
        // refitted. (An earlier fitted default made this light cylinder's
        // adaptive step collapse at t = 0.18 s; the current one flies it to
        // 0.35 s. The cylinder table's sign at yaw 0 is still suspect.)
        "--vortex",
        "calibration/vortex-vane5.toml",
        "-q",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
}

#[test]
fn ensembles_are_reproducible_and_banded() {
    let args = [
        "simulate",
        "--case",
        "samples/thesis/test1.toml",
        "--ensemble",
        "64",
        "--seed",
        "5",
        "-q",
    ];
    let a = run(&args);
    let b = run(&args);
    assert!(a.status.success(), "{}", text(&a.stderr));
    assert_eq!(a.stdout, b.stdout, "same seed, same quantiles");
    let s = text(&a.stdout);
    let header: Vec<&str> = s.lines().next().unwrap().split(',').collect();
    let i05 = header
        .iter()
        .position(|h| *h == "radial_location_p05_m")
        .unwrap();
    let i95 = header
        .iter()
        .position(|h| *h == "radial_location_p95_m")
        .unwrap();
    let mut widest: f64 = 0.0;
    for l in s.lines().skip(1) {
        let f: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        assert!(f[i05] <= f[i95]);
        widest = widest.max(f[i95] - f[i05]);
    }
    assert!(
        widest > 1e-3,
        "turbulence should spread the members ({widest})"
    );
    let c = run(&[
        "simulate",
        "--case",
        "samples/thesis/test1.toml",
        "--ensemble",
        "64",
        "--seed",
        "6",
        "-q",
    ]);
    assert_ne!(a.stdout, c.stdout, "another seed, other quantiles");
}

#[test]
fn bad_simulate_input_exits_2() {
    let t = &TEST1[..];
    expect_2(
        &[
            &t[..6],
            &["--mass", "-0.19g", "--r0", "305mm", "--h0", "279.5mm"],
        ]
        .concat(),
        "mass",
    );
    expect_2(&[&t[..4], &["0mm"], &t[5..]].concat(), "diameter");
    expect_2(&[t, &["--integrator", "rk4", "--dt", "0"]].concat(), "dt");
    expect_2(
        &[t, &["--integrator", "thesis", "--dt", "5"]].concat(),
        "dt",
    );
    expect_2(&[&t[..9], &["--h0", "5mm"]].concat(), "below the floor");
    expect_2(
        &[
            "simulate",
            "--object",
            "cube",
            "--diameter",
            "1mm",
            "--mass",
            "1g",
        ],
        "cube",
    );
    expect_2(
        &[
            "simulate",
            "--object",
            "cylinder",
            "--diameter",
            "12.7mm",
            "--mass",
            "0.09g",
            "--r0",
            "0.2",
            "--h0",
            "0.2",
        ],
        "length",
    );
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n).display().to_string();
    fs::write(
        p("v.toml"),
        "model = \"thesis\"\ncore_radius_m = 0.4\nv_theta_max_mps = 9.7\nflavour = 1\n",
    )
    .unwrap();
    expect_2(&[t, &["--vortex", &p("v.toml")]].concat(), "v.toml:4");
    fs::write(
        p("v2.toml"),
        "model = \"thesis\"\ncore_radius_m = -0.4\nv_theta_max_mps = 9.7\n",
    )
    .unwrap();
    expect_2(&[t, &["--vortex", &p("v2.toml")]].concat(), "core_radius_m");
    fs::write(p("cd.csv"), "reynolds,cd\n100,1.1\n1000,0.47\n500,0.5\n").unwrap();
    expect_2(&[t, &["--drag-table", &p("cd.csv")]].concat(), "cd.csv:4");
    let table =
        fs::read_to_string(root().join("calibration/cylinder-3to1-coefficients.csv")).unwrap();
    let holed: String = table
        .lines()
        .filter(|l| !l.starts_with("30,60,"))
        .map(|l| format!("{l}\n"))
        .collect();
    fs::write(p("c.csv"), holed).unwrap();
    expect_2(
        &[
            "simulate",
            "--object",
            "cylinder",
            "--diameter",
            "12.7mm",
            "--length",
            "38.1mm",
            "--mass",
            "0.09g",
            "--r0",
            "0.25",
            "--h0",
            "0.15",
            "--coefficients",
            &p("c.csv"),
        ],
        "c.csv",
    );
    fs::write(p("case.toml"), "[object]\nkind = \"sphere\"\ndiameter = \"25.4mm\"\nmass = \"0.19g\"\n[start]\nr0 = 0.3\nh0 = 0.3\nwind = 2\n").unwrap();
    expect_2(&["simulate", "--case", &p("case.toml")], "case.toml:8");
}

#[test]
fn hang_reproduces_the_table_layout() {
    let o = run(&[
        "hang",
        "--table",
        "../shared/reference/table_3_2_sphere_hanging_validation.csv",
        "--format",
        "csv",
    ]);
    if !root().join("../shared/reference").exists() {
        return;
    }
    assert!(o.status.success(), "{}", text(&o.stderr));
    let s = text(&o.stdout);
    let header = s.lines().next().unwrap();
    for c in [
        "measured_r_mm",
        "calculated_r_mm",
        "percent_difference",
        "thesis_calculated_r_mm",
    ] {
        assert!(header.split(',').any(|h| h == c), "{c} missing: {header}");
    }
    assert!(s.lines().count() > 4);
    let o = run(&[
        "hang",
        "--table",
        "../shared/reference/table_3_3_cylinder_hanging_validation.csv",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let md = text(&o.stdout);
    assert!(
        md.contains("Models:") && md.contains("suspension point"),
        "{md}"
    );
    let o = run(&[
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
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    expect_2(
        &[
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
            "0.5",
            "--vmax",
            "2.04",
        ],
        "swirl ratio 0.5",
    );
    expect_2(
        &[
            "hang",
            "--object",
            "sphere",
            "--diameter",
            "25.4mm",
            "--mass",
            "0.26g",
            "--string-length",
            "700mm",
            "--drop",
            "749mm",
            "--swirl",
            "0.08",
            "--vmax",
            "2.04",
        ],
        "shorter",
    );
}

#[test]
fn scale_and_swirl() {
    let o = run(&[
        "scale",
        "--diameter",
        "12.7mm",
        "--length",
        "38.1mm",
        "--mass",
        "0.09g",
        "--length-scale",
        "1/6",
        "--velocity-scale",
        "1/10",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let s = text(&o.stdout);
    assert!(
        s.contains("0.3240") && s.contains("310.79") && s.contains("1/3600"),
        "{s}"
    );
    let o = run(&[
        "swirl",
        "--core-radius",
        "0.30",
        "--vmax",
        "9.7",
        "--flow-rate",
        "11.5",
    ]);
    assert!(text(&o.stdout).contains("0.2385"));
    expect_2(
        &[
            "scale",
            "--diameter",
            "12.7mm",
            "--mass",
            "0.09g",
            "--length-scale",
            "1/0",
            "--velocity-scale",
            "1/10",
        ],
        "scale",
    );
}
