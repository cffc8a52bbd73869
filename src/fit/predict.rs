//! The model's prediction of every observation of a fit's data for a
//! parameter vector, and the weighted residuals the solver minimises.
//!
//! * A **flight** is flown from rest at its case's start in its vortex with
//!   the parameters set, and sampled at the experiment's frame times. A
//!   track gives three observations per frame (x, y, z), a bare series one
//!   (the radial location, the distance from the vortex origin). After a
//!   simulated landing the object stays at its impact point, so a model that
//!   lands early pays for every frame it misses. Where the batch gives the
//!   measured landing time and speed, they are observations too.
//! * A **hanging row** is solved for its equilibrium radius in its swirl's
//!   vortex with the row's Vmax ([`crate::equilibrium`]).
//!
//! Each observation's residual is `(predicted - measured) / sigma`, with the
//! sigmas of [`super::weights::Weights`]. A model that fails (a flight that
//! diverges, a row with no equilibrium) gives [`FAILED_RESIDUAL`] for each
//! of the item's observations, so the solver backs away from it. No thesis
//! equation. Left to callers: the data and free parameters
//! ([`super::problem`]), the solver ([`super::solve`]) and the tables
//! ([`super::write`]).

use super::problem::{FlightItem, HangItem, Item, Problem};
use crate::aero::{SphereQuadrature, StandardDragCurve};
use crate::compare::SimulatedPath;
use crate::equilibrium::{solve_hang, HangSetup};
use crate::flight::pressure::PressureForce;
use crate::flight::{Air, Flight, FlightModel};
use crate::object::ObjectKind;
use crate::wind::{ParamSlot, PressureModel, VortexConfig};

/// Residual given to each observation of an item whose model failed.
pub const FAILED_RESIDUAL: f64 = 1e3;

/// What an observation is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ObsKind {
    /// Tracked x, m.
    X,
    /// Tracked y, m.
    Y,
    /// Tracked z, m.
    Z,
    /// Radial location (distance from the vortex origin), m.
    Radial,
    /// Landing time, s.
    FinalTime,
    /// Landing speed, m/s.
    FinalVelocity,
    /// Hanging radius, m.
    HangRadius,
}

impl ObsKind {
    /// Name in tables.
    pub fn name(self) -> &'static str {
        match self {
            ObsKind::X => "x_m",
            ObsKind::Y => "y_m",
            ObsKind::Z => "z_m",
            ObsKind::Radial => "radial_location_m",
            ObsKind::FinalTime => "final_time_s",
            ObsKind::FinalVelocity => "final_velocity_mps",
            ObsKind::HangRadius => "hang_radius_m",
        }
    }
}

/// One observation with the model's prediction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Obs {
    /// What it is.
    pub kind: ObsKind,
    /// Frame time, s (flights' frame observations).
    pub time_s: Option<f64>,
    /// Measured value.
    pub measured: f64,
    /// Predicted value (NaN when the model failed).
    pub predicted: f64,
    /// Its sigma.
    pub sigma: f64,
}

impl Obs {
    /// `(predicted - measured) / sigma`, or [`FAILED_RESIDUAL`].
    pub fn residual(&self) -> f64 {
        let r = (self.predicted - self.measured) / self.sigma;
        if r.is_finite() {
            r
        } else {
            FAILED_RESIDUAL
        }
    }
}

/// An item's observations under one parameter vector.
#[derive(Debug, Clone, PartialEq)]
pub struct ItemEval {
    /// Every observation, in order.
    pub obs: Vec<Obs>,
    /// The model's failure, if it failed.
    pub failure: Option<String>,
    /// Radial location at each frame `(time, measured, predicted)` (flights).
    pub radial: Vec<(f64, f64, f64)>,
    /// Simulated landing time on the experiment's clock (flights that land).
    pub landed_s: Option<f64>,
}

impl Problem {
    /// Observations of item `i` under parameters `p`.
    pub fn eval_item(&self, i: usize, p: &[f64]) -> ItemEval {
        match &self.items[i] {
            Item::Flight(f) => self.eval_flight(f, p),
            Item::Hang(h) => self.eval_hang(h, p),
        }
    }

    /// Weighted residuals of items `subset` under `p`, concatenated.
    pub fn residuals(&self, subset: &[usize], p: &[f64]) -> Vec<f64> {
        subset
            .iter()
            .flat_map(|&i| self.eval_item(i, p).obs.into_iter().map(|o| o.residual()))
            .collect()
    }

    /// How many observations items `subset` have.
    pub fn count_obs(&self, subset: &[usize]) -> usize {
        subset
            .iter()
            .map(|&i| match &self.items[i] {
                Item::Flight(f) => {
                    let per = if f.experiment.positions_m.is_some() {
                        3
                    } else {
                        1
                    };
                    per * f.experiment.times_s.len()
                        + usize::from(f.final_time_s.is_some())
                        + usize::from(f.final_velocity_mps.is_some())
                }
                Item::Hang(_) => 1,
            })
            .sum()
    }

    /// Whether a free parameter changes the pressure of `vortex` (a cubic
    /// pressure is measured and fixed; a cyclostrophic one follows Vtheta).
    fn pressure_varies(&self, vortex: &VortexConfig) -> bool {
        vortex.pressure.model == PressureModel::Cyclostrophic
            && self.free.iter().any(|f| {
                matches!(
                    f.spec.slot,
                    ParamSlot::CoreRadius | ParamSlot::VThetaMax | ParamSlot::DecayExponent
                )
            })
    }

