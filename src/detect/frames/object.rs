//! Single-object detection by background difference, threshold, connected
//! components (a run-length labeller, see [`detect_object`]) and a sub-pixel
//! weighted centroid with its standard uncertainty. No thesis equation: the
//! study clicked the object in every frame; writing the pixel log is the
//! caller's.
//!
//! The uncertainty ([`ObjectHit::sigma_px`]) is the image noise propagated
//! through the centroid weights (model at [`super::centroid`]): the noise
//! σ_n of `frame − background` is 1.4826 × the MAD the robust threshold
//! reads from its difference histogram, interpolated within the bin (not
//! below [`QUANTISATION_SIGMA_GRAY`]). It covers pixel noise only, not the
//! weighting's own bias, compression, motion blur or a partly hidden
//! object; a run of frames adds what its track's scatter shows beyond it
//! ([`super::apply_track_scatter`]), a single frame cannot.

use image::GrayImage;

use super::centroid::{centroid, Centroid};
use super::runs::{label_runs, Labelled, Run};
use super::Roi;
use crate::stats::MAD_TO_SIGMA;

/// Which way the object differs from the background.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Polarity {
    /// The object is darker than the background.
    Darker,
    /// The object is lighter than the background.
    Lighter,
    /// Either (absolute difference); a blob's sign is taken from its mean.
    Either,
}

/// How the difference threshold is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Threshold {
    /// `max(k × σ, min_level)` gray levels away from the median difference,
    /// with σ = 1.4826 × MAD of the difference `frame − background` over the
    /// ROI (robust: the object covers a small part of the frame).
    Robust {
        /// Multiple of the robust noise σ.
        k: f64,
        /// Lower bound of the threshold in gray levels.
        min_level: f64,
    },
    /// A fixed level in gray levels away from the median difference.
    Fixed(f64),
}

/// Least per-pixel noise assumed for [`ObjectHit::sigma_px`], gray levels:
/// the rounding of an 8-bit pixel, uniform over one gray level
/// (σ = 1/√12), present even in a noise-free render.
pub const QUANTISATION_SIGMA_GRAY: f64 = 0.288_675_134_594_812_9;

/// A copy of `frame` with the pixels of every `exclude` region (clipped to
/// the image) replaced by the background's, so nothing there can differ.
fn mask_excluded(frame: &GrayImage, background: &GrayImage, exclude: &[Roi]) -> GrayImage {
    let mut out = frame.clone();
    let (w, h) = frame.dimensions();
    for r in exclude {
        let (x1, y1) = (
            r.x.saturating_add(r.w).min(w),
            r.y.saturating_add(r.h).min(h),
        );
        for y in r.y.min(h)..y1 {
            for x in r.x.min(w)..x1 {
                out.put_pixel(x, y, *background.get_pixel(x, y));
            }
        }
    }
    out
}

/// Options of [`detect_object`]; see [`Default`] for the defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectOptions {
    /// Object darker / lighter / either. Default [`Polarity::Either`].
    pub polarity: Polarity,
    /// Threshold rule. Default `Robust { k: 5.0, min_level: 10.0 }`.
    pub threshold: Threshold,
    /// Search region; `None` = whole frame. Default `None`.
    pub roi: Option<Roi>,
    /// Regions left out of the search (e.g. the sync light): their pixels
    /// are taken from the background before differencing. Default none.
    pub exclude: Vec<Roi>,
    /// Smallest accepted blob area in pixels (smaller blobs = noise).
    /// Default 12.
    pub min_area: usize,
    /// Largest accepted blob area in pixels. Default 200 000.
    pub max_area: usize,
    /// A candidate blob's strongest difference must reach
    /// `min_peak_factor × threshold`; weaker blobs (noise, compression
    /// artefacts around background features) are ignored. Default 2.0.
    pub min_peak_factor: f64,
    /// Dilation radius (pixels, square) of the blob mask over which the
    /// weighted centroid is taken, to include the anti-aliased rim below the
    /// threshold. Default 2.
    pub dilate: u32,
    /// Coverage weights (default `true`): each pixel of the dilated blob
    /// weighs `C × α`, `C` the blob's median contrast over its interior (the
    /// hole-filled mask eroded by `dilate`), with the coverage
    /// `α = (f − b') / (o − b')` (clamped to `[-0.5, 1.5]`) from the pixel's
    /// own expected background `b'` and the object's gray level `o` (median
    /// of the frame over the interior); where the background is nearly as
    /// dark/light as the object (`|o − b'| < C/2`, e.g. a grid dot) `α` is
    /// 1 inside the hole-filled mask and 0 outside. Background features
    /// under the object, texture and uneven lighting then do not bias the
    /// centroid, and since `α` is linear in the pixel, blur and motion blur
    /// do not either. With `false` the weights are the plain differences
    /// `±(d − m)` over the dilated mask.
    pub fill_core: bool,
    /// A frame whose mean gray level (inside the ROI) is below this is
    /// reported [`NoObject::TooDark`]. Default 20.
    pub dark_mean: f64,
    /// A frame whose mean gray level is above this is reported
    /// [`NoObject::Overexposed`]. Default 250.
    pub bright_mean: f64,
    /// A frame with more than this fraction of pixels at 255 is reported
    /// [`NoObject::Overexposed`]. Default 0.5.
    pub max_saturated_fraction: f64,
}

