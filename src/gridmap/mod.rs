//! Pixel-to-grid mapping for one camera (study section 2.1.2, docs/design.md §4).
//!
//! Each camera films the flat background grid: dark dots on a square lattice
//! (0.127 m in the study). The study read an object's grid coordinates off the
//! film by hand, interpolating between the dots around it; this module does
//! that reading numerically. Given the dots' grid coordinates `(d, h)` (m,
//! `d` along the baseline, `h` up) and their pixels `(u, v)` (`v` down), a
//! [`GridMapper`] turns any pixel into grid coordinates:
//!
//! * **Hybrid map** ([`MapMode::Hybrid`], the default). Inside the complete
//!   cells, the local map below; outside them, the camera's lens model
//!   ([`lens`], fitted to the dots with the camera centre from the rig),
//!   blended into the local map over one cell (`hybrid`). Without a lens
//!   model (no camera centre given, or too few dots) the global homography
//!   serves outside, as in the local map.
//! * **Local map** ([`MapMode::Local`]). The pixel's cell (the
//!   quadrilateral of dots `(i, j)`, `(i+1, j)`, `(i+1, j+1)`, `(i, j+1)`) is
//!   found and its own homography, fitted exactly to its four corners, maps
//!   it. Lens distortion (barrel, `k1 ~ -0.08`) bends the dot rows, so a
//!   single homography is off by millimetres, tens of them toward the image
//!   corners (45 mm max, 13 mm RMS on the synthetic study camera), while a
//!   cell's map is off only by the distortion's curvature within one cell
//!   (`O(s^2)`, about 0.04 px or 0.1 mm at worst). On top of the plain cell
//!   map a residual correction is applied: the tensor-product cubic through
//!   the residuals of the surrounding 4 x 4 dots (smaller stencils at edges
//!   and holes), zero at the four corners so the map stays exact there. On
//!   noise-free distorted synthetic data it lowers the interior error about
//!   15x (max) to 35x (RMS); once dot centroids carry noise of about 0.1 px
//!   the noise dominates and both maps are equally good. Pixels in no
//!   complete cell (outside the dots, or in a hole left by missing dots) fall
//!   back to the global homography.
//! * **Global map** ([`MapMode::Global`]). One Hartley-normalised DLT
//!   homography fitted by least squares to all dots.
//! * **Lens map** ([`MapMode::Lens`]). The lens model everywhere (global
//!   homography without one), for comparison.
//!
//! In every mode a pixel in no complete cell is flagged
//! [`GridPoint::outside_grid`], with its distance from the nearest cell.
//!
//! The lattice (spacing, origin, index of every dot) is inferred from the
//! grid coordinates; missing dots and irregular outlines (composited grids,
//! L shapes) are fine, and only cells with all four corners count. Dots are
//! snapped to their lattice points (they must lie within 1% of the spacing).
//! [`GridMapper::report`] gives the honest accuracy figures: a leave-one-out
//! residual and the global homography's residual (see [`CalibrationReport`]).
//!
//! Callers own reading the grid file ([`crate::io`]), choosing the mode, and
//! deciding what to do with points outside the grid.

use crate::value_text::show_value;
mod cells;
mod correction;
pub mod grid_csv;
pub mod homography;
mod hybrid;
mod jacobian;
mod lattice;
pub mod lens;
mod loo;
pub mod report_text;

#[cfg(test)]
mod proptests;
#[cfg(test)]
mod testcam;
#[cfg(test)]
mod tests;

use thiserror::Error;

pub use cells::{INSIDE_TOL, MAX_WALK_STEPS, MIN_CORNER_SINE};
pub use correction::CORRECTION_MAX_RESIDUAL_FRACTION;
pub use grid_csv::{read_grid_dots, write_grid_dots, write_grid_dots_in};
pub use homography::Homography;
pub use hybrid::{BLEND_CELLS, LENS_TRUST_FLOOR_MM, UNTRUSTED_LENS_RATIO};
pub use jacobian::JACOBIAN_STEP_PX;
pub use lattice::{CLUSTER_TOL_M, LATTICE_TOL_FRACTION, MAX_LATTICE_POINTS};
pub use lens::{LensError, LensFit, LensModel};
pub use loo::MIN_LOO_NEIGHBOURS;

