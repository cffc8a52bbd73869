//! The command's own prints to standard output and standard error.
//!
//! `println!` and `eprintln!` panic when their stream cannot be written (a
//! closed pipe, a full disk, a closed stderr), which exits 101. Every print
//! of the CLI goes through the macros defined in `cli/mod.rs` instead:
//!
//! - `outln!` / `out!` write to stdout, flush, and return the `io::Result`,
//!   (as [`StdoutError`]), so the caller's `?` turns a closed pipe into exit 0 and any other write
//!   error (ENOSPC on `> /dev/full`) into exit 1 (see [`super::exit`]);
//! - `errln!` writes a diagnostic to stderr and ignores a failure there: with
//!   stderr closed there is nobody to tell, and the exit code still says how
//!   the run went.

use std::fmt::Arguments;
use std::io::Write;

/// Standard output could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot write to standard output")]
pub struct StdoutError(#[source] pub std::io::Error);

/// Write `args` to stdout and flush it.
pub fn write_out(args: Arguments<'_>) -> Result<(), StdoutError> {
    let mut s = std::io::stdout().lock();
    s.write_fmt(args)
        .and_then(|()| s.flush())
        .map_err(StdoutError)
}

impl debristrack::error::InputFault for StdoutError {
    /// Standard output refusing a write is the system's fault.
    fn is_input_fault(&self) -> bool {
        false
    }
}

/// Write `args` to stderr; a failure is ignored (see the module doc).
pub fn write_err(args: Arguments<'_>) {
    let mut s = std::io::stderr().lock();
    let _ = s.write_fmt(args);
    let _ = s.flush();
}
