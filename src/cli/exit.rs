//! Which exit code an error earns: 2 for faults in the user's input or
//! request, 1 for everything else, 0 for a closed output pipe.
//!
//! Every library error enum says its own class through
//! [`debristrack::error::InputFault`]; a command's [`Failure`] takes that
//! class when the error is converted (by `?`), so an error type that does
//! not say its class does not compile here. There is no registry of types.

use debristrack::error::InputFault;
use std::fmt::Display;

/// A fault in the command line that clap cannot see (values out of range,
/// contradictory options).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct UsageError(pub String);

impl InputFault for UsageError {
    fn is_input_fault(&self) -> bool {
        true
    }
}

/// A command's failure: the error with its causes, and whether it was the
/// input's fault (exit 2) or the system's (exit 1).
#[derive(Debug)]
pub struct Failure {
    /// True for a fault of the input or request.
    input: bool,
    /// The error and its causes.
    error: anyhow::Error,
}

/// A command's result.
pub type Result<T, E = Failure> = std::result::Result<T, E>;

impl<E> From<E> for Failure
where
    E: InputFault + std::error::Error + Send + Sync + 'static,
{
    fn from(e: E) -> Self {
        Failure {
            input: e.is_input_fault(),
            error: anyhow::Error::new(e),
        }
    }
}

impl Failure {
    /// A system fault (exit 1) said in words.
    pub fn system(msg: impl Display) -> Self {
        Failure {
            input: false,
            error: anyhow::anyhow!("{msg}"),
        }
    }

    /// The same failure, said after `context` (its class unchanged).
    pub fn context(self, context: impl Display + Send + Sync + 'static) -> Self {
        Failure {
            input: self.input,
            error: self.error.context(context),
        }
    }
}

/// The error and its causes, each once.
impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&debristrack::error::describe_chain(self.error.as_ref()))
    }
}

/// `.context(...)` on a result whose error says its class.
pub trait Context<T> {
    /// The error, said after `context`.
    fn context(self, context: impl Display + Send + Sync + 'static) -> Result<T>;
    /// The error, said after the context `f` makes.
    fn with_context<C: Display + Send + Sync + 'static>(self, f: impl FnOnce() -> C) -> Result<T>;
}

impl<T, E: Into<Failure>> Context<T> for std::result::Result<T, E> {
    fn context(self, context: impl Display + Send + Sync + 'static) -> Result<T> {
        self.map_err(|e| e.into().context(context))
    }
    fn with_context<C: Display + Send + Sync + 'static>(self, f: impl FnOnce() -> C) -> Result<T> {
        self.map_err(|e| e.into().context(f()))
    }
}

/// Shorthand for a usage error.
pub fn usage(msg: impl Into<String>) -> Failure {
    Failure::from(UsageError(msg.into()))
}

/// The exit code for `f`: 0 when the fault is a closed output pipe, else
/// 2 for the input's fault and 1 for the system's.
pub fn code_for(f: &Failure) -> u8 {
    for cause in f.error.chain() {
        if let Some(io) = cause.downcast_ref::<std::io::Error>() {
            if io.kind() == std::io::ErrorKind::BrokenPipe {
                return 0;
            }
        }
    }
    if f.input {
        2
    } else {
        1
    }
}
