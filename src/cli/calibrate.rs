//! `debristrack calibrate`: the accuracy figures of each camera's grid.

use super::exit::{usage, Result};
use super::format::TableFormat as Format;
use debristrack::gridmap::read_grid_dots;
use debristrack::gridmap::report_text::{calibration_csv, calibration_markdown, CameraReport};
use debristrack::gridmap::GridMapper;
use debristrack::rig::read_rig_source;
use debristrack::rig::Rig;
use debristrack::track::job::load_grid;
use debristrack::track::rig_check::{check_rig, ResectionCheck, Verdict};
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
    /// Refuse (exit 2) when a camera's grid puts the camera elsewhere than
    /// the rig file (or, without --rig, the study's rig) does: each of the
    /// first two grids' camera centres is estimated from its dots alone (a
    /// free-centre lens fit) and compared with the rig's; more than
    /// max(5 sigma, 20 mm) apart is a `warning: resection: ...` on stderr,
    /// which this flag makes an error.
    #[arg(long)]
    pub strict_rig: bool,
}

/// Load a grid; the first two get the lens model of their rig camera.
fn load(path: &std::path::Path, rig: &Rig, index: usize) -> Result<GridMapper> {
    match index {
        1 | 2 => Ok(load_grid(path, rig, index as u8)?),
        _ => Ok(GridMapper::build(&read_grid_dots(path)?)?),
    }
}

/// Run `calibrate`.
pub fn run(a: Args) -> Result<()> {
    let rig = a.rig.as_ref().map(read_rig_source).transpose()?;
    let lens_rig = rig.clone().unwrap_or_else(Rig::thesis);
    let mut rows = Vec::new();
    let mut grids = Vec::new();
    for (i, path) in a.grid.iter().enumerate() {
        let g = load(path, &lens_rig, i + 1)?;
        rows.push(CameraReport {
            camera: i + 1,
            path: path.clone(),
            lens_trusted: g.lens_trusted(),
            report: g.report(),
            resection_mm: None,
        });
        grids.push(g);
    }
    let checks = match &grids[..] {
        [g1, g2, ..] => check_rig(&lens_rig, [g1, g2]).to_vec(),
        _ => Vec::new(),
    };
    for (row, c) in rows.iter_mut().zip(&checks) {
        if !matches!(c.verdict(), Verdict::CannotTell(_)) {
            row.resection_mm = c.distance_and_limit_mm().map(|(d, l)| [d, l]);
        }
    }
    let warnings: Vec<String> = checks.iter().filter_map(ResectionCheck::warning).collect();
    if a.strict_rig && !warnings.is_empty() {
        return Err(usage(format!(
            "{} (refused by --strict-rig)",
            warnings.join("; ")
        )));
    }
    let mut text = match a.format {
        Format::Csv => calibration_csv(&rows),
        Format::Md => calibration_markdown(&rows, rig.as_ref().map(Rig::describe).as_deref()),
    };
    if a.format == Format::Md {
        for c in &checks {
            text.push_str(&format!("{}\n", c.describe()));
        }
    }
    out!("{text}")?;
    for w in warnings {
        errln!("calibrate: warning: {w}");
    }
    Ok(())
}
