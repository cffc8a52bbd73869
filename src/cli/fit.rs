//! `debristrack fit`: learn the unmeasured vortex parameters from measured
//! flights and hanging tables, with standard errors and cross-validation.

use super::exit::usage;
use super::model_args::{ForceArgs, HangVortexArgs, PRINTED_VORTEX};
use anyhow::{Context, Result};
use clap::ValueEnum;
use debristrack::aero::drag_fast::FastDragCurve;
use debristrack::aero::DragCurve;
use debristrack::equilibrium::rows::check_hang_geometry;
use debristrack::equilibrium::table::HangRow;
use debristrack::fit::data::{check_points, free_params, load_flights, load_hang, parse_bound};
use debristrack::fit::problem::Weights;
use debristrack::fit::vortex_out::{fitted_vortex_text, Provenance};
use debristrack::fit::write::{csv, json, markdown, mean_abs_percent, table_rows, TableRow};
use debristrack::fit::{
    recommended_free, run_fit, FitGroup, FitOptions, FitReport, FitRequest, Item, Problem,
};
use debristrack::io::batch::read_batch;
use debristrack::io::CalibrationSource;
use debristrack::io::{Output, PathPlan};
use debristrack::units::parse_length_m;
use debristrack::wind::VortexConfig;
use std::path::{Path, PathBuf};

/// Most starts of one fit: each is a whole Levenberg-Marquardt run, so
/// the run time grows with it.
pub const MAX_STARTS: usize = 200;

/// Output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FitFormat {
    /// Markdown: parameters, correlations, warnings, residual tables.
    Md,
    /// CSV: the residual table (one row per frame quantity or hanging row).
    Csv,
    /// JSON: everything.
    Json,
}

/// Cross-validation scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CrossValidate {
    /// Leave one out: each experiment (flights) or row (hanging tables) is
    /// predicted by a fit made without it.
    Loo,
}

/// Estimate the parts of the vortex the study measured but did not print
/// (Vz, the low-swirl profiles, the drag it flew with) from experiments, by
/// bounded Levenberg-Marquardt least squares from several starts.
///
/// Data: flights from a batch file (--batch, as `report --batch`; each
/// entry needs its case, and may give final_time_s and final_velocity_mps,
/// the measured landing time and speed, which become residuals too), and
/// hanging tables (--hang, shaped like the study's Tables 3.2 and 3.3; each
/// row in the --vortex-dir file of its swirl ratio, with the row's Vmax).
/// Residuals are (predicted - measured) / sigma at the experimental frame
/// times: x, y, z for a track, the radial location for a bare series. After
/// a simulated landing the object stays where it landed, so a model that
/// lands early pays for every frame it misses.
///
/// Parameters (--free; without it the recommended set for the data is used
/// and named on stderr): rc, vmax, decay_exponent, floor_layer_m,
/// vr_scale_1..vr_scale_4, updraft_mps, updraft_radius_m, updraft_width_m,
/// updraft_depth_m, updraft_peak_m, cd_scale. Each has physical default
/// bounds (printed in the report); --bound NAME=MIN:MAX narrows them.
///
/// The report gives each estimate with its standard error (scaled by the
/// residuals' spread), the correlation matrix, warnings for parameters the
/// data cannot determine or that end on a bound, and the residual tables
/// with the starting values, fitted (in-sample) and, with --cross-validate
/// loo, left out. --predict TABLE.csv adds rows that are predicted, never
/// fitted (e.g. fit on the spheres, predict the cylinders). --write-vortex
/// writes the fitted vortex file with its provenance, for simulate,
/// compare, report and hang.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  debristrack fit --batch samples/thesis/tests.toml --cross-validate loo\n  debristrack fit --batch samples/thesis/tests.toml --free updraft_mps,updraft_radius_m --write-vortex my-vortex.toml\n  debristrack fit --hang samples/thesis/hang-spheres.csv --per-swirl --cross-validate loo --format csv\n  debristrack fit --hang samples/thesis/hang-spheres.csv --per-swirl --predict samples/thesis/hang-cylinders.csv"
)]
pub struct Args {
    /// Measured flights: a batch TOML (as `report --batch`).
    #[arg(long, value_name = "FILE.toml")]
    pub batch: Option<PathBuf>,
    /// A hanging table to fit (repeatable).
    #[arg(long, value_name = "TABLE.csv")]
    pub hang: Vec<PathBuf>,
    /// A hanging table to predict, not fit (repeatable).
    #[arg(long, value_name = "TABLE.csv")]
    pub predict: Vec<PathBuf>,
    /// Free parameters, comma-separated (default: the recommended set).
    #[arg(long, value_name = "P1,P2", value_delimiter = ',')]
    pub free: Vec<String>,
    /// Narrow a parameter's bounds, NAME=MIN:MAX (repeatable).
    #[arg(long, value_name = "NAME=MIN:MAX")]
    pub bound: Vec<String>,
    /// Fit each swirl ratio of the hanging rows on its own.
    #[arg(long)]
    pub per_swirl: bool,
    /// Use only hanging rows at this swirl ratio.
    #[arg(long)]
    pub swirl: Option<f64>,
    /// Cross-validate.
    #[arg(long, value_enum)]
    pub cross_validate: Option<CrossValidate>,
    /// Vortex of the flights.
    /// A TOML file or `built-in:NAME` (default: the shipped as-printed
    /// Vane-5 vortex).
    #[arg(long, value_name = "V.toml", default_value = PRINTED_VORTEX, value_parser = debristrack::io::parse_source)]
    pub vortex: debristrack::io::CalibrationSource,
    #[command(flatten)]
    pub vortices: HangVortexArgs,
    #[command(flatten)]
    pub forces: ForceArgs,
    /// Number of starts (the file's values, then random points inside the
    /// bounds), at most 200.
    #[arg(long, default_value_t = debristrack::fit::solve::DEFAULT_STARTS)]
    pub starts: usize,
    /// Seed of the random starts.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Sigma of a tracked position or radial location (weights its residual).
    #[arg(long, default_value = "10mm", value_parser = parse_length_m)]
    pub sigma_position: f64,
    /// Sigma of a landing time, s.
    #[arg(long, default_value_t = debristrack::fit::problem::DEFAULT_SIGMA_FINAL_TIME_S)]
    pub sigma_final_time: f64,
    /// Sigma of a landing speed, m/s.
    #[arg(long, default_value_t = debristrack::fit::problem::DEFAULT_SIGMA_FINAL_VELOCITY_MPS)]
    pub sigma_final_velocity: f64,
    /// Sigma of a hanging radius.
    #[arg(long, default_value = "10mm", value_parser = parse_length_m)]
    pub sigma_hang_radius: f64,
    /// Write the fitted vortex file here (a folder when fitting per swirl).
    #[arg(long, value_name = "OUT.toml")]
    pub write_vortex: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = FitFormat::Md)]
    pub format: FitFormat,
    /// Output file (default: standard output).
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: Option<PathBuf>,
}

