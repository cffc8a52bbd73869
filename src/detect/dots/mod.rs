//! Grid-dot detector: finds the dark round dots of a flat calibration grid in
//! one grey picture, measures their sub-pixel centres, orders them into
//! lattice columns and rows and gives each its grid coordinates from one
//! anchor dot.
//!
//! Pipeline ([`detect_grid`]):
//! 1. adaptive threshold against a local mean (`imageproc`'s integral image,
//!    in bands above [`MAX_INTEGRAL_PIXELS`]), window chosen from the data
//!    (Otsu pre-pass) unless [`GridDetectOptions::threshold_window_px`] is set;
//! 2. 8-connected component labelling (`imageproc::region_labelling`);
//! 3. filters: area (relative to the median blob by default), roundness,
//!    not touching the image border; every rejected blob is reported;
//! 4. intensity-weighted sub-pixel centre against a fitted background plane;
//! 5. lattice: two lattice directions from nearest-neighbour vectors, then a
//!    breadth-first growth from a seed dot that predicts each neighbour from
//!    the local (already placed) geometry, accepts only an unambiguous nearest
//!    dot within a tolerance and never guesses;
//! 6. anchor: the placed dot nearest [`GridDetectOptions::anchor_px`]
//!    (within [`ANCHOR_MAX_OF_SPACING`] of a spacing, else an error naming
//!    the nearest dot) gets
//!    [`GridDetectOptions::anchor_grid_m`]; every other dot is offset from it by
//!    whole lattice steps of [`GridDetectOptions::spacing_m`].
//!
//! Conventions: `u` to the right, `v` down, origin at the top-left corner of
//! the top-left pixel (pixel centres at half-integers). Column index grows to
//! the right in the image, row index grows upward (`v` decreasing); columns
//! and rows are numbered from 0 at the left-most column / bottom-most row
//! reached. [`draw_overlay`] makes a picture to check the result by eye.

mod blobs;
mod centroid;
mod lattice;
mod mask;
mod neighbours;
mod overlay;
#[cfg(test)]
mod tests;
mod types;

use image::GrayImage;

/// Farthest the anchor pixel may lie from the dot it names, as a share of
/// the lattice spacing: beyond half a spacing another dot is as near, and
/// the grid would be placed one dot off.
pub const ANCHOR_MAX_OF_SPACING: f64 = 0.5;

pub use overlay::draw_overlay;
pub use types::*;

fn check_inputs(img: &GrayImage, opts: &GridDetectOptions) -> Result<(), DetectGridError> {
    if img.width() < MIN_IMAGE_SIDE_PX || img.height() < MIN_IMAGE_SIDE_PX {
        return Err(DetectGridError::ImageTooSmall {
            width: img.width(),
            height: img.height(),
        });
    }
    if u64::from(img.width()) * u64::from(img.height()) >= MAX_IMAGE_PIXELS {
        return Err(DetectGridError::ImageTooLarge {
            width: img.width(),
            height: img.height(),
            max_px: MAX_IMAGE_PIXELS - 1,
        });
    }
    let bad = |why: &str| {
        Err(DetectGridError::InvalidOptions {
            why: why.to_string(),
        })
    };
    if !(opts.spacing_m.is_finite() && opts.spacing_m > 0.0) {
        return bad("spacing_m must be finite and > 0");
    }
    if !opts
        .anchor_px
        .iter()
        .chain(opts.anchor_grid_m.iter())
        .all(|x| x.is_finite())
    {
        return bad("anchor_px and anchor_grid_m must be finite");
    }
    if !(0.0..=1.0).contains(&opts.min_roundness) {
        return bad("min_roundness must be in [0, 1]");
    }
    if !opts.threshold_offset.is_finite() || opts.threshold_offset < 0.0 {
        return bad("threshold_offset must be finite and >= 0");
    }
    for a in [opts.min_area_px, opts.max_area_px].into_iter().flatten() {
        if !(a.is_finite() && a >= 0.0) {
            return bad("area limits must be finite and >= 0");
        }
    }
    if opts.threshold_window_px == Some(0) {
        return bad("threshold_window_px must be > 0");
    }
    Ok(())
}

/// Steps 1-4: threshold, label, filter and measure the dots. Returns the
/// accepted blobs and the rejected ones (noise specks below
/// [`NOISE_AREA_PX`] are dropped silently).
pub fn find_dot_centres(
    img: &GrayImage,
    opts: &GridDetectOptions,
) -> Result<(Vec<Blob>, Vec<Rejected>), DetectGridError> {
    find_dots_inner(img, opts).map(|s| (s.blobs, s.rejected))
}

struct DotScan {
    blobs: Vec<Blob>,
    rejected: Vec<Rejected>,
    components: usize,
    window: u32,
}

