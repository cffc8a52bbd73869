//! Bounded reading of text input: every input file (CSV through
//! [`super::csv::CsvReader`], TOML and whole-file tables through
//! [`read_text`]) is read through [`BoundedRead`], which stops with an
//! `InvalidData` error naming the limit as soon as the file grows past
//! [`MAX_INPUT_BYTES`] or one line past [`MAX_LINE_BYTES`]. So an endless
//! source (`/dev/zero`, a pipe that never closes, a runaway file) ends with
//! a message instead of filling memory.
//!
//! The limits are generous: the largest real inputs are pixel logs of a few
//! hundred thousand frames (tens of MB) and their lines are under 100 bytes.
//!
//! No thesis equation lives here.

use std::fs::File;
use std::io::{self, BufReader, Read};
use std::path::Path;

/// Largest text input read, in bytes (256 MiB): ten times a pixel log of a
/// million frames at 25 bytes a line, far beyond any real rig file, grid,
/// log, table or vortex file, yet small enough to hold in memory.
pub const MAX_INPUT_BYTES: u64 = 256 * 1024 * 1024;

/// Longest line of text input, in bytes (1 MiB): real lines are under
/// 200 bytes; a longer line means a binary or endless file (no newline).
pub const MAX_LINE_BYTES: u64 = 1024 * 1024;

/// A reader that fails once `max_total` bytes have been read, or a line
/// grows past `max_line` bytes.
pub struct BoundedRead<R> {
    inner: R,
    total: u64,
    line: u64,
    max_total: u64,
    max_line: u64,
}

impl<R: Read> BoundedRead<R> {
    /// `inner` bounded by [`MAX_INPUT_BYTES`] and [`MAX_LINE_BYTES`].
    pub fn new(inner: R) -> Self {
        Self::with_limits(inner, MAX_INPUT_BYTES, MAX_LINE_BYTES)
    }

    /// `inner` bounded by the given limits (for tests).
    pub fn with_limits(inner: R, max_total: u64, max_line: u64) -> Self {
        BoundedRead {
            inner,
            total: 0,
            line: 0,
            max_total,
            max_line,
        }
    }
}

/// The error of a file larger than `max` bytes.
fn too_large(max: u64) -> io::Error {
    io::Error::new(
        io::ErrorKind::InvalidData,
        format!(
            "the file is larger than the limit of {} ({max} bytes)",
            human_bytes(max)
        ),
    )
}

/// The error of a line longer than `max` bytes.
fn line_too_long(max: u64) -> io::Error {
    io::Error::new(
        io::ErrorKind::InvalidData,
        format!(
            "a line is longer than the limit of {} ({max} bytes); is this a text file?",
            human_bytes(max)
        ),
    )
}

/// `n` bytes as MiB or KiB when exact, else bytes.
fn human_bytes(n: u64) -> String {
    const MIB: u64 = 1024 * 1024;
    if n >= MIB && n.is_multiple_of(MIB) {
        format!("{} MiB", n / MIB)
    } else if n >= 1024 && n.is_multiple_of(1024) {
        format!("{} KiB", n / 1024)
    } else {
        format!("{n} bytes")
    }
}

impl<R: Read> Read for BoundedRead<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        if self.total > self.max_total {
            return Err(too_large(self.max_total));
        }
        let n = self.inner.read(buf)?;
        let got = buf.get(..n).unwrap_or(&[]);
        self.total += n as u64;
        if self.total > self.max_total {
            return Err(too_large(self.max_total));
        }
        for &b in got {
            if b == b'\n' {
                self.line = 0;
            } else {
                self.line += 1;
                if self.line > self.max_line {
                    return Err(line_too_long(self.max_line));
                }
            }
        }
        Ok(n)
    }
}

/// Open `path` for bounded buffered reading.
pub fn open(path: &Path) -> io::Result<BufReader<BoundedRead<File>>> {
    let file = File::open(path)?;
    Ok(BufReader::new(BoundedRead::new(file)))
}

/// The whole text of `path`, read through [`BoundedRead`] (UTF-8 checked).
pub fn read_text(path: &Path) -> io::Result<String> {
    let mut text = String::new();
    open(path)?.read_to_string(&mut text)?;
    Ok(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read_all(data: &[u8], total: u64, line: u64) -> io::Result<Vec<u8>> {
        let mut out = Vec::new();
        BoundedRead::with_limits(data, total, line).read_to_end(&mut out)?;
        Ok(out)
    }

    #[test]
    fn limits_are_enforced_and_named() {
        assert_eq!(read_all(b"ab\ncd\n", 6, 2).unwrap(), b"ab\ncd\n");
        let e = read_all(b"ab\ncd\ne", 6, 2).unwrap_err().to_string();
        assert!(e.contains("the limit of") && e.contains("6 bytes"), "{e}");
        let e = read_all(b"abc\n", 100, 2).unwrap_err().to_string();
        assert!(e.contains("a line is longer than the limit"), "{e}");
        assert_eq!(human_bytes(MAX_INPUT_BYTES), "256 MiB");
        assert_eq!(human_bytes(MAX_LINE_BYTES), "1 MiB");
    }

    #[test]
    fn endless_input_stops() {
        let e = read_all(&[0u8; 5000], 1 << 20, 1024).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::InvalidData);
    }
}
