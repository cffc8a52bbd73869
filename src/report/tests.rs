//! Tests of the report writer on hand-made and on real (flown) comparisons.

use super::plots::{emptiest_corner, render_all};
use super::*;
use crate::compare::{
    compare, run_comparison, Experiment, MeasuredFinals, SimulatedPath, StartChoice,
};
use crate::flight::{Flight, FlightModel};
use crate::object::{ObjectKind, ObjectSpec, RotationMode, StartSpec};
use crate::sim::EnsembleSummary;
use crate::wind::VortexConfig;
use crate::Vec3;
use plotters::chart::SeriesLabelPosition;

/// A falling, drifting path sampled every 10 ms, landing at t = 0.3 s.
fn sim_path() -> SimulatedPath {
    let mut s = SimulatedPath::default();
    for k in 0..=30 {
        let t = f64::from(k) * 0.01;
        s.times_s.push(t);
        s.positions_m
            .push(Vec3::new(0.3 + 0.5 * t, 0.4 * t, 0.28 - 0.9 * t));
        s.velocities_mps.push(Vec3::new(0.5, 0.4, -0.9));
    }
    s.landed = true;
    s
}

fn band(times: &[f64]) -> EnsembleSummary {
    let q = |v: f64| [v - 0.02, v - 0.01, v, v + 0.01, v + 0.02];
    let quantiles: Vec<[[f64; 5]; 3]> = times
        .iter()
        .map(|t| {
            [
                q(0.41 + 0.2 * t),
                q(0.3 + 0.5 * t),
                q((0.28 - 0.9 * t).max(0.0)),
            ]
        })
        .collect();
    EnsembleSummary {
        times: times.to_vec(),
        mean: quantiles
            .iter()
            .map(|q| [q[0][2], q[1][2], q[2][2]])
            .collect(),
        min: quantiles
            .iter()
            .map(|q| [q[0][0], q[1][0], q[2][0]])
            .collect(),
        max: quantiles
            .iter()
            .map(|q| [q[0][4], q[1][4], q[2][4]])
            .collect(),
        quantiles,
        landed: vec![0; times.len()],
        members: 50,
        failed: 0,
        first_error: None,
        resolution: [5e-4; 3],
    }
}

/// A hand-made item: a bare series with the study's column, and a band.
pub(super) fn item(name: &str, with_band: bool) -> ReportItem {
    let times = vec![0.0, 0.1, 0.2, 0.25, 0.35];
    let experiment = Experiment {
        source: "e.csv".into(),
        times_s: times.clone(),
        radial_m: vec![0.41, 0.44, 0.47, 0.5, 0.55],
        positions_m: None,
        thesis_m: Some(vec![0.41, 0.43, f64::NAN, 0.49, 0.5]),
        sigma_radial_m: None,
        sigma_xyz_m: None,
    };
    let simulated = sim_path();
    let band = with_band.then(|| band(&times));
    let comparison = compare(
        &experiment,
        &simulated,
        band.as_ref(),
        MeasuredFinals::default(),
    )
    .expect("compare");
    ReportItem {
        name: name.into(),
        experiment,
        start: StartSpec {
            r0_m: 0.3,
            h0_m: 0.28,
            theta0_rad: 0.0,
        },
        simulated,
        comparison,
        band,
        predictive: None,
        fit_role: None,
        core_radius_m: 0.4,
        inputs: vec!["experiment: e.csv".into(), "debristrack test".into()],
        models: vec![
            "vortex: test <vortex> & co".into(),
            "turbulence: none".into(),
        ],
    }
}

/// A real flight of the study's Test 1 sphere against a made-up track.
fn flown() -> ReportItem {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("track.csv");
    let mut text = String::from("time_s,x_m,y_m,z_m\n");
    for k in 0..8 {
        let t = f64::from(k) / 30.0;
        let a = 0.9 * t;
        let r = 0.305 + 0.2 * t;
        text.push_str(&format!(
            "{t},{},{},{}\n",
            r * a.cos(),
            r * a.sin(),
            0.2795 - 0.8 * t * t
        ));
    }
    std::fs::write(&path, text).expect("write track");
    let wind = VortexConfig::thesis_vane5().build().expect("vortex");
    let model = FlightModel::default();
    let object = ObjectSpec::new(
        ObjectKind::Sphere,
        0.0254,
        None,
        0.19e-3,
        RotationMode::Fixed,
    )
    .expect("object");
    let flight = Flight::new(object, wind.as_ref(), &model).expect("flight");
    run_comparison(
        "Flown",
        &path,
        &flight,
        StartChoice::FirstPoint,
        MeasuredFinals::default(),
        crate::compare::RunExtras::default(),
        &crate::sim::no_progress,
    )
    .expect("run")
}

