//! Writing a synthetic scene as the files of docs/design.md §3 plus `truth.csv` and a
//! `scene.toml` that records how it was made and how to track it.

use super::{Scene, SceneSpec};
use crate::gridmap::write_grid_dots;
use crate::io::csv_write::{write_rows, Fixed};
use crate::io::{Output, OutputError};
use crate::pixel_log::write_pixel_log;
use serde::Serialize;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// A scene that could not be written.
#[derive(Debug, Error)]
pub enum SceneWriteError {
    /// A file or folder could not be prepared or committed.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A write failed.
    #[error("writing {path}")]
    Write {
        /// File.
        path: PathBuf,
        /// Cause.
        source: std::io::Error,
    },
}

impl crate::error::InputFault for SceneWriteError {
    fn is_input_fault(&self) -> bool {
        matches!(self, crate::synth::write::SceneWriteError::Output(e) if e.is_usage())
    }
}

/// The columns of `truth.csv`.
pub const TRUTH_COLUMNS: [&str; 5] = ["time_s", "frame", "x_m", "y_m", "z_m"];

/// One row of `truth.csv` as written.
#[derive(Serialize)]
struct TruthOut {
    time_s: Fixed<6>,
    frame: i64,
    x_m: Fixed<9>,
    y_m: Fixed<9>,
    z_m: Fixed<9>,
}

/// The names of the files a scene folder holds.
pub const SCENE_FILES: [&str; 7] = [
    "rig.toml",
    "grid1.csv",
    "grid2.csv",
    "log1.csv",
    "log2.csv",
    "truth.csv",
    "scene.toml",
];

fn write_file(
    dir: &Path,
    name: &str,
    body: impl FnOnce(&mut Output) -> std::io::Result<()>,
) -> Result<(), SceneWriteError> {
    let path = dir.join(name);
    let mut out = Output::create(Some(&path))?;
    body(&mut out).map_err(|source| SceneWriteError::Write {
        path: path.clone(),
        source,
    })?;
    out.finish()?;
    Ok(())
}

/// The `track` command line that reconstructs the scene in `dir`.
pub fn track_command(dir: &Path, spec: &SceneSpec) -> String {
    let f = |n: &str| dir.join(n).display().to_string();
    format!(
        "debristrack track --rig {} --grid1 {} --grid2 {} --log1 {} --log2 {} --sync1 {} --sync2 {}",
        f("rig.toml"),
        f("grid1.csv"),
        f("grid2.csv"),
        f("log1.csv"),
        f("log2.csv"),
        spec.sync1,
        spec.sync2
    )
}

/// The `scene.toml` lines of a camera-2 offset (none when genlocked, so
/// genlocked scenes are written as before).
fn offset_toml(spec: &SceneSpec) -> String {
    if spec.camera2_offset_frames == 0.0 {
        return String::new();
    }
    format!(
        "# Camera 2 exposes camera2_offset_frames early: its true fractional sync is\n\
         # sync2_true (add --sync2 sync2_true, or --refine-sync, to the command above).\n\
         camera2_offset_frames = {}\nsync2_true = {}\n",
        spec.camera2_offset_frames,
        super::true_sync2(spec)
    )
}

fn scene_toml(dir: &Path, spec: &SceneSpec, scene: &Scene) -> String {
    format!(
        "# Synthetic stereo scene made by debristrack {version}.\n\
         # Reconstruct it with:\n#   {cmd}\n\
         path = \"{path}\"\n\
         sync1 = {s1}\nsync2 = {s2}\n\
         seed = {seed}\n\
         noise_px = {noise}\ngrid_noise_px = {gnoise}\ndropout = {drop}\n\
         focal_px = {f}\nimage_px = [{w}, {h}]\n\
         k1 = {k1}\nk2 = {k2}\n\
         grid_spacing_m = {gs}\ngrid_bottom_m = {gb}\n\
         aim_vortex_m = [{a0}, {a1}, {a2}]\n\
         grid_dots = [{g1}, {g2}]\n\
         detections = [{l1}, {l2}]\n\
         frames = {n}\n{offset}",
        version = env!("CARGO_PKG_VERSION"),
        cmd = track_command(dir, spec),
        path = spec.path.name(),
        s1 = spec.sync1,
        s2 = spec.sync2,
        seed = spec.seed,
        noise = spec.noise_px,
        gnoise = spec.grid_noise_px,
        gb = spec.grid_bottom_m,
        drop = spec.dropout,
        f = spec.f_px,
        w = spec.width_px,
        h = spec.height_px,
        k1 = spec.k1,
        k2 = spec.k2,
        gs = spec.grid_spacing_m,
        a0 = spec.aim_vortex_m[0],
        a1 = spec.aim_vortex_m[1],
        a2 = spec.aim_vortex_m[2],
        g1 = scene.grids[0].len(),
        g2 = scene.grids[1].len(),
        l1 = scene.logs[0].len(),
        l2 = scene.logs[1].len(),
        n = scene.truth.len(),
        offset = offset_toml(spec),
    )
}

/// Write every file of the scene into `dir` (created if needed).
pub fn write_scene(dir: &Path, spec: &SceneSpec, scene: &Scene) -> Result<(), SceneWriteError> {
    crate::io::create_dirs(dir)?;
    write_file(dir, "rig.toml", |o| {
        o.writer().write_all(spec.rig.to_toml_string().as_bytes())
    })?;
    write_file(dir, "grid1.csv", |o| write_grid_dots(o, &scene.grids[0]))?;
    write_file(dir, "grid2.csv", |o| write_grid_dots(o, &scene.grids[1]))?;
    write_file(dir, "log1.csv", |o| write_pixel_log(o, &scene.logs[0]))?;
    write_file(dir, "log2.csv", |o| write_pixel_log(o, &scene.logs[1]))?;
    write_file(dir, "truth.csv", |o| {
        let rows = scene.truth.iter().map(|t| {
            let [x, y, z]: [f64; 3] = t.position_m.into();
            TruthOut {
                time_s: Fixed(t.time_s),
                frame: t.frame,
                x_m: Fixed(x),
                y_m: Fixed(y),
                z_m: Fixed(z),
            }
        });
        write_rows(o.writer(), &TRUTH_COLUMNS, rows)
    })?;
    write_file(dir, "scene.toml", |o| {
        o.writer()
            .write_all(scene_toml(dir, spec, scene).as_bytes())
    })?;
    Ok(())
}
