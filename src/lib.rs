//! # debristrack
//!
//! Stereo photogrammetry and quasi-steady trajectory simulation of small debris
//! objects (spheres, 3:1 cylinders) flying in a laboratory tornado simulator.
//! It rebuilds, as a library and a command-line tool, the method of Crawford
//! (2012), *Experimental and analytical trajectories of simplified debris models
//! in tornado winds* (Iowa State University).
//!
//! Every module, one job each (the design notes behind them are in
//! `docs/design.md`):
//!
//! | job | module |
//! |---|---|
//! | grid dots, debris object and sync light found in camera images | [`detect`] |
//! | pixel → grid coordinates, per camera | [`gridmap`] |
//! | two grid points → a 3D point | [`triangulate`] |
//! | pixel logs: 2D observations per frame and their CSV | [`pixel_log`] |
//! | pixel logs → a 3D track in the vortex frame (and whole track jobs) | [`track`] |
//! | hanging-object stereo check (study Table 2.2) | [`validate`] |
//! | synthetic cameras, grids, paths and rendered frames with known truth | [`synth`] |
//! | the rig description | [`rig`] |
//! | the debris object and its start | [`object`] |
//! | wind fields: the study's vortex, analytic vortices, tables, translation | [`wind`] |
//! | drag, pressure force and cylinder coefficients | [`aero`] |
//! | Newton's law for the objects in the inertial vortex frame; every flight setting and its default | [`flight`] |
//! | Learning the unmeasured vortex parameters from experiments | [`fit`] |
//! | generic trajectory machinery: state, integrators, run loop, ensembles | [`sim`] |
//! | hanging-object equilibria (study Tables 3.2, 3.3) | [`equilibrium`] |
//! | experiment against simulation: tables and figures (and comparison jobs) | [`compare`] |
//! | self-contained HTML and Markdown reports (and report jobs) | [`report`] |
//! | one experiment file from frames to report, unchanged stages skipped | [`process`] |
//! | the bundled samples end to end | [`demo`] |
//! | DLTdv8 and Argus interchange | [`interchange`] |
//! | samplers for the vortex posterior | [`bayes`] |
//! | Tachikawa scaling, swirl ratio | [`scaling`] |
//! | file infrastructure: the one CSV reader, bounded reads, outputs that never clobber inputs, built-in files | [`io`] |
//! | error locations, each error's exit class, cause chains | [`error`] |
//! | Hermite, bracket and bilinear interpolation | [`interp`] |
//! | local polynomial fits of a sampled 2D track, and its scatter about them | [`local_fit`] |
//! | the median | [`stats`] |
//! | seeded random streams | [`rng`] |
//! | lengths and masses with unit suffixes | [`units`] |
//! | user values quoted in messages, bounded | [`value_text`] |
//!
//! # Conventions
//!
//! * **Units.** SI throughout: metres, kilograms, seconds, radians, pascals.
//!   Every floating-point value is `f64`. Only the command line accepts unit
//!   suffixes such as `25.4mm` or `0.19g` (see [`units`]); library values and
//!   every file column are SI, and file headers carry the unit as a suffix
//!   (`x_m`, `time_s`, `u_px`).
//! * **Rig frame.** The study's "origin at camera 1": origin at camera 1's
//!   projection centre, `x` along the baseline toward camera 2, `y` toward the
//!   background grid (depth), `z` up. On the canonical rig camera 2 sits at
//!   `(d, 0, 0)` and the grid is the plane `y = l`. A general rig may place each
//!   camera anywhere ([`rig::Rig`]); the grid stays the plane `y = l`.
//! * **Grid coordinates.** A point on the grid plane has grid coordinates
//!   `(d_g, h_g)`: `d_g` along `x`, `h_g` along `z`, so the grid point is
//!   `(d_g, l, h_g)` in the rig frame. In the image, `d_g` grows to the right
//!   and `h_g` grows upward.
//! * **Pixels.** `u` grows to the right, `v` grows downward, origin at the
//!   top-left pixel's top-left corner (pixel centres at half-integers are not
//!   assumed: any consistent convention works, the grid file fixes it).
//! * **Vortex frame.** Origin at the vortex centre on the floor, axes parallel
//!   to the rig frame, `z` up. Camera 1 is at `camera1_in_vortex_m` in it
//!   (`(-0.89, -3.0, 0.14)` m for the study's rig). Cylindrical coordinates:
//!   `radius = hypot(x, y)`, `theta = atan2(y, x)` in `(-pi, pi]`, counter-
//!   clockwise seen from above positive.
//! * **Radial location** is the distance from the vortex-frame origin,
//!   `sqrt(radius^2 + z^2)` (the quantity of the study's Tables 4.1-4.6).
//! * **Time.** Track time zero is the first camera-1 frame where both cameras
//!   see the object; a camera-1 frame `f` pairs with camera-2 frame
//!   `f - sync1 + sync2`.
//! * **Vectors and matrices.** 3-vectors are [`Vec3`], nalgebra's
//!   `Vector3<f64>` (column vectors; `a - b`, `a.dot(&b)`, `a.cross(&b)`,
//!   `a.norm()`). Frame changes and attitudes are [`Mat3`] (nalgebra's
//!   `Matrix3<f64>`) and `UnitQuaternion<f64>` (Hamilton convention, body to world:
//!   `v_world = q * v_body`). Files keep plain `[f64; 3]` arrays; the file
//!   structs convert at the boundary.
//! * **Errors.** Every stage returns its own error enum carrying the file, line,
//!   column or value at fault; library code does not panic on input.
#![deny(missing_docs)]

