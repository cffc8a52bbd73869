//! Predictions for launches that have no measurements: a launches file
//! (`fit --predict-launch FILE.toml`) and, per basin of a fit, each
//! launch's landing time and landing radial location with a Laplace band
//! (docs/design.md §15).
//!
//! ```toml
//! title = "Tests 3-6"          # optional
//! [[launch]]
//! name = "Test 3"              # optional: default the case's name
//! case = "test3.toml"          # object and start (relative to this file)
//! ```
//!
//! * **Point**: the flight at the basin's best point.
//! * **Band**: [`LAPLACE_DRAWS`] parameter vectors drawn from the basin's
//!   Laplace Gaussian, kept inside the bounds and constraints, flown
//!   ([`crate::flight::predictive`]); the 5 % and 95 % quantiles of the
//!   landing time and of the radial location at landing. A basin without
//!   a covariance has the point alone.
//! * **Disagreement**: two basins of comparable evidence
//!   ([`super::explore::COMPARABLE_LOG_EVIDENCE`]) where one's median
//!   landing time or landing radial location lies outside the other's
//!   5-95 % band disagree on that launch: the data cannot say which
//!   prediction holds ([`disagreements`]).
//!
//! Left to callers: printing ([`super::write`]) and the posterior's own
//! predictive bands ([`super::sample`]).

use super::explore::{comparable, Basin};
use super::problem::{Item, Problem};
use super::FitError;
use crate::flight::predictive::{run_predictive, PredictiveRequest};
use crate::flight::{Air, FlightModel};
use crate::io::batch::resolve_path;
use crate::io::toml_error::{parse_toml_file, read_toml_text};
use crate::object::case_toml::read_case;
use crate::object::{ObjectSpec, StartSpec};
use crate::rng::Rng;
use crate::sim::EnsembleSummary;
use crate::wind::VortexConfig;
use serde::Deserialize;
use std::path::Path;

/// Parameter vectors drawn per basin for its band.
pub const LAPLACE_DRAWS: usize = 24;
/// Time step of the predicted flights' output grid, s.
pub const PREDICTION_STEP_S: f64 = 0.01;
/// Basins predicted: the most probable ones (by Laplace mass, then cost).
pub const MAX_PREDICTED_BASINS: usize = 4;
/// Draws tried per draw kept (draws outside the bounds or constraints are
/// dropped).
const DRAW_TRIES: usize = 20;

