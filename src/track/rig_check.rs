//! The rig file checked against each camera's grid: where the grid alone
//! puts the camera (the free-centre resection of
//! [`crate::gridmap::lens::resection`]) against where the rig file says it
//! is (docs/design.md §4).
//!
//! A grid anchored a few dots off, a wrong `grid_distance_m` or a camera
//! position mistyped in the rig file moves the resected centre away from
//! the rig's. The ray-miss check cannot see a shift along the baseline (the
//! two rays stay coplanar), this one does. A camera is reported when the
//! two centres are more than `max(RESECTION_SIGMAS sigma, RESECTION_MIN_MM)`
//! apart, `sigma` the resection's uncertainty along the difference. The
//! check cannot tell, and stays silent, when there is no lens model, when
//! the free-centre model leaves more than [`MAX_RESECTION_RMS_PX`] at the
//! dots (a lens it does not describe, e.g. strongly decentred), or when the
//! dots cannot fix the centre (a lens with almost no radial distortion).
//!
//! No thesis equation: the study measured its cameras by tape. Whether a
//! disagreement stops the run (`--strict-rig`) is the caller's.

use crate::gridmap::lens::{LensError, Resection};
use crate::gridmap::GridMapper;
use crate::rig::Rig;
use crate::Vec3;

/// Smallest distance, mm, between the resected and the rig's centre that
/// is reported (below it, a tape-measured rig is as good as the check).
pub const RESECTION_MIN_MM: f64 = 20.0;
/// Distance, in the resection's standard uncertainties, beyond which the
/// centres disagree.
pub const RESECTION_SIGMAS: f64 = 5.0;
/// Largest RMS pixel residual of the free-centre model at which its centre
/// is trusted, px (grid dots are found to about 0.1 px; a model that misses
/// them by more does not describe the lens).
pub const MAX_RESECTION_RMS_PX: f64 = 0.25;

/// What the resection says of one camera.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    /// Within the limit.
    Agrees,
    /// Beyond the limit.
    Disagrees,
    /// No trusted estimate; why.
    CannotTell(String),
}

/// One camera's resection against the rig file.
#[derive(Debug, Clone, PartialEq)]
pub struct ResectionCheck {
    /// Camera, 1 or 2.
    pub camera: u8,
    /// The rig file's centre, rig frame, m.
    pub rig_centre_m: Vec3,
    /// The grid's estimate, or why there is none.
    pub estimate: Result<Resection, LensError>,
}

/// Both cameras' checks.
pub fn check_rig(rig: &Rig, grids: [&GridMapper; 2]) -> [ResectionCheck; 2] {
    let centres = [rig.camera1_rig_m, rig.camera2_rig_m];
    [0, 1].map(|k| ResectionCheck {
        camera: k as u8 + 1,
        rig_centre_m: centres[k],
        estimate: grids[k].report().resection,
    })
}

/// `(x, y, z)` in m, 3 decimals (no `-0.000`).
fn show_point(p: &Vec3) -> String {
    let c = p.map(|v| (v * 1e3).round() / 1e3 + 0.0);
    format!("({:.3}, {:.3}, {:.3})", c[0], c[1], c[2])
}

impl ResectionCheck {
    /// Distance between the two centres, mm, and the limit it is held to,
    /// mm; `None` without an estimate.
    pub fn distance_and_limit_mm(&self) -> Option<(f64, f64)> {
        let r = self.estimate.as_ref().ok()?;
        let diff = r.centre_m - self.rig_centre_m;
        let sigma_mm = r.sigma_along_m(&diff) * 1e3;
        Some((
            diff.norm() * 1e3,
            (RESECTION_SIGMAS * sigma_mm).max(RESECTION_MIN_MM),
        ))
    }

    /// The verdict of the module.
    pub fn verdict(&self) -> Verdict {
        let r = match &self.estimate {
            Ok(r) => r,
            Err(e) => return Verdict::CannotTell(e.to_string()),
        };
        if r.rms_px.is_nan() || r.rms_px > MAX_RESECTION_RMS_PX {
            return Verdict::CannotTell(format!(
                "the free-centre lens model leaves {:.3} px RMS at the dots (trusted up to {MAX_RESECTION_RMS_PX} px)",
                r.rms_px
            ));
        }
        match self.distance_and_limit_mm() {
            Some((_, limit)) if !limit.is_finite() => Verdict::CannotTell(
                "the dots cannot fix the camera's centre (too little lens distortion to tell a moved camera from a moved principal point)".into(),
            ),
            Some((d, limit)) if d > limit => Verdict::Disagrees,
            Some(_) => Verdict::Agrees,
            None => Verdict::CannotTell("no estimate".into()),
        }
    }

    /// The warning for a camera whose centres disagree.
    pub fn warning(&self) -> Option<String> {
        if self.verdict() != Verdict::Disagrees {
            return None;
        }
        let r = self.estimate.as_ref().ok()?;
        let (d, _) = self.distance_and_limit_mm()?;
        Some(format!(
            "resection: camera {} is at {} m from its grid, the rig says {} m: {d:.0} mm apart; check the anchor dot, grid_distance and camera positions",
            self.camera,
            show_point(&r.centre_m),
            show_point(&self.rig_centre_m)
        ))
    }

    /// One line for a rig-health block: the distance and its limit (or
    /// why the check cannot tell).
    pub fn describe(&self) -> String {
        let head = format!("camera {} resection", self.camera);
        match (self.verdict(), self.distance_and_limit_mm()) {
            (Verdict::CannotTell(why), _) => format!("{head}: cannot tell ({why})"),
            (_, Some((d, limit))) => {
                format!("{head}: {d:.1} mm from the rig file's centre (limit {limit:.0} mm)")
            }
            (_, None) => format!("{head}: cannot tell"),
        }
    }
}

