//! Run-length connected-component labelling of the pixels of a frame that
//! differ from the background beyond the threshold (step 3 of
//! [`super::detect_object`]): horizontal runs of hit pixels, joined
//! 8-connected to the runs of the row above by union-find. Only hit pixels
//! are touched after the first scan (64-pixel chunks with no hit are skipped
//! in one step), and no label image is written.
//!
//! **Why not `imageproc::region_labelling::connected_components`.** Measured
//! on 40 rendered 1920x1080 frames (one object, 2 grey levels of noise,
//! hit = `|frame - background| >= 10`), one core, threshold + label + blob
//! areas per frame: this labeller 6.4 ms, a mask image plus imageproc's
//! labeller 420 ms (65x slower: it writes a `u32` label per pixel and runs a
//! union-find over every pixel), same 67 023 blobs
//! (`cargo test --lib run_labeller_timing -- --ignored --nocapture`, test
//! profile = opt-level 3, on a shared, loaded machine). It stays.
//!
//! No thesis equation. Which blobs are candidates is the caller's.

use super::Roi;

/// A horizontal run of above-threshold pixels: row `y`, columns `x0..x1`.
#[derive(Clone, Copy)]
pub(crate) struct Run {
    pub(crate) y: u32,
    pub(crate) x0: u32,
    pub(crate) x1: u32,
}

fn find(parent: &mut [u32], mut i: u32) -> u32 {
    while parent[i as usize] != i {
        let p = parent[parent[i as usize] as usize];
        parent[i as usize] = p;
        i = p;
    }
    i
}

fn union(parent: &mut [u32], a: u32, b: u32) {
    let (ra, rb) = (find(parent, a), find(parent, b));
    if ra != rb {
        let (lo, hi) = if ra < rb { (ra, rb) } else { (rb, ra) };
        parent[hi as usize] = lo;
    }
}

/// Runs of hit pixels with their component: `roots[i]` is the root run of
/// run `i`'s component, `area[root]` its pixel count (0 for other runs).
pub(crate) struct Labelled {
    /// Runs in raster order.
    pub runs: Vec<Run>,
    /// Root run index of every run.
    pub roots: Vec<u32>,
    /// Pixel count per root run.
    pub area: Vec<usize>,
}

/// Labels the pixels of `roi` where `hit(frame, background)` holds.
pub(crate) fn label_runs(
    fr: &[u8],
    bg: &[u8],
    stride: usize,
    roi: Roi,
    hit: impl Fn(u8, u8) -> bool,
) -> Labelled {
    let (rx0, rx1) = (roi.x as usize, (roi.x + roi.w) as usize);
    let (ry0, ry1) = (roi.y as usize, (roi.y + roi.h) as usize);
    let mut runs: Vec<Run> = Vec::new();
    let mut parent: Vec<u32> = Vec::new();
    let mut prev = 0..0;
    for y in ry0..ry1 {
        let f = &fr[y * stride + rx0..y * stride + rx1];
        let b = &bg[y * stride + rx0..y * stride + rx1];
        let cur_start = runs.len();
        let mut open: Option<usize> = None;
        let mut x = 0usize;
        const CHUNK: usize = 64;
        for (fc, bc) in f.chunks(CHUNK).zip(b.chunks(CHUNK)) {
            let any = fc
                .iter()
                .zip(bc)
                .fold(0u8, |a, (&fv, &bv)| a | u8::from(hit(fv, bv)));
            if any == 0 {
                if let Some(x0) = open.take() {
                    runs.push(Run {
                        y: y as u32,
                        x0: (rx0 + x0) as u32,
                        x1: (rx0 + x) as u32,
                    });
                }
                x += fc.len();
                continue;
            }
            for (&fv, &bv) in fc.iter().zip(bc) {
                match (hit(fv, bv), open) {
                    (true, None) => open = Some(x),
                    (false, Some(x0)) => {
                        runs.push(Run {
                            y: y as u32,
                            x0: (rx0 + x0) as u32,
                            x1: (rx0 + x) as u32,
                        });
                        open = None;
                    }
                    _ => {}
                }
                x += 1;
            }
        }
        if let Some(x0) = open {
            runs.push(Run {
                y: y as u32,
                x0: (rx0 + x0) as u32,
                x1: (rx0 + x) as u32,
            });
        }
        let mut p = prev.start;
        for i in cur_start..runs.len() {
            parent.push(i as u32);
            let r = runs[i];
            while p < prev.end && runs[p].x1 < r.x0 {
                p += 1;
            }
            let mut q = p;
            while q < prev.end && runs[q].x0 <= r.x1 {
                union(&mut parent, i as u32, q as u32);
                q += 1;
            }
        }
        prev = cur_start..runs.len();
    }

    // Component areas.
    let mut area = vec![0usize; runs.len()];
    let mut roots = vec![0u32; runs.len()];
    for (i, r) in runs.iter().enumerate() {
        let root = find(&mut parent, i as u32);
        roots[i] = root;
        area[root as usize] += (r.x1 - r.x0) as usize;
    }
    Labelled { runs, roots, area }
}
