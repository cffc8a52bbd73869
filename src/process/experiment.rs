//! The experiment file of `debristrack process`: one TOML naming the rig,
//! the simulator's case, and per camera the grid (a picture with its anchor
//! dot, or a grid CSV), the frames (a folder or a video), the sync-light
//! region and the object's search region. [`read_experiment`] checks its
//! shape (unknown keys are errors, faults carry file:line:column) and
//! resolves every path against the file's folder.
//!
//! The anchor and region texts are kept as written, with their places, for
//! the caller's parsers (the command line's `U,V=D,H` and `X,Y,W,H` forms).
//! No thesis equation.

use crate::detect::frames::{FrameSource, FramesError};
use crate::error::Location;
use crate::io::toml_error::{line_col, parse_toml_file, read_toml_text, TomlFileError};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use thiserror::Error;
use toml::Spanned;

/// The marker `process --init` puts on the placeholders that only the lab
/// can fill in (the anchors); a file still carrying it is refused.
pub const EDIT_MARKER: &str = "# EDIT";

/// The output folder when the file names none (beside the file).
pub const DEFAULT_OUTPUT_DIR: &str = "process-output";

/// A bad experiment file.
#[derive(Debug, Error)]
pub enum ExperimentError {
    /// The file cannot be read, or its TOML does not deserialise (a missing
    /// camera, an unknown key, a wrong type).
    #[error(transparent)]
    File(#[from] TomlFileError),
    /// A camera names both or neither of `grid_image` and `grid_csv`, or a
    /// grid picture without its anchor.
    #[error("{at}: [{camera}] {why}")]
    Grid {
        /// Where: the camera's table.
        at: Box<Location>,
        /// `camera1` or `camera2`.
        camera: &'static str,
        /// What is wrong.
        why: &'static str,
    },
    /// A line still carries the template's [`EDIT_MARKER`]: a placeholder
    /// (an anchor) that must be set from the lab's own pictures.
    #[error("{at}: still marked {EDIT_MARKER:?} by `process --init`: {line:?} is the template's placeholder; set it from your own grid picture (the pixel of one dot and its grid coordinates), then delete the marker")]
    Unedited {
        /// Where the marker sits.
        at: Box<Location>,
        /// The line, trimmed.
        line: String,
    },
    /// A stride of 0.
    #[error("{at}: [track] stride = 0: must be at least 1")]
    Stride {
        /// Where the value sits.
        at: Box<Location>,
    },
    /// A `[track] sync` that names no mode.
    #[error("{at}: [track] sync = {value:?}: expected \"light\", \"refine\" or \"genlocked\"")]
    SyncMode {
        /// Where the value sits.
        at: Box<Location>,
        /// The value.
        value: String,
    },
    /// A camera's frames that cannot be opened (a missing folder, a video
    /// ffmpeg cannot read).
    #[error("{at}: [{camera}] frames")]
    Frames {
        /// Where `frames` sits.
        at: Box<Location>,
        /// `camera1` or `camera2`.
        camera: &'static str,
        /// Why they cannot be opened.
        #[source]
        source: Box<FramesError>,
    },
    /// `first_frame` on a folder of frames (numbered by their file names).
    #[error("{at}: [{camera}] first_frame is for a video; the frames of folder {} are numbered by their file names", folder.display())]
    FirstFrame {
        /// Where `first_frame` sits.
        at: Box<Location>,
        /// `camera1` or `camera2`.
        camera: &'static str,
        /// The folder.
        folder: PathBuf,
    },
    /// An exposure outside `(0, 1]` of a frame.
    #[error("{at}: [track] exposure = {}: must be the exposure's share of a frame, in (0, 1]", crate::value_text::show_value(*value))]
    Exposure {
        /// Where the value sits.
        at: Box<Location>,
        /// The value.
        value: f64,
    },
}

impl crate::error::InputFault for ExperimentError {
    /// Every fault of the file is the input's; frames that cannot be
    /// opened are judged by their cause.
    fn is_input_fault(&self) -> bool {
        match self {
            crate::process::ExperimentError::Frames { source, .. } => source.is_input_fault(),
            _ => true,
        }
    }
}

/// The exposure assumed when the file gives none: the whole frame.
pub const DEFAULT_EXPOSURE: f64 = 1.0;

/// How the track stage takes the two cameras' syncs (`[track] sync`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SyncMode {
    /// `"light"` (default): each sync light read to a fraction of a frame,
    /// with the readings' uncertainty in the track's sigmas.
    #[default]
    Light,
    /// `"refine"`: camera 2's sync refined from the ray miss, starting at
    /// the readings, with the refinement's uncertainty.
    Refine,
    /// `"genlocked"`: the cameras expose together; the readings are
    /// rounded to whole frames and taken as exact.
    Genlocked,
}

