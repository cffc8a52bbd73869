//! What a run is asked to do: integrator, time limit, sampling, and the
//! most steps it may take.

use super::integrate::Integrator;
use super::SimError;

/// Default time limit of a run, s (a laboratory flight lasts about 1 s).
pub const DEFAULT_T_MAX_S: f64 = 10.0;
/// Longest run accepted by [`RunConfig::validate`], s.
pub const MAX_T_MAX_S: f64 = 1.0e4;
/// Highest sample rate accepted by [`RunConfig::validate`], Hz.
pub const MAX_SAMPLE_RATE_HZ: f64 = 1.0e6;
/// Default most integrator steps of one run ([`RunConfig::max_steps`]):
/// one million, a 3 s flight at 3 µs steps (a thousand times finer than the
/// study's 3.5 ms). A run of that many steps takes about a second and its
/// every-step output is about 150 MB; a finer run needs a higher limit.
pub const DEFAULT_MAX_STEPS: u64 = 1_000_000;

/// Default most output rows of a run sampled at a rate (`--max-rows`):
/// `floor(rate x t_max) + 1` rows are refused above it before the run
/// starts. A million rows, like [`DEFAULT_MAX_STEPS`], is about 150 MB of
/// CSV: 33 s at 30 kHz.
pub const DEFAULT_MAX_ROWS: u64 = 1_000_000;

/// Which samples a run hands to its sink.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SampleMode {
    /// The start and the end of every accepted step (the impact sample
    /// replaces the end of the last step).
    EveryStep,
    /// Exactly at `t0 + k / hz`, k = 0, 1, ..., interpolated inside steps
    /// (never the nearest step), up to and including the end time; then the
    /// impact sample, if any. Interpolation is cubic Hermite on every
    /// component (position with velocity as its derivative, velocity with
    /// acceleration); `thesis` runs use their own partial step instead.
    Rate(f64),
}

/// Configuration of one run of [`crate::sim::simulate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunConfig {
    /// The integrator and its parameters.
    pub integrator: Integrator,
    /// Longest simulated duration, measured from the start time `t0`, s.
    pub t_max_s: f64,
    /// Which samples to emit.
    pub sample: SampleMode,
    /// Most integrator steps (accepted and rejected): a fixed-step run of
    /// more than this is refused before it starts, an adaptive run that
    /// needs more stops with [`SimError::StepLimit`].
    pub max_steps: u64,
}

impl Default for RunConfig {
    fn default() -> Self {
        RunConfig {
            integrator: Integrator::default(),
            t_max_s: DEFAULT_T_MAX_S,
            sample: SampleMode::EveryStep,
            max_steps: DEFAULT_MAX_STEPS,
        }
    }
}

impl RunConfig {
    /// Check every value; `Err(Config)` names the first bad one.
    pub fn validate(&self) -> Result<(), SimError> {
        self.integrator.validate()?;
        let t = self.t_max_s;
        if !(t.is_finite() && t > 0.0 && t <= MAX_T_MAX_S) {
            return Err(SimError::Config {
                what: "t_max_s (0 < t_max_s <= 1e4 s)",
                value: t,
            });
        }
        let steps = self.min_steps();
        if self.max_steps == 0 || steps > self.max_steps as f64 {
            return Err(SimError::TooManySteps {
                steps,
                max_steps: self.max_steps,
            });
        }
        if let SampleMode::Rate(hz) = self.sample {
            if !(hz.is_finite() && hz > 0.0 && hz <= MAX_SAMPLE_RATE_HZ) {
                return Err(SimError::Config {
                    what: "sample rate (0 < hz <= 1e6 Hz)",
                    value: hz,
                });
            }
        }
        Ok(())
    }

    /// The rows a run sampled at `hz` for `t_max_s` writes at most: the
    /// samples `k / hz` up to `t_max_s`, and the impact sample.
    pub fn sample_rows(&self, hz: f64) -> f64 {
        (hz * self.t_max_s).floor() + 2.0
    }

    /// The fewest steps the run can take: `t_max_s / dt` for a fixed step,
    /// `t_max_s / dt_max` for the adaptive integrator (rounded up).
    pub fn min_steps(&self) -> f64 {
        let dt = match self.integrator {
            Integrator::Thesis { dt } | Integrator::Rk4 { dt } => dt,
            Integrator::Adaptive { dt_max, .. } => dt_max,
        };
        (self.t_max_s / dt).ceil()
    }
}

/// Refuse an output of `rows` rows (from [`RunConfig::sample_rows`]) over
/// `max_rows`, before the run starts.
pub fn check_output_rows(rows: f64, max_rows: u64) -> Result<(), SimError> {
    if rows > max_rows as f64 {
        return Err(SimError::TooManyRows { rows, max_rows });
    }
    Ok(())
}
