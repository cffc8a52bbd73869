//! `debristrack detect-grid`: a camera's grid dots found in its grid picture.

use super::exit::usage;
use super::exit::{Context, Result};
use debristrack::detect::dots::{detect_grid, draw_overlay, GridDetectOptions};
use debristrack::detect::forms::{parse_anchor, read_gray, Anchor};
use debristrack::gridmap::grid_csv::check_grid_dots;
use debristrack::gridmap::write_grid_dots_in;
use debristrack::gridmap::GridDot;
use debristrack::io::{Output, PathPlan};
use debristrack::track::rig_check::check_grid_placement;
use debristrack::units::parse_length_m;
use std::path::PathBuf;

/// Find the dark dots of a grid picture, order them into columns and rows,
/// and write the grid-dot file d_m,h_m,u_px,v_px that `track` reads.
///
/// A threshold against the local mean (robust to uneven light), connected
/// components, area and roundness filters, then each dot's intensity-
/// weighted centroid. The lattice is grown from dot to dot with local step
/// vectors, so perspective, barrel distortion, rotations of ±15°, missing
/// dots and partial grids are followed; a dot that cannot be placed without
/// ambiguity is reported, never guessed. Columns increase to the right in
/// the image (+d), rows upward (+h); the dot nearest pixel (U, V) gets grid
/// coordinates (D, H) m.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Example:\n  debristrack detect-grid --image samples/rendered/grid1.png --spacing 0.127 --anchor 480,270=0.762,0.381 -o grid1.csv --overlay grid1-check.png"
)]
pub struct Args {
    /// The grid picture (PNG or JPEG).
    #[arg(long, value_name = "IMG")]
    pub image: PathBuf,
    /// Dot spacing (e.g. 127mm; a bare number is metres).
    #[arg(long, default_value = "0.127", value_parser = parse_length_m)]
    pub spacing: f64,
    /// Anchor: the dot nearest pixel U,V has grid coordinates D,H m.
    #[arg(long, value_name = "U,V=D,H", value_parser = parse_anchor)]
    pub anchor: Anchor,
    /// Smallest dot area, px (default: from the median dot).
    #[arg(long)]
    pub min_area: Option<f64>,
    /// Largest dot area, px (default: from the median dot).
    #[arg(long)]
    pub max_area: Option<f64>,
    /// Output grid-dot CSV (default: standard output).
    #[arg(short = 'o', long = "output", value_name = "GRID.csv")]
    pub output: Option<PathBuf>,
    /// Also write an overlay PNG with every dot's centre marked.
    #[arg(long, value_name = "OUT.png")]
    pub overlay: Option<PathBuf>,
    /// The rig the grid belongs to, to check where the anchor puts it: a
    /// warning names dots below the floor (grid H is the rig frame's z,
    /// from camera 1's centre, so the floor is at H = -z of
    /// camera1_in_vortex_m) and dots more than 1.5 grid distances from the
    /// cameras.
    #[arg(long, value_name = "R.toml", default_value = debristrack::track::job::DEFAULT_RIG, value_parser = debristrack::io::parse_source)]
    pub rig: debristrack::io::CalibrationSource,
    /// The convention of the grid file written and of the anchor's U,V.
    #[command(flatten)]
    pub pixels: super::pixel_args::PixelConventionArgs,
}

/// Run `detect-grid`.
pub fn run(a: Args) -> Result<()> {
    if !(a.spacing.is_finite() && a.spacing > 0.0) {
        return Err(usage("--spacing must be a positive length in m"));
    }
    let anchor = a.anchor;
    PathPlan::new()
        .read(&a.image)
        .write(a.output.as_ref())
        .write(a.overlay.as_ref())
        .check()?;
    let rig = debristrack::rig::read_rig_source(&a.rig)?;
    let img = read_gray(&a.image)?;
    let opts = GridDetectOptions {
        spacing_m: a.spacing,
        anchor_px: a.pixels.pixel_convention.to_corner(anchor.px),
        anchor_grid_m: anchor.grid_m,
        min_area_px: a.min_area,
        max_area_px: a.max_area,
        ..GridDetectOptions::default()
    };
    let det = detect_grid(&img, &opts).with_context(|| a.image.display().to_string())?;
    let dots: Vec<GridDot> = det.dots.iter().copied().map(GridDot::from).collect();
    check_grid_dots(&dots).map_err(|e| {
        usage(format!(
            "--spacing {} m and --anchor place the dots where a grid-dot file cannot hold them: {e}",
            a.spacing
        ))
    })?;
    // Both outputs are written in full before either is put in place.
    let overlay = match &a.overlay {
        Some(p) => {
            let mut bytes = Vec::new();
            draw_overlay(&img, &det)
                .write_to(
                    &mut std::io::Cursor::new(&mut bytes),
                    image::ImageFormat::Png,
                )
                .map_err(super::exit::Failure::system)?;
            let mut out = Output::create(Some(p))?;
            out.writer().write_all(&bytes)?;
            Some(out)
        }
        None => None,
    };
    let mut out = Output::create(a.output.as_deref())?;
    write_grid_dots_in(&mut out, &dots, a.pixels.pixel_convention)?;
    if let Some(o) = overlay {
        o.finish()?;
    }
    out.finish()?;
    errln!(
        "detect-grid: {} dots placed, {} components, {} rejected; median spacing {:.1} px, threshold window {} px",
        det.dots.len(),
        det.components,
        det.rejected.len(),
        det.spacing_px_median,
        det.threshold_window_px
    );
    if let Some(d) = det.dots.get(det.anchor_index) {
        let [u, v] = a.pixels.pixel_convention.from_corner([d.u_px, d.v_px]);
        errln!(
            "detect-grid: anchored the dot at ({u:.1}, {v:.1}) px (nearest to --anchor {}, {}) to grid ({}, {}) m",
            anchor.px[0],
            anchor.px[1],
            anchor.grid_m[0],
            anchor.grid_m[1]
        );
    }
    for r in &det.rejected {
        errln!(
            "  not placed: ({:.1}, {:.1}) px: {}",
            r.u_px,
            r.v_px,
            r.reason
        );
    }
    for w in check_grid_placement(&rig, &dots) {
        errln!("detect-grid: warning: {w} (rig {})", a.rig);
    }
    Ok(())
}
