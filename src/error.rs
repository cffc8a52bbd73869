//! Error plumbing shared by every stage: where in a file a fault sits
//! ([`Location`]), whether an error is the fault of the caller's input
//! ([`InputFault`], [`is_input_fault`]), and the one way to print an error
//! with its causes ([`describe_chain`]).
//!
//! Conventions every stage's error enum follows:
//!
//! * A variant's message says what went wrong *here*; it never repeats its
//!   `source`. The cause is reached through [`std::error::Error::source`] and
//!   printed by [`describe_chain`], so each cause appears once.
//! * A variant that only forwards another error is `#[error(transparent)]`.
//! * Input faults (a bad file, value or request: exit code 2 at the command
//!   line) are told apart from system faults (a full disk, a failed write:
//!   exit code 1) by the stage's [`InputFault`] implementation.
//!
//! No thesis equation lives here. Mapping a fault to an exit code is left to
//! the caller (the command line does it in `cli/exit.rs`).

use std::error::Error;
use std::fmt;
use std::path::PathBuf;

/// A place in a file: path, 1-based line and 1-based column. A line or
/// column of 0 means "not known" and is left out of the display, which is
/// `file:line:column`, `file:line` or `file`.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Location {
    /// File.
    pub path: PathBuf,
    /// 1-based line, 0 when not known.
    pub line: usize,
    /// 1-based column, 0 when not known.
    pub column: usize,
}

impl Location {
    /// A place at `line`, `column` of `path`.
    pub fn new(path: impl Into<PathBuf>, line: usize, column: usize) -> Self {
        Location {
            path: path.into(),
            line,
            column,
        }
    }

    /// The whole file.
    pub fn file(path: impl Into<PathBuf>) -> Self {
        Location::new(path, 0, 0)
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.path.display())?;
        if self.line > 0 {
            write!(f, ":{}", self.line)?;
            if self.column > 0 {
                write!(f, ":{}", self.column)?;
            }
        }
        Ok(())
    }
}

/// A value outside its physical range, named by what it is (a key, a
/// flag, a quantity) with its unit. The one range fault of the object, rig
/// and scaling checks.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("{what} = {} {unit} is out of range: must be in [{}, {}] {unit}", crate::value_text::show_value(*value), crate::value_text::show_value(*min), crate::value_text::show_value(*max))]
pub struct OutOfRange {
    /// What the value is.
    pub what: &'static str,
    /// The value.
    pub value: f64,
    /// Smallest accepted.
    pub min: f64,
    /// Largest accepted.
    pub max: f64,
    /// Unit of all three.
    pub unit: &'static str,
}

/// `value` if it is in `[min, max]` (so finite), else [`OutOfRange`].
pub fn check_range(
    what: &'static str,
    value: f64,
    (min, max): (f64, f64),
    unit: &'static str,
) -> Result<f64, OutOfRange> {
    if (min..=max).contains(&value) {
        Ok(value)
    } else {
        Err(OutOfRange {
            what,
            value,
            min,
            max,
            unit,
        })
    }
}

/// Whether an error is the fault of the caller's input (a bad file, value
/// or request) rather than of the system.
pub trait InputFault {
    /// True for a fault of the input or request.
    fn is_input_fault(&self) -> bool;
}

