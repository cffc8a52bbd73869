//! The calibration files shipped inside the binary (`include_str!` of each
//! file under `calibration/`), and [`CalibrationSource`]: a built-in file or
//! a file on disk, the one type every calibration reader accepts, so the
//! binary works from any folder.
//!
//! A flag names a built-in file as `built-in:NAME` (`built-in:vortex-vane5`)
//! and a built-in folder of vortex files as `built-in:calibration` or
//! `built-in:calibration/fitted` ([`builtin_vortex_set`]). Run headers print
//! a source as `built-in: NAME` or as the file's path ([`CalibrationSource`]'s
//! `Display`). No thesis equation; what each file means is its reader's.
//! Left to callers: writing the files out (`calibration export`).

use std::fmt;
use std::path::{Path, PathBuf};

/// The prefix that names a built-in file or folder on the command line.
pub const BUILTIN_PREFIX: &str = "built-in:";

/// One file shipped inside the binary.
#[derive(Debug, PartialEq, Eq)]
pub struct BuiltinFile {
    /// Its name (`vortex-vane5-fitted`): the file name without extension.
    pub name: &'static str,
    /// Its path in the repository, relative to the checkout
    /// (`calibration/vortex-vane5-fitted.toml`); `calibration export`
    /// writes it at this path below its folder, without `calibration/`.
    pub shipped_path: &'static str,
    /// What it is, for `calibration list`.
    pub what: &'static str,
    /// Its exact contents.
    pub text: &'static str,
}

impl BuiltinFile {
    /// The folder of its shipped path (`calibration`, `calibration/fitted`).
    pub fn folder(&self) -> &'static str {
        self.shipped_path
            .rsplit_once('/')
            .map_or("", |(folder, _)| folder)
    }

    /// Its path below the `calibration` folder (`fitted/vortex-vane1-fitted.toml`).
    pub fn export_path(&self) -> &'static str {
        self.shipped_path
            .strip_prefix("calibration/")
            .unwrap_or(self.shipped_path)
    }

    /// The name it is given in errors and headers (`built-in: NAME`).
    pub fn label(&self) -> String {
        format!("built-in: {}", self.name)
    }
}

/// A [`BuiltinFile`] whose text is the shipped file itself: the path is
/// written once, for both the listing and `include_str!`.
macro_rules! shipped {
    ($name:literal, $path:literal, $what:literal) => {
        BuiltinFile {
            name: $name,
            shipped_path: $path,
            what: $what,
            text: include_str!(concat!("../../", $path)),
        }
    };
}

/// The shipped 3:1 cylinder coefficient model
/// (`calibration/cylinder-3to1-coefficients.csv`), which the aerodynamics
/// read as their default table.
pub const CYLINDER_COEFFICIENTS_TEXT: &str =
    include_str!("../../calibration/cylinder-3to1-coefficients.csv");

/// Every shipped calibration file, in `calibration list` order.
pub const BUILTIN_FILES: &[BuiltinFile] = &[
    shipped!(
        "rig",
        "calibration/rig.toml",
        "the study's stereo rig (section 2.1.2)"
    ),
    shipped!(
        "vortex-vane5-fitted",
        "calibration/vortex-vane5-fitted.toml",
        "Vane-5 vortex fitted to Tests 1 and 2 (default of the flight commands)"
    ),
    shipped!(
        "vortex-vane5",
        "calibration/vortex-vane5.toml",
        "Vane-5 vortex as printed (Eq. 3.1-3.4, 3.18)"
    ),
    shipped!(
        "vortex-vane1",
        "calibration/vortex-vane1.toml",
        "Vane-1 low-swirl vortex as printed (hanging tables)"
    ),
    shipped!(
        "vortex-vane3",
        "calibration/vortex-vane3.toml",
        "Vane-3 low-swirl vortex as printed (hanging tables)"
    ),
    shipped!(
        "vortex-vane1-fitted",
        "calibration/fitted/vortex-vane1-fitted.toml",
        "Vane-1 vortex fitted to Tables 3.2 and 3.3"
    ),
    shipped!(
        "vortex-vane3-fitted",
        "calibration/fitted/vortex-vane3-fitted.toml",
        "Vane-3 vortex fitted to Tables 3.2 and 3.3"
    ),
    BuiltinFile {
        name: "cylinder-3to1-coefficients",
        shipped_path: "calibration/cylinder-3to1-coefficients.csv",
        what: "3:1 cylinder force and moment coefficients (default of --coefficients)",
        text: CYLINDER_COEFFICIENTS_TEXT,
    },
];

/// One line per built-in file, as `calibration list` prints them: the name
/// to give (`built-in:NAME`), what it is, and the shipped file it was made
/// from.
pub fn describe_builtins() -> Vec<String> {
    let width = BUILTIN_FILES
        .iter()
        .map(|f| f.name.len())
        .max()
        .unwrap_or(0);
    BUILTIN_FILES
        .iter()
        .map(|f| {
            format!(
                "built-in:{:<width$}  {}  ({})",
                f.name, f.what, f.shipped_path
            )
        })
        .collect()
}

