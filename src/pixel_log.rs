//! Pixel log, one file per camera: `frame,u_px,v_px` (docs/design.md §3). Frames with
//! no detection are absent. Frames must increase strictly down the file: the
//! reader streams, so a log of any length is read in constant memory, and a
//! repeated frame is reported with the line it first appeared on. Pixel
//! coordinates beyond [`MAX_PIXEL_COORD_PX`] are refused. A log not in
//! `corner` declares its [`PixelConvention`] on its first line (`# pixel
//! convention: matlab`, as `import` and `detect-object` write it); the reader
//! converts every row from the declared convention (or the caller's, for a
//! log that declares none; a caller's that contradicts the declaration is an
//! error) to `corner`, the convention the rest of the pipeline uses. An optional `sigma_px` column
//! (written by `detect-object`) gives each centroid's standard uncertainty
//! per axis, px; it must not be negative, and an empty field means unknown.
//! The writer adds that column when some observation carries a sigma, and
//! leaves it out otherwise (synthetic truth, imported logs).

use crate::gridmap::grid_csv::MAX_PIXEL_COORD_PX;
use crate::io::bounded::BoundedRead;
use crate::io::csv::{CsvError, CsvReader, Finite};
use crate::io::csv_write::{write_rows, Fixed};
use crate::io::output::Output;
use crate::io::pixel_convention::PixelConvention;
use crate::value_text::show_value;
use serde::{Deserialize, Serialize};
use std::fs::File;
use std::io::{BufReader, Read};
use std::path::Path;

/// The pixel-log header.
pub const LOG_COLUMNS: [&str; 3] = ["frame", "u_px", "v_px"];

/// The optional pixel-log column of each centroid's uncertainty, px.
pub const SIGMA_COLUMN: &str = "sigma_px";

/// One observation: the object's pixel in one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PixelObs {
    /// Frame number.
    pub frame: i64,
    /// Pixel column.
    pub u_px: f64,
    /// Pixel row.
    pub v_px: f64,
    /// 1-based line in the log (0 when not read from a file).
    pub line: usize,
    /// Standard uncertainty of `u_px` and `v_px` each, px (None: unknown).
    pub sigma_px: Option<f64>,
}

/// A log's pixels as the samples of a 2D track, time in frames (for
/// [`crate::local_fit`]).
pub fn track_samples(obs: &[PixelObs]) -> Vec<crate::local_fit::Sample> {
    obs.iter()
        .map(|o| crate::local_fit::Sample {
            t: o.frame as f64,
            y: [o.u_px, o.v_px],
        })
        .collect()
}

/// The per-axis pixel noise of `obs` (sorted by frame), px: the
/// leave-one-out scatter of its 2D track about local quartics
/// ([`crate::local_fit::estimate_track_noise`]); `None` when no pixel can
/// be predicted from its neighbours.
pub fn estimate_pixel_noise(obs: &[PixelObs]) -> Option<f64> {
    crate::local_fit::estimate_track_noise(&track_samples(obs)).map(|s| s.sigma)
}

/// RMS of a log's stated `sigma_px`, px, over the observations that state
/// one; `None` when none does.
pub fn stated_sigma_rms(obs: &[PixelObs]) -> Option<f64> {
    let s: Vec<f64> = obs.iter().filter_map(|o| o.sigma_px).collect();
    (!s.is_empty()).then(|| (s.iter().map(|v| v * v).sum::<f64>() / s.len() as f64).sqrt())
}

/// Observations a pixel log cannot hold: what its reader would refuse in
/// a row.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PixelLogError {
    /// A pixel coordinate beyond [`MAX_PIXEL_COORD_PX`].
    #[error("observation {index} (frame {frame}) has {column} = {} px, beyond the pixel log's limit of ±{MAX_PIXEL_COORD_PX} px", show_value(*value))]
    Range {
        /// 1-based index.
        index: usize,
        /// Its frame.
        frame: i64,
        /// `u_px` or `v_px`.
        column: &'static str,
        /// The value.
        value: f64,
    },
    /// A sigma that is negative or not finite.
    #[error("observation {index} (frame {frame}) has sigma_px = {}: must be a finite number >= 0", show_value(*value))]
    Sigma {
        /// 1-based index.
        index: usize,
        /// Its frame.
        frame: i64,
        /// The value.
        value: f64,
    },
    /// Frames that do not increase strictly.
    #[error("observation {index} has frame {frame} after frame {previous}: a log's frames increase strictly")]
    FrameOrder {
        /// 1-based index.
        index: usize,
        /// Its frame.
        frame: i64,
        /// The frame before.
        previous: i64,
    },
}

crate::error::input_fault_always!(PixelLogError);

