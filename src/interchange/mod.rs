//! Interchange with the field's digitising tools: DLTdv8 ([`dltdv8`]) and
//! Argus ([`argus`]) 2D exports read into two pixel logs, and tracks and
//! pixel logs written in DLTdv8's layout.
//!
//! Both tools write one wide CSV: a row per frame (the first data row is
//! frame 1), two columns per camera and track (`<track>_cam<N>_<axis>`),
//! `NaN` (or an empty field) where a point was not digitised. This module
//! holds what both share: the errors and [`read_wide`], which reads one
//! track's two cameras. What the column names look like and the pixel
//! origin are each format's. No thesis equation. Left to callers: writing
//! the logs (`crate::pixel_log`).

pub mod argus;
pub mod dltdv8;
pub mod import;

use crate::gridmap::grid_csv::MAX_PIXEL_COORD_PX;
use crate::io::{CsvError, CsvReader};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Why an interchange file cannot be used.
#[derive(Debug, Error)]
pub enum InterchangeError {
    /// Unreadable, or a CSV fault.
    #[error(transparent)]
    Csv(#[from] CsvError),
    /// A header column that is not `<track>_cam<N>_<axis>`.
    #[error("{path}:{line}:{column}: column `{name}` is not {expected}")]
    BadColumn {
        /// File.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The column name.
        name: String,
        /// The form expected.
        expected: &'static str,
    },
    /// A camera column without its other axis: an odd number of camera columns.
    #[error("{path}:{line}:{column}: column `{name}` has no partner `{partner}`: each camera needs two columns (an odd number of camera columns)")]
    Unpaired {
        /// File.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The column name.
        name: String,
        /// The missing column.
        partner: String,
    },
    /// The chosen track lacks camera 1 or 2, or the file has no track.
    #[error("{path}:{line}: {why}")]
    Tracks {
        /// File.
        path: PathBuf,
        /// 1-based line of the header.
        line: usize,
        /// What is wrong.
        why: String,
    },
    /// A row that ends before a camera's columns: the cameras' frame counts differ.
    #[error("{path}:{line}:{column}: the row ends before column `{name}` (camera {camera}): the cameras have different numbers of frames")]
    FrameCount {
        /// File.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column of the first missing field.
        column: usize,
        /// Its column name.
        name: String,
        /// Its camera.
        camera: u32,
    },
    /// One axis digitised and the other not.
    #[error("{path}:{line}:{column}: column `{name}` = {text:?}, but its partner `{partner}` is not a number")]
    HalfPoint {
        /// File.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column of the value that is not a number.
        column: usize,
        /// The name of the column that is a number.
        name: String,
        /// Its text.
        text: String,
        /// The column that is not.
        partner: String,
    },
    /// Writing an output failed (not the input's fault).
    #[error("cannot write")]
    Write(#[source] std::io::Error),
    /// A value that cannot be written in the target layout.
    #[error("{path}:{line}: {why}")]
    Unwritable {
        /// File.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// What is wrong.
        why: String,
    },
}

impl crate::error::InputFault for InterchangeError {
    fn is_input_fault(&self) -> bool {
        crate::interchange::InterchangeError::is_input_fault(self)
    }
}

impl InterchangeError {
    /// Whether the fault is the input's (everything but a failed write).
    pub fn is_input_fault(&self) -> bool {
        !matches!(self, InterchangeError::Write(_))
    }
}

/// One header column of a wide file: its track, camera and axis (0: x/u, 1: y/v).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CameraColumn {
    /// Track (point) name.
    pub track: String,
    /// Camera number, 1-based.
    pub camera: u32,
    /// 0 for the horizontal axis, 1 for the vertical.
    pub axis: usize,
}

impl CameraColumn {
    /// The column of `track` (None when the name has no track part), with
    /// the name of its partner column.
    fn named(track: &str, camera: u32, axis: usize, partner: String) -> Option<(Self, String)> {
        if track.is_empty() {
            return None;
        }
        let col = CameraColumn {
            track: track.to_string(),
            camera,
            axis,
        };
        Some((col, partner))
    }
}

/// A point digitised in one frame, in the file's own coordinates.
pub type FramePoint = (i64, [f64; 2]);

/// One track's two cameras as read: `(frame, [x, y])` per digitised frame.
#[derive(Debug, Clone, PartialEq)]
pub struct WideTrack {
    /// The track's name.
    pub track: String,
    /// The file's camera numbers read as camera 1 and camera 2.
    pub cameras: [u32; 2],
    /// Every camera number the track has in the file, increasing.
    pub cameras_in_file: Vec<u32>,
    /// Camera 1's points, frames increasing.
    pub camera1: Vec<FramePoint>,
    /// Camera 2's points.
    pub camera2: Vec<FramePoint>,
}

/// The cameras read when none are chosen.
pub const DEFAULT_CAMERAS: [u32; 2] = [1, 2];

/// Read track `track` (default: the first in the header) of the file's
/// cameras `cameras` (as camera 1 and camera 2; see [`DEFAULT_CAMERAS`])
/// from a wide file whose columns `parse_name` understands (it gives the
/// column and the name of its partner column, or `None`). Other tracks and
/// cameras are not read (the result lists the track's cameras); every
/// column must still parse and pair. Pixels beyond the pixel logs' limit
/// ([`MAX_PIXEL_COORD_PX`]) are refused at their line and column.
pub fn read_wide(
    path: &Path,
    track: Option<&str>,
    cameras: [u32; 2],
    expected: &'static str,
    parse_name: fn(&str) -> Option<(CameraColumn, String)>,
) -> Result<WideTrack, InterchangeError> {
    let mut csv = CsvReader::open_unchecked(path)?;
    let line = csv.header_line();
    let names = csv.names().to_vec();
    let mut cols = Vec::with_capacity(names.len());
    for (i, name) in names.iter().enumerate() {
        let Some((col, partner)) = parse_name(name) else {
            return Err(InterchangeError::BadColumn {
                path: path.into(),
                line,
                column: i + 1,
                name: name.clone(),
                expected,
            });
        };
        if !names.contains(&partner) {
            return Err(InterchangeError::Unpaired {
                path: path.into(),
                line,
                column: i + 1,
                name: name.clone(),
                partner,
            });
        }
        cols.push(col);
    }
    let chosen = match track {
        Some(t) => t.to_string(),
        None => match cols.first() {
            Some(c) => c.track.clone(),
            None => {
                return Err(InterchangeError::Tracks {
                    path: path.into(),
                    line,
                    why: "no columns".into(),
                })
            }
        },
    };
    let find = |camera: u32, axis: usize| {
        cols.iter()
            .position(|c| c.track == chosen && c.camera == camera && c.axis == axis)
    };
    let [c1, c2] = cameras;
    let mut cameras_in_file: Vec<u32> = cols
        .iter()
        .filter(|c| c.track == chosen)
        .map(|c| c.camera)
        .collect();
    cameras_in_file.sort_unstable();
    cameras_in_file.dedup();
    if c1 == c2 {
        return Err(InterchangeError::Tracks {
            path: path.into(),
            line,
            why: format!("cameras {c1},{c2}: choose two different cameras"),
        });
    }
    let (Some(u1), Some(v1), Some(u2), Some(v2)) =
        (find(c1, 0), find(c1, 1), find(c2, 0), find(c2, 1))
    else {
        let mut tracks: Vec<&str> = cols.iter().map(|c| c.track.as_str()).collect();
        tracks.dedup();
        return Err(InterchangeError::Tracks {
            path: path.into(),
            line,
            why: format!(
                "track `{chosen}` needs cameras {c1} and {c2} (its cameras: {}; tracks in the file: {})",
                join_numbers(&cameras_in_file),
                tracks.join(", ")
            ),
        });
    };
    let mut out = WideTrack {
        track: chosen,
        cameras,
        cameras_in_file,
        camera1: Vec::new(),
        camera2: Vec::new(),
    };
    let mut frame = 0i64;
    while csv.next_record()? {
        frame += 1;
        if csv.len() > names.len() {
            csv.check_field_count()?;
        }
        for (camera, (iu, iv)) in [(1u32, (u1, v1)), (2, (u2, v2))] {
            if csv.len() <= iu.max(iv) {
                let missing = csv.len();
                return Err(InterchangeError::FrameCount {
                    path: path.into(),
                    line: csv.line(),
                    column: missing + 1,
                    name: names[missing].clone(),
                    camera,
                });
            }
            if let Some(p) = read_pair(&csv, path, &names, iu, iv)? {
                let list = if camera == 1 {
                    &mut out.camera1
                } else {
                    &mut out.camera2
                };
                list.push((frame, p));
            }
        }
    }
    Ok(out)
}

/// Numbers joined by `, ` (`none` when empty).
pub fn join_numbers(v: &[u32]) -> String {
    if v.is_empty() {
        return "none".into();
    }
    v.iter().map(u32::to_string).collect::<Vec<_>>().join(", ")
}

/// Columns `iu`, `iv` of the current row: a point, `None` when neither is
/// a number (`NaN` or empty), an error when only one is.
fn read_pair(
    csv: &CsvReader<impl std::io::Read>,
    path: &Path,
    names: &[String],
    iu: usize,
    iv: usize,
) -> Result<Option<[f64; 2]>, InterchangeError> {
    let value = |i: usize| -> Result<Option<f64>, InterchangeError> {
        let t = csv.field(i);
        if t.is_empty() || t.eq_ignore_ascii_case("nan") {
            return Ok(None);
        }
        let v = csv.f64(i)?;
        let name = names.get(i).map_or("", String::as_str);
        Ok(Some(csv.check_magnitude(
            name,
            v,
            MAX_PIXEL_COORD_PX,
            "px",
        )?))
    };
    match (value(iu)?, value(iv)?) {
        (Some(u), Some(v)) => Ok(Some([u, v])),
        (None, None) => Ok(None),
        (Some(_), None) | (None, Some(_)) => {
            let (num, nan) = if csv.field(iu).parse::<f64>().is_ok_and(f64::is_finite) {
                (iu, iv)
            } else {
                (iv, iu)
            };
            Err(InterchangeError::HalfPoint {
                path: path.into(),
                line: csv.line(),
                column: nan + 1,
                name: names[num].clone(),
                text: csv.field(num).to_string(),
                partner: names[nan].clone(),
            })
        }
    }
}
