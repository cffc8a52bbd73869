//! The image front end's small text forms and its one image reader: an
//! anchor `U,V=D,H` (D and H lengths, with units or bare metres), a region
//! `X,Y,W,H` in whole pixels, and a PNG or JPEG read as 8-bit grayscale.
//! The command line uses the parsers as its value parsers (a malformed form
//! is a usage error naming its flag); `process` uses them for its
//! experiment file's forms, located at their key.
//!
//! No thesis equation. Which dot an anchor names is [`super::dots`]'s.

use super::frames::Roi;
use crate::units::parse_length_m;
use std::path::{Path, PathBuf};

/// A form that cannot be read, and why (a usage error).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct FormError(pub String);

crate::error::input_fault_always!(FormError);

/// An anchor: the dot nearest pixel `(u, v)` has grid coordinates `(d, h)`, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Anchor {
    /// Pixel, px.
    pub px: [f64; 2],
    /// Grid coordinates, m.
    pub grid_m: [f64; 2],
}

fn numbers(text: &str, n: usize, what: &str) -> Result<Vec<f64>, FormError> {
    let v: Vec<f64> = text
        .split(',')
        .map(|s| s.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| FormError(format!("cannot read {what} {text:?}")))?;
    if v.len() != n || v.iter().any(|x| !x.is_finite()) {
        return Err(FormError(format!(
            "{what} {text:?} needs {n} finite numbers separated by commas"
        )));
    }
    Ok(v)
}

/// `n` lengths separated by commas (units allowed; a bare number is metres).
fn lengths(text: &str, n: usize, what: &str) -> Result<Vec<f64>, FormError> {
    let v: Vec<f64> = text
        .split(',')
        .map(parse_length_m)
        .collect::<Result<_, _>>()
        .map_err(|_| FormError(format!("cannot read {what} {text:?}")))?;
    if v.len() != n {
        return Err(FormError(format!(
            "{what} {text:?} needs {n} finite numbers separated by commas"
        )));
    }
    Ok(v)
}

/// Parse `U,V=D,H`.
pub fn parse_anchor(text: &str) -> Result<Anchor, FormError> {
    let Some((px, grid)) = text.split_once('=') else {
        return Err(FormError(format!(
            "--anchor {text:?}: expected U,V=D,H (pixel = grid metres)"
        )));
    };
    let p = numbers(px, 2, "anchor pixel")?;
    let g = lengths(grid, 2, "anchor grid coordinates")?;
    Ok(Anchor {
        px: [p[0], p[1]],
        grid_m: [g[0], g[1]],
    })
}

/// Parse `X,Y,W,H` (whole pixels, W and H > 0).
pub fn parse_roi(text: &str) -> Result<[u32; 4], FormError> {
    let v = numbers(text, 4, "region")?;
    if v.iter().any(|x| *x < 0.0 || x.fract() != 0.0) || v[2] == 0.0 || v[3] == 0.0 {
        return Err(FormError(format!(
            "region {text:?}: X,Y,W,H must be whole pixels, W and H > 0"
        )));
    }
    Ok([v[0] as u32, v[1] as u32, v[2] as u32, v[3] as u32])
}

/// Parse `X,Y,W,H` into a region.
pub fn parse_region(text: &str) -> Result<Roi, FormError> {
    let [x, y, w, h] = parse_roi(text)?;
    Ok(Roi::new(x, y, w, h))
}

/// A picture that cannot be read.
#[derive(Debug, thiserror::Error)]
#[error("{path}: cannot read the image: {message}")]
pub struct ImageReadError {
    /// File.
    pub path: PathBuf,
    /// Decoder message.
    pub message: String,
}

crate::error::input_fault_always!(ImageReadError);

/// Read a PNG or JPEG as 8-bit grayscale.
pub fn read_gray(path: &Path) -> Result<image::GrayImage, ImageReadError> {
    let err = |e: &dyn std::fmt::Display| ImageReadError {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let reader = image::ImageReader::open(path).map_err(|e| err(&e))?;
    let reader = reader.with_guessed_format().map_err(|e| err(&e))?;
    Ok(reader.decode().map_err(|e| err(&e))?.to_luma8())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn anchors_and_regions() {
        let a = parse_anchor("812.5,455=0.254,0.381").unwrap();
        assert_eq!(a.px, [812.5, 455.0]);
        assert_eq!(a.grid_m, [0.254, 0.381]);
        assert!(parse_anchor("1,2").is_err());
        assert!(parse_anchor("1,2=3").is_err());
        let mm = parse_anchor("1,2=762mm,38.1cm").unwrap();
        assert!((mm.grid_m[0] - 0.762).abs() < 1e-12 && (mm.grid_m[1] - 0.381).abs() < 1e-12);
        assert!(parse_anchor("1,2=0.3xx,0.4").is_err());
        assert_eq!(parse_region("1,2,3,4").unwrap(), Roi::new(1, 2, 3, 4));
        assert_eq!(parse_roi("10,20,30,40").unwrap(), [10, 20, 30, 40]);
        assert!(parse_roi("10,20,0,40").is_err());
        assert!(parse_roi("-1,2,3,4").is_err());
    }

    #[test]
    fn an_unreadable_image_names_its_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x.png");
        std::fs::write(&p, b"not a png").unwrap();
        let e = read_gray(&p).unwrap_err().to_string();
        assert!(
            e.starts_with(&format!("{}: cannot read the image", p.display())),
            "{e}"
        );
    }
}
