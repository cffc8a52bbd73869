//! `fit`'s inputs, from the parsed [`Args`] to the [`Problem`]: the numeric
//! arguments checked, every input read once (the batch file, the flights'
//! vortex, the hanging tables), every path listed in one [`PathPlan`] and
//! checked before any work, and the free parameters, weights and force
//! models set on the problem.
//!
//! No thesis equation. Left to callers: running the fit and writing what
//! comes out ([`super::fit_output`]), which adds the fitted vortex files to
//! the plan once their names are known.

use super::exit::usage;
use super::exit::{Context, Result};
use super::fit::{Args, MAX_POSTERIOR_DRAWS, MAX_STARTS, MAX_STEPS};
use debristrack::aero::drag_fast::FastDragCurve;
use debristrack::equilibrium::rows::check_hang_geometry;
use debristrack::equilibrium::table::HangRow;
use debristrack::fit::data::{check_points, free_params, load_flights, load_hang, parse_bound};
use debristrack::fit::{recommended_free, Item, Problem, Weights};
use debristrack::io::batch::{read_batch, Batch};
use debristrack::io::PathPlan;
use debristrack::wind::VortexConfig;

/// What `fit` read: the items to fit and to predict, and what they came
/// from.
#[derive(Debug)]
pub struct FitInputs {
    /// Items fitted.
    pub items: Vec<Item>,
    /// Items predicted, never fitted (--predict).
    pub predict: Vec<Item>,
    /// One line per data source, for the report header and the fitted
    /// vortex's provenance.
    pub data: Vec<String>,
    /// The inputs and the main output, already checked.
    pub plan: PathPlan,
    /// The fitted experiment files (their hashes go into the provenance).
    pub fitted_files: Vec<std::path::PathBuf>,
    /// Launches to predict (--predict-launch).
    pub launches: Vec<debristrack::fit::launch::Launch>,
}

/// Refuse sigmas that are not positive and a number of starts outside
/// 1..=[`MAX_STARTS`].
pub fn check_numbers(a: &Args) -> Result<()> {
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
    if let Some(n) = a.posterior {
        if n == 0 || n > MAX_POSTERIOR_DRAWS {
            return Err(usage(format!(
                "--posterior must be 1..={MAX_POSTERIOR_DRAWS} draws, not {n}"
            )));
        }
        if a.steps < 10 || a.steps > MAX_STEPS {
            return Err(usage(format!(
                "--steps must be 10..={MAX_STEPS}, not {}",
                a.steps
            )));
        }
    }
    if a.walkers % 2 == 1 || a.walkers > 10_000 {
        return Err(usage(format!(
            "--walkers must be even and at most 10000 (0: the default), not {}",
            a.walkers
        )));
    }
    if a.starts == 0 || a.starts > MAX_STARTS {
        return Err(usage(format!(
            "--starts must be 1..={MAX_STARTS} (each start is a whole fit), not {}",
            a.starts
        )));
    }
    Ok(())
}

/// Read the batch (once), check the plan of paths, then read the vortex and
/// every item. An unreadable batch is reported after the plan check and the
/// vortex, so the plan protects the other inputs even then.
pub fn read_inputs(a: &Args) -> Result<FitInputs> {
    let batch = a.batch.as_ref().map(|path| (path, read_batch(path)));
    let plan = plan_paths(a, batch.as_ref().and_then(|(_, b)| b.as_ref().ok()))?;
    let mut items: Vec<Item> = Vec::new();
    let mut data = Vec::new();
    let mut fitted_files = Vec::new();
    if let Some((path, batch)) = batch {
        let vortex = VortexConfig::read_source(&a.vortex)?;
        let batch = batch?;
        data.push(format!("batch file {}", path.display()));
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
        fitted_files.extend(batch.experiments.iter().map(|e| e.file.clone()));
        items.extend(load_flights(&batch, &vortex)?);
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
    let launches = match &a.predict_launch {
        Some(p) => {
            data.push(format!("launches predicted (no data) {}", p.display()));
            debristrack::fit::launch::read_launches(p)?
        }
        None => Vec::new(),
    };
    Ok(FitInputs {
        items,
        predict,
        data,
        plan,
        fitted_files,
        launches,
    })
}

/// The problem of fitting `items`: the free parameters (--free, or the
/// recommended set, named on stderr) with their bounds, the weights, the
/// force models, and every hanging row's geometry checked.
pub fn build_problem(a: &Args, items: Vec<Item>, predict: &[Item]) -> Result<Problem> {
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
    if let Some((i, dup)) = names
        .iter()
        .enumerate()
        .find(|(i, n)| names[..*i].contains(n))
    {
        return Err(usage(format!(
            "--free names `{dup}` twice (entries {} and {}): free each parameter once",
            names.iter().position(|n| n == dup).map_or(0, |k| k + 1),
            i + 1
        )));
    }
    let bounds = a
        .bound
        .iter()
        .map(|b| parse_bound(b))
        .collect::<Result<Vec<_>, _>>()?;
    let all: Vec<Item> = items.iter().chain(predict).cloned().collect();
    let free = free_params(&names, &bounds, &all)?;
    check_points(&items, free.len())?;
    let mut problem = Problem::new(items, free);
    problem.weights = Weights {
        position_m: a.sigma_position,
        final_time_s: a.sigma_final_time,
        final_velocity_mps: a.sigma_final_velocity,
        hang_radius_m: a.sigma_hang_radius,
    };
    let forces = a.forces.settings();
    problem.drag = FastDragCurve::new(forces.drag_curve()?.as_ref());
    problem.coefficients = forces.cylinder_table()?;
    problem.pressure_force = !a.forces.no_pressure_force;
    problem.suspension_height_m = a.vortices.suspension_height;
    for item in &problem.items {
        if let Item::Hang(h) = item {
            // The item's name gives the file and line.
            let row = HangRow { line: 0, ..h.row };
            check_hang_geometry(&row, problem.suspension_height_m)
                .with_context(|| h.name.clone())?;
        }
    }
    Ok(problem)
}

/// What `fit` reads (the vortex, the batch and every file it names, the
/// tables, the vortex folder, the force tables) and its main output,
/// checked. `batch` is the batch file already read; when it could not be
/// read, the plan holds the file alone (its error comes later).
fn plan_paths(a: &Args, batch: Option<&Batch>) -> Result<PathPlan> {
    let mut plan = PathPlan::new();
    plan.read_source(&a.vortex).write(a.output.as_ref());
    if let Some(b) = &a.batch {
        plan.read(b);
    }
    for e in batch.iter().flat_map(|b| &b.experiments) {
        plan.read(&e.file).read_opt(e.case.as_ref());
    }
    for t in a.hang.iter().chain(&a.predict) {
        plan.read(t);
    }
    plan.read_opt(a.predict_launch.as_ref());
    a.vortices.add_inputs(&mut plan);
    a.forces.settings().add_inputs(&mut plan);
    if let Some(w) = a.write_vortex.as_ref().filter(|w| !w.is_dir()) {
        plan.clone().write(Some(w)).check()?;
    }
    plan.check()?;
    Ok(plan)
}