/// The built-in file called `name`.
pub fn find_builtin(name: &str) -> Option<&'static BuiltinFile> {
    BUILTIN_FILES.iter().find(|f| f.name == name)
}

/// The built-in file named `name` (with or without the `built-in:` prefix),
/// which must exist: a shipped name used in code, such as a command's
/// default (a test checks every one; a name that is not shipped reads as
/// a path, so it fails as a missing file, never as a panic).
pub fn builtin(name: &'static str) -> CalibrationSource {
    let name = name.strip_prefix(BUILTIN_PREFIX).unwrap_or(name);
    match find_builtin(name) {
        Some(f) => CalibrationSource::Builtin(f),
        None => CalibrationSource::File(PathBuf::from(name)),
    }
}

/// The built-in vortex files of a folder named `built-in:FOLDER`
/// (`built-in:calibration`: the as-printed `vortex-*.toml`;
/// `built-in:calibration/fitted`), or `None` when `dir` names no built-in
/// folder. Only the files directly in the folder, like a folder on disk.
pub fn builtin_vortex_set(dir: &Path) -> Option<Vec<&'static BuiltinFile>> {
    let folder = dir.to_str()?.strip_prefix(BUILTIN_PREFIX)?;
    let files: Vec<_> = BUILTIN_FILES
        .iter()
        .filter(|f| f.folder() == folder && f.name.starts_with("vortex-"))
        .collect();
    Some(files)
}

/// Where a calibration file comes from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum CalibrationSource {
    /// Shipped inside the binary.
    Builtin(&'static BuiltinFile),
    /// A file on disk.
    File(PathBuf),
}

impl CalibrationSource {
    /// The file on disk, if any (what a [`super::PathPlan`] protects).
    pub fn path(&self) -> Option<&Path> {
        match self {
            CalibrationSource::Builtin(_) => None,
            CalibrationSource::File(p) => Some(p),
        }
    }

    /// Its short name: the built-in name, or the file's stem.
    pub fn stem(&self) -> String {
        match self {
            CalibrationSource::Builtin(f) => f.name.to_string(),
            CalibrationSource::File(p) => p.file_stem().map_or_else(
                || p.display().to_string(),
                |s| s.to_string_lossy().into_owned(),
            ),
        }
    }

    /// The path that names this source in errors (`built-in:NAME` for a
    /// built-in file).
    pub fn path_for_errors(&self) -> PathBuf {
        match self {
            CalibrationSource::Builtin(f) => PathBuf::from(format!("{BUILTIN_PREFIX}{}", f.name)),
            CalibrationSource::File(p) => p.clone(),
        }
    }
}

impl fmt::Display for CalibrationSource {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CalibrationSource::Builtin(b) => write!(f, "{}", b.label()),
            CalibrationSource::File(p) => write!(f, "{}", p.display()),
        }
    }
}

/// Parse a flag value: `built-in:NAME` names a shipped file (an unknown
/// name is an error listing them), anything else is a path.
pub fn parse_source(text: &str) -> Result<CalibrationSource, String> {
    match text.strip_prefix(BUILTIN_PREFIX) {
        Some(name) => find_builtin(name.trim())
            .map(CalibrationSource::Builtin)
            .ok_or_else(|| {
                let names: Vec<&str> = BUILTIN_FILES.iter().map(|f| f.name).collect();
                format!(
                    "no built-in file {name:?}; the built-in files are {} (debristrack calibration list)",
                    names.join(", ")
                )
            }),
        None => Ok(CalibrationSource::File(PathBuf::from(text))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_parse_back() {
        for f in BUILTIN_FILES {
            assert_eq!(BUILTIN_FILES.iter().filter(|g| g.name == f.name).count(), 1);
            let s = parse_source(&format!("built-in:{}", f.name)).unwrap();
            assert_eq!(s, CalibrationSource::Builtin(f));
            assert_eq!(s.to_string(), format!("built-in: {}", f.name));
            assert!(s.path().is_none());
            assert!(f.shipped_path.contains(f.name));
        }
        assert_eq!(
            parse_source("a/b.toml").unwrap().path(),
            Some(Path::new("a/b.toml"))
        );
        let e = parse_source("built-in:nope").unwrap_err();
        assert!(e.contains("vortex-vane5-fitted"), "{e}");
    }

    #[test]
    fn vortex_sets_hold_their_folders_vortices() {
        let names = |d: &str| -> Vec<&str> {
            builtin_vortex_set(Path::new(d))
                .unwrap()
                .iter()
                .map(|f| f.name)
                .collect()
        };
        assert_eq!(
            names("built-in:calibration"),
            [
                "vortex-vane5-fitted",
                "vortex-vane5",
                "vortex-vane1",
                "vortex-vane3"
            ]
        );
        assert_eq!(
            names("built-in:calibration/fitted"),
            ["vortex-vane1-fitted", "vortex-vane3-fitted"]
        );
        assert!(builtin_vortex_set(Path::new("calibration")).is_none());
        assert_eq!(
            find_builtin("vortex-vane1-fitted").unwrap().export_path(),
            "fitted/vortex-vane1-fitted.toml"
        );
    }
}
