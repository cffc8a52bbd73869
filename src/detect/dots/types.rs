//! Public types of the grid-dot detector: options, results, errors.

use crate::value_text::show_fixed;
use std::fmt;

pub use super::mask::MAX_INTEGRAL_PIXELS;

/// Default lattice spacing, m (the study's grid: 0.127 m = 5 in).
pub const DEFAULT_SPACING_M: f64 = 0.127;
/// Default minimum roundness (see [`Blob::roundness`]).
pub const DEFAULT_MIN_ROUNDNESS: f64 = 0.5;
/// Default threshold offset, grey levels below the local mean.
pub const DEFAULT_THRESHOLD_OFFSET: f64 = 10.0;
/// Default minimum area = this fraction of the median blob area.
pub const DEFAULT_MIN_AREA_FRACTION: f64 = 0.25;
/// Default maximum area = this multiple of the median blob area.
pub const DEFAULT_MAX_AREA_FACTOR: f64 = 4.0;
/// Components smaller than this many pixels are noise: dropped silently
/// (counted in [`GridDetection::components`], not listed as rejected).
pub const NOISE_AREA_PX: u32 = 5;
/// Fewest accepted dots for a lattice.
pub const MIN_DOTS: usize = 4;
/// Smallest image side accepted, px.
pub const MIN_IMAGE_SIDE_PX: u32 = 8;
/// Most pixels accepted in one image (the label image counts in `u32`).
pub const MAX_IMAGE_PIXELS: u64 = u32::MAX as u64;

/// Settings of [`super::detect_grid`] / [`super::find_dot_centres`].
#[derive(Debug, Clone, PartialEq)]
pub struct GridDetectOptions {
    /// Lattice spacing of the dots, m. Default [`DEFAULT_SPACING_M`].
    pub spacing_m: f64,
    /// Pixel `(u, v)` near the anchor dot. Default `[0, 0]`; set it: the anchor
    /// must lie within one lattice spacing of a placed dot.
    pub anchor_px: [f64; 2],
    /// Grid coordinates `(d, h)` of the anchor dot, m. Default `[0, 0]`.
    pub anchor_grid_m: [f64; 2],
    /// Minimum blob area, px. `None` (default): [`DEFAULT_MIN_AREA_FRACTION`]
    /// of the median area of the round, not-border blobs.
    pub min_area_px: Option<f64>,
    /// Maximum blob area, px. `None` (default): [`DEFAULT_MAX_AREA_FACTOR`]
    /// times that median.
    pub max_area_px: Option<f64>,
    /// Minimum roundness in `[0, 1]`. Default [`DEFAULT_MIN_ROUNDNESS`].
    pub min_roundness: f64,
    /// Side of the local-mean window, px (made odd). `None` (default): five
    /// typical dot diameters, estimated from a global Otsu pre-pass (at least
    /// 15 px; an eighth of the shorter side if the pre-pass finds nothing).
    pub threshold_window_px: Option<u32>,
    /// A pixel is dark when it is this many grey levels below its local mean.
    /// Default [`DEFAULT_THRESHOLD_OFFSET`].
    pub threshold_offset: f64,
}

impl Default for GridDetectOptions {
    fn default() -> Self {
        Self {
            spacing_m: DEFAULT_SPACING_M,
            anchor_px: [0.0, 0.0],
            anchor_grid_m: [0.0, 0.0],
            min_area_px: None,
            max_area_px: None,
            min_roundness: DEFAULT_MIN_ROUNDNESS,
            threshold_window_px: None,
            threshold_offset: DEFAULT_THRESHOLD_OFFSET,
        }
    }
}

/// One accepted dot before lattice ordering.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Blob {
    /// Sub-pixel centre `u`, px.
    pub u_px: f64,
    /// Sub-pixel centre `v`, px.
    pub v_px: f64,
    /// Number of dark pixels.
    pub area_px: f64,
    /// Roundness in `[0, 1]`: the smaller of the moment-ellipse axis ratio and
    /// the fill score (area over moment-ellipse area, folded to `<= 1`).
    pub roundness: f64,
}

/// A placed dot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DetectedDot {
    /// Grid coordinate `d` (to the right), m.
    pub d_m: f64,
    /// Grid coordinate `h` (upward), m.
    pub h_m: f64,
    /// Sub-pixel centre `u`, px.
    pub u_px: f64,
    /// Sub-pixel centre `v`, px.
    pub v_px: f64,
    /// Lattice column (grows to the right).
    pub column: i32,
    /// Lattice row (grows upward).
    pub row: i32,
    /// Number of dark pixels.
    pub area_px: f64,
}

/// Why a blob is not among the placed dots.
#[derive(Debug, Clone, PartialEq)]
pub enum RejectReason {
    /// The blob touches the image border (its centre would be biased).
    TouchesBorder,
    /// Area below the minimum.
    TooSmall {
        /// Area, px.
        area_px: f64,
        /// Minimum, px.
        min_px: f64,
    },
    /// Area above the maximum.
    TooLarge {
        /// Area, px.
        area_px: f64,
        /// Maximum, px.
        max_px: f64,
    },
    /// Not round enough.
    NotRound {
        /// Roundness found.
        roundness: f64,
    },
    /// No usable weighted centre (flat background around it).
    NoCentre,
    /// The lattice growth never predicted a lattice node at this dot.
    NotOnLattice,
    /// Two dots matched the same predicted node: neither was placed there.
    Ambiguous,
    /// Placed, then removed: off the affine fit of its lattice neighbours.
    Inconsistent,
}

