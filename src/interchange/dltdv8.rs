//! DLTdv8 (Hedrick 2008) files: its 2D `xypts.csv` read into pixel logs
//! and written from them, and a 3D track written as `xyzpts.csv` with its
//! residual file.
//!
//! - `xypts.csv`: `pt1_cam1_X,pt1_cam1_Y,pt1_cam2_X,...` (or, in newer
//!   exports, `<name>_cam1_U,<name>_cam1_V,...`); the first data row is
//!   frame 1, rows already aligned by DLTdv8's camera offsets; `NaN` where
//!   not digitised. Pixels are MATLAB's: 1-based, origin at the top-left,
//!   y down ([`PixelConvention::Matlab`]).
//! - `xyzpts.csv`: `<name>_X,<name>_Y,<name>_Z`, a row per frame from 1.
//! - `xyzres.csv`: `<name>_dltres`. DLTdv8's residual is a reprojection
//!   error in pixels; debristrack has the rays' miss distance instead, so
//!   this column holds the miss distance in the track's length unit (m).
//!
//! No thesis equation. Left to callers: choosing files and conventions.

use super::{read_wide, CameraColumn, InterchangeError, WideTrack};
use crate::gridmap::grid_csv::MAX_PIXEL_COORD_PX;
use crate::io::csv_write::{write_rows, Fixed};
use crate::io::pixel_convention::PixelConvention;
use crate::io::CsvReader;
use crate::pixel_log::PixelObs;
use std::io::Write;
use std::path::Path;

/// The column form, for messages.
const COLUMN_FORM: &str = "`<track>_cam<N>_X|Y` or `<track>_cam<N>_U|V` (DLTdv8 xypts)";

/// Decimals of the pixel and position values written (DLTdv8 writes more
/// than any digitising resolves; 6 keeps a round trip within 1e-6).
const DECIMALS: usize = 6;

/// The two header styles of `xypts.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum HeaderStyle {
    /// `pt1_cam1_X,pt1_cam1_Y` (classic DLTdv).
    #[default]
    Xy,
    /// `<name>_cam1_U,<name>_cam1_V` (newer DLTdv8 exports).
    Uv,
}

impl HeaderStyle {
    /// The axis letters.
    fn axes(self) -> [&'static str; 2] {
        match self {
            HeaderStyle::Xy => ["X", "Y"],
            HeaderStyle::Uv => ["U", "V"],
        }
    }
}

/// A column name `<track>_cam<N>_<X|Y|U|V>` and its partner's name.
fn parse_column(name: &str) -> Option<(CameraColumn, String)> {
    let (rest, axis_text) = name.rsplit_once('_')?;
    let (axis, partner) = match axis_text {
        "X" => (0, "Y"),
        "Y" => (1, "X"),
        "U" => (0, "V"),
        "V" => (1, "U"),
        _ => return None,
    };
    let (track, cam) = rest.rsplit_once('_')?;
    let camera: u32 = cam.strip_prefix("cam")?.parse().ok()?;
    CameraColumn::named(track, camera, axis, format!("{rest}_{partner}"))
}

/// Read track `track` (default: the first) of cameras `cameras` from an
/// `xypts.csv`, its pixels converted from DLTdv8's to `to`.
pub fn read_xypts(
    path: &Path,
    track: Option<&str>,
    cameras: [u32; 2],
    to: PixelConvention,
) -> Result<WideTrack, InterchangeError> {
    let mut t = read_wide(path, track, cameras, COLUMN_FORM, parse_column)?;
    for (_, p) in t.camera1.iter_mut().chain(t.camera2.iter_mut()) {
        *p = PixelConvention::Matlab.convert(*p, to);
    }
    Ok(t)
}

/// Default most frames a DLTdv8 file is written with (`--max-frames`):
/// DLTdv8 has a row for every frame from 1 to the last, so one late frame
/// number makes a file of that many rows. A million rows (about 40 MB;
/// 9 minutes at 1,000 fps) is far beyond a laboratory trial.
pub const DEFAULT_MAX_FRAMES: usize = 1_000_000;

