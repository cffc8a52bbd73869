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

use super::predictive::PredictivePlan;
use super::{Air, FlightModel};
use crate::aero::{
    read_cylinder_table, read_drag_table, AeroError, CylinderCoefficients, DragCurve,
    StandardDragCurve,
};
use crate::io::{parse_source, CalibrationSource, PathPlan};
use crate::object::case_toml::{read_case, CaseError, CaseSpec};
use crate::object::{ObjectError, ObjectKind, ObjectSpec, RotationMode, StartSpec};
use crate::sim::integrate::{DEFAULT_DT_MAX_S, DEFAULT_RTOL};
use crate::sim::{
    check_ensemble_size, Integrator, RunConfig, SampleMode, SimError, TurbulenceSpec,
    DEFAULT_MAX_MEMBERS, DEFAULT_MAX_STEPS,
};
use crate::wind::{ParamError, PressureModel, VortexConfig, WindError};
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

/// Where the vertical wind comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum VzChoice {
    /// The vortex file's choice.
    #[default]
    File,
    /// From mass continuity of the radial model, zero on the floor.
    Continuity,
    /// No vertical wind.
    Zero,
}

/// Which pressure model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PressureChoice {
    /// The vortex file's choice.
    #[default]
    File,
    /// The study's Eq. 3.18 cubic.
    Cubic,
    /// dP/dr = rho Vtheta^2 / r.
    Cyclostrophic,
}

/// Which integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum IntegratorChoice {
    /// The study's constant-acceleration step (Eq. 3.5-3.6).
    Thesis,
    /// Classic fourth-order Runge-Kutta, fixed step.
    Rk4,
    /// Dormand-Prince 5(4) with error control.
    #[default]
    Adaptive,
}

/// The force-model files and switches.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ForceSettings {
    /// Leave out the pressure force.
    pub no_pressure_force: bool,
    /// Sphere drag curve `reynolds,cd` (None: Clift & Gauvin 1970).
    pub drag_table: Option<PathBuf>,
    /// Cylinder coefficient table (None: the shipped model).
    pub coefficients: Option<PathBuf>,
}

impl ForceSettings {
    /// The files these settings read.
    pub fn add_inputs(&self, plan: &mut PathPlan) {
        plan.read_opt(self.drag_table.as_ref())
            .read_opt(self.coefficients.as_ref());
    }

    /// The sphere drag curve: the table, or the standard curve.
    pub fn drag_curve(&self) -> Result<Box<dyn DragCurve>, AeroError> {
        Ok(match &self.drag_table {
            Some(p) => Box::new(read_drag_table(p)?),
            None => Box::new(StandardDragCurve),
        })
    }

    /// The cylinder coefficients: the table, or the shipped model.
    pub fn cylinder_table(&self) -> Result<CylinderCoefficients, AeroError> {
        Ok(match &self.coefficients {
            Some(p) => read_cylinder_table(p)?,
            None => CylinderCoefficients::builtin(),
        })
    }
}

/// Vortex, force model and integrator.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelSettings {
    /// The vortex file (default [`DEFAULT_VORTEX`]).
    pub vortex: CalibrationSource,
    /// Vertical wind.
    pub vz: VzChoice,
    /// Vertical wind from a table `r_m,z_m,vz_mps`, overriding `vz`.
    pub vz_table: Option<PathBuf>,
    /// Pressure model.
    pub pressure: PressureChoice,
    /// Force tables and switches.
    pub forces: ForceSettings,
    /// Integrator.
    pub integrator: IntegratorChoice,
    /// Fixed step (thesis, rk4; default [`DEFAULT_FIXED_DT_S`]) or largest
    /// step (adaptive; default `DEFAULT_DT_MAX_S`), s.
    pub dt_s: Option<f64>,
    /// Relative tolerance of the adaptive integrator.
    pub rtol: f64,
    /// Time limit of a flight, s.
    pub t_max_s: f64,
    /// Evaluate the exact vortex at every step instead of its table.
    pub exact_wind: bool,
    /// Most integrator steps of one flight.
    pub max_steps: u64,
}

