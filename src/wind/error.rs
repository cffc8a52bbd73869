//! Errors of the wind module: unreadable or malformed vortex files and
//! vertical-velocity tables, and out-of-range model parameters.

use std::path::{Path, PathBuf};
use thiserror::Error;

/// A model parameter out of range, as reported by a model constructor. The
/// key uses the vortex-file spelling (`core_radius_m`, `radial.c2[1]`, ...).
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{key} = {value}: {reason}")]
pub struct ParamError {
    /// The parameter, spelled as in the vortex file.
    pub key: String,
    /// The offending value, as text.
    pub value: String,
    /// What is wrong with it.
    pub reason: String,
}

crate::error::input_fault_always!(ParamError);

impl ParamError {
    /// A parameter error for `key` with value `value`.
    pub fn new(
        key: impl Into<String>,
        value: impl std::fmt::Display,
        reason: impl Into<String>,
    ) -> Self {
        ParamError {
            key: key.into(),
            value: crate::value_text::show_number_text(value.to_string()),
            reason: reason.into(),
        }
    }
}

/// A vortex description or a vertical-velocity table that cannot be used.
#[derive(Debug, Error)]
pub enum WindError {
    /// A file cannot be read.
    #[error("{path}: cannot read")]
    Read {
        /// File.
        path: PathBuf,
        /// Cause.
        source: std::io::Error,
    },
    /// TOML syntax, an unknown or missing key, or a value of the wrong type.
    #[error("{}: {message}", location(path, *line, *column))]
    Parse {
        /// File.
        path: PathBuf,
        /// 1-based line (0 if unknown).
        line: usize,
        /// 1-based column (0 if unknown).
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// A well-formed value that is out of range or inconsistent.
    #[error("{}: {key} = {value}: {reason}", location(path, *line, *column))]
    Invalid {
        /// File (or `<built-in ...>` for a configuration built in code).
        path: PathBuf,
        /// 1-based line of the key (0 if unknown, e.g. a default or a setter).
        line: usize,
        /// 1-based column of the key (0 if unknown).
        column: usize,
        /// The key, dotted with its table (`radial.c2`, `pressure.model`).
        key: String,
        /// The offending value, as text.
        value: String,
        /// What is wrong.
        reason: String,
    },
    /// A built field whose wind is not finite or implausibly fast at a probe
    /// point (parameters that are each in range but together are not).
    #[error("{}: the vortex gives a wind speed of {} m/s at r = {r_m:.3} m, z = {z_m:.3} m from its centre, more than the limit of {max_mps} m/s (or a non-finite pressure); check its parameters", path.display(), crate::value_text::show_value(*speed_mps))]
    Implausible {
        /// File (or `<built-in ...>`).
        path: PathBuf,
        /// Probe radius, m.
        r_m: f64,
        /// Probe height, m.
        z_m: f64,
        /// Wind speed there, m/s.
        speed_mps: f64,
        /// [`crate::wind::limits::MAX_FIELD_SPEED_MPS`].
        max_mps: f64,
    },
    /// A fault in a vertical-velocity CSV table (`r_m,z_m,vz_mps`).
    #[error("{}: {message}", location(path, *line, *column))]
    Table {
        /// File.
        path: PathBuf,
        /// 1-based line (0 if the fault concerns the whole file).
        line: usize,
        /// 1-based column: the field number for a bad value, else 0.
        column: usize,
        /// What is wrong.
        message: String,
    },
}

crate::error::input_fault_always!(WindError);

/// `path:line:column`, dropping the parts that are unknown (0).
fn location(path: &Path, line: usize, column: usize) -> String {
    match (line, column) {
        (0, _) => format!("{}", path.display()),
        (l, 0) => format!("{}:{l}", path.display()),
        (l, c) => format!("{}:{l}:{c}", path.display()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locations_drop_unknown_parts() {
        let e = WindError::Table {
            path: PathBuf::from("vz.csv"),
            line: 4,
            column: 2,
            message: "bad".into(),
        };
        assert_eq!(e.to_string(), "vz.csv:4:2: bad");
        let e = WindError::Invalid {
            path: PathBuf::from("v.toml"),
            line: 0,
            column: 0,
            key: "core_radius_m".into(),
            value: "-1".into(),
            reason: "must be > 0".into(),
        };
        assert_eq!(e.to_string(), "v.toml: core_radius_m = -1: must be > 0");
    }
}
