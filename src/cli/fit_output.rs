//! What `fit` says and writes once the fit is done: the report's header
//! lines (data, models, weights, solver, cross-validation), the per-group
//! summary on stderr, and the fitted vortex files with their provenance,
//! every one checked against the run's [`PathPlan`] before any is written.
//!
//! No thesis equation. Left to callers: rendering the report itself
//! ([`debristrack::fit::write`]) and writing it to the main output.

use super::exit::usage;
use super::exit::{Context, Result};
use super::fit::Args;
use debristrack::aero::DragCurve;
use debristrack::fit::table::{mean_abs_percent, table_rows, TableRow};
use debristrack::fit::vortex_out::{fitted_vortex_text, PosteriorOut, Provenance};
use debristrack::fit::{FitGroup, FitReport};
use debristrack::io::CalibrationSource;
use debristrack::io::{Output, PathPlan};
use std::path::{Path, PathBuf};

/// The report's header: the data, the vortices, the objective and its
/// sigmas, the free parameters with their bounds, the solver, the force
/// model, the cross-validation and the version.
pub fn header_lines(a: &Args, report: &FitReport, data: &[String]) -> Vec<String> {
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
        "solver: Levenberg-Marquardt (levenberg-marquardt crate), bounds by a sine transform, {} starts in parallel (the file's values, then scrambled-Sobol quasi-random points over the priors that keep their constraints, seed {}), forward-difference Jacobian; converged starts grouped into basins",
        report.options.starts, report.options.seed
    ));
    for f in &p.free {
        h.push(format!("prior: {}", f.prior.describe()));
    }
    if let Some(c) = &p.constraints {
        h.extend(
            c.describe_constraints()
                .into_iter()
                .map(|l| format!("prior {l}")),
        );
    }
    h.push(format!("likelihood: {}", report.noise.describe()));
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

/// On stderr, per group: each estimate with its standard error, the cost
/// before and after, the warnings, and the mean |% diff| at the starting
/// values, fitted and left out.
pub fn print_summary(report: &FitReport) {
    let rows = table_rows(report);
    for g in &report.groups {
        let r = &g.result;
        errln!(
            "fit [{}]: {}; cost {:.3} -> {:.3}",
            g.label,
            debristrack::fit::basin_text::describe_estimates(
                &report.problem.free,
                &r.params,
                &r.std_errors
            ),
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

/// On stderr, per group: the basins, the launch predictions with their
/// disagreement warnings, and the posterior's diagnostics.
pub fn print_basins(report: &FitReport) {
    use debristrack::fit::basin_text::{basin_lines, launch_lines, posterior_lines};
    for g in &report.groups {
        for l in basin_lines(report, g)
            .into_iter()
            .chain(posterior_lines(report, g))
            .chain(launch_lines(report, g))
        {
            errln!("{l}");
        }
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
pub fn write_vortices(
    dest: &Path,
    report: &FitReport,
    data: &[String],
    fitted_files: &[PathBuf],
    plan: &PathPlan,
) -> Result<()> {
    use debristrack::fit::basin_text::{basin_lines, posterior_lines};
    let mut hashes = Vec::new();
    for f in fitted_files {
        let bytes = debristrack::io::bounded::read_text(f)
            .with_context(|| format!("reading {}", f.display()))?;
        hashes.push(blake3::hash(bytes.as_bytes()).to_hex().to_string());
    }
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
        let posterior_out = g.posterior.as_ref().map(|p| PosteriorOut {
            parameters: report
                .problem
                .free
                .iter()
                .map(|f| f.spec.name.clone())
                .collect(),
            draws: p.draws.clone(),
            converged: p.diagnostics.converged,
            sampler: p.describe(),
            notes: posterior_lines(report, g),
        });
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
            extra: vec![
                ("fitted_data_blake3".into(), hashes.clone()),
                (
                    "starts".into(),
                    vec![format!(
                        "{} starts (the file's values, then scrambled Sobol points over the priors), seed {}",
                        report.options.starts, report.options.seed
                    )],
                ),
                ("basins".into(), basin_lines(report, g)),
                (
                    "priors".into(),
                    report.problem.free.iter().map(|f| f.prior.describe()).collect(),
                ),
                ("sampler".into(), posterior_lines(report, g)),
            ],
            posterior: posterior_out,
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
