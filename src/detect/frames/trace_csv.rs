//! The sync light's brightness trace as CSV (`frame,brightness`), written
//! by `detect-sync --trace` and `process`'s sync stage; and the reads a
//! frame source makes, for a command's path plan.
//!
//! No thesis equation.

use super::FrameSource;
use crate::io::{Output, OutputError, PathPlan};
use std::path::Path;

/// Why a trace could not be written.
#[derive(Debug, thiserror::Error)]
pub enum TraceWriteError {
    /// The output.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A write (its message names the file).
    #[error(transparent)]
    Write(#[from] std::io::Error),
}

impl crate::error::InputFault for TraceWriteError {
    fn is_input_fault(&self) -> bool {
        match self {
            TraceWriteError::Output(e) => crate::error::InputFault::is_input_fault(e),
            TraceWriteError::Write(_) => false,
        }
    }
}

/// Write `trace` (`(frame, mean brightness)`) to `path` as
/// `frame,brightness`, 3 decimals.
pub fn write_brightness_trace(path: &Path, trace: &[(i64, f64)]) -> Result<(), TraceWriteError> {
    let mut out = Output::create(Some(path))?;
    writeln!(out.writer(), "frame,brightness")?;
    for (f, b) in trace {
        writeln!(out.writer(), "{f},{b:.3}")?;
    }
    out.finish()?;
    Ok(())
}

/// Add what `source` reads to `plan`: the video file, or the folder and its
/// frames.
pub fn plan_frames<'a>(plan: &'a mut PathPlan, source: &FrameSource) -> &'a mut PathPlan {
    if source.is_video() {
        plan.read(source.path())
    } else {
        plan.read_dir(source.path(), source.files().iter().map(|f| &f.path))
    }
}
