//! The posterior predictive flags shared by `simulate`, `compare` and
//! `report` (`--predictive N`, `--point-estimate`), checked into the draws
//! to fly. Flying them is [`debristrack::flight::predictive`]; what to show
//! is each command's.
//!
//! A vortex file with a `[posterior]` is flown as its posterior by default
//! ([`debristrack::flight::settings::DEFAULT_PREDICTIVE`] draws; `compare` and `report` then take the
//! predictive median as their numerical value); `--point-estimate` flies
//! the file's point values instead. A vortex without one is flown as
//! before, and `--predictive` is refused for it (exit 2).

use debristrack::flight::settings::PredictiveSettings;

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

impl PredictiveArgs {
    /// The predictive settings these flags give.
    pub fn settings(&self) -> PredictiveSettings {
        PredictiveSettings {
            draws: self.predictive,
            point_estimate: self.point_estimate,
        }
    }
}

/// Warn on stderr when `plan`'s draws are not converged.
pub fn warn_if_unconverged(converged: Option<bool>) {
    if converged == Some(false) {
        errln!("{}", debristrack::compare::job::UNCONVERGED_WARNING);
    }
}
