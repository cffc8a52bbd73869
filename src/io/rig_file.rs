//! Reading `rig.toml` (docs/design.md §3). Missing keys, unknown keys and bad values
//! are errors naming the file, and for syntax faults the line and column.

pub use super::toml_error::line_col;
use super::toml_error::{parse_toml_file, read_toml_text, TomlFileError};
use crate::rig::{Rig, RigError, RigToml};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// A rig file that cannot be used.
#[derive(Debug, Error)]
pub enum RigFileError {
    /// The file cannot be read, or its TOML does not deserialise.
    #[error(transparent)]
    File(#[from] TomlFileError),
    /// A value out of range.
    #[error("{path}")]
    Invalid {
        /// File.
        path: PathBuf,
        /// What is wrong.
        source: RigError,
    },
}

/// Read and validate a rig file.
pub fn read_rig(path: &Path) -> Result<Rig, RigFileError> {
    let text = read_toml_text(path)?;
    parse_rig(path, &text)
}

/// Read and validate a rig file or the shipped rig (`built-in:rig`).
pub fn read_rig_source(source: &super::CalibrationSource) -> Result<Rig, RigFileError> {
    match source {
        super::CalibrationSource::File(p) => read_rig(p),
        super::CalibrationSource::Builtin(f) => parse_rig(&source.path_for_errors(), f.text),
    }
}

/// Parse and validate rig TOML text (named `path` in errors).
pub fn parse_rig(path: &Path, text: &str) -> Result<Rig, RigFileError> {
    let t: RigToml = parse_toml_file(path, text)?;
    Rig::from_toml(&t).map_err(|source| RigFileError::Invalid {
        path: path.to_path_buf(),
        source,
    })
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
        assert!(matches!(
            parse_rig(p, &negative),
            Err(RigFileError::Invalid { .. })
        ));
    }
}
