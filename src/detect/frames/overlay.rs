//! Check picture of a detect-object hit: the frame in grey with a red cross
//! (arms [`HIT_CROSS_HALF_PX`]) on the pixel holding the centroid, drawn with
//! `imageproc::drawing`; and every hit's picture written as
//! `overlay_NNNNN.png` ([`write_hit_overlays`]). No thesis equation.

use super::{FrameSource, FramesError, ObjectPoint};
use crate::io::{Output, OutputError};
use image::{GrayImage, Rgb, RgbImage};
use imageproc::drawing::draw_line_segment_mut;
use std::path::Path;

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

/// Why the overlays could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OverlayWriteError {
    /// A frame.
    #[error(transparent)]
    Frames(#[from] FramesError),
    /// A picture that would not encode as PNG.
    #[error("{0}")]
    Encode(String),
    /// An output file.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A write (its message names the file).
    #[error(transparent)]
    Write(#[from] std::io::Error),
}

impl crate::error::InputFault for OverlayWriteError {
    fn is_input_fault(&self) -> bool {
        match self {
            OverlayWriteError::Frames(e) => e.is_input_fault(),
            OverlayWriteError::Output(e) => e.is_input_fault(),
            OverlayWriteError::Encode(_) | OverlayWriteError::Write(_) => false,
        }
    }
}

/// Write `dir/overlay_NNNNN.png` for every hit: its frame with a red cross.
pub fn write_hit_overlays(
    dir: &Path,
    frames: &FrameSource,
    hits: &[ObjectPoint],
) -> Result<(), OverlayWriteError> {
    let wanted: Vec<i64> = hits.iter().map(|h| h.frame).collect();
    frames.for_frames(&wanted, |frame, gray| -> Result<(), OverlayWriteError> {
        let Ok(i) = hits.binary_search_by_key(&frame, |h| h.frame) else {
            return Ok(());
        };
        let rgb = draw_hit_overlay(gray, hits[i].uv_px);
        let mut bytes = Vec::new();
        rgb.write_to(
            &mut std::io::Cursor::new(&mut bytes),
            image::ImageFormat::Png,
        )
        .map_err(|e| OverlayWriteError::Encode(e.to_string()))?;
        let mut out = Output::create(Some(&dir.join(format!("overlay_{frame:05}.png"))))?;
        out.writer().write_all(&bytes)?;
        out.finish()?;
        Ok(())
    })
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