/// Check `obs` as the pixel-log reader checks each row (pixels within
/// [`MAX_PIXEL_COORD_PX`], sigma finite and not negative, frames strictly
/// increasing): producers call it before writing, and the writer refuses
/// what fails it. (An empty log is the producer's to judge: the reader
/// refuses it, a detector that found nothing writes it.)
pub fn check_pixel_log(obs: &[PixelObs]) -> Result<(), PixelLogError> {
    let mut previous: Option<i64> = None;
    for (k, o) in obs.iter().enumerate() {
        let index = k + 1;
        for (column, value) in [("u_px", o.u_px), ("v_px", o.v_px)] {
            if !(-MAX_PIXEL_COORD_PX..=MAX_PIXEL_COORD_PX).contains(&value) {
                return Err(PixelLogError::Range {
                    index,
                    frame: o.frame,
                    column,
                    value,
                });
            }
        }
        if let Some(value) = o.sigma_px.filter(|s| !(s.is_finite() && *s >= 0.0)) {
            return Err(PixelLogError::Sigma {
                index,
                frame: o.frame,
                value,
            });
        }
        if let Some(p) = previous.filter(|&p| o.frame <= p) {
            return Err(PixelLogError::FrameOrder {
                index,
                frame: o.frame,
                previous: p,
            });
        }
        previous = Some(o.frame);
    }
    Ok(())
}

/// One pixel-log row as read.
#[derive(Deserialize)]
struct ObsIn {
    frame: i64,
    u_px: Finite,
    v_px: Finite,
    #[serde(default)]
    sigma_px: Option<Finite>,
}

/// One pixel-log row as written.
#[derive(Serialize)]
struct ObsOut {
    frame: i64,
    u_px: Fixed<4>,
    v_px: Fixed<4>,
}

/// One pixel-log row with its uncertainty, as written.
#[derive(Serialize)]
struct ObsSigmaOut {
    frame: i64,
    u_px: Fixed<4>,
    v_px: Fixed<4>,
    sigma_px: Option<Fixed<4>>,
}

/// A streaming pixel-log reader.
pub struct PixelLogReader<R> {
    csv: CsvReader<R>,
    previous: Option<(i64, usize)>,
    rows: usize,
    convention: PixelConvention,
    declared: Option<PixelConvention>,
}

impl PixelLogReader<BufReader<BoundedRead<File>>> {
    /// Open a pixel log, check its header, and read the pixel convention
    /// its first line declares (`corner` when none).
    pub fn open(path: &Path) -> Result<Self, CsvError> {
        let mut csv = CsvReader::open_unchecked(path)?;
        let declared = crate::gridmap::grid_csv::declared_in(&csv)?;
        csv.check_columns(&LOG_COLUMNS, &[SIGMA_COLUMN], false)?;
        let mut r = Self::new(csv);
        r.declared = declared;
        r.convention = declared.unwrap_or(PixelConvention::Corner);
        Ok(r)
    }
}

impl<R: Read> PixelLogReader<R> {
    /// A reader over any byte source (named `path` in errors).
    pub fn from_reader(path: &Path, reader: R) -> Result<Self, CsvError> {
        let mut csv = CsvReader::start(path, reader)?;
        csv.check_columns(&LOG_COLUMNS, &[SIGMA_COLUMN], false)?;
        Ok(Self::new(csv))
    }

    fn new(csv: CsvReader<R>) -> Self {
        PixelLogReader {
            csv,
            previous: None,
            rows: 0,
            convention: PixelConvention::Corner,
            declared: None,
        }
    }

    /// Read the log's pixels as being in `convention`, handing them out in
    /// `corner`; `None` keeps the convention the log declares (`corner`
    /// when none).
    ///
    /// # Errors
    /// [`CsvError::ConventionMismatch`] when the log declares another.
    pub fn with_convention(
        mut self,
        convention: Option<PixelConvention>,
    ) -> Result<Self, CsvError> {
        match (self.declared, convention) {
            (Some(declared), Some(given)) if declared != given => {
                Err(CsvError::ConventionMismatch {
                    path: self.csv.path().to_path_buf(),
                    declared,
                    given,
                })
            }
            (_, Some(given)) => {
                self.convention = given;
                Ok(self)
            }
            (_, None) => Ok(self),
        }
    }

    /// The convention the rows are read in.
    pub fn convention(&self) -> PixelConvention {
        self.convention
    }

    /// The next observation; `Ok(None)` at the end. An empty log (header
    /// only) is an error.
    pub fn next_obs(&mut self) -> Result<Option<PixelObs>, CsvError> {
        let obs = match self.csv.next_row::<ObsIn>()? {
            None if self.rows == 0 => {
                return Err(CsvError::NoRows {
                    path: self.csv.path().to_path_buf(),
                })
            }
            None => return Ok(None),
            Some(row) => PixelObs {
                frame: row.frame,
                u_px: self
                    .csv
                    .check_magnitude("u_px", row.u_px.0, MAX_PIXEL_COORD_PX, "px")?,
                v_px: self
                    .csv
                    .check_magnitude("v_px", row.v_px.0, MAX_PIXEL_COORD_PX, "px")?,
                line: self.csv.line(),
                sigma_px: row
                    .sigma_px
                    .map(|f| self.csv.check_non_negative(SIGMA_COLUMN, f.0))
                    .transpose()?,
            },
        };
        if let Some((previous, first_line)) = self.previous {
            if obs.frame == previous {
                return Err(CsvError::DuplicateFrame {
                    path: self.csv.path().to_path_buf(),
                    line: obs.line,
                    frame: obs.frame,
                    first_line,
                });
            }
            if obs.frame < previous {
                return Err(CsvError::FrameOrder {
                    path: self.csv.path().to_path_buf(),
                    line: obs.line,
                    frame: obs.frame,
                    previous,
                });
            }
        }
        self.previous = Some((obs.frame, obs.line));
        self.rows += 1;
        let [u_px, v_px] = self.convention.to_corner([obs.u_px, obs.v_px]);
        Ok(Some(PixelObs { u_px, v_px, ..obs }))
    }

