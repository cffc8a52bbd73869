//! One comparison from its settings: the case and models of a
//! [`FlightSettings`] flown beside a measured trajectory file, with the
//! turbulent ensemble and the posterior predictive draws the settings ask
//! for. This is what `compare`, `report`, `process` and `demo` run; the
//! command line only turns its flags into the settings.
//!
//! No thesis equation lives here (see [`super::run`]). Left to callers:
//! writing the comparison ([`super::format`]) and warning about an
//! unconverged posterior ([`CompareRun::predictive`]'s `converged`).

use super::run::{
    run_comparison, CompareRun, EnsembleRequest, PosteriorRequest, RunExtras, StartChoice,
};
use super::{CompareError, MeasuredFinals};
use crate::flight::settings::{FlightSettings, SettingsError};
use crate::flight::Flight;
use crate::sim::{SampleMode, SimError};
use crate::wind::WindError;
use std::path::Path;

/// What a run flown on draws the sampler did not call converged says.
pub const UNCONVERGED_WARNING: &str = "warning: the vortex's [posterior] is NOT converged (the sampler did not call its chain converged); its bands are used as they are";

/// The warning a comparison's caller shows: its posterior draws were not
/// converged.
pub fn unconverged_warning(run: &CompareRun) -> Option<&'static str> {
    run.predictive
        .as_ref()
        .is_some_and(|p| !p.converged)
        .then_some(UNCONVERGED_WARNING)
}

/// Why a comparison could not be set up or run.
#[derive(Debug, thiserror::Error)]
pub enum CompareJobError {
    /// The settings.
    #[error(transparent)]
    Settings(#[from] SettingsError),
    /// The vortex.
    #[error(transparent)]
    Wind(#[from] WindError),
    /// The flight.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// The comparison.
    #[error(transparent)]
    Compare(#[from] CompareError),
}

impl crate::error::InputFault for CompareJobError {
    fn is_input_fault(&self) -> bool {
        match self {
            CompareJobError::Settings(e) => e.is_input_fault(),
            CompareJobError::Wind(e) => e.is_input_fault(),
            CompareJobError::Sim(e) => e.is_input_fault(),
            CompareJobError::Compare(e) => e.is_input_fault(),
        }
    }
}

/// Fly `settings` and compare the flight with the trajectory in
/// `experiment` (a track CSV or a radial-location series), calling it
/// `name` unless the case names it. Without a full start in the settings,
/// the flight starts at rest at the experiment's first point. `progress`
/// hears of each finished ensemble member.
pub fn build_comparison(
    name: &str,
    experiment: &Path,
    settings: &FlightSettings,
    finals: MeasuredFinals,
    progress: crate::sim::Progress<'_>,
) -> Result<CompareRun, CompareJobError> {
    let case = settings.case(false)?;
    let choice = if settings.start.is_given(&settings.object) {
        StartChoice::Given(case.start)
    } else {
        StartChoice::FirstPoint
    };
    let vortex = settings.model.vortex_config()?;
    let wind = vortex.build()?;
    let plan = settings.predictive.plan(&vortex)?;
    // The mean-wind flight has no turbulence; the ensemble has.
    let mut fm = settings.flight_model(SampleMode::EveryStep, &vortex)?;
    let turbulence = fm.turbulence.take();
    let flight = Flight::new(case.object, wind.as_ref(), &fm)?;
    let tm = settings.flight_model(SampleMode::EveryStep, &vortex)?;
    let tflight = match turbulence {
        Some(_) => Some(Flight::new(case.object, wind.as_ref(), &tm)?),
        None => None,
    };
    let seed = settings.ensemble.seed;
    let ensemble = match (&tflight, settings.ensemble.members) {
        (Some(f), Some(n)) => Some(EnsembleRequest {
            flight: f,
            members: n,
            seed,
        }),
        _ => None,
    };
    let name = case.name.clone().unwrap_or_else(|| name.to_string());
    let extras = RunExtras {
        ensemble,
        predictive: plan.as_ref().map(|p| PosteriorRequest {
            vortices: &p.vortices,
            model: &tm,
            seed,
            converged: p.converged,
            median_as_numerical: p.median_as_numerical,
        }),
        vortex: Some(&vortex),
    };
    Ok(run_comparison(
        &name, experiment, &flight, choice, finals, extras, progress,
    )?)
}
