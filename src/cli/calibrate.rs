//! `debristrack calibrate`: the accuracy figures of each camera's grid.

use super::format::TableFormat as Format;
use super::track::load_grid;
use anyhow::Result;
use debristrack::gridmap::CalibrationReport;
use debristrack::io::read_rig_source;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Report each camera's grid: dots, cells, and the residuals that measure it.
///
/// For every grid-dot file: the dot count, the complete cells, the spacing,
/// the leave-one-out residual of the local map (each dot predicted from its
/// neighbours without it, in mm on the grid; an upper bound, since it skips a
/// whole cell width), and the residual of one global homography over all
/// dots. A global residual far above the local one is lens distortion that
/// the local map removes.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Example:\n  debristrack calibrate --grid samples/hanging/grid1.csv --grid samples/hanging/grid2.csv --rig built-in:rig"
)]
pub struct Args {
    /// A camera's grid-dot file (d_m,h_m,u_px,v_px); repeat per camera.
    #[arg(long, value_name = "G.csv", required = true)]
    pub grid: Vec<PathBuf>,
    /// The rig file, checked and summarised too (`built-in:rig` for the
    /// shipped one; default: none).
    #[arg(long, value_name = "R.toml", value_parser = debristrack::io::parse_source)]
    pub rig: Option<debristrack::io::CalibrationSource>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Md)]
    pub format: Format,
}

const CSV_HEADER: &str = "camera,file,dots,cells,skipped_cells,spacing_m,loo_dots,local_loo_rms_mm,local_loo_max_mm,global_rms_mm,global_max_mm";

fn md_table(rows: &[(usize, PathBuf, CalibrationReport)]) -> String {
    let mut s = String::from(
        "| camera | file | dots | cells | spacing (m) | local LOO RMS (mm) | local LOO max (mm) | global RMS (mm) | global max (mm) |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    for (i, p, r) in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {:.4} | {:.3} | {:.3} | {:.3} | {:.3} |",
            i,
            p.display(),
            r.dot_count,
            r.cell_count,
            r.spacing_m,
            r.loo_rms_mm,
            r.loo_max_mm,
            r.global_rms_mm,
            r.global_max_mm
        );
    }
    s
}

/// Run `calibrate`.
pub fn run(a: Args) -> Result<()> {
    let mut rows = Vec::new();
    for (i, path) in a.grid.iter().enumerate() {
        let r = load_grid(path)?.report();
        rows.push((i + 1, path.clone(), r));
    }
    let rig = a.rig.as_ref().map(read_rig_source).transpose()?;
    match a.format {
        Format::Csv => {
            outln!("{CSV_HEADER}")?;
            for (i, p, r) in &rows {
                outln!(
                    "{},{},{},{},{},{:.6},{},{:.4},{:.4},{:.4},{:.4}",
                    i,
                    p.display(),
                    r.dot_count,
                    r.cell_count,
                    r.skipped_cells,
                    r.spacing_m,
                    r.loo_count,
                    r.loo_rms_mm,
                    r.loo_max_mm,
                    r.global_rms_mm,
                    r.global_max_mm
                )?;
            }
        }
        Format::Md => {
            out!("{}", md_table(&rows))?;
            outln!()?;
            outln!("Local LOO: each dot predicted by a homography of its 8 neighbours without it (twice the cell size, so an upper bound on the local map's error).")?;
            outln!("Global: one normalised-DLT homography fitted to all dots; its excess over the local figure is lens distortion.")?;
            for (i, _, r) in &rows {
                if r.skipped_cells > 0 {
                    outln!("camera {i}: {} folded or non-convex cells skipped (their pixels use the global map and are flagged extrapolated)", r.skipped_cells)?;
                }
                if r.loo_count < r.dot_count {
                    outln!("camera {i}: {} of {} dots had enough neighbours for the leave-one-out figure", r.loo_count, r.dot_count)?;
                }
            }
            if let Some(rig) = rig {
                outln!(
                    "rig: {} Hz, baseline d = {} m, grid distance l = {} m, camera 1 at {:?} m (vortex frame), camera 1 {:?} m and camera 2 {:?} m (rig frame){}",
                    rig.frame_rate_hz,
                    rig.baseline_m,
                    rig.grid_distance_m,
                    rig.camera1_in_vortex_m,
                    rig.camera1_rig_m,
                    rig.camera2_rig_m,
                    if rig.is_canonical() { ", canonical" } else { ", general (midpoint triangulation only)" }
                )?;
            }
        }
    }
    Ok(())
}
