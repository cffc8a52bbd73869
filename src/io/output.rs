//! Safe output: a file is written to a temporary sibling and renamed into
//! place by [`Output::finish`], so a failed run leaves no half-written file
//! and the old content stays until the new one is complete. Without a path,
//! output goes to standard output.
//!
//! The target decides how it is written:
//!
//! | target | written |
//! |---|---|
//! | absent | temporary beside it (mode 0644), renamed into place |
//! | regular file | temporary beside it, given the file's own mode, renamed over it |
//! | an open descriptor (`/dev/stdout`, `/dev/fd/N`, `/proc/self/fd/N`, see [`super::fd_path`]) | a stream, as `-`: written to the descriptor in place (`>>` appends) |
//! | symbolic link | followed (up to [`MAX_SYMLINK_HOPS`]); the file it names is written as above, the link stays; but inside an output folder a link is refused ([`OutputError::LinkInOutputDir`]), never written through |
//! | directory | refused ([`OutputError::IsDirectory`], exit 2) |
//! | anything else (`/dev/null`, `/dev/full`, a FIFO, a socket) | opened and written directly: never replaced, renamed or removed |
//!
//! A write error (a full disk, `/dev/full`) names the output wherever it
//! happens, in a write or at [`Output::finish`]: the writer is a
//! [`NamedWriter`], whose errors read "cannot write PATH: cause" and keep
//! their kind (a closed pipe stays a closed pipe, exit 0); other write
//! faults are system faults (exit 1). Making the temporary and renaming it into place
//! are changes recorded with [`super::cleanup`], so a run stopped by
//! SIGINT/SIGTERM removes the temporary, and a new file inside an output
//! folder too. Which paths a command may write at all (never an input,
//! never twice) is [`super::paths`]; whole output folders are
//! [`super::output_dir`].

use super::cleanup::{change_files, Registered, Removal};
use super::fd_path::{descriptor_number, duplicate};
use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use tempfile::NamedTempFile;
use thiserror::Error;

/// Longest chain of symbolic links followed to an output's real target.
pub const MAX_SYMLINK_HOPS: usize = 40;

/// A fault in preparing or committing an output.
#[derive(Debug, Error)]
pub enum OutputError {
    /// The output path names one of the inputs.
    #[error("{}", is_input_message(output, input))]
    IsInput {
        /// The output path.
        output: PathBuf,
        /// The input it would overwrite.
        input: PathBuf,
    },
    /// Two outputs of one run name the same file.
    #[error("{}", same_output_message(first, second))]
    SameOutput {
        /// One output.
        first: PathBuf,
        /// The other.
        second: PathBuf,
    },
    /// An output folder holds (or is) one of the inputs.
    #[error("output folder {dir} holds the input {input}; choose a folder without inputs")]
    InputInOutputDir {
        /// The output folder.
        dir: PathBuf,
        /// The input inside it.
        input: PathBuf,
    },
    /// The output path is a directory.
    #[error("output {path} is a directory; give a file name")]
    IsDirectory {
        /// The path.
        path: PathBuf,
    },
    /// A symbolic link inside an output folder, on the way to an output.
    #[error("output {path}: {link} is a symbolic link inside the output folder; refusing to write through it (remove the link)")]
    LinkInOutputDir {
        /// The output.
        path: PathBuf,
        /// The link.
        link: PathBuf,
    },
    /// A part of the output's path that should be a folder is a file.
    #[error("output {path}: a part of its path is a file, not a folder")]
    ParentNotFolder {
        /// The output.
        path: PathBuf,
    },
    /// A path naming a descriptor this process does not have open.
    #[error("output {path} names a descriptor that is not open")]
    ClosedDescriptor {
        /// The path.
        path: PathBuf,
    },
    /// Symbolic links that do not end.
    #[error("output {path}: more than {MAX_SYMLINK_HOPS} symbolic links (a loop?)")]
    SymlinkLoop {
        /// The path.
        path: PathBuf,
    },
    /// An output folder that debristrack did not write.
    #[error("output folder {dir} {why}")]
    NotOurs {
        /// The folder.
        dir: PathBuf,
        /// What is in the way.
        why: String,
    },
    /// The temporary file could not be made, or the target not opened.
    #[error("cannot create an output file at {path}")]
    Create {
        /// The target path.
        path: PathBuf,
        /// Cause.
        source: std::io::Error,
    },
    /// A write failed (the error names the output: [`NamedWriter`]).
    #[error(transparent)]
    Write(std::io::Error),
    /// The finished file could not be put in place.
    #[error("cannot write {path}")]
    Commit {
        /// The target path.
        path: PathBuf,
        /// Cause.
        source: std::io::Error,
    },
}

impl crate::error::InputFault for OutputError {
    fn is_input_fault(&self) -> bool {
        self.is_usage()
    }
}

