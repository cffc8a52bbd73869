//! The experiments of a report flown and compared: each [`ReportJob`] (a
//! measured trajectory, its object and measured finals, from the command
//! line or a batch file) flown with the shared [`FlightSettings`], and a
//! second time in a baseline vortex when one is given. This is `report`'s
//! work before [`super::write_report`]; the command line only turns its
//! flags into a [`ReportRequest`].
//!
//! No thesis equation (see [`crate::compare`]). Left to callers: printing
//! the item lines ([`describe_item`]) and the warnings.

use super::ReportItem;
use crate::compare::job::{build_comparison, unconverged_warning, CompareJobError};
use crate::compare::MeasuredFinals;
use crate::flight::settings::{FlightSettings, ObjectSettings};
use crate::io::batch::read_batch;
use crate::io::{CalibrationSource, PathPlan};
use std::path::{Path, PathBuf};

/// One experiment to fly.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportJob {
    /// Display name (None: the case's name, else the file's stem).
    pub name: Option<String>,
    /// Heading (None: the name).
    pub title: Option<String>,
    /// The measured trajectory.
    pub file: PathBuf,
    /// The object (a case file resolved against the batch file's folder).
    pub object: ObjectSettings,
    /// Measured landing time and speed.
    pub finals: MeasuredFinals,
}

/// Why a report's experiments could not be flown.
#[derive(Debug, thiserror::Error)]
pub enum ReportJobError {
    /// A request the report refuses (said in the command line's words), or
    /// a batch file that cannot be read.
    #[error("{0}")]
    Invalid(String),
    /// One experiment.
    #[error("experiment {}", file.display())]
    Experiment {
        /// Its trajectory file.
        file: PathBuf,
        /// Why.
        source: Box<CompareJobError>,
    },
}

impl crate::error::InputFault for ReportJobError {
    fn is_input_fault(&self) -> bool {
        match self {
            ReportJobError::Invalid(_) => true,
            ReportJobError::Experiment { source, .. } => source.is_input_fault(),
        }
    }
}

/// The experiments of the batch file `path`, each with `object` unless its
/// entry names a case; and the batch's title.
pub fn jobs_from_batch(
    path: &Path,
    object: &ObjectSettings,
) -> Result<(Option<String>, Vec<ReportJob>), ReportJobError> {
    let batch = read_batch(path).map_err(|e| ReportJobError::Invalid(e.to_string()))?;
    let jobs = batch
        .experiments
        .into_iter()
        .map(|e| {
            let mut o = object.clone();
            if let Some(c) = e.case {
                o.case = Some(c);
            }
            ReportJob {
                name: e.name,
                title: e.title,
                file: e.file,
                object: o,
                finals: MeasuredFinals {
                    time_s: e.final_time_s,
                    velocity_mps: e.final_velocity_mps,
                },
            }
        })
        .collect();
    Ok((batch.title, jobs))
}

/// One job per trajectory file, each with `object` and no measured finals.
pub fn jobs_from_files(files: &[PathBuf], object: &ObjectSettings) -> Vec<ReportJob> {
    files
        .iter()
        .map(|f| ReportJob {
            name: None,
            title: None,
            file: f.clone(),
            object: object.clone(),
            finals: MeasuredFinals::default(),
        })
        .collect()
}

/// The experiments of a report and how to fly them.
#[derive(Debug, Clone)]
pub struct ReportRequest {
    /// The experiments.
    pub jobs: Vec<ReportJob>,
    /// The settings every experiment shares (its object aside).
    pub shared: FlightSettings,
    /// Also fly every experiment in this vortex.
    pub baseline_vortex: Option<CalibrationSource>,
    /// The batch file the jobs came from, to name among the inputs.
    pub batch: Option<PathBuf>,
}

/// The file's stem, the name of an experiment whose case names none.
fn stem(p: &Path) -> String {
    p.file_stem()
        .map_or("experiment".into(), |s| s.to_string_lossy().into_owned())
}

/// The report item's line as `report` prints it on stderr.
pub fn describe_item(it: &ReportItem) -> String {
    let c = &it.comparison;
    format!(
        "report: {} ({}): {} rows, mean |% diff| {:.1} %, max {:.1} %, RMS {:.4} m{}",
        it.name,
        it.fit_role.map_or("-", |r| r.label()),
        c.rows.len(),
        c.mean_abs_percent,
        c.max_abs_percent,
        c.rms_m,
        c.band_coverage.map_or(String::new(), |b| format!(
            ", {:.0} % inside the 5-95 % band",
            b * 100.0
        )) + &c.predictive_coverage.map_or(String::new(), |b| format!(
            ", {:.0} % inside the posterior predictive 5-95 % band",
            b * 100.0
        )) + &c.sigma_agreement.map_or(String::new(), |a| format!(
            ", {} of {} rows within 2σ of the measurement",
            a.within, a.rows
        ))
    )
}

