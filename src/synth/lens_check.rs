//! Scenes that test the map beyond the grid and where a lens model fails,
//! and their scores by map mode (docs/design.md §4; not in the study).
//!
//! * [`below_grid_spec`]: the spiral fall with the grid raised off the floor
//!   ([`BELOW_GRID_BOTTOM_M`]), so that the last frames map 1-1.5 cells
//!   below the lowest dot row.
//! * [`decentred_spec`]: the hanging circle seen through a strongly
//!   decentred lens ([`DECENTRE`]), which the radial-tangential model only
//!   approximates.
//!
//! [`score_modes`] maps every frame both cameras see through each map mode,
//! triangulates it (midpoint) and scores it against the truth, split into
//! frames inside and outside the grid cells (by the hybrid map's flag).
//! Left to callers: printing and judging the figures.

use super::score::TruthScore;
use super::{generate_scene, SceneSpec, SynthError};
use crate::gridmap::{GridError, GridMapper, MapMode};
use crate::synth::path::PathSpec;
use crate::triangulate::{triangulate, GridHit, Method, TriangulateError};
use std::collections::HashMap;
use thiserror::Error;

/// Height of the raised grid's lowest dots in [`below_grid_spec`], m (the
/// lowest row is then at 0.267 m).
pub const BELOW_GRID_BOTTOM_M: f64 = 0.16;

/// Height where the fall of [`below_grid_spec`] ends, m: its last frames
/// then map 1-1.5 cells below the lowest dot row.
pub const BELOW_GRID_END_M: f64 = 0.09;

/// Distortion centre of [`decentred_spec`], normalised image coordinates
/// (about 200 px and 130 px from the principal point at f = 1700 px).
pub const DECENTRE: [f64; 2] = [0.12, -0.08];

/// The spiral fall in front of a grid whose lowest dots are
/// [`BELOW_GRID_BOTTOM_M`] above the floor (k1 = -0.08, no noise).
pub fn below_grid_spec() -> SceneSpec {
    let mut path = PathSpec::spiral_default();
    if let PathSpec::Spiral { floor_m, .. } = &mut path {
        *floor_m = BELOW_GRID_END_M;
    }
    SceneSpec {
        path,
        grid_bottom_m: BELOW_GRID_BOTTOM_M,
        ..SceneSpec::default()
    }
}

/// The hanging circle through lenses decentred by [`DECENTRE`] (k1 = -0.08,
/// no noise).
pub fn decentred_spec() -> SceneSpec {
    SceneSpec {
        decentre: DECENTRE,
        ..SceneSpec::default()
    }
}

/// Scores of one map mode.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ModeScore {
    /// Frames whose pixels both lie in a grid cell.
    pub inside: TruthScore,
    /// Frames with a pixel outside the grid cells.
    pub outside: TruthScore,
}

/// The figures of a scene.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneScores {
    /// One per mode asked for, in order.
    pub modes: Vec<(MapMode, ModeScore)>,
    /// Smallest and largest distance outside the grid cells of the outside
    /// frames, cells (hybrid map).
    pub outside_cells: [f64; 2],
    /// Each camera's lens model residual at the dots, mm RMS (NaN without).
    pub lens_dot_rms_mm: [f64; 2],
}

