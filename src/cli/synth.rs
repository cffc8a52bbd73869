//! `debristrack synth`: a synthetic stereo scene with known truth.

use super::exit::usage;
use super::exit::Result;
use clap::ValueEnum;
use debristrack::io::{OutputDir, OutputKind, PathPlan};
use debristrack::rig::read_rig;
use debristrack::synth::path::PathSpec;
use debristrack::synth::render::{
    check_render_size, default_sync_roi, write_rendered, FrameFormat, RenderError, RenderSpec,
    DEFAULT_DOT_DIAMETER_M, DEFAULT_OBJECT_DIAMETER_M, MAX_IMAGE_SIDE_PX,
};
use debristrack::synth::write::{track_command, write_scene};
use debristrack::synth::{generate_scene, SceneSpec};
use debristrack::units::parse_length_m;
use std::path::PathBuf;

/// Which known path the object follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PathArg {
    /// A hung object circling the axis: r = 0.37 m, h = 0.97 m, 3 revolutions.
    Hanging,
    /// A spiral fall from r0 = 0.305 m, h0 = 0.2795 m to the floor.
    Spiral,
    /// The simulator's flight of --case through --vortex (default models).
    Simulated,
}

/// File format of rendered frames.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FramesFormatArg {
    /// Lossless PNG.
    Png,
    /// JPEG, quality 95.
    Jpg,
}