impl Default for ModelSettings {
    fn default() -> Self {
        ModelSettings {
            vortex: default_vortex(),
            vz: VzChoice::File,
            vz_table: None,
            pressure: PressureChoice::File,
            forces: ForceSettings::default(),
            integrator: IntegratorChoice::Adaptive,
            dt_s: None,
            rtol: DEFAULT_RTOL,
            t_max_s: DEFAULT_FLIGHT_T_MAX_S,
            exact_wind: false,
            max_steps: DEFAULT_MAX_STEPS,
        }
    }
}

/// [`DEFAULT_VORTEX`] as a source.
pub fn default_vortex() -> CalibrationSource {
    parse_source(DEFAULT_VORTEX).unwrap_or_else(|_| CalibrationSource::File(DEFAULT_VORTEX.into()))
}

impl ModelSettings {
    /// The files these settings read: the vortex file, the Vz table it
    /// names or `vz_table`, and the force tables.
    pub fn add_inputs(&self, plan: &mut PathPlan) {
        plan.read_source(&self.vortex)
            .read_opt(self.vz_table.as_ref());
        if let Ok(v) = VortexConfig::read_source(&self.vortex) {
            plan.read_opt(v.vertical.table.as_ref());
        }
        self.forces.add_inputs(plan);
    }

    /// The vortex configuration with these settings' overrides applied.
    pub fn vortex_config(&self) -> Result<VortexConfig, WindError> {
        let mut v = VortexConfig::read_source(&self.vortex)?;
        match self.vz {
            VzChoice::File => {}
            VzChoice::Continuity => v.set_vertical_continuity(),
            VzChoice::Zero => v.set_vertical_zero(),
        }
        if let Some(t) = &self.vz_table {
            v.set_vertical_table(t.clone());
        }
        match self.pressure {
            PressureChoice::File => {}
            PressureChoice::Cubic => v.set_pressure(PressureModel::Cubic),
            PressureChoice::Cyclostrophic => v.set_pressure(PressureModel::Cyclostrophic),
        }
        Ok(v)
    }

    /// The integrator.
    pub fn integrator(&self) -> Integrator {
        match self.integrator {
            IntegratorChoice::Thesis => Integrator::Thesis {
                dt: self.dt_s.unwrap_or(DEFAULT_FIXED_DT_S),
            },
            IntegratorChoice::Rk4 => Integrator::Rk4 {
                dt: self.dt_s.unwrap_or(DEFAULT_FIXED_DT_S),
            },
            IntegratorChoice::Adaptive => match Integrator::adaptive() {
                Integrator::Adaptive {
                    atol, dt_initial, ..
                } => Integrator::Adaptive {
                    rtol: self.rtol,
                    atol,
                    dt_initial,
                    dt_max: self.dt_s.unwrap_or(DEFAULT_DT_MAX_S),
                },
                other => other,
            },
        }
    }
}

/// Turbulence and turbulent ensembles.
#[derive(Debug, Clone, PartialEq)]
pub struct EnsembleSettings {
    /// Turbulent members to fly (None: no ensemble).
    pub members: Option<usize>,
    /// Most members accepted.
    pub max_members: usize,
    /// Seed of the turbulence and the draws.
    pub seed: u64,
    /// Turbulence intensity inside, outside rc (None: the default when
    /// turbulence is on).
    pub intensity: Option<[f64; 2]>,
    /// Turbulence time scale inside, outside rc, s.
    pub time_scale_s: Option<[f64; 2]>,
}

impl Default for EnsembleSettings {
    fn default() -> Self {
        EnsembleSettings {
            members: None,
            max_members: DEFAULT_MAX_MEMBERS,
            seed: 1,
            intensity: None,
            time_scale_s: None,
        }
    }
}

impl EnsembleSettings {
    /// The turbulence, when asked for (an ensemble implies the defaults).
    pub fn turbulence(&self) -> Result<Option<TurbulenceSpec>, SettingsError> {
        if self.intensity.is_none() && self.time_scale_s.is_none() && self.members.is_none() {
            return Ok(None);
        }
        if self.members == Some(0) {
            return Err(invalid("--ensemble needs at least 1 member"));
        }
        let [ii, io] = self.intensity.unwrap_or(DEFAULT_TURBULENCE);
        let [ti, to] = self.time_scale_s.unwrap_or(DEFAULT_TURBULENCE_TIME_S);
        let spec = TurbulenceSpec {
            intensity_inside: ii,
            intensity_outside: io,
            time_scale_inside_s: ti,
            time_scale_outside_s: to,
        };
        spec.validate()
            .map_err(|e| invalid(format!("turbulence: {e}")))?;
        Ok(Some(spec))
    }
}

