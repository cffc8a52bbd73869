//! The settings of a simulated flight, with the defaults every command
//! shares: the object and its start, the vortex and force models, the
//! integrator, turbulence and ensembles, and the posterior predictive
//! draws. [`FlightSettings::default`] is what `simulate`, `compare`,
//! `report` and `process` fly without flags; the command line only turns
//! its flags into these values.
//!
//! No thesis equation lives here: the values select the models of
//! [`crate::wind`], [`crate::aero`] and [`crate::sim`]. Printing warnings
//! (an unconverged posterior) and progress is left to the caller.

mod draws;
mod model;
#[cfg(test)]
mod tests;

pub use draws::{EnsembleSettings, PredictiveSettings};
pub use model::{
    default_vortex, ForceSettings, IntegratorChoice, ModelSettings, PressureChoice, VzChoice,
};

use super::{Air, FlightModel};
use crate::aero::AeroError;
use crate::io::PathPlan;
use crate::object::case_toml::{read_case, CaseError, CaseSpec};
use crate::object::{ObjectError, ObjectKind, ObjectSpec, RotationMode, StartSpec};
use crate::sim::{check_ensemble_size, RunConfig, SampleMode, SimError};
use crate::wind::{ParamError, VortexConfig, WindError};
use std::path::PathBuf;

/// The vortex flown by default: the shipped one fitted to the study's
/// Tests 1 and 2.
pub const DEFAULT_VORTEX: &str = "built-in:vortex-vane5-fitted";
/// The study's vortex as printed.
pub const PRINTED_VORTEX: &str = "built-in:vortex-vane5";
/// The folder of vortices the hanging-object rows are solved in by default:
/// the shipped as-printed ones (Vane 1, 3 and 5), chosen by swirl ratio.
pub const DEFAULT_VORTEX_DIR: &str = "built-in:calibration";
/// Default turbulence intensity inside, outside the core radius (fraction of
/// the local wind speed).
pub const DEFAULT_TURBULENCE: [f64; 2] = [0.20, 0.10];
/// Default turbulence time scale inside, outside the core radius, s.
pub const DEFAULT_TURBULENCE_TIME_S: [f64; 2] = [0.03, 0.06];
/// Default time limit of a flight, s.
pub const DEFAULT_FLIGHT_T_MAX_S: f64 = 3.0;
/// Default fixed step of the study's and the RK4 integrator, s (the
/// study's 0.0035 s).
pub const DEFAULT_FIXED_DT_S: f64 = 0.0035;
/// Largest number of posterior draws flown: 10,000 flights.
pub const MAX_PREDICTIVE: usize = 10_000;
/// Draws flown when the vortex has a `[posterior]` and no number is given:
/// 200, enough for the 5 % and 95 % quantiles to rest on ten draws each.
pub const DEFAULT_PREDICTIVE: usize = 200;
/// What a vortex without a posterior is told when draws are asked for.
pub const NO_POSTERIOR: &str = "--predictive needs a vortex with a [posterior] (write one with `debristrack fit --posterior N --write-vortex FILE`)";

