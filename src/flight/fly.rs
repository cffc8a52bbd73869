//! One flight from a case: the object, the vortex and the model choices put
//! together, run to ground impact or the time limit. This is what
//! `simulate`, `compare`, ensembles and benchmarks call.

use super::cylinder::CylinderDynamics;
use super::pressure::PressureForce;
use super::sphere::SphereDynamics;
use super::{Air, Flow};
use crate::aero::drag_fast::FastDragCurve;
use crate::aero::{CylinderCoefficients, DragCurve, StandardDragCurve};
use crate::object::{ObjectKind, ObjectSpec, RotationMode, StartSpec};
use crate::sim::{
    run_ensemble, simulate, EnsembleSummary, Outcome, RunConfig, Sample, SimError, State,
    TurbulenceSpec, TurbulentWind,
};
use crate::wind::tabulated::TabulatedWind;
use crate::wind::WindField;

/// The model choices of a flight besides the vortex.
#[derive(Debug)]
pub struct FlightModel {
    /// Air and gravity.
    pub air: Air,
    /// Integrator, time limit, sampling.
    pub run: RunConfig,
    /// Sphere drag curve.
    pub drag: Box<dyn DragCurve>,
    /// Cylinder coefficients.
    pub coefficients: CylinderCoefficients,
    /// Include the pressure force.
    pub pressure_force: bool,
    /// Turbulent perturbation, if any.
    pub turbulence: Option<TurbulenceSpec>,
    /// Tabulate a steady axisymmetric wind for speed ([`TabulatedWind`]).
    pub tabulate_wind: bool,
    /// Multiplier of the sphere's drag coefficient and of every cylinder
    /// coefficient (a vortex file's `parameters.cd_scale`; 1: as tabulated).
    pub cd_scale: f64,
}

impl Default for FlightModel {
    fn default() -> Self {
        FlightModel {
            air: Air::default(),
            run: RunConfig::default(),
            drag: Box::new(StandardDragCurve),
            coefficients: CylinderCoefficients::builtin(),
            pressure_force: true,
            turbulence: None,
            tabulate_wind: true,
            cd_scale: 1.0,
        }
    }
}

/// A ready-to-fly object in a vortex. Building it does the one-off work
/// (tabulating the pressure force); [`Flight::fly`] can then be called many
/// times, from many threads.
#[derive(Debug)]
pub struct Flight<'a> {
    /// The object.
    pub object: ObjectSpec,
    /// The vortex.
    pub wind: &'a dyn WindField,
    /// The model choices.
    pub model: &'a FlightModel,
    pressure: PressureForce,
    fast: Option<TabulatedWind<'a>>,
    drag: FastDragCurve,
    coefficients: CylinderCoefficients,
}

impl<'a> Flight<'a> {
    /// Prepare `object` to fly in `wind` under `model`.
    pub fn new(
        object: ObjectSpec,
        wind: &'a dyn WindField,
        model: &'a FlightModel,
    ) -> Result<Self, SimError> {
        let pressure = PressureForce::for_object(&object, wind, model.pressure_force);
        Self::from_parts(
            object,
            wind,
            model,
            pressure,
            FastDragCurve::new(model.drag.as_ref()),
        )
    }

    /// As [`Flight::new`] with the pressure force and the (unscaled) drag
    /// table given: a caller that flies many vortices sharing one pressure
    /// field (a fit) builds them once. `model.cd_scale` is applied here.
    pub fn from_parts(
        object: ObjectSpec,
        wind: &'a dyn WindField,
        model: &'a FlightModel,
        pressure: PressureForce,
        drag: FastDragCurve,
    ) -> Result<Self, SimError> {
        Self::from_parts_scaled(
            object,
            wind,
            model,
            pressure,
            drag,
            model.cd_scale,
            model.tabulate_wind,
        )
    }

    /// As [`Flight::from_parts`] with the coefficient multiplier and the
    /// choice of tabulating the wind given here instead of by `model` (a
    /// posterior draw carries its own `cd_scale`).
    pub fn from_parts_scaled(
        object: ObjectSpec,
        wind: &'a dyn WindField,
        model: &'a FlightModel,
        pressure: PressureForce,
        drag: FastDragCurve,
        cd_scale: f64,
        tabulate_wind: bool,
    ) -> Result<Self, SimError> {
        model.run.validate()?;
        if let Some(t) = &model.turbulence {
            t.validate()?;
        }
        if !(cd_scale.is_finite() && cd_scale > 0.0) {
            return Err(SimError::Config {
                what: "cd_scale (finite, > 0)",
                value: cd_scale,
            });
        }
        let fast = if tabulate_wind {
            TabulatedWind::new(wind)
        } else {
            None
        };
        Ok(Flight {
            object,
            wind,
            model,
            pressure,
            fast,
            drag: drag.scaled(cd_scale),
            coefficients: model.coefficients.scaled(cd_scale),
        })
    }