    /// The file name used in errors.
    pub fn path(&self) -> &Path {
        self.csv.path()
    }
}

/// Write a pixel log with the contract header, plus the [`SIGMA_COLUMN`]
/// last when any observation has a sigma (an unknown one is written empty).
pub fn write_pixel_log(out: &mut Output, obs: &[PixelObs]) -> std::io::Result<()> {
    check_pixel_log(obs).map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidInput, e))?;
    if obs.iter().all(|o| o.sigma_px.is_none()) {
        let rows = obs.iter().map(|o| ObsOut {
            frame: o.frame,
            u_px: Fixed(o.u_px),
            v_px: Fixed(o.v_px),
        });
        return write_rows(out.writer(), &LOG_COLUMNS, rows);
    }
    let [frame, u, v] = LOG_COLUMNS;
    let rows = obs.iter().map(|o| ObsSigmaOut {
        frame: o.frame,
        u_px: Fixed(o.u_px),
        v_px: Fixed(o.v_px),
        sigma_px: o.sigma_px.map(Fixed),
    });
    write_rows(out.writer(), &[frame, u, v, SIGMA_COLUMN], rows)
}

/// A detector hit `(frame, [u, v])` (pixel-log convention) as a pixel-log
/// row; `line` is 0, as for every row not read from a file.
impl From<(i64, [f64; 2])> for PixelObs {
    fn from((frame, [u_px, v_px]): (i64, [f64; 2])) -> Self {
        PixelObs {
            frame,
            u_px,
            v_px,
            line: 0,
            sigma_px: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn written(obs: &[PixelObs]) -> (tempfile::TempDir, std::path::PathBuf, String) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("log.csv");
        let mut out = Output::create(Some(&path)).unwrap();
        write_pixel_log(&mut out, obs).unwrap();
        out.finish().unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        (dir, path, text)
    }

    #[test]
    fn a_declared_convention_is_read_and_a_contradicting_one_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("log.csv");
        std::fs::write(
            &path,
            "# pixel convention: matlab (debristrack --pixel-convention)\nframe,u_px,v_px\n3,11.0,21.0\n",
        )
        .unwrap();
        let first = |c: Option<PixelConvention>| {
            let mut r = PixelLogReader::open(&path).unwrap().with_convention(c)?;
            Ok::<_, CsvError>(r.next_obs().unwrap().unwrap())
        };
        // matlab's (1, 1) is corner's (0.5, 0.5): both ways give corner.
        for c in [None, Some(PixelConvention::Matlab)] {
            let o = first(c).unwrap();
            assert_eq!((o.u_px, o.v_px), (10.5, 20.5), "{c:?}");
        }
        let e = first(Some(PixelConvention::Opencv))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("log.csv:1: the file declares pixel convention matlab"),
            "{e}"
        );
        // A log declaring none is read in the caller's convention.
        std::fs::write(&path, "frame,u_px,v_px\n3,11.0,21.0\n").unwrap();
        assert_eq!(first(None).unwrap().u_px, 11.0);
        assert_eq!(first(Some(PixelConvention::Opencv)).unwrap().u_px, 11.5);
    }

    #[test]
    fn sigma_column_is_written_only_when_known_and_reads_back() {
        let hit = PixelObs {
            sigma_px: Some(0.0125),
            ..PixelObs::from((3, [10.25, 20.5]))
        };
        let obs = [hit, PixelObs::from((4, [11.0, 21.0]))];
        let (_d, path, text) = written(&obs);
        assert_eq!(
            text,
            "frame,u_px,v_px,sigma_px\n3,10.2500,20.5000,0.0125\n4,11.0000,21.0000,\n"
        );
        let mut r = PixelLogReader::open(&path).unwrap();
        let a = r.next_obs().unwrap().unwrap();
        let b = r.next_obs().unwrap().unwrap();
        assert_eq!((a.frame, a.sigma_px), (3, Some(0.0125)));
        assert_eq!((b.frame, b.sigma_px), (4, None));
        let (_d, _, text) = written(&obs[1..]);
        assert_eq!(text, "frame,u_px,v_px\n4,11.0000,21.0000\n");
    }

    #[test]
    fn a_bad_value_after_blank_and_comment_lines_is_at_its_true_line() {
        let text = "# log\nframe,u_px,v_px\n\n\n# gap\n  # indented\n7,1,NaN\n";
        let mut log = PixelLogReader::from_reader(Path::new("l.csv"), text.as_bytes()).unwrap();
        let e = log.next_obs().unwrap_err().to_string();
        assert_eq!(e, "l.csv:7:3: column `v_px`: \"NaN\" is not finite");
    }
}