impl Default for ObjectOptions {
    fn default() -> Self {
        ObjectOptions {
            polarity: Polarity::Either,
            threshold: Threshold::Robust {
                k: 5.0,
                min_level: 10.0,
            },
            roi: None,
            exclude: Vec::new(),
            min_area: 12,
            max_area: 200_000,
            min_peak_factor: 2.0,
            dilate: 2,
            fill_core: true,
            dark_mean: 20.0,
            bright_mean: 250.0,
            max_saturated_fraction: 0.5,
        }
    }
}

/// A detected object.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObjectHit {
    /// Sub-pixel centroid `[u, v]` (column, row; pixel centres at integers).
    pub centroid: [f64; 2],
    /// Blob area in pixels (above threshold).
    pub area: usize,
    /// Median contrast of the blob against the background, gray levels.
    pub contrast: f64,
    /// Threshold used, gray levels from the median difference.
    pub threshold: f64,
    /// Bounding box of the blob.
    pub bbox: Roi,
    /// Standard uncertainty of each of `centroid`'s coordinates from image
    /// noise, px: `sqrt((var_u + var_v) / 2)`, one isotropic value (see
    /// the module docs for the model).
    pub sigma_px: f64,
    /// The noise σ_n of `frame − background` behind `sigma_px`, gray levels.
    pub noise_gray: f64,
    /// The blob touches the ROI (or image) border: the object may be only
    /// partly visible and its centroid biased towards the inside.
    pub touches_edge: bool,
}

/// Why a frame yields no object position.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NoObject {
    /// No blob within the area limits.
    #[error("no object found")]
    Missing,
    /// More than one blob within the area limits.
    #[error("ambiguous: {count} candidate objects")]
    Ambiguous {
        /// Number of candidate blobs.
        count: usize,
    },
    /// The frame is too dark to detect anything.
    #[error("frame too dark: mean gray level {mean:.1} below {limit:.1}")]
    TooDark {
        /// Mean gray level (ROI).
        mean: f64,
        /// The limit.
        limit: f64,
    },
    /// The frame is overexposed.
    #[error("frame overexposed: mean gray level {mean:.1}, {:.1}% of pixels saturated", saturated_fraction * 100.0)]
    Overexposed {
        /// Mean gray level (ROI).
        mean: f64,
        /// Fraction of pixels at 255.
        saturated_fraction: f64,
    },
    /// Frame and background differ in size.
    #[error("frame is {width}x{height} but the background is {bg_width}x{bg_height}")]
    SizeMismatch {
        /// Frame width.
        width: u32,
        /// Frame height.
        height: u32,
        /// Background width.
        bg_width: u32,
        /// Background height.
        bg_height: u32,
    },
    /// The ROI does not fit in the frame.
    #[error("ROI {roi} lies outside the {width}x{height} frame")]
    RoiOutside {
        /// The ROI.
        roi: Roi,
        /// Frame width.
        width: u32,
        /// Frame height.
        height: u32,
    },
}