    /// Fly from rest at `start`; `seed` draws the turbulence (ignored without
    /// turbulence). Samples go to `sink`.
    pub fn fly(
        &self,
        start: &StartSpec,
        seed: u64,
        sink: &mut dyn FnMut(&Sample),
    ) -> Result<Outcome, SimError> {
        let turbulence = match &self.model.turbulence {
            Some(spec) => Some(TurbulentWind::new(spec, 0.0, self.model.run.t_max_s, seed)?),
            None => None,
        };
        let flow = Flow {
            wind: self.field(),
            turbulence: turbulence.as_ref(),
        };
        let s0 = State::at_rest(start.position_m().into());
        let o = &self.object;
        match o.kind {
            ObjectKind::Sphere => {
                let d = SphereDynamics {
                    flow,
                    drag: &self.drag,
                    pressure: &self.pressure,
                    air: self.model.air,
                    diameter_m: o.diameter_m,
                    mass_kg: o.mass_kg,
                };
                simulate(&d, s0, 0.0, &self.model.run, sink)
            }
            ObjectKind::Cylinder => {
                let d = CylinderDynamics {
                    flow,
                    coefficients: &self.coefficients,
                    pressure: &self.pressure,
                    air: self.model.air,
                    diameter_m: o.diameter_m,
                    length_m: o.length_m.unwrap_or(o.diameter_m),
                    mass_kg: o.mass_kg,
                    free: o.rotation == RotationMode::Free,
                };
                simulate(&d, s0, 0.0, &self.model.run, sink)
            }
        }
    }

    /// Fly `members` turbulent members from `start` (member seeds from
    /// `seed`) and summarise radial location, radius and height at `times`
    /// (quantities 0, 1, 2 of the summary).
    pub fn run_ensemble(
        &self,
        start: &StartSpec,
        members: usize,
        seed: u64,
        times: &[f64],
        progress: crate::sim::Progress<'_>,
    ) -> Result<EnsembleSummary, SimError> {
        run_ensemble(
            members,
            seed,
            times,
            |_i, member_seed, push| {
                self.fly(start, member_seed, &mut |s| {
                    let p = s.state.position_m;
                    let radius = (p[0] * p[0] + p[1] * p[1]).sqrt();
                    push(s.t_s, [p.norm(), radius, p[2]]);
                })
                .map(|_| ())
            },
            progress,
        )
    }

    /// The field flown through: the table when there is one.
    pub fn field(&self) -> &dyn WindField {
        match &self.fast {
            Some(t) => t,
            None => self.wind,
        }
    }

    /// Every model choice, one per line, for run headers and reports.
    pub fn describe(&self) -> Vec<String> {
        let m = self.model;
        let mut lines = vec![format!("object: {}", self.object.describe())];
        lines.extend(
            self.field()
                .describe()
                .into_iter()
                .map(|l| format!("vortex: {l}")),
        );
        lines.push(format!("integrator: {}", m.run.integrator.describe()));
        lines.push(format!("time limit: {} s", m.run.t_max_s));
        match self.object.kind {
            ObjectKind::Sphere => lines.push(format!("drag: {}", self.drag.describe())),
            ObjectKind::Cylinder => lines.push(format!(
                "cylinder coefficients: {}",
                self.coefficients.describe()
            )),
        }
        lines.push(self.pressure.describe());
        lines.push(format!(
            "air: rho {} kg/m^3, nu {:e} m^2/s, g {} m/s^2; buoyancy of the object's own volume",
            m.air.rho_kgpm3, m.air.nu_m2ps, m.air.g_mps2
        ));
        lines.push(match &m.turbulence {
            None => "turbulence: none".into(),
            Some(t) => format!(
                "turbulence: Ornstein-Uhlenbeck, intensity {} inside rc / {} outside (fraction of local wind speed), time scale {} s / {} s",
                t.intensity_inside, t.intensity_outside, t.time_scale_inside_s, t.time_scale_outside_s
            ),
        });
        lines
    }
}
