//! `debristrack track`: two pixel logs to one 3D track (docs/design.md §3).

use super::exit::usage;
use super::exit::{Context, Result};
use clap::ValueEnum;
use debristrack::gridmap::read_grid_dots;
use debristrack::gridmap::{GridMapper, MapMode, UNTRUSTED_LENS_RATIO};
use debristrack::io::{Output, PathPlan};
use debristrack::pixel_log::PixelLogReader;
use debristrack::rig::read_rig_source;
use debristrack::rig::Rig;
use debristrack::track::miss_check::check_ray_miss;
use debristrack::track::refine_sync::{collect_obs, refine_sync2, RefinedSync};
use debristrack::track::{build_track, check_syncs, show_sync, TrackConfig, TrackSummary};
use debristrack::track::{write_track_header, write_track_row};
use debristrack::triangulate::Method;
use std::path::{Path, PathBuf};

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
    #[arg(long, value_name = "R.toml", default_value = "built-in:rig", value_parser = debristrack::io::parse_source)]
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
    /// ±1 frame of --sync2 that minimises the RMS ray miss, to 0.001 frame,
    /// with its uncertainty from the curvature of the miss; printed on
    /// stderr as `refined sync2 N ± S` with the miss before and after, then
    /// used for the track. Refuses (exit 2) a track too short or too slow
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
    /// Print no summary on stderr.
    #[arg(short, long)]
    pub quiet: bool,
    /// The pixel logs' convention (grid files declare theirs on their first
    /// line).
    #[command(flatten)]
    pub pixels: super::pixel_args::LogConventionArgs,
}

impl Args {
    /// `track` with its defaults (stride 1, midpoint, hybrid map, no pixel
    /// sigma, no refinement) on these files, written quietly to `out`: for
    /// commands that run a track themselves (demo, process, bench).
    pub fn quiet(
        rig: PathBuf,
        grids: [PathBuf; 2],
        logs: [PathBuf; 2],
        sync: [f64; 2],
        out: &Path,
    ) -> Self {
        let [grid1, grid2] = grids;
        let [log1, log2] = logs;
        Args {
            rig: debristrack::io::CalibrationSource::File(rig),
            grid1,
            grid2,
            log1,
            log2,
            sync1: sync[0],
            sync2: sync[1],
            refine_sync: false,
            sync_sigma: None,
            stride: 1,
            method: MethodArg::Midpoint,
            mapping: MappingArg::Hybrid,
            pixel_sigma: None,
            output: Some(out.to_path_buf()),
            quiet: true,
            pixels: Default::default(),
        }
    }

    /// [`Args::quiet`] on a synthetic scene folder (`rig.toml`,
    /// `grid1.csv`, `grid2.csv`, `log1.csv`, `log2.csv`).
    pub fn quiet_scene(dir: &Path, sync: [f64; 2], out: &Path) -> Self {
        let f = |name: &str| dir.join(name);
        Args::quiet(
            f("rig.toml"),
            [f("grid1.csv"), f("grid2.csv")],
            [f("log1.csv"), f("log2.csv")],
            sync,
            out,
        )
    }
}

/// The checked configuration of a `track` run.
#[derive(Debug)]
pub struct TrackRun {
    /// The rig.
    pub rig: Rig,
    /// Camera maps.
    pub grids: [GridMapper; 2],
    /// Pixel logs.
    pub logs: [PathBuf; 2],
    /// The pixel logs' convention from the flag (None: each log's own).
    pub log_convention: Option<debristrack::io::pixel_convention::PixelConvention>,
    /// Track settings.
    pub config: TrackConfig,
    /// Grid files (named in warnings).
    pub grid_paths: [PathBuf; 2],
    /// Output file, or stdout.
    pub output: Option<PathBuf>,
    /// Refine sync2 from the ray miss before building the track.
    pub refine_sync: bool,
}

