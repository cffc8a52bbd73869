//! Regression tests of the bounds and physical ranges (issue 10: D5, D6,
//! D8, D9, D11, D12): each runs the real binary on input out of range and
//! checks the exit code 2, the message's key words, that every input file is
//! byte-identical afterwards and that no output was left behind.

mod common;
mod scratch;

use common::{root, run, text};
use scratch::Scratch;
use std::fs;
use std::path::Path;

const TEST1_CASE: &str = "samples/thesis/test1.toml";
const TEST1_CSV: &str = "samples/thesis/test1.csv";
const HANG: [&str; 5] = [
    "samples/hanging/rig.toml",
    "samples/hanging/grid1.csv",
    "samples/hanging/grid2.csv",
    "samples/hanging/log1.csv",
    "samples/hanging/log2.csv",
];

/// `track` on the hanging sample with `rig` and `log1` replaced.
fn track_args<'a>(rig: &'a str, log1: &'a str, out: &'a str) -> Vec<&'a str> {
    vec![
        "track", "--rig", rig, "--grid1", HANG[1], "--grid2", HANG[2], "--log1", log1, "--log2",
        HANG[4], "--sync1", "17", "--sync2", "42", "--output", out,
    ]
}

#[test]
fn synth_render_size_is_bounded_before_anything_is_written() {
    let s = Scratch::new();
    let out = s.path("scene");
    let huge = "4294967295";
    s.refuse(
        &[
            "synth", "--out", &out, "--render", "--width", huge, "--height", huge,
        ],
        &["--width", "16384", "out of range"],
        &[],
    );
    s.refuse(
        &[
            "synth", "--out", &out, "--render", "--width", "16000", "--height", "16000",
        ],
        &["16000 x 16000", "px in all", "40000000"],
        &[],
    );
    s.refuse(
        &[
            "synth", "--out", &out, "--render", "--scale", "4", "--width", "4000",
        ],
        &["16000 x 4320", "px in all"],
        &[],
    );
}

#[test]
fn fixed_step_runs_are_bounded_by_max_steps() {
    let s = Scratch::new();
    let out = s.path("out.csv");
    let tiny = ["--integrator", "rk4", "--dt", "1e-12"];
    let words = ["max_steps = 1000000", "--max-steps"];
    let sim = [&["simulate", "--case", TEST1_CASE, "-o", &out][..], &tiny].concat();
    s.refuse(&sim, &words, &[TEST1_CASE]);
    let cmp = [
        &[
            "compare",
            "--experiment",
            TEST1_CSV,
            "--case",
            TEST1_CASE,
            "-o",
            &out,
        ][..],
        &tiny,
    ]
    .concat();
    s.refuse(&cmp, &words, &[TEST1_CASE, TEST1_CSV]);
    let dir = s.path("report");
    let rep = [
        &[
            "report",
            "--experiment",
            TEST1_CSV,
            "--case",
            TEST1_CASE,
            "--out",
            &dir,
        ][..],
        &tiny,
    ]
    .concat();
    s.refuse(&rep, &words, &[TEST1_CASE, TEST1_CSV]);
    // The flag raises the limit.
    // 0.25 s at 2^-10 s: exactly 256 steps.
    let few = [
        "simulate",
        "--case",
        TEST1_CASE,
        "--integrator",
        "rk4",
        "--dt",
        "0.0009765625",
        "--t-max",
        "0.25",
        "-q",
        "-o",
        &out,
    ];
    s.refuse(
        &[&few[..], &["--max-steps", "100"]].concat(),
        &["needs 256 steps", "max_steps = 100"],
        &[TEST1_CASE],
    );
    let o = run(&[&few[..], &["--max-steps", "256"]].concat());
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(Path::new(&out).is_file());
    let help = text(&run(&["simulate", "--help"]).stdout);
    assert!(
        help.contains("--max-steps") && help.contains("[default: 1000000]"),
        "{help}"
    );
    assert!(
        help.contains("--max-members") && help.contains("[default: 100000]"),
        "{help}"
    );
}

#[test]
fn adaptive_runs_stop_at_the_step_limit() {
    let s = Scratch::new();
    let out = s.path("out.csv");
    s.refuse(
        &[
            "simulate",
            "--case",
            TEST1_CASE,
            "--rtol",
            "1e-10",
            "--max-steps",
            "301",
            "-q",
            "-o",
            &out,
        ],
        &[
            "took 301 integrator steps",
            "--max-steps",
            "reached only t =",
        ],
        &[TEST1_CASE],
    );
}

