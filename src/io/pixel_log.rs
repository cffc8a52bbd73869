//! Pixel log, one file per camera: `frame,u_px,v_px` (NOTES §3). Frames with
//! no detection are absent. Frames must increase strictly down the file: the
//! reader streams, so a log of any length is read in constant memory, and a
//! repeated frame is reported with the line it first appeared on.

use super::csv::{CsvError, CsvReader};
use super::output::Output;
use std::fs::File;
use std::io::{BufRead, BufReader};
use std::path::Path;

/// The pixel-log header.
pub const LOG_COLUMNS: [&str; 3] = ["frame", "u_px", "v_px"];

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
}

/// A streaming pixel-log reader.
pub struct PixelLogReader<R> {
    csv: CsvReader<R>,
    idx: [usize; 3],
    previous: Option<(i64, usize)>,
    rows: usize,
}

impl PixelLogReader<BufReader<File>> {
    /// Open a pixel log and check its header.
    pub fn open(path: &Path) -> Result<Self, CsvError> {
        Self::new(CsvReader::open(path, &LOG_COLUMNS, false)?)
    }
}

impl<R: BufRead> PixelLogReader<R> {
    /// A reader over any byte source (named `path` in errors).
    pub fn from_reader(path: &Path, reader: R) -> Result<Self, CsvError> {
        Self::new(CsvReader::from_reader(path, reader, &LOG_COLUMNS, false)?)
    }

    fn new(csv: CsvReader<R>) -> Result<Self, CsvError> {
        let col = |n: &str| csv.column(n).unwrap_or(0);
        let idx = [col("frame"), col("u_px"), col("v_px")];
        Ok(PixelLogReader {
            csv,
            idx,
            previous: None,
            rows: 0,
        })
    }

    /// The next observation; `Ok(None)` at the end. An empty log (header
    /// only) is an error.
    pub fn next_obs(&mut self) -> Result<Option<PixelObs>, CsvError> {
        let obs = match self.csv.next_row()? {
            None if self.rows == 0 => {
                return Err(CsvError::NoRows {
                    path: self.csv.path().to_path_buf(),
                })
            }
            None => return Ok(None),
            Some(row) => PixelObs {
                frame: row.i64(self.idx[0])?,
                u_px: row.f64(self.idx[1])?,
                v_px: row.f64(self.idx[2])?,
                line: row.line,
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
        Ok(Some(obs))
    }

    /// The file name used in errors.
    pub fn path(&self) -> &Path {
        self.csv.path()
    }
}

/// Write a pixel log with the contract header.
pub fn write_pixel_log(out: &mut Output, obs: &[PixelObs]) -> std::io::Result<()> {
    let w = out.writer();
    writeln!(w, "{}", LOG_COLUMNS.join(","))?;
    for o in obs {
        writeln!(w, "{},{:.4},{:.4}", o.frame, o.u_px, o.v_px)?;
    }
    Ok(())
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
        }
    }
}
