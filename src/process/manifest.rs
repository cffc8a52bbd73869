//! Stage keys and the stage manifest of `debristrack process`.
//!
//! A stage's key is a BLAKE3 hash of everything its output depends on: the
//! contents of its input files, its settings (as labelled text), the tool's
//! version, and the keys of the stages upstream of it. A stage whose key
//! matches the one recorded in the output folder's [`STAGE_MANIFEST`], and
//! whose outputs all exist, is skipped. The manifest also keeps a stage's
//! small result (the sync frame), so a skipped stage still hands it on.
//!
//! A missing or unreadable manifest means "run everything" (never an
//! error). Writing the manifest is the caller's (through
//! [`crate::io::Output`], with [`StageManifest::to_text`]). No thesis
//! equation.

use crate::detect::frames::FrameSource;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::io::Read;
use std::path::Path;

/// The stage manifest's file name inside the output folder.
pub const STAGE_MANIFEST: &str = ".debristrack-stages.toml";

/// What the manifest records of one stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StageRecord {
    /// The stage's key (hex).
    pub key: String,
    /// Its outputs, relative to the output folder.
    pub outputs: Vec<String>,
    /// Its small result, when it has one (the fractional sync frame).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub value: Option<SyncReading>,
    /// One line saying what it found, for the summary of a run that skips it.
    #[serde(default)]
    pub summary: String,
}

/// The sync stage's result: the switch-off frame, fractional, and its
/// standard uncertainty.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SyncReading {
    /// Switch-off, frames.
    pub frame: f64,
    /// Its standard uncertainty, frames.
    pub sigma_frames: f64,
}

/// A file whose contents cannot be hashed.
#[derive(Debug, thiserror::Error)]
#[error("cannot read {} to see whether it changed", path.display())]
pub struct HashError {
    /// The file.
    pub path: std::path::PathBuf,
    /// Cause.
    #[source]
    pub source: std::io::Error,
}

impl crate::error::InputFault for HashError {
    fn is_input_fault(&self) -> bool {
        crate::process::HashError::is_input_fault(self)
    }
}

impl HashError {
    /// True when the file is missing (or a part of its path is a file): the
    /// experiment file named it, so the input is at fault (exit 2); any other
    /// read failure is the system's (exit 1).
    pub fn is_input_fault(&self) -> bool {
        use std::io::ErrorKind::{NotADirectory, NotFound};
        matches!(self.source.kind(), NotFound | NotADirectory)
    }
}

/// Every stage's record, by stage name.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StageManifest {
    /// The records.
    #[serde(default)]
    pub stages: BTreeMap<String, StageRecord>,
}

impl StageManifest {
    /// The manifest of output folder `dir`; empty when absent or unreadable.
    pub fn read(dir: &Path) -> StageManifest {
        crate::io::bounded::read_text(&dir.join(STAGE_MANIFEST))
            .ok()
            .and_then(|t| toml::from_str(&t).ok())
            .unwrap_or_default()
    }

    /// The record of `stage` when its key is `key` and its outputs exist
    /// under `dir`.
    pub fn unchanged(&self, dir: &Path, stage: &str, key: &StageKey) -> Option<&StageRecord> {
        self.stages
            .get(stage)
            .filter(|r| r.key == key.hex() && r.outputs.iter().all(|o| dir.join(o).exists()))
    }

    /// The manifest as TOML text.
    pub fn to_text(&self) -> String {
        let body = toml::to_string(self).unwrap_or_default();
        format!("# stage keys of `debristrack process`: a stage whose key is unchanged is skipped\n{body}")
    }
}

/// A stage key being built.
#[derive(Debug, Clone)]
pub struct StageKey {
    hasher: blake3::Hasher,
}

impl StageKey {
    /// A key for `stage`, seeded with the tool's version.
    pub fn new(stage: &str) -> StageKey {
        let mut hasher = blake3::Hasher::new();
        hasher.update(concat!("debristrack ", env!("CARGO_PKG_VERSION"), "\n").as_bytes());
        let mut key = StageKey { hasher };
        key.text("stage", stage);
        key
    }

