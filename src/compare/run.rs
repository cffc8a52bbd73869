//! One experiment flown and compared: the experiment read, the start
//! chosen, the simulation (and optional ensemble) run on the experimental
//! times, and the comparison made.

use super::{
    compare, read_experiment, CompareError, Comparison, Experiment, MeasuredFinals, SimulatedPath,
};
use crate::flight::Flight;
use crate::object::{ObjectSpec, StartSpec};
use crate::sim::EnsembleSummary;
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

/// Fly `flight` (the mean wind) from `start` and compare with the experiment
/// at `path`; with `ensemble` also run the turbulent members.
pub fn run_comparison(
    name: &str,
    path: &Path,
    flight: &Flight,
    choice: StartChoice,
    finals: MeasuredFinals,
    ensemble: Option<EnsembleRequest>,
    progress: bool,
) -> Result<CompareRun, CompareError> {
    let experiment = read_experiment(path)?;
    let start = choose_start(&experiment, &flight.object, choice)?;
    let t0 = experiment.times_s[0];
    let mut simulated = SimulatedPath::default();
    let outcome = flight.fly(&start, 0, &mut |s| {
        let mut s = *s;
        s.t_s += t0;
        simulated.push(&s);
    })?;
    simulated.landed = outcome.end.landed();
    let band = match ensemble {
        None => None,
        Some(req) => {
            let times: Vec<f64> = experiment.times_s.iter().map(|t| t - t0).collect();
            Some(
                req.flight
                    .run_ensemble(&start, req.members, req.seed, &times, progress)?,
            )
        }
    };
    let comparison = compare(&experiment, &simulated, band.as_ref(), finals)?;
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
    inputs.push(format!("debristrack {}", env!("CARGO_PKG_VERSION")));
    Ok(CompareRun {
        name: name.to_string(),
        experiment,
        start,
        simulated,
        comparison,
        band,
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
