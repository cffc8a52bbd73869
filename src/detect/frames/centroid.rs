//! Sub-pixel weighted centroid of a detected blob: hole fill, the blob's
//! interior and rim (square erosion / dilation by
//! [`super::ObjectOptions::dilate`], `imageproc::morphology`), coverage
//! weights (see [`super::ObjectOptions::fill_core`]), and the centroid's
//! sensitivity to pixel noise. No thesis equation: the study read object
//! positions by hand; the caller picks the blob and supplies the noise.
//!
//! The weights are linear in the pixel values (each pixel's coverage
//! `α = (f − b') / (o − b')` against its own background), so whatever
//! spreads the object's light without moving its centre (optical blur,
//! motion blur, a blurred or supersampled anti-aliased edge, gamma on an
//! edge that is symmetric about the centre) leaves the centroid where the
//! silhouette's area centroid is. Only pixels whose background is nearly as
//! dark as the object (a grid dot under it) fall back to the hole-filled
//! mask. What the weights do not undo: shading of the object's own face
//! that is not symmetric about its centre pulls the centroid towards the
//! darker side, as with any intensity weighting.
//!
//! Noise model of the sensitivity: for `u = Σ w_i x_i / Σ w_i`, with each
//! weight responding to its pixel's difference by `g_i = ∂w_i/∂d_i` and
//! independent pixel noise σ_n, `var(u) = σ_n² Σ g_i² (x_i − u)² / (Σ w)²`
//! (first order). `g_i` is 1 for plain differences; with coverage weights
//! it is `C / (o − b')` where the coverage is not clamped, and 0 for the
//! mask-weighted pixels. The noise of the medians `C` and `o` (shared by
//! many pixels) and of the mask's shape is left out.

use super::object::{ObjectOptions, Polarity};
use super::runs::Run;
use super::Roi;
use crate::stats::median;
use image::{GrayImage, Luma};
use imageproc::distance_transform::Norm;
use imageproc::morphology::{dilate, erode};

/// Least coverage a pixel's weight is given (noise may push a pixel's
/// coverage a little below 0; a deeper value is an outlier).
const MIN_COVERAGE: f64 = -0.5;
/// Largest coverage a pixel's weight is given (above 1 by noise, or where
/// the object is darker than its median level; beyond this, an outlier).
const MAX_COVERAGE: f64 = 1.5;
/// A pixel whose background differs from the object's level by less than
/// this share of the blob's contrast (a grid dot under the object) is
/// weighted by the hole-filled mask instead of its coverage.
const MASK_FALLBACK_SHARE: f64 = 0.5;

/// A blob's weighted centroid (see [`centroid`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Centroid {
    /// `[u, v]`, px (pixel centres at integers).
    pub uv: [f64; 2],
    /// Median contrast of the blob, gray levels.
    pub contrast: f64,
    /// Standard uncertainty of `[u, v]` per gray level of pixel noise,
    /// px / gray level (see the module docs).
    pub spread_px_per_gray: [f64; 2],
}