/// Value at which the cumulative count of `hist` reaches half of `total`.
pub(super) fn hist_median(hist: &[u32], total: u64) -> usize {
    let half = total.div_ceil(2);
    let mut acc = 0u64;
    for (i, &c) in hist.iter().enumerate() {
        acc += u64::from(c);
        if acc >= half {
            return i;
        }
    }
    hist.len() - 1
}

/// The median of integer deviations `dev` (bin `k` = deviation `k`) read
/// as a continuous value: bin `k > 0` spans `[k − ½, k + ½)`, bin 0
/// `[0, ½)`, and the half count is found by linear interpolation in its bin.
/// The integer median of [`hist_median`] is too coarse for a noise of a
/// gray level or two.
pub(super) fn interpolated_median(dev: &[u32], total: u64) -> f64 {
    let half = total as f64 / 2.0;
    let mut acc = 0.0;
    for (k, &c) in dev.iter().enumerate() {
        let c = f64::from(c);
        if c > 0.0 && acc + c >= half {
            let (lo, hi) = if k == 0 {
                (0.0, 0.5)
            } else {
                (k as f64 - 0.5, k as f64 + 0.5)
            };
            return lo + (hi - lo) * (half - acc) / c;
        }
        acc += c;
    }
    dev.len() as f64
}

