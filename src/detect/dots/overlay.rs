//! Check picture: the input in grey, a green cross at every placed dot (the
//! anchor in blue, larger), a red cross at every rejected blob, and the
//! `column,row` label (tiny built-in 3x5 font) at every
//! [`LABEL_EVERY`]-th column and row. Crosses are drawn with
//! `imageproc::drawing`; the labels are plotted pixel by pixel (imageproc's
//! text needs a font file). No thesis equation; the picture is for the eye.

use image::{GrayImage, Rgb, RgbImage};
use imageproc::drawing::draw_line_segment_mut;

use super::GridDetection;

/// Half-length of a cross arm, px.
pub const CROSS_HALF_PX: i64 = 4;
/// Label dots whose column and row are both multiples of this.
pub const LABEL_EVERY: i32 = 5;
const PLACED: Rgb<u8> = Rgb([0, 220, 0]);
const ANCHOR: Rgb<u8> = Rgb([40, 90, 255]);
const REJECTED: Rgb<u8> = Rgb([255, 0, 0]);
const LABEL: Rgb<u8> = Rgb([255, 200, 0]);

/// 3x5 glyphs for `0-9`, `,` and `-` (rows top to bottom, 3 bits each).
const GLYPHS: [[u8; 5]; 12] = [
    [7, 5, 5, 5, 7],
    [2, 6, 2, 2, 7],
    [7, 1, 7, 4, 7],
    [7, 1, 3, 1, 7],
    [5, 5, 7, 1, 1],
    [7, 4, 7, 1, 7],
    [7, 4, 7, 5, 7],
    [7, 1, 1, 2, 2],
    [7, 5, 7, 5, 7],
    [7, 5, 7, 1, 7],
    [0, 0, 0, 2, 4],
    [0, 0, 7, 0, 0],
];

fn put(out: &mut RgbImage, x: i64, y: i64, c: Rgb<u8>) {
    if x >= 0
        && y >= 0
        && (x as u64) < u64::from(out.width())
        && (y as u64) < u64::from(out.height())
    {
        out.put_pixel(x as u32, y as u32, c);
    }
}

/// A cross of arms `half` px centred on the pixel holding `(u, v)` (pixel
/// `i` covers `[i, i + 1)`).
pub(crate) fn draw_cross(out: &mut RgbImage, u: f64, v: f64, half: i64, c: Rgb<u8>) {
    let (x, y) = (u.floor() as f32, v.floor() as f32);
    let h = half as f32;
    draw_line_segment_mut(out, (x - h, y), (x + h, y), c);
    draw_line_segment_mut(out, (x, y - h), (x, y + h), c);
}

fn text(out: &mut RgbImage, x0: i64, y0: i64, s: &str, c: Rgb<u8>) {
    let mut x = x0;
    for ch in s.chars() {
        let g = match ch {
            '0'..='9' => GLYPHS[(ch as u8 - b'0') as usize],
            ',' => GLYPHS[10],
            '-' => GLYPHS[11],
            _ => [0; 5],
        };
        for (r, bits) in g.iter().enumerate() {
            for b in 0..3 {
                if bits & (4 >> b) != 0 {
                    put(out, x + b, y0 + r as i64, c);
                }
            }
        }
        x += 4;
    }
}

/// Draws the check picture of `det` over `img` (see the module docs).
pub fn draw_overlay(img: &GrayImage, det: &GridDetection) -> RgbImage {
    let mut out = RgbImage::from_fn(img.width(), img.height(), |x, y| {
        let g = img.get_pixel(x, y)[0];
        Rgb([g, g, g])
    });
    for r in &det.rejected {
        draw_cross(&mut out, r.u_px, r.v_px, CROSS_HALF_PX, REJECTED);
    }
    for (n, d) in det.dots.iter().enumerate() {
        let anchor = n == det.anchor_index;
        let (c, half) = if anchor {
            (ANCHOR, 2 * CROSS_HALF_PX)
        } else {
            (PLACED, CROSS_HALF_PX)
        };
        draw_cross(&mut out, d.u_px, d.v_px, half, c);
        if anchor || (d.column % LABEL_EVERY == 0 && d.row % LABEL_EVERY == 0) {
            let s = format!("{},{}", d.column, d.row);
            text(&mut out, d.u_px as i64 + 3, d.v_px as i64 + 3, &s, LABEL);
        }
    }
    out
}
