//! Argus (Jackson et al. 2016) 2D exports: `<track>_cam_<n>_x`,
//! `<track>_cam_<n>_y` per camera, a row per frame from 1, `NaN` or empty
//! where not digitised, pixels with the origin at the image's lower-left
//! corner and y up. Reading converts them with the image height
//! ([`argus_to_corner`]), which the file does not record: the caller
//! gives it. No thesis equation.

use super::{read_wide, CameraColumn, InterchangeError, WideTrack};
use crate::io::pixel_convention::{argus_to_corner, PixelConvention};
use std::path::Path;

/// The column form, for messages.
const COLUMN_FORM: &str = "`<track>_cam_<N>_x|y` (Argus 2D points)";

/// A column name `<track>_cam_<N>_<x|y>` and its partner's name.
fn parse_column(name: &str) -> Option<(CameraColumn, String)> {
    let (rest, axis_text) = name.rsplit_once('_')?;
    let (axis, partner) = match axis_text {
        "x" => (0, "y"),
        "y" => (1, "x"),
        _ => return None,
    };
    let (head, cam) = rest.rsplit_once('_')?;
    let camera: u32 = cam.parse().ok()?;
    let track = head.strip_suffix("_cam")?;
    CameraColumn::named(track, camera, axis, format!("{rest}_{partner}"))
}

/// Read track `track` (default: the first) of cameras `cameras` from an
/// Argus points file of images `height_px` tall, in convention `to`.
pub fn read_points(
    path: &Path,
    track: Option<&str>,
    cameras: [u32; 2],
    height_px: f64,
    to: PixelConvention,
) -> Result<WideTrack, InterchangeError> {
    let mut t = read_wide(path, track, cameras, COLUMN_FORM, parse_column)?;
    for (_, p) in t.camera1.iter_mut().chain(t.camera2.iter_mut()) {
        *p = to.from_corner(argus_to_corner(*p, height_px));
    }
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn argus_columns_parse() {
        let (c, p) = parse_column("ball_cam_2_y").unwrap();
        assert_eq!((c.track.as_str(), c.camera, c.axis), ("ball", 2, 1));
        assert_eq!(p, "ball_cam_2_x");
        for bad in ["ball_cam2_x", "ball_cam_1_X", "_cam_1_x", "frame"] {
            assert!(parse_column(bad).is_none(), "{bad}");
        }
    }

    #[test]
    fn a_file_reads_with_y_flipped() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.csv");
        let text = "b_cam_1_x,b_cam_1_y,b_cam_2_x,b_cam_2_y\n10,470,NaN,NaN\n,,3.5,0.5\n";
        std::fs::write(&p, text).unwrap();
        let t = read_points(&p, None, [1, 2], 480.0, PixelConvention::Corner).unwrap();
        assert_eq!(t.camera1, vec![(1, [10.0, 10.0])]);
        assert_eq!(t.camera2, vec![(2, [3.5, 479.5])]);
        let o = read_points(&p, None, [1, 2], 480.0, PixelConvention::Opencv).unwrap();
        assert_eq!(o.camera2, vec![(2, [3.0, 479.0])]);
    }
}
