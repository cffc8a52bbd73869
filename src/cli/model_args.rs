//! The model flags shared by `simulate`, `hang`, `compare` and `report`
//! (flattened into each: [`ObjectArgs`] with its [`ObjectShapeArgs`],
//! [`StartArgs`], [`ModelArgs`] with its [`ForceArgs`], [`EnsembleArgs`]),
//! and their checking into library values. Lengths and masses are parsed
//! with their units by clap (`debristrack::units`), so a malformed one is a
//! usage error naming its flag.

use super::exit::usage;
use super::exit::Result;
use clap::ValueEnum;
use debristrack::aero::{
    read_cylinder_table, read_drag_table, CylinderCoefficients, DragCurve, StandardDragCurve,
};
use debristrack::io::builtin::builtin_vortex_set;
use debristrack::io::{parse_source, CalibrationSource, PathPlan};
use debristrack::object::case_toml::{read_case, CaseSpec};
use debristrack::object::{ObjectKind, ObjectSpec, RotationMode, StartSpec};
use debristrack::sim::integrate::{DEFAULT_DT_MAX_S, DEFAULT_RTOL};
use debristrack::sim::{Integrator, TurbulenceSpec, DEFAULT_MAX_MEMBERS, DEFAULT_MAX_STEPS};
use debristrack::units::{parse_length_m, parse_mass_kg};
use debristrack::wind::{PressureModel, VortexConfig};
use std::path::PathBuf;

/// The default vortex of the flight commands: the study's Vane-5 vortex with
/// its unmeasured parts fitted to Tests 1 and 2 (`debristrack fit`), which
/// predicts each test better than the as-printed one when fitted on the
/// other alone (README, "Accuracy and speed").
pub const DEFAULT_VORTEX: &str = "built-in:vortex-vane5-fitted";
/// The study's Vane-5 vortex as printed (Eq. 3.1-3.4, continuity Vz, Eq. 3.18).
pub const PRINTED_VORTEX: &str = "built-in:vortex-vane5";
/// The default folder of `hang --vortex-dir` / `fit --vortex-dir`: the
/// shipped as-printed vortices (Vane 1, 3 and 5).
pub const DEFAULT_VORTEX_DIR: &str = "built-in:calibration";
/// Default turbulence intensities (inside, outside rc), fraction of the local wind speed.
pub const DEFAULT_TURBULENCE: [f64; 2] = [0.20, 0.10];
/// Default integral time scales (inside, outside rc), s: of order rc / Vmax (0.04 s).
pub const DEFAULT_TURBULENCE_TIME_S: [f64; 2] = [0.03, 0.06];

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

impl ObjectArgs {
    /// Whether the object is named at all (a case file or `--object`).
    pub fn is_given(&self) -> bool {
        self.case.is_some() || self.shape.object.is_some()
    }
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

impl ForceArgs {
    /// The files these flags read.
    pub fn add_inputs(&self, plan: &mut PathPlan) {
        plan.read_opt(self.drag_table.as_ref())
            .read_opt(self.coefficients.as_ref());
    }

    /// The sphere drag curve: the `--drag-table`, or the standard curve.
    pub fn drag_curve(&self) -> Result<Box<dyn DragCurve>> {
        drag_curve(self.drag_table.as_deref())
    }