/// Load and check a camera's grid file, and fit the lens model of camera
/// `camera` (1 or 2) of `rig`.
pub fn load_grid(path: &Path, rig: &Rig, camera: u8) -> Result<GridMapper> {
    let dots = read_grid_dots(path)?;
    let centre = if camera == 1 {
        rig.camera1_rig_m
    } else {
        rig.camera2_rig_m
    };
    GridMapper::build_for_camera(&dots, centre, rig.grid_distance_m)
        .with_context(|| format!("{}: grid dots", path.display()))
}

/// Warnings about a camera's lens model for a run in `mode`: none fitted,
/// or one whose residual at the dots is far above the local map's.
pub fn lens_warnings(grid: &GridMapper, path: &Path, mode: MapMode) -> Option<String> {
    if !matches!(mode, MapMode::Hybrid | MapMode::Lens) {
        return None;
    }
    match grid.lens() {
        Err(e) => Some(format!(
            "{}: {e}; pixels outside the grid cells use the global homography",
            path.display()
        )),
        Ok(l) if !grid.lens_trusted() => Some(format!(
            "{}: the lens model is not trusted: its residual at the dots, {:.3} mm RMS, is more than {} times the local map's leave-one-out {:.3} mm; rows outside the grid are less accurate than inside",
            path.display(),
            l.dot_rms_mm,
            UNTRUSTED_LENS_RATIO,
            grid.report().loo_rms_mm
        )),
        Ok(_) => None,
    }
}

impl TrackRun {
    /// Check the arguments and load the calibration.
    pub fn from_args(a: &Args) -> Result<TrackRun> {
        if a.stride == 0 {
            return Err(usage("--stride must be at least 1"));
        }
        let method = match a.method {
            MethodArg::Midpoint => Method::Midpoint,
            MethodArg::Thesis => Method::Thesis,
        };
        if let Some(s) = a.pixel_sigma {
            if !(s.is_finite() && s > 0.0) {
                return Err(usage(format!(
                    "--pixel-sigma {s}: must be a finite number of pixels greater than zero"
                )));
            }
        }

        let rig = read_rig_source(&a.rig)?;
        if method == Method::Thesis && !rig.is_canonical() {
            return Err(usage(format!(
                "{}: --method thesis needs the canonical rig (camera 1 at the origin, camera 2 at (d, 0, 0)); use --method midpoint",
                a.rig
            )));
        }
        let mut plan = PathPlan::new();
        let config = TrackConfig {
            sync1: a.sync1,
            sync2: a.sync2,
            stride: a.stride,
            method,
            map_mode: a.mapping.mode(),
            pixel_sigma_px: a.pixel_sigma,
            sync_sigma_frames: a.sync_sigma,
        };
        check_syncs(&config).map_err(|e| usage(format!("--{e}")))?;
        plan.read_source(&a.rig);
        for input in [&a.grid1, &a.grid2, &a.log1, &a.log2] {
            plan.read(input);
        }
        plan.write(a.output.as_ref()).check()?;
        let grids = [load_grid(&a.grid1, &rig, 1)?, load_grid(&a.grid2, &rig, 2)?];
        if a.mapping == MappingArg::Lens {
            for (g, path) in grids.iter().zip([&a.grid1, &a.grid2]) {
                if let Err(e) = g.lens() {
                    return Err(usage(format!("{}: --mapping lens: {e}", path.display())));
                }
            }
        }
        Ok(TrackRun {
            rig,
            grids,
            logs: [a.log1.clone(), a.log2.clone()],
            log_convention: a.pixels.pixel_convention,
            config,
            grid_paths: [a.grid1.clone(), a.grid2.clone()],
            output: a.output.clone(),
            refine_sync: a.refine_sync,
        })
    }

    /// Camera `k + 1`'s pixel log, read in its convention.
    fn open_log(
        &self,
        k: usize,
    ) -> Result<PixelLogReader<impl std::io::BufRead>, debristrack::io::CsvError> {
        PixelLogReader::open(&self.logs[k])?.with_convention(self.log_convention)
    }