#[test]
fn ensembles_are_bounded_by_max_members() {
    let s = Scratch::new();
    let out = s.path("out.csv");
    let words = [
        "1000000000 members",
        "max_members = 100000",
        "--max-members",
    ];
    s.refuse(
        &[
            "simulate",
            "--case",
            TEST1_CASE,
            "--ensemble",
            "1000000000",
            "-o",
            &out,
        ],
        &words,
        &[TEST1_CASE],
    );
    s.refuse(
        &[
            "compare",
            "--experiment",
            TEST1_CSV,
            "--case",
            TEST1_CASE,
            "--ensemble",
            "1000000000",
            "-o",
            &out,
        ],
        &words,
        &[TEST1_CASE, TEST1_CSV],
    );
    s.refuse(
        &[
            "simulate",
            "--case",
            TEST1_CASE,
            "--ensemble",
            "20",
            "--max-members",
            "10",
            "-o",
            &out,
        ],
        &["20 members", "max_members = 10"],
        &[TEST1_CASE],
    );
}

#[test]
fn endless_input_stops_at_the_line_limit() {
    let s = Scratch::new();
    let out = s.path("track.csv");
    let words = ["/dev/zero", "a line is longer than the limit", "1 MiB"];
    s.refuse(&["calibrate", "--grid", "/dev/zero"], &words, &[]);
    s.refuse(&track_args(HANG[0], "/dev/zero", &out), &words, &HANG);
    s.refuse(&track_args("/dev/zero", HANG[3], &out), &words, &HANG);
    s.refuse(
        &[
            "simulate",
            "--case",
            TEST1_CASE,
            "--vortex",
            "/dev/zero",
            "-o",
            &out,
        ],
        &words,
        &[TEST1_CASE],
    );
    let long = s.write("long.toml", "a".repeat(2 << 20));
    s.refuse(
        &track_args(&long, HANG[3], &out),
        &["long.toml", "a line is longer than the limit"],
        &HANG,
    );
}

#[test]
fn rig_frame_rate_must_be_physical() {
    let s = Scratch::new();
    let out = s.path("track.csv");
    for rate in ["1e-320", "1e308"] {
        let rig = s.edit(
            "rig.toml",
            HANG[0],
            "frame_rate_hz = 30",
            &format!("frame_rate_hz = {rate}"),
        );
        s.refuse(
            &track_args(&rig, HANG[3], &out),
            &["frame_rate_hz", rate, "[1, 1e6] Hz"],
            &HANG,
        );
    }
}

#[test]
fn vortex_values_must_be_physical() {
    let s = Scratch::new();
    let out = s.path("out.csv");
    let base = "calibration/vortex-vane5.toml";
    let sim = |v: &str| -> Vec<String> {
        [
            "simulate", "--case", TEST1_CASE, "--vortex", v, "-q", "-o", &out,
        ]
        .iter()
        .map(|a| a.to_string())
        .collect()
    };
    let refuse = |args: Vec<String>, needles: &[&str]| {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        s.refuse(&a, needles, &[TEST1_CASE, base]);
    };
    let v = s.edit(
        "fast.toml",
        base,
        "v_theta_max_mps = 9.7",
        "v_theta_max_mps = 1e160",
    );
    refuse(sim(&v), &["v_theta_max_mps = 1e160", "[0, 300] m/s"]);
    let t = fs::read_to_string(root().join(base)).unwrap();
    let moving = s.write(
        "moving.toml",
        format!("{t}\n[translation]\nstart_m = [0, 0]\nvelocity_mps = [1e300, 0]\n"),
    );
    refuse(
        sim(&moving),
        &["translation.velocity_mps[0] = 1e300", "[-300, 300] m/s"],
    );
    let table = s.write("vz.csv", "r_m,z_m,vz_mps\n0,0,0\n0,1,1e308\n1,0,0\n1,1,0\n");
    let mut a = sim(base);
    a.extend(["--vz-table".to_string(), table]);
    refuse(a, &["vz.csv:3:3", "vz_mps = 1e308", "[-300, 300] m/s"]);
    let rankine = s.write(
        "rankine.toml",
        "model = \"rankine\"\ncore_radius_m = 0.4\nv_theta_max_mps = 9.7\n[rankine]\ninflow_per_s = 1e200\n",
    );
    refuse(sim(&rankine), &["wind speed of inf", "more than the limit"]);
}