/// Frame `frame` (line `line` of `path`) as a DLTdv8 row index: refused
/// below 1 and above `max_frames`, before any row is allocated or written.
fn check_frame(
    path: &Path,
    line: usize,
    frame: i64,
    max_frames: usize,
) -> Result<usize, InterchangeError> {
    let unwritable = |why: String| InterchangeError::Unwritable {
        path: path.into(),
        line,
        why,
    };
    let k = usize::try_from(frame)
        .ok()
        .filter(|&k| k >= 1)
        .ok_or_else(|| {
            unwritable(format!(
                "frame {frame}: DLTdv8's frames start at 1 (renumber the file)"
            ))
        })?;
    if k > max_frames {
        return Err(unwritable(format!(
            "frame {frame} would make {frame} DLTdv8 rows (a row per frame from 1), more than the limit max_frames = {max_frames} (raise it with --max-frames, or renumber the frames)"
        )));
    }
    Ok(k - 1)
}

/// Two pixel logs as DLTdv8 rows, checked and converted, ready to write.
#[derive(Debug, Clone, PartialEq)]
pub struct XyRows {
    /// Per frame from 1: camera 1's and camera 2's point (`NaN` where none),
    /// in MATLAB pixels.
    pub rows: Vec<[f64; 4]>,
}

/// The two cameras' pixel logs (in convention `from`) as DLTdv8 rows: a
/// row per frame from 1 to the last frame of either log. Every frame is
/// checked (frame numbers from 1, at most `max_frames`) and every pixel (within
/// the pixel logs' limit, as [`read_xypts`] checks) before a row is made.
pub fn xypts_rows(
    logs: [(&Path, &[PixelObs]); 2],
    from: PixelConvention,
    max_frames: usize,
) -> Result<XyRows, InterchangeError> {
    let mut last = 0;
    for (path, log) in logs {
        for o in log {
            last = last.max(check_frame(path, o.line, o.frame, max_frames)? + 1);
        }
    }
    let mut rows = vec![[f64::NAN; 4]; last];
    for (c, (path, log)) in logs.into_iter().enumerate() {
        for o in log {
            let i = check_frame(path, o.line, o.frame, max_frames)?;
            let p = from.convert([o.u_px, o.v_px], PixelConvention::Matlab);
            if let Some(v) = p
                .iter()
                .find(|v| !(-MAX_PIXEL_COORD_PX..=MAX_PIXEL_COORD_PX).contains(*v))
            {
                return Err(InterchangeError::Unwritable {
                    path: path.into(),
                    line: o.line,
                    why: format!(
                        "frame {}: pixel {} in DLTdv8's convention is beyond the limit of ±{MAX_PIXEL_COORD_PX} px its reader takes",
                        o.frame,
                        crate::value_text::show_value(*v)
                    ),
                });
            }
            if let Some(r) = rows.get_mut(i) {
                r[2 * c] = p[0];
                r[2 * c + 1] = p[1];
            }
        }
    }
    Ok(XyRows { rows })
}

/// Write an `xypts.csv` of track `name` from rows made by [`xypts_rows`].
pub fn write_xypts(
    w: &mut dyn Write,
    name: &str,
    style: HeaderStyle,
    rows: &XyRows,
) -> Result<(), InterchangeError> {
    let [x, y] = style.axes();
    let columns: Vec<String> = (1..=2)
        .flat_map(|c| [format!("{name}_cam{c}_{x}"), format!("{name}_cam{c}_{y}")])
        .collect();
    let cols: Vec<&str> = columns.iter().map(String::as_str).collect();
    let rows = rows.rows.iter().map(|r| r.map(Fixed::<DECIMALS>));
    write_rows(w, &cols, rows).map_err(InterchangeError::Write)
}

