//! `debristrack track`: two pixel logs to one 3D track (docs/design.md §3).

use super::exit::Result;
use clap::ValueEnum;
use debristrack::gridmap::MapMode;
use debristrack::track::job::{TrackJob, TrackSettings};
use debristrack::track::miss_check::check_ray_miss;
use debristrack::track::TrackSummary;
use debristrack::triangulate::Method;
use std::path::PathBuf;

/// Triangulation method on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// Midpoint of the shortest segment between the rays (any rig).
    Midpoint,
    /// The study's closed form, Eq. 2.1-2.10 with atan2 (canonical rig only).
    Thesis,
}

/// Pixel-to-grid map on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MappingArg {
    /// Local map inside the grid cells, the fitted lens model outside them,
    /// blended across one cell (the default).
    Hybrid,
    /// Projective map of the grid cell around the pixel (corrects lens
    /// distortion); the global homography outside the cells.
    Local,
    /// One homography for the whole image (for comparison).
    Global,
    /// The fitted lens model everywhere (for comparison).
    Lens,
}

impl MappingArg {
    /// The library's map mode.
    pub fn mode(self) -> MapMode {
        match self {
            MappingArg::Hybrid => MapMode::Hybrid,
            MappingArg::Local => MapMode::Local,
            MappingArg::Global => MapMode::Global,
            MappingArg::Lens => MapMode::Lens,
        }
    }
}

/// Reconstruct the object's 3D track from both cameras' pixel logs.
///
/// Each pixel is mapped to grid coordinates through the grid cell that holds
/// it; outside the cells, through a lens model fitted to the camera's grid
/// dots (with its centre from the rig). The two rays camera -> grid point are triangulated, and the point is
/// moved to the vortex frame. Camera-1 frame f pairs with camera-2 frame
/// f - sync1 + sync2; time zero is the first frame both cameras see. With a
/// fractional sync (cameras not genlocked) camera 2's pixel is interpolated
/// at camera 1's instants: cubic through the 4 camera-2 frames around the
/// instant, quadratic through 3 next to a gap or an end of the log, never
/// across a gap; a camera-1 frame without 3 such frames is dropped. The CSV
/// has the columns time_s, frame, x_m, y_m, z_m, radius_m, theta_rad,
/// radial_location_m, vx_mps, vy_mps, vz_mps, speed_mps, miss_mm,
/// z_spread_mm, outside_grid, outside_cells (distance outside the grid
/// cells, in cells), gap_before, pairing (exact, cubic or quadratic: how the
/// row's camera-2 pixel was found), sigma_x_mm, sigma_y_mm, sigma_z_mm,
/// sigma_radial_location_mm (see --pixel-sigma). A summary goes to stderr, with a
/// check of the mean ray miss against the grids' residuals: a miss more
/// than 20 times the larger local leave-one-out RMS (and above 5 mm) is
/// warned about (swapped grids or logs, wrong sync frames, a wrong rig).
///
/// With -o the file appears only once the whole track is written; after
/// an error there is none. Without -o the rows stream to standard output
/// as they are built (constant memory for any log length), so after an
/// error (exit code not 0) the rows already printed are an incomplete
/// track: discard them, or use -o.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Example:\n  debristrack track \\\n    --grid1 samples/hanging/grid1.csv --grid2 samples/hanging/grid2.csv \\\n    --log1 samples/hanging/log1.csv --log2 samples/hanging/log2.csv \\\n    --sync1 17 --sync2 42 --stride 5 -o hanging-track.csv"
)]
pub struct Args {
    /// Rig file (frame rate, baseline d, grid distance l, camera
    /// positions), or `built-in:rig` (the default: the study's rig).
    #[arg(long, value_name = "R.toml", default_value = debristrack::track::job::DEFAULT_RIG, value_parser = debristrack::io::parse_source)]
    pub rig: debristrack::io::CalibrationSource,
    /// Camera 1's grid-dot file (d_m,h_m,u_px,v_px).
    #[arg(long, value_name = "G1.csv")]
    pub grid1: PathBuf,
    /// Camera 2's grid-dot file.
    #[arg(long, value_name = "G2.csv")]
    pub grid2: PathBuf,
    /// Camera 1's pixel log (frame,u_px,v_px), sorted by frame.
    #[arg(long, value_name = "L1.csv")]
    pub log1: PathBuf,
    /// Camera 2's pixel log.
    #[arg(long, value_name = "L2.csv")]
    pub log2: PathBuf,
    /// Camera-1 frame where the sync light goes off, in frames; fractional
    /// allowed (e.g. 17.4 from detect-sync).
    #[arg(long, value_name = "N1", allow_negative_numbers = true)]
    pub sync1: f64,
    /// Camera-2 frame where the sync light goes off, in frames; fractional
    /// allowed (e.g. 42.37): camera 2 is then interpolated.
    #[arg(long, value_name = "N2", allow_negative_numbers = true)]
    pub sync2: f64,
    /// Estimate camera 2's fractional sync from the data: the sync2 within
    /// ±1 frame of --sync2 that minimises the RMS ray miss of both logs
    /// smoothed, to 0.001 frame, with its uncertainty the pixel noise
    /// (--pixel-sigma, else the logs' sigma_px column, else their scatter
    /// about local quartics) propagated through the smoothing and the
    /// minimum; printed on stderr as `refined sync2 N ± S` with the miss
    /// before and after, then used for the track. Refuses (exit 2) a track too short or too slow
    /// to tell. Off by default. Holds both logs in memory.
    #[arg(long)]
    pub refine_sync: bool,
    /// Standard uncertainty of camera 2's sync relative to camera 1's, in
    /// frames (>= 0), propagated into the sigma_*_mm columns along camera
    /// 2's image motion (sigma^2 v v^T added to its pixel covariance; needs
    /// a pixel sigma). Default: the refined sync's uncertainty with
    /// --refine-sync, else 0 (the syncs taken as exact). Give it for syncs
    /// you read yourself: detect-sync states each reading's sigma, and the
    /// offset's is sqrt(s1^2 + s2^2).
    #[arg(long, value_name = "FRAMES", allow_negative_numbers = true)]
    pub sync_sigma: Option<f64>,
    /// Keep every K-th paired frame (the study used 5).
    #[arg(long, value_name = "K", default_value_t = 1)]
    pub stride: u32,
    /// Triangulation method.
    #[arg(long, value_name = "M", value_enum, default_value_t = MethodArg::Midpoint)]
    pub method: MethodArg,
    /// Pixel-to-grid map (default hybrid: local map inside the grid cells,
    /// lens model outside).
    #[arg(long, value_enum, default_value_t = MappingArg::Hybrid)]
    pub mapping: MappingArg,
    /// Pixel uncertainty of both cameras' object centroids, px per axis (>
    /// 0). Default: each log's sigma_px column (written by detect-object);
    /// without either, the sigma_*_mm columns are empty. It is propagated
    /// through each camera's map and the triangulation into sigma_x_mm,
    /// sigma_y_mm, sigma_z_mm and sigma_radial_location_mm.
    #[arg(long, value_name = "PX", allow_negative_numbers = true)]
    pub pixel_sigma: Option<f64>,
    /// Output CSV (default: standard output). Never one of the inputs.
    #[arg(short = 'o', long = "output", value_name = "OUT.csv")]
    pub output: Option<PathBuf>,
    /// Refuse (exit 2) when a camera's grid puts the camera elsewhere than
    /// the rig file does. The check always runs: each camera's centre is
    /// estimated from its grid dots alone (a free-centre lens fit) and
    /// compared with the rig file's; more than max(5 sigma, 20 mm) apart is
    /// a `warning: resection: ...` on stderr (a grid anchored on the wrong
    /// dot, a wrong grid_distance_m, or a mistyped camera position), which
    /// this flag makes an error.
    #[arg(long)]
    pub strict_rig: bool,
    /// Print no summary on stderr.
    #[arg(short, long)]
    pub quiet: bool,
    /// The pixel logs' convention (grid files declare theirs on their first
    /// line).
    #[command(flatten)]
    pub pixels: super::pixel_args::LogConventionArgs,
}