/// Why a flight's settings cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum SettingsError {
    /// A value or combination the settings refuse (said in the command
    /// line's words, which name the same settings).
    #[error("{0}")]
    Invalid(String),
    /// The case file.
    #[error(transparent)]
    Case(#[from] CaseError),
    /// The object or start.
    #[error(transparent)]
    Object(#[from] ObjectError),
    /// The vortex file.
    #[error(transparent)]
    Wind(#[from] WindError),
    /// The vortex file's posterior.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// A force table.
    #[error(transparent)]
    Aero(#[from] AeroError),
    /// The run or turbulence settings.
    #[error(transparent)]
    Sim(#[from] SimError),
}

impl crate::error::InputFault for SettingsError {
    fn is_input_fault(&self) -> bool {
        match self {
            SettingsError::Sim(e) => e.is_input_fault(),
            _ => true,
        }
    }
}

fn invalid(msg: impl Into<String>) -> SettingsError {
    SettingsError::Invalid(msg.into())
}

/// The object: a case file, or its shape, size and mass.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ObjectSettings {
    /// Object and start from a case file (the other fields are then unused).
    pub case: Option<PathBuf>,
    /// Shape.
    pub kind: Option<ObjectKind>,
    /// Diameter, m.
    pub diameter_m: Option<f64>,
    /// Mass, kg.
    pub mass_kg: Option<f64>,
    /// Length, m (cylinders).
    pub length_m: Option<f64>,
    /// Cylinder attitude.
    pub rotation: RotationMode,
}

impl ObjectSettings {
    /// The object of a case file.
    pub fn from_case(path: impl Into<PathBuf>) -> Self {
        ObjectSettings {
            case: Some(path.into()),
            ..ObjectSettings::default()
        }
    }

    /// Whether the object is named at all (a case file or a shape).
    pub fn is_given(&self) -> bool {
        self.case.is_some() || self.kind.is_some()
    }
}

/// The start, overriding a case file's.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StartSettings {
    /// Start radius from the vortex axis, m.
    pub r0_m: Option<f64>,
    /// Start height of the centre above the floor, m.
    pub h0_m: Option<f64>,
    /// Start azimuth, rad (default 0).
    pub theta0_rad: Option<f64>,
}

impl StartSettings {
    /// Whether the start is given in full (or by a case file).
    pub fn is_given(&self, object: &ObjectSettings) -> bool {
        (self.r0_m.is_some() && self.h0_m.is_some()) || object.case.is_some()
    }
}

/// Every setting of a simulated flight.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FlightSettings {
    /// The object.
    pub object: ObjectSettings,
    /// The start.
    pub start: StartSettings,
    /// Vortex, forces, integrator.
    pub model: ModelSettings,
    /// Turbulence and ensemble.
    pub ensemble: EnsembleSettings,
    /// Posterior draws.
    pub predictive: PredictiveSettings,
}

impl FlightSettings {
    /// Every file a flight's settings read.
    pub fn add_inputs(&self, plan: &mut PathPlan) {
        plan.read_opt(self.object.case.as_ref());
        self.model.add_inputs(plan);
    }

    /// The case from the object settings (or the case file), with the
    /// start's overrides. Without `need_start`, an object given by shape
    /// alone starts on the axis, resting on the floor (the caller chooses
    /// the real start).
    pub fn case(&self, need_start: bool) -> Result<CaseSpec, SettingsError> {
        let (o, s) = (&self.object, &self.start);
        let mut case = match &o.case {
            Some(path) => read_case(path)?,
            None => {
                let kind = o.kind.ok_or_else(|| {
                    invalid(
                        "give --object sphere|cylinder with --diameter and --mass, or --case FILE",
                    )
                })?;
                let d = o
                    .diameter_m
                    .ok_or_else(|| invalid("--diameter is required"))?;
                let m = o.mass_kg.ok_or_else(|| invalid("--mass is required"))?;
                let object = ObjectSpec::new(kind, d, o.length_m, m, o.rotation)?;
                let (r0, h0) = match (s.r0_m, s.h0_m) {
                    (Some(r), Some(h)) => (r, h),
                    _ if !need_start => (0.0, object.start_half_height_m()),
                    _ => return Err(invalid("--r0 and --h0 are required (or give --case FILE)")),
                };
                let start = StartSpec::new(&object, r0, h0, s.theta0_rad.unwrap_or(0.0))?;
                return Ok(CaseSpec {
                    name: None,
                    object,
                    start,
                });
            }
        };
        if s.r0_m.is_some() || s.h0_m.is_some() || s.theta0_rad.is_some() {
            let r0 = s.r0_m.unwrap_or(case.start.r0_m);
            let h0 = s.h0_m.unwrap_or(case.start.h0_m);
            let th = s.theta0_rad.unwrap_or(case.start.theta0_rad);
            case.start = StartSpec::new(&case.object, r0, h0, th)?;
        }
        Ok(case)
    }

    /// The flight model in `vortex` (which sets the coefficient multiplier
    /// `parameters.cd_scale`), sampled as `sample`.
    pub fn flight_model(
        &self,
        sample: SampleMode,
        vortex: &VortexConfig,
    ) -> Result<FlightModel, SettingsError> {
        let (m, e) = (&self.model, &self.ensemble);
        if let Some(n) = e.members {
            check_ensemble_size(n, e.max_members)?;
        }
        let run = RunConfig {
            integrator: m.integrator(),
            t_max_s: m.t_max_s,
            sample,
            max_steps: m.max_steps,
        };
        run.validate()?;
        Ok(FlightModel {
            air: Air::default(),
            run,
            drag: m.forces.drag_curve()?,
            coefficients: m.forces.cylinder_table()?,
            pressure_force: !m.forces.no_pressure_force,
            turbulence: e.turbulence()?,
            tabulate_wind: !m.exact_wind,
            cd_scale: vortex.cd_scale(),
        })
    }
}
