//! Errors of the simulation machinery. Every variant carries the values at
//! fault so that a message alone tells what to change.

use crate::value_text::show_value;
/// What can go wrong in a run, an ensemble or a turbulence set-up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// A configuration value is out of range (non-finite, not positive,
    /// absurdly large, or inconsistent with another value).
    #[error("invalid configuration: {what} = {}", show_value(*value))]
    Config {
        /// Which setting, and the rule it breaks.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A run whose time limit and step need more steps than allowed.
    #[error("t_max / dt needs {steps} steps, more than the limit max_steps = {max_steps} (raise it with --max-steps, or use a longer dt or a shorter t_max)")]
    TooManySteps {
        /// Steps the run needs at least.
        steps: f64,
        /// The limit.
        max_steps: u64,
    },
    /// A sampled output larger than allowed: sample rate x t_max rows.
    #[error("sample rate x t_max makes {rows} output rows, more than the limit max_rows = {max_rows} (raise it with --max-rows, or use a lower --sample-rate or a shorter --t-max)")]
    TooManyRows {
        /// Rows the output would have.
        rows: f64,
        /// The limit.
        max_rows: u64,
    },
    /// A run that reached its step limit before its end (adaptive steps
    /// shrank, or were rejected, far more than expected).
    #[error("the run took {max_steps} integrator steps (the limit max_steps, raise it with --max-steps) and reached only t = {t_s} s (stiff or discontinuous force model?)")]
    StepLimit {
        /// Time reached, s.
        t_s: f64,
        /// The limit.
        max_steps: u64,
    },
    /// An ensemble larger than allowed.
    #[error("an ensemble of {members} members is more than the limit max_members = {max_members} (raise it with --max-members)")]
    TooManyMembers {
        /// Members asked for.
        members: usize,
        /// The limit.
        max_members: usize,
    },
    /// The object starts (partly) below the floor.
    #[error("start is below the floor: ground clearance {} m < 0", show_value(*clearance_m))]
    StartBelowFloor {
        /// Ground clearance at the start, m (negative).
        clearance_m: f64,
    },
    /// The solution became non-finite or implausibly fast.
    #[error("simulation diverged at t = {t_s} s: {what}; state {state}")]
    Diverged {
        /// Time at which it was detected, s.
        t_s: f64,
        /// The state at that time, formatted.
        state: String,
        /// What was detected (non-finite acceleration, speed over the limit, ...).
        what: String,
    },
    /// The adaptive integrator needed a step below its minimum.
    #[error(
        "adaptive step {dt_s} s at t = {t_s} s is below the minimum {min_dt_s} s \
         (stiff or discontinuous force model?)"
    )]
    StepTooSmall {
        /// Time of the failed step, s.
        t_s: f64,
        /// The step size asked for, s.
        dt_s: f64,
        /// The minimum allowed at that time, s.
        min_dt_s: f64,
    },
    /// An ensemble member pushed samples that cannot be put on the output grid.
    #[error("ensemble member sample at t = {t_s} s: {what}")]
    BadSample {
        /// Time of the offending sample, s (NaN when there was none).
        t_s: f64,
        /// What is wrong with it.
        what: &'static str,
    },
    /// A member whose own set-up failed (e.g. a posterior draw whose
    /// vortex does not build).
    #[error("member {index}: {why}")]
    Member {
        /// Member index.
        index: usize,
        /// What went wrong.
        why: String,
    },
    /// Every member of an ensemble failed.
    #[error("all {n} ensemble members failed; first (member {index}): {first}")]
    AllMembersFailed {
        /// Ensemble size.
        n: usize,
        /// Index of the lowest-numbered failed member.
        index: usize,
        /// Its error.
        first: Box<SimError>,
    },
}

impl crate::error::InputFault for SimError {
    /// Every simulation fault is the input's except a bad ensemble sample
    /// (a fault of the code). A divergence or a step that shrank below its
    /// floor counts as the input's: with every input within its physical
    /// range the model stays finite, so a run that diverges was asked to fly
    /// a configuration it cannot (an all-failed ensemble is judged by its
    /// first failure).
    fn is_input_fault(&self) -> bool {
        use crate::sim::SimError as E;
        match self {
            E::Config { .. }
            | E::StartBelowFloor { .. }
            | E::TooManySteps { .. }
            | E::TooManyRows { .. }
            | E::StepLimit { .. }
            | E::TooManyMembers { .. }
            | E::Diverged { .. }
            | E::StepTooSmall { .. }
            | E::Member { .. } => true,
            E::AllMembersFailed { first, .. } => first.is_input_fault(),
            E::BadSample { .. } => false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::InputFault;

    #[test]
    fn faults_are_told_apart() {
        let bad = SimError::Config {
            what: "dt_s must be > 0",
            value: -1.0,
        };
        assert!(bad.is_input_fault());
        let ours = SimError::BadSample {
            t_s: 0.1,
            what: "not increasing",
        };
        assert!(!ours.is_input_fault());
    }
}