    /// Camera 2's sync refined from both logs (read into memory).
    pub fn refine(&self) -> Result<RefinedSync> {
        let logs = [
            collect_obs(self.open_log(0)?)?,
            collect_obs(self.open_log(1)?)?,
        ];
        Ok(refine_sync2(
            &self.rig,
            [&self.grids[0], &self.grids[1]],
            [&logs[0], &logs[1]],
            [&self.logs[0], &self.logs[1]],
            &self.config,
        )?)
    }

    /// Build the track and write it; returns the summary.
    pub fn execute(&self) -> Result<TrackSummary> {
        let (log1, log2) = (self.open_log(0)?, self.open_log(1)?);
        let mut out = Output::create(self.output.as_deref())?;
        write_track_header(out.writer(), true)?;
        let summary = build_track(
            &self.rig,
            [&self.grids[0], &self.grids[1]],
            log1,
            log2,
            &self.config,
            &mut |row| write_track_row(out.writer(), row),
        )?;
        out.finish()?;
        Ok(summary)
    }

    /// Refine camera 2's sync and set it in the config, with its
    /// uncertainty unless one was given (`--sync-sigma`).
    pub fn apply_refined_sync(&mut self) -> Result<RefinedSync> {
        let r = self.refine()?;
        self.config.sync2 = r.sync2;
        if self.config.sync_sigma_frames.is_none() {
            self.config.sync_sigma_frames = Some(r.sigma_frames);
        }
        Ok(r)
    }

    /// One line naming the models and defaults of the run.
    pub fn describe(&self) -> String {
        let pixel = match self.config.pixel_sigma_px {
            Some(s) => format!("{s} px (--pixel-sigma)"),
            None => "each log's sigma_px column where present".into(),
        };
        let sync = match self.config.sync_sigma_frames {
            Some(s) if s > 0.0 => format!("{s:.4} frame along camera 2's image motion"),
            _ => "none (syncs taken as exact)".into(),
        };
        format!(
            "{}\n  uncertainty: pixel sigma {pixel}; sync2 sigma {sync}; first-order propagation through the maps and the triangulation",
            self.describe_models()
        )
    }

    /// The models and settings of the run, one line.
    fn describe_models(&self) -> String {
        format!(
            "track: method {}, mapping {}, stride {}, sync1 {}, sync2 {}, {} Hz",
            self.config.method.name(),
            match self.config.map_mode {
                MapMode::Hybrid => "hybrid (per grid cell, lens model outside)",
                MapMode::Local => "local (per grid cell, global homography outside)",
                MapMode::Global => "global homography",
                MapMode::Lens => "lens model",
            },
            self.config.stride,
            show_sync(self.config.sync1),
            show_sync(self.config.sync2),
            self.rig.frame_rate_hz
        )
    }
}

/// What an error after streamed rows adds: the rows on standard output are
/// not a whole track.
const INCOMPLETE_STDOUT: &str =
    "any rows already printed on standard output are an incomplete track; discard them (or use -o, which writes nothing on error)";

/// Run `track`.
pub fn run(a: Args) -> Result<()> {
    let mut run = TrackRun::from_args(&a)?;
    let refined = if run.refine_sync {
        let r = run.apply_refined_sync()?;
        errln!("{}", r.describe());
        Some(r)
    } else {
        None
    };
    let summary = match run.execute() {
        Ok(s) => TrackSummary {
            refined_sync: refined,
            ..s
        },
        Err(e) if run.output.is_none() => return Err(e.context(INCOMPLETE_STDOUT)),
        Err(e) => return Err(e),
    };
    let residuals = run.grids.each_ref().map(|g| g.report().loo_rms_mm);
    let check = check_ray_miss(&summary, residuals);
    if !a.quiet {
        errln!("{}", run.describe());
        errln!("{}", summary.describe(run.config.stride));
        errln!("{}", check.describe());
    }
    if let Some(w) = check.warning() {
        errln!("track: {w}");
    }
    for (g, path) in run.grids.iter().zip(&run.grid_paths) {
        if let Some(w) = lens_warnings(g, path, run.config.map_mode) {
            errln!("track: warning: {w}");
        }
    }
    Ok(())
}
