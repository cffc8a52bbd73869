//! Adaptive (local-mean) threshold built on an integral image.
//!
//! A pixel is *dark* when `I < mean_w(x, y) - offset`, where `mean_w` is the
//! mean grey level over a `w x w` window centred on the pixel (clipped at the
//! image border). Because the comparison is local, a smooth illumination
//! gradient (vignetting, a lamp on one side) moves the mean and the pixel
//! together and the dots still come out.
//!
//! The window is either given by the caller or chosen from the data: a global
//! Otsu threshold gives a first set of blobs, whose median area gives the
//! typical dot diameter `d`, and the window is [`WINDOW_PER_DIAMETER`]` * d`
//! (at least [`MIN_WINDOW_PX`]). A window of a few dot diameters (about one to
//! two lattice spacings) is large enough that a dot never dominates its own
//! local mean and small enough to follow the lighting.

use image::GrayImage;

use super::components;

/// Smallest threshold window, px.
pub(crate) const MIN_WINDOW_PX: u32 = 15;
/// Data-driven window = this many typical dot diameters.
pub(crate) const WINDOW_PER_DIAMETER: f64 = 5.0;
/// Window (as a fraction of the shorter image side) when no blob is found by
/// the Otsu pre-pass.
const FALLBACK_WINDOW_FRACTION: f64 = 1.0 / 8.0;
/// Blobs below this many pixels are ignored when estimating the dot size.
const PREPASS_MIN_AREA_PX: u32 = 6;
/// Images of at least this many pixels are binned 2x2 for the pre-pass.
const BIN_PREPASS_ABOVE_PX: u64 = 1_000_000;

/// Summed-area table of an image (`(w+1) x (h+1)`, first row/column zero).
/// Stored modulo 2^32 (wrapping): a box sum computed with wrapping
/// arithmetic is exact while the true box sum is below 2^32, i.e. for any
/// window up to 16.8 Mpx, whatever the image size.
pub(crate) struct Integral {
    w: usize,
    sum: Vec<u32>,
}

impl Integral {
    /// Builds the table in one pass.
    pub(crate) fn new(img: &GrayImage) -> Self {
        let (w, h) = (img.width() as usize, img.height() as usize);
        let raw = img.as_raw();
        let ww = w + 1;
        let mut sum = vec![0u32; ww * (h + 1)];
        for y in 0..h {
            let mut row = 0u32;
            let src = &raw[y * w..(y + 1) * w];
            let (prev, cur) = sum[y * ww..(y + 2) * ww].split_at_mut(ww);
            for x in 0..w {
                row = row.wrapping_add(u32::from(src[x]));
                cur[x + 1] = prev[x + 1].wrapping_add(row);
            }
        }
        Self { w, sum }
    }
}

/// Dark mask: `true` where the pixel is darker than its local mean by more
/// than `offset` grey levels.
pub(crate) fn dark_mask(img: &GrayImage, integral: &Integral, win: u32, offset: f64) -> Vec<bool> {
    let (w, h) = (img.width() as usize, img.height() as usize);
    let raw = img.as_raw();
    let win = (win as usize).max(3);
    let r = win / 2;
    let ww = integral.w + 1;
    let mut mask = vec![false; w * h];
    for y in 0..h {
        let y0 = y.saturating_sub(r);
        let y1 = (y + r + 1).min(h);
        let top = &integral.sum[y0 * ww..(y0 + 1) * ww];
        let bot = &integral.sum[y1 * ww..(y1 + 1) * ww];
        let src = &raw[y * w..(y + 1) * w];
        let out = &mut mask[y * w..(y + 1) * w];
        let rows = (y1 - y0) as f64;
        for x in 0..w {
            let x0 = x.saturating_sub(r);
            let x1 = (x + r + 1).min(w);
            let s = f64::from(
                bot[x1]
                    .wrapping_add(top[x0])
                    .wrapping_sub(bot[x0])
                    .wrapping_sub(top[x1]),
            );
            let n = rows * (x1 - x0) as f64;
            // I < s/n - offset  <=>  (I + offset) * n < s (no division per pixel)
            out[x] = (f64::from(src[x]) + offset) * n < s;
        }
    }
    mask
}

/// Otsu's global threshold (the level maximising the between-class variance).
pub(crate) fn otsu_level(img: &GrayImage) -> u8 {
    let mut hist = [0u64; 256];
    for &p in img.as_raw() {
        hist[p as usize] += 1;
    }
    let total: u64 = hist.iter().sum();
    if total == 0 {
        return 128;
    }
    let sum_all: f64 = hist
        .iter()
        .enumerate()
        .map(|(i, &c)| i as f64 * c as f64)
        .sum();
    let (mut w_b, mut sum_b, mut best, mut best_t) = (0.0f64, 0.0f64, -1.0f64, 128u8);
    for (t, &c) in hist.iter().enumerate() {
        w_b += c as f64;
        if w_b == 0.0 {
            continue;
        }
        let w_f = total as f64 - w_b;
        if w_f == 0.0 {
            break;
        }
        sum_b += t as f64 * c as f64;
        let m_b = sum_b / w_b;
        let m_f = (sum_all - sum_b) / w_f;
        let between = w_b * w_f * (m_b - m_f) * (m_b - m_f);
        if between > best {
            best = between;
            best_t = t as u8;
        }
    }
    best_t
}

/// Chooses the threshold window from the data (see the module docs).
pub(crate) fn auto_window(img: &GrayImage) -> u32 {
    let (w, h) = (img.width(), img.height());
    let fallback = ((f64::from(w.min(h)) * FALLBACK_WINDOW_FRACTION) as u32).max(MIN_WINDOW_PX);
    let level = otsu_level(img);
    // large images: the pre-pass runs on 2x2 bins (a bin is dark when its
    // darkest pixel is), four times cheaper; areas are scaled back
    let bin = if u64::from(w) * u64::from(h) >= BIN_PREPASS_ABOVE_PX {
        2usize
    } else {
        1
    };
    let (bw, bh) = (w as usize / bin, h as usize / bin);
    let raw = img.as_raw();
    let mut mask = vec![false; bw * bh];
    for by in 0..bh {
        for bx in 0..bw {
            let mut dark = false;
            for dy in 0..bin {
                let row = (by * bin + dy) * w as usize;
                for dx in 0..bin {
                    dark |= raw[row + bx * bin + dx] <= level;
                }
            }
            mask[by * bw + bx] = dark;
        }
    }
    let (_, comps) = components::label(&mask, bw, bh);
    let scale = (bin * bin) as u32;
    let mut areas: Vec<u32> = comps
        .iter()
        .map(|c| (c, c.area * scale))
        .filter(|(c, a)| *a >= PREPASS_MIN_AREA_PX && !c.touches_border(bw, bh))
        .map(|(_, a)| a)
        .collect();
    if areas.is_empty() {
        return fallback;
    }
    areas.sort_unstable();
    let median = f64::from(areas[areas.len() / 2]);
    let diameter = (4.0 * median / std::f64::consts::PI).sqrt();
    let win = (WINDOW_PER_DIAMETER * diameter).round() as u32;
    let win = win.max(MIN_WINDOW_PX).min(w.max(h).max(MIN_WINDOW_PX));
    win | 1
}
