//! A whole `fit` run: one fit per group of items (all items, or one group
//! per swirl ratio), the observations before and after, leave-one-out when
//! asked, and predictions of held-back tables (e.g. fit on the spheres,
//! predict the cylinders).
//!
//! Left to callers: rendering ([`super::write`]) and the vortex file
//! ([`super::vortex_out`]).

use super::cross::{leave_one_out, HeldOut};
use super::density::Noise;
use super::explore::{find_basins, Basin};
use super::launch::{
    disagreements, predict_from_draws, predict_launches, Launch, LaunchPrediction,
};
use super::problem::{Item, ItemEval, Problem};
use super::sample::{sample_posterior, PosteriorRun, SampleOptions};
use super::solve::{fit, FitOptions, FitResult};
use super::FitError;
use crate::equilibrium::rows::SWIRL_MATCH_TOL;

/// What to fit.
#[derive(Debug, Clone)]
pub struct FitRequest {
    /// Data, free parameters, weights, force model.
    pub problem: Problem,
    /// Fit each swirl ratio of the hanging rows on its own.
    pub per_swirl: bool,
    /// Run leave-one-out.
    pub cross_validate: bool,
    /// Items predicted, not fitted (by the group of their swirl ratio when
    /// fitting per swirl, else by the one fit).
    pub predict: Vec<Item>,
    /// Solver options.
    pub options: FitOptions,
    /// The likelihood's noise model (basins' evidence, sampler).
    pub noise: Noise,
    /// Launches without data to predict per basin (and from the posterior).
    pub launches: Vec<Launch>,
    /// Sample the posterior, when given.
    pub posterior: Option<SampleOptions>,
}

/// One group's fit.
#[derive(Debug, Clone)]
pub struct FitGroup {
    /// "all", or "swirl 0.08".
    pub label: String,
    /// Its swirl ratio, when fitted per swirl.
    pub swirl: Option<f64>,
    /// Items of the problem in the group.
    pub items: Vec<usize>,
    /// The fit.
    pub result: FitResult,
    /// Each item's observations with the starting values.
    pub before: Vec<ItemEval>,
    /// With the estimate.
    pub after: Vec<ItemEval>,
    /// Leave-one-out, when asked.
    pub held_out: Option<Vec<HeldOut>>,
    /// Predicted items (indices into [`FitReport::predicted`]) and their
    /// observations before and with the estimate.
    pub predictions: Vec<(usize, ItemEval, ItemEval)>,
    /// The distinct minima, best first.
    pub basins: Vec<Basin>,
    /// Each basin's predictions of the launches.
    pub launch_predictions: Vec<LaunchPrediction>,
    /// Launches on which basins of comparable evidence disagree.
    pub launch_warnings: Vec<String>,
    /// The posterior, when sampled.
    pub posterior: Option<PosteriorRun>,
    /// The posterior's predictions of the launches (basin index 0).
    pub posterior_launches: Vec<LaunchPrediction>,
}

/// A finished run.
#[derive(Debug, Clone)]
pub struct FitReport {
    /// The problem fitted.
    pub problem: Problem,
    /// The groups.
    pub groups: Vec<FitGroup>,
    /// The items predicted.
    pub predicted: Vec<Item>,
    /// Whether leave-one-out ran.
    pub cross_validated: bool,
    /// Solver options.
    pub options: FitOptions,
    /// The launches predicted.
    pub launches: Vec<Launch>,
    /// The noise model.
    pub noise: Noise,
}

/// Whether two items' swirl ratios (None: a flight) put them in one group.
fn same_group(a: Option<f64>, b: Option<f64>) -> bool {
    match (a, b) {
        (Some(a), Some(b)) => (a - b).abs() <= SWIRL_MATCH_TOL,
        (None, None) => true,
        _ => false,
    }
}

fn swirl_of(item: &Item) -> Option<f64> {
    match item {
        Item::Hang(h) => Some(h.row.swirl_ratio),
        Item::Flight(_) => None,
    }
}

