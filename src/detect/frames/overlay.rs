//! Check picture of a detect-object hit: the frame in grey with a red cross
//! (arms [`HIT_CROSS_HALF_PX`]) on the pixel holding the centroid, drawn with
//! `imageproc::drawing`. No thesis equation; writing the picture is the
//! caller's.

use image::{GrayImage, Rgb, RgbImage};
use imageproc::drawing::draw_line_segment_mut;

/// Half-length of the cross arms, px.
pub const HIT_CROSS_HALF_PX: i64 = 12;
/// Colour of the cross.
const HIT_COLOUR: Rgb<u8> = Rgb([255, 0, 0]);

/// The frame in grey with a red cross at `centroid` `[u, v]` (pixel `i`
/// covers `[i, i + 1)`; parts off the image are clipped).
pub fn draw_hit_overlay(frame: &GrayImage, centroid: [f64; 2]) -> RgbImage {
    let mut rgb = RgbImage::from_fn(frame.width(), frame.height(), |x, y| {
        let g = frame.get_pixel(x, y)[0];
        Rgb([g, g, g])
    });
    let (x, y) = (centroid[0].floor() as f32, centroid[1].floor() as f32);
    let h = HIT_CROSS_HALF_PX as f32;
    draw_line_segment_mut(&mut rgb, (x - h, y), (x + h, y), HIT_COLOUR);
    draw_line_segment_mut(&mut rgb, (x, y - h), (x, y + h), HIT_COLOUR);
    rgb
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::Luma;

    #[test]
    fn cross_is_on_the_centroid_pixel_and_clipped_at_the_edge() {
        let frame = GrayImage::from_pixel(40, 30, Luma([90]));
        let ov = draw_hit_overlay(&frame, [10.7, 5.2]);
        assert_eq!(ov.get_pixel(10, 5).0, [255, 0, 0]);
        assert_eq!(ov.get_pixel(22, 5).0, [255, 0, 0]);
        assert_eq!(ov.get_pixel(10, 17).0, [255, 0, 0]);
        assert_eq!(ov.get_pixel(23, 5).0, [90, 90, 90]);
        assert_eq!(ov.get_pixel(11, 6).0, [90, 90, 90]);
        let corner = draw_hit_overlay(&frame, [0.5, 0.5]);
        assert_eq!(corner.get_pixel(0, 0).0, [255, 0, 0]);
    }
}
