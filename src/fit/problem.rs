//! What a fit compares: the data items (measured flights and hanging rows),
//! the free parameters with their bounds, the weights and the force model,
//! and how a parameter vector sets each item's vortex. No thesis equation.
//!
//! The prediction of every observation and the residuals are in
//! [`super::predict`] (its types re-exported here). Left to callers: the
//! solver ([`super::solve`]) and the tables ([`super::write`]).

use crate::aero::drag_fast::FastDragCurve;
use crate::aero::{CylinderCoefficients, StandardDragCurve};
use crate::compare::Experiment;
use crate::equilibrium::table::HangRow;
use crate::object::{ObjectSpec, StartSpec};
use crate::sim::{Integrator, RunConfig, SampleMode};
use crate::wind::{ParamSpec, VortexConfig};

pub use super::predict::{ItemEval, Obs, ObsKind, FAILED_RESIDUAL};
pub use super::weights::{
    Weights, DEFAULT_SIGMA_FINAL_TIME_S, DEFAULT_SIGMA_FINAL_VELOCITY_MPS,
    DEFAULT_SIGMA_HANG_RADIUS_M, DEFAULT_SIGMA_POSITION_M,
};

/// A parameter the fit estimates, with its bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeParam {
    /// Name, meaning, unit and default bounds.
    pub spec: ParamSpec,
    /// Lower bound used.
    pub min: f64,
    /// Upper bound used.
    pub max: f64,
}

/// A measured flight.
#[derive(Debug, Clone)]
pub struct FlightItem {
    /// Display name.
    pub name: String,
    /// The measurements.
    pub experiment: Experiment,
    /// The object.
    pub object: ObjectSpec,
    /// Its start (at rest).
    pub start: StartSpec,
    /// Measured landing time, s (the experiment's clock).
    pub final_time_s: Option<f64>,
    /// Measured landing speed, m/s.
    pub final_velocity_mps: Option<f64>,
    /// The vortex before the fit.
    pub vortex: VortexConfig,
}

/// A hanging-table row.
#[derive(Debug, Clone)]
pub struct HangItem {
    /// Display name (`file:line`).
    pub name: String,
    /// The row.
    pub row: HangRow,
    /// The object.
    pub object: ObjectSpec,
    /// Its swirl's vortex with the row's Vmax.
    pub vortex: VortexConfig,
}

/// One item of data.
#[derive(Debug, Clone)]
pub enum Item {
    /// A flight.
    Flight(FlightItem),
    /// A hanging row.
    Hang(HangItem),
}

impl Item {
    /// Display name.
    pub fn name(&self) -> &str {
        match self {
            Item::Flight(f) => &f.name,
            Item::Hang(h) => &h.name,
        }
    }

    /// The vortex the item is predicted in, before the fit.
    pub fn vortex(&self) -> &VortexConfig {
        match self {
            Item::Flight(f) => &f.vortex,
            Item::Hang(h) => &h.vortex,
        }
    }
}

/// A fit's data, free parameters, weights and force model.
#[derive(Debug, Clone)]
pub struct Problem {
    /// The data.
    pub items: Vec<Item>,
    /// The free parameters.
    pub free: Vec<FreeParam>,
    /// The weights.
    pub weights: Weights,
    /// Integrator and time limit of the flights.
    pub run: RunConfig,
    /// Sphere drag (before `cd_scale`).
    pub drag: FastDragCurve,
    /// Cylinder coefficients (before `cd_scale`).
    pub coefficients: CylinderCoefficients,
    /// Include the pressure force.
    pub pressure_force: bool,
    /// Suspension height of the hanging rows, m.
    pub suspension_height_m: f64,
}

impl Problem {
    /// A problem with the default force model (standard drag curve, shipped
    /// cylinder coefficients, pressure force, adaptive integrator, 3 s limit).
    pub fn new(items: Vec<Item>, free: Vec<FreeParam>) -> Self {
        Problem {
            items,
            free,
            weights: Weights::default(),
            run: RunConfig {
                integrator: Integrator::adaptive(),
                t_max_s: 3.0,
                sample: SampleMode::EveryStep,
                ..RunConfig::default()
            },
            drag: FastDragCurve::new(&StandardDragCurve),
            coefficients: CylinderCoefficients::builtin(),
            pressure_force: true,
            suspension_height_m: crate::equilibrium::DEFAULT_SUSPENSION_HEIGHT_M,
        }
    }

    /// The starting values for items `subset`: each free parameter as the
    /// first item's vortex has it.
    pub fn initial(&self, subset: &[usize]) -> Vec<f64> {
        let v = subset
            .first()
            .and_then(|&i| self.items.get(i))
            .map(Item::vortex);
        self.free
            .iter()
            .map(|f| v.map_or(0.5 * (f.min + f.max), |v| v.param(f.spec.slot)))
            .collect()
    }

    /// `vortex` with the free parameters set to `p`.
    pub fn vortex_at(&self, vortex: &VortexConfig, p: &[f64]) -> VortexConfig {
        let mut v = vortex.clone();
        for (f, &x) in self.free.iter().zip(p) {
            v.set_param(f.spec.slot, x);
        }
        v
    }
}