impl OutputError {
    /// True for faults of the user's request (exit code 2), false for faults
    /// of the system (exit code 1).
    pub fn is_usage(&self) -> bool {
        matches!(
            self,
            OutputError::IsInput { .. }
                | OutputError::SameOutput { .. }
                | OutputError::InputInOutputDir { .. }
                | OutputError::IsDirectory { .. }
                | OutputError::SymlinkLoop { .. }
                | OutputError::LinkInOutputDir { .. }
                | OutputError::ClosedDescriptor { .. }
                | OutputError::ParentNotFolder { .. }
                | OutputError::NotOurs { .. }
        )
    }
}

/// "output X is an input", naming the input's own spelling only when it
/// differs.
fn is_input_message(output: &Path, input: &Path) -> String {
    if output == input {
        format!(
            "output {} is also an input; refusing to overwrite an input",
            output.display()
        )
    } else {
        format!(
            "output {} is the input {}; refusing to overwrite an input",
            output.display(),
            input.display()
        )
    }
}

/// "two outputs are one file", naming the second spelling only when it
/// differs.
fn same_output_message(first: &Path, second: &Path) -> String {
    if first == second {
        format!(
            "{} is given for two outputs; give each output its own path",
            first.display()
        )
    } else {
        format!(
            "outputs {} and {} are the same file; give each output its own path",
            first.display(),
            second.display()
        )
    }
}

/// What an output path is, once symbolic links are followed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Target {
    /// Nothing there yet.
    Absent(PathBuf),
    /// A regular file, with its permissions.
    Regular(PathBuf, fs::Permissions),
    /// A device, FIFO or socket: written in place.
    Special(PathBuf),
    /// An open descriptor of this process (the path as given, and the
    /// descriptor): a stream.
    Stream(PathBuf, i32),
}

impl Target {
    /// The path written.
    pub fn path(&self) -> &Path {
        match self {
            Target::Absent(p)
            | Target::Regular(p, _)
            | Target::Special(p)
            | Target::Stream(p, _) => p,
        }
    }
}

/// Follow `path`'s symbolic links and say what it is; a directory is an
/// error. A hop that names an open descriptor ends the chain: the
/// descriptor is the target, never the file behind it.
pub fn resolve_target(path: &Path) -> Result<Target, OutputError> {
    let mut p = path.to_path_buf();
    for _ in 0..=MAX_SYMLINK_HOPS {
        if let Some(fd) = descriptor_number(&p) {
            return Ok(Target::Stream(path.to_path_buf(), fd));
        }
        let meta = match fs::symlink_metadata(&p) {
            Ok(m) => m,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Target::Absent(p)),
            Err(e) if e.kind() == std::io::ErrorKind::NotADirectory => {
                return Err(OutputError::ParentNotFolder {
                    path: path.to_path_buf(),
                })
            }
            Err(source) => return Err(OutputError::Create { path: p, source }),
        };
        let kind = meta.file_type();
        if kind.is_symlink() {
            let link = fs::read_link(&p).map_err(|source| OutputError::Create {
                path: p.clone(),
                source,
            })?;
            p = match p.parent() {
                Some(dir) if link.is_relative() => dir.join(link),
                _ => link,
            };
        } else if kind.is_dir() {
            return Err(OutputError::IsDirectory {
                path: path.to_path_buf(),
            });
        } else if kind.is_file() {
            return Ok(Target::Regular(p, meta.permissions()));
        } else {
            return Ok(Target::Special(p));
        }
    }
    Err(OutputError::SymlinkLoop {
        path: path.to_path_buf(),
    })
}

/// A write to an output failed: the output's name, and the cause.
#[derive(Debug, Error)]
#[error("cannot write {name}")]
pub struct WriteFailed {
    /// The output ("standard output", or its path).
    pub name: String,
    /// Cause.
    #[source]
    pub source: std::io::Error,
}

/// A writer whose errors name the output (module doc).
pub struct NamedWriter<W> {
    inner: W,
    name: String,
}

impl<W: Write> NamedWriter<W> {
    /// `inner`, named `name`.
    pub fn new(inner: W, name: impl Into<String>) -> Self {
        NamedWriter {
            inner,
            name: name.into(),
        }
    }

    fn named(&self, source: std::io::Error) -> std::io::Error {
        std::io::Error::new(
            source.kind(),
            WriteFailed {
                name: self.name.clone(),
                source,
            },
        )
    }
}

impl<W: Write> Write for NamedWriter<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.inner.write(buf).map_err(|e| self.named(e))
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush().map_err(|e| self.named(e))
    }
}

/// Standard output's name in messages.
pub const STDOUT_NAME: &str = "standard output";

/// Buffered standard output, named.
fn named_stdout() -> BufWriter<NamedWriter<std::io::Stdout>> {
    BufWriter::new(NamedWriter::new(std::io::stdout(), STDOUT_NAME))
}

