//! Deserialising TOML files with the fault located: the one helper behind
//! the rig, case and vortex readers ([`parse_toml`]) and the byte offset to
//! line and column conversion ([`line_col`]).
//!
//! [`read_toml_text`] and [`parse_toml_file`] add the file's name, giving the
//! one [`TomlFileError`] that the rig and case readers wrap.
//!
//! Left to callers: checking the ranges of the values.

use crate::error::Location;
use serde::de::DeserializeOwned;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// A TOML file that cannot be read, or whose text does not deserialise.
#[derive(Debug, Error)]
pub enum TomlFileError {
    /// The file cannot be read.
    #[error("{path}: cannot read")]
    Read {
        /// File.
        path: PathBuf,
        /// Cause.
        source: std::io::Error,
    },
    /// Syntax, a missing or unknown key, or a wrong type.
    #[error("{at}: {message}")]
    Parse {
        /// Where: file, line and column.
        at: Location,
        /// The parser's message.
        message: String,
    },
}

/// The text of the TOML file at `path`.
pub fn read_toml_text(path: &Path) -> Result<String, TomlFileError> {
    crate::io::bounded::read_text(path).map_err(|source| TomlFileError::Read {
        path: path.to_path_buf(),
        source,
    })
}

/// Deserialise TOML `text`, named `path` in errors, into `T`.
pub fn parse_toml_file<T: DeserializeOwned>(path: &Path, text: &str) -> Result<T, TomlFileError> {
    parse_toml(text).map_err(|f| TomlFileError::Parse {
        at: Location::new(path, f.line, f.column),
        message: f.message,
    })
}

/// A TOML text that does not deserialise: syntax, an unknown or missing key,
/// or a value of the wrong type.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TomlFault {
    /// 1-based line (0 if the parser gives no position).
    pub line: usize,
    /// 1-based column, in characters (0 if the parser gives no position).
    pub column: usize,
    /// The parser's message.
    pub message: String,
}

/// Deserialise TOML `text` into `T`, locating a fault at the start of the
/// span the parser reports.
pub fn parse_toml<T: DeserializeOwned>(text: &str) -> Result<T, TomlFault> {
    toml::from_str(text).map_err(|e| {
        let (line, column) = e.span().map_or((0, 0), |s| line_col(text, s.start));
        TomlFault {
            line,
            column,
            message: e.message().to_string(),
        }
    })
}

/// 1-based line and column (in characters) of byte offset `at` in `text`;
/// an offset inside a multi-byte character counts as that character.
pub fn line_col(text: &str, at: usize) -> (usize, usize) {
    let mut at = at.min(text.len());
    while at > 0 && !text.is_char_boundary(at) {
        at -= 1;
    }
    let before = text.get(..at).unwrap_or("");
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// Deserialise exactly `N` numbers: serde's fixed arrays take the first
/// `N` elements of a longer TOML array and drop the rest, so a vector key
/// with an extra element would be read without a word.
pub fn exact_numbers<'de, D: serde::Deserializer<'de>, const N: usize>(
    d: D,
) -> Result<[f64; N], D::Error> {
    use serde::de::Error;
    let v: Vec<f64> = serde::Deserialize::deserialize(d)?;
    <[f64; N]>::try_from(v.as_slice())
        .map_err(|_| D::Error::invalid_length(v.len(), &format!("exactly {N} numbers").as_str()))
}

/// [`exact_numbers`] of three (a position `[x, y, z]`).
pub fn exact_three<'de, D: serde::Deserializer<'de>>(d: D) -> Result<[f64; 3], D::Error> {
    exact_numbers(d)
}

/// [`exact_numbers`] of two (a plan-view vector `[x, y]`).
pub fn exact_two<'de, D: serde::Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
    exact_numbers(d)
}

/// [`exact_numbers`] of four, of an optional key (with `#[serde(default)]`).
pub fn exact_four_opt<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> Result<Option<[f64; 4]>, D::Error> {
    exact_numbers(d).map(Some)
}

/// [`exact_three`] of an optional key (with `#[serde(default)]`).
pub fn exact_three_opt<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> Result<Option<[f64; 3]>, D::Error> {
    exact_numbers(d).map(Some)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn faults_are_located() {
        #[derive(Debug, serde::Deserialize)]
        #[serde(deny_unknown_fields)]
        #[allow(dead_code)]
        struct T {
            a: f64,
        }
        let f = parse_toml::<T>("a = 1\nb = 2\n").unwrap_err();
        assert_eq!((f.line, f.column), (2, 1));
        assert!(f.message.contains("unknown field `b`"), "{f:?}");
        let f = parse_toml::<T>("a = \"x\"\n").unwrap_err();
        assert_eq!((f.line, f.column), (1, 5));
        assert!(parse_toml::<T>("a = 1\n").is_ok());
    }

    #[test]
    fn line_col_counts_characters() {
        let t = "a = 1\nbé = 2\n";
        assert_eq!(line_col(t, 0), (1, 1));
        assert_eq!(line_col(t, 6), (2, 1));
        assert_eq!(line_col(t, 9), (2, 3));
        assert_eq!(line_col(t, 8), (2, 2));
        assert_eq!(line_col(t, 1000), (3, 1));
    }
}
