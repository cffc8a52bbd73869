//! `debristrack calibrate`: the accuracy figures of each camera's grid.

use super::exit::Result;
use super::format::TableFormat as Format;
use debristrack::gridmap::read_grid_dots;
use debristrack::gridmap::{CalibrationReport, GridMapper, LensFit};
use debristrack::rig::read_rig_source;
use debristrack::rig::Rig;
use debristrack::track::job::load_grid;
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
///
/// The first two grids are cameras 1 and 2 of the rig (the study's rig
/// without --rig); each gets a lens model fitted to its dots, with its
/// centre from the rig: focal length f and principal point (cx, cy) in px,
/// radial k1, k2 and tangential p1, p2 distortion, the reprojection RMS in
/// px, and the model's residual at the dots in mm beside the local map's
/// leave-one-out figure. `track` uses the lens model outside the grid cells.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Example:\n  debristrack calibrate --grid samples/hanging/grid1.csv --grid samples/hanging/grid2.csv --rig built-in:rig"
)]
pub struct Args {
    /// A camera's grid-dot file (d_m,h_m,u_px,v_px); repeat per camera.
    #[arg(long, value_name = "G.csv", required = true)]
    pub grid: Vec<PathBuf>,
    /// The rig file, checked and summarised too; it places the cameras for
    /// the lens model (`built-in:rig` for the shipped one; default: the
    /// study's rig, built in).
    #[arg(long, value_name = "R.toml", value_parser = debristrack::io::parse_source)]
    pub rig: Option<debristrack::io::CalibrationSource>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Md)]
    pub format: Format,
}

const CSV_HEADER: &str = "camera,file,dots,cells,skipped_cells,spacing_m,loo_dots,local_loo_rms_mm,local_loo_max_mm,global_rms_mm,global_max_mm,f_px,cx_px,cy_px,k1,k2,p1,p2,lens_rms_px,lens_dot_rms_mm,lens_trusted";

/// The lens columns of the CSV (empty without a lens model).
fn lens_csv(l: Option<&LensFit>, trusted: bool) -> String {
    match l {
        Some(l) => {
            let m = &l.model;
            format!(
                "{:.3},{:.3},{:.3},{:.6},{:.6},{:.6},{:.6},{:.4},{:.4},{}",
                m.f_px, m.cx_px, m.cy_px, m.k1, m.k2, m.p1, m.p2, l.rms_px, l.dot_rms_mm, trusted
            )
        }
        None => ",,,,,,,,,".to_string(),
    }
}

/// The lens-model table.
fn lens_table(rows: &[(usize, PathBuf, CalibrationReport)], trusted: &[bool]) -> String {
    let mut s = String::from(
        "| camera | f (px) | cx (px) | cy (px) | k1 | k2 | p1 | p2 | reprojection RMS (px) | lens at dots RMS (mm) | local LOO RMS (mm) | trusted |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for ((i, _, r), t) in rows.iter().zip(trusted) {
        match &r.lens {
            Ok(l) => {
                let m = &l.model;
                let _ = writeln!(
                    s,
                    "| {i} | {:.2} | {:.2} | {:.2} | {:.5} | {:.5} | {:.5} | {:.5} | {:.4} | {:.4} | {:.3} | {} |",
                    m.f_px, m.cx_px, m.cy_px, m.k1, m.k2, m.p1, m.p2, l.rms_px, l.dot_rms_mm, r.loo_rms_mm,
                    if *t { "yes" } else { "no" }
                );
            }
            Err(e) => {
                let _ = writeln!(
                    s,
                    "| {i} | {e} | | | | | | | | | {:.3} | no |",
                    r.loo_rms_mm
                );
            }
        }
    }
    s
}

/// Load a grid; the first two get the lens model of their rig camera.
fn load(path: &std::path::Path, rig: &Rig, index: usize) -> Result<GridMapper> {
    match index {
        1 | 2 => Ok(load_grid(path, rig, index as u8)?),
        _ => Ok(GridMapper::build(&read_grid_dots(path)?)?),
    }
}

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
    let rig = a.rig.as_ref().map(read_rig_source).transpose()?;
    let lens_rig = rig.clone().unwrap_or_else(Rig::thesis);
    let mut rows = Vec::new();
    let mut trusted = Vec::new();
    for (i, path) in a.grid.iter().enumerate() {
        let g = load(path, &lens_rig, i + 1)?;
        trusted.push(g.lens_trusted());
        rows.push((i + 1, path.clone(), g.report()));
    }
    match a.format {
        Format::Csv => {
            outln!("{CSV_HEADER}")?;
            for ((i, p, r), t) in rows.iter().zip(&trusted) {
                outln!(
                    "{},{},{},{},{},{:.6},{},{:.4},{:.4},{:.4},{:.4},{}",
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
                    r.global_max_mm,
                    lens_csv(r.lens.as_ref().ok(), *t)
                )?;
            }
        }
        Format::Md => {
            out!("{}", md_table(&rows))?;
            outln!()?;
            outln!("Local LOO: each dot predicted by a homography of its 8 neighbours without it (twice the cell size, so an upper bound on the local map's error).")?;
            outln!("Global: one normalised-DLT homography fitted to all dots; its excess over the local figure is lens distortion.")?;
            outln!()?;
            out!("{}", lens_table(&rows, &trusted))?;
            outln!()?;
            outln!(
                "Lens model: pinhole at the rig's camera centre{} with radial (k1, k2) and tangential (p1, p2) distortion, fitted to the dots; it maps pixels outside the grid cells. It is not trusted when its residual at the dots exceeds {} times the local LOO figure (and {} mm).",
                if rig.is_some() { "" } else { " (the study's rig: no --rig given)" },
                debristrack::gridmap::UNTRUSTED_LENS_RATIO,
                debristrack::gridmap::LENS_TRUST_FLOOR_MM
            )?;
            for (i, _, r) in &rows {
                if r.skipped_cells > 0 {
                    outln!("camera {i}: {} folded or non-convex cells skipped (their pixels use the global map and are flagged outside_grid)", r.skipped_cells)?;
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