impl fmt::Display for RejectReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::TouchesBorder => write!(f, "touches the image border"),
            Self::TooSmall { area_px, min_px } => {
                write!(f, "too small ({area_px:.0} px < {min_px:.0} px)")
            }
            Self::TooLarge { area_px, max_px } => {
                write!(f, "too large ({area_px:.0} px > {max_px:.0} px)")
            }
            Self::NotRound { roundness } => write!(f, "not round (roundness {roundness:.2})"),
            Self::NoCentre => write!(f, "no usable weighted centre"),
            Self::NotOnLattice => write!(f, "not reached by the lattice"),
            Self::Ambiguous => write!(f, "ambiguous lattice match"),
            Self::Inconsistent => write!(f, "inconsistent with its lattice neighbours"),
        }
    }
}

/// A blob that was not placed, with where it is and why.
#[derive(Debug, Clone, PartialEq)]
pub struct Rejected {
    /// Centre `u`, px (binary centroid for blobs rejected before step 4).
    pub u_px: f64,
    /// Centre `v`, px.
    pub v_px: f64,
    /// Why.
    pub reason: RejectReason,
}

/// Result of [`super::detect_grid`].
#[derive(Debug, Clone, PartialEq)]
pub struct GridDetection {
    /// Placed dots, sorted by row then column.
    pub dots: Vec<DetectedDot>,
    /// Blobs not placed (filtered out or not on the lattice).
    pub rejected: Vec<Rejected>,
    /// Number of connected dark components found (noise included).
    pub components: usize,
    /// Median distance between lattice neighbours, px.
    pub spacing_px_median: f64,
    /// Threshold window used, px.
    pub threshold_window_px: u32,
    /// Index into `dots` of the anchor dot.
    pub anchor_index: usize,
}

/// Errors of the grid detector.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DetectGridError {
    /// The image is smaller than [`MIN_IMAGE_SIDE_PX`] on a side.
    #[error("image too small ({width}x{height} px)")]
    ImageTooSmall {
        /// Width, px.
        width: u32,
        /// Height, px.
        height: u32,
    },
    /// The image has 2^32 pixels or more (the label image counts in `u32`).
    #[error("image too large ({width}x{height} px): at most {max_px} px")]
    ImageTooLarge {
        /// Width, px.
        width: u32,
        /// Height, px.
        height: u32,
        /// Largest accepted pixel count.
        max_px: u64,
    },
    /// The picture is so wide that one threshold band (a row padded by the
    /// window) exceeds the integral-image limit, [`MAX_INTEGRAL_PIXELS`].
    #[error("threshold window of {window_px} px too large for a {width} px wide image: one band would exceed {max_px} px")]
    WindowTooLarge {
        /// Image width, px.
        width: u32,
        /// Threshold window side, px.
        window_px: u32,
        /// Most pixels thresholded in one piece.
        max_px: u64,
    },
    /// An option is out of range.
    #[error("invalid option: {why}")]
    InvalidOptions {
        /// What is wrong.
        why: String,
    },
    /// Fewer round dots than needed.
    #[error("too few dots: found {found}, need at least {needed}")]
    TooFewDots {
        /// Accepted dots.
        found: usize,
        /// Needed.
        needed: usize,
    },
    /// The dots do not form a lattice.
    #[error("no lattice: {why}")]
    NoLattice {
        /// What failed.
        why: String,
    },
    /// No placed dot lies within half a lattice spacing of the anchor
    /// pixel ([`super::ANCHOR_MAX_OF_SPACING`]).
    #[error("anchor ({}, {}) px is {} px from the nearest placed dot, at ({}, {}) px (max {max_px:.1} px, half the grid's spacing): give the pixel of the dot whose grid coordinates --anchor names", show_fixed(*u, 1), show_fixed(*v, 1), show_fixed(*distance_px, 1), show_fixed(nearest[0], 1), show_fixed(nearest[1], 1))]
    AnchorOutside {
        /// Anchor `u`, px.
        u: f64,
        /// Anchor `v`, px.
        v: f64,
        /// The nearest placed dot's pixel.
        nearest: [f64; 2],
        /// Distance to the nearest placed dot, px.
        distance_px: f64,
        /// Largest accepted distance, px.
        max_px: f64,
    },
}

crate::error::input_fault_always!(DetectGridError);

/// A placed dot is a row of the grid-dot file (`d_m,h_m,u_px,v_px`).
impl From<DetectedDot> for crate::gridmap::GridDot {
    fn from(d: DetectedDot) -> Self {
        crate::gridmap::GridDot {
            d_m: d.d_m,
            h_m: d.h_m,
            u_px: d.u_px,
            v_px: d.v_px,
        }
    }
}
