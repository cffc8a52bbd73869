//! The model flags shared by `simulate`, `hang`, `compare` and `report`
//! (flattened into each: [`ObjectArgs`] with its [`ObjectShapeArgs`],
//! [`StartArgs`], [`ModelArgs`] with its [`ForceArgs`], [`EnsembleArgs`]),
//! and their checking into library values. Lengths and masses are parsed
//! with their units by clap (`debristrack::units`), so a malformed one is a
//! usage error naming its flag.

use clap::ValueEnum;
use debristrack::flight::settings::{
    EnsembleSettings, FlightSettings, ForceSettings, IntegratorChoice, ModelSettings,
    ObjectSettings, PressureChoice, StartSettings, VzChoice,
};
use debristrack::io::builtin::builtin_vortex_set;
use debristrack::io::{parse_source, CalibrationSource, PathPlan};
use debristrack::object::{ObjectKind, RotationMode};
use debristrack::sim::integrate::DEFAULT_RTOL;
use debristrack::sim::{DEFAULT_MAX_MEMBERS, DEFAULT_MAX_STEPS};
use debristrack::units::{parse_length_m, parse_mass_kg};
use std::path::PathBuf;

/// Default turbulence intensities (inside, outside rc), fraction of the local wind speed.
pub use debristrack::flight::settings::DEFAULT_TURBULENCE;
/// Default integral time scales (inside, outside rc), s: of order rc / Vmax (0.04 s).
pub use debristrack::flight::settings::DEFAULT_TURBULENCE_TIME_S;
/// The default vortex of the flight commands: the study's Vane-5 vortex with
/// its unmeasured parts fitted to Tests 1 and 2 (`debristrack fit`), which
/// predicts each test better than the as-printed one when fitted on the
/// other alone (README, "Accuracy and speed").
pub use debristrack::flight::settings::DEFAULT_VORTEX;
/// The default folder of `hang --vortex-dir` / `fit --vortex-dir`: the
/// shipped as-printed vortices (Vane 1, 3 and 5).
pub use debristrack::flight::settings::DEFAULT_VORTEX_DIR;
/// The study's Vane-5 vortex as printed (Eq. 3.1-3.4, continuity Vz, Eq. 3.18).
pub use debristrack::flight::settings::PRINTED_VORTEX;

/// A pair of values inside and outside rc, given as one flag value `IN,OUT`
/// (`--turbulence 0.2,0.1`, `--turbulence-time 0.03,0.06`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InsideOutside {
    /// The value inside rc.
    pub inside: f64,
    /// The value outside rc.
    pub outside: f64,
}

impl From<[f64; 2]> for InsideOutside {
    fn from([inside, outside]: [f64; 2]) -> Self {
        InsideOutside { inside, outside }
    }
}

/// What an `IN,OUT` flag value must look like, for its error message.
const INSIDE_OUTSIDE_FORM: &str =
    "expected IN,OUT: two finite numbers joined by a comma, as one value (e.g. 0.2,0.1)";

/// Parse `IN,OUT` (two finite numbers and one comma) into an [`InsideOutside`].
pub fn parse_inside_outside(text: &str) -> Result<InsideOutside, String> {
    let number = |t: &str| t.trim().parse::<f64>().ok().filter(|v| v.is_finite());
    match text.split(',').collect::<Vec<_>>()[..] {
        [a, b] => match (number(a), number(b)) {
            (Some(inside), Some(outside)) => Ok(InsideOutside { inside, outside }),
            _ => Err(INSIDE_OUTSIDE_FORM.to_string()),
        },
        _ => Err(INSIDE_OUTSIDE_FORM.to_string()),
    }
}

/// Object shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ObjectArg {
    /// A smooth sphere.
    Sphere,
    /// A solid circular cylinder.
    Cylinder,
}

/// Cylinder attitude mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum RotationArg {
    /// Axis held along global x, as the study flew it.
    Fixed,
    /// Rigid-body rotation from the aerodynamic moments.
    Free,
}

/// Integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum IntegratorArg {
    /// The study's constant-acceleration step (Eq. 3.5-3.6), first order.
    Thesis,
    /// Classic fourth-order Runge-Kutta, fixed step.
    Rk4,
    /// Dormand-Prince 5(4) with error control.
    Adaptive,
}

/// Vertical wind source.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum VzArg {
    /// The vortex file's choice.
    File,
    /// Derived from mass continuity of the radial model, zero on the floor.
    Continuity,
    /// No vertical wind.
    Zero,
}

/// Pressure model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PressureArg {
    /// The vortex file's choice.
    File,
    /// The study's Eq. 3.18 cubic, clamped to its rising part.
    Cubic,
    /// dP/dr = rho Vtheta^2 / r.
    Cyclostrophic,
}

/// The object's shape, size and mass, as flags: part of [`ObjectArgs`]
/// (`simulate`, `compare`, `report`) and of `hang`'s single case. Lengths
/// and masses are parsed (with their units) by clap.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct ObjectShapeArgs {
    /// Object shape.
    #[arg(long, value_enum)]
    pub object: Option<ObjectArg>,
    /// Diameter (e.g. 25.4mm).
    #[arg(long, value_parser = parse_length_m)]
    pub diameter: Option<f64>,
    /// Mass (e.g. 0.19g).
    #[arg(long, value_parser = parse_mass_kg)]
    pub mass: Option<f64>,
    /// Length, cylinders only (e.g. 38.1mm).
    #[arg(long, value_parser = parse_length_m)]
    pub length: Option<f64>,
}

/// The object, given on the command line or in a case file.
#[derive(Debug, Clone, clap::Args)]
pub struct ObjectArgs {
    /// Object and start from a TOML case file instead of the flags below.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["object", "diameter", "mass", "length"])]
    pub case: Option<PathBuf>,
    #[command(flatten)]
    pub shape: ObjectShapeArgs,
    /// Cylinder attitude.
    #[arg(long, value_enum, default_value_t = RotationArg::Fixed)]
    pub rotation: RotationArg,
}

/// The start, overriding a case file's.
#[derive(Debug, Clone, clap::Args)]
pub struct StartArgs {
    /// Start radius from the vortex axis (e.g. 305mm).
    #[arg(long, value_parser = parse_length_m)]
    pub r0: Option<f64>,
    /// Start height of the centre above the floor (e.g. 279.5mm).
    #[arg(long, value_parser = parse_length_m)]
    pub h0: Option<f64>,
    /// Start azimuth, rad (default 0).
    #[arg(long, allow_negative_numbers = true)]
    pub theta0: Option<f64>,
}

/// The force-model files and switches shared by the flight commands (in
/// [`ModelArgs`]) and `hang`.
#[derive(Debug, Clone, clap::Args)]
pub struct ForceArgs {
    /// Leave out the pressure force.
    #[arg(long)]
    pub no_pressure_force: bool,
    /// Sphere drag curve from a CSV reynolds,cd (default: Clift & Gauvin 1970).
    #[arg(long, value_name = "FILE")]
    pub drag_table: Option<PathBuf>,
    /// Cylinder coefficient table (default: the shipped model).
    #[arg(long, value_name = "FILE")]
    pub coefficients: Option<PathBuf>,
}

/// Where hanging rows find their vortices and hang from: shared by `hang`
/// and `fit --hang`.
#[derive(Debug, Clone, clap::Args)]
pub struct HangVortexArgs {
    /// Folder of vortex files (vortex-*.toml with a swirl_ratio), chosen
    /// per row by swirl ratio. Default: the shipped as-printed vortices;
    /// `built-in:calibration/fitted` is the shipped fitted low-swirl set
    /// (e.g. --vortex-dir my-vortices).
    #[arg(long, value_name = "DIR", default_value = DEFAULT_VORTEX_DIR)]
    pub vortex_dir: PathBuf,
    /// Height of the suspension point above the floor (the study does not give it).
    #[arg(long, default_value = "1.7m", value_parser = parse_length_m)]
    pub suspension_height: f64,
}

