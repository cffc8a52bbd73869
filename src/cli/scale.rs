//! `debristrack scale` and `debristrack swirl`: Eq. 2.11-2.13.

use super::exit::usage;
use super::exit::Result;
use debristrack::scaling::{
    mass_scale, parse_ratio, prototype_of, swirl_ratio, DebrisSize, AIR_DENSITY_KGPM3,
};
use debristrack::units::{parse_length_m, parse_mass_kg};

/// Scale a debris model to its full-size prototype (Tachikawa scaling).
///
/// With the Tachikawa number K = rho V^2 A / (2 m g) held equal and the
/// gravity and air-density scales at 1, the mass scale is lambda_L^2
/// lambda_V^2 (study Eq. 2.12-2.13, Table 2.4). Scales are model/prototype.
/// A is D L for a cylinder (broadside), pi D^2/4 for a sphere.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Example (the study's small cylinder, Table 2.4):\n  debristrack scale --diameter 12.7mm --length 38.1mm --mass 0.09g --length-scale 1/6 --velocity-scale 1/10"
)]
pub struct ScaleArgs {
    /// Model diameter (e.g. 12.7mm).
    #[arg(long, value_parser = parse_length_m)]
    pub diameter: f64,
    /// Model length, for a cylinder (omit for a sphere).
    #[arg(long, value_parser = parse_length_m)]
    pub length: Option<f64>,
    /// Model mass (e.g. 0.09g).
    #[arg(long, value_parser = parse_mass_kg)]
    pub mass: f64,
    /// Length scale model/prototype (e.g. 1/6).
    #[arg(long)]
    pub length_scale: String,
    /// Velocity scale model/prototype (e.g. 1/10: 9.7 m/s model, 97 m/s prototype).
    #[arg(long)]
    pub velocity_scale: String,
    /// Model wind speed at which to quote K, m/s (default: the study vortex's Vmax).
    #[arg(long, value_name = "M/S", default_value_t = 9.7)]
    pub speed: f64,
}

/// Swirl ratio at the core radius, S = pi rc^2 Vmax / Q (study Eq. 2.11).
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Example (Table 2.1, Vane 3):\n  debristrack swirl --core-radius 0.30 --vmax 9.7 --flow-rate 11.5"
)]
pub struct SwirlArgs {
    /// Core radius (e.g. 0.30 or 300mm).
    #[arg(long, value_parser = parse_length_m)]
    pub core_radius: f64,
    /// Maximum tangential speed, m/s.
    #[arg(long, value_name = "M/S")]
    pub vmax: f64,
    /// Volume inflow rate Q, m^3/s.
    #[arg(long, value_name = "M3/S")]
    pub flow_rate: f64,
}

/// Run `scale`.
pub fn run_scale(a: ScaleArgs) -> Result<()> {
    let model = DebrisSize::new(a.diameter, a.length, a.mass).map_err(|e| usage(e.to_string()))?;
    let ll = parse_ratio(&a.length_scale).map_err(|e| usage(e.to_string()))?;
    let lv = parse_ratio(&a.velocity_scale).map_err(|e| usage(e.to_string()))?;
    if !(a.speed.is_finite() && a.speed > 0.0) {
        return Err(usage("--speed must be a positive number of m/s"));
    }
    let p = prototype_of(&model, ll, lv).map_err(|e| usage(e.to_string()))?;
    let lm = mass_scale(ll, lv);
    outln!("| | model | prototype |\n|---|---|---|")?;
    outln!(
        "| diameter (m) | {:.4} | {:.3} |",
        model.diameter_m,
        p.diameter_m
    )?;
    if let (Some(lm_), Some(lp)) = (model.length_m, p.length_m) {
        outln!("| length (m) | {lm_:.4} | {lp:.3} |")?;
    }
    outln!("| mass (kg) | {:.3e} | {:.4} |", model.mass_kg, p.mass_kg)?;
    outln!(
        "| density (kg/m^3) | {:.2} | {:.2} |",
        model.density_kgpm3(),
        p.density_kgpm3()
    )?;
    outln!(
        "| wind speed (m/s) | {:.2} | {:.2} |",
        a.speed,
        a.speed / lv
    )?;
    outln!(
        "| Tachikawa number K | {:.3} | {:.3} |",
        model.tachikawa(a.speed, AIR_DENSITY_KGPM3),
        p.tachikawa(a.speed / lv, AIR_DENSITY_KGPM3)
    )?;
    outln!()?;
    outln!(
        "lambda_L = {ll:.6} (1/{:.4}), lambda_V = {lv:.6}, lambda_mass = lambda_L^2 lambda_V^2 = {lm:.4e} (1/{:.0})",
        1.0 / ll,
        1.0 / lm
    )?;
    outln!(
        "K = rho V^2 A / (2 m g), rho = {AIR_DENSITY_KGPM3} kg/m^3, g = 9.81 m/s^2, A = {}",
        if model.length_m.is_some() {
            "D L (broadside)"
        } else {
            "pi D^2 / 4"
        }
    )?;
    Ok(())
}

/// Run `swirl`.
pub fn run_swirl(a: SwirlArgs) -> Result<()> {
    let rc = a.core_radius;
    let s = swirl_ratio(rc, a.vmax, a.flow_rate).map_err(|e| usage(e.to_string()))?;
    outln!(
        "S = pi rc^2 Vmax / Q = pi x {rc}^2 x {} / {} = {s:.4}",
        a.vmax,
        a.flow_rate
    )?;
    Ok(())
}
