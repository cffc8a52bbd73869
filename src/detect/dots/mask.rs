//! Dark mask of a grid picture (step 1 of [`super::detect_grid`]): an
//! adaptive (local-mean) threshold, `imageproc::contrast::adaptive_threshold`.
//!
//! A pixel is *dark* when `I <= mean_w(x, y) - ceil(offset)`, where `mean_w`
//! is the mean grey level over a `w x w` window centred on the pixel (clipped
//! at the image border; imageproc rounds it down to a whole grey level).
//! Because the comparison is local, a smooth illumination gradient
//! (vignetting, a lamp on one side) moves the mean and the pixel together and
//! the dots still come out.
//!
//! The window is either given by the caller or chosen from the data: a global
//! Otsu threshold (`imageproc::contrast::otsu_level`) gives a first set of
//! blobs, whose median area gives the typical dot diameter `d`, and the
//! window is [`WINDOW_PER_DIAMETER`]` * d` (at least [`MIN_WINDOW_PX`]). A
//! window of a few dot diameters (about one to two lattice spacings) is large
//! enough that a dot never dominates its own local mean and small enough to
//! follow the lighting.
//!
//! **Large pictures.** imageproc's integral image holds `u32` sums, which
//! overflow once a picture's total grey level passes `u32::MAX` (a white
//! picture of 16.8 Mpx), and its box sum adds two entries before subtracting,
//! which overflows at half that, [`MAX_INTEGRAL_PIXELS`] = 8.4 Mpx (a panic
//! in debug builds, a silent wrap in release). Larger pictures are
//! thresholded in horizontal bands of at most that many pixels, each padded
//! by the window's half-width so that every pixel sees its whole window: the
//! mask is the same as in one piece. A picture so wide that one padded band
//! of a single row exceeds the limit is refused
//! ([`DetectGridError::WindowTooLarge`]). The Otsu pre-pass of such a
//! picture runs on an evenly subsampled copy within the limit (imageproc's
//! histogram sums are `u32` too).

use image::{GrayImage, Luma};

use super::blobs::{self, DARK};
use super::DetectGridError;

/// Smallest threshold window, px.
pub(crate) const MIN_WINDOW_PX: u32 = 15;
/// Data-driven window = this many typical dot diameters.
pub(crate) const WINDOW_PER_DIAMETER: f64 = 5.0;
/// Most pixels thresholded in one piece: imageproc's `u32` box sum adds two
/// integral-image entries before subtracting two, so twice the total grey
/// level of a white piece must fit (`2 * 255 * n <= u32::MAX`, 8.4 Mpx).
pub const MAX_INTEGRAL_PIXELS: u64 = u32::MAX as u64 / (2 * 255);
/// Window (as a fraction of the shorter image side) when no blob is found by
/// the Otsu pre-pass.
const FALLBACK_WINDOW_FRACTION: f64 = 1.0 / 8.0;
/// Blobs below this many pixels are ignored when estimating the dot size.
const PREPASS_MIN_AREA_PX: u32 = 6;
/// Images of at least this many pixels are binned 2x2 for the pre-pass.
const BIN_PREPASS_ABOVE_PX: u64 = 1_000_000;
/// Largest useful offset, grey levels: beyond it no pixel can be dark.
const MAX_OFFSET_LEVELS: f64 = 256.0;

/// Dark mask (`DARK` where dark, 255 elsewhere) with window side `win` (made
/// at least 3) and offset `offset` grey levels (see the module docs).
pub(crate) fn dark_mask(
    img: &GrayImage,
    win: u32,
    offset: f64,
) -> Result<GrayImage, DetectGridError> {
    dark_mask_in_bands(img, win, offset, MAX_INTEGRAL_PIXELS)
}

/// [`dark_mask`] with the per-piece pixel limit as a parameter (tests use a
/// small one to check that banding does not change the mask).
pub(crate) fn dark_mask_in_bands(
    img: &GrayImage,
    win: u32,
    offset: f64,
    max_pixels: u64,
) -> Result<GrayImage, DetectGridError> {
    let r = win.max(3) / 2;
    // dark  <=>  I < floor(mean) - delta  <=>  I <= mean - ceil(offset)
    let delta = offset.ceil().clamp(0.0, MAX_OFFSET_LEVELS) as i32 - 1;
    let (w, h) = img.dimensions();
    if u64::from(w) * u64::from(h) <= max_pixels {
        return Ok(imageproc::contrast::adaptive_threshold(img, r, delta));
    }
    let too_large = || DetectGridError::WindowTooLarge {
        width: w,
        window_px: 2 * r + 1,
        max_px: max_pixels,
    };
    // rows per band, padding excluded
    let rows = (max_pixels / u64::from(w))
        .checked_sub(2 * u64::from(r))
        .filter(|&n| n > 0)
        .ok_or_else(too_large)?;
    let rows = u32::try_from(rows).unwrap_or(u32::MAX);
    let mut out = GrayImage::new(w, h);
    let mut y0 = 0u32;
    while y0 < h {
        let y1 = y0.saturating_add(rows).min(h);
        let (p0, p1) = (y0.saturating_sub(r), y1.saturating_add(r).min(h));
        let band = image::imageops::crop_imm(img, 0, p0, w, p1 - p0).to_image();
        let t = imageproc::contrast::adaptive_threshold(&band, r, delta);
        let (skip, keep) = (
            (y0 - p0) as usize * w as usize,
            (y1 - y0) as usize * w as usize,
        );
        let dst = y0 as usize * w as usize;
        out.as_mut()[dst..dst + keep].copy_from_slice(&t.as_raw()[skip..skip + keep]);
        y0 = y1;
    }
    Ok(out)
}