    fn eval_flight(&self, f: &FlightItem, p: &[f64]) -> ItemEval {
        let exp = &f.experiment;
        let t0 = exp.times_s[0];
        let flown = self.fly(f, p);
        let mut obs = Vec::new();
        let mut radial = Vec::new();
        let sig = self.weights.position_m;
        let (path, failure) = match flown {
            Ok(path) => (Some(path), None),
            Err(e) => (None, Some(e)),
        };
        let at = |t: f64| -> Option<crate::Vec3> {
            let path = path.as_ref()?;
            path.position_at(t - t0)
                .or_else(|| path.positions_m.last().copied())
        };
        for (k, &t) in exp.times_s.iter().enumerate() {
            let q = at(t);
            let pred_r = q.map_or(f64::NAN, |q| q.norm());
            radial.push((t, exp.radial_m[k], pred_r));
            match &exp.positions_m {
                Some(ps) => {
                    for (axis, kind) in [ObsKind::X, ObsKind::Y, ObsKind::Z].into_iter().enumerate()
                    {
                        obs.push(Obs {
                            kind,
                            time_s: Some(t),
                            measured: ps[k][axis],
                            predicted: q.map_or(f64::NAN, |q| q[axis]),
                            sigma: sig,
                        });
                    }
                }
                None => obs.push(Obs {
                    kind: ObsKind::Radial,
                    time_s: Some(t),
                    measured: exp.radial_m[k],
                    predicted: pred_r,
                    sigma: sig,
                }),
            }
        }
        let end = path.as_ref().map(|p| {
            (
                p.end_s() + t0,
                p.landed,
                p.velocities_mps.last().map_or(f64::NAN, |v| v.norm()),
            )
        });
        if let Some(ft) = f.final_time_s {
            obs.push(Obs {
                kind: ObsKind::FinalTime,
                time_s: None,
                measured: ft,
                predicted: end.map_or(f64::NAN, |e| e.0),
                sigma: self.weights.final_time_s,
            });
        }
        if let Some(fv) = f.final_velocity_mps {
            obs.push(Obs {
                kind: ObsKind::FinalVelocity,
                time_s: None,
                measured: fv,
                predicted: end.map_or(f64::NAN, |e| e.2),
                sigma: self.weights.final_velocity_mps,
            });
        }
        ItemEval {
            obs,
            failure,
            radial,
            landed_s: end.and_then(|e| e.1.then_some(e.0)),
        }
    }

    /// Fly `f` under `p` (every step kept, on the flight's own clock).
    fn fly(&self, f: &FlightItem, p: &[f64]) -> Result<SimulatedPath, String> {
        let vortex = self.vortex_at(&f.vortex, p);
        let wind = vortex.build().map_err(|e| e.to_string())?;
        let model = FlightModel {
            air: Air::default(),
            run: self.run,
            drag: Box::new(StandardDragCurve),
            coefficients: self.coefficients.clone(),
            pressure_force: self.pressure_force,
            turbulence: None,
            tabulate_wind: false,
            cd_scale: vortex.cd_scale(),
        };
        let pressure = if !self.pressure_force {
            PressureForce::Off
        } else if f.object.kind == ObjectKind::Sphere && self.pressure_varies(&f.vortex) {
            // The same surface integral at each step, instead of a table
            // rebuilt for every parameter vector.
            PressureForce::Quadrature {
                radius_m: f.object.diameter_m / 2.0,
                quad: SphereQuadrature::default(),
            }
        } else {
            crate::flight::predictive::cached_pressure(&f.object, wind.as_ref(), &f.vortex)
        };
        let flight =
            Flight::from_parts(f.object, wind.as_ref(), &model, pressure, self.drag.clone())
                .map_err(|e| e.to_string())?;
        let mut path = SimulatedPath::default();
        let outcome = flight
            .fly(&f.start, 0, &mut |s| path.push(s))
            .map_err(|e| e.to_string())?;
        path.landed = outcome.end.landed();
        Ok(path)
    }

    fn eval_hang(&self, h: &HangItem, p: &[f64]) -> ItemEval {
        let vortex = self.vortex_at(&h.vortex, p);
        let k = vortex.cd_scale();
        let drag = self.drag.clone().scaled(k);
        let coefficients = self.coefficients.scaled(k);
        let setup = HangSetup {
            suspension_height_m: self.suspension_height_m,
            air: Air::default(),
            drag: &drag,
            coefficients: &coefficients,
            pressure_force: self.pressure_force,
        };
        let solved = vortex.build().map_err(|e| e.to_string()).and_then(|w| {
            solve_hang(&h.object, h.row.string_length_m, w.as_ref(), &setup)
                .map_err(|e| e.to_string())
        });
        let (predicted, failure) = match solved {
            Ok(eq) => (eq.r_m, None),
            Err(e) => (f64::NAN, Some(e)),
        };
        ItemEval {
            obs: vec![Obs {
                kind: ObsKind::HangRadius,
                time_s: None,
                measured: h.row.measured_r_m,
                predicted,
                sigma: self.weights.hang_radius_m,
            }],
            failure,
            radial: Vec::new(),
            landed_s: None,
        }
    }
}