/// Detects the single moving object in `frame` against `background`.
///
/// Steps: (1) exposure check on the ROI (mean and saturated fraction);
/// (2) the signed difference `d = frame − background` and its median `m` and
/// MAD from a histogram (every row for ROIs up to 200 000 px, else every
/// 2nd..8th row); (3) pixels with `d − m` beyond the threshold in the chosen
/// polarity are grouped into 8-connected components (run-length labelling,
/// only above-threshold pixels are labelled); (4) components with
/// `min_area ≤ area ≤ max_area` whose peak `|d − m|` reaches
/// `min_peak_factor × threshold` are the candidates; (5) for exactly one
/// candidate the centroid is the weighted mean position over the blob mask
/// dilated by `dilate` pixels, weights `±(d − m)` refined as described at
/// [`ObjectOptions::fill_core`]. Features present in both
/// the frame and the background (grid dots) cancel in the difference.
///
/// The uncertainty [`ObjectHit::sigma_px`] is σ_n (module docs) times the
/// centroid's sensitivity to pixel noise.
///
/// A blob cut by the ROI or image border is still reported (its centroid is
/// then that of the visible part) with [`ObjectHit::touches_edge`] set.
pub fn detect_object(
    frame: &GrayImage,
    background: &GrayImage,
    opts: &ObjectOptions,
) -> Result<ObjectHit, NoObject> {
    let (w, h) = frame.dimensions();
    if background.dimensions() != (w, h) {
        return Err(NoObject::SizeMismatch {
            width: w,
            height: h,
            bg_width: background.width(),
            bg_height: background.height(),
        });
    }
    let roi = opts.roi.unwrap_or(Roi::full(w, h));
    if !roi.fits(w, h) {
        return Err(NoObject::RoiOutside {
            roi,
            width: w,
            height: h,
        });
    }
    let patched;
    let frame = if opts.exclude.is_empty() {
        frame
    } else {
        patched = mask_excluded(frame, background, &opts.exclude);
        &patched
    };
    let stride = w as usize;
    let (rx0, rx1) = (roi.x as usize, (roi.x + roi.w) as usize);
    let (ry0, ry1) = (roi.y as usize, (roi.y + roi.h) as usize);
    let fr = frame.as_raw();
    let bg = background.as_raw();

    // Pass 1: exposure statistics and difference histogram on every
    // `step`-th row (about 200 000 samples at most, every row for small ROIs).
    let step = roi.area().div_ceil(200_000).clamp(1, 8).min(roi.h as usize);
    let mut hist = vec![0u32; 511];
    let (mut sum, mut sat, mut count) = (0u64, 0u64, 0u64);
    for y in (ry0..ry1).step_by(step) {
        let f = &fr[y * stride + rx0..y * stride + rx1];
        let b = &bg[y * stride + rx0..y * stride + rx1];
        let mut rs = 0u64;
        let mut rsat = 0u64;
        for (&fv, &bv) in f.iter().zip(b) {
            rs += u64::from(fv);
            rsat += u64::from(fv == 255);
            hist[(i32::from(fv) - i32::from(bv) + 255) as usize] += 1;
        }
        sum += rs;
        sat += rsat;
        count += f.len() as u64;
    }
    let mean = sum as f64 / count as f64;
    let sat_frac = sat as f64 / count as f64;
    if mean < opts.dark_mean {
        return Err(NoObject::TooDark {
            mean,
            limit: opts.dark_mean,
        });
    }
    if mean > opts.bright_mean || sat_frac > opts.max_saturated_fraction {
        return Err(NoObject::Overexposed {
            mean,
            saturated_fraction: sat_frac,
        });
    }
    let med = hist_median(&hist, count);
    let mut dev = vec![0u32; 511];
    for (i, &c) in hist.iter().enumerate() {
        dev[i.abs_diff(med)] += c;
    }
    let mad = hist_median(&dev, count) as f64;
    let m = med as f64 - 255.0;
    let t = match opts.threshold {
        Threshold::Robust { k, min_level } => (k * MAD_TO_SIGMA * mad).max(min_level),
        Threshold::Fixed(level) => level,
    }
    .max(0.0);
    // Object pixel: d <= lo || d >= hi.
    let lo = match opts.polarity {
        Polarity::Lighter => i16::MIN,
        _ => ((m - t).ceil() as i16).saturating_sub(1),
    };
    let hi = match opts.polarity {
        Polarity::Darker => i16::MAX,
        _ => ((m + t).floor() as i16).saturating_add(1),
    };

    // Pass 2: run-length extraction and union-find labelling.
    let hit = |fv: u8, bv: u8| {
        let d = i16::from(fv) - i16::from(bv);
        (d <= lo) | (d >= hi)
    };
    let Labelled { runs, roots, area } = label_runs(fr, bg, stride, roi, hit);
    let sized = |root: usize| area[root] >= opts.min_area && area[root] <= opts.max_area;
    // Strongest |d - m| of every blob within the area limits.
    let mut peak = vec![0.0f64; runs.len()];
    for (i, r) in runs.iter().enumerate() {
        let root = roots[i] as usize;
        if !sized(root) {
            continue;
        }
        let row = r.y as usize * stride;
        for x in r.x0 as usize..r.x1 as usize {
            let d = f64::from(fr[row + x]) - f64::from(bg[row + x]);
            peak[root] = peak[root].max((d - m).abs());
        }
    }
    let min_peak = opts.min_peak_factor * t;
    let candidates: Vec<usize> = (0..runs.len())
        .filter(|&i| roots[i] as usize == i && sized(i) && peak[i] >= min_peak)
        .collect();
    let root = match candidates.len() {
        0 => return Err(NoObject::Missing),
        1 => candidates[0],
        count => return Err(NoObject::Ambiguous { count }),
    };
    let blob: Vec<Run> = (0..runs.len())
        .filter(|&i| roots[i] as usize == root)
        .map(|i| runs[i])
        .collect();
    let c: Centroid = centroid(fr, bg, stride, roi, &blob, m, opts);
    let noise_gray = (MAD_TO_SIGMA * interpolated_median(&dev, count)).max(QUANTISATION_SIGMA_GRAY);
    let [su, sv] = c.spread_px_per_gray;
    let (bx0, bx1) = blob
        .iter()
        .fold((u32::MAX, 0), |(a, b), r| (a.min(r.x0), b.max(r.x1)));
    let (by0, by1) = (blob[0].y, blob[blob.len() - 1].y + 1);
    Ok(ObjectHit {
        centroid: c.uv,
        area: area[root],
        contrast: c.contrast,
        threshold: t,
        bbox: Roi::new(bx0, by0, bx1 - bx0, by1 - by0),
        sigma_px: noise_gray * (0.5 * (su * su + sv * sv)).sqrt(),
        noise_gray,
        touches_edge: bx0 == roi.x || by0 == roi.y || bx1 == roi.x + roi.w || by1 == roi.y + roi.h,
    })
}
