//! An imported track's two cameras written as the pixel logs `track` reads
//! (`log1.csv`, `log2.csv` in a folder that appears only when both are
//! written), each first checked as a pixel log.
//!
//! No thesis equation. Reading the other tool's file is [`super::dltdv8`]'s
//! and [`super::argus`]'s.

use super::{FramePoint, WideTrack};
use crate::io::pixel_convention::{convention_comment, PixelConvention};
use crate::io::{Output, OutputDir, OutputError, OutputKind};
use crate::pixel_log::{check_pixel_log, write_pixel_log, PixelObs};
use std::path::{Path, PathBuf};

/// Why an imported track could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ImportWriteError {
    /// A camera without points, or points a pixel log cannot hold.
    #[error("{0}")]
    Refused(String),
    /// The output folder or a log.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A write (its message names the file).
    #[error(transparent)]
    Write(#[from] std::io::Error),
}

impl crate::error::InputFault for ImportWriteError {
    fn is_input_fault(&self) -> bool {
        match self {
            ImportWriteError::Refused(_) => true,
            ImportWriteError::Output(e) => e.is_input_fault(),
            ImportWriteError::Write(_) => false,
        }
    }
}

/// The pixel logs of the folder `out`: camera 1's and camera 2's.
pub fn imported_logs(out: &Path) -> [PathBuf; 2] {
    [out.join("log1.csv"), out.join("log2.csv")]
}

/// Check both cameras of `track` (read from `file`) as pixel logs, then
/// write them into `out` ([`imported_logs`]) in `convention`, which their
/// first line declares unless it is `corner`.
pub fn write_imported_logs(
    track: &WideTrack,
    file: &Path,
    out: &Path,
    convention: PixelConvention,
) -> Result<[PathBuf; 2], ImportWriteError> {
    for (k, (points, camera)) in [&track.camera1, &track.camera2]
        .into_iter()
        .zip(track.cameras)
        .enumerate()
    {
        if points.is_empty() {
            return Err(ImportWriteError::Refused(format!(
                "{}: track {} has no digitised point in file camera {camera} (camera {}): a pixel log needs at least one (choose others with --cameras)",
                file.display(),
                track.track,
                k + 1
            )));
        }
        check_pixel_log(&as_obs(points)).map_err(|e| {
            ImportWriteError::Refused(format!("{}: camera {camera}: {e}", file.display()))
        })?;
    }
    let logs = imported_logs(out);
    let guard = OutputDir::open(out, OutputKind::Import)?;
    for (path, points) in logs.iter().zip([&track.camera1, &track.camera2]) {
        let mut o = Output::create(Some(path))?;
        o.writer()
            .write_all(convention_comment(convention).as_bytes())?;
        write_pixel_log(&mut o, &as_obs(points))?;
        o.finish()?;
    }
    guard.commit()?;
    Ok(logs)
}

fn as_obs(points: &[FramePoint]) -> Vec<PixelObs> {
    points.iter().map(|&p| PixelObs::from(p)).collect()
}