/// Run `req`.
pub fn run_fit(req: FitRequest) -> Result<FitReport, FitError> {
    let problem = &req.problem;
    if problem.items.is_empty() {
        return Err(FitError::NoData);
    }
    let mut groups: Vec<(String, Option<f64>, Vec<usize>)> = Vec::new();
    if req.per_swirl {
        for (i, item) in problem.items.iter().enumerate() {
            let s = swirl_of(item);
            match groups.iter_mut().find(|g| same_group(g.1, s)) {
                Some(g) => g.2.push(i),
                None => groups.push((
                    s.map_or("flights".into(), |s| format!("swirl {s}")),
                    s,
                    vec![i],
                )),
            }
        }
    } else {
        groups.push(("all".into(), None, (0..problem.items.len()).collect()));
    }
    let mut out = Vec::with_capacity(groups.len());
    for (label, swirl, items) in groups {
        if let Some(why) = problem
            .constraints
            .as_ref()
            .filter(|c| c.continuity)
            .and_then(|_| {
                items
                    .iter()
                    .find_map(|&i| crate::wind::priors::continuity_break(problem.items[i].vortex()))
            })
        {
            return Err(FitError::Param {
                name: "priors.continuity".into(),
                reason: why,
            });
        }
        let mut result = fit(problem, &items, &req.options, None)?;
        if let Some(&first) = items.first() {
            let fitted = problem.vortex_at(problem.items[first].vortex(), &result.params);
            result.warnings.extend(fitted.flux_warning());
        }
        let before = items
            .iter()
            .map(|&i| problem.eval_item(i, &problem.initial(&[i])))
            .collect();
        let after = items
            .iter()
            .map(|&i| problem.eval_item(i, &result.params))
            .collect();
        let held_out = if req.cross_validate {
            Some(leave_one_out(
                problem,
                &items,
                &result.params,
                &req.options,
            )?)
        } else {
            None
        };
        let basins = find_basins(problem, &items, &result, req.noise);
        let has_flights = items
            .iter()
            .any(|&i| matches!(problem.items[i], Item::Flight(_)));
        let launch_predictions = if req.launches.is_empty() || !has_flights {
            Vec::new()
        } else {
            predict_launches(problem, &items, &basins, &req.launches, req.options.seed)?
        };
        let launch_warnings = disagreements(&basins, &req.launches, &launch_predictions);
        let posterior = match &req.posterior {
            Some(o) => Some(sample_posterior(problem, &items, &basins, o)?),
            None => None,
        };
        let posterior_launches = match &posterior {
            Some(p) if !req.launches.is_empty() && has_flights => {
                predict_from_draws(problem, &items, &p.draws, &req.launches, req.options.seed)?
            }
            _ => Vec::new(),
        };
        out.push(FitGroup {
            label,
            swirl,
            items,
            result,
            before,
            after,
            held_out,
            predictions: Vec::new(),
            basins,
            launch_predictions,
            launch_warnings,
            posterior,
            posterior_launches,
        });
    }
    // Predictions: evaluate each held-back item in a copy of the problem.
    let mut side = problem.clone();
    side.items = req.predict.clone();
    for (k, item) in req.predict.iter().enumerate() {
        let s = swirl_of(item);
        let g = if req.per_swirl {
            out.iter().position(|g| same_group(g.swirl, s))
        } else {
            Some(0)
        };
        let Some(g) = g else {
            let (path, line) = match item {
                Item::Hang(h) => (h.name.clone(), h.row.line),
                Item::Flight(f) => (f.name.clone(), 0),
            };
            return Err(FitError::NoGroupForSwirl {
                path: path
                    .rsplit_once(':')
                    .map_or(path.clone(), |p| p.0.to_string())
                    .into(),
                line,
                swirl: s.unwrap_or(f64::NAN),
                fitted: out
                    .iter()
                    .map(|g| g.label.clone())
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        };
        let before = side.eval_item(k, &side.initial(&[k]));
        let after = side.eval_item(k, &out[g].result.params);
        out[g].predictions.push((k, before, after));
    }
    Ok(FitReport {
        problem: req.problem,
        groups: out,
        predicted: req.predict,
        cross_validated: req.cross_validate,
        options: req.options,
        launches: req.launches,
        noise: req.noise,
    })
}
