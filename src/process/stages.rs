//! The stage runner of [`super::pipeline`]: runs a stage's work into the
//! output folder unless the last run's manifest says the stage, with the
//! same key and outputs, is unchanged; records what each stage did.
//!
//! No thesis equation. What a stage does is its caller's.

use super::manifest::{StageKey, StageManifest, StageRecord, SyncReading};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What one stage did in this run.
#[derive(Debug, Clone, PartialEq)]
pub struct StageLine {
    /// Stage name.
    pub name: String,
    /// Wall time, s, when it ran (None: unchanged, skipped).
    pub seconds: Option<f64>,
    /// What it found.
    pub summary: String,
}

impl StageLine {
    /// The stage as `process` lists it: name, ran or unchanged, time and
    /// what it found.
    pub fn describe(&self) -> String {
        match self.seconds {
            Some(s) => format!(
                "  {:<8} ran       {:>7.3} s  {}",
                self.name, s, self.summary
            ),
            None => format!("  {:<8} unchanged            {}", self.name, self.summary),
        }
    }
}

/// What a stage's work returns: its small result and its summary line.
pub type StageDone = (Option<SyncReading>, String);

/// Runs stages into an output folder, skipping unchanged ones.
pub struct Stages {
    out: PathBuf,
    old: StageManifest,
    /// The manifest of this run.
    pub new: StageManifest,
    /// One line per stage, in order.
    pub lines: Vec<StageLine>,
}

impl Stages {
    /// A runner writing into `out`, reading the last run's manifest there.
    pub fn new(out: &Path) -> Stages {
        Stages {
            out: out.to_path_buf(),
            old: StageManifest::read(out),
            new: StageManifest::default(),
            lines: Vec::new(),
        }
    }

    /// Path of output `name` in the folder.
    pub fn path(&self, name: &str) -> PathBuf {
        self.out.join(name)
    }

    /// Runs `work` unless stage `name` with `key` and `outputs` is unchanged;
    /// returns the stage's small result (recorded or new).
    pub fn run<E>(
        &mut self,
        name: &str,
        key: &StageKey,
        outputs: &[&str],
        work: impl FnOnce(&Stages) -> Result<StageDone, E>,
    ) -> Result<Option<SyncReading>, E> {
        if let Some(r) = self.old.unchanged(&self.out, name, key).cloned() {
            self.lines.push(StageLine {
                name: name.into(),
                seconds: None,
                summary: r.summary.clone(),
            });
            let value = r.value;
            self.new.stages.insert(name.into(), r);
            return Ok(value);
        }
        let t0 = Instant::now();
        let (value, summary) = work(self)?;
        self.lines.push(StageLine {
            name: name.into(),
            seconds: Some(t0.elapsed().as_secs_f64()),
            summary: summary.clone(),
        });
        self.new.stages.insert(
            name.into(),
            StageRecord {
                key: key.hex(),
                outputs: outputs.iter().map(|s| s.to_string()).collect(),
                value,
                summary,
            },
        );
        Ok(value)
    }

    /// How many stages ran.
    pub fn ran(&self) -> usize {
        self.lines.iter().filter(|l| l.seconds.is_some()).count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stage_lists_as_ran_or_unchanged() {
        let ran = StageLine {
            name: "track".into(),
            seconds: Some(0.25),
            summary: "10 rows".into(),
        };
        assert_eq!(ran.describe(), "  track    ran         0.250 s  10 rows");
        let skipped = StageLine {
            seconds: None,
            ..ran
        };
        assert_eq!(
            skipped.describe(),
            "  track    unchanged            10 rows"
        );
    }

    #[test]
    fn a_stage_runs_once_and_is_then_unchanged() {
        let dir = tempfile::tempdir().unwrap();
        let mut st = Stages::new(dir.path());
        let key = StageKey::new("a");
        std::fs::write(dir.path().join("a.txt"), "x").unwrap();
        let v = st
            .run("a", &key, &["a.txt"], |_| {
                Ok::<_, std::io::Error>((None, "did a".into()))
            })
            .unwrap();
        assert_eq!((v, st.ran()), (None, 1));
        std::fs::write(
            dir.path().join(super::super::STAGE_MANIFEST),
            st.new.to_text(),
        )
        .unwrap();
        let mut again = Stages::new(dir.path());
        again
            .run(
                "a",
                &key,
                &["a.txt"],
                |_| -> Result<StageDone, std::io::Error> {
                    panic!("an unchanged stage does not run")
                },
            )
            .unwrap();
        assert_eq!(again.ran(), 0);
        assert_eq!(again.lines[0].summary, "did a");
    }
}
