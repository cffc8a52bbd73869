//! Error plumbing shared by every stage: where in a file a fault sits
//! ([`Location`]), whether an error is the fault of the caller's input
//! ([`InputFault`], which each stage implements beside its error enum), and the one way to print an error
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

/// Implements [`InputFault`] as "always the input's fault" for each type.
/// Each stage invokes it beside its own error enum, so an error type that
/// says nothing about its class does not compile where the command line
/// converts it.
macro_rules! input_fault_always {
    ($($t:ty),* $(,)?) => {
        $(impl $crate::error::InputFault for $t {
            fn is_input_fault(&self) -> bool {
                true
            }
        })*
    };
}
pub(crate) use input_fault_always;

/// A failure of the machine (a read or write the system refused) is never
/// the input's fault; a stage that knows better wraps it in its own enum.
impl InputFault for std::io::Error {
    fn is_input_fault(&self) -> bool {
        false
    }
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

    #[derive(Debug, thiserror::Error)]
    #[error("x.csv: cannot open")]
    struct Open(#[source] std::io::Error);

    #[test]
    fn chain_prints_each_cause_once() {
        let e = Open(std::io::Error::new(
            std::io::ErrorKind::NotFound,
            "no such file",
        ));
        assert_eq!(describe_chain(&e), "x.csv: cannot open: no such file");
        assert!(!std::io::Error::other("disk").is_input_fault());
    }

    #[derive(Debug, thiserror::Error)]
    #[error("disk: no such file")]
    struct Repeats(#[source] std::io::Error);

    #[test]
    fn chain_skips_a_cause_already_said() {
        let e = Repeats(std::io::Error::other("no such file"));
        assert_eq!(describe_chain(&e), "disk: no such file");
    }
}
