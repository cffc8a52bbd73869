//! The one input-protection check: every command lists what it reads and
//! what it writes in a [`PathPlan`], and [`PathPlan::check`] refuses, before
//! any work is done,
//!
//! - an output file that is an input file, or a file read from an input
//!   folder ([`OutputError::IsInput`]);
//! - an output file that is a directory ([`OutputError::IsDirectory`]);
//! - two outputs that are the same file ([`OutputError::SameOutput`]);
//! - an output folder that is, or holds, an input
//!   ([`OutputError::InputInOutputDir`]).
//!
//! Paths are compared after following symbolic links and `.`/`..` parts, so
//! `./a.csv`, `dir/../a.csv` and a link to `a.csv` are all `a.csv`. An
//! output that is a special file (`/dev/null`, a FIFO) or an open descriptor
//! (`/dev/stdout`, `/dev/fd/N`) is written in place
//! (see [`super::output`]) and never destroys anything, so it may repeat or
//! alias an input. No thesis equation; which files a command reads is the
//! command's to say.

use super::output::{resolve_target, OutputError, Target};
use std::path::{Component, Path, PathBuf};

/// What one run reads and writes.
#[derive(Debug, Clone, Default)]
pub struct PathPlan {
    inputs: Vec<PathBuf>,
    input_dirs: Vec<PathBuf>,
    outputs: Vec<PathBuf>,
    output_dirs: Vec<PathBuf>,
}

impl PathPlan {
    /// An empty plan.
    pub fn new() -> Self {
        Self::default()
    }

    /// A file the run reads.
    pub fn read(&mut self, path: impl AsRef<Path>) -> &mut Self {
        self.inputs.push(path.as_ref().to_path_buf());
        self
    }

    /// A file the run may read.
    pub fn read_opt(&mut self, path: Option<impl AsRef<Path>>) -> &mut Self {
        if let Some(p) = path {
            self.read(p);
        }
        self
    }

    /// A calibration file the run reads: a file on disk is protected, a
    /// built-in one has no path to protect.
    pub fn read_source(&mut self, source: &super::CalibrationSource) -> &mut Self {
        self.read_opt(source.path())
    }

    /// A folder the run reads, with the files it reads from it.
    pub fn read_dir<I, P>(&mut self, dir: impl AsRef<Path>, files: I) -> &mut Self
    where
        I: IntoIterator<Item = P>,
        P: AsRef<Path>,
    {
        self.input_dirs.push(dir.as_ref().to_path_buf());
        for f in files {
            self.read(f);
        }
        self
    }

    /// A folder the run reads, every file under it protected (for folders
    /// whose files the command picks itself: vortex folders, samples).
    pub fn read_tree(&mut self, dir: impl AsRef<Path>) -> &mut Self {
        let dir = dir.as_ref();
        let files = super::output_dir::list_files(dir).unwrap_or_default();
        self.read_dir(dir, files.keys().map(|f| dir.join(f)))
    }

    /// A folder the run reads, every file directly in it protected.
    pub fn read_folder(&mut self, dir: impl AsRef<Path>) -> &mut Self {
        let dir = dir.as_ref();
        let files: Vec<PathBuf> = std::fs::read_dir(dir)
            .map(|it| {
                it.flatten()
                    .filter(|e| e.file_type().is_ok_and(|t| !t.is_dir()))
                    .map(|e| e.path())
                    .collect()
            })
            .unwrap_or_default();
        self.read_dir(dir, files)
    }

    /// A file the run writes (`None`: standard output).
    pub fn write(&mut self, path: Option<impl AsRef<Path>>) -> &mut Self {
        if let Some(p) = path {
            self.outputs.push(p.as_ref().to_path_buf());
        }
        self
    }

    /// A folder the run writes into.
    pub fn write_dir(&mut self, dir: impl AsRef<Path>) -> &mut Self {
        self.output_dirs.push(dir.as_ref().to_path_buf());
        self
    }