pub mod aero;
pub mod bayes;
pub mod compare;
pub mod demo;
pub mod detect;
pub mod equilibrium;
pub mod error;
pub mod fit;
pub mod flight;
pub mod gridmap;
pub mod interchange;
pub mod interp;
pub mod io;
pub mod local_fit;
pub mod object;
pub mod pixel_log;
pub mod process;
pub mod report;
pub mod rig;
pub mod rng;
pub mod scaling;
pub mod sim;
pub mod stats;
pub mod synth;
pub mod track;
pub mod triangulate;
pub mod units;
pub mod validate;
pub mod value_text;
pub mod wind;

/// A 3-vector of `f64` (nalgebra's column vector), used for every position,
/// velocity, force and direction in the crate.
pub type Vec3 = nalgebra::Vector3<f64>;

/// A 3x3 matrix of `f64` (nalgebra's, acting on column vectors `m * v`): an
/// attitude maps body-frame components to world-frame components, its
/// columns are the body axes seen in the world.
pub type Mat3 = nalgebra::Matrix3<f64>;

/// `v / |v|`, or `None` when `|v|` is zero or not finite. nalgebra's
/// `try_normalize` alone would let a NaN or infinite vector through.
#[inline]
pub fn normalize_finite(v: Vec3) -> Option<Vec3> {
    let n = v.norm();
    (n > 0.0 && n.is_finite()).then(|| v * (1.0 / n))
}

/// Iteration cap of the SVDs below (they converge in a few dozen sweeps).
pub(crate) const SVD_MAX_ITERATIONS: usize = 10_000;

/// Least-squares solution `x` of `a x = b` (one column of `x` per column of
/// `b`), from nalgebra's SVD of `a` itself (not of its normal equations, so
/// the condition number is not squared). `None` when `a` has fewer rows than
/// columns, is rank-deficient (a singular value at or below `rank_rel` times
/// the largest) or the solution is not finite.
pub fn solve_least_squares(
    a: nalgebra::DMatrix<f64>,
    b: &nalgebra::DMatrix<f64>,
    rank_rel: f64,
) -> Option<nalgebra::DMatrix<f64>> {
    let cols = a.ncols();
    if a.nrows() < cols || b.nrows() != a.nrows() || !a.iter().all(|v| v.is_finite()) {
        return None;
    }
    let svd = a.try_svd(true, true, f64::EPSILON, SVD_MAX_ITERATIONS)?;
    let sv = &svd.singular_values;
    let big = sv.max();
    // A NaN singular value fails every `>` test and is rejected too.
    let full_rank = big > 0.0 && sv.iter().all(|s| *s > rank_rel * big);
    if !full_rank {
        return None;
    }
    let x = svd.solve(b, 0.0).ok()?;
    x.iter().all(|v| v.is_finite()).then_some(x)
}