/// One track row for DLTdv8: frame, position (m) and ray miss (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct XyzRow {
    /// Frame (from 1).
    pub frame: usize,
    /// Position, m.
    pub xyz_m: [f64; 3],
    /// Rays' miss distance, m (`NaN`: not a stereo track).
    pub miss_m: f64,
}

/// The rows of a track CSV (`frame`, `x_m`, `y_m`, `z_m`, and `miss_mm`
/// when present) as DLTdv8 rows: every row needs a frame from 1 to
/// `max_frames`.
pub fn read_track_rows(path: &Path, max_frames: usize) -> Result<Vec<XyzRow>, InterchangeError> {
    let mut csv = CsvReader::open(path, &["frame", "x_m", "y_m", "z_m"], true)?;
    let idx = |n: &str| csv.column(n).unwrap_or(0);
    let (f, x, y, z) = (idx("frame"), idx("x_m"), idx("y_m"), idx("z_m"));
    let miss = csv.column("miss_mm");
    let mut out = Vec::new();
    while csv.next_record()? {
        csv.check_field_count()?;
        let text = csv.field(f);
        let frame = text
            .parse::<i64>()
            .map_err(|_| InterchangeError::Unwritable {
                path: path.into(),
                line: csv.line(),
                why: format!(
                    "column {} `frame` = {text:?}: DLTdv8 rows are frames from 1",
                    f + 1
                ),
            })
            .and_then(|k| check_frame(path, csv.line(), k, max_frames))?
            + 1;
        let miss_m = match miss {
            Some(i) => csv.opt_f64(i)?.map_or(f64::NAN, |mm| mm / 1000.0),
            None => f64::NAN,
        };
        out.push(XyzRow {
            frame,
            xyz_m: [csv.f64(x)?, csv.f64(y)?, csv.f64(z)?],
            miss_m,
        });
    }
    Ok(out)
}

/// Write `xyzpts.csv` and `xyzres.csv` of track `name` from rows made by
/// [`read_track_rows`] (frames checked there): a row per frame from 1 to
/// the last, `NaN` where the track has none.
pub fn write_xyzpts(
    xyz: &mut dyn Write,
    res: &mut dyn Write,
    name: &str,
    rows: &[XyzRow],
) -> Result<(), InterchangeError> {
    let last = rows.iter().map(|r| r.frame).max().unwrap_or(0);
    let mut pts = vec![[f64::NAN; 3]; last];
    let mut miss = vec![f64::NAN; last];
    for r in rows {
        if let Some(i) = r.frame.checked_sub(1) {
            pts[i] = r.xyz_m;
            miss[i] = r.miss_m;
        }
    }
    let cols = [
        format!("{name}_X"),
        format!("{name}_Y"),
        format!("{name}_Z"),
    ];
    let cols: Vec<&str> = cols.iter().map(String::as_str).collect();
    write_rows(
        &mut *xyz,
        &cols,
        pts.iter().map(|p| p.map(Fixed::<DECIMALS>)),
    )
    .map_err(InterchangeError::Write)?;
    let res_col = format!("{name}_dltres");
    write_rows(
        &mut *res,
        &[res_col.as_str()],
        miss.iter().map(|&m| [Fixed::<DECIMALS>(m)]),
    )
    .map_err(InterchangeError::Write)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_header_styles_parse() {
        let (c, p) = parse_column("pt1_cam2_Y").unwrap();
        assert_eq!((c.track.as_str(), c.camera, c.axis), ("pt1", 2, 1));
        assert_eq!(p, "pt1_cam2_X");
        let (c, p) = parse_column("my_ball_cam1_U").unwrap();
        assert_eq!((c.track.as_str(), c.camera, c.axis), ("my_ball", 1, 0));
        assert_eq!(p, "my_ball_cam1_V");
        for bad in ["pt1_cam1_Z", "pt1_X", "_cam1_X", "pt1_camA_X", "frame"] {
            assert!(parse_column(bad).is_none(), "{bad}");
        }
    }
}