impl HangVortexArgs {
    /// The files these flags read: every file of the vortex folder.
    pub fn add_inputs(&self, plan: &mut PathPlan) {
        if builtin_vortex_set(&self.vortex_dir).is_none() {
            plan.read_folder(&self.vortex_dir);
        }
    }
}

/// Vortex and force-model choices.
#[derive(Debug, Clone, clap::Args)]
pub struct ModelArgs {
    /// Vortex description: a TOML file, or `built-in:NAME` for a shipped
    /// one (`debristrack calibration list`). The default is the shipped
    /// vortex fitted to the study's Tests 1 and 2; the as-printed one is
    /// built-in:vortex-vane5 (e.g. --vortex my-vortex.toml).
    #[arg(long, value_name = "V.toml", default_value = DEFAULT_VORTEX, value_parser = parse_source)]
    pub vortex: CalibrationSource,
    /// Vertical wind: as the vortex file says, or override.
    #[arg(long, value_enum, default_value_t = VzArg::File)]
    pub vz: VzArg,
    /// Vertical wind from a table r_m,z_m,vz_mps (bilinear), overriding --vz.
    #[arg(long, value_name = "FILE")]
    pub vz_table: Option<PathBuf>,
    /// Pressure: as the vortex file says, or override.
    #[arg(long, value_enum, default_value_t = PressureArg::File)]
    pub pressure: PressureArg,
    #[command(flatten)]
    pub forces: ForceArgs,
    /// Integrator.
    #[arg(long, value_enum, default_value_t = IntegratorArg::Adaptive)]
    pub integrator: IntegratorArg,
    /// Fixed step for thesis/rk4, s (default 0.0035, as the study); the
    /// largest step for adaptive (default 0.01).
    #[arg(long, value_name = "S")]
    pub dt: Option<f64>,
    /// Relative tolerance of the adaptive integrator.
    #[arg(long, default_value_t = DEFAULT_RTOL)]
    pub rtol: f64,
    /// Time limit of a flight, s.
    #[arg(long, value_name = "S", default_value_t = 3.0)]
    pub t_max: f64,
    /// Evaluate the exact vortex at every step instead of its bilinear table.
    #[arg(long)]
    pub exact_wind: bool,
    /// Most integrator steps of one flight (accepted and rejected): a run
    /// whose --t-max / --dt needs more is refused, an adaptive run that
    /// takes more stops with an error.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_STEPS)]
    pub max_steps: u64,
}

/// Turbulence and ensemble flags.
#[derive(Debug, Clone, clap::Args)]
pub struct EnsembleArgs {
    /// Run N turbulent members and report per-time quantiles.
    #[arg(long, value_name = "N")]
    pub ensemble: Option<usize>,
    /// Largest --ensemble accepted.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_MEMBERS)]
    pub max_members: usize,
    /// Seed of the turbulence.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Turbulence intensity inside,outside rc (fraction of the local wind
    /// speed), one value as IN,OUT (e.g. 0.2,0.1).
    #[arg(long, value_name = "IN,OUT", value_parser = parse_inside_outside, allow_hyphen_values = true)]
    pub turbulence: Option<InsideOutside>,
    /// Turbulence time scale inside,outside rc, s, one value as IN,OUT (e.g.
    /// 0.03,0.06).
    #[arg(long, value_name = "IN,OUT", value_parser = parse_inside_outside, allow_hyphen_values = true)]
    pub turbulence_time: Option<InsideOutside>,
}

/// Every flag of a simulated flight: object, start, models, ensemble and
/// posterior predictive draws (shared by `simulate`, `compare` and `report`).
#[derive(Debug, Clone, clap::Args)]
pub struct FlightArgs {
    #[command(flatten)]
    pub object: ObjectArgs,
    #[command(flatten)]
    pub start: StartArgs,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub ensemble: EnsembleArgs,
    #[command(flatten)]
    pub predictive: super::predictive_args::PredictiveArgs,
}