/// Tolerance below the floor before a grid dot counts as under it, m (a
/// tape-measured camera height is good to about this).
pub const FLOOR_TOLERANCE_M: f64 = 0.005;
/// Farthest a grid dot may lie from the middle of the cameras, along the
/// grid or up it, in grid distances `l` (beyond it no lens of the rig
/// could see it square enough to be a calibration).
pub const PLAUSIBLE_EXTENT_GRID_DISTANCES: f64 = 1.5;

/// Warnings about where a grid's dots are placed against the rig: dots
/// below the floor (grid `h` is the rig frame's `z`, whose origin is
/// camera 1's centre, so the floor is at `h = -z` of camera 1 in the vortex
/// frame), and dots beyond the rig's plausible extent.
pub fn check_grid_placement(rig: &Rig, dots: &[crate::gridmap::GridDot]) -> Vec<String> {
    let mut out = Vec::new();
    let floor = -rig.camera1_in_vortex_m[2];
    let below = dots
        .iter()
        .filter(|g| g.h_m < floor - FLOOR_TOLERANCE_M)
        .count();
    if below > 0 {
        let lowest = dots.iter().map(|g| g.h_m).fold(f64::INFINITY, f64::min);
        out.push(format!(
            "{below} of {} dots lie below the floor (lowest h = {lowest:.3} m; the floor is at h = {floor:.3} m, camera 1 being {:.3} m above it): check the anchor's H",
            dots.len(),
            rig.camera1_in_vortex_m[2]
        ));
    }
    let mid = 0.5 * (rig.camera1_rig_m + rig.camera2_rig_m);
    let reach = PLAUSIBLE_EXTENT_GRID_DISTANCES * rig.grid_distance_m;
    let far = |g: &&crate::gridmap::GridDot| {
        (g.d_m - mid[0]).abs() > reach || (g.h_m - mid[2]).abs() > reach
    };
    let beyond = dots.iter().filter(far).count();
    if beyond > 0 {
        out.push(format!(
            "{beyond} of {} dots lie more than {reach:.2} m ({PLAUSIBLE_EXTENT_GRID_DISTANCES} grid distances) from the cameras along or up the grid: check the anchor and the spacing",
            dots.len()
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gridmap::lens::resection::build_shifted_grids;
    use crate::synth::lens_check::decentred_spec;
    use crate::synth::SceneSpec;

    /// Both cameras' verdicts on `spec`'s scene with each grid's `d`
    /// shifted by `shift_m`.
    fn verdicts(spec: &SceneSpec, shift_m: f64) -> [ResectionCheck; 2] {
        let grids = build_shifted_grids(spec, shift_m);
        check_rig(&spec.rig, [&grids[0], &grids[1]])
    }

    #[test]
    fn true_grids_agree_on_several_seeds() {
        for seed in [1, 2, 3] {
            let spec = SceneSpec {
                grid_noise_px: 0.1,
                seed,
                ..SceneSpec::default()
            };
            for c in verdicts(&spec, 0.0) {
                assert_eq!(c.verdict(), Verdict::Agrees, "{}", c.describe());
                assert!(c.warning().is_none());
                assert!(
                    c.describe().contains("mm from the rig file's centre"),
                    "{}",
                    c.describe()
                );
            }
        }
    }

    #[test]
    fn grids_two_dots_off_along_the_baseline_disagree() {
        let spec = SceneSpec {
            grid_noise_px: 0.1,
            ..SceneSpec::default()
        };
        for c in verdicts(&spec, -0.254) {
            assert_eq!(c.verdict(), Verdict::Disagrees, "{}", c.describe());
            let w = c.warning().unwrap();
            assert!(
                w.starts_with(&format!("resection: camera {} is at (", c.camera)),
                "{w}"
            );
            assert!(w.contains("254 mm apart; check the anchor dot"), "{w}");
        }
    }

    #[test]
    fn a_lens_the_model_does_not_describe_cannot_tell() {
        for c in verdicts(&decentred_spec(), 0.0) {
            assert!(
                matches!(c.verdict(), Verdict::CannotTell(_)),
                "{}",
                c.describe()
            );
            assert!(c.warning().is_none());
        }
    }
}

#[cfg(test)]
mod placement_tests {
    use super::*;
    use crate::gridmap::GridDot;

    fn dots(dh: &[(f64, f64)]) -> Vec<GridDot> {
        dh.iter()
            .map(|&(d, h)| GridDot {
                d_m: d,
                h_m: h,
                u_px: 0.0,
                v_px: 0.0,
            })
            .collect()
    }

    #[test]
    fn the_bundled_grids_lowest_row_is_above_the_floor() {
        let rig = Rig::thesis();
        assert!(check_grid_placement(&rig, &dots(&[(0.0, -0.127), (1.0, 0.5)])).is_empty());
    }

    #[test]
    fn dots_under_the_floor_or_far_away_are_named() {
        let rig = Rig::thesis();
        let w = check_grid_placement(&rig, &dots(&[(0.0, -0.3), (0.0, 0.0), (9.0, 0.0)]));
        assert_eq!(w.len(), 2, "{w:?}");
        assert!(w[0].starts_with("1 of 3 dots lie below the floor (lowest h = -0.300 m; the floor is at h = -0.140 m"), "{}", w[0]);
        assert!(
            w[1].starts_with("1 of 3 dots lie more than 6.30 m"),
            "{}",
            w[1]
        );
    }
}