/// Run `fit`.
pub fn run(a: Args) -> Result<()> {
    for (name, v) in [
        ("--sigma-position", a.sigma_position),
        ("--sigma-final-time", a.sigma_final_time),
        ("--sigma-final-velocity", a.sigma_final_velocity),
        ("--sigma-hang-radius", a.sigma_hang_radius),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(usage(format!(
                "{name} must be a positive number, not {}",
                debristrack::value_text::show_value(v)
            )));
        }
    }
    if a.starts == 0 || a.starts > MAX_STARTS {
        return Err(usage(format!(
            "--starts must be 1..={MAX_STARTS} (each start is a whole fit), not {}",
            a.starts
        )));
    }
    let plan = plan_paths(&a)?;
    let mut items: Vec<Item> = Vec::new();
    let mut data = Vec::new();
    let flight_vortex = if a.batch.is_some() {
        Some(VortexConfig::read_source(&a.vortex)?)
    } else {
        None
    };
    if let (Some(b), Some(v)) = (&a.batch, &flight_vortex) {
        let batch = read_batch(b)?;
        data.push(format!("batch file {}", b.display()));
        for e in &batch.experiments {
            data.push(format!(
                "experiment {}{}{}",
                e.file.display(),
                e.final_time_s
                    .map_or(String::new(), |t| format!(", final time {t} s")),
                e.final_velocity_mps
                    .map_or(String::new(), |v| format!(", final velocity {v} m/s"))
            ));
        }
        items.extend(load_flights(&batch, v)?);
    }
    for t in &a.hang {
        items.extend(load_hang(t, &a.vortices.vortex_dir, a.swirl)?);
        data.push(format!("hanging table {}", t.display()));
    }
    let mut predict = Vec::new();
    for t in &a.predict {
        predict.extend(load_hang(t, &a.vortices.vortex_dir, a.swirl)?);
        data.push(format!("predicted (not fitted) table {}", t.display()));
    }
    if items.is_empty() {
        return Err(usage(
            "no data: give --batch FILE.toml (flights) and/or --hang TABLE.csv",
        ));
    }
    let has_flights = items.iter().any(|i| matches!(i, Item::Flight(_)));
    let names: Vec<String> = if a.free.is_empty() {
        let rec: Vec<String> = recommended_free(has_flights)
            .iter()
            .map(|s| s.to_string())
            .collect();
        errln!(
            "fit: no --free given; freeing the recommended set for {}: {}",
            if has_flights {
                "flights"
            } else {
                "hanging tables"
            },
            rec.join(",")
        );
        rec
    } else {
        a.free.iter().map(|s| s.trim().to_string()).collect()
    };
    let bounds = a
        .bound
        .iter()
        .map(|b| parse_bound(b))
        .collect::<Result<Vec<_>, _>>()?;
    let all: Vec<Item> = items.iter().chain(&predict).cloned().collect();
    let free = free_params(&names, &bounds, &all)?;
    check_points(&items, free.len())?;
    let mut problem = Problem::new(items, free);
    problem.weights = Weights {
        position_m: a.sigma_position,
        final_time_s: a.sigma_final_time,
        final_velocity_mps: a.sigma_final_velocity,
        hang_radius_m: a.sigma_hang_radius,
    };
    problem.drag = FastDragCurve::new(a.forces.drag_curve()?.as_ref());
    problem.coefficients = a.forces.cylinder_table()?;
    problem.pressure_force = !a.forces.no_pressure_force;
    problem.suspension_height_m = a.vortices.suspension_height;
    for item in &problem.items {
        if let debristrack::fit::problem::Item::Hang(h) = item {
            // The item's name gives the file and line.
            let row = HangRow { line: 0, ..h.row };
            check_hang_geometry(&row, problem.suspension_height_m)
                .with_context(|| h.name.clone())?;
        }
    }
    let options = FitOptions {
        starts: a.starts,
        seed: a.seed,
    };
    let report = run_fit(FitRequest {
        problem,
        per_swirl: a.per_swirl,
        cross_validate: a.cross_validate.is_some(),
        predict,
        options,
    })?;
    let header = header_lines(&a, &report, &data);
    print_summary(&report);
    let text = match a.format {
        FitFormat::Md => markdown(&report, &header),
        FitFormat::Csv => csv(&report).map_err(usage)?,
        FitFormat::Json => json(&report, &header),
    };
    if let Some(dest) = &a.write_vortex {
        write_vortices(dest, &report, &data, &plan)?;
    }
    let mut out = Output::create(a.output.as_deref())?;
    out.writer().write_all(text.as_bytes())?;
    out.finish()?;
    Ok(())
}