impl ObjectArgs {
    /// The object settings these flags give.
    pub fn settings(&self) -> ObjectSettings {
        ObjectSettings {
            case: self.case.clone(),
            kind: self.shape.object.map(|o| match o {
                ObjectArg::Sphere => ObjectKind::Sphere,
                ObjectArg::Cylinder => ObjectKind::Cylinder,
            }),
            diameter_m: self.shape.diameter,
            mass_kg: self.shape.mass,
            length_m: self.shape.length,
            rotation: match self.rotation {
                RotationArg::Fixed => RotationMode::Fixed,
                RotationArg::Free => RotationMode::Free,
            },
        }
    }
}

impl StartArgs {
    /// The start settings these flags give.
    pub fn settings(&self) -> StartSettings {
        StartSettings {
            r0_m: self.r0,
            h0_m: self.h0,
            theta0_rad: self.theta0,
        }
    }
}

impl ForceArgs {
    /// The force settings these flags give.
    pub fn settings(&self) -> ForceSettings {
        ForceSettings {
            no_pressure_force: self.no_pressure_force,
            drag_table: self.drag_table.clone(),
            coefficients: self.coefficients.clone(),
        }
    }
}

impl ModelArgs {
    /// The model settings these flags give.
    pub fn settings(&self) -> ModelSettings {
        ModelSettings {
            vortex: self.vortex.clone(),
            vz: match self.vz {
                VzArg::File => VzChoice::File,
                VzArg::Continuity => VzChoice::Continuity,
                VzArg::Zero => VzChoice::Zero,
            },
            vz_table: self.vz_table.clone(),
            pressure: match self.pressure {
                PressureArg::File => PressureChoice::File,
                PressureArg::Cubic => PressureChoice::Cubic,
                PressureArg::Cyclostrophic => PressureChoice::Cyclostrophic,
            },
            forces: self.forces.settings(),
            integrator: match self.integrator {
                IntegratorArg::Thesis => IntegratorChoice::Thesis,
                IntegratorArg::Rk4 => IntegratorChoice::Rk4,
                IntegratorArg::Adaptive => IntegratorChoice::Adaptive,
            },
            dt_s: self.dt,
            rtol: self.rtol,
            t_max_s: self.t_max,
            exact_wind: self.exact_wind,
            max_steps: self.max_steps,
        }
    }
}

impl EnsembleArgs {
    /// The ensemble settings these flags give.
    pub fn settings(&self) -> EnsembleSettings {
        EnsembleSettings {
            members: self.ensemble,
            max_members: self.max_members,
            seed: self.seed,
            intensity: self.turbulence.map(|t| [t.inside, t.outside]),
            time_scale_s: self.turbulence_time.map(|t| [t.inside, t.outside]),
        }
    }
}

impl FlightArgs {
    /// The flight settings these flags give.
    pub fn settings(&self) -> FlightSettings {
        FlightSettings {
            object: self.object.settings(),
            start: self.start.settings(),
            model: self.model.settings(),
            ensemble: self.ensemble.settings(),
            predictive: self.predictive.settings(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Debug, Parser)]
    struct Flags {
        #[command(flatten)]
        flight: FlightArgs,
        #[command(flatten)]
        hang: HangVortexArgs,
    }

    /// The library's defaults are the flags' defaults, so `process` and
    /// `demo`, which fly the library's, fly what `compare` does.
    #[test]
    fn the_flags_defaults_are_the_librarys() {
        let f = Flags::try_parse_from(["t"]).unwrap();
        assert_eq!(f.flight.settings(), FlightSettings::default());
        assert_eq!(
            f.hang.suspension_height,
            debristrack::equilibrium::DEFAULT_SUSPENSION_HEIGHT_M
        );
        let f = Flags::try_parse_from(["t", "--case", "c.toml", "--ensemble", "5"]).unwrap();
        let s = f.flight.settings();
        assert_eq!(s.object, ObjectSettings::from_case("c.toml"));
        assert_eq!(s.ensemble.members, Some(5));
    }
}
