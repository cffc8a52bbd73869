//! Generic trajectory machinery: state, integrators, the run loop with ground
//! impact and sampling, turbulence paths and seeded ensembles.
//!
//! This module knows no physics. A force model implements [`Dynamics`]
//! (accelerations at `(t, state)`, ground clearance, whether it rotates) and
//! [`simulate`] integrates it in the inertial vortex frame of docs/design.md §7:
//! Newton's law written there in Cartesian coordinates needs no centripetal
//! or Coriolis terms, so the integrators only ever see `x'' = a(t, x, x')`
//! plus, for rotating bodies, `q' = ½ q ⊗ (0, ω)` and `ω' = α(t, state)`.
//!
//! - [`Integrator::Thesis`] is the study's constant-acceleration step
//!   (Crawford 2012, Eq. 3.5-3.6, `dt` = 0.0035 s), kept for comparison;
//!   [`Integrator::Rk4`] is classic RK4; [`Integrator::Adaptive`]
//!   (the default) is Dormand-Prince 5(4) with error control.
//! - Ground impact is located inside the step by dense output and root
//!   finding, not taken as the first step below the floor (docs/design.md §7).
//! - Fixed-rate samples fall exactly on `t0 + k / hz` (docs/design.md §8).
//! - [`turbulence`] provides seeded Ornstein-Uhlenbeck velocity
//!   perturbations, stronger inside the core, precomputed on a tick grid so
//!   that the deterministic integrators see a continuous function of time
//!   (docs/design.md §11); [`ensemble`] runs seeded members in parallel and reduces
//!   them to quantile bands with bounded memory.
//!
//! Left to callers: the force model (drag, pressure, buoyancy, gravity,
//! moments), the wind field, the mapping of states to reported quantities,
//! and the choice of turbulence parameters.

pub mod band_csv;
pub mod config;
pub mod dynamics;
pub mod ensemble;
pub mod error;
pub mod events;
pub mod integrate;
pub mod output;
pub mod quantiles;
pub mod run;
pub mod state;
pub mod turbulence;

#[cfg(test)]
mod tests;

pub use config::{check_output_rows, RunConfig, SampleMode, DEFAULT_MAX_ROWS, DEFAULT_MAX_STEPS};
pub use dynamics::{Accel, Dynamics};
pub use ensemble::{
    check_ensemble_size, member_seed, no_progress, run_ensemble, run_ensemble_with,
    EnsembleOptions, EnsembleSummary, MemberFailure, Progress, DEFAULT_MAX_MEMBERS,
};
pub use error::SimError;
pub use integrate::Integrator;
pub use output::{Sample, SampleKind};
pub use quantiles::{HistogramRange, QUANTILE_LEVELS};
pub use run::{simulate, End, Outcome};
pub use state::{State, MAX_ANGULAR_SPEED_RADPS, MAX_SPEED_MPS};
pub use turbulence::{TurbulenceProcess, TurbulenceSpec, TurbulentWind};
