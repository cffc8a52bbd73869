//! `debristrack process`: one experiment file run from camera frames to a
//! report. The experiment file ([`experiment`]); the stage keys and the
//! small manifest that lets a second run skip unchanged stages
//! ([`manifest`], [`stages`]); each stage's work ([`stage_work`]: grid, sync
//! and object log per camera, then track and comparison, each calling its
//! stage's library); the whole run ([`pipeline::process_experiment`]); and
//! the sync-light mask of the object search ([`sync_mask`]). The command
//! line only prints what the run returns. No thesis equation.

pub mod experiment;
pub mod manifest;
pub mod pipeline;
pub mod stage_work;
pub mod stages;

pub use experiment::{
    read_experiment, Camera, Experiment, ExperimentError, GridSource, Located, SyncMode,
};
pub use manifest::{
    hash_file, hash_frames, HashError, StageKey, StageManifest, StageRecord, SyncReading,
    STAGE_MANIFEST,
};
pub use pipeline::{process_experiment, ProcessOutcome};
pub use stage_work::ProcessError;

use crate::detect::frames::Roi;

/// Pixels added on every side of the sync-light region when it is masked out
/// of the object search: the light's anti-aliased edge and a little blur
/// reach beyond the region a user draws around it.
pub const SYNC_MASK_MARGIN_PX: u32 = 4;

/// The region masked out of the object search for a sync light in `roi`:
/// `roi` grown by [`SYNC_MASK_MARGIN_PX`] on every side (clipped at the
/// image's top-left; the object search clips the rest).
pub fn sync_mask(roi: Roi) -> Roi {
    let m = SYNC_MASK_MARGIN_PX;
    let x = roi.x.saturating_sub(m);
    let y = roi.y.saturating_sub(m);
    Roi::new(
        x,
        y,
        roi.w.saturating_add(roi.x - x).saturating_add(m),
        roi.h.saturating_add(roi.y - y).saturating_add(m),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_mask_grows_the_region() {
        assert_eq!(sync_mask(Roi::new(8, 8, 12, 12)), Roi::new(4, 4, 20, 20));
        assert_eq!(sync_mask(Roi::new(1, 0, 5, 5)), Roi::new(0, 0, 10, 9));
    }
}