#[test]
fn slugs_are_short_safe_and_distinct() {
    assert_eq!(slug("Test 1: 25.4 mm sphere, 0.19 g"), "test-1");
    assert_eq!(slug("  Weird / name <x> "), "weird-name-x");
    assert_eq!(
        slug("Test 2: 38.1 mm sphere [as-printed vortex]"),
        "test-2-as-printed-vortex"
    );
    assert_eq!(slug("Run 3 [vortex-vane5]"), "run-3-vortex-vane5");
    assert_eq!(slug("***"), "experiment");
    assert!(slug(&"a".repeat(200)).len() <= SLUG_MAX_LEN);
    let items = vec![item("Test 1", false), item("Test 1", false)];
    assert_eq!(
        slugs(&items),
        vec!["test-1".to_string(), "test-1-2".to_string()]
    );
}

#[test]
fn markdown_has_summary_rows_finals_and_links() {
    let items = vec![item("Test A", true), item("Test B", false)];
    let md = markdown_report("My title", &items, &slugs(&items));
    assert!(md.starts_with("# My title\n"));
    assert!(md.contains("| Test A | - | 5 |"), "{md}");
    assert!(md.contains("| Test B | - | 5 |"));
    assert!(
        md.contains("(landed)"),
        "the row after landing is marked: {md}"
    );
    assert!(
        md.contains("| 0.100 | 0.440 | 0.430 |"),
        "study's column beside ours: {md}"
    );
    assert!(md.contains("| time (s), from the frames | 0.350 | 0.300 |"));
    assert!(md.contains("[test-a/band.csv](test-a/band.csv)"));
    assert!(!md.contains("test-b/band.csv"));
    let table = summary_table(&items);
    assert_eq!(table.lines().count(), 4);
    assert!(table
        .lines()
        .nth(2)
        .is_some_and(|l| l.ends_with("| 100 % |") || l.contains(" % |")));
}

#[test]
fn html_holds_every_section_four_svgs_each_and_nothing_external() {
    let items = vec![item("Test <1> & co", true), flown()];
    let figs: Vec<_> = items
        .iter()
        .zip(slugs(&items))
        .map(|(it, s)| render_all(it, &s).expect("plots"))
        .collect();
    let page = html::page("T & <t>", &items, &slugs(&items), &figs);
    assert!(page.starts_with("<!DOCTYPE html>"));
    assert!(page.contains("<title>T &amp; &lt;t&gt;</title>"));
    assert!(page.contains("Test &lt;1&gt; &amp; co"));
    assert!(!page.contains("<1>"));
    for id in [
        "summary-table",
        "test-1-co-table",
        "flown-table",
        "test-1-co-radial",
        "flown-3d",
        "flown-plan",
        "flown-height",
    ] {
        assert!(page.contains(&format!("id=\"{id}\"")), "missing {id}");
    }
    assert_eq!(page.matches("<svg").count(), 8);
    assert!(!page.contains("<?xml"));
    assert_eq!(
        page.matches("<tr class=\"cmp-row\"").count(),
        items[0].comparison.rows.len() + items[1].comparison.rows.len()
    );
    for needle in [
        "Inputs and model choices",
        "final time (s)",
        "final velocity (m/s)",
        "mean |% diff|",
        "RMS error",
        "experiment inside the 5-95 % band",
        "vortex: test &lt;vortex&gt; &amp; co",
        "ensemble 5-95 %",
        "core radius rc = 0.40 m",
    ] {
        assert!(page.contains(needle), "missing {needle}");
    }
    // Self-contained: the only URL is the SVG namespace.
    let urls = page.matches("http").count();
    assert_eq!(urls, page.matches("http://www.w3.org/2000/svg").count());
    assert!(!page.contains("<link") && !page.contains(" src="));
    // The measuring script.
    assert!(page.contains("data-svg-rects") && page.contains("__reportErrors"));
}