#[test]
fn compare_radial_locations_must_be_physical() {
    let s = Scratch::new();
    let out = s.path("out.csv");
    for (name, value) in [("zero.csv", "0"), ("negative.csv", "-0.1")] {
        let e = s.write(
            name,
            format!("time_s,radial_location_m\n0,0.4\n0.1,{value}\n0.2,0.5\n"),
        );
        s.refuse(
            &[
                "compare",
                "--experiment",
                &e,
                "--case",
                TEST1_CASE,
                "-o",
                &out,
            ],
            &[
                &format!("{name}:3"),
                &format!("radial_location_m = {value} m"),
                "[5e-4, 100] m",
            ],
            &[TEST1_CASE],
        );
    }
}

#[test]
fn swirl_and_validate_stereo_refuse_values_out_of_range() {
    let s = Scratch::new();
    s.refuse(
        &[
            "swirl",
            "--core-radius",
            "0.3",
            "--vmax",
            "9.7",
            "--flow-rate",
            "1e-320",
        ],
        &["flow rate = 1e-320", "[1e-6, 10000] m^3/s"],
        &[],
    );
    s.refuse(
        &[
            "swirl",
            "--core-radius",
            "0.3",
            "--vmax",
            "1e308",
            "--flow-rate",
            "11.5",
        ],
        &["Vmax = 1e308", "[0, 300] m/s"],
        &[],
    );
    let track = s.write(
        "track.csv",
        "time_s,x_m,y_m,z_m\n0,0.3,0,0.9\n0.1,0,0.3,0.9\n0.2,-0.3,0,0.9\n0.3,0,-0.3,0.9\n",
    );
    let out = s.path("out.md");
    s.refuse(
        &[
            "validate-stereo",
            "--track",
            &track,
            "--measured-height",
            "1e-320",
            "--measured-radius",
            "300mm",
            "-o",
            &out,
        ],
        &["measured height = 1e-320 m", "[0.001, 100] m"],
        &[],
    );
}

#[test]
fn hanging_geometry_must_be_possible() {
    let s = Scratch::new();
    let out = s.path("out.md");
    let case = [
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
        "-o",
        &out,
    ];
    s.refuse(
        &[&case[..], &["--string-length", "5m", "--drop", "4.9m"]].concat(),
        &[
            "string of 5 m",
            "3.3127 m below the floor",
            "--suspension-height",
        ],
        &[],
    );
    let ok = ["--string-length", "889mm", "--drop", "749mm"];
    for h in ["--suspension-height=0", "--suspension-height=-1m"] {
        s.refuse(
            &[&case[..], &ok, &[h]].concat(),
            &["suspension height", "[0.01, 100] m"],
            &[],
        );
    }
}

#[test]
fn configurations_that_would_diverge_are_input_faults() {
    let s = Scratch::new();
    let out = s.path("out.csv");
    let flags = ["--r0", "305mm", "--h0", "279.5mm", "-q", "-o", &out];
    let sphere = ["simulate", "--object", "sphere", "--diameter", "25.4mm"];
    s.refuse(
        &[&sphere[..], &["--mass", "5e-324kg"], &flags].concat(),
        &["mass = 5e-324 kg", "[1e-6, 10] kg"],
        &[],
    );
    let cyl = [
        "simulate",
        "--object",
        "cylinder",
        "--diameter",
        "12.7mm",
        "--mass",
        "0.09g",
        "--length",
        "1e6m",
    ];
    s.refuse(
        &[&cyl[..], &flags].concat(),
        &["length = 1e6 m", "[0.001, 1] m"],
        &[],
    );
    let drag = s.write("drag.csv", "reynolds,cd\n1,1e308\n1000,0.5\n");
    s.refuse(
        &[
            "simulate",
            "--case",
            TEST1_CASE,
            "--drag-table",
            &drag,
            "-q",
            "-o",
            &out,
        ],
        &["drag.csv:2:3", "`cd` must lie in [0, 10000]"],
        &[TEST1_CASE],
    );
    // The documented form is IN,OUT; older parsers wanted two values.
    let turb = [
        "simulate",
        "--case",
        TEST1_CASE,
        "-q",
        "-o",
        &out,
        "--turbulence-time",
    ];
    let comma = [&turb[..], &["1e-300,0.06"]].concat();
    let probe = text(&run(&comma).stderr);
    let args = if probe.contains("values required") {
        [&turb[..], &["1e-300", "0.06"]].concat()
    } else {
        comma
    };
    s.refuse(
        &args,
        &["time_scale_inside_s", "1e-4 <= T <= 100 s", "1e-300"],
        &[TEST1_CASE],
    );
}
