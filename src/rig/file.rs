//! Reading `rig.toml` (docs/design.md §3). Missing keys, unknown keys and bad values
//! are errors naming the file, and for syntax faults the line and column.

use super::{Rig, RigError, RigToml};
use crate::error::Location;
pub use crate::io::toml_error::line_col;
use crate::io::toml_error::{parse_toml_file, read_toml_text, TomlFileError};
use std::collections::BTreeMap;
use std::path::Path;
use thiserror::Error;

/// A rig file that cannot be used.
#[derive(Debug, Error)]
pub enum RigFileError {
    /// The file cannot be read, or its TOML does not deserialise.
    #[error(transparent)]
    File(#[from] TomlFileError),
    /// A value out of range, located at its key's value (or the file, for a
    /// fault of two keys together).
    #[error("{at}")]
    Invalid {
        /// File, line and column.
        at: Location,
        /// What is wrong.
        source: RigError,
    },
}

crate::error::input_fault_always!(RigFileError);

/// Read and validate a rig file.
pub fn read_rig(path: &Path) -> Result<Rig, RigFileError> {
    let text = read_toml_text(path)?;
    parse_rig(path, &text)
}

/// Read and validate a rig file or the shipped rig (`built-in:rig`).
pub fn read_rig_source(source: &crate::io::CalibrationSource) -> Result<Rig, RigFileError> {
    match source {
        crate::io::CalibrationSource::File(p) => read_rig(p),
        crate::io::CalibrationSource::Builtin(f) => parse_rig(&source.path_for_errors(), f.text),
    }
}

/// Parse and validate rig TOML text (named `path` in errors).
pub fn parse_rig(path: &Path, text: &str) -> Result<Rig, RigFileError> {
    let t: RigToml = parse_toml_file(path, text)?;
    Rig::from_toml(&t).map_err(|source| RigFileError::Invalid {
        at: source
            .key()
            .map_or_else(|| Location::file(path), |k| locate_key(path, text, k)),
        source,
    })
}

/// Where the value of top-level `key` sits in TOML `text` (the file alone
/// when it cannot be found).
pub fn locate_key(path: &Path, text: &str, key: &str) -> Location {
    let spans: Option<BTreeMap<String, toml::Spanned<toml::Value>>> = toml::from_str(text).ok();
    match spans.as_ref().and_then(|m| m.get(key)) {
        Some(v) => {
            let (line, column) = line_col(text, v.span().start);
            Location::new(path, line, column)
        }
        None => Location::file(path),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_rig_parses_and_bad_keys_fail() {
        let p = Path::new("rig.toml");
        let good = "frame_rate_hz = 30.0\nbaseline_m = 1.5\ngrid_distance_m = 4.2\ncamera1_in_vortex_m = [-0.89, -3.0, 0.14]\n";
        assert_eq!(parse_rig(p, good).unwrap(), Rig::thesis());
        let unknown = format!("{good}lens = 3\n");
        let e = parse_rig(p, &unknown).unwrap_err().to_string();
        assert!(e.contains("rig.toml:5:"), "{e}");
        assert!(e.contains("lens"), "{e}");
        let missing = "frame_rate_hz = 30.0\nbaseline_m = 1.5\n";
        assert!(parse_rig(p, missing)
            .unwrap_err()
            .to_string()
            .contains("grid_distance_m"));
        let negative = good.replace("1.5", "-1.5");
        let e = parse_rig(p, &negative).unwrap_err();
        assert!(matches!(e, RigFileError::Invalid { .. }));
        assert!(e.to_string().starts_with("rig.toml:2:14"), "{e}");
        let extra = good.replace("0.14]", "0.14, 9]");
        let e = parse_rig(p, &extra).unwrap_err().to_string();
        assert!(e.contains("rig.toml:4:"), "{e}");
    }
}
