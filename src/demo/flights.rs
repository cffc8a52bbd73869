//! The demo's flights and equilibria: the study's Tests 1 and 2 and the
//! synthetic free flight compared with the simulator (fitted and as-printed
//! vortex, a turbulent band for the fitted one), and the hanging-object
//! tables solved in the as-printed and the fitted low-swirl vortices.
//!
//! No thesis equation of its own.

use super::{usage, Result};
use crate::equilibrium::rows::{solve_rows, HangRowsConfig, HangRun};
use crate::equilibrium::table::read_hang_table;
use crate::equilibrium::DEFAULT_SUSPENSION_HEIGHT_M;
use crate::flight::settings::{FlightSettings, ForceSettings, ObjectSettings, DEFAULT_VORTEX_DIR};
use crate::io::{parse_source, Output};
use std::path::Path;

/// Every row of `table` solved in the vortices of `vortex_dir`, with the
/// default forces and suspension height (as `hang --table` alone).
fn solve_table(table: &Path, vortex_dir: &Path) -> Result<HangRun> {
    let config = HangRowsConfig::with_forces(
        read_hang_table(table)?,
        vortex_dir.to_path_buf(),
        DEFAULT_SUSPENSION_HEIGHT_M,
        &ForceSettings::default(),
    )?
    .with_table(Some(table.to_path_buf()));
    Ok(solve_rows(&config)?)
}

/// The as-printed vortex, compared beside the default (fitted) one.
const PRINTED_VORTEX: &str = crate::flight::settings::PRINTED_VORTEX;

/// The low-swirl vortices fitted to Tables 3.2 and 3.3 per swirl ratio
/// (shipped in the binary).
const FITTED_LOW_SWIRL_DIR: &str = "built-in:calibration/fitted";

/// The title of the demo's synthetic free flight: made by the simulator
/// from the Test 2 case, rendered, tracked, and flown again (its own
/// title, not the case's, which names the study's Test 2).
const SIMFLIGHT_TITLE: &str =
    "Synthetic free flight: the Test 2 sphere simulated, rendered and tracked";

/// Members of the demo's turbulent ensembles.
const DEMO_ENSEMBLE: usize = 300;

/// Write `text` to `path` atomically.
fn write_text(path: &Path, text: &str) -> Result<()> {
    let mut o = Output::create(Some(path))?;
    o.writer().write_all(text.as_bytes())?;
    o.finish()?;
    Ok(())
}

/// The study's Tests 1 and 2 against the simulator (with an ensemble band),
/// and the synthetic free flight made by the simulator, tracked and compared.
pub(super) fn compare_experiments(
    samples: &Path,
    out: &Path,
    warnings: &mut Vec<String>,
) -> Result<(Vec<String>, Vec<crate::compare::CompareRun>)> {
    use crate::compare::format::markdown;
    use crate::compare::job::build_comparison;
    use crate::compare::MeasuredFinals;
    let mut lines = Vec::new();
    let mut runs = Vec::new();
    let thesis = samples.join("thesis");
    let sim_track = out.join("simflight-track.csv");
    let printed = Some(PRINTED_VORTEX);
    let cases = [
        (
            "test1",
            thesis.join("test1.csv"),
            thesis.join("test1.toml"),
            true,
            None,
            None,
        ),
        (
            "test1-printed",
            thesis.join("test1.csv"),
            thesis.join("test1.toml"),
            false,
            printed,
            None,
        ),
        (
            "test2",
            thesis.join("test2.csv"),
            thesis.join("test2.toml"),
            true,
            None,
            None,
        ),
        (
            "test2-printed",
            thesis.join("test2.csv"),
            thesis.join("test2.toml"),
            false,
            printed,
            None,
        ),
        // Made by the simulator in the as-printed vortex: flown in it again.
        (
            "simflight",
            sim_track,
            thesis.join("test2.toml"),
            false,
            printed,
            Some(SIMFLIGHT_TITLE),
        ),
    ];
    // The study's finals (measured landing time and speed) from its batch.
    let batch = crate::io::batch::read_batch(&thesis.join("tests.toml"))
        .map_err(|e| usage(e.to_string()))?;
    let finals_of = |exp: &Path| {
        batch
            .experiments
            .iter()
            .find(|e| e.file == exp)
            .map_or(MeasuredFinals::default(), |e| MeasuredFinals {
                time_s: e.final_time_s,
                velocity_mps: e.final_velocity_mps,
            })
    };
    for (name, exp, case, band, vortex, title) in cases {
        let mut settings = FlightSettings {
            object: ObjectSettings::from_case(case),
            ..FlightSettings::default()
        };
        if let Some(v) = vortex {
            settings.model.vortex = parse_source(v).map_err(usage)?;
        }
        if band {
            settings.ensemble.members = Some(DEMO_ENSEMBLE);
            settings.ensemble.seed = 1;
        }
        let run = build_comparison(
            name,
            &exp,
            &settings,
            finals_of(&exp),
            &crate::sim::no_progress,
        )?;
        warnings.extend(crate::compare::job::unconverged_warning(&run).map(String::from));
        let mut run = run;
        if let Some(t) = title {
            run.name = t.to_string();
        }
        if vortex.is_some() {
            run.name = format!("{} [as-printed vortex]", run.name);
        }
        let path = out.join(format!("{name}-compare.md"));
        write_text(&path, &markdown(&run))?;
        let c = &run.comparison;
        lines.push(format!(
            "{name} ({}): mean |% diff| {:.1} % (study {}), final time {:.3} s vs {:.3} s {} ({:+.1} %){} -> {}",
            run.fit_role.map_or("-", |r| r.label()),
            c.mean_abs_percent,
            c.thesis_mean_abs_percent
                .map_or("-".into(), |t| format!("{t:.1} %")),
            c.final_time.numerical,
            c.final_time.experimental,
            if c.final_time.measured {
                "measured"
            } else {
                "last frame"
            },
            c.final_time.percent,
            c.band_coverage.map_or(String::new(), |v| format!(
                ", {:.0} % of points in the 5-95 % band",
                v * 100.0
            )),
            path.display()
        ));
        runs.push(run);
    }
    Ok((lines, runs))
}

/// The study's hanging-object tables solved for their equilibria.
pub(super) fn hang_tables(samples: &Path, out: &Path) -> Result<Vec<String>> {
    let mut lines = Vec::new();
    // As printed (the default folder), then the low-swirl vortices fitted
    // to both tables (in-sample: see the README for the cross-validated figures).
    for (dir, suffix, note) in [
        (DEFAULT_VORTEX_DIR, "", "as-printed low-swirl vortices"),
        (
            FITTED_LOW_SWIRL_DIR,
            "-fitted",
            "fitted low-swirl vortices, in-sample",
        ),
    ] {
        for name in ["hang-spheres", "hang-cylinders"] {
            let table = samples.join("thesis").join(format!("{name}.csv"));
            let run = solve_table(&table, Path::new(dir))?;
            let solved = &run.solved;
            let path = out.join(format!("{name}{suffix}.md"));
            write_text(
                &path,
                &crate::equilibrium::render::markdown_table(solved, &run.models),
            )?;
            let worst = solved.iter().map(|s| s.percent().abs()).fold(0.0, f64::max);
            lines.push(format!(
                "{name}{suffix}: {} rows, largest |% diff| of the equilibrium radius {worst:.1} % ({note}; study: 7.4 %; see README) -> {}",
                solved.len(),
                path.display()
            ));
        }
    }
    Ok(lines)
}
