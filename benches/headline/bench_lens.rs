//! `debristrack bench lens`: the map modes beyond the grid and through an
//! odd lens, on synthetic scenes with known truth.

use super::exit::Result;
use debristrack::gridmap::MapMode;
use debristrack::synth::lens_check::{
    below_grid_spec, decentred_spec, score_modes, SceneScores, BELOW_GRID_BOTTOM_M, DECENTRE,
};

/// Options of `bench lens` (none yet).
#[derive(Debug, clap::Args)]
pub struct LensArgs {}

const MODES: [(MapMode, &str); 4] = [
    (MapMode::Hybrid, "hybrid (default)"),
    (MapMode::Local, "local"),
    (MapMode::Global, "global homography"),
    (MapMode::Lens, "lens model only"),
];

fn print_table(title: &str, s: &SceneScores) -> Result<()> {
    outln!("{title}")?;
    outln!(
        "| map | inside: frames | RMS (mm) | max (mm) | outside: frames | RMS (mm) | max (mm) |"
    )?;
    outln!("|---|---|---|---|---|---|---|")?;
    for ((_, m), (_, name)) in s.modes.iter().zip(&MODES) {
        outln!(
            "| {name} | {} | {:.4} | {:.4} | {} | {:.4} | {:.4} |",
            m.inside.matched,
            m.inside.rms_mm,
            m.inside.max_mm,
            m.outside.matched,
            m.outside.rms_mm,
            m.outside.max_mm
        )?;
    }
    outln!(
        "  outside frames lie {:.2}-{:.2} cells outside the grid cells; lens model residual at the dots {:.4} / {:.4} mm RMS (cameras 1 / 2)",
        s.outside_cells[0],
        s.outside_cells[1],
        s.lens_dot_rms_mm[0],
        s.lens_dot_rms_mm[1]
    )?;
    outln!()?;
    Ok(())
}

/// Run `bench lens`.
pub fn run(_a: &LensArgs) -> Result<()> {
    let modes = MODES.map(|m| m.0);
    let below = score_modes(&below_grid_spec(), &modes)?;
    print_table(
        &format!("lens: spiral fall ending below a grid raised {BELOW_GRID_BOTTOM_M} m off the floor (k1 = -0.08, no noise), 3D error"),
        &below,
    )?;
    let odd = score_modes(&decentred_spec(), &modes)?;
    print_table(
        &format!("lens: hanging circle through lenses whose distortion centre is decentred by {DECENTRE:?} (normalised; k1 = -0.08, no noise), 3D error"),
        &odd,
    )?;
    let both = debristrack::synth::SceneSpec {
        decentre: DECENTRE,
        ..below_grid_spec()
    };
    print_table(
        "lens: the fall below the grid through the decentred lenses (the lens model is not trusted there)",
        &score_modes(&both, &modes)?,
    )?;
    Ok(())
}