fn header_lines(a: &Args, report: &FitReport, data: &[String]) -> Vec<String> {
    let p = &report.problem;
    let mut h: Vec<String> = data.iter().map(|d| format!("data: {d}")).collect();
    if a.batch.is_some() {
        h.push(format!("flights' vortex: {}", a.vortex));
    }
    if !a.hang.is_empty() {
        h.push(format!(
            "hanging rows' vortices: the files of {} by swirl ratio; suspension point {} m above the floor",
            a.vortices.vortex_dir.display(),
            a.vortices.suspension_height
        ));
    }
    h.push(format!(
        "objective: sum of ((predicted - measured) / sigma)^2; sigmas: position {} m, final time {} s, final velocity {} m/s, hanging radius {} m",
        p.weights.position_m, p.weights.final_time_s, p.weights.final_velocity_mps, p.weights.hang_radius_m
    ));
    h.push(format!(
        "free: {}",
        p.free
            .iter()
            .map(|f| format!("{} in {}..{}", f.spec.name, f.min, f.max))
            .collect::<Vec<_>>()
            .join(", ")
    ));
    h.push(format!(
        "solver: Levenberg-Marquardt (levenberg-marquardt crate), bounds by a sine transform, {} starts (the file's values, then seeded random points, seed {}), forward-difference Jacobian",
        report.options.starts, report.options.seed
    ));
    h.push(format!(
        "force model: sphere drag {}; {}; {}; flights: adaptive Dormand-Prince, 3 s limit, exact wind",
        p.drag.describe(),
        p.coefficients.describe(),
        if p.pressure_force { "pressure force on" } else { "pressure force off" }
    ));
    h.push(format!(
        "cross-validation: {}",
        if report.cross_validated {
            "leave one out (each experiment or hanging row predicted by a fit without it)"
        } else {
            "none (give --cross-validate loo)"
        }
    ));
    h.push(format!("debristrack {}", env!("CARGO_PKG_VERSION")));
    h
}

fn print_summary(report: &FitReport) {
    let rows = table_rows(report);
    for g in &report.groups {
        let r = &g.result;
        let est: Vec<String> = report
            .problem
            .free
            .iter()
            .enumerate()
            .map(|(k, f)| {
                format!(
                    "{} = {:.4}{}",
                    f.spec.name,
                    r.params[k],
                    r.std_errors[k].map_or(" (no std error)".into(), |e| format!(" +- {e:.4}"))
                )
            })
            .collect();
        errln!(
            "fit [{}]: {}; cost {:.3} -> {:.3}",
            g.label,
            est.join(", "),
            r.initial_cost,
            r.cost
        );
        for w in &r.warnings {
            errln!("  warning: {w}");
        }
        let mine = fitted_rows(&rows, g);
        errln!(
            "  mean |% diff|: starting values {}, fitted (in-sample) {}, leave-one-out {}",
            percent_text(mean_abs_percent(&mine, |t| Some(t.default)), 1),
            percent_text(mean_abs_percent(&mine, |t| Some(t.fitted)), 1),
            percent_text(mean_abs_percent(&mine, |t| t.loo), 1)
        );
    }
}

