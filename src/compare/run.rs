//! One experiment flown and compared: the experiment read, the start
//! chosen, the simulation (and optional turbulent ensemble and posterior
//! predictive ensemble) run on the experimental times, the flight's role
//! for the vortex's fit found ([`super::fit_role`], from the bytes read
//! once), and the comparison made. Which draws to fly is the caller's.

use super::experiment::{parse_experiment, read_experiment_bytes};
use super::table::{check_flies, compare_bands, Bands};
use super::{
    fit_role, CompareError, Comparison, Experiment, FitRole, MeasuredFinals, SimulatedPath,
};
use crate::flight::predictive::{run_predictive, PredictiveRequest};
use crate::flight::{Flight, FlightModel};
use crate::object::{ObjectSpec, StartSpec};
use crate::sim::EnsembleSummary;
use crate::wind::VortexConfig;
use std::path::Path;

/// Everything a comparison produced, for tables and reports.
#[derive(Debug, Clone)]
pub struct CompareRun {
    /// A display name.
    pub name: String,
    /// The experiment.
    pub experiment: Experiment,
    /// The start used.
    pub start: StartSpec,
    /// The simulated path, on the experiment's clock.
    pub simulated: SimulatedPath,
    /// The comparison.
    pub comparison: Comparison,
    /// The ensemble on the experimental times, when run.
    pub band: Option<EnsembleSummary>,
    /// The posterior predictive ensemble on the experimental times, when run.
    pub predictive: Option<PredictiveBand>,
    /// The flight's role for the vortex's fit (when the vortex was given).
    pub fit_role: Option<FitRole>,
    /// The vortex's core radius, m.
    pub core_radius_m: f64,
    /// The run's inputs, one per line.
    pub inputs: Vec<String>,
    /// Every model choice, one per line.
    pub models: Vec<String>,
}

/// Where the simulation starts when the caller gives no start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StartChoice {
    /// At this point.
    Given(StartSpec),
    /// At rest at the experiment's first point (tracks only).
    FirstPoint,
}

/// The start for `object` from `choice` and the experiment.
pub fn choose_start(
    exp: &Experiment,
    object: &ObjectSpec,
    choice: StartChoice,
) -> Result<StartSpec, CompareError> {
    match choice {
        StartChoice::Given(s) => Ok(s),
        StartChoice::FirstPoint => {
            let p = exp.start_position_m().ok_or_else(|| CompareError::Shape {
                path: exp.source.clone(),
                why: "a bare radial-location series has no start position: give --r0 and --h0 (or a case file with a start)".into(),
            })?;
            StartSpec::new(object, p[0].hypot(p[1]), p[2], p[1].atan2(p[0])).map_err(|e| {
                CompareError::Shape {
                    path: exp.source.clone(),
                    why: format!("the first tracked point is no valid start: {e}"),
                }
            })
        }
    }
}

/// A turbulent ensemble to run beside the mean-wind flight.
#[derive(Debug, Clone, Copy)]
pub struct EnsembleRequest<'a> {
    /// The flight with turbulence.
    pub flight: &'a Flight<'a>,
    /// Members.
    pub members: usize,
    /// Seed.
    pub seed: u64,
}

/// Posterior draws to fly beside the mean-wind flight (one member each).
#[derive(Debug, Clone, Copy)]
pub struct PosteriorRequest<'a> {
    /// One vortex per member (e.g. [`VortexConfig::posterior_vortices`]).
    pub vortices: &'a [VortexConfig],
    /// Model choices; its turbulence, if any, is drawn on top per member.
    pub model: &'a FlightModel,
    /// Seed of the members' turbulence.
    pub seed: u64,
    /// Whether the sampler called the draws converged.
    pub converged: bool,
    /// The rows' numerical values are the predictive median.
    pub median_as_numerical: bool,
}

/// The posterior predictive ensemble of a comparison.
#[derive(Debug, Clone)]
pub struct PredictiveBand {
    /// Its quantiles on the experimental times.
    pub summary: EnsembleSummary,
    /// Draws flown.
    pub draws: usize,
    /// Whether the sampler called the draws converged.
    pub converged: bool,
    /// Whether the rows' numerical values are its median.
    pub median_as_numerical: bool,
}

impl PredictiveBand {
    /// Where the numerical values come from, for headers.
    pub fn describe(&self) -> String {
        format!(
            "{}: posterior predictive {} of {} draws of the vortex's [posterior]{}",
            if self.median_as_numerical {
                "numerical"
            } else {
                "band"
            },
            if self.median_as_numerical {
                "median"
            } else {
                "5-95 %"
            },
            self.draws,
            if self.converged {
                ""
            } else {
                " (NOT converged: the sampler did not call its chain converged)"
            }
        )
    }
}

