//! The turbulence and ensemble settings of a flight
//! ([`EnsembleSettings`]) and its posterior predictive draws
//! ([`PredictiveSettings`]).

use super::NO_POSTERIOR;
use super::{invalid, SettingsError};
use super::{DEFAULT_PREDICTIVE, DEFAULT_TURBULENCE, DEFAULT_TURBULENCE_TIME_S, MAX_PREDICTIVE};
use crate::flight::predictive::PredictivePlan;
use crate::sim::{TurbulenceSpec, DEFAULT_MAX_MEMBERS};
use crate::wind::VortexConfig;

/// Turbulence and turbulent ensembles.
#[derive(Debug, Clone, PartialEq)]
pub struct EnsembleSettings {
    /// Turbulent members to fly (None: no ensemble).
    pub members: Option<usize>,
    /// Most members accepted.
    pub max_members: usize,
    /// Seed of the turbulence and the draws.
    pub seed: u64,
    /// Turbulence intensity inside, outside rc (None: the default when
    /// turbulence is on).
    pub intensity: Option<[f64; 2]>,
    /// Turbulence time scale inside, outside rc, s.
    pub time_scale_s: Option<[f64; 2]>,
}

impl Default for EnsembleSettings {
    fn default() -> Self {
        EnsembleSettings {
            members: None,
            max_members: DEFAULT_MAX_MEMBERS,
            seed: 1,
            intensity: None,
            time_scale_s: None,
        }
    }
}

impl EnsembleSettings {
    /// The turbulence, when asked for (an ensemble implies the defaults).
    pub fn turbulence(&self) -> Result<Option<TurbulenceSpec>, SettingsError> {
        if self.intensity.is_none() && self.time_scale_s.is_none() && self.members.is_none() {
            return Ok(None);
        }
        if self.members == Some(0) {
            return Err(invalid("--ensemble needs at least 1 member"));
        }
        let [ii, io] = self.intensity.unwrap_or(DEFAULT_TURBULENCE);
        let [ti, to] = self.time_scale_s.unwrap_or(DEFAULT_TURBULENCE_TIME_S);
        let spec = TurbulenceSpec {
            intensity_inside: ii,
            intensity_outside: io,
            time_scale_inside_s: ti,
            time_scale_outside_s: to,
        };
        spec.validate()
            .map_err(|e| invalid(format!("turbulence: {e}")))?;
        Ok(Some(spec))
    }
}

/// Posterior predictive draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct PredictiveSettings {
    /// Draws to fly (None: [`DEFAULT_PREDICTIVE`] when the vortex has a
    /// posterior, else none).
    pub draws: Option<usize>,
    /// Fly the vortex file's point values even when it has a posterior.
    pub point_estimate: bool,
}

impl PredictiveSettings {
    /// Check a number of draws (1..=[`MAX_PREDICTIVE`]).
    pub fn check_draws(n: usize) -> Result<(), SettingsError> {
        if n == 0 || n > MAX_PREDICTIVE {
            return Err(invalid(format!(
                "--predictive must be 1..={MAX_PREDICTIVE} draws, got {n}"
            )));
        }
        Ok(())
    }

    /// The draws of `vortex` these settings ask for, or `None` (fly the
    /// point values only). The plan says whether the draws converged; a
    /// caller warns when they did not.
    pub fn plan(&self, vortex: &VortexConfig) -> Result<Option<PredictivePlan>, SettingsError> {
        if let Some(n) = self.draws {
            Self::check_draws(n)?;
        }
        let posterior = vortex.posterior()?;
        let n = match (&posterior, self.draws) {
            (None, Some(_)) => return Err(invalid(NO_POSTERIOR)),
            (None, None) => return Ok(None),
            (Some(_), Some(n)) => n,
            (Some(_), None) if self.point_estimate => return Ok(None),
            (Some(_), None) => DEFAULT_PREDICTIVE,
        };
        let converged = posterior.as_ref().is_some_and(|p| p.converged);
        let vortices = vortex.posterior_vortices(n)?.unwrap_or_default();
        Ok(Some(PredictivePlan {
            vortices,
            converged,
            median_as_numerical: !self.point_estimate,
        }))
    }
}