    /// Adds a labelled setting.
    pub fn text(&mut self, label: &str, value: &str) -> &mut Self {
        for part in [label, "=", value, "\n"] {
            self.hasher.update(&(part.len() as u64).to_le_bytes());
            self.hasher.update(part.as_bytes());
        }
        self
    }

    /// Adds an upstream stage's key.
    pub fn upstream(&mut self, other: &StageKey) -> &mut Self {
        let hex = other.hex();
        self.text("upstream", &hex)
    }

    /// The key as 64 hex digits.
    pub fn hex(&self) -> String {
        self.hasher.finalize().to_hex().to_string()
    }
}

/// BLAKE3 of a file's contents (streamed), as hex.
///
/// # Errors
/// [`HashError`] naming the file.
pub fn hash_file(path: &Path) -> Result<String, HashError> {
    let fault = |source| HashError {
        path: path.to_path_buf(),
        source,
    };
    let mut h = blake3::Hasher::new();
    let mut f = std::fs::File::open(path).map_err(fault)?;
    let mut buf = vec![0u8; 1 << 16];
    loop {
        let n = f.read(&mut buf).map_err(fault)?;
        if n == 0 {
            break;
        }
        h.update(&buf[..n]);
    }
    Ok(h.finalize().to_hex().to_string())
}

/// BLAKE3 of a camera's frames: a video's contents, or every frame file's
/// number and contents in frame order.
///
/// # Errors
/// [`HashError`] naming the file.
pub fn hash_frames(source: &FrameSource) -> Result<String, HashError> {
    if source.is_video() {
        return hash_file(source.path());
    }
    let mut h = blake3::Hasher::new();
    for f in source.files() {
        h.update(&f.frame.to_le_bytes());
        h.update(hash_file(&f.path)?.as_bytes());
    }
    Ok(h.finalize().to_hex().to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_follow_their_inputs() {
        let mut a = StageKey::new("grid1");
        a.text("anchor", "1,2=3,4");
        let mut b = StageKey::new("grid1");
        b.text("anchor", "1,2=3,5");
        assert_ne!(a.hex(), b.hex());
        let mut c = StageKey::new("grid1");
        c.text("anchor", "1,2=3,4");
        assert_eq!(a.hex(), c.hex());
        // Labels and values cannot trade characters.
        let mut d = StageKey::new("grid1");
        d.text("anchor1", ",2=3,4");
        assert_ne!(a.hex(), d.hex());
        let mut t1 = StageKey::new("track");
        t1.upstream(&a);
        let mut t2 = StageKey::new("track");
        t2.upstream(&b);
        assert_ne!(t1.hex(), t2.hex());
    }

    #[test]
    fn manifest_round_trips() {
        let dir = tempfile::tempdir().unwrap();
        let key = StageKey::new("sync1");
        let mut m = StageManifest::default();
        m.stages.insert(
            "sync1".into(),
            StageRecord {
                key: key.hex(),
                outputs: vec!["logs/sync1.csv".into()],
                value: Some(SyncReading {
                    frame: 17.4,
                    sigma_frames: 0.006,
                }),
                summary: "light off from frame 17".into(),
            },
        );
        std::fs::write(dir.path().join(STAGE_MANIFEST), m.to_text()).unwrap();
        let back = StageManifest::read(dir.path());
        assert_eq!(back, m);
        // The output is missing: the stage is not unchanged.
        assert!(back.unchanged(dir.path(), "sync1", &key).is_none());
        std::fs::create_dir(dir.path().join("logs")).unwrap();
        std::fs::write(dir.path().join("logs/sync1.csv"), "x").unwrap();
        assert_eq!(
            back.unchanged(dir.path(), "sync1", &key)
                .unwrap()
                .value
                .map(|v| v.frame),
            Some(17.4)
        );
        assert!(back
            .unchanged(dir.path(), "sync1", &StageKey::new("other"))
            .is_none());
    }
}
