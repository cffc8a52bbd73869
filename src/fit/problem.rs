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
use crate::wind::{ParamPrior, ParamSpec, PriorShape, Priors, VortexConfig};

pub use super::predict::{ItemEval, Obs, ObsKind, FAILED_RESIDUAL};
pub use super::weights::{
    Weights, DEFAULT_SIGMA_FINAL_TIME_S, DEFAULT_SIGMA_FINAL_VELOCITY_MPS,
    DEFAULT_SIGMA_HANG_RADIUS_M, DEFAULT_SIGMA_POSITION_M,
};

/// A parameter the fit estimates, with its prior and bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeParam {
    /// Name, meaning, unit and physical range.
    pub spec: ParamSpec,
    /// Its prior (the vortex file's `[priors]` entry, or the default).
    pub prior: ParamPrior,
    /// Lower bound used: the prior's support, narrowed by `--bound`.
    pub min: f64,
    /// Upper bound used.
    pub max: f64,
}

impl FreeParam {
    /// A free parameter with `prior` over its whole support.
    pub fn new(prior: ParamPrior) -> Self {
        let (min, max) = prior.support();
        FreeParam {
            spec: prior.spec.clone(),
            prior,
            min,
            max,
        }
    }

    /// Log prior density at `x`, normalised over the bounds used (a
    /// uniform is `1 / (max - min)`, a normal is truncated to them); `-inf`
    /// outside them.
    pub fn log_prior(&self, x: f64) -> f64 {
        self.prior.log_density_within(x, self.min, self.max)
    }

    /// The curvature the prior adds to `-log posterior` in the Laplace
    /// approximation: `1/sd^2` for a normal; for a uniform, that of a
    /// normal with the uniform's variance, `12 / (max - min)^2`, so that a
    /// direction the data leave flat is bounded by the prior (its Gaussian
    /// then integrates to `sqrt(2 pi / 12) = 0.72` of the uniform's mass
    /// instead of growing without bound).
    pub fn prior_curvature(&self) -> f64 {
        match self.prior.shape {
            PriorShape::Uniform { .. } => 12.0 / ((self.max - self.min) * (self.max - self.min)),
            PriorShape::Normal { sd, .. } => 1.0 / (sd * sd),
        }
    }

    /// The point at `u` in `[0, 1]` of the range starts are spread over
    /// (the bounds, or a normal's mean ± 3 sd inside them).
    pub fn spread(&self, u: f64) -> f64 {
        self.prior.spread_within(u, self.min, self.max)
    }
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
    /// The constraints a fitted wind must keep (the first item's vortex
    /// file's `[priors]`; its per-parameter priors are in [`FreeParam`]).
    pub constraints: Option<Priors>,
}

impl Problem {
    /// A problem with the default force model (standard drag curve, shipped
    /// cylinder coefficients, pressure force, adaptive integrator, 3 s limit).
    pub fn new(items: Vec<Item>, free: Vec<FreeParam>) -> Self {
        let constraints = items.first().and_then(|i| i.vortex().priors().ok());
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
            constraints,
        }
    }

    /// Why parameters `p` break a constraint (flux limit, continuity) of
    /// items `subset`'s vortices, or `None`.
    pub fn violation(&self, subset: &[usize], p: &[f64]) -> Option<String> {
        let c = self.constraints.as_ref()?;
        subset.iter().find_map(|&i| {
            let v = self.vortex_at(self.items.get(i)?.vortex(), p);
            c.violation(&v)
        })
    }

    /// How far parameters `p` put the updraft's flux over the flow rate, as
    /// a share of the flow rate (0 inside the limit, or with it off): the
    /// solver's penalty.
    pub fn flux_excess(&self, subset: &[usize], p: &[f64]) -> f64 {
        if !self.constraints.as_ref().is_some_and(|c| c.flux_limit) {
            return 0.0;
        }
        subset
            .iter()
            .filter_map(|&i| {
                let v = self.vortex_at(self.items.get(i)?.vortex(), p);
                let q = v.parameters.flow_rate_m3ps?;
                let flux = v.updraft()?.peak_flux_m3ps().abs();
                Some((flux / q - 1.0).max(0.0))
            })
            .fold(0.0, f64::max)
    }

    /// The log prior of `p` (sum over the free parameters), `-inf` outside
    /// the bounds or when a constraint is broken.
    pub fn log_prior(&self, subset: &[usize], p: &[f64]) -> f64 {
        let lp: f64 = self.free.iter().zip(p).map(|(f, &x)| f.log_prior(x)).sum();
        if lp == f64::NEG_INFINITY || self.violation(subset, p).is_some() {
            return f64::NEG_INFINITY;
        }
        lp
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
