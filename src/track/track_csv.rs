//! Track CSV (docs/design.md §3), written by `track` (and later `simulate`), read by
//! `validate-stereo` and comparisons.
//!
//! Columns, vortex frame: `time_s,frame,x_m,y_m,z_m,radius_m,theta_rad,
//! radial_location_m,vx_mps,vy_mps,vz_mps,speed_mps`, then for stereo tracks
//! `miss_mm,z_spread_mm,outside_grid,outside_cells,gap_before,pairing`,
//! `sigma_x_mm,sigma_y_mm,sigma_z_mm,sigma_radial_location_mm`.
//! `z_spread_mm` is empty unless the study's closed form was used;
//! `outside_cells` is the larger of the two cameras' distances outside their
//! grid cells, in cells; `pairing` says how the camera-2 pixel was found
//! ([`PairKind`]); the sigmas are the propagated standard uncertainties,
//! empty when no pixel sigma is known.
//!
//! Reading goes through the crate's one CSV reader ([`crate::io::csv`]). Rows are
//! written with `write!` rather than `csv::Writer`: `track` streams a row per
//! frame, and on `csv::Writer` with serde rows `bench stereo`'s streamed
//! track fell from about 444k to 129k frames/s (the fields are plain numbers
//! and booleans, so no quoting is ever needed).

use crate::io::csv::{CsvError, CsvReader, Finite};
use crate::Vec3;
use serde::Deserialize;
use std::io::{Read, Write};
use std::path::Path;

/// Columns every track has.
pub const TRACK_COLUMNS: [&str; 12] = [
    "time_s",
    "frame",
    "x_m",
    "y_m",
    "z_m",
    "radius_m",
    "theta_rad",
    "radial_location_m",
    "vx_mps",
    "vy_mps",
    "vz_mps",
    "speed_mps",
];

/// Columns stereo tracks add.
pub const STEREO_COLUMNS: [&str; 10] = [
    "miss_mm",
    "z_spread_mm",
    "outside_grid",
    "outside_cells",
    "gap_before",
    "pairing",
    "sigma_x_mm",
    "sigma_y_mm",
    "sigma_z_mm",
    "sigma_radial_location_mm",
];

/// The `outside_grid` values the writer writes.
pub const OUTSIDE_GRID_VALUES: [&str; 2] = ["true", "false"];

/// Whether `name` is a column of the track format ([`TRACK_COLUMNS`],
/// [`STEREO_COLUMNS`]).
pub fn is_track_column(name: &str) -> bool {
    TRACK_COLUMNS.contains(&name) || STEREO_COLUMNS.contains(&name)
}

/// Check `text` in track column `name` against the values the writer
/// writes there (`outside_grid`: true or false; `pairing`: a
/// [`PairKind`] name); `Err` gives the values accepted. Other columns
/// are numbers, checked where they are read.
pub fn check_track_value(name: &str, text: &str) -> Result<(), &'static str> {
    match name {
        "outside_grid" if !OUTSIDE_GRID_VALUES.contains(&text) => Err("true, false"),
        "pairing" if !PairKind::ALL.iter().any(|k| k.name() == text) => {
            Err("exact, cubic, quadratic")
        }
        _ => Ok(()),
    }
}

/// How a row's camera-2 pixel was found (the `pairing` column).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PairKind {
    /// Camera 2 exposed a frame at the camera-1 instant (whole-frame offset).
    #[default]
    Exact,
    /// Cubic through the four camera-2 frames around the instant.
    Cubic,
    /// Quadratic through three camera-2 frames around the instant (next to
    /// the end of the log or a gap).
    Quadratic,
}

impl PairKind {
    /// Every kind, in column-value order.
    pub const ALL: [PairKind; 3] = [PairKind::Exact, PairKind::Cubic, PairKind::Quadratic];

    /// The `pairing` column value.
    pub fn name(self) -> &'static str {
        match self {
            PairKind::Exact => "exact",
            PairKind::Cubic => "cubic",
            PairKind::Quadratic => "quadratic",
        }
    }
}

/// Standard uncertainties of a stereo point, propagated from its pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointSigma {
    /// Per axis (x, y, z), mm.
    pub xyz_mm: [f64; 3],
    /// Of the radial location `|p|`, mm.
    pub radial_location_mm: f64,
}

impl PointSigma {
    /// From a covariance `c` (m^2) of the point `p` (vortex frame, m).
    pub fn of(c: &crate::Mat3, p: Vec3) -> Self {
        let g = p / p.norm().max(f64::MIN_POSITIVE);
        PointSigma {
            xyz_mm: [0, 1, 2].map(|k| c[(k, k)].max(0.0).sqrt() * 1e3),
            radial_location_mm: (g.transpose() * c * g)[(0, 0)].max(0.0).sqrt() * 1e3,
        }
    }
}