    /// Refuse the plan if it would overwrite an input or write one file
    /// twice (see the module doc).
    pub fn check(&self) -> Result<(), OutputError> {
        let inputs: Vec<(PathBuf, &PathBuf)> =
            self.inputs.iter().map(|p| (real_path(p), p)).collect();
        let input_dirs: Vec<(PathBuf, &PathBuf)> =
            self.input_dirs.iter().map(|p| (real_path(p), p)).collect();
        // A folder that is a file (or `/dev/null`) is refused first, before
        // the outputs inside it are looked at.
        for dir in &self.output_dirs {
            if dir.exists() && !dir.is_dir() {
                return Err(OutputError::NotOurs {
                    dir: dir.clone(),
                    why: "exists and is not a folder".into(),
                });
            }
        }
        let mut written: Vec<(PathBuf, &PathBuf)> = Vec::new();
        for out in &self.outputs {
            let target = resolve_target(out)?;
            if matches!(target, Target::Special(_) | Target::Stream(..)) {
                continue;
            }
            let real = real_path(out);
            if let Some((_, dir)) = input_dirs.iter().find(|(d, _)| *d == real) {
                return Err(OutputError::IsInput {
                    output: out.clone(),
                    input: (*dir).clone(),
                });
            }
            if let Some((_, input)) = inputs.iter().find(|(i, _)| *i == real) {
                return Err(OutputError::IsInput {
                    output: out.clone(),
                    input: (*input).clone(),
                });
            }
            if let Some((_, first)) = written.iter().find(|(w, _)| *w == real) {
                return Err(OutputError::SameOutput {
                    first: (*first).clone(),
                    second: out.clone(),
                });
            }
            written.push((real, out));
        }
        for dir in &self.output_dirs {
            let real = real_path(dir);
            let held = inputs
                .iter()
                .chain(&input_dirs)
                .find(|(i, _)| i.starts_with(&real));
            if let Some((_, input)) = held {
                return Err(OutputError::InputInOutputDir {
                    dir: dir.clone(),
                    input: (*input).clone(),
                });
            }
            if let Some((_, first)) = written.iter().find(|(w, _)| *w == real) {
                return Err(OutputError::SameOutput {
                    first: (*first).clone(),
                    second: dir.clone(),
                });
            }
            written.push((real, dir));
        }
        Ok(())
    }
}

/// `path` made absolute, with links followed as far as the path exists and
/// `.`/`..` removed from the rest.
pub fn real_path(path: &Path) -> PathBuf {
    if let Ok(p) = std::fs::canonicalize(path) {
        return p;
    }
    // Not there (yet): resolve the deepest existing ancestor, then add the
    // remaining parts lexically.
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let mut base = absolute.clone();
    let mut rest = Vec::new();
    while let Some(name) = base.file_name().map(|n| n.to_os_string()) {
        base.pop();
        rest.push(name);
        if let Ok(b) = std::fs::canonicalize(&base) {
            let mut out = b;
            for part in rest.iter().rev() {
                out.push(part);
            }
            return normalise(&out);
        }
    }
    normalise(&absolute)
}

/// `path` made absolute and `.`/`..` removed, links not followed (how an
/// output folder's files are told from others, see [`super::cleanup`]).
pub fn lexical_path(path: &Path) -> PathBuf {
    normalise(&std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf()))
}

/// Remove `.` and `..` lexically.
fn normalise(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                out.pop();
            }
            other => out.push(other),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::fs;

    #[test]
    fn aliases_of_an_input_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("in.csv");
        fs::write(&input, "x").unwrap();
        let aliased = dir.path().join(".").join("sub/../in.csv");
        let mut plan = PathPlan::new();
        plan.read(&input).write(Some(&aliased));
        assert!(matches!(plan.check(), Err(OutputError::IsInput { .. })));
        let mut ok = PathPlan::new();
        ok.read(&input).write(Some(dir.path().join("new.csv")));
        assert!(ok.check().is_ok());
    }

    #[test]
    fn a_file_read_from_a_folder_and_a_folder_holding_inputs_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let frames = dir.path().join("frames");
        fs::create_dir(&frames).unwrap();
        let f = frames.join("frame_00012.png");
        fs::write(&f, "png").unwrap();
        let mut plan = PathPlan::new();
        plan.read_dir(&frames, [&f]).write(Some(&f));
        assert!(matches!(plan.check(), Err(OutputError::IsInput { .. })));
        let mut plan = PathPlan::new();
        plan.read_dir(&frames, [&f]).write_dir(dir.path());
        assert!(matches!(
            plan.check(),
            Err(OutputError::InputInOutputDir { .. })
        ));
        let mut plan = PathPlan::new();
        plan.read_dir(&frames, [&f])
            .write(Some(frames.join("log.csv")));
        assert!(plan.check().is_ok(), "a new file beside the frames is fine");
    }

    #[test]
    fn two_outputs_at_one_path_are_refused_but_special_files_may_repeat() {
        let dir = tempfile::tempdir().unwrap();
        let x = dir.path().join("x");
        let mut plan = PathPlan::new();
        plan.write(Some(&x)).write(Some(dir.path().join("./x")));
        assert!(matches!(plan.check(), Err(OutputError::SameOutput { .. })));
        let mut plan = PathPlan::new();
        plan.write(Some("/dev/null")).write(Some("/dev/null"));
        assert!(plan.check().is_ok());
    }

    #[cfg(unix)]
    #[test]
    fn a_link_to_an_input_is_the_input() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("in.csv");
        fs::write(&input, "x").unwrap();
        let link = dir.path().join("link.csv");
        std::os::unix::fs::symlink(&input, &link).unwrap();
        let mut plan = PathPlan::new();
        plan.read(&input).write(Some(&link));
        assert!(matches!(plan.check(), Err(OutputError::IsInput { .. })));
    }
}