impl ReportRequest {
    /// The files the request reads.
    pub fn add_inputs(&self, plan: &mut PathPlan) {
        plan.read_opt(self.batch.as_ref())
            .read_opt(self.baseline_vortex.as_ref().and_then(|b| b.path()));
        self.shared.add_inputs(plan);
        for job in &self.jobs {
            plan.read(&job.file).read_opt(job.object.case.as_ref());
        }
    }

    /// Every job flown and compared (each also in the baseline vortex, when
    /// given), named apart; and the warnings for the user. `progress` hears
    /// of each finished ensemble member.
    pub fn fly(
        &self,
        progress: crate::sim::Progress<'_>,
    ) -> Result<(Vec<ReportItem>, Vec<String>), ReportJobError> {
        let mut models = vec![(self.shared.model.clone(), None)];
        if let Some(b) = &self.baseline_vortex {
            let mut m = self.shared.model.clone();
            m.vortex = b.clone();
            models[0].1 = Some(self.shared.model.vortex.stem());
            models.push((m, Some(b.stem())));
        }
        let mut items: Vec<ReportItem> = Vec::new();
        let mut item_jobs: Vec<&ReportJob> = Vec::new();
        let mut warnings = Vec::new();
        for job in &self.jobs {
            for (model, label) in &models {
                if !job.object.is_given() {
                    return Err(ReportJobError::Invalid(format!(
                        "{}: give the object: --case FILE, or --object with --diameter and --mass (or `case` in the batch file)",
                        job.file.display()
                    )));
                }
                let settings = FlightSettings {
                    object: job.object.clone(),
                    model: model.clone(),
                    ..self.shared.clone()
                };
                let mut item =
                    build_comparison(&stem(&job.file), &job.file, &settings, job.finals, progress)
                        .map_err(|source| ReportJobError::Experiment {
                            file: job.file.clone(),
                            source: Box::new(source),
                        })?;
                warnings.extend(unconverged_warning(&item).map(String::from));
                if let Some(n) = job.title.as_ref().or(job.name.as_ref()) {
                    item.name = n.clone();
                }
                if let Some(l) = label {
                    item.name = format!("{} [{l}]", item.name);
                }
                let mut extra = Vec::new();
                if let Some(c) = &job.object.case {
                    extra.push(format!("case file: {}", c.display()));
                }
                extra.push(format!("vortex file: {}", model.vortex));
                if let Some(b) = &self.batch {
                    extra.push(format!("batch file: {}", b.display()));
                }
                // Before the version line, which closes the inputs.
                let at = item.inputs.len().saturating_sub(1);
                item.inputs.splice(at..at, extra);
                items.push(item);
                item_jobs.push(job);
            }
        }
        // Tell repeated names apart by their files.
        for i in 0..items.len() {
            if items.iter().filter(|o| o.name == items[i].name).count() > 1 {
                items[i].name = format!("{} ({})", items[i].name, stem(&item_jobs[i].file));
            }
        }
        Ok((items, warnings))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn batch_paths_are_relative_to_the_batch_file() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("b.toml");
        std::fs::write(
            &path,
            "title = \"T\"\n[[experiment]]\nname = \"A\"\nfile = \"a.csv\"\ncase = \"sub/a.toml\"\n[[experiment]]\nfile = \"/abs/b.csv\"\n",
        )
        .expect("write");
        let (title, jobs) = jobs_from_batch(&path, &ObjectSettings::default()).expect("batch");
        assert_eq!(title.as_deref(), Some("T"));
        assert_eq!(jobs.len(), 2);
        assert_eq!(jobs[0].name.as_deref(), Some("A"));
        assert_eq!(jobs[0].file, dir.path().join("a.csv"));
        assert_eq!(jobs[0].object.case, Some(dir.path().join("sub/a.toml")));
        assert_eq!(jobs[1].file, PathBuf::from("/abs/b.csv"));
        assert_eq!(jobs[1].object.case, None);
    }

    #[test]
    fn batch_errors_name_the_file_line_and_column() {
        use crate::error::InputFault;
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("b.toml");
        std::fs::write(&path, "[[experiment]]\nfile = \"a.csv\"\ncolour = 1\n").expect("write");
        let e = jobs_from_batch(&path, &ObjectSettings::default()).expect_err("unknown key");
        let msg = e.to_string();
        assert!(
            msg.contains("b.toml:3:1") && msg.contains("colour"),
            "{msg}"
        );
        assert!(e.is_input_fault());
        std::fs::write(&path, "title = \"x\"\n").expect("write");
        let e = jobs_from_batch(&path, &ObjectSettings::default()).expect_err("no entries");
        assert!(e.to_string().contains("no [[experiment]]"));
    }
}
