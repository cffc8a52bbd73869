//! The vortex, force and integrator settings of a flight
//! ([`ModelSettings`], [`ForceSettings`]) and what they build: the vortex
//! configuration with its overrides, the integrator, the force tables.

use super::{DEFAULT_FIXED_DT_S, DEFAULT_FLIGHT_T_MAX_S, DEFAULT_VORTEX};
use crate::aero::{
    read_cylinder_table, read_drag_table, AeroError, CylinderCoefficients, DragCurve,
    StandardDragCurve,
};
use crate::io::{CalibrationSource, PathPlan};
use crate::sim::integrate::{DEFAULT_DT_MAX_S, DEFAULT_RTOL};
use crate::sim::{Integrator, DEFAULT_MAX_STEPS};
use crate::wind::{PressureModel, VortexConfig, WindError};
use std::path::PathBuf;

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
    crate::io::builtin::builtin(DEFAULT_VORTEX)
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
