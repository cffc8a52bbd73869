//! Tachikawa scaling of debris models and the swirl ratio of a vortex
//! (study section 2.1.3, Eq. 2.11-2.13, Tables 2.1 and 2.4; docs/design.md §10).
//!
//! The Tachikawa number `K = rho V^2 A / (2 m g)` (Eq. 2.12) compares
//! aerodynamic force with weight. Holding it equal between model and
//! prototype with the gravity and air-density scales at 1 gives the mass
//! scale `lambda_mass = lambda_L^2 lambda_V^2` (Eq. 2.13). The swirl ratio at
//! the core radius is `S = pi rc^2 Vmax / Q` (Eq. 2.11).
//!
//! `A` is the reference area of the object: broadside `D L` for a cylinder,
//! `pi D^2 / 4` for a sphere. Which speed to quote `K` at is the caller's
//! choice.

use crate::value_text::show_value;
use thiserror::Error;

/// Standard gravity, m/s^2.
pub const GRAVITY_MPS2: f64 = 9.81;
/// Air density, kg/m^3.
pub const AIR_DENSITY_KGPM3: f64 = 1.2;
/// Smallest volume inflow rate of [`swirl_ratio`], m^3/s (1 cm^3/s).
pub const MIN_FLOW_RATE_M3PS: f64 = 1e-6;
/// Largest volume inflow rate of [`swirl_ratio`], m^3/s (1e4: a thousand
/// times the study's simulator, 7.6-11.5 m^3/s).
pub const MAX_FLOW_RATE_M3PS: f64 = 1e4;

/// A model or prototype object.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DebrisSize {
    /// Diameter, m.
    pub diameter_m: f64,
    /// Length, m (None for a sphere).
    pub length_m: Option<f64>,
    /// Mass, kg.
    pub mass_kg: f64,
}

/// A value that cannot be scaled.
#[derive(Debug, Error, PartialEq)]
pub enum ScalingError {
    /// Not a finite positive number.
    #[error("{what} = {} must be a finite number greater than zero", show_value(*value))]
    NotPositive {
        /// Which value.
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// A value outside its physical range.
    #[error(transparent)]
    OutOfRange(#[from] crate::error::OutOfRange),
    /// A ratio like `1/6` that cannot be read.
    #[error("cannot read scale {text:?}: give a ratio like 1/6 or a number like 0.1667")]
    Ratio {
        /// The text.
        text: String,
    },
}

crate::error::input_fault_always!(ScalingError);

/// `value` within `[min, max]` `unit`, else [`ScalingError::OutOfRange`].
fn within(
    what: &'static str,
    value: f64,
    range: (f64, f64),
    unit: &'static str,
) -> Result<f64, ScalingError> {
    Ok(crate::error::check_range(what, value, range, unit)?)
}

fn positive(what: &'static str, value: f64) -> Result<f64, ScalingError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ScalingError::NotPositive { what, value })
    }
}

/// Parse a scale written `1/6`, `1:6` or `0.1667`.
pub fn parse_ratio(text: &str) -> Result<f64, ScalingError> {
    let t = text.trim();
    let bad = || ScalingError::Ratio {
        text: text.to_string(),
    };
    let v = match t.split_once(['/', ':']) {
        Some((a, b)) => {
            let a: f64 = a.trim().parse().map_err(|_| bad())?;
            let b: f64 = b.trim().parse().map_err(|_| bad())?;
            a / b
        }
        None => t.parse().map_err(|_| bad())?,
    };
    positive("scale", v)
}

impl DebrisSize {
    /// Check the sizes.
    pub fn new(diameter_m: f64, length_m: Option<f64>, mass_kg: f64) -> Result<Self, ScalingError> {
        Ok(DebrisSize {
            diameter_m: positive("diameter", diameter_m)?,
            length_m: length_m.map(|l| positive("length", l)).transpose()?,
            mass_kg: positive("mass", mass_kg)?,
        })
    }

    /// Volume, m^3.
    pub fn volume_m3(&self) -> f64 {
        let d = self.diameter_m;
        match self.length_m {
            Some(l) => std::f64::consts::PI * d * d / 4.0 * l,
            None => std::f64::consts::PI * d * d * d / 6.0,
        }
    }

    /// Reference area for the Tachikawa number, m^2.
    pub fn reference_area_m2(&self) -> f64 {
        let d = self.diameter_m;
        match self.length_m {
            Some(l) => d * l,
            None => std::f64::consts::PI * d * d / 4.0,
        }
    }

    /// Mean density, kg/m^3.
    pub fn density_kgpm3(&self) -> f64 {
        self.mass_kg / self.volume_m3()
    }

    /// Tachikawa number at wind speed `v` (Eq. 2.12).
    pub fn tachikawa(&self, v_mps: f64, rho: f64) -> f64 {
        tachikawa_number(
            rho,
            v_mps,
            self.reference_area_m2(),
            self.mass_kg,
            GRAVITY_MPS2,
        )
    }
}

/// `K = rho V^2 A / (2 m g)` (Eq. 2.12).
pub fn tachikawa_number(rho: f64, v_mps: f64, area_m2: f64, mass_kg: f64, g: f64) -> f64 {
    rho * v_mps * v_mps * area_m2 / (2.0 * mass_kg * g)
}

/// `lambda_mass = lambda_L^2 lambda_V^2` (Eq. 2.13, gravity and density at
/// scale 1).
pub fn mass_scale(length_scale: f64, velocity_scale: f64) -> f64 {
    length_scale * length_scale * velocity_scale * velocity_scale
}

/// The prototype of a model at length scale `lambda_L` and velocity scale
/// `lambda_V` (model / prototype).
pub fn prototype_of(
    model: &DebrisSize,
    length_scale: f64,
    velocity_scale: f64,
) -> Result<DebrisSize, ScalingError> {
    let ll = positive("length scale", length_scale)?;
    let lv = positive("velocity scale", velocity_scale)?;
    DebrisSize::new(
        model.diameter_m / ll,
        model.length_m.map(|l| l / ll),
        model.mass_kg / mass_scale(ll, lv),
    )
}

/// Swirl ratio at the core radius, `S = pi rc^2 Vmax / Q` (Eq. 2.11), with
/// rc and Vmax within [`crate::wind::limits`] and Q within
/// [`MIN_FLOW_RATE_M3PS`] to [`MAX_FLOW_RATE_M3PS`].
pub fn swirl_ratio(
    core_radius_m: f64,
    v_theta_max_mps: f64,
    flow_rate_m3ps: f64,
) -> Result<f64, ScalingError> {
    use crate::wind::limits::{MAX_VORTEX_EXTENT_M, MAX_WIND_SPEED_MPS, MIN_CORE_RADIUS_M};
    let rc = positive("core radius", core_radius_m)?;
    let v = positive("Vmax", v_theta_max_mps)?;
    let q = positive("flow rate", flow_rate_m3ps)?;
    within(
        "core radius",
        rc,
        (MIN_CORE_RADIUS_M, MAX_VORTEX_EXTENT_M),
        "m",
    )?;
    within("Vmax", v, (0.0, MAX_WIND_SPEED_MPS), "m/s")?;
    let flow = (MIN_FLOW_RATE_M3PS, MAX_FLOW_RATE_M3PS);
    within("flow rate", q, flow, "m^3/s")?;
    // Finite and positive within these ranges; checked all the same.
    positive("swirl ratio", std::f64::consts::PI * rc * rc * v / q)
}

#[cfg(test)]
mod tests;