/// What stereo reconstruction adds to a track row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StereoCols {
    /// Closest distance between the two rays, mm.
    pub miss_mm: f64,
    /// `z1 - z2` of the study's closed form, mm (None for the midpoint method).
    pub z_spread_mm: Option<f64>,
    /// A pixel of this frame lay outside the grid cells of its camera.
    pub outside_grid: bool,
    /// The larger distance of the two pixels outside their grid cells, cells
    /// (0 inside).
    pub outside_cells: f64,
    /// The frame expected before this one (at the stride) is missing.
    pub gap_before: bool,
    /// How the camera-2 pixel was found.
    pub pairing: PairKind,
    /// Propagated uncertainty (None when no pixel sigma is known).
    pub sigma: Option<PointSigma>,
}

/// One row of a track.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackRow {
    /// Time since the track's time zero, s.
    pub time_s: f64,
    /// Camera-1 frame number (None for simulated rows).
    pub frame: Option<i64>,
    /// Position, vortex frame, m.
    pub position_m: Vec3,
    /// Velocity, vortex frame, m/s.
    pub velocity_mps: Vec3,
    /// Stereo columns, for measured tracks.
    pub stereo: Option<StereoCols>,
}

// Rows are formatted straight into the caller's writer rather than through
// `csv::Writer`: pre-formatting every float costs `track` about half its
// streaming speed as `bench stereo` measures it (its `io::sink` skips
// formatting), and the bytes are the same either way.

/// Write the header; `stereo` adds [`STEREO_COLUMNS`].
pub fn write_track_header(w: &mut dyn Write, stereo: bool) -> std::io::Result<()> {
    let mut cols: Vec<&str> = TRACK_COLUMNS.to_vec();
    if stereo {
        cols.extend_from_slice(&STEREO_COLUMNS);
    }
    writeln!(w, "{}", cols.join(","))
}

/// Write one row (derived columns computed here).
pub fn write_track_row(w: &mut dyn Write, r: &TrackRow) -> std::io::Result<()> {
    let [x, y, z]: [f64; 3] = r.position_m.into();
    let radius = x.hypot(y);
    let theta = y.atan2(x);
    let radial = radius.hypot(z);
    let [vx, vy, vz]: [f64; 3] = r.velocity_mps.into();
    let frame = r.frame.map(|f| f.to_string()).unwrap_or_default();
    write!(
        w,
        "{:.6},{},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.5},{:.5},{:.5},{:.5}",
        r.time_s,
        frame,
        x,
        y,
        z,
        radius,
        theta,
        radial,
        vx,
        vy,
        vz,
        r.velocity_mps.norm()
    )?;
    if let Some(s) = r.stereo {
        let spread = s.z_spread_mm.map(|v| format!("{v:.4}")).unwrap_or_default();
        write!(
            w,
            ",{:.4},{},{},{:.3},{},{}",
            s.miss_mm,
            spread,
            s.outside_grid,
            s.outside_cells,
            s.gap_before,
            s.pairing.name()
        )?;
        match s.sigma {
            Some(p) => write!(
                w,
                ",{:.4},{:.4},{:.4},{:.4}",
                p.xyz_mm[0], p.xyz_mm[1], p.xyz_mm[2], p.radial_location_mm
            )?,
            None => write!(w, ",,,,")?,
        }
    }
    writeln!(w)
}

/// A point read back from a track file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackPoint {
    /// Time, s.
    pub time_s: f64,
    /// Position, vortex frame, m.
    pub position_m: Vec3,
}

/// Read `time_s,x_m,y_m,z_m` from a track file (other columns allowed).
pub fn read_track_points(path: &Path) -> Result<Vec<TrackPoint>, CsvError> {
    parse_track_points(CsvReader::open(path, &NEEDED, true)?)
}

/// Read track points from any reader (named `path` in errors).
pub fn parse_track_points_from(
    path: &Path,
    reader: impl Read,
) -> Result<Vec<TrackPoint>, CsvError> {
    parse_track_points(CsvReader::from_reader(path, reader, &NEEDED, true)?)
}

const NEEDED: [&str; 4] = ["time_s", "x_m", "y_m", "z_m"];

/// The columns of a track that are read back.
#[derive(Deserialize)]
struct PointIn {
    time_s: Finite,
    x_m: Finite,
    y_m: Finite,
    z_m: Finite,
}

fn parse_track_points<R: Read>(mut r: CsvReader<R>) -> Result<Vec<TrackPoint>, CsvError> {
    let mut pts = Vec::new();
    while let Some(p) = r.next_row::<PointIn>()? {
        pts.push(TrackPoint {
            time_s: p.time_s.0,
            position_m: Vec3::new(p.x_m.0, p.y_m.0, p.z_m.0),
        });
    }
    if pts.is_empty() {
        return Err(CsvError::NoRows {
            path: r.path().to_path_buf(),
        });
    }
    Ok(pts)
}