/// Weighted centroid over the dilated blob.
pub(super) fn centroid(
    fr: &[u8],
    bg: &[u8],
    stride: usize,
    roi: Roi,
    blob: &[Run],
    m: f64,
    opts: &ObjectOptions,
) -> Centroid {
    let pad = opts.dilate as usize;
    let bx0 = blob.iter().map(|r| r.x0).min().unwrap_or(0) as usize;
    let bx1 = blob.iter().map(|r| r.x1).max().unwrap_or(0) as usize;
    let by0 = blob[0].y as usize;
    let by1 = blob[blob.len() - 1].y as usize + 1;
    // Local window: bbox grown by pad+1 (so the flood fill can go around),
    // clipped to the ROI.
    let g = pad + 1;
    let lx0 = bx0.saturating_sub(g).max(roi.x as usize);
    let ly0 = by0.saturating_sub(g).max(roi.y as usize);
    let lx1 = (bx1 + g).min((roi.x + roi.w) as usize);
    let ly1 = (by1 + g).min((roi.y + roi.h) as usize);
    let (lw, lh) = (lx1 - lx0, ly1 - ly0);
    let diff =
        |x: usize, y: usize| f64::from(fr[y * stride + x]) - f64::from(bg[y * stride + x]) - m;

    let mut mask = vec![0u8; lw * lh];
    let mut signed = 0.0;
    for r in blob {
        let y = r.y as usize;
        for x in r.x0 as usize..r.x1 as usize {
            mask[(y - ly0) * lw + x - lx0] = 1;
            signed += diff(x, y);
        }
    }
    let s = match opts.polarity {
        Polarity::Darker => -1.0,
        Polarity::Lighter => 1.0,
        Polarity::Either => {
            if signed < 0.0 {
                -1.0
            } else {
                1.0
            }
        }
    };
    // Hole fill: flood the outside (value 2) from the window border.
    let mut stack: Vec<usize> = Vec::new();
    for x in 0..lw {
        stack.push(x);
        stack.push((lh - 1) * lw + x);
    }
    for y in 0..lh {
        stack.push(y * lw);
        stack.push(y * lw + lw - 1);
    }
    while let Some(i) = stack.pop() {
        if mask[i] != 0 {
            continue;
        }
        mask[i] = 2;
        let (x, y) = (i % lw, i / lw);
        if x > 0 {
            stack.push(i - 1);
        }
        if x + 1 < lw {
            stack.push(i + 1);
        }
        if y > 0 {
            stack.push(i - lw);
        }
        if y + 1 < lh {
            stack.push(i + lw);
        }
    }
    let filled: Vec<bool> = mask.iter().map(|&v| v != 2).collect();
    let region = morph(&filled, lw, lh, pad, true);
    let core = if opts.fill_core {
        morph(&filled, lw, lh, pad, false)
    } else {
        vec![false; lw * lh]
    };
    let mut core_vals: Vec<f64> = Vec::new();
    for y in 0..lh {
        for x in 0..lw {
            if core[y * lw + x] {
                core_vals.push(s * diff(x + lx0, y + ly0));
            }
        }
    }
    let mut blob_vals: Vec<f64> = Vec::new();
    let contrast = if core_vals.len() >= 5 {
        median(&mut core_vals).unwrap_or(0.0)
    } else {
        for r in blob {
            for x in r.x0 as usize..r.x1 as usize {
                blob_vals.push(s * diff(x, r.y as usize));
            }
        }
        median(&mut blob_vals).unwrap_or(0.0)
    };
    let use_core = core_vals.len() >= 5;
    // Object gray level (median of the frame over the core), used to turn a
    // rim pixel's difference into a coverage fraction against its own
    // background value: alpha = (f - b') / (o - b'), b' = b + m.
    let obj_level = if use_core {
        let mut fv: Vec<f64> = Vec::with_capacity(core_vals.len());
        for y in 0..lh {
            for x in 0..lw {
                if core[y * lw + x] {
                    fv.push(f64::from(fr[(y + ly0) * stride + x + lx0]));
                }
            }
        }
        median(&mut fv)
    } else {
        None
    };
    let (mut sw, mut su, mut sv) = (0.0, 0.0, 0.0);
    // Σ g², Σ g² x, Σ g² x² per axis, in window coordinates.
    let mut sens = [[0.0f64; 3]; 2];
    for y in 0..lh {
        for x in 0..lw {
            let i = y * lw + x;
            if !region[i] {
                continue;
            }
            let (gx, gy) = (x + lx0, y + ly0);
            let d = s * diff(gx, gy);
            // (weight, its derivative with respect to the pixel's difference)
            let (wgt, g) = match obj_level {
                Some(o) => {
                    let b = f64::from(bg[gy * stride + gx]) + m;
                    let full = s * (o - b);
                    if full > MASK_FALLBACK_SHARE * contrast {
                        let alpha = d / full;
                        let g = if (MIN_COVERAGE..=MAX_COVERAGE).contains(&alpha) {
                            contrast / full
                        } else {
                            0.0
                        };
                        (alpha.clamp(MIN_COVERAGE, MAX_COVERAGE) * contrast, g)
                    } else if filled[i] {
                        // Background about as dark/light as the object
                        // (e.g. a grid dot): coverage from the mask.
                        (contrast, 0.0)
                    } else {
                        (0.0, 0.0)
                    }
                }
                None => (d, 1.0),
            };
            sw += wgt;
            su += wgt * gx as f64;
            sv += wgt * gy as f64;
            let g2 = g * g;
            for (acc, c) in sens.iter_mut().zip([x as f64, y as f64]) {
                acc[0] += g2;
                acc[1] += g2 * c;
                acc[2] += g2 * c * c;
            }
        }
    }
    if sw <= 0.0 {
        return area_centroid(blob, contrast);
    }
    let uv = [su / sw, sv / sw];
    let spread = |k: usize, origin: usize| {
        let [s0, s1, s2] = sens[k];
        let c = uv[k] - origin as f64;
        (s2 - 2.0 * c * s1 + c * c * s0).max(0.0).sqrt() / sw
    };
    Centroid {
        uv,
        contrast,
        spread_px_per_gray: [spread(0, lx0), spread(1, ly0)],
    }
}

/// Degenerate weights: the area centroid of the blob mask, its uncertainty
/// per gray level that of plain-difference weights with every mask pixel
/// weighing the contrast (at least one gray level).
fn area_centroid(blob: &[Run], contrast: f64) -> Centroid {
    let (mut n, mut s1, mut s2) = (0.0, [0.0; 2], [0.0; 2]);
    for r in blob {
        for x in r.x0..r.x1 {
            let p = [f64::from(x), f64::from(r.y)];
            n += 1.0;
            for k in 0..2 {
                s1[k] += p[k];
                s2[k] += p[k] * p[k];
            }
        }
    }
    let uv = [s1[0] / n, s1[1] / n];
    let sd =
        |k: usize| (s2[k] / n - uv[k] * uv[k]).max(0.0).sqrt() / (n.sqrt() * contrast.max(1.0));
    Centroid {
        uv,
        contrast,
        spread_px_per_gray: [sd(0), sd(1)],
    }
}

/// Largest square dilation / erosion radius, px (imageproc's distance
/// transform counts in `u8` and saturates at 255).
const MAX_MORPH_RADIUS_PX: usize = 254;

/// Square (L-infinity) dilation (`grow`) or erosion of a boolean `w x h`
/// mask by radius `r` (at most [`MAX_MORPH_RADIUS_PX`]), with
/// `imageproc::morphology`; outside the window counts as `false`, so an
/// eroded pixel must lie `r` px inside the window.
fn morph(mask: &[bool], w: usize, h: usize, r: usize, grow: bool) -> Vec<bool> {
    if r == 0 {
        return mask.to_vec();
    }
    let r = r.min(MAX_MORPH_RADIUS_PX);
    let img = GrayImage::from_fn(w as u32, h as u32, |x, y| {
        Luma([if mask[y as usize * w + x as usize] {
            255
        } else {
            0
        }])
    });
    let k = r as u8;
    let out = if grow {
        dilate(&img, Norm::LInf, k)
    } else {
        erode(&img, Norm::LInf, k)
    };
    let inside = |i: usize| {
        let (x, y) = (i % w, i / w);
        x >= r && x + r < w && y >= r && y + r < h
    };
    out.as_raw()
        .iter()
        .enumerate()
        .map(|(i, &v)| v != 0 && (grow || inside(i)))
        .collect()
}