#[test]
fn every_csv_is_written_with_its_header() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("rep");
    let items = vec![item("Test 1", true), flown()];
    let files = write_report(&out, "t", &items, false).expect("report");
    assert_eq!(files.index(), out.join(INDEX_FILE));
    for f in &files.files {
        assert!(out.join(f).is_file(), "{}", f.display());
    }
    let read = |p: &str| std::fs::read_to_string(out.join(p)).expect(p);
    let band = read("test-1/band.csv");
    assert!(band.starts_with("time_s,members,members_landed,radial_location_p05_m,"));
    assert_eq!(band.lines().count(), 1 + 5);
    let cmp = read("test-1/comparison.csv");
    assert!(cmp.starts_with("time_s,experimental_radial_location_m,numerical_radial_location_m"));
    assert_eq!(cmp.lines().count(), 1 + items[0].comparison.rows.len());
    let sim = read("flown/simulation.csv");
    assert!(sim.starts_with("time_s,x_m,y_m,z_m,radius_m,radial_location_m,"));
    assert_eq!(sim.lines().count(), 1 + items[1].simulated.times_s.len());
    let exp = read("flown/experiment.csv");
    assert_eq!(exp.lines().count(), 1 + 8);
    assert!(exp
        .lines()
        .nth(1)
        .is_some_and(|l| l.split(',').count() == 7 && !l.contains(",,")));
    assert!(!out.join("flown/band.csv").exists());
    let summary = read(SUMMARY_FILE);
    assert_eq!(summary.lines().count(), 3);
    assert!(summary
        .lines()
        .nth(1)
        .is_some_and(|l| l.starts_with("Test 1,-,5,1,")));
    assert!(read(MARKDOWN_FILE).contains("## Summary"));
}

fn leftovers(parent: &Path) -> Vec<String> {
    std::fs::read_dir(parent)
        .expect("read_dir")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(".debristrack"))
        .collect()
}

#[test]
fn an_existing_report_is_replaced_only_with_force() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("rep");
    let items = vec![item("Test 1", false)];
    write_report(&out, "first", &items, false).expect("first");
    std::fs::write(out.join("stale.txt"), "old").expect("stale");
    let e = write_report(&out, "second", &items, false).expect_err("exists");
    assert!(
        matches!(e, ReportError::Exists { .. }) && e.is_usage(),
        "{e}"
    );
    assert!(e.to_string().contains("--force"));
    assert!(out.join("stale.txt").exists(), "untouched without --force");
    let renamed = vec![item("Test 2", false)];
    write_report(&out, "second", &renamed, true).expect("forced");
    assert!(
        !out.join("test-1").exists(),
        "the old report's files are gone"
    );
    assert_eq!(
        std::fs::read_to_string(out.join("stale.txt")).expect("kept"),
        "old",
        "a file the report did not write is kept"
    );
    let page = std::fs::read_to_string(out.join(INDEX_FILE)).expect("page");
    assert!(page.contains("<h1>second</h1>"));
    assert!(
        leftovers(dir.path()).is_empty(),
        "{:?}",
        leftovers(dir.path())
    );
    // An empty folder may be filled with --force, a foreign folder never.
    let empty = dir.path().join("empty");
    std::fs::create_dir(&empty).expect("mkdir");
    assert!(matches!(
        write_report(&empty, "t", &items, false),
        Err(ReportError::Exists { .. })
    ));
    write_report(&empty, "t", &items, true).expect("empty folder with --force");
    let foreign = dir.path().join("foreign");
    std::fs::create_dir(&foreign).expect("mkdir");
    std::fs::write(foreign.join("data.csv"), "precious").expect("write");
    let e = write_report(&foreign, "t", &items, true).expect_err("foreign");
    assert!(
        matches!(e, ReportError::NotAReport { .. }) && e.is_usage(),
        "{e}"
    );
    assert!(foreign.join("data.csv").exists());
    // index.html alone does not make a report (D3): only the manifest does.
    let lookalike = dir.path().join("lookalike");
    std::fs::create_dir(&lookalike).expect("mkdir");
    std::fs::write(lookalike.join(INDEX_FILE), "<html>").expect("write");
    std::fs::write(lookalike.join("notes.txt"), "mine").expect("write");
    let e = write_report(&lookalike, "t", &items, true).expect_err("no manifest");
    assert!(e.to_string().contains(".debristrack-manifest"), "{e}");
    assert!(lookalike.join("notes.txt").exists());
}

