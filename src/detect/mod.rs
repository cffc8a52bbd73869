//! The image front end: grid dots, the debris object and the sync light
//! found in the camera images themselves (the study read all of these off
//! its frames by hand, sections 2.1.2 and 2.1.4).
//!
//! * [`dots`]: dark dots of a grid picture, their sub-pixel centres, their
//!   lattice order and grid coordinates from one anchor.
//! * [`frames`]: frame folders, background models, the moving object's
//!   sub-pixel centroid in every frame (in parallel), and the sync light's
//!   switch-off frame.
//!
//! Pixel coordinates that leave these modules follow the crate convention:
//! origin at the top-left corner of the top-left pixel, pixel centres at
//! half-integers (the renderer in [`crate::synth::render`] uses it too).
//!
//! Each sub-module works on decoded 8-bit grayscale images with `image`,
//! `imageproc`, `nalgebra` and [`crate::stats`]; reading files and writing
//! the CSV contracts of docs/design.md §3 is the command line's job.

pub mod dots;
pub mod forms;
pub mod frames;
