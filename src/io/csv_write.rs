//! Writing CSV with `csv::Writer` and serde `Serialize` rows, byte for byte
//! as the files of docs/design.md §3 have always been written.
//!
//! Floats are written with a fixed number of decimals by [`Fixed`] (the
//! golden files pin them); a header comes from the caller's column list so
//! that a file with no rows still has one. No thesis equation; what the rows
//! hold is left to the writers of each file.

use serde::{Serialize, Serializer};
use std::fmt::Write as _;
use std::io::Write;

/// A float written with `D` decimals, as `format!("{:.D$}")` writes it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fixed<const D: usize>(pub f64);

/// Bytes of the stack buffer a [`Fixed`] is formatted in (longer numbers
/// fall back to the heap).
const FIXED_STACK_BYTES: usize = 48;

/// A small stack buffer for formatting one number.
struct StackText {
    buf: [u8; FIXED_STACK_BYTES],
    len: usize,
}

impl std::fmt::Write for StackText {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        let end = self.len + s.len();
        let slot = self.buf.get_mut(self.len..end).ok_or(std::fmt::Error)?;
        slot.copy_from_slice(s.as_bytes());
        self.len = end;
        Ok(())
    }
}

impl<const D: usize> Serialize for Fixed<D> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut t = StackText {
            buf: [0; FIXED_STACK_BYTES],
            len: 0,
        };
        if write!(t, "{:.*}", D, self.0).is_ok() {
            if let Ok(text) = std::str::from_utf8(&t.buf[..t.len]) {
                return s.serialize_str(text);
            }
        }
        s.serialize_str(&format!("{:.*}", D, self.0))
    }
}

/// A CSV writer over `w` that writes no header of its own (see
/// [`write_header`]).
pub fn csv_writer<W: Write>(w: W) -> csv::Writer<W> {
    csv::WriterBuilder::new().has_headers(false).from_writer(w)
}

/// The `csv` crate's error as an I/O error, keeping an I/O cause as it is
/// (so a closed pipe stays a closed pipe).
pub fn into_io(e: csv::Error) -> std::io::Error {
    match e.into_kind() {
        csv::ErrorKind::Io(e) => e,
        other => std::io::Error::other(format!("{other:?}")),
    }
}

/// Write the header `columns`.
pub fn write_header<W: Write>(w: &mut csv::Writer<W>, columns: &[&str]) -> std::io::Result<()> {
    w.write_record(columns).map_err(into_io)
}

/// Write a whole file: the header `columns`, then one record per row, then
/// flush.
pub fn write_rows<W: Write, T: Serialize>(
    w: W,
    columns: &[&str],
    rows: impl IntoIterator<Item = T>,
) -> std::io::Result<()> {
    let mut w = csv_writer(w);
    write_header(&mut w, columns)?;
    for row in rows {
        w.serialize(row).map_err(into_io)?;
    }
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Row {
        a: Fixed<3>,
        b: Option<Fixed<1>>,
        c: Option<i64>,
        d: bool,
    }

    #[test]
    fn rows_are_written_as_format_writes_them() {
        let mut out = Vec::new();
        let rows = [
            Row {
                a: Fixed(1.0 / 3.0),
                b: None,
                c: Some(-7),
                d: true,
            },
            Row {
                a: Fixed(-1e30),
                b: Some(Fixed(0.05)),
                c: None,
                d: false,
            },
        ];
        write_rows(&mut out, &["a", "b", "c", "d"], rows).unwrap();
        let want = format!("a,b,c,d\n0.333,,-7,true\n{:.3},{:.1},,false\n", -1e30, 0.05);
        assert_eq!(String::from_utf8(out).unwrap(), want);
    }

    #[test]
    fn header_is_written_without_rows() {
        let mut out = Vec::new();
        write_rows(&mut out, &["x", "y"], Vec::<Row>::new()).unwrap();
        assert_eq!(out, b"x,y\n");
    }
}
