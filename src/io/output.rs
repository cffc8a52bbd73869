//! Atomic output: a file is written to a temporary sibling and renamed into
//! place by [`Output::finish`], so a failed run leaves no half-written file.
//! Without a path, output goes to standard output.

use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use tempfile::NamedTempFile;
use thiserror::Error;

/// A fault in preparing or committing an output.
#[derive(Debug, Error)]
pub enum OutputError {
    /// The output path names one of the inputs.
    #[error("output {output} is the input file {input}; refusing to overwrite an input")]
    IsInput {
        /// The output path.
        output: PathBuf,
        /// The input it would overwrite.
        input: PathBuf,
    },
    /// The output path is a directory.
    #[error("output {path} is a directory; give a file name")]
    IsDirectory {
        /// The path.
        path: PathBuf,
    },
    /// The temporary file could not be made.
    #[error("cannot create an output file beside {path}")]
    Create {
        /// The target path.
        path: PathBuf,
        /// Cause.
        source: std::io::Error,
    },
    /// The finished file could not be put in place.
    #[error("cannot write {path}")]
    Commit {
        /// The target path.
        path: PathBuf,
        /// Cause.
        source: std::io::Error,
    },
}

impl OutputError {
    /// True for faults of the user's request (exit code 2), false for faults
    /// of the system (exit code 1).
    pub fn is_usage(&self) -> bool {
        matches!(
            self,
            OutputError::IsInput { .. } | OutputError::IsDirectory { .. }
        )
    }
}

/// Refuse an output path that is one of the inputs (compared after resolving
/// links and relative parts) or a directory.
pub fn ensure_not_input(output: &Path, inputs: &[&Path]) -> Result<(), OutputError> {
    if output.is_dir() {
        return Err(OutputError::IsDirectory {
            path: output.to_path_buf(),
        });
    }
    let Ok(out) = fs::canonicalize(output) else {
        return Ok(()); // does not exist yet, so it is no input
    };
    for input in inputs {
        if fs::canonicalize(input).is_ok_and(|i| i == out) {
            return Err(OutputError::IsInput {
                output: output.to_path_buf(),
                input: input.to_path_buf(),
            });
        }
    }
    Ok(())
}

/// Where a command's main output goes.
pub enum Output {
    /// Standard output, buffered.
    Stdout(BufWriter<std::io::Stdout>),
    /// A temporary file that becomes `target` on [`Output::finish`].
    File {
        /// The temporary file.
        temp: BufWriter<NamedTempFile>,
        /// The final path.
        target: PathBuf,
    },
}

impl Output {
    /// Output to `path`, or to standard output when `None`.
    pub fn create(path: Option<&Path>) -> Result<Output, OutputError> {
        let Some(target) = path else {
            return Ok(Output::Stdout(BufWriter::new(std::io::stdout())));
        };
        if target.is_dir() {
            return Err(OutputError::IsDirectory {
                path: target.to_path_buf(),
            });
        }
        let dir = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        let temp = tempfile::Builder::new()
            .prefix(".debristrack-")
            .suffix(".part")
            .tempfile_in(dir)
            .map_err(|source| OutputError::Create {
                path: target.to_path_buf(),
                source,
            })?;
        Ok(Output::File {
            temp: BufWriter::new(temp),
            target: target.to_path_buf(),
        })
    }

    /// The writer to write the content to.
    pub fn writer(&mut self) -> &mut dyn Write {
        match self {
            Output::Stdout(w) => w,
            Output::File { temp, .. } => temp,
        }
    }

    /// Flush and, for a file, rename it into place.
    pub fn finish(self) -> Result<(), OutputError> {
        match self {
            Output::Stdout(mut w) => w.flush().map_err(|source| OutputError::Commit {
                path: PathBuf::from("<stdout>"),
                source,
            }),
            Output::File { temp, target } => {
                let temp = temp.into_inner().map_err(|e| OutputError::Commit {
                    path: target.clone(),
                    source: e.into_error(),
                })?;
                set_readable(temp.as_file()).map_err(|source| OutputError::Commit {
                    path: target.clone(),
                    source,
                })?;
                temp.persist(&target).map_err(|e| OutputError::Commit {
                    path: target.clone(),
                    source: e.error,
                })?;
                Ok(())
            }
        }
    }
}

/// Temporary files are created owner-only; outputs are ordinary files.
#[cfg(unix)]
fn set_readable(f: &fs::File) -> std::io::Result<()> {
    use std::os::unix::fs::PermissionsExt;
    f.set_permissions(fs::Permissions::from_mode(OUTPUT_MODE))
}

#[cfg(not(unix))]
fn set_readable(_f: &fs::File) -> std::io::Result<()> {
    Ok(())
}

/// Permission bits of finished output files (owner writes, all read).
#[cfg(unix)]
const OUTPUT_MODE: u32 = 0o644;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unfinished_output_leaves_no_file() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out.csv");
        {
            let mut out = Output::create(Some(&target)).unwrap();
            writeln!(out.writer(), "partial").unwrap();
        }
        assert!(!target.exists());
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
        let mut out = Output::create(Some(&target)).unwrap();
        writeln!(out.writer(), "whole").unwrap();
        out.finish().unwrap();
        assert_eq!(fs::read_to_string(&target).unwrap(), "whole\n");
    }

    #[test]
    fn refuses_an_input_as_output() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("in.csv");
        fs::write(&input, "x").unwrap();
        let aliased = dir.path().join(".").join("in.csv");
        assert!(matches!(
            ensure_not_input(&aliased, &[&input]),
            Err(OutputError::IsInput { .. })
        ));
        assert!(ensure_not_input(&dir.path().join("new.csv"), &[&input]).is_ok());
    }
}