/// One launch.
#[derive(Debug, Clone, PartialEq)]
pub struct Launch {
    /// Display name.
    pub name: String,
    /// The object.
    pub object: ObjectSpec,
    /// Its start, at rest.
    pub start: StartSpec,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LaunchFile {
    #[serde(default)]
    #[allow(dead_code)]
    title: Option<String>,
    #[serde(default)]
    launch: Vec<LaunchEntry>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LaunchEntry {
    name: Option<String>,
    case: std::path::PathBuf,
}

/// Read a launches file (module docs).
pub fn read_launches(path: &Path) -> Result<Vec<Launch>, FitError> {
    let text = read_toml_text(path).map_err(crate::io::batch::BatchError::from)?;
    let f: LaunchFile = parse_toml_file(path, &text).map_err(crate::io::batch::BatchError::from)?;
    if f.launch.is_empty() {
        return Err(FitError::NoLaunches {
            path: path.to_path_buf(),
        });
    }
    let base = path.parent().unwrap_or(Path::new(""));
    f.launch
        .into_iter()
        .map(|e| {
            let case = read_case(&resolve_path(base, &e.case))?;
            Ok(Launch {
                name: e
                    .name
                    .or(case.name)
                    .unwrap_or_else(|| e.case.display().to_string()),
                object: case.object,
                start: case.start,
            })
        })
        .collect()
}

/// What one basin predicts for one launch.
#[derive(Debug, Clone, PartialEq)]
pub struct LaunchPrediction {
    /// Index into the launches.
    pub launch: usize,
    /// Index into the basins.
    pub basin: usize,
    /// Landing time at the basin's best point, s (None: not landed within
    /// the time limit).
    pub landing_s: Option<f64>,
    /// Radial location at landing (or at the limit), m.
    pub landing_r_m: f64,
    /// 5, 50, 95 % of the landing time over the band's draws, s.
    pub landing_s_band: Option<[f64; 3]>,
    /// 5, 50, 95 % of the radial location at landing, m.
    pub landing_r_band: Option<[f64; 3]>,
    /// Draws flown for the band.
    pub draws: usize,
}

/// The flight model of `problem` (its integrator, drag, coefficients,
/// pressure force), for flying vortices that are not in its items.
pub fn flight_model(problem: &Problem) -> FlightModel {
    FlightModel {
        air: Air::default(),
        run: problem.run,
        drag: Box::new(problem.drag.clone()),
        coefficients: problem.coefficients.clone(),
        pressure_force: problem.pressure_force,
        turbulence: None,
        tabulate_wind: false,
        cd_scale: 1.0,
    }
}

/// The output grid of a prediction: 0 to the time limit.
pub fn prediction_times(problem: &Problem) -> Vec<f64> {
    let n = (problem.run.t_max_s / PREDICTION_STEP_S).ceil() as usize;
    (0..=n).map(|k| k as f64 * PREDICTION_STEP_S).collect()
}

/// Landing time (the first grid time by which `q` of the members have
/// landed) and radial location at the end, from an ensemble summary.
pub fn landing_quantiles(band: &EnsembleSummary) -> ([f64; 3], [f64; 3]) {
    let n = band.members.max(1) as f64;
    let at = |q: f64| {
        band.landed
            .iter()
            .position(|&l| l as f64 >= q * n)
            .map_or(f64::NAN, |k| band.times[k])
    };
    let last = band.quantiles.last().map(|q| q[0]).unwrap_or([f64::NAN; 5]);
    ([at(0.05), at(0.5), at(0.95)], [last[0], last[2], last[4]])
}

/// What every launch prediction of a problem flies with: the base vortex
/// (the first fitted flight's, the free parameters set per draw), the
/// flight model and the output grid.
pub struct LaunchSetting<'a> {
    /// The base vortex.
    pub base: &'a VortexConfig,
    /// The flight model ([`flight_model`]).
    pub model: FlightModel,
    /// The output grid ([`prediction_times`]).
    pub times: Vec<f64>,
}

impl<'a> LaunchSetting<'a> {
    /// The setting of `problem`'s items `subset` (an error without a
    /// flight among them).
    pub fn of(problem: &'a Problem, subset: &[usize]) -> Result<Self, FitError> {
        let base = subset
            .iter()
            .find_map(|&i| match problem.items.get(i)? {
                Item::Flight(f) => Some(&f.vortex),
                Item::Hang(_) => None,
            })
            .ok_or(FitError::LaunchWithoutFlights)?;
        Ok(LaunchSetting {
            base,
            model: flight_model(problem),
            times: prediction_times(problem),
        })
    }

