//! Self-contained reports of experiment-against-simulation comparisons
//! (docs/design.md §8, §11).
//!
//! [`write_report`] turns one or more finished comparisons
//! ([`crate::compare::CompareRun`]) into a folder:
//!
//! | file | what |
//! |---|---|
//! | `index.html` | one self-contained page: inputs and model choices, the study-style comparison table with final rows and summary figures, and four inline SVG plots (radial location and height against time, a plan view with the core radius, a 3D view); no network, no external file |
//! | `report.md` | the same tables as Markdown |
//! | `summary.csv` | one row per experiment (the results table across a batch) |
//! | `SLUG/comparison.csv` | the comparison table (rows of the radial-location plot's experiment and simulation at the experimental times) |
//! | `SLUG/simulation.csv` | the simulated path behind every plot's simulation line |
//! | `SLUG/experiment.csv` | the experimental points behind every plot |
//! | `SLUG/band.csv` | the ensemble's quantile bands (with an ensemble) |
//!
//! `SLUG` is the experiment's name made file-safe. The folder is written
//! under a temporary name beside the target and renamed into place, so a
//! failed run (or a signal) leaves nothing half-written. The folder gets a
//! manifest (`.debristrack-manifest`, see [`crate::io::manifest`]) of kind
//! `report` listing what it wrote. An existing report is replaced only when
//! asked (`force`), and only if its manifest says it is a report (or it is
//! empty): a folder debristrack did not write, or that another command
//! wrote (a calibration export, a synth scene, a process folder), is never
//! replaced. Files in an earlier report that its manifest does not list
//! (the user's notes) are moved into the new one, and its folders that hold
//! no listed file (the user's own, empty or not) are kept. The swap is one
//! change for [`crate::io::cleanup`]: a signal comes before it or after it.

mod csv;
mod html;
pub mod job;
mod markdown;
mod plots;
pub mod summary;
#[cfg(test)]
mod tests;

use crate::io::cleanup::{change_files, Removal};
use crate::io::manifest::{write_manifest, Manifest, OutputKind, MANIFEST_FILE};
use crate::io::output_dir::{list_dirs, list_files};
use std::path::{Path, PathBuf};
use thiserror::Error;

pub use markdown::{markdown_report, summary_table};

/// One experiment of a report: what [`crate::compare::run_comparison`]
/// produced (name, experiment, start, simulated path, comparison, optional
/// ensemble band, core radius, input and model lines).
pub type ReportItem = crate::compare::CompareRun;

/// The page, the Markdown and the summary, relative to the report folder.
pub const INDEX_FILE: &str = "index.html";
/// The Markdown report.
pub const MARKDOWN_FILE: &str = "report.md";
/// The across-experiments summary CSV.
pub const SUMMARY_FILE: &str = "summary.csv";

/// Longest data-folder name made from an experiment's name.
pub const SLUG_MAX_LEN: usize = 40;

/// What a report run wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReportFiles {
    /// The report folder.
    pub dir: PathBuf,
    /// Every file written, relative to `dir`, in writing order.
    pub files: Vec<PathBuf>,
}

impl ReportFiles {
    /// The page's full path.
    pub fn index(&self) -> PathBuf {
        self.dir.join(INDEX_FILE)
    }
}

/// Why a report could not be written.
#[derive(Debug, Error)]
pub enum ReportError {
    /// The output path is an existing file, not a folder.
    #[error("{path}: exists and is not a folder (a file or a link); choose another --out")]
    OutputIsFile {
        /// The path.
        path: PathBuf,
    },
    /// The output folder exists and replacing was not asked for.
    #[error("{path}: exists; pass --force to replace it")]
    Exists {
        /// The folder.
        path: PathBuf,
    },
    /// The output folder exists, is not empty and holds no report manifest.
    #[error("{path}: exists, is not empty and has no {MANIFEST_FILE}, so debristrack did not write it; refusing to replace it, even with --force")]
    NotAReport {
        /// The folder.
        path: PathBuf,
    },
    /// The output folder holds what another command wrote.
    #[error("{path}: is {what} (its {MANIFEST_FILE} says so), not a report; refusing to replace it, even with --force")]
    OtherKind {
        /// The folder.
        path: PathBuf,
        /// What wrote it.
        what: String,
    },
    /// The output folder's parent does not exist.
    #[error("{path}: its parent folder {parent} does not exist; create it first or choose another --out")]
    NoParent {
        /// The folder.
        path: PathBuf,
        /// The missing parent.
        parent: PathBuf,
    },
    /// Nothing to report.
    #[error("a report needs at least one experiment")]
    NoItems,
    /// The manifest could not be written.
    #[error(transparent)]
    Output(#[from] crate::io::OutputError),
    /// Reading or writing failed.
    #[error("{path}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The failure.
        source: std::io::Error,
    },
    /// A plot could not be drawn.
    #[error("plot {what}: {message}")]
    Plot {
        /// Which plot.
        what: String,
        /// What went wrong.
        message: String,
    },
}