/// Otsu level of `img`, or of an evenly subsampled copy of at most
/// [`MAX_INTEGRAL_PIXELS`] pixels when `img` is larger.
fn otsu_within_limit(img: &GrayImage) -> u8 {
    let (w, h) = img.dimensions();
    let pixels = u64::from(w) * u64::from(h);
    if pixels <= MAX_INTEGRAL_PIXELS {
        return imageproc::contrast::otsu_level(img);
    }
    let step = ((pixels as f64 / MAX_INTEGRAL_PIXELS as f64).sqrt().ceil() as u32).max(2);
    let sub = GrayImage::from_fn(w / step, h / step, |x, y| {
        *img.get_pixel(x * step, y * step)
    });
    imageproc::contrast::otsu_level(&sub)
}

/// Chooses the threshold window from the data (see the module docs).
pub(crate) fn auto_window(img: &GrayImage) -> u32 {
    let (w, h) = (img.width(), img.height());
    let fallback = ((f64::from(w.min(h)) * FALLBACK_WINDOW_FRACTION) as u32).max(MIN_WINDOW_PX);
    let level = otsu_within_limit(img);
    // large images: the pre-pass runs on 2x2 bins (a bin is dark when its
    // darkest pixel is), four times cheaper; areas are scaled back
    let bin = if u64::from(w) * u64::from(h) >= BIN_PREPASS_ABOVE_PX {
        2u32
    } else {
        1
    };
    let (bw, bh) = (w / bin, h / bin);
    let prepass = GrayImage::from_fn(bw, bh, |bx, by| {
        let dark = (0..bin)
            .any(|dy| (0..bin).any(|dx| img.get_pixel(bx * bin + dx, by * bin + dy)[0] <= level));
        Luma([if dark { DARK } else { 255 }])
    });
    let (_, comps) = blobs::label(&prepass);
    let scale = bin * bin;
    let (bw, bh) = (bw as usize, bh as usize);
    let mut areas: Vec<f64> = comps
        .iter()
        .map(|c| (c, c.area * scale))
        .filter(|(c, a)| *a >= PREPASS_MIN_AREA_PX && !c.touches_border(bw, bh))
        .map(|(_, a)| f64::from(a))
        .collect();
    let Some(median) = crate::stats::median(&mut areas) else {
        return fallback;
    };
    let diameter = (4.0 * median / std::f64::consts::PI).sqrt();
    let win = (WINDOW_PER_DIAMETER * diameter).round() as u32;
    let win = win.max(MIN_WINDOW_PX).min(w.max(h).max(MIN_WINDOW_PX));
    win | 1
}

#[cfg(test)]
mod tests {
    use super::*;

    fn picture(w: u32, h: u32) -> GrayImage {
        GrayImage::from_fn(w, h, |x, y| {
            let dot = (x % 23).abs_diff(11).pow(2) + (y % 19).abs_diff(9).pow(2) < 30;
            Luma([if dot {
                40
            } else {
                200 + ((x * 7 + y * 13) % 41) as u8
            }])
        })
    }

    #[test]
    fn bands_give_the_one_piece_mask() {
        let img = picture(131, 97);
        let whole = dark_mask(&img, 21, 10.0).unwrap();
        assert!(whole.as_raw().contains(&DARK));
        for limit in [131 * 25, 131 * 40, 131 * 96] {
            let banded = dark_mask_in_bands(&img, 21, 10.0, limit).unwrap();
            assert_eq!(banded, whole, "limit {limit}");
        }
        assert!(matches!(
            dark_mask_in_bands(&img, 21, 10.0, 131 * 20),
            Err(DetectGridError::WindowTooLarge { .. })
        ));
    }

    #[test]
    fn white_picture_above_the_integral_limit_does_not_overflow() {
        // 4200 x 4100 = 17.2 Mpx of 255: one integral image would overflow u32
        let (w, h) = (4200u32, 4100u32);
        assert!(u64::from(w) * u64::from(h) > MAX_INTEGRAL_PIXELS);
        let mut img = GrayImage::from_pixel(w, h, Luma([255]));
        for y in 2000..2010 {
            for x in 3000..3010 {
                img.put_pixel(x, y, Luma([0]));
            }
        }
        let mask = dark_mask(&img, 31, 10.0).unwrap();
        assert_eq!(mask.get_pixel(3005, 2005)[0], DARK);
        assert_eq!(mask.get_pixel(100, 4000)[0], 255);
        let dark = mask.as_raw().iter().filter(|&&p| p == DARK).count();
        assert_eq!(dark, 100);
    }
}
