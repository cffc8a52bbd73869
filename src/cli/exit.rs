//! Which exit code an error earns: 2 for faults in the user's input or
//! request, 1 for everything else, 0 for a closed output pipe.

use debristrack::aero::AeroError;
use debristrack::compare::CompareError;
use debristrack::equilibrium::rows::HangRowsError;
use debristrack::gridmap::GridError;
use debristrack::io::case_toml::CaseError;
use debristrack::io::{CsvError, OutputError, RigFileError};
use debristrack::object::ObjectError;
use debristrack::scaling::ScalingError;
use debristrack::sim::SimError;
use debristrack::synth::SynthError;
use debristrack::track::TrackError;
use debristrack::triangulate::TriangulateError;
use debristrack::units::UnitError;
use debristrack::validate::ValidateError;
use debristrack::wind::WindError;

/// A fault in the command line that clap cannot see (values out of range,
/// contradictory options).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct UsageError(pub String);

/// Shorthand for a usage error.
pub fn usage(msg: impl Into<String>) -> anyhow::Error {
    anyhow::Error::new(UsageError(msg.into()))
}

/// The exit code for `e`.
pub fn code_for(e: &anyhow::Error) -> u8 {
    for cause in e.chain() {
        if let Some(io) = cause.downcast_ref::<std::io::Error>() {
            if io.kind() == std::io::ErrorKind::BrokenPipe {
                return 0;
            }
        }
    }
    for cause in e.chain() {
        let input = cause.is::<UsageError>()
            || cause.is::<CsvError>()
            || cause.is::<RigFileError>()
            || cause.is::<GridError>()
            || cause.is::<TriangulateError>()
            || cause.is::<UnitError>()
            || cause.is::<ValidateError>()
            || cause.is::<SynthError>()
            || cause.is::<ScalingError>()
            || cause.downcast_ref::<SimError>().is_some_and(|e| {
                matches!(
                    e,
                    SimError::Config { .. } | SimError::StartBelowFloor { .. }
                )
            })
            || cause.is::<WindError>()
            || cause.is::<AeroError>()
            || cause.is::<CaseError>()
            || cause.is::<ObjectError>()
            || cause
                .downcast_ref::<HangRowsError>()
                .is_some_and(HangRowsError::is_usage)
            || cause.is::<super::detect_args::ImageReadError>()
            || cause.is::<debristrack::detect::dots::DetectGridError>()
            || cause.is::<debristrack::detect::frames::FramesError>()
            || cause
                .downcast_ref::<CompareError>()
                .is_some_and(|e| !matches!(e, CompareError::Sim(s) if !matches!(s, debristrack::sim::SimError::Config { .. } | debristrack::sim::SimError::StartBelowFloor { .. })))
            || cause
                .downcast_ref::<OutputError>()
                .is_some_and(OutputError::is_usage)
            || cause
                .downcast_ref::<TrackError>()
                .is_some_and(|t| !matches!(t, TrackError::Write(_)));
        if input {
            return 2;
        }
    }
    1
}