impl ReportError {
    /// Whether the fault is in the request (a usage error, exit code 2).
    pub fn is_usage(&self) -> bool {
        matches!(
            self,
            ReportError::OutputIsFile { .. }
                | ReportError::Exists { .. }
                | ReportError::NotAReport { .. }
                | ReportError::OtherKind { .. }
                | ReportError::NoParent { .. }
                | ReportError::NoItems
        ) || matches!(self, ReportError::Output(e) if e.is_usage())
    }
}

impl crate::error::InputFault for ReportError {
    fn is_input_fault(&self) -> bool {
        self.is_usage()
    }
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> ReportError + '_ {
    move |source| ReportError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// The folder a report folder is made in.
fn parent_of(dir: &Path) -> PathBuf {
    match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Check that `dir` may be written: its parent exists; it is not a file;
/// absent, or (with `force`) an earlier report or an empty folder. Call it
/// before the expensive work; [`write_report`] checks again.
pub fn check_output_dir(dir: &Path, force: bool) -> Result<(), ReportError> {
    let meta = match std::fs::symlink_metadata(dir) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            let parent = parent_of(dir);
            if !parent.is_dir() {
                return Err(ReportError::NoParent {
                    path: dir.to_path_buf(),
                    parent,
                });
            }
            return Ok(());
        }
        Err(e) => return Err(io_err(dir)(e)),
    };
    if !meta.is_dir() {
        return Err(ReportError::OutputIsFile {
            path: dir.to_path_buf(),
        });
    }
    if !force {
        return Err(ReportError::Exists {
            path: dir.to_path_buf(),
        });
    }
    let empty = std::fs::read_dir(dir)
        .map_err(io_err(dir))?
        .next()
        .is_none();
    match Manifest::read(dir) {
        None if !empty => Err(ReportError::NotAReport {
            path: dir.to_path_buf(),
        }),
        Some(m) if !m.is_kind(OutputKind::Report) => Err(ReportError::OtherKind {
            path: dir.to_path_buf(),
            what: m.describe(),
        }),
        _ => Ok(()),
    }
}

/// Move what the user keeps in an earlier report folder `old` into the new
/// report `dir`: the files its manifest does not list (unless the new report
/// has a file of that name), and the folders that hold no listed file.
fn keep_user_entries(old: &Path, dir: &Path) {
    let listed = Manifest::read(old).map(|m| m.files).unwrap_or_default();
    for rel in list_dirs(old).unwrap_or_default() {
        if !listed.iter().any(|f| f.starts_with(&rel)) {
            let _ = std::fs::create_dir_all(dir.join(rel));
        }
    }
    let Ok(files) = list_files(old) else {
        return;
    };
    for rel in files.keys().filter(|f| !listed.contains(f)) {
        let to = dir.join(rel);
        if to.exists() {
            continue;
        }
        if let Some(p) = to.parent() {
            let _ = std::fs::create_dir_all(p);
        }
        let _ = std::fs::rename(old.join(rel), &to);
    }
}

/// A file-safe, lower-case name: letters and digits, other runs become `-`.
/// "Test 1: 25.4 mm sphere, ..." names its experiment before the colon; a
/// trailing `[label]` (the model it was flown in) is kept, so the same
/// experiment in two vortices gets two telling folders.
pub fn slug(name: &str) -> String {
    let label = name
        .trim_end()
        .strip_suffix(']')
        .and_then(|n| n.rsplit_once('['))
        .map(|(_, l)| l);
    let head = match name.split_once(':') {
        Some((head, _)) if head.chars().any(|c| c.is_ascii_alphanumeric()) => head,
        _ => name,
    };
    let name = match label {
        Some(l) if !head.contains('[') => format!("{head} {l}"),
        _ => head.to_string(),
    };
    let mut s = String::new();
    for c in name.chars() {
        if c.is_ascii_alphanumeric() {
            s.push(c.to_ascii_lowercase());
        } else if !s.ends_with('-') && !s.is_empty() {
            s.push('-');
        }
        if s.len() >= SLUG_MAX_LEN {
            break;
        }
    }
    let s = s.trim_end_matches('-').to_string();
    if s.is_empty() {
        "experiment".into()
    } else {
        s
    }
}

