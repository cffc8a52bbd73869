//! Pixel conventions: where the pixel origin is and where pixel centres
//! fall, with exact conversions to and from the project's own `corner`
//! convention (docs/design.md §3: origin at the top-left pixel's outer
//! corner, x right, y down, centres at half-integers).
//!
//! - `corner`: the project's pixel logs and grid files; the centre of the
//!   top-left pixel is (0.5, 0.5).
//! - `opencv`: the centre of the top-left pixel is (0, 0), y down:
//!   corner = opencv + 0.5.
//! - `matlab`: MATLAB and DLTdv8, 1-based, y down: the centre of the
//!   top-left pixel is (1, 1): corner = matlab - 0.5.
//!
//! Argus's lower-left origin (y up) is not one of these: it needs the image
//! height and is converted by [`argus_to_corner`] on import only. No thesis
//! equation; which convention a file is in is the caller's to say.

use std::fmt;
use std::str::FromStr;

/// A pixel convention of a file that holds pixel coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PixelConvention {
    /// Origin at the top-left pixel's corner, centres at half-integers (the
    /// project's own).
    #[default]
    Corner,
    /// Centre of the top-left pixel at (0, 0) (OpenCV).
    Opencv,
    /// 1-based: centre of the top-left pixel at (1, 1) (MATLAB, DLTdv8).
    Matlab,
}

/// Every convention, in `--help` order.
pub const PIXEL_CONVENTIONS: [PixelConvention; 3] = [
    PixelConvention::Corner,
    PixelConvention::Opencv,
    PixelConvention::Matlab,
];

impl PixelConvention {
    /// What to add to a coordinate in this convention to get it in
    /// `corner` (the same on both axes), px.
    pub fn offset_to_corner_px(self) -> f64 {
        match self {
            PixelConvention::Corner => 0.0,
            PixelConvention::Opencv => 0.5,
            PixelConvention::Matlab => -0.5,
        }
    }

    /// `[u, v]` in this convention, in `corner`.
    pub fn to_corner(self, uv: [f64; 2]) -> [f64; 2] {
        let d = self.offset_to_corner_px();
        [uv[0] + d, uv[1] + d]
    }

    /// `[u, v]` in `corner`, in this convention.
    pub fn from_corner(self, uv: [f64; 2]) -> [f64; 2] {
        let d = self.offset_to_corner_px();
        [uv[0] - d, uv[1] - d]
    }

    /// `[u, v]` in this convention, in `to`.
    pub fn convert(self, uv: [f64; 2], to: PixelConvention) -> [f64; 2] {
        to.from_corner(self.to_corner(uv))
    }

    /// Its flag name.
    pub fn name(self) -> &'static str {
        match self {
            PixelConvention::Corner => "corner",
            PixelConvention::Opencv => "opencv",
            PixelConvention::Matlab => "matlab",
        }
    }
}

impl fmt::Display for PixelConvention {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for PixelConvention {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        PIXEL_CONVENTIONS
            .into_iter()
            .find(|c| c.name() == s.trim())
            .ok_or_else(|| format!("{s:?}: expected corner, opencv or matlab"))
    }
}

/// How a file written in a convention other than `corner` says so: its
/// first line is this prefix and the convention's name (readers skip `#`
/// lines, so the file stays a plain CSV).
pub const CONVENTION_COMMENT_PREFIX: &str = "# pixel convention: ";

/// The comment line a file written in convention `c` starts with: none for
/// `corner`, so default outputs stay as they always were.
pub fn convention_comment(c: PixelConvention) -> &'static str {
    match c {
        PixelConvention::Corner => "",
        PixelConvention::Opencv => "# pixel convention: opencv (debristrack --pixel-convention)\n",
        PixelConvention::Matlab => "# pixel convention: matlab (debristrack --pixel-convention)\n",
    }
}

/// The convention a file's first line declares: `None` when it declares
/// none (the file is `corner`), `Some(Err(name))` for an unknown name.
pub fn declared_convention(first_line: &str) -> Option<Result<PixelConvention, String>> {
    let rest = first_line
        .trim_start()
        .strip_prefix(CONVENTION_COMMENT_PREFIX)?;
    let name = rest.split_whitespace().next().unwrap_or("");
    Some(name.parse().map_err(|_| name.to_string()))
}

/// Argus's `(x, y)`, origin at the image's lower-left corner and y up, in
/// `corner`: `u = x`, `v = height - y` (`height_px`: the image height).
pub fn argus_to_corner([x, y]: [f64; 2], height_px: f64) -> [f64; 2] {
    [x, height_px - y]
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn the_top_left_pixel_centre_in_each_convention() {
        let centre = [0.5, 0.5];
        assert_eq!(PixelConvention::Opencv.from_corner(centre), [0.0, 0.0]);
        assert_eq!(PixelConvention::Matlab.from_corner(centre), [1.0, 1.0]);
        assert_eq!(PixelConvention::Corner.from_corner(centre), centre);
        assert_eq!(
            PixelConvention::Matlab.convert([1.0, 1.0], PixelConvention::Opencv),
            [0.0, 0.0]
        );
        // Argus: the bottom-left pixel of a 480-row image has its centre at
        // y = 0.5 above the lower edge, row 479.5 in corner.
        assert_eq!(argus_to_corner([0.5, 0.5], 480.0), [0.5, 479.5]);
    }

    #[test]
    fn conversions_round_trip_and_names_parse() {
        let uv = [123.456789, 9.87654321];
        for a in PIXEL_CONVENTIONS {
            assert_eq!(a.name().parse::<PixelConvention>(), Ok(a));
            for b in PIXEL_CONVENTIONS {
                let back = b.convert(a.convert(uv, b), a);
                assert_abs_diff_eq!(back[0], uv[0], epsilon = 1e-12);
                assert_abs_diff_eq!(back[1], uv[1], epsilon = 1e-12);
            }
        }
        assert!("dlt".parse::<PixelConvention>().is_err());
    }

    #[test]
    fn a_comment_declares_its_convention() {
        for c in PIXEL_CONVENTIONS {
            let line = convention_comment(c);
            let want = (c != PixelConvention::Corner).then_some(Ok(c));
            assert_eq!(declared_convention(line), want, "{c}");
        }
        assert_eq!(declared_convention("d_m,h_m,u_px,v_px"), None);
        assert_eq!(
            declared_convention("# pixel convention: argus"),
            Some(Err("argus".to_string()))
        );
    }
}