use cells::CellGrid;
use lattice::Lattice;

/// One grid dot: its grid coordinates and its pixel in one camera.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridDot {
    /// Grid coordinate along the baseline, m.
    pub d_m: f64,
    /// Grid coordinate upward, m.
    pub h_m: f64,
    /// Pixel column (rightward).
    pub u_px: f64,
    /// Pixel row (downward).
    pub v_px: f64,
}

/// Which map turns a pixel into grid coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MapMode {
    /// The local map inside the cells, the lens model outside, blended
    /// across one cell.
    #[default]
    Hybrid,
    /// Local projective map of the containing cell (with its residual
    /// correction), global homography outside every cell.
    Local,
    /// The global normalised-DLT homography everywhere.
    Global,
    /// The fitted lens model everywhere.
    Lens,
}

/// A pixel mapped onto the grid plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridPoint {
    /// Grid coordinate along the baseline, m.
    pub d_m: f64,
    /// Grid coordinate upward, m.
    pub h_m: f64,
    /// True when the pixel lies in no complete grid cell.
    pub outside_grid: bool,
    /// Distance from the nearest complete cell, in cells (0 inside).
    pub outside_cells: f64,
}

/// Errors of building or using a grid map.
#[derive(Debug, Error, PartialEq)]
pub enum GridError {
    /// Fewer dots than a homography needs.
    #[error("{count} grid dots given; at least 4 are needed")]
    TooFewDots {
        /// Dots given.
        count: usize,
    },
    /// A dot's grid coordinates are off the square lattice.
    #[error(
        "grid dot at d = {d_m} m, h = {h_m} m is more than 1% of the spacing \
         ({spacing_m} m, the smallest gap between grid coordinates) from a lattice point; \
         grid coordinates must lie on one square lattice"
    )]
    NotALattice {
        /// The dot's `d`, m.
        d_m: f64,
        /// The dot's `h`, m.
        h_m: f64,
        /// Inferred spacing, m.
        spacing_m: f64,
    },
    /// Two dots share one lattice point.
    #[error("two grid dots share the lattice point of d = {} m, h = {} m", show_value(*d_m), show_value(*h_m))]
    DuplicateDot {
        /// The second dot's `d`, m.
        d_m: f64,
        /// The second dot's `h`, m.
        h_m: f64,
    },
    /// No four dots form a usable cell.
    #[error(
        "the {dots} grid dots do not form a mesh: no four dots sit at the corners of one \
         lattice cell with a convex, correctly oriented pixel quadrilateral"
    )]
    NoCells {
        /// Dots given.
        dots: usize,
    },
    /// A dot (or point) has a NaN or infinite coordinate.
    #[error("grid dot #{index} (0-based) has a non-finite coordinate")]
    NonFinite {
        /// Index of the first bad dot or point.
        index: usize,
    },
    /// The dots cannot determine a homography.
    #[error("degenerate grid: {what}")]
    Degenerate {
        /// What is degenerate.
        what: &'static str,
    },
    /// The dots' grid coordinates span too large a lattice.
    #[error(
        "the grid dots span a lattice of {columns} x {rows} points (more than {max}); \
         the spacing inferred from the closest dots is far too small for their extent",
        max = MAX_LATTICE_POINTS
    )]
    LatticeTooLarge {
        /// Lattice columns (saturated).
        columns: usize,
        /// Lattice rows (saturated).
        rows: usize,
    },
    /// A pixel maps to infinity (on the homography's horizon) or to a
    /// non-finite point, e.g. a NaN pixel.
    #[error("pixel ({}, {}) maps to infinity or to a non-finite grid point", show_value(*u_px), show_value(*v_px))]
    AtInfinity {
        /// Pixel column.
        u_px: f64,
        /// Pixel row.
        v_px: f64,
    },
}

