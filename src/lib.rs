//! # debristrack
//!
//! Stereo photogrammetry and quasi-steady trajectory simulation of small debris
//! objects (spheres, 3:1 cylinders) flying in a laboratory tornado simulator.
//! It rebuilds, as a library and a command-line tool, the method of Crawford
//! (2012), *Experimental and analytical trajectories of simplified debris models
//! in tornado winds* (Iowa State University).
//!
//! The pipeline stages are one module each:
//!
//! | stage | module |
//! |---|---|
//! | pixel → grid coordinates, per camera | [`grid`] |
//! | two grid points → a 3D point | [`triangulate`] |
//! | pixel logs → a 3D track in the vortex frame | [`track`] |
//! | hanging-object stereo check (study Table 2.2) | [`validate`] |
//! | synthetic cameras, grids and paths with known truth | [`synth`] |
//! | the CSV and TOML file contracts | [`io`] |
//! | the rig description | [`rig`] |
//! | the debris object and its start | [`object`] |
//! | Tachikawa scaling, swirl ratio | [`scaling`] |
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
//! * **Errors.** Every stage returns its own error enum carrying the file, line,
//!   column or value at fault; library code does not panic on input.
#![deny(missing_docs)]

pub mod aero;
pub mod compare;
pub mod detect;
pub mod equilibrium;
pub mod flight;
pub mod gridmap;
pub mod interp;
pub mod io;
pub mod linalg;
pub mod object;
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
pub mod wind;