impl SyncMode {
    /// The names the file takes, in variant order.
    pub const NAMES: [&'static str; 3] = ["light", "refine", "genlocked"];

    /// The mode's name in the file.
    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }
}

/// A text of the file and where it sits.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Located {
    /// The text as written.
    pub text: String,
    /// File, line and column.
    pub at: Location,
}

/// Where a camera's grid dots come from.
#[derive(Debug, Clone, PartialEq)]
pub enum GridSource {
    /// A grid picture and the anchor dot `U,V=D,H`.
    Image {
        /// The picture.
        path: PathBuf,
        /// The anchor as written.
        anchor: Located,
    },
    /// A grid-dot CSV made earlier.
    Csv(PathBuf),
}

/// One camera of an experiment.
#[derive(Debug, Clone, PartialEq)]
pub struct Camera {
    /// `camera1` or `camera2`.
    pub name: &'static str,
    /// The grid dots' source.
    pub grid: GridSource,
    /// A folder of frames or a video file.
    pub frames: PathBuf,
    /// Where `frames` sits in the file.
    pub frames_at: Location,
    /// Frame number of a video's first frame (0 unless given).
    pub first_frame: i64,
    /// Where `first_frame` sits, when given.
    pub first_frame_at: Option<Location>,
    /// The sync light's region `X,Y,W,H` as written.
    pub sync_roi: Located,
    /// The object's search region `X,Y,W,H`, when given.
    pub object_roi: Option<Located>,
}