    /// The cylinder coefficients: the `--coefficients` table, or the shipped model.
    pub fn cylinder_table(&self) -> Result<CylinderCoefficients> {
        cylinder_table(self.coefficients.as_deref())
    }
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

impl ModelArgs {
    /// The files these flags read: the vortex file, the Vz table it names
    /// or `--vz-table`, and the force tables.
    pub fn add_inputs(&self, plan: &mut PathPlan) {
        plan.read_source(&self.vortex)
            .read_opt(self.vz_table.as_ref());
        if let Ok(v) = VortexConfig::read_source(&self.vortex) {
            plan.read_opt(v.vertical.table.as_ref());
        }
        self.forces.add_inputs(plan);
    }
}

impl FlightArgs {
    /// Every file a flight's flags read.
    pub fn add_inputs(&self, plan: &mut PathPlan) {
        plan.read_opt(self.object.case.as_ref());
        self.model.add_inputs(plan);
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

impl FlightArgs {
    /// The flags every experiment of a comparison shares.
    pub fn run_flags(&self) -> super::compare::RunFlags<'_> {
        super::compare::RunFlags {
            start: &self.start,
            model: &self.model,
            ensemble: &self.ensemble,
            predictive: &self.predictive,
        }
    }
}

/// The case from the flags (or the case file), with start overrides.
pub fn case_from_args(o: &ObjectArgs, s: &StartArgs, need_start: bool) -> Result<CaseSpec> {
    let mut case = match &o.case {
        Some(path) => read_case(path)?,
        None => {
            let kind =
                match o.shape.object {
                    Some(ObjectArg::Sphere) => ObjectKind::Sphere,
                    Some(ObjectArg::Cylinder) => ObjectKind::Cylinder,
                    None => return Err(usage(
                        "give --object sphere|cylinder with --diameter and --mass, or --case FILE",
                    )),
                };
            let d = o
                .shape
                .diameter
                .ok_or_else(|| usage("--diameter is required"))?;
            let m = o.shape.mass.ok_or_else(|| usage("--mass is required"))?;
            let rotation = match o.rotation {
                RotationArg::Fixed => RotationMode::Fixed,
                RotationArg::Free => RotationMode::Free,
            };
            let object = ObjectSpec::new(kind, d, o.shape.length, m, rotation)?;
            let (r0, h0) = match (s.r0, s.h0) {
                (Some(r), Some(h)) => (r, h),
                _ if !need_start => (0.0, object.start_half_height_m()),
                _ => return Err(usage("--r0 and --h0 are required (or give --case FILE)")),
            };
            let start = StartSpec::new(&object, r0, h0, s.theta0.unwrap_or(0.0))?;
            return Ok(CaseSpec {
                name: None,
                object,
                start,
            });
        }
    };
    if s.r0.is_some() || s.h0.is_some() || s.theta0.is_some() {
        let r0 = s.r0.unwrap_or(case.start.r0_m);
        let h0 = s.h0.unwrap_or(case.start.h0_m);
        let th = s.theta0.unwrap_or(case.start.theta0_rad);
        case.start = StartSpec::new(&case.object, r0, h0, th)?;
    }
    Ok(case)
}

/// The vortex configuration with the flags' overrides applied.
pub fn vortex_from_args(m: &ModelArgs) -> Result<VortexConfig> {
    let mut v = VortexConfig::read_source(&m.vortex)?;
    match m.vz {
        VzArg::File => {}
        VzArg::Continuity => v.set_vertical_continuity(),
        VzArg::Zero => v.set_vertical_zero(),
    }
    if let Some(t) = &m.vz_table {
        v.set_vertical_table(t.clone());
    }
    match m.pressure {
        PressureArg::File => {}
        PressureArg::Cubic => v.set_pressure(PressureModel::Cubic),
        PressureArg::Cyclostrophic => v.set_pressure(PressureModel::Cyclostrophic),
    }
    Ok(v)
}

/// The integrator from the flags.
pub fn integrator_from_args(m: &ModelArgs) -> Integrator {
    match m.integrator {
        IntegratorArg::Thesis => Integrator::Thesis {
            dt: m.dt.unwrap_or(0.0035),
        },
        IntegratorArg::Rk4 => Integrator::Rk4 {
            dt: m.dt.unwrap_or(0.0035),
        },
        IntegratorArg::Adaptive => match Integrator::adaptive() {
            Integrator::Adaptive {
                atol, dt_initial, ..
            } => Integrator::Adaptive {
                rtol: m.rtol,
                atol,
                dt_initial,
                dt_max: m.dt.unwrap_or(DEFAULT_DT_MAX_S),
            },
            other => other,
        },
    }
}

/// The sphere drag curve: a user table, or the standard curve.
pub fn drag_curve(table: Option<&std::path::Path>) -> Result<Box<dyn DragCurve>> {
    Ok(match table {
        Some(p) => Box::new(read_drag_table(p)?),
        None => Box::new(StandardDragCurve),
    })
}

/// The cylinder coefficients: a user table, or the shipped model.
pub fn cylinder_table(table: Option<&std::path::Path>) -> Result<CylinderCoefficients> {
    Ok(match table {
        Some(p) => read_cylinder_table(p)?,
        None => CylinderCoefficients::builtin(),
    })
}

/// The turbulence spec, when asked for (an ensemble implies the defaults).
pub fn turbulence_from_args(e: &EnsembleArgs) -> Result<Option<TurbulenceSpec>> {
    if e.turbulence.is_none() && e.turbulence_time.is_none() && e.ensemble.is_none() {
        return Ok(None);
    }
    if e.ensemble == Some(0) {
        return Err(usage("--ensemble needs at least 1 member"));
    }
    let i = e
        .turbulence
        .unwrap_or(InsideOutside::from(DEFAULT_TURBULENCE));
    let t = e
        .turbulence_time
        .unwrap_or(InsideOutside::from(DEFAULT_TURBULENCE_TIME_S));
    let spec = TurbulenceSpec {
        intensity_inside: i.inside,
        intensity_outside: i.outside,
        time_scale_inside_s: t.inside,
        time_scale_outside_s: t.outside,
    };
    spec.validate()
        .map_err(|e| usage(format!("turbulence: {e}")))?;
    Ok(Some(spec))
}