/// Posterior predictive draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct PredictiveSettings {
    /// Draws to fly (None: [`DEFAULT_PREDICTIVE`] when the vortex has a
    /// posterior, else none).
    pub draws: Option<usize>,
    /// Fly the vortex file's point values even when it has a posterior.
    pub point_estimate: bool,
}

impl PredictiveSettings {
    /// Check a number of draws (1..=[`MAX_PREDICTIVE`]).
    pub fn check_draws(n: usize) -> Result<(), SettingsError> {
        if n == 0 || n > MAX_PREDICTIVE {
            return Err(invalid(format!(
                "--predictive must be 1..={MAX_PREDICTIVE} draws, got {n}"
            )));
        }
        Ok(())
    }

    /// The draws of `vortex` these settings ask for, or `None` (fly the
    /// point values only). The plan says whether the draws converged; a
    /// caller warns when they did not.
    pub fn plan(&self, vortex: &VortexConfig) -> Result<Option<PredictivePlan>, SettingsError> {
        if let Some(n) = self.draws {
            Self::check_draws(n)?;
        }
        let posterior = vortex.posterior()?;
        let n = match (&posterior, self.draws) {
            (None, Some(_)) => return Err(invalid(NO_POSTERIOR)),
            (None, None) => return Ok(None),
            (Some(_), Some(n)) => n,
            (Some(_), None) if self.point_estimate => return Ok(None),
            (Some(_), None) => DEFAULT_PREDICTIVE,
        };
        let converged = posterior.as_ref().is_some_and(|p| p.converged);
        let vortices = vortex.posterior_vortices(n)?.unwrap_or_default();
        Ok(Some(PredictivePlan {
            vortices,
            converged,
            median_as_numerical: !self.point_estimate,
        }))
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_are_the_commands_defaults() {
        let s = FlightSettings::default();
        assert_eq!(s.model.vortex, parse_source(DEFAULT_VORTEX).unwrap());
        assert_eq!(s.model.t_max_s, DEFAULT_FLIGHT_T_MAX_S);
        assert_eq!(s.ensemble.seed, 1);
        assert!(s.ensemble.turbulence().unwrap().is_none());
        assert!(matches!(s.model.integrator(), Integrator::Adaptive { .. }));
    }

    #[test]
    fn an_object_by_shape_needs_its_size_and_start() {
        let mut s = FlightSettings::default();
        assert!(s.case(false).unwrap_err().to_string().contains("--object"));
        s.object.kind = Some(ObjectKind::Sphere);
        s.object.diameter_m = Some(0.0254);
        assert!(s.case(false).unwrap_err().to_string().contains("--mass"));
        s.object.mass_kg = Some(0.19e-3);
        let c = s.case(false).unwrap();
        assert_eq!(c.start.r0_m, 0.0);
        assert!(s.case(true).unwrap_err().to_string().contains("--r0"));
        s.start.r0_m = Some(0.305);
        s.start.h0_m = Some(0.2795);
        assert_eq!(s.case(true).unwrap().start.h0_m, 0.2795);
    }

    #[test]
    fn draws_are_checked_and_need_a_posterior() {
        assert!(PredictiveSettings::check_draws(0).is_err());
        assert!(PredictiveSettings::check_draws(MAX_PREDICTIVE + 1).is_err());
        let printed = ModelSettings {
            vortex: parse_source(PRINTED_VORTEX).unwrap(),
            ..ModelSettings::default()
        };
        let v = printed.vortex_config().unwrap();
        let none = PredictiveSettings::default();
        assert!(none.plan(&v).unwrap().is_none());
        let some = PredictiveSettings {
            draws: Some(5),
            point_estimate: false,
        };
        assert_eq!(some.plan(&v).unwrap_err().to_string(), NO_POSTERIOR);
    }
}