/// What to run beside the mean-wind flight, and the vortex whose fit the
/// flight's role is judged against.
#[derive(Debug, Clone, Copy, Default)]
pub struct RunExtras<'a> {
    /// A turbulent ensemble.
    pub ensemble: Option<EnsembleRequest<'a>>,
    /// A posterior predictive ensemble.
    pub predictive: Option<PosteriorRequest<'a>>,
    /// The vortex flown (for [`fit_role`]).
    pub vortex: Option<&'a VortexConfig>,
}

impl CompareRun {
    /// The lines that say what the figures are: the flight's role for the
    /// fit, and where the numerical values come from.
    pub fn headlines(&self) -> Vec<String> {
        let mut v: Vec<String> = self.fit_role.iter().map(|r| r.describe().into()).collect();
        if let Some(p) = &self.predictive {
            v.push(p.describe());
            if p.median_as_numerical {
                v.push(
                    "final rows and plotted path: the flight with the vortex file's point values"
                        .into(),
                );
            }
        }
        v
    }
}

/// Fly `flight` (the mean wind) from `start` and compare with the experiment
/// at `path`; with `extras` also run the turbulent members and the
/// posterior draws.
pub fn run_comparison(
    name: &str,
    path: &Path,
    flight: &Flight,
    choice: StartChoice,
    finals: MeasuredFinals,
    extras: RunExtras,
    progress: crate::sim::Progress<'_>,
) -> Result<CompareRun, CompareError> {
    let bytes = read_experiment_bytes(path)?;
    let experiment = parse_experiment(path, &bytes)?;
    let role = extras.vortex.map(|v| fit_role(v, &bytes));
    drop(bytes);
    let ensemble = extras.ensemble;
    let start = choose_start(&experiment, &flight.object, choice)?;
    let t0 = experiment.times_s[0];
    let times: Vec<f64> = experiment.times_s.iter().map(|t| t - t0).collect();
    let mut simulated = SimulatedPath::default();
    let outcome = flight.fly(&start, 0, &mut |s| {
        let mut s = *s;
        s.t_s += t0;
        simulated.push(&s);
    })?;
    simulated.landed = outcome.end.landed();
    // Said before any ensemble flies.
    check_flies(&experiment, &simulated)?;
    let band = match ensemble {
        None => None,
        Some(req) => {
            Some(
                req.flight
                    .run_ensemble(&start, req.members, req.seed, &times, progress)?,
            )
        }
    };
    let predictive = match extras.predictive {
        None => None,
        Some(p) => Some(PredictiveBand {
            summary: run_predictive(
                &PredictiveRequest {
                    object: flight.object,
                    start,
                    vortices: p.vortices,
                    model: p.model,
                    times: &times,
                    seed: p.seed,
                },
                progress,
            )?,
            draws: p.vortices.len(),
            converged: p.converged,
            median_as_numerical: p.median_as_numerical,
        }),
    };
    let bands = Bands {
        ensemble: band.as_ref(),
        predictive: predictive.as_ref().map(|p| &p.summary),
        median_as_numerical: predictive.as_ref().is_some_and(|p| p.median_as_numerical),
    };
    let comparison = compare_bands(&experiment, &simulated, bands, finals)?;
    let mut inputs = vec![
        format!("experiment: {}", path.display()),
        format!(
            "start at rest: r0 {:.1} mm, h0 {:.1} mm, theta0 {:.4} rad ({})",
            start.r0_m * 1e3,
            start.h0_m * 1e3,
            start.theta0_rad,
            match choice {
                StartChoice::Given(_) => "given",
                StartChoice::FirstPoint => "the experiment's first point",
            }
        ),
    ];
    inputs.push(describe_finals(finals));
    let mut models = flight.describe();
    if let Some(req) = ensemble {
        inputs.push(format!(
            "ensemble: {} members, seed {}",
            req.members, req.seed
        ));
        models.extend(
            req.flight
                .describe()
                .into_iter()
                .filter(|l| l.starts_with("turbulence"))
                .map(|l| format!("ensemble {l}")),
        );
    }
    if let (Some(p), Some(req)) = (&predictive, extras.predictive) {
        inputs.push(format!(
            "posterior predictive: {} draws{}, seed {}",
            p.draws,
            if req.model.turbulence.is_some() {
                " with turbulence on top"
            } else {
                ""
            },
            req.seed
        ));
    }
    inputs.push(format!("debristrack {}", env!("CARGO_PKG_VERSION")));
    Ok(CompareRun {
        name: name.to_string(),
        experiment,
        start,
        simulated,
        comparison,
        band,
        predictive,
        fit_role: role,
        core_radius_m: flight.field().core_radius_m(),
        inputs,
        models,
    })
}

/// Where the experiment's final figures come from, for the run header.
fn describe_finals(finals: MeasuredFinals) -> String {
    let frames = "read off the frames";
    let time = finals
        .time_s
        .map_or(format!("final time {frames} (last frame)"), |t| {
            format!("final time measured, {t} s")
        });
    let speed = finals
        .velocity_mps
        .map_or(format!("final velocity {frames} (last two points)"), |v| {
            format!("final velocity measured, {v} m/s")
        });
    format!("{time}; {speed}")
}