/// Distinct slugs for the items, in order (`-2`, `-3`... on repeats).
fn slugs(items: &[ReportItem]) -> Vec<String> {
    let mut out: Vec<String> = Vec::with_capacity(items.len());
    for it in items {
        let base = slug(&it.name);
        let mut s = base.clone();
        let mut k = 2;
        while out.contains(&s) {
            s = format!("{base}-{k}");
            k += 1;
        }
        out.push(s);
    }
    out
}

/// Everything of one report, rendered in memory before anything is written.
struct Rendered {
    files: Vec<(PathBuf, String)>,
}

fn render(title: &str, items: &[ReportItem]) -> Result<Rendered, ReportError> {
    let slugs = slugs(items);
    let mut files = Vec::new();
    let mut figures = Vec::with_capacity(items.len());
    for (item, slug) in items.iter().zip(&slugs) {
        let dir = PathBuf::from(slug);
        for (name, text) in csv::item_csvs(item) {
            files.push((dir.join(name), text));
        }
        figures.push(plots::render_all(item, slug)?);
    }
    files.push((PathBuf::from(SUMMARY_FILE), csv::summary_csv(items)));
    files.push((
        PathBuf::from(MARKDOWN_FILE),
        markdown::markdown_report(title, items, &slugs),
    ));
    files.push((
        PathBuf::from(INDEX_FILE),
        html::page(title, items, &slugs, &figures),
    ));
    Ok(Rendered { files })
}

/// Write the report of `items` under `title` into the folder `dir`
/// (replacing an earlier report there only with `force`).
pub fn write_report(
    dir: &Path,
    title: &str,
    items: &[ReportItem],
    force: bool,
) -> Result<ReportFiles, ReportError> {
    if items.is_empty() {
        return Err(ReportError::NoItems);
    }
    check_output_dir(dir, force)?;
    let rendered = render(title, items)?;
    let parent = parent_of(dir);
    let (tmp, registered) = change_files(|c| {
        let tmp = tempfile::Builder::new()
            .prefix(".debristrack-report-")
            .suffix(".part")
            .tempdir_in(&parent)?;
        let r = c.record_temp(tmp.path(), Removal::Tree);
        Ok((tmp, r))
    })
    .map_err(io_err(&parent))?;
    let mut written = Vec::with_capacity(rendered.files.len());
    for (rel, text) in &rendered.files {
        let path = tmp.path().join(rel);
        if let Some(p) = path.parent() {
            std::fs::create_dir_all(p).map_err(io_err(p))?;
        }
        std::fs::write(&path, text).map_err(io_err(&path))?;
        written.push(rel.clone());
    }
    write_manifest(tmp.path(), OutputKind::Report, &written)?;
    change_files(|c| swap_into_place(tmp.path(), dir, &parent, c)).map_err(io_err(dir))?;
    let _moved = tmp.keep(); // now `dir`: nothing to remove
    drop(registered);
    Ok(ReportFiles {
        dir: dir.to_path_buf(),
        files: written,
    })
}

/// Put the finished report `new` in place at `dir`: move an earlier report
/// aside, move the new one in, keep the user's entries, drop the old one. At
/// every moment `dir` is the old report or the new, and a signal comes
/// before or after the whole swap.
fn swap_into_place(
    new: &Path,
    dir: &Path,
    parent: &Path,
    c: &mut crate::io::cleanup::Changes<'_>,
) -> std::io::Result<()> {
    if !dir.exists() {
        c.record_output(dir, Removal::Tree);
        return std::fs::rename(new, dir);
    }
    let aside = tempfile::Builder::new()
        .prefix(".debristrack-old-report-")
        .tempdir_in(parent)?;
    let old = aside.path().join("old");
    std::fs::rename(dir, &old)?;
    if let Err(e) = std::fs::rename(new, dir) {
        // Put the old report back; the new one is dropped with `new`.
        let _ = std::fs::rename(&old, dir);
        return Err(e);
    }
    keep_user_entries(&old, dir);
    Ok(()) // `aside` drops the earlier report
}