/// Why a scene could not be scored.
#[derive(Debug, Error)]
pub enum LensCheckError {
    /// The scene.
    #[error(transparent)]
    Synth(#[from] SynthError),
    /// A grid.
    #[error(transparent)]
    Grid(#[from] GridError),
    /// A frame's rays.
    #[error(transparent)]
    Triangulate(#[from] TriangulateError),
}

impl crate::error::InputFault for LensCheckError {
    /// A scene that cannot be made or mapped is the request's fault.
    fn is_input_fault(&self) -> bool {
        true
    }
}

/// Score `spec`'s scene under each of `modes`.
pub fn score_modes(spec: &SceneSpec, modes: &[MapMode]) -> Result<SceneScores, LensCheckError> {
    let scene = generate_scene(spec)?;
    let rig = &spec.rig;
    let grids = [
        GridMapper::build_for_camera(&scene.grids[0], rig.camera1_rig_m, rig.grid_distance_m)?,
        GridMapper::build_for_camera(&scene.grids[1], rig.camera2_rig_m, rig.grid_distance_m)?,
    ];
    let log2: HashMap<i64, [f64; 2]> = scene.logs[1]
        .iter()
        .map(|o| (o.frame - spec.sync2, [o.u_px, o.v_px]))
        .collect();
    let truth: HashMap<i64, crate::Vec3> = scene
        .truth
        .iter()
        .map(|t| (t.frame - spec.sync1, t.position_m))
        .collect();
    let mut sums = vec![[(0usize, 0.0, 0.0_f64); 2]; modes.len()];
    let mut cells = [f64::INFINITY, 0.0_f64];
    for o in &scene.logs[0] {
        let key = o.frame - spec.sync1;
        let (Some(p2), Some(t)) = (log2.get(&key), truth.get(&key)) else {
            continue;
        };
        let h1 = grids[0].map(MapMode::Hybrid, o.u_px, o.v_px)?;
        let h2 = grids[1].map(MapMode::Hybrid, p2[0], p2[1])?;
        let outside = h1.outside_grid || h2.outside_grid;
        if outside {
            let c = h1.outside_cells.max(h2.outside_cells);
            cells = [cells[0].min(c), cells[1].max(c)];
        }
        for (k, &mode) in modes.iter().enumerate() {
            let g1 = grids[0].map(mode, o.u_px, o.v_px)?;
            let g2 = grids[1].map(mode, p2[0], p2[1])?;
            let hit = |g: crate::gridmap::GridPoint| GridHit {
                d_m: g.d_m,
                h_m: g.h_m,
            };
            let p = triangulate(rig, Method::Midpoint, hit(g1), hit(g2))?;
            let e = (rig.rig_to_vortex(p.point_rig_m) - t).norm() * 1e3;
            let s = &mut sums[k][usize::from(outside)];
            *s = (s.0 + 1, s.1 + e * e, s.2.max(e));
        }
    }
    let score = |(n, sum2, max): (usize, f64, f64)| TruthScore {
        matched: n,
        rms_mm: if n > 0 { (sum2 / n as f64).sqrt() } else { 0.0 },
        max_mm: max,
    };
    Ok(SceneScores {
        modes: modes
            .iter()
            .zip(&sums)
            .map(|(m, s)| {
                (
                    *m,
                    ModeScore {
                        inside: score(s[0]),
                        outside: score(s[1]),
                    },
                )
            })
            .collect(),
        outside_cells: if cells[0].is_finite() {
            cells
        } else {
            [0.0, 0.0]
        },
        lens_dot_rms_mm: grids
            .each_ref()
            .map(|g| g.lens().map_or(f64::NAN, |l| l.dot_rms_mm)),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const MODES: [MapMode; 4] = [
        MapMode::Hybrid,
        MapMode::Local,
        MapMode::Global,
        MapMode::Lens,
    ];

    #[test]
    fn below_grid_rows_are_within_half_a_millimetre() {
        let s = score_modes(&below_grid_spec(), &MODES).unwrap();
        println!("below grid: {s:?}");
        let [hybrid, local, global, _lens] = [0, 1, 2, 3].map(|k| s.modes[k].1);
        assert!(
            s.outside_cells[1] >= 1.0 && s.outside_cells[1] <= 1.5,
            "{:?}",
            s.outside_cells
        );
        assert!(hybrid.outside.matched >= 3);
        assert!(hybrid.outside.rms_mm <= 0.5, "{hybrid:?}");
        assert!(global.outside.rms_mm > 2.0, "{global:?}");
        // Inside, the hybrid is the local map.
        assert!(hybrid.inside.rms_mm <= 1.1 * local.inside.rms_mm + 1e-9);
    }

    #[test]
    fn decentred_lens_keeps_the_local_map_inside() {
        let s = score_modes(&decentred_spec(), &MODES).unwrap();
        println!("decentred: {s:?}");
        let [hybrid, local, _global, lens] = [0, 1, 2, 3].map(|k| s.modes[k].1);
        assert_eq!(hybrid.inside, local.inside);
        assert!(
            lens.inside.rms_mm > 5.0 * hybrid.inside.rms_mm,
            "{lens:?} vs {hybrid:?}"
        );
    }
}