    /// `launch` flown in each of `vortices`, summarised on the grid.
    pub fn fly(
        &self,
        launch: &Launch,
        vortices: &[VortexConfig],
        seed: u64,
    ) -> Result<EnsembleSummary, FitError> {
        Ok(run_predictive(
            &PredictiveRequest {
                object: launch.object,
                start: launch.start,
                vortices,
                model: &self.model,
                times: &self.times,
                seed,
            },
            &crate::sim::no_progress,
        )?)
    }
}

/// Draws from the basin's Laplace Gaussian inside the bounds and
/// constraints (at most [`LAPLACE_DRAWS`]; none without a covariance).
fn laplace_draws(problem: &Problem, subset: &[usize], basin: &Basin, seed: u64) -> Vec<Vec<f64>> {
    let Some(cov) = &basin.covariance else {
        return Vec::new();
    };
    let n = basin.params.len();
    let Some(chol) = nalgebra::Cholesky::new(cov.clone()) else {
        return Vec::new();
    };
    let l = chol.l();
    let mut rng = Rng::seed_from(seed);
    let mut out = Vec::new();
    for _ in 0..LAPLACE_DRAWS * DRAW_TRIES {
        if out.len() >= LAPLACE_DRAWS {
            break;
        }
        let z = nalgebra::DVector::from_fn(n, |_, _| rng.normal());
        let d = &l * z;
        let p: Vec<f64> = (0..n).map(|k| basin.params[k] + d[k]).collect();
        if problem.log_prior(subset, &p).is_finite() {
            out.push(p);
        }
    }
    out
}

/// Indices of the `k` most probable basins: by Laplace evidence, then
/// (those without) by cost.
pub fn most_probable(basins: &[Basin], k: usize) -> Vec<usize> {
    let mut order: Vec<usize> = (0..basins.len()).collect();
    order.sort_by(|&a, &b| {
        let za = basins[a].log_evidence.unwrap_or(f64::NEG_INFINITY);
        let zb = basins[b].log_evidence.unwrap_or(f64::NEG_INFINITY);
        zb.total_cmp(&za)
            .then(basins[a].cost.total_cmp(&basins[b].cost))
    });
    order.truncate(k);
    order
}

/// The most probable basins' predictions for every launch.
pub fn predict_launches(
    problem: &Problem,
    subset: &[usize],
    basins: &[Basin],
    launches: &[Launch],
    seed: u64,
) -> Result<Vec<LaunchPrediction>, FitError> {
    let setting = LaunchSetting::of(problem, subset)?;
    let mut out = Vec::new();
    for b in most_probable(basins, MAX_PREDICTED_BASINS) {
        let basin = &basins[b];
        let point = vec![problem.vortex_at(setting.base, &basin.params)];
        let draws: Vec<VortexConfig> = laplace_draws(problem, subset, basin, seed ^ b as u64)
            .iter()
            .map(|p| problem.vortex_at(setting.base, p))
            .collect();
        for (k, launch) in launches.iter().enumerate() {
            let flown = setting.fly(launch, &point, seed)?;
            let (t, r) = landing_quantiles(&flown);
            let landed = flown.landed.last().is_some_and(|&l| l > 0);
            let (ts, rs) = if draws.is_empty() {
                (None, None)
            } else {
                let (ts, rs) = landing_quantiles(&setting.fly(launch, &draws, seed)?);
                (Some(ts), Some(rs))
            };
            out.push(LaunchPrediction {
                launch: k,
                basin: b,
                landing_s: landed.then_some(t[1]),
                landing_r_m: r[1],
                landing_s_band: ts,
                landing_r_band: rs,
                draws: draws.len(),
            });
        }
    }
    Ok(out)
}

/// The launches' predictions from parameter vectors `draws` (a
/// posterior): the band over the draws, its median as the point (basin
/// index 0).
pub fn predict_from_draws(
    problem: &Problem,
    subset: &[usize],
    draws: &[Vec<f64>],
    launches: &[Launch],
    seed: u64,
) -> Result<Vec<LaunchPrediction>, FitError> {
    let setting = LaunchSetting::of(problem, subset)?;
    if draws.is_empty() {
        return Ok(Vec::new());
    }
    let vortices: Vec<VortexConfig> = draws
        .iter()
        .map(|p| problem.vortex_at(setting.base, p))
        .collect();
    let mut out = Vec::new();
    for (k, launch) in launches.iter().enumerate() {
        let band = setting.fly(launch, &vortices, seed)?;
        let (t, r) = landing_quantiles(&band);
        out.push(LaunchPrediction {
            launch: k,
            basin: 0,
            landing_s: t[1].is_finite().then_some(t[1]),
            landing_r_m: r[1],
            landing_s_band: Some(t),
            landing_r_band: Some(r),
            draws: vortices.len(),
        });
    }
    Ok(out)
}

/// Warnings for launches on which basins of comparable evidence disagree
/// (module docs), one line each, naming the launch.
pub fn disagreements(
    basins: &[Basin],
    launches: &[Launch],
    preds: &[LaunchPrediction],
) -> Vec<String> {
    let close = comparable(basins);
    let mut out = Vec::new();
    for (k, launch) in launches.iter().enumerate() {
        let of = |b: usize| preds.iter().find(|p| p.launch == k && p.basin == b);
        for (x, &a) in close.iter().enumerate() {
            for &b in &close[x + 1..] {
                let (Some(pa), Some(pb)) = (of(a), of(b)) else {
                    continue;
                };
                for (what, unit, scale, ba, bb) in [
                    (
                        "landing time",
                        "s",
                        1.0,
                        pa.landing_s_band,
                        pb.landing_s_band,
                    ),
                    (
                        "radial location at landing",
                        "mm",
                        1e3,
                        pa.landing_r_band,
                        pb.landing_r_band,
                    ),
                ] {
                    let (Some(ba), Some(bb)) = (ba, bb) else {
                        continue;
                    };
                    // One basin's median outside the other's 5-95 % band.
                    let outside = |v: f64, q: [f64; 3]| v < q[0] || v > q[2];
                    let (inner, median, outer, band) = if outside(bb[1], ba) {
                        (b, bb[1], a, ba)
                    } else if outside(ba[1], bb) {
                        (a, ba[1], b, bb)
                    } else {
                        continue;
                    };
                    if median.is_finite() {
                        out.push(format!(
                            "warning: {}: basins {} and {} (comparable evidence) disagree on its {what}: basin {}'s median {:.3} {unit} lies outside basin {}'s 90 % band {:.3}..{:.3} {unit}; the data cannot tell which holds",
                            launch.name,
                            a + 1,
                            b + 1,
                            inner + 1,
                            median * scale,
                            outer + 1,
                            band[0] * scale,
                            band[2] * scale
                        ));
                    }
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fit::synthetic::test_sphere;

    fn basin(log_evidence: f64) -> Basin {
        Basin {
            params: vec![0.0],
            cost: 1.0,
            starts: 1,
            in_sample_pct: None,
            log_posterior: 0.0,
            log_evidence: Some(log_evidence),
            mass: None,
            covariance: None,
            std_errors: vec![None],
            notes: Vec::new(),
        }
    }

    fn prediction(launch: usize, basin: usize, r: [f64; 3]) -> LaunchPrediction {
        LaunchPrediction {
            launch,
            basin,
            landing_s: Some(0.3),
            landing_r_m: r[1],
            landing_s_band: Some([0.29, 0.3, 0.31]),
            landing_r_band: Some(r),
            draws: 24,
        }
    }

    #[test]
    fn a_median_outside_the_other_band_is_a_named_disagreement() {
        let o = test_sphere().unwrap();
        let launch = |name: &str| Launch {
            name: name.into(),
            object: o,
            start: StartSpec::new(&o, 0.3, 0.15, 0.0).unwrap(),
        };
        let launches = [launch("near"), launch("apart")];
        // Basin 3 is not comparable (ln 20 = 3.0 below the best, and more).
        let basins = [basin(-10.0), basin(-11.0), basin(-20.0)];
        let preds = [
            prediction(0, 0, [0.30, 0.35, 0.40]),
            prediction(0, 1, [0.32, 0.38, 0.44]),
            prediction(1, 0, [0.30, 0.35, 0.40]),
            prediction(1, 1, [0.40, 0.60, 0.80]),
            prediction(1, 2, [0.90, 1.00, 1.10]),
        ];
        let w = disagreements(&basins, &launches, &preds);
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(
            w[0].contains("apart") && w[0].contains("basins 1 and 2"),
            "{}",
            w[0]
        );
        assert!(w[0].contains("basin 2's median 600.000 mm"), "{}", w[0]);
    }
}