/// Where a command's main output goes.
pub enum Output {
    /// Standard output, buffered.
    Stdout(BufWriter<NamedWriter<std::io::Stdout>>),
    /// A temporary file that becomes `target` on [`Output::finish`].
    File {
        /// The temporary file.
        temp: BufWriter<NamedWriter<NamedTempFile>>,
        /// The final path (symbolic links followed).
        target: PathBuf,
        /// The mode the finished file gets.
        mode: Option<fs::Permissions>,
        /// Removal of the temporary on a signal.
        registered: Registered,
    },
    /// A special file, written in place.
    Special {
        /// The open file.
        file: BufWriter<NamedWriter<fs::File>>,
        /// Its path.
        target: PathBuf,
    },
}

impl Output {
    /// Output to `path`, or to standard output when `None`.
    pub fn create(path: Option<&Path>) -> Result<Output, OutputError> {
        let Some(path) = path else {
            return Ok(Output::Stdout(named_stdout()));
        };
        super::output_dir::refuse_links_inside(path)?;
        let (target, mode) = match resolve_target(path)? {
            Target::Stream(_, 1) => return Ok(Output::Stdout(named_stdout())),
            Target::Stream(p, fd) => {
                let file = match duplicate(fd) {
                    Some(f) => f.map_err(|source| OutputError::Create {
                        path: p.clone(),
                        source,
                    })?,
                    None => return Err(OutputError::ClosedDescriptor { path: p }),
                };
                return Ok(Output::Special {
                    file: BufWriter::new(NamedWriter::new(file, p.display().to_string())),
                    target: p,
                });
            }
            Target::Special(p) => {
                let file = fs::OpenOptions::new()
                    .write(true)
                    .open(&p)
                    .map_err(|source| OutputError::Create {
                        path: p.clone(),
                        source,
                    })?;
                return Ok(Output::Special {
                    file: BufWriter::new(NamedWriter::new(file, p.display().to_string())),
                    target: p,
                });
            }
            Target::Regular(p, perm) => (p, Some(perm)),
            Target::Absent(p) => (p, None),
        };
        let dir = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        let is_new = mode.is_none();
        let (temp, registered) = change_files(|c| {
            if is_new {
                c.record_output(&target, Removal::File);
            }
            let temp = tempfile::Builder::new()
                .prefix(".debristrack-")
                .suffix(".part")
                .tempfile_in(dir)?;
            let registered = c.record_temp(temp.path(), Removal::File);
            Ok((temp, registered))
        })
        .map_err(|source| OutputError::Create {
            path: target.clone(),
            source,
        })?;
        let name = target.display().to_string();
        Ok(Output::File {
            temp: BufWriter::new(NamedWriter::new(temp, name)),
            target,
            mode,
            registered,
        })
    }

    /// The writer to write the content to.
    pub fn writer(&mut self) -> &mut dyn Write {
        match self {
            Output::Stdout(w) => w,
            Output::File { temp, .. } => temp,
            Output::Special { file, .. } => file,
        }
    }

    /// Flush and, for a file, rename it into place.
    pub fn finish(self) -> Result<(), OutputError> {
        let commit = |path: &Path| {
            let path = path.to_path_buf();
            move |source| OutputError::Commit { path, source }
        };
        match self {
            Output::Stdout(mut w) => w.flush().map_err(OutputError::Write),
            Output::Special { mut file, .. } => file.flush().map_err(OutputError::Write),
            Output::File {
                temp,
                target,
                mode,
                registered,
            } => {
                let temp = temp
                    .into_inner()
                    .map_err(|e| OutputError::Write(e.into_error()))?
                    .inner;
                set_mode(temp.as_file(), mode).map_err(commit(&target))?;
                change_files(|_| temp.persist(&target).map(drop).map_err(|e| e.error))
                    .map_err(commit(&target))?;
                drop(registered);
                Ok(())
            }
        }
    }
}

/// Temporaries are created owner-only; a new output is an ordinary file
/// (0644), a replaced one keeps its mode.
#[cfg(unix)]
fn set_mode(f: &fs::File, mode: Option<fs::Permissions>) -> std::io::Result<()> {
    use std::os::unix::fs::PermissionsExt;
    f.set_permissions(mode.unwrap_or_else(|| fs::Permissions::from_mode(NEW_FILE_MODE)))
}

#[cfg(not(unix))]
fn set_mode(f: &fs::File, mode: Option<fs::Permissions>) -> std::io::Result<()> {
    match mode {
        Some(m) => f.set_permissions(m),
        None => Ok(()),
    }
}

/// Permission bits of new output files (owner writes, all read).
#[cfg(unix)]
pub const NEW_FILE_MODE: u32 = 0o644;

#[cfg(test)]
#[path = "output_tests.rs"]
mod tests;
