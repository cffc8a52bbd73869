//! `debristrack calibration list|export`: the calibration files shipped
//! inside the binary ([`debristrack::io::builtin`]), named and written out
//! for editing. No thesis equation.

use super::exit::usage;
use super::exit::Result;
use clap::Subcommand;
use debristrack::io::builtin::{BuiltinFile, BUILTIN_FILES};
use debristrack::io::{create_dirs, Output, OutputDir, OutputKind, PathPlan};
use std::path::PathBuf;

/// List or write out the calibration files built into the binary.
///
/// The rig, the vortices and the cylinder coefficients ship inside the
/// binary; commands use them when no file is given, and a flag names one as
/// `built-in:NAME` (e.g. --vortex built-in:vortex-vane5).
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  debristrack calibration list\n  debristrack calibration export my-calibration\n  debristrack simulate --case test1.toml --vortex my-calibration/vortex-vane5-fitted.toml"
)]
pub struct Args {
    #[command(subcommand)]
    pub action: Action,
}

/// What to do with the built-in files.
#[derive(Debug, Subcommand)]
pub enum Action {
    /// Name every built-in file: its name, what it is, and its path in the
    /// repository.
    List,
    /// Write every built-in file into DIR, byte for byte, at its path below
    /// the repository's `calibration/` folder (e.g. DIR/fitted/...).
    #[command(after_help = "Example:\n  debristrack calibration export my-calibration")]
    Export(ExportArgs),
}

/// `calibration export`.
#[derive(Debug, clap::Args)]
pub struct ExportArgs {
    /// Folder to write into: new, empty, or written earlier by debristrack.
    pub dir: PathBuf,
    /// Replace files of the same names left by an earlier export (default:
    /// refuse).
    #[arg(long)]
    pub force: bool,
}

/// Run `calibration`.
pub fn run(a: Args) -> Result<()> {
    match a.action {
        Action::List => list_builtins(),
        Action::Export(e) => export_builtins(&e),
    }
}

/// Print one line per built-in file.
fn list_builtins() -> Result<()> {
    for line in debristrack::io::builtin::describe_builtins() {
        outln!("{line}")?;
    }
    Ok(())
}

/// Write every built-in file into the folder.
fn export_builtins(a: &ExportArgs) -> Result<()> {
    let target = |f: &BuiltinFile| a.dir.join(f.export_path());
    let mut plan = PathPlan::new();
    plan.write_dir(&a.dir);
    for f in BUILTIN_FILES {
        plan.write(Some(target(f)));
    }
    plan.check()?;
    if !a.force {
        if let Some(f) = BUILTIN_FILES.iter().find(|f| target(f).exists()) {
            return Err(usage(format!(
                "{}: exists; pass --force to replace it",
                target(f).display()
            )));
        }
    }
    let guard = OutputDir::open(&a.dir, OutputKind::Calibration)?;
    for f in BUILTIN_FILES {
        let path = target(f);
        if let Some(parent) = path.parent() {
            create_dirs(parent)?;
        }
        let mut o = Output::create(Some(&path))?;
        o.writer().write_all(f.text.as_bytes())?;
        o.finish()?;
    }
    guard.commit()?;
    outln!(
        "wrote {} built-in calibration files into {}",
        BUILTIN_FILES.len(),
        a.dir.display()
    )?;
    Ok(())
}