crate::error::input_fault_always!(GridError);

/// Calibration summary of one camera's grid.
#[derive(Debug, Clone, PartialEq)]
pub struct CalibrationReport {
    /// Dots in the grid.
    pub dot_count: usize,
    /// Usable cells (four corners, convex pixel quadrilateral).
    pub cell_count: usize,
    /// Cells with four corners skipped as non-convex, folded or degenerate.
    pub skipped_cells: usize,
    /// Inferred lattice spacing, m.
    pub spacing_m: f64,
    /// Dots that took part in the leave-one-out figure (those with at least
    /// 4 of their 8 lattice neighbours, 4 of them in general position).
    pub loo_count: usize,
    /// Leave-one-out RMS residual, mm: each dot predicted by a least-squares
    /// homography fitted to its lattice neighbours only. The neighbourhood is
    /// twice the cell size, so this overstates the error of the full-density
    /// cell map (interpolation error scales like spacing^2 for smooth
    /// distortion), and it ignores the cell map's residual correction. 0 when
    /// `loo_count` is 0.
    pub loo_rms_mm: f64,
    /// Leave-one-out max residual, mm (0 when `loo_count` is 0).
    pub loo_max_mm: f64,
    /// RMS residual of the global homography on all dots (in-sample), mm.
    pub global_rms_mm: f64,
    /// Max residual of the global homography on all dots, mm.
    pub global_max_mm: f64,
    /// The fitted lens model and its residuals, or why there is none.
    pub lens: Result<LensFit, LensError>,
    /// Where the grid alone puts the camera (free-centre resection,
    /// [`lens::resection`]), or why there is no estimate (no lens model).
    pub resection: Result<lens::Resection, LensError>,
}

/// A camera's pixel-to-grid map. Immutable after [`GridMapper::build`];
/// `Send + Sync`, and [`GridMapper::map`] allocates nothing.
#[derive(Debug, Clone)]
pub struct GridMapper {
    global: Homography,
    cells: CellGrid,
    lens: Result<LensFit, LensError>,
    report: CalibrationReport,
}

impl GridMapper {
    /// Build the map from a camera's grid dots.
    ///
    /// Errors: [`GridError::TooFewDots`], [`GridError::NonFinite`],
    /// [`GridError::NotALattice`], [`GridError::DuplicateDot`],
    /// [`GridError::LatticeTooLarge`], [`GridError::Degenerate`] (global
    /// homography), [`GridError::NoCells`].
    /// It has no lens model ([`LensError::NoCentre`]); see
    /// [`GridMapper::build_for_camera`].
    pub fn build(dots: &[GridDot]) -> Result<Self, GridError> {
        Self::build_with(dots, true, None)
    }

    /// [`GridMapper::build`], plus the lens model of a camera whose
    /// projection centre is `centre_m` (rig frame, m) in front of the grid
    /// plane `y = grid_distance_m`. A lens fit that fails is no error: the
    /// map works without it and [`GridMapper::lens`] says why.
    pub fn build_for_camera(
        dots: &[GridDot],
        centre_m: crate::Vec3,
        grid_distance_m: f64,
    ) -> Result<Self, GridError> {
        Self::build_with(dots, true, Some((centre_m, grid_distance_m)))
    }