/// The fitted (not predicted) rows of group `g`.
fn fitted_rows<'a>(rows: &'a [TableRow], g: &FitGroup) -> Vec<&'a TableRow> {
    rows.iter()
        .filter(|t| t.group == g.label && t.role == "fitted")
        .collect()
}

/// `x` as a percentage with `decimals` decimals, or "-".
fn percent_text(x: Option<f64>, decimals: usize) -> String {
    x.map_or("-".into(), |x| format!("{x:.decimals$} %"))
}

/// Write the fitted vortex file(s): one per group, each from its own base file.
/// Every file is checked against `plan` (inputs, the main output) before
/// any is written.
fn write_vortices(dest: &Path, report: &FitReport, data: &[String], plan: &PathPlan) -> Result<()> {
    let several = report.groups.len() > 1;
    let rows = table_rows(report);
    let mut files: Vec<(PathBuf, String)> = Vec::new();
    for g in &report.groups {
        let Some(&first) = g.items.first() else {
            continue;
        };
        let base = report.problem.items[first].vortex();
        let source = base.source();
        let stem = source
            .as_ref()
            .map_or("vortex".into(), CalibrationSource::stem);
        let (src, text) = match source {
            Some(CalibrationSource::File(p)) => {
                let text = debristrack::io::bounded::read_text(&p)
                    .with_context(|| format!("reading {}", p.display()))?;
                (p, text)
            }
            Some(s @ CalibrationSource::Builtin(f)) => (s.path_for_errors(), f.text.to_string()),
            None => {
                return Err(usage(
                    "the starting vortex came from no file; nothing to rewrite",
                ))
            }
        };
        let src = src.as_path();
        let mine = fitted_rows(&rows, g);
        let prov = Provenance {
            data: data.to_vec(),
            objective: format!(
                "least squares of (predicted - measured)/sigma, sigmas position {} m, final time {} s, final velocity {} m/s, hanging radius {} m; group {}",
                report.problem.weights.position_m, report.problem.weights.final_time_s,
                report.problem.weights.final_velocity_mps, report.problem.weights.hang_radius_m, g.label
            ),
            in_sample: vec![format!(
                "mean |% diff| fitted {} (in-sample, not a validation)",
                percent_text(mean_abs_percent(&mine, |t| Some(t.fitted)), 2)
            )],
            cross_validation: match mean_abs_percent(&mine, |t| t.loo) {
                Some(x) => vec![format!("leave-one-out mean |% diff| {x:.2} %")],
                None => vec!["not run".into()],
            },
            warnings: g.result.warnings.clone(),
        };
        let out_text = fitted_vortex_text(
            src,
            &text,
            base,
            &report.problem,
            &g.result.params,
            &g.result.std_errors,
            &prov,
        )?;
        let path = if several || dest.is_dir() {
            dest.join(format!("{stem}-fitted.toml"))
        } else {
            dest.to_path_buf()
        };
        if path == src {
            return Err(usage(format!(
                "{}: would overwrite the starting vortex file",
                path.display()
            )));
        }
        files.push((path, out_text));
    }
    let mut plan = plan.clone();
    for (path, _) in &files {
        plan.write(Some(path));
    }
    plan.check()?;
    for (path, text) in &files {
        let mut out = Output::create(Some(path))?;
        out.writer().write_all(text.as_bytes())?;
        out.finish()?;
        errln!("fit: wrote {}", path.display());
    }
    Ok(())
}

/// What `fit` reads (the vortex, the batch and every file it names, the
/// tables, the vortex folder, the force tables) and its main output.
fn plan_paths(a: &Args) -> Result<PathPlan> {
    let mut plan = PathPlan::new();
    plan.read_source(&a.vortex).write(a.output.as_ref());
    if let Some(b) = &a.batch {
        plan.read(b);
        if let Ok(batch) = read_batch(b) {
            for e in &batch.experiments {
                plan.read(&e.file).read_opt(e.case.as_ref());
            }
        }
    }
    for t in a.hang.iter().chain(&a.predict) {
        plan.read(t);
    }
    a.vortices.add_inputs(&mut plan);
    a.forces.add_inputs(&mut plan);
    if let Some(w) = a.write_vortex.as_ref().filter(|w| !w.is_dir()) {
        plan.clone().write(Some(w)).check()?;
    }
    plan.check()?;
    Ok(plan)
}