/// Implements [`InputFault`] as "always the input's fault" for each type,
/// and writes `verdict_of_always`, which recognises exactly those types.
macro_rules! input_fault_always {
    ($($t:ty),* $(,)?) => {
        $(impl InputFault for $t {
            fn is_input_fault(&self) -> bool {
                true
            }
        })*

        /// `Some(true)` when `cause` is one of the always-input error types.
        fn verdict_of_always(cause: &(dyn Error + 'static)) -> Option<bool> {
            $(if cause.is::<$t>() {
                return Some(true);
            })*
            None
        }
    };
}

input_fault_always!(
    crate::io::CsvError,
    crate::io::RigFileError,
    crate::io::case_toml::CaseError,
    crate::io::batch::BatchError,
    crate::object::ObjectError,
    crate::gridmap::GridError,
    crate::triangulate::TriangulateError,
    crate::units::UnitError,
    crate::validate::ValidateError,
    crate::synth::SynthError,
    crate::scaling::ScalingError,
    crate::wind::WindError,
    crate::aero::AeroError,
    crate::detect::dots::DetectGridError,
    crate::io::grid_csv::GridDotsError,
    crate::io::pixel_log::PixelLogError,
);

impl InputFault for crate::process::ExperimentError {
    /// Every fault of the file is the input's; frames that cannot be
    /// opened are judged by their cause.
    fn is_input_fault(&self) -> bool {
        match self {
            crate::process::ExperimentError::Frames { source, .. } => source.is_input_fault(),
            _ => true,
        }
    }
}

impl InputFault for crate::interchange::InterchangeError {
    fn is_input_fault(&self) -> bool {
        crate::interchange::InterchangeError::is_input_fault(self)
    }
}

impl InputFault for crate::detect::frames::FramesError {
    /// Every frame fault is the input's, except ffmpeg missing or failing to
    /// start (the machine's).
    fn is_input_fault(&self) -> bool {
        use crate::detect::frames::{FramesError, VideoError};
        !matches!(
            self,
            FramesError::Video(VideoError::FfmpegMissing { .. } | VideoError::Spawn { .. })
        )
    }
}

impl InputFault for crate::io::OutputError {
    fn is_input_fault(&self) -> bool {
        self.is_usage()
    }
}

/// A render or scene writer wraps an output fault transparently (so the
/// chain shows only the fault's own cause): its verdict is the fault's.
impl InputFault for crate::synth::render::RenderError {
    fn is_input_fault(&self) -> bool {
        use crate::synth::render::RenderError;
        match self {
            RenderError::Range { .. } | RenderError::TooLarge { .. } => true,
            RenderError::Output(e) => e.is_usage(),
            _ => false,
        }
    }
}

impl InputFault for crate::synth::write::SceneWriteError {
    fn is_input_fault(&self) -> bool {
        matches!(self, crate::synth::write::SceneWriteError::Output(e) if e.is_usage())
    }
}

impl InputFault for crate::process::HashError {
    fn is_input_fault(&self) -> bool {
        crate::process::HashError::is_input_fault(self)
    }
}

impl InputFault for crate::equilibrium::rows::HangRowsError {
    fn is_input_fault(&self) -> bool {
        self.is_usage()
    }
}

impl InputFault for crate::sim::SimError {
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

impl InputFault for crate::compare::CompareError {
    /// Every compare fault is the input's, except a simulation that failed
    /// for a reason other than its configuration.
    fn is_input_fault(&self) -> bool {
        match self {
            crate::compare::CompareError::Sim(s) => s.is_input_fault(),
            _ => true,
        }
    }
}

impl InputFault for crate::track::TrackError {
    /// Every track fault is the input's, except a failed write.
    fn is_input_fault(&self) -> bool {
        !matches!(self, crate::track::TrackError::Write(_))
    }
}

impl InputFault for crate::track::refine_sync::RefineSyncError {
    /// Every refusal is the input's; a failed pair is judged as in `track`.
    fn is_input_fault(&self) -> bool {
        match self {
            crate::track::refine_sync::RefineSyncError::Track(e) => e.is_input_fault(),
            _ => true,
        }
    }
}

/// The verdict of the crate's own error types on `cause`: `Some(true)` for an
/// input fault, `Some(false)` for a system fault, `None` for an error type
/// this crate does not define (such as [`std::io::Error`]).
pub fn is_input_fault(cause: &(dyn Error + 'static)) -> Option<bool> {
    macro_rules! try_types {
        ($($t:ty),* $(,)?) => {
            $(if let Some(e) = cause.downcast_ref::<$t>() {
                return Some(e.is_input_fault());
            })*
        };
    }
    if let Some(v) = verdict_of_always(cause) {
        return Some(v);
    }
    try_types!(
        crate::process::ExperimentError,
        crate::detect::frames::FramesError,
        crate::io::OutputError,
        crate::sim::SimError,
        crate::compare::CompareError,
        crate::track::TrackError,
        crate::track::refine_sync::RefineSyncError,
        crate::equilibrium::rows::HangRowsError,
        crate::process::HashError,
        crate::synth::render::RenderError,
        crate::synth::write::SceneWriteError,
        crate::fit::FitError,
        crate::interchange::InterchangeError,
    );
    None
}

/// `e` and its causes, joined by `": "`, each cause once (a cause whose text
/// the message so far already contains is skipped).
pub fn describe_chain(e: &(dyn Error + 'static)) -> String {
    let mut text = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        let s = c.to_string();
        if !text.contains(&s) {
            text.push_str(": ");
            text.push_str(&s);
        }
        cause = c.source();
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn location_leaves_out_unknown_parts() {
        assert_eq!(Location::new("a.csv", 3, 7).to_string(), "a.csv:3:7");
        assert_eq!(Location::new("a.csv", 3, 0).to_string(), "a.csv:3");
        assert_eq!(Location::file("a.csv").to_string(), "a.csv");
    }

    #[test]
    fn chain_prints_each_cause_once() {
        let e = crate::io::CsvError::Open {
            path: "x.csv".into(),
            source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such file"),
        };
        assert_eq!(describe_chain(&e), "x.csv: cannot open: no such file");
        assert_eq!(is_input_fault(&e), Some(true));
        let io = std::io::Error::other("disk");
        assert_eq!(is_input_fault(&io), None);
    }

    #[test]
    fn sim_faults_are_told_apart() {
        let bad = crate::sim::SimError::Config {
            what: "dt_s must be > 0",
            value: -1.0,
        };
        assert_eq!(is_input_fault(&bad), Some(true));
    }
}