fn find_dots_inner(img: &GrayImage, opts: &GridDetectOptions) -> Result<DotScan, DetectGridError> {
    check_inputs(img, opts)?;
    let (w, h) = (img.width() as usize, img.height() as usize);
    let window = opts
        .threshold_window_px
        .unwrap_or_else(|| mask::auto_window(img))
        | 1;
    let mask = mask::dark_mask(img, window, opts.threshold_offset)?;
    let (labels, comps) = blobs::label(&mask);
    let components = comps.len();

    let mut rejected = Vec::new();
    let mut candidates = Vec::new();
    for c in comps.iter().filter(|c| c.area >= NOISE_AREA_PX) {
        let (u, v) = c.centroid();
        if c.touches_border(w, h) {
            rejected.push(Rejected {
                u_px: u,
                v_px: v,
                reason: RejectReason::TouchesBorder,
            });
            continue;
        }
        let r = c.roundness();
        if r < opts.min_roundness {
            rejected.push(Rejected {
                u_px: u,
                v_px: v,
                reason: RejectReason::NotRound { roundness: r },
            });
            continue;
        }
        candidates.push((c, r));
    }
    let mut areas: Vec<f64> = candidates.iter().map(|(c, _)| f64::from(c.area)).collect();
    let median = crate::stats::median(&mut areas).unwrap_or(0.0);
    let min_a = opts
        .min_area_px
        .unwrap_or(DEFAULT_MIN_AREA_FRACTION * median);
    let max_a = opts.max_area_px.unwrap_or(DEFAULT_MAX_AREA_FACTOR * median);

    let mut blobs = Vec::new();
    for (c, r) in candidates {
        let (u, v) = c.centroid();
        let area = f64::from(c.area);
        if area < min_a {
            rejected.push(Rejected {
                u_px: u,
                v_px: v,
                reason: RejectReason::TooSmall {
                    area_px: area,
                    min_px: min_a,
                },
            });
            continue;
        }
        if area > max_a {
            rejected.push(Rejected {
                u_px: u,
                v_px: v,
                reason: RejectReason::TooLarge {
                    area_px: area,
                    max_px: max_a,
                },
            });
            continue;
        }
        match centroid::weighted_centre(img, &labels, &mask, c) {
            Some(ctr) => blobs.push(Blob {
                u_px: ctr.u,
                v_px: ctr.v,
                area_px: area,
                roundness: r,
            }),
            None => rejected.push(Rejected {
                u_px: u,
                v_px: v,
                reason: RejectReason::NoCentre,
            }),
        }
    }
    Ok(DotScan {
        blobs,
        rejected,
        components,
        window,
    })
}

/// Full pipeline (steps 1-6): dots, lattice indices and grid coordinates.
pub fn detect_grid(
    img: &GrayImage,
    opts: &GridDetectOptions,
) -> Result<GridDetection, DetectGridError> {
    let scan = find_dots_inner(img, opts)?;
    let mut rejected = scan.rejected;
    if scan.blobs.len() < MIN_DOTS {
        return Err(DetectGridError::TooFewDots {
            found: scan.blobs.len(),
            needed: MIN_DOTS,
        });
    }
    let pts: Vec<[f64; 2]> = scan.blobs.iter().map(|b| [b.u_px, b.v_px]).collect();
    let lat = lattice::order(&pts)?;
    for (k, st) in lat.status.iter().enumerate() {
        let reason = match st {
            lattice::Status::Placed(..) => continue,
            lattice::Status::Ambiguous => RejectReason::Ambiguous,
            lattice::Status::Unreached => RejectReason::NotOnLattice,
            lattice::Status::Inconsistent => RejectReason::Inconsistent,
        };
        rejected.push(Rejected {
            u_px: pts[k][0],
            v_px: pts[k][1],
            reason,
        });
    }
    let mut placed: Vec<(usize, i32, i32)> = lat
        .status
        .iter()
        .enumerate()
        .filter_map(|(k, s)| match s {
            lattice::Status::Placed(i, j) => Some((k, *i, *j)),
            _ => None,
        })
        .collect();
    if placed.len() < MIN_DOTS {
        return Err(DetectGridError::TooFewDots {
            found: placed.len(),
            needed: MIN_DOTS,
        });
    }
    let (imin, jmin) = placed
        .iter()
        .fold((i32::MAX, i32::MAX), |(a, b), &(_, i, j)| {
            (a.min(i), b.min(j))
        });
    for p in placed.iter_mut() {
        p.1 -= imin;
        p.2 -= jmin;
    }
    placed.sort_by_key(|&(_, i, j)| (j, i));

    // anchor
    let [au, av] = opts.anchor_px;
    let dist = |k: usize| (pts[k][0] - au).hypot(pts[k][1] - av);
    let (anchor_index, best) = placed
        .iter()
        .enumerate()
        .map(|(n, &(k, _, _))| (n, dist(k)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .ok_or(DetectGridError::TooFewDots {
            found: 0,
            needed: MIN_DOTS,
        })?;
    let (nearest, ia, ja) = placed[anchor_index];
    if best > ANCHOR_MAX_OF_SPACING * lat.spacing_px {
        return Err(DetectGridError::AnchorOutside {
            u: au,
            v: av,
            nearest: pts[nearest],
            distance_px: best,
            max_px: ANCHOR_MAX_OF_SPACING * lat.spacing_px,
        });
    }
    let [d0, h0] = opts.anchor_grid_m;
    let dots = placed
        .iter()
        .map(|&(k, i, j)| DetectedDot {
            d_m: d0 + f64::from(i - ia) * opts.spacing_m,
            h_m: h0 + f64::from(j - ja) * opts.spacing_m,
            u_px: pts[k][0],
            v_px: pts[k][1],
            column: i,
            row: j,
            area_px: scan.blobs[k].area_px,
        })
        .collect();
    Ok(GridDetection {
        dots,
        rejected,
        components: scan.components,
        spacing_px_median: lat.spacing_px,
        threshold_window_px: scan.window,
        anchor_index,
    })
}
