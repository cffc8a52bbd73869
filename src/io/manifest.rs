//! The manifest that marks a folder as written by debristrack
//! ([`MANIFEST_FILE`]): which command wrote it (its [`OutputKind`]) and the
//! files it wrote, one relative path per line.
//!
//! ```text
//! # files debristrack wrote into this folder: ...
//! # kind: synth
//! grid1.csv
//! ...
//! ```
//!
//! A folder is written into, or replaced, only by a command of its own kind
//! (see [`super::output_dir`] and [`crate::report`]). A manifest written
//! before kinds were recorded has no `# kind:` line: it is taken for a report
//! when it lists a report's page (`index.html`), and for any other kind
//! otherwise (the kind is recorded at the next commit). No thesis equation.

use super::output::OutputError;
use std::path::{Path, PathBuf};

/// The file that marks a folder as written by debristrack.
pub const MANIFEST_FILE: &str = ".debristrack-manifest";

/// The manifest's first line.
const MANIFEST_HEADER: &str =
    "# files debristrack wrote into this folder: it replaces only these, and only by a command of the same kind";

/// The prefix of the line that names the kind.
const KIND_PREFIX: &str = "# kind:";

/// A report's page, which marks a manifest of before kinds as a report's.
const REPORT_PAGE: &str = "index.html";

/// Which command wrote an output folder.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputKind {
    /// `report` (and the report inside a `process` folder).
    Report,
    /// `calibration export`.
    Calibration,
    /// `synth`.
    Synth,
    /// `process`.
    Process,
    /// `demo`.
    Demo,
    /// `import`.
    Import,
    /// `export`.
    Export,
    /// `detect-object --overlays`.
    Overlays,
}

impl OutputKind {
    /// Every kind.
    pub const ALL: [OutputKind; 8] = [
        OutputKind::Report,
        OutputKind::Calibration,
        OutputKind::Synth,
        OutputKind::Process,
        OutputKind::Demo,
        OutputKind::Import,
        OutputKind::Export,
        OutputKind::Overlays,
    ];

    /// The name written in the manifest.
    pub fn name(self) -> &'static str {
        match self {
            OutputKind::Report => "report",
            OutputKind::Calibration => "calibration",
            OutputKind::Synth => "synth",
            OutputKind::Process => "process",
            OutputKind::Demo => "demo",
            OutputKind::Import => "import",
            OutputKind::Export => "export",
            OutputKind::Overlays => "overlays",
        }
    }

    /// What a folder of this kind is, for messages.
    pub fn describe(self) -> &'static str {
        match self {
            OutputKind::Report => "a report",
            OutputKind::Calibration => "a calibration export",
            OutputKind::Synth => "a synth scene",
            OutputKind::Process => "a process output folder",
            OutputKind::Demo => "a demo output folder",
            OutputKind::Import => "an import output folder",
            OutputKind::Export => "an export output folder",
            OutputKind::Overlays => "a detect-object overlay folder",
        }
    }
}

/// A folder's manifest as read.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Manifest {
    /// The kind named, as written (`None`: a manifest from before kinds).
    pub kind: Option<String>,
    /// The files listed.
    pub files: Vec<PathBuf>,
}

impl Manifest {
    /// The manifest of `dir`, or `None` when there is none.
    pub fn read(dir: &Path) -> Option<Manifest> {
        let text = super::bounded::read_text(&dir.join(MANIFEST_FILE)).ok()?;
        let kind = text
            .lines()
            .find_map(|l| l.strip_prefix(KIND_PREFIX))
            .map(|k| k.trim().to_string());
        let files = text
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty() && !l.starts_with('#'))
            .map(PathBuf::from)
            .filter(|p| p.is_relative() && !p.components().any(|c| c.as_os_str() == ".."))
            .collect();
        Some(Manifest { kind, files })
    }

    /// True when a command of `kind` wrote the folder (see the module doc
    /// for manifests without a kind).
    pub fn is_kind(&self, kind: OutputKind) -> bool {
        match &self.kind {
            Some(k) => k == kind.name(),
            None => (kind == OutputKind::Report) == self.lists_report_page(),
        }
    }

    fn lists_report_page(&self) -> bool {
        self.files.iter().any(|f| f == Path::new(REPORT_PAGE))
    }

    /// What wrote the folder, for messages ("a synth scene").
    pub fn describe(&self) -> String {
        let known = OutputKind::ALL.into_iter().find(|k| self.is_kind(*k));
        match (known, &self.kind) {
            (Some(k), _) => k.describe().to_string(),
            (None, Some(k)) => format!("a folder of kind `{k}`"),
            (None, None) => "a folder of another kind".to_string(),
        }
    }

    /// Refuse the folder `dir` unless a command of `kind` wrote it.
    pub fn check_kind(&self, dir: &Path, kind: OutputKind) -> Result<(), OutputError> {
        if self.is_kind(kind) {
            return Ok(());
        }
        Err(OutputError::NotOurs {
            dir: dir.to_path_buf(),
            why: format!(
                "is {} (its {MANIFEST_FILE} says so), not {}; refusing to write into it, even with --force: choose another folder",
                self.describe(),
                kind.describe()
            ),
        })
    }
}

/// Write the manifest of `files` (relative paths), written by `kind`, into
/// `dir`.
pub fn write_manifest(dir: &Path, kind: OutputKind, files: &[PathBuf]) -> Result<(), OutputError> {
    let mut text = format!("{MANIFEST_HEADER}\n{KIND_PREFIX} {}\n", kind.name());
    for f in files {
        text.push_str(&f.to_string_lossy());
        text.push('\n');
    }
    let path = dir.join(MANIFEST_FILE);
    let mut out = super::Output::create(Some(&path))?;
    out.writer()
        .write_all(text.as_bytes())
        .map_err(|source| OutputError::Commit {
            path: path.clone(),
            source,
        })?;
    out.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_round_trip_and_old_manifests_are_told_apart() {
        let dir = tempfile::tempdir().unwrap();
        write_manifest(dir.path(), OutputKind::Synth, &[PathBuf::from("a.csv")]).unwrap();
        let m = Manifest::read(dir.path()).unwrap();
        assert_eq!(m.files, vec![PathBuf::from("a.csv")]);
        assert!(m.is_kind(OutputKind::Synth) && !m.is_kind(OutputKind::Report));
        let e = m.check_kind(dir.path(), OutputKind::Report).unwrap_err();
        assert!(e.is_usage() && e.to_string().contains("synth scene"), "{e}");
        let old = |files: &[&str]| Manifest {
            kind: None,
            files: files.iter().map(PathBuf::from).collect(),
        };
        assert!(old(&["index.html", "report.md"]).is_kind(OutputKind::Report));
        assert!(!old(&["rig.toml"]).is_kind(OutputKind::Report));
        assert!(old(&["rig.toml"]).is_kind(OutputKind::Calibration));
    }
}