#[test]
fn an_output_that_is_a_file_is_an_error() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = dir.path().join("report");
    std::fs::write(&file, "x").expect("write");
    for force in [false, true] {
        let e = write_report(&file, "t", &[item("A", false)], force).expect_err("a file");
        assert!(
            matches!(e, ReportError::OutputIsFile { .. }) && e.is_usage(),
            "{e}"
        );
    }
    assert_eq!(std::fs::read_to_string(&file).expect("read"), "x");
    assert!(leftovers(dir.path()).is_empty());
    assert!(matches!(
        write_report(&dir.path().join("n"), "t", &[], false),
        Err(ReportError::NoItems)
    ));
}

#[test]
fn odd_data_draws_without_panicking() {
    let mut it = item("Odd", true);
    it.simulated = SimulatedPath::default();
    it.core_radius_m = f64::NAN;
    it.experiment.radial_m[1] = f64::NAN;
    if let Some(b) = it.band.as_mut() {
        b.quantiles[2][0] = [f64::NAN; 5];
    }
    let figs = render_all(&it, "odd").expect("plots");
    assert_eq!(figs.len(), 4);
    assert!(figs
        .iter()
        .all(|f| f.svg.contains("<svg") && f.svg.contains("</svg>")));
}

/// The SVG opening of one error-bar line (its colour is the plots'
/// `ERROR_BAR_COLOUR`, used by nothing else).
const BAR_LINE: &str = "<line opacity=\"1\" stroke=\"#404040\"";

#[test]
fn error_bars_are_drawn_only_where_the_experiment_has_sigmas() {
    let plain = flown();
    let lines = |it: &ReportItem| -> Vec<usize> {
        let figs = render_all(it, "flown").expect("plots");
        assert_eq!(
            figs.iter().filter(|f| f.caption.contains("Bars:")).count(),
            if it.experiment.sigma_radial_m.is_some() {
                3
            } else {
                0
            }
        );
        figs.iter()
            .map(|f| f.svg.matches(BAR_LINE).count())
            .collect()
    };
    assert_eq!(lines(&plain), [0, 0, 0, 0], "no sigmas, no bars");
    let n = plain.experiment.times_s.len();
    let mut it = plain.clone();
    let mut radial = vec![0.004; n];
    radial[2] = f64::NAN; // a row without a sigma gets no bar
    it.experiment.sigma_radial_m = Some(radial);
    it.experiment.sigma_xyz_m = Some(vec![Vec3::new(0.003, 0.006, 0.002); n]);
    // Three lines a bar (stem and two caps): radial location (one sigma
    // missing), height, plan view (x and y); none in the 3D view.
    assert_eq!(lines(&it), [3 * (n - 1), 3 * n, 6 * n, 0]);
    let figs = render_all(&it, "flown").expect("plots");
    for f in &figs[..3] {
        assert!(f.svg.contains("measurement ±2σ"), "legend in {}", f.id);
    }
    let csvs = csv::item_csvs(&it);
    let exp = &csvs
        .iter()
        .find(|(n, _)| *n == csv::EXPERIMENT_CSV)
        .expect("csv")
        .1;
    assert!(exp
        .lines()
        .next()
        .is_some_and(|h| h.ends_with(",sigma_radial_location_m,sigma_x_m,sigma_y_m,sigma_z_m")));
    assert!(
        exp.lines()
            .nth(1)
            .is_some_and(|l| l.ends_with(",0.0040000,0.0030000,0.0060000,0.0020000")),
        "{exp}"
    );
}

#[test]
fn legends_go_to_the_emptiest_corner() {
    let pts: Vec<(f64, f64)> = (0..10)
        .map(|k| (f64::from(k) / 10.0, f64::from(k) / 10.0))
        .collect();
    // Data on the rising diagonal: the upper left is empty.
    let c = emptiest_corner(&pts, (0.0, 1.0), (0.0, 1.0));
    assert!(matches!(c, SeriesLabelPosition::UpperLeft), "{c:?}");
}
