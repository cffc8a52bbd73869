//! Scoring a reconstructed track against a synthetic scene's truth: 3D error
//! per frame, matched by camera-1 frame number.

use super::TruthRow;
use crate::io::csv::{CsvError, CsvReader, Finite};
use crate::Vec3;
use serde::Deserialize;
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

/// A framed position as read from a track or truth file.
#[derive(Deserialize)]
struct FramedIn {
    frame: i64,
    x_m: Finite,
    y_m: Finite,
    z_m: Finite,
}

/// A truth row as read.
#[derive(Deserialize)]
struct TruthIn {
    time_s: Finite,
    frame: i64,
    x_m: Finite,
    y_m: Finite,
    z_m: Finite,
}

/// Read `frame,x_m,y_m,z_m` rows of a track or truth file.
pub fn read_framed_positions(path: &Path) -> Result<Vec<(i64, Vec3)>, CsvError> {
    const COLS: [&str; 4] = ["frame", "x_m", "y_m", "z_m"];
    let mut r = CsvReader::open(path, &COLS, true)?;
    let mut rows = Vec::new();
    while let Some(p) = r.next_row::<FramedIn>()? {
        rows.push((p.frame, Vec3::new(p.x_m.0, p.y_m.0, p.z_m.0)));
    }
    Ok(rows)
}

/// A framed position with its stated sigmas, as read from a track.
#[derive(Deserialize)]
struct FramedSigmaIn {
    frame: i64,
    x_m: Finite,
    y_m: Finite,
    z_m: Finite,
    sigma_x_mm: Option<Finite>,
    sigma_y_mm: Option<Finite>,
    sigma_z_mm: Option<Finite>,
}

/// Per-axis sums over tracked rows with a stated sigma: squared error
/// against truth and stated variance, mm^2.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SigmaSums {
    /// Rows summed.
    pub rows: usize,
    /// Squared errors, x, y, z.
    pub err2_mm2: [f64; 3],
    /// Stated variances, x, y, z.
    pub var_mm2: [f64; 3],
}

impl SigmaSums {
    /// Pool another set of sums into these.
    pub fn add(&mut self, o: &SigmaSums) {
        self.rows += o.rows;
        for k in 0..3 {
            self.err2_mm2[k] += o.err2_mm2[k];
            self.var_mm2[k] += o.var_mm2[k];
        }
    }

    /// RMS error over RMS stated sigma, per axis (1 when the sigmas are
    /// right; NaN with no rows).
    pub fn scatter_over_sigma(&self) -> [f64; 3] {
        [0, 1, 2].map(|k| (self.err2_mm2[k] / self.var_mm2[k]).sqrt())
    }
}

/// The stated sigmas of the track at `path` (`sigma_x_mm` ... columns)
/// against `truth`, matched by frame; rows without a sigma are left out.
pub fn score_sigmas(path: &Path, truth: &[TruthRow]) -> Result<SigmaSums, CsvError> {
    const COLS: [&str; 7] = [
        "frame",
        "x_m",
        "y_m",
        "z_m",
        "sigma_x_mm",
        "sigma_y_mm",
        "sigma_z_mm",
    ];
    let by_frame: HashMap<i64, Vec3> = truth.iter().map(|t| (t.frame, t.position_m)).collect();
    let mut r = CsvReader::open(path, &COLS, true)?;
    let mut s = SigmaSums::default();
    while let Some(p) = r.next_row::<FramedSigmaIn>()? {
        let (Some(t), Some(sx), Some(sy), Some(sz)) = (
            by_frame.get(&p.frame),
            p.sigma_x_mm,
            p.sigma_y_mm,
            p.sigma_z_mm,
        ) else {
            continue;
        };
        let e = (Vec3::new(p.x_m.0, p.y_m.0, p.z_m.0) - t) * 1e3;
        for (k, sk) in [sx.0, sy.0, sz.0].into_iter().enumerate() {
            s.err2_mm2[k] += e[k] * e[k];
            s.var_mm2[k] += sk * sk;
        }
        s.rows += 1;
    }
    Ok(s)
}

/// Read a scene's `truth.csv` (`time_s,frame,x_m,y_m,z_m`).
pub fn read_truth(path: &Path) -> Result<Vec<TruthRow>, CsvError> {
    let mut r = CsvReader::open(path, &super::write::TRUTH_COLUMNS, false)?;
    let mut rows = Vec::new();
    while let Some(t) = r.next_row::<TruthIn>()? {
        rows.push(TruthRow {
            time_s: t.time_s.0,
            frame: t.frame,
            position_m: Vec3::new(t.x_m.0, t.y_m.0, t.z_m.0),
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
