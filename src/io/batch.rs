//! The batch file of `report --batch` and `fit --batch`: several
//! experiments, each a measured trajectory with its case.
//!
//! ```toml
//! title = "Crawford 2012 Tests 1 and 2"   # optional
//! [[experiment]]
//! name = "Test 1"                 # optional: default the case's name
//! title = "Test 1: 25.4 mm sphere" # optional: report heading, default the name
//! file = "test1.csv"              # track CSV or radial-location series
//! case = "test1.toml"             # optional: object and start
//! final_time_s = 0.400            # optional: measured landing time
//! final_velocity_mps = 4.839      # optional: measured speed at landing
//! ```
//!
//! Paths are relative to the batch file's folder. Unknown keys are errors,
//! located by file, line and column. The final time and velocity are the
//! study's "finals" (Table 4 finals): `fit` uses them as residuals;
//! `report` lists them. Left to callers: reading the experiments and cases.

use crate::io::toml_error::{parse_toml_file, read_toml_text, TomlFileError};
use crate::value_text::show_value;
use serde::Deserialize;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// A batch file.
#[derive(Debug, Clone, PartialEq)]
pub struct Batch {
    /// The file it came from.
    pub path: PathBuf,
    /// Its title.
    pub title: Option<String>,
    /// Its experiments, paths resolved against the file's folder.
    pub experiments: Vec<BatchEntry>,
}

/// One experiment of a batch.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BatchEntry {
    /// Display name.
    pub name: Option<String>,
    /// Report heading (default: the name, else the case's name); the
    /// report folder is made from its part before the first colon.
    pub title: Option<String>,
    /// Track CSV or radial-location series.
    pub file: PathBuf,
    /// Case file (object and start).
    pub case: Option<PathBuf>,
    /// Measured landing time, s.
    pub final_time_s: Option<f64>,
    /// Measured speed at landing, m/s.
    pub final_velocity_mps: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BatchFile {
    title: Option<String>,
    #[serde(default)]
    experiment: Vec<BatchEntry>,
}

/// Why a batch file cannot be used.
#[derive(Debug, Error)]
pub enum BatchError {
    /// Unreadable or malformed.
    #[error(transparent)]
    Toml(#[from] TomlFileError),
    /// No `[[experiment]]`.
    #[error("{path}: no [[experiment]] entries; a batch needs at least one")]
    Empty {
        /// File.
        path: PathBuf,
    },
    /// A final figure that is not a positive finite number.
    #[error("{path}: experiment {index} ({file}): {key} = {} must be finite and > 0", show_value(*value))]
    Final {
        /// File.
        path: PathBuf,
        /// 1-based entry.
        index: usize,
        /// Its experiment file.
        file: String,
        /// The key.
        key: &'static str,
        /// The value.
        value: f64,
    },
}

crate::error::input_fault_always!(BatchError);

/// Resolve `p` against `base` unless it is absolute.
pub fn resolve_path(base: &Path, p: &Path) -> PathBuf {
    if p.is_absolute() {
        p.to_path_buf()
    } else {
        base.join(p)
    }
}

/// Read a batch file.
pub fn read_batch(path: &Path) -> Result<Batch, BatchError> {
    let text = read_toml_text(path)?;
    let f: BatchFile = parse_toml_file(path, &text)?;
    if f.experiment.is_empty() {
        return Err(BatchError::Empty {
            path: path.to_path_buf(),
        });
    }
    let base = path.parent().unwrap_or(Path::new(""));
    let mut experiments = Vec::with_capacity(f.experiment.len());
    for (i, mut e) in f.experiment.into_iter().enumerate() {
        for (key, v) in [
            ("final_time_s", e.final_time_s),
            ("final_velocity_mps", e.final_velocity_mps),
        ] {
            if let Some(v) = v {
                if !(v.is_finite() && v > 0.0) {
                    return Err(BatchError::Final {
                        path: path.to_path_buf(),
                        index: i + 1,
                        file: e.file.display().to_string(),
                        key,
                        value: v,
                    });
                }
            }
        }
        e.file = resolve_path(base, &e.file);
        e.case = e.case.map(|c| resolve_path(base, &c));
        experiments.push(e);
    }
    Ok(Batch {
        path: path.to_path_buf(),
        title: f.title,
        experiments,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_resolve_against_the_file_and_finals_are_checked() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("b.toml");
        std::fs::write(
            &p,
            "[[experiment]]\nfile = \"a.csv\"\ncase = \"a.toml\"\nfinal_time_s = 0.4\n",
        )
        .unwrap();
        let b = read_batch(&p).unwrap();
        assert_eq!(b.experiments[0].file, dir.path().join("a.csv"));
        assert_eq!(b.experiments[0].final_time_s, Some(0.4));
        std::fs::write(&p, "[[experiment]]\nfile = \"a.csv\"\nfinal_time_s = -1\n").unwrap();
        let e = read_batch(&p).unwrap_err().to_string();
        assert!(e.contains("final_time_s = -1"), "{e}");
        std::fs::write(&p, "[[experiment]]\nfile = \"a.csv\"\nbogus = 1\n").unwrap();
        let e = read_batch(&p).unwrap_err().to_string();
        assert!(e.contains("b.toml:3:1"), "{e}");
    }

    #[test]
    fn an_entry_sets_its_own_title() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("b.toml");
        let text = "[[experiment]]\nfile = \"a.csv\"\ntitle = \"Free flight: a\"\n[[experiment]]\nfile = \"b.csv\"\n";
        std::fs::write(&p, text).unwrap();
        let b = read_batch(&p).unwrap();
        assert_eq!(b.experiments[0].title.as_deref(), Some("Free flight: a"));
        assert_eq!(b.experiments[1].title, None);
    }
}