/// Make a synthetic stereo scene: two distorted pinhole cameras, a dot grid,
/// and an object on a known path.
///
/// Writes rig.toml, grid1.csv, grid2.csv, log1.csv, log2.csv (the files
/// `track` reads), truth.csv (the true path, vortex frame) and scene.toml
/// (the settings, and the `track` command that reconstructs the scene).
/// Cameras stand where the rig puts them and look at the aim point; the grid
/// has the study's 0.127 m spacing.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Example:\n  debristrack synth --path hanging --noise-px 0.3 --seed 7 --out scene/\n  debristrack track $(grep -o -- '--rig.*' scene/scene.toml)"
)]
pub struct Args {
    /// Folder to write the scene into (created if needed).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// The object's path.
    #[arg(long, value_enum, default_value_t = PathArg::Hanging)]
    pub path: PathArg,
    /// Rig file (default: the study's rig, d = 1.5 m, l = 4.2 m, 30 Hz).
    #[arg(long, value_name = "R.toml")]
    pub rig: Option<PathBuf>,
    /// Height of the grid's lowest dots above the floor (e.g. 160mm; a bare
    /// number is in metres; 0: the grid stands on the floor). A raised grid
    /// makes a fall end below its lowest dot row, where `track` maps
    /// through the lens model.
    #[arg(long, value_name = "LENGTH", default_value = "0m", value_parser = parse_length_m)]
    pub grid_bottom: f64,
    /// Centre of both lenses' radial distortion, normalised image
    /// coordinates X0,Y0 (default 0,0: the principal point). A decentred lens
    /// is one the lens model of `calibrate` only approximates.
    #[arg(long, value_name = "X0,Y0", value_delimiter = ',', default_values_t = [0.0, 0.0], allow_negative_numbers = true)]
    pub decentre: Vec<f64>,
    /// Radial distortion k1, normalised image coordinates (negative = barrel).
    #[arg(long, default_value_t = -0.08, allow_negative_numbers = true)]
    pub k1: f64,
    /// Radial distortion k2.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub k2: f64,
    /// Focal length, px.
    #[arg(long, default_value_t = 1700.0)]
    pub focal_px: f64,
    /// Image width, px, 16 to 16384 (with --render, the rendered image,
    /// width x height x scale^2, is at most 40 Mpx).
    #[arg(long, default_value_t = 1920)]
    pub width: u32,
    /// Image height, px, 16 to 16384.
    #[arg(long, default_value_t = 1080)]
    pub height: u32,
    /// Standard deviation of Gaussian noise on the object's pixels, px;
    /// the logs state it in their sigma_px column (absent at 0).
    #[arg(long, default_value_t = 0.0)]
    pub noise_px: f64,
    /// Standard deviation of Gaussian noise on the grid dots' pixels, px.
    #[arg(long, default_value_t = 0.0)]
    pub grid_noise_px: f64,
    /// Chance that a camera misses a frame (makes gaps).
    #[arg(long, default_value_t = 0.0)]
    pub dropout: f64,
    /// Seed of all random draws.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Camera-1 frame where the sync light goes off.
    #[arg(long, default_value_t = 17)]
    pub sync1: i64,
    /// Camera-2 frame where the sync light goes off.
    #[arg(long, default_value_t = 42)]
    pub sync2: i64,
    /// Frames by which camera 2 exposes before camera 1 (not genlocked;
    /// negative = after), in [-1, 1]; default 0 (genlocked). Camera 2's true
    /// fractional sync is then sync2 + this (written to scene.toml as
    /// sync2_true); truth stays at camera-1 frames.
    #[arg(
        long,
        value_name = "FRAMES",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub camera2_offset_frames: f64,
    /// With --path simulated: the object and start (TOML case file).
    #[arg(long, value_name = "FILE")]
    pub case: Option<PathBuf>,
    /// With --path simulated: the vortex, a TOML file or `built-in:NAME`
    /// (default: the shipped as-printed Vane-5 vortex).
    #[arg(long, value_name = "V.toml", default_value = super::model_args::PRINTED_VORTEX, value_parser = debristrack::io::parse_source)]
    pub vortex: debristrack::io::CalibrationSource,
    /// Also render what the cameras see: grid1.png, grid2.png (the dot grid),
    /// frames1/frame_NNNNN.png, frames2/... (grid removed: the object, a
    /// sphere, and the sync light, on before each camera's sync frame),
    /// render_grid*.csv and render_truth*.csv (true area centroids of the
    /// drawn dots and object) and render.toml.
    #[arg(long)]
    pub render: bool,
    /// With --render: Gaussian pixel noise, gray levels.
    #[arg(long, value_name = "SIGMA", default_value_t = 0.0, requires = "render")]
    pub render_noise: f64,
    /// With --render: Gaussian blur, rendered px.
    #[arg(
        long,
        value_name = "SIGMA_PX",
        default_value_t = 0.0,
        requires = "render"
    )]
    pub render_blur: f64,
    /// With --render: depth of the illumination fall-off (gradient plus
    /// vignette), in [0, 1).
    #[arg(
        long,
        value_name = "FRACTION",
        default_value_t = 0.0,
        requires = "render"
    )]
    pub uneven_light: f64,
    /// With --render: diameter of the grid dots (e.g. 25mm; a bare number
    /// is in metres).
    #[arg(long, value_name = "LENGTH", default_value_t = DEFAULT_DOT_DIAMETER_M, value_parser = parse_length_m, requires = "render")]
    pub dot_diameter: f64,
    /// With --render: diameter of the object, a sphere (e.g. 25.4mm; a bare
    /// number is in metres).
    #[arg(long, value_name = "LENGTH", default_value_t = DEFAULT_OBJECT_DIAMETER_M, value_parser = parse_length_m, requires = "render")]
    pub object_diameter: f64,
    /// With --render: render at this share of the resolution (0.5 -> 960x540;
    /// focal length and principal point scale with it).
    #[arg(long, value_name = "F", default_value_t = 1.0, requires = "render")]
    pub scale: f64,
    /// With --render: share of the frame interval each exposure lasts, in
    /// (0, 1]; default 1 (the whole frame). The frame in which the sync light
    /// switches off is lit for the share of its exposure before the switch.
    #[arg(
        long,
        value_name = "FRACTION_OF_FRAME",
        default_value_t = 1.0,
        requires = "render"
    )]
    pub exposure: f64,
    /// With --render: file format of the frames (grid pictures are PNG).
    #[arg(long, value_enum, default_value_t = FramesFormatArg::Png, requires = "render")]
    pub frames_format: FramesFormatArg,
}

/// The render settings of the arguments.
pub fn render_spec_from_args(a: &Args) -> Result<RenderSpec> {
    let spec = RenderSpec {
        dot_diameter_m: a.dot_diameter,
        object_diameter_m: a.object_diameter,
        noise_sigma: a.render_noise,
        blur_sigma_px: a.render_blur,
        uneven_light: a.uneven_light,
        scale: a.scale,
        sync_roi: default_sync_roi(a.scale),
        seed: a.seed,
        exposure: a.exposure,
        ..RenderSpec::default()
    };
    spec.validate().map_err(|e| usage(e.to_string()))?;
    check_render_size(a.width, a.height, a.scale).map_err(|e| usage(e.to_string()))?;
    Ok(spec)
}

/// Smallest scene camera side, px.
const MIN_SCENE_SIDE_PX: u32 = 16;

