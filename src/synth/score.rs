//! Scoring a reconstructed track against a synthetic scene's truth: 3D error
//! per frame, matched by camera-1 frame number.

use super::TruthRow;
use crate::io::{CsvError, CsvReader};
use crate::Vec3;
use std::collections::HashMap;
use std::path::Path;

/// Error figures of a track against truth.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TruthScore {
    /// Frames matched.
    pub matched: usize,
    /// RMS 3D error, mm.
    pub rms_mm: f64,
    /// Largest 3D error, mm.
    pub max_mm: f64,
}

/// Score `(frame, position)` rows against truth rows (same frame numbers).
pub fn score(track: &[(i64, Vec3)], truth: &[TruthRow]) -> TruthScore {
    let by_frame: HashMap<i64, Vec3> = truth.iter().map(|t| (t.frame, t.position_m)).collect();
    let mut s = TruthScore::default();
    let mut sum2 = 0.0;
    for (frame, p) in track {
        if let Some(t) = by_frame.get(frame) {
            let e = (*p - *t).norm() * 1e3;
            sum2 += e * e;
            s.max_mm = s.max_mm.max(e);
            s.matched += 1;
        }
    }
    if s.matched > 0 {
        s.rms_mm = (sum2 / s.matched as f64).sqrt();
    }
    s
}

/// Read `frame,x_m,y_m,z_m` rows of a track or truth file.
pub fn read_framed_positions(path: &Path) -> Result<Vec<(i64, Vec3)>, CsvError> {
    const COLS: [&str; 4] = ["frame", "x_m", "y_m", "z_m"];
    let mut r = CsvReader::open(path, &COLS, true)?;
    let idx: Vec<usize> = COLS.iter().map(|c| r.column(c).unwrap_or(0)).collect();
    let mut rows = Vec::new();
    while let Some(row) = r.next_row()? {
        rows.push((
            row.i64(idx[0])?,
            Vec3::new(row.f64(idx[1])?, row.f64(idx[2])?, row.f64(idx[3])?),
        ));
    }
    Ok(rows)
}

/// Read a scene's `truth.csv` (`time_s,frame,x_m,y_m,z_m`).
pub fn read_truth(path: &Path) -> Result<Vec<TruthRow>, CsvError> {
    const COLS: [&str; 5] = ["time_s", "frame", "x_m", "y_m", "z_m"];
    let mut r = CsvReader::open(path, &COLS, false)?;
    let i: Vec<usize> = COLS.iter().map(|c| r.column(c).unwrap_or(0)).collect();
    let mut rows = Vec::new();
    while let Some(row) = r.next_row()? {
        rows.push(TruthRow {
            time_s: row.f64(i[0])?,
            frame: row.i64(i[1])?,
            position_m: Vec3::new(row.f64(i[2])?, row.f64(i[3])?, row.f64(i[4])?),
        });
    }
    Ok(rows)
}

/// Pixel pairs of random points in the volume both cameras see, for
/// throughput benchmarks: `(camera-1 pixel, camera-2 pixel)`.
pub fn sample_pixel_pairs(
    cameras: &[super::camera::PinholeCamera; 2],
    rig: &crate::rig::Rig,
    n: usize,
    seed: u64,
) -> Vec<([f64; 2], [f64; 2])> {
    let mut rng = crate::rng::Rng::seed_from(seed);
    let mut out = Vec::with_capacity(n);
    let mut tries = 0usize;
    while out.len() < n && tries < n.saturating_mul(20).max(1000) {
        tries += 1;
        let p = [
            (rng.uniform() - 0.5) * 1.6,
            (rng.uniform() - 0.5) * 1.6,
            0.05 + rng.uniform() * 1.2,
        ];
        let q = rig.vortex_to_rig(p.into());
        if let (Some(a), Some(b)) = (cameras[0].project(q), cameras[1].project(q)) {
            if cameras[0].in_image(a, super::IMAGE_MARGIN_PX)
                && cameras[1].in_image(b, super::IMAGE_MARGIN_PX)
            {
                out.push((a, b));
            }
        }
    }
    out
}