/// A checked experiment file, every path resolved.
#[derive(Debug, Clone, PartialEq)]
pub struct Experiment {
    /// The file.
    pub path: PathBuf,
    /// The rig: a file (relative to the experiment file), or
    /// `built-in:NAME`.
    pub rig: crate::io::CalibrationSource,
    /// The simulator's case file.
    pub case: PathBuf,
    /// The output folder.
    pub output: PathBuf,
    /// Frame stride of the track.
    pub stride: u32,
    /// Both cameras' exposure, share of a frame: the sync light's
    /// switch-off is read to a fraction of a frame with it.
    pub exposure: f64,
    /// How the track stage takes the syncs.
    pub sync: SyncMode,
    /// `[track] strict_rig`: refuse a rig its grids disagree with.
    pub strict_rig: bool,
    /// The two cameras.
    pub cameras: [Camera; 2],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ExperimentToml {
    rig: PathBuf,
    case: PathBuf,
    output: Option<PathBuf>,
    camera1: Spanned<CameraToml>,
    camera2: Spanned<CameraToml>,
    #[serde(default)]
    track: TrackToml,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraToml {
    grid_image: Option<PathBuf>,
    grid_csv: Option<PathBuf>,
    anchor: Option<Spanned<String>>,
    frames: Spanned<PathBuf>,
    first_frame: Option<Spanned<i64>>,
    sync_roi: Spanned<String>,
    object_roi: Option<Spanned<String>>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct TrackToml {
    stride: Option<Spanned<u32>>,
    exposure: Option<Spanned<f64>>,
    sync: Option<Spanned<String>>,
    strict_rig: Option<bool>,
}

impl Camera {
    /// Open the camera's frames, a fault located at its `frames` (or
    /// `first_frame`, which a folder refuses) in the experiment file.
    pub fn open_frames(&self) -> Result<FrameSource, ExperimentError> {
        let source = FrameSource::open(&self.frames, self.first_frame).map_err(|e| {
            ExperimentError::Frames {
                at: Box::new(self.frames_at.clone()),
                camera: self.name,
                source: Box::new(e),
            }
        })?;
        if let (Some(at), false) = (&self.first_frame_at, source.is_video()) {
            return Err(ExperimentError::FirstFrame {
                at: Box::new(at.clone()),
                camera: self.name,
                folder: self.frames.clone(),
            });
        }
        Ok(source)
    }
}

impl Experiment {
    /// Where `output` (the output folder, relative paths taken from the
    /// current folder) lies, when outside the experiment file's folder:
    /// its absolute path with `.` and `..` resolved.
    pub fn outside_folder(&self, output: &Path) -> Option<PathBuf> {
        let base = self.path.parent().unwrap_or(Path::new(""));
        let (out, base) = (resolve_lexically(output), resolve_lexically(base));
        (!out.starts_with(&base)).then_some(out)
    }
}

/// `path` made absolute against the current folder, `.` and `..` resolved
/// by name (no link followed).
fn resolve_lexically(path: &Path) -> PathBuf {
    use std::path::Component;
    let abs = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let mut out = PathBuf::new();
    for c in abs.components() {
        match c {
            Component::ParentDir => {
                out.pop();
            }
            Component::CurDir => {}
            c => out.push(c),
        }
    }
    out
}

/// Reads and checks the experiment file at `path`.
///
/// # Errors
/// [`ExperimentError`], located in the file.
pub fn read_experiment(path: &Path) -> Result<Experiment, ExperimentError> {
    let text = read_toml_text(path)?;
    parse_experiment(path, &text)
}

/// Parses experiment `text`, named `path` (whose folder anchors relative
/// paths).
///
/// # Errors
/// As [`read_experiment`].
pub fn parse_experiment(path: &Path, text: &str) -> Result<Experiment, ExperimentError> {
    let t: ExperimentToml = parse_toml_file(path, text)?;
    if let Some((k, line)) = text
        .lines()
        .enumerate()
        .find(|(_, l)| l.contains(EDIT_MARKER))
    {
        return Err(ExperimentError::Unedited {
            at: Box::new(Location::new(
                path,
                k + 1,
                line.find(EDIT_MARKER).map_or(1, |c| c + 1),
            )),
            line: line.trim().to_string(),
        });
    }
    let base = path.parent().unwrap_or(Path::new(""));
    let at = |span: std::ops::Range<usize>| {
        let (line, column) = line_col(text, span.start);
        Location::new(path, line, column)
    };
    let located = |s: &Spanned<String>| Located {
        text: s.get_ref().clone(),
        at: at(s.span()),
    };
    let camera = |name: &'static str, c: &Spanned<CameraToml>| -> Result<Camera, ExperimentError> {
        let fault = |why| ExperimentError::Grid {
            at: Box::new(at(c.span())),
            camera: name,
            why,
        };
        let v = c.get_ref();
        let grid = match (&v.grid_image, &v.grid_csv, &v.anchor) {
            (Some(img), None, Some(anchor)) => GridSource::Image {
                path: base.join(img),
                anchor: located(anchor),
            },
            (Some(_), None, None) => return Err(fault("grid_image needs anchor = \"U,V=D,H\"")),
            (None, Some(csv), _) => GridSource::Csv(base.join(csv)),
            (Some(_), Some(_), _) => return Err(fault("give grid_image or grid_csv, not both")),
            (None, None, _) => {
                return Err(fault(
                    "give grid_image (with anchor) or grid_csv for the grid dots",
                ))
            }
        };
        Ok(Camera {
            name,
            grid,
            frames: base.join(v.frames.get_ref()),
            frames_at: at(v.frames.span()),
            first_frame: v.first_frame.as_ref().map_or(0, |f| *f.get_ref()),
            first_frame_at: v.first_frame.as_ref().map(|f| at(f.span())),
            sync_roi: located(&v.sync_roi),
            object_roi: v.object_roi.as_ref().map(located),
        })
    };
    let stride = match &t.track.stride {
        Some(s) if *s.get_ref() == 0 => {
            return Err(ExperimentError::Stride {
                at: Box::new(at(s.span())),
            })
        }
        Some(s) => *s.get_ref(),
        None => 1,
    };
    let exposure = match &t.track.exposure {
        Some(e) if !(*e.get_ref() > 0.0 && *e.get_ref() <= 1.0) => {
            return Err(ExperimentError::Exposure {
                at: Box::new(at(e.span())),
                value: *e.get_ref(),
            })
        }
        Some(e) => *e.get_ref(),
        None => DEFAULT_EXPOSURE,
    };
    let sync = match &t.track.sync {
        None => SyncMode::default(),
        Some(v) => match SyncMode::NAMES.iter().position(|n| n == v.get_ref()) {
            Some(0) => SyncMode::Light,
            Some(1) => SyncMode::Refine,
            Some(_) => SyncMode::Genlocked,
            None => {
                return Err(ExperimentError::SyncMode {
                    at: Box::new(at(v.span())),
                    value: v.get_ref().clone(),
                })
            }
        },
    };
    Ok(Experiment {
        path: path.to_path_buf(),
        rig: match t.rig.to_str().map(crate::io::parse_source) {
            Some(Ok(crate::io::CalibrationSource::Builtin(b))) => {
                crate::io::CalibrationSource::Builtin(b)
            }
            _ => crate::io::CalibrationSource::File(base.join(&t.rig)),
        },
        case: base.join(&t.case),
        output: base.join(t.output.as_deref().unwrap_or(Path::new(DEFAULT_OUTPUT_DIR))),
        stride,
        exposure,
        sync,
        strict_rig: t.track.strict_rig.unwrap_or(false),
        cameras: [
            camera("camera1", &t.camera1)?,
            camera("camera2", &t.camera2)?,
        ],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = "rig = \"rig.toml\"\ncase = \"case.toml\"\n[camera1]\ngrid_image = \"g1.png\"\nanchor = \"1,2=0.1,0.2\"\nframes = \"f1\"\nsync_roi = \"1,1,4,4\"\n[camera2]\ngrid_csv = \"g2.csv\"\nframes = \"v2.mp4\"\nfirst_frame = 12\nsync_roi = \"1,1,4,4\"\nobject_roi = \"0,10,50,40\"\n";

    #[test]
    fn paths_resolve_against_the_file() {
        let e = parse_experiment(Path::new("lab/exp.toml"), GOOD).unwrap();
        assert_eq!(e.rig.path(), Some(Path::new("lab/rig.toml")));
        // A shipped rig is named like every other calibration input.
        let b = parse_experiment(
            Path::new("lab/exp.toml"),
            &GOOD.replace("rig = \"rig.toml\"", "rig = \"built-in:rig\""),
        )
        .unwrap();
        assert_eq!(b.rig, crate::io::parse_source("built-in:rig").unwrap());
        assert_eq!(e.output, Path::new("lab/process-output"));
        assert_eq!(e.cameras[1].grid, GridSource::Csv("lab/g2.csv".into()));
        assert_eq!(e.cameras[1].first_frame, 12);
        let GridSource::Image { anchor, .. } = &e.cameras[0].grid else {
            panic!("{:?}", e.cameras[0].grid);
        };
        assert_eq!((anchor.at.line, anchor.at.column), (5, 10));
        assert_eq!(e.stride, 1);
        assert_eq!((e.exposure, e.sync), (DEFAULT_EXPOSURE, SyncMode::Light));
        for (i, name) in SyncMode::NAMES.iter().enumerate() {
            let t = format!("{GOOD}[track]\nexposure = 0.5\nsync = \"{name}\"\n");
            let e = parse_experiment(Path::new("x.toml"), &t).unwrap();
            assert_eq!(
                (e.exposure, e.sync.name(), e.sync as usize),
                (0.5, *name, i)
            );
        }
    }

    #[test]
    fn faults_are_located() {
        let missing = GOOD.split("[camera2]").next().unwrap();
        let e = parse_experiment(Path::new("x.toml"), missing).unwrap_err();
        assert!(e.to_string().contains("missing field `camera2`"), "{e}");
        let e = parse_experiment(Path::new("x.toml"), &GOOD.replace("anchor", "anker"))
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("x.toml:5:1") && e.contains("unknown field `anker`"),
            "{e}"
        );
        let no_anchor = GOOD.replace("anchor = \"1,2=0.1,0.2\"\n", "");
        let e = parse_experiment(Path::new("x.toml"), &no_anchor)
            .unwrap_err()
            .to_string();
        assert!(e.contains("[camera1] grid_image needs anchor"), "{e}");
        let marked = GOOD.replace(
            "anchor = \"1,2=0.1,0.2\"\n",
            "anchor = \"1,2=0.1,0.2\"  # EDIT: one dot of your grid\n",
        );
        let e = parse_experiment(Path::new("x.toml"), &marked)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("x.toml:5:25: still marked \"# EDIT\""), "{e}");
        let e = parse_experiment(Path::new("x.toml"), &format!("{GOOD}[track]\nstride = 0\n"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("x.toml:15:10"), "{e}");
        let e = parse_experiment(
            Path::new("x.toml"),
            &format!("{GOOD}[track]\nexposure = 1.5\n"),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("x.toml:15:12") && e.contains("in (0, 1]"), "{e}");
        let e = parse_experiment(
            Path::new("x.toml"),
            &format!("{GOOD}[track]\nsync = \"both\"\n"),
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("x.toml:15:8") && e.contains("\"genlocked\""),
            "{e}"
        );
    }
}
