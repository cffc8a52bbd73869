//! The posterior predictive flags shared by `simulate`, `compare` and
//! `report` (`--predictive N`, `--point-estimate`), checked into the draws
//! to fly. Flying them is [`debristrack::flight::predictive`]; what to show
//! is each command's.
//!
//! A vortex file with a `[posterior]` is flown as its posterior by default
//! ([`DEFAULT_PREDICTIVE`] draws; `compare` and `report` then take the
//! predictive median as their numerical value); `--point-estimate` flies
//! the file's point values instead. A vortex without one is flown as
//! before, and `--predictive` is refused for it (exit 2).

use super::exit::usage;
use super::exit::Result;
use debristrack::wind::VortexConfig;

/// Largest `--predictive` accepted: 10,000 flights (a few seconds each
/// thousand on two cores; more draws than any posterior file holds).
pub const MAX_PREDICTIVE: usize = 10_000;

/// Draws flown when the vortex has a `[posterior]` and `--predictive` is
/// not given: 200, enough for the 5 % and 95 % quantiles to rest on ten
/// draws each, within the 3 s budget of a comparison.
pub const DEFAULT_PREDICTIVE: usize = 200;

/// What a vortex without a posterior is told when `--predictive` is given.
pub const NO_POSTERIOR: &str = "--predictive needs a vortex with a [posterior] (write one with `debristrack fit --posterior N --write-vortex FILE`)";

/// Posterior predictive flags.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct PredictiveArgs {
    /// Fly N draws of the vortex's [posterior] (1..=10000) and report their
    /// 5-95 % band, with turbulence on top when --ensemble/--turbulence ask
    /// for it (default with a [posterior]: 200 draws).
    #[arg(long, value_name = "N")]
    pub predictive: Option<usize>,
    /// Use the vortex file's point values for the numerical values even
    /// when it has a [posterior] (without --predictive, no draw is flown).
    #[arg(long)]
    pub point_estimate: bool,
}

/// The posterior draws to fly.
#[derive(Debug, Clone)]
pub struct PredictivePlan {
    /// One vortex per draw.
    pub vortices: Vec<VortexConfig>,
    /// Whether the sampler called the draws converged.
    pub converged: bool,
    /// The numerical values are the predictive median.
    pub median_as_numerical: bool,
}

/// Check `--predictive` (1..=[`MAX_PREDICTIVE`]).
pub fn check_predictive(n: usize) -> Result<()> {
    if n == 0 || n > MAX_PREDICTIVE {
        return Err(usage(format!(
            "--predictive must be 1..={MAX_PREDICTIVE} draws, got {n}"
        )));
    }
    Ok(())
}

/// The draws of `vortex` that the flags ask for, or `None` (fly the point
/// values only). Warns on stderr when the draws are not converged.
pub fn plan_from_args(a: &PredictiveArgs, vortex: &VortexConfig) -> Result<Option<PredictivePlan>> {
    if let Some(n) = a.predictive {
        check_predictive(n)?;
    }
    let posterior = vortex.posterior()?;
    let n = match (&posterior, a.predictive) {
        (None, Some(_)) => return Err(usage(NO_POSTERIOR)),
        (None, None) => return Ok(None),
        (Some(_), Some(n)) => n,
        (Some(_), None) if a.point_estimate => return Ok(None),
        (Some(_), None) => DEFAULT_PREDICTIVE,
    };
    let converged = posterior.as_ref().is_some_and(|p| p.converged);
    let vortices = vortex.posterior_vortices(n)?.unwrap_or_default();
    if !converged {
        errln!("warning: the vortex's [posterior] is NOT converged (the sampler did not call its chain converged); its bands are used as they are");
    }
    Ok(Some(PredictivePlan {
        vortices,
        converged,
        median_as_numerical: !a.point_estimate,
    }))
}