impl Args {
    /// The track settings these flags give.
    pub fn settings(&self) -> TrackSettings {
        TrackSettings {
            rig: self.rig.clone(),
            grids: [self.grid1.clone(), self.grid2.clone()],
            logs: [self.log1.clone(), self.log2.clone()],
            sync: [self.sync1, self.sync2],
            refine_sync: self.refine_sync,
            sync_sigma_frames: self.sync_sigma,
            stride: self.stride,
            method: match self.method {
                MethodArg::Midpoint => Method::Midpoint,
                MethodArg::Thesis => Method::Thesis,
            },
            map_mode: self.mapping.mode(),
            pixel_sigma_px: self.pixel_sigma,
            log_convention: self.pixels.pixel_convention,
            output: self.output.clone(),
            strict_rig: self.strict_rig,
        }
    }
}

/// What an error after streamed rows adds: the rows on standard output are
/// not a whole track.
const INCOMPLETE_STDOUT: &str =
    "any rows already printed on standard output are an incomplete track; discard them (or use -o, which writes nothing on error)";

/// Run `track`.
pub fn run(a: Args) -> Result<()> {
    let mut job = TrackJob::load(&a.settings())?;
    let refined = if job.refine_sync {
        let r = job.apply_refined_sync()?;
        errln!("{}", r.describe());
        Some(r)
    } else {
        None
    };
    let summary = match job.execute() {
        Ok(s) => TrackSummary {
            refined_sync: refined,
            ..s
        },
        Err(e) if job.output.is_none() => {
            return Err(super::exit::Failure::from(e).context(INCOMPLETE_STDOUT))
        }
        Err(e) => return Err(e.into()),
    };
    let residuals = job.grids.each_ref().map(|g| g.report().loo_rms_mm);
    let check = check_ray_miss(&summary, residuals);
    if !a.quiet {
        errln!("{}", job.describe());
        errln!("{}", summary.describe(job.config.stride));
    }
    if let Some(w) = check.warning() {
        errln!("track: {w}");
    }
    for w in job.lens_warnings().into_iter().chain(job.rig_warnings()) {
        errln!("track: warning: {w}");
    }
    if !a.quiet {
        errln!("{}", job.assess_health(&summary)?.describe());
    }
    Ok(())
}