/// Check the arguments into a scene spec.
pub fn spec_from_args(a: &Args) -> Result<SceneSpec> {
    let rig = match &a.rig {
        Some(p) => read_rig(p)?,
        None => debristrack::rig::Rig::thesis(),
    };
    let sides = MIN_SCENE_SIDE_PX..=MAX_IMAGE_SIDE_PX;
    if !sides.contains(&a.width) || !sides.contains(&a.height) {
        return Err(usage(format!(
            "--width {} x --height {} is out of range: each must be in [{MIN_SCENE_SIDE_PX}, {MAX_IMAGE_SIDE_PX}] px",
            a.width, a.height
        )));
    }
    Ok(SceneSpec {
        rig,
        path: match a.path {
            PathArg::Hanging => PathSpec::hanging_default(),
            PathArg::Spiral => PathSpec::spiral_default(),
            PathArg::Simulated => match &a.case {
                Some(c) => PathSpec::simulated(c, &a.vortex)?,
                None => return Err(usage("--path simulated needs --case FILE")),
            },
        },
        f_px: a.focal_px,
        width_px: a.width,
        height_px: a.height,
        k1: a.k1,
        k2: a.k2,
        noise_px: a.noise_px,
        grid_noise_px: a.grid_noise_px,
        grid_bottom_m: a.grid_bottom,
        decentre: match a.decentre[..] {
            [x, y] if x.is_finite() && y.is_finite() && x.hypot(y) < 1.0 => [x, y],
            _ => return Err(usage("--decentre needs two finite numbers X0,Y0 within 1 of the principal point (normalised)")),
        },
        dropout: a.dropout,
        seed: a.seed,
        sync1: a.sync1,
        sync2: a.sync2,
        camera2_offset_frames: a.camera2_offset_frames,
        ..SceneSpec::default()
    })
}

/// Run `synth`.
pub fn run(a: Args) -> Result<()> {
    let mut plan = PathPlan::new();
    plan.read_opt(a.rig.as_ref())
        .read_opt(a.case.as_ref())
        .write_dir(&a.out);
    if a.case.is_some() {
        plan.read_source(&a.vortex);
    }
    plan.check()?;
    let spec = spec_from_args(&a)?;
    let render = if a.render {
        Some(render_spec_from_args(&a)?)
    } else {
        None
    };
    let scene = generate_scene(&spec)?;
    // Every file goes into a folder that is kept only if all are written.
    let out = OutputDir::open(&a.out, OutputKind::Synth)?;
    write_scene(out.path(), &spec, &scene)?;
    if let Some(r) = render {
        let format = match a.frames_format {
            FramesFormatArg::Png => FrameFormat::Png,
            FramesFormatArg::Jpg => FrameFormat::Jpg,
        };
        let t0 = std::time::Instant::now();
        let sum = write_rendered(out.path(), &spec, &scene, &r, format).map_err(|e| match e {
            RenderError::Range { .. } | RenderError::TooLarge { .. } => usage(e.to_string()),
            e => e.into(),
        })?;
        errln!(
            "synth: rendered {}x{} px, {} + {} frames ({} + {} with the object), {} + {} dots in {:.1} s",
            sum.image_px[0],
            sum.image_px[1],
            sum.frames[0],
            sum.frames[1],
            sum.object_frames[0],
            sum.object_frames[1],
            sum.dots[0],
            sum.dots[1],
            t0.elapsed().as_secs_f64()
        );
    }
    out.commit()?;
    errln!(
        "synth: {} path, {} frames, {} + {} grid dots, {} + {} detections, k1 {}, noise {} px, seed {} -> {}",
        spec.path.name(),
        scene.truth.len(),
        scene.grids[0].len(),
        scene.grids[1].len(),
        scene.logs[0].len(),
        scene.logs[1].len(),
        spec.k1,
        spec.noise_px,
        spec.seed,
        a.out.display()
    );
    errln!("reconstruct with:\n  {}", track_command(&a.out, &spec));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        args: Args,
    }

    #[test]
    fn render_flag_writes_scaled_images() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("scene");
        let out_s = out.to_str().unwrap();
        let cli =
            Cli::try_parse_from(["synth", "--out", out_s, "--render", "--scale", "0.5"]).unwrap();
        run(cli.args).unwrap();
        for n in [
            "grid1.png",
            "grid2.png",
            "frames1/frame_00012.png",
            "frames2/frame_00060.png",
        ] {
            let img = image::open(out.join(n)).unwrap();
            assert_eq!((img.width(), img.height()), (960, 540), "{n}");
        }
        assert!(out.join("render.toml").is_file());
        // Render options need --render.
        assert!(Cli::try_parse_from(["synth", "--out", out_s, "--scale", "0.5"]).is_err());
        let bad =
            Cli::try_parse_from(["synth", "--out", out_s, "--render", "--uneven-light", "1.5"])
                .unwrap();
        assert!(run(bad.args).is_err());
    }
}
