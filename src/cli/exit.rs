//! Which exit code an error earns: 2 for faults in the user's input or
//! request, 1 for everything else, 0 for a closed output pipe.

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
            || cause.is::<super::detect_args::ImageReadError>()
            || debristrack::error::is_input_fault(cause) == Some(true);
        if input {
            return 2;
        }
    }
    1
}