    /// [`GridMapper::build`] with the cell maps' residual correction on or
    /// off (off: the plain four-corner cell maps).
    pub(crate) fn build_with(
        dots: &[GridDot],
        correct: bool,
        camera: Option<(crate::Vec3, f64)>,
    ) -> Result<Self, GridError> {
        let lattice = Lattice::infer(dots)?;
        let pixels: Vec<[f64; 2]> = dots.iter().map(|g| [g.u_px, g.v_px]).collect();
        let global = Homography::fit_dlt(&pixels, &lattice.dot_coords())?;
        let global_res = loo::global_residuals(&global, &lattice, &pixels)?;
        let cells = CellGrid::build(&lattice, &pixels, &global, correct);
        if cells.len() == 0 {
            return Err(GridError::NoCells { dots: dots.len() });
        }
        let loo = loo::leave_one_out(&lattice, &pixels);
        let lens = match camera {
            Some((c, l)) => lens::fit_lens(dots, &global, c, l),
            None => Err(LensError::NoCentre),
        };
        let resection = match &lens {
            Ok(l) => lens::resect_camera(dots, &l.model),
            Err(e) => Err(e.clone()),
        };
        let report = CalibrationReport {
            dot_count: dots.len(),
            cell_count: cells.len(),
            skipped_cells: cells.skipped,
            spacing_m: lattice.s,
            loo_count: loo.count,
            loo_rms_mm: loo.rms_mm,
            loo_max_mm: loo.max_mm,
            global_rms_mm: global_res.rms_mm,
            global_max_mm: global_res.max_mm,
            lens: lens.clone(),
            resection,
        };
        Ok(GridMapper {
            global,
            cells,
            lens,
            report,
        })
    }

    /// Map one pixel to grid coordinates.
    ///
    /// Errors: [`GridError::AtInfinity`] when the pixel is on (or numerically
    /// at) the global homography's horizon, or the result is not finite
    /// (e.g. a NaN pixel).
    #[inline]
    pub fn map(&self, mode: MapMode, u_px: f64, v_px: f64) -> Result<GridPoint, GridError> {
        let p = [u_px, v_px];
        let g = self
            .global
            .apply(p)
            .ok_or(GridError::AtInfinity { u_px, v_px })?;
        let hit = self.cells.locate(g, p);
        let (dh, outside_cells) = match (mode, hit) {
            (MapMode::Global, Some(_)) => (g, 0.0),
            (MapMode::Local | MapMode::Hybrid, Some(h)) => {
                (self.cells.local_point(h.cell, h.ab), 0.0)
            }
            (MapMode::Lens, Some(_)) => (self.map_lens(p, g), 0.0),
            (_, None) => self.map_outside(mode, p, g),
        };
        if dh[0].is_finite() && dh[1].is_finite() {
            Ok(GridPoint {
                d_m: dh[0],
                h_m: dh[1],
                outside_grid: hit.is_none(),
                outside_cells,
            })
        } else {
            Err(GridError::AtInfinity { u_px, v_px })
        }
    }

    /// The lens model's point for pixel `p` (global point `g` without one).
    fn map_lens(&self, p: [f64; 2], g: [f64; 2]) -> [f64; 2] {
        self.lens
            .as_ref()
            .ok()
            .and_then(|l| l.model.map_pixel(p[0], p[1], g))
            .map_or(g, |h| h.dh)
    }

    /// The fitted lens model, or why there is none.
    pub fn lens(&self) -> Result<&LensFit, &LensError> {
        self.lens.as_ref()
    }

    /// Calibration figures.
    pub fn report(&self) -> CalibrationReport {
        self.report.clone()
    }

    /// Inferred lattice spacing, m.
    pub fn spacing_m(&self) -> f64 {
        self.report.spacing_m
    }

    /// Dots the map was built from.
    pub fn dot_count(&self) -> usize {
        self.report.dot_count
    }

    /// The global homography (pixel -> grid, m).
    pub fn global_homography(&self) -> &Homography {
        &self.global
    }

    /// Cells carrying a nonzero residual correction.
    #[cfg(test)]
    pub(crate) fn corrected_cells(&self) -> usize {
        self.cells.corrected()
    }

    /// Brute force: does any cell contain the pixel?
    #[cfg(test)]
    pub(crate) fn in_any_cell(&self, u_px: f64, v_px: f64) -> bool {
        self.cells.contains_brute([u_px, v_px])
    }
}
