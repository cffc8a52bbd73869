//! A reader that keeps a copy of the first line it passes on, so a file's
//! first-line declaration (the pixel convention, `# pixels: centre`) is read
//! from the same single pass as its rows: a pipe, `/dev/stdin` or
//! `<(cat file)` cannot be opened twice. No thesis equation.

use std::io::Read;

/// Longest first line kept; a longer one is kept only up to this (no
/// declaration is that long).
pub const MAX_FIRST_LINE_BYTES: usize = 4096;

/// `inner`, with its first line kept (see the module doc).
#[derive(Debug)]
pub struct FirstLine<R> {
    inner: R,
    first: Vec<u8>,
    complete: bool,
}

impl<R> FirstLine<R> {
    /// Wrap `inner`.
    pub fn new(inner: R) -> Self {
        FirstLine {
            inner,
            first: Vec::new(),
            complete: false,
        }
    }

    /// The first line read so far, without its line end (lossy UTF-8).
    pub fn first_line(&self) -> String {
        String::from_utf8_lossy(&self.first)
            .trim_end_matches(['\r', '\n'])
            .to_string()
    }
}

impl<R: Read> Read for FirstLine<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        if !self.complete {
            let got = &buf[..n];
            let end = got.iter().position(|b| *b == b'\n');
            let take = end.map_or(got.len(), |e| e + 1);
            let room = MAX_FIRST_LINE_BYTES.saturating_sub(self.first.len());
            self.first.extend_from_slice(&got[..take.min(room)]);
            self.complete = end.is_some() || n == 0 || room <= take;
        }
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_line_is_kept_across_reads() {
        let text = b"# pixel convention: opencv\r\nframe,u_px\n1,2\n";
        let mut r = FirstLine::new(&text[..]);
        let mut buf = [0u8; 5];
        let mut all = Vec::new();
        loop {
            let n = r.read(&mut buf).unwrap();
            if n == 0 {
                break;
            }
            all.extend_from_slice(&buf[..n]);
        }
        assert_eq!(r.first_line(), "# pixel convention: opencv");
        assert_eq!(all, text);
    }
}
