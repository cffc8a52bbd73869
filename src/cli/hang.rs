//! `debristrack hang`: hanging-object equilibria, the study's Tables 3.2 and
//! 3.3. The flags are parsed once into a checked
//! [`HangRowsConfig`] ([`config_from_args`]); the library's
//! [`debristrack::equilibrium::rows::solve_rows`] solves it, and this file
//! prints the table.

use super::exit::usage;
use super::exit::Result;
use super::format::TableFormat;
use super::model_args::{ForceArgs, HangVortexArgs, ObjectArg, ObjectShapeArgs};
use debristrack::equilibrium::render::{csv_table, markdown_table};
use debristrack::equilibrium::rows::{solve_rows, HangRowsConfig, HangRun};
use debristrack::equilibrium::table::{read_hang_table, HangRow};
use debristrack::io::{Output, PathPlan};
use debristrack::units::parse_length_m;
use std::path::PathBuf;

/// Solve hanging-object equilibria: the radius at which an object on a
/// string from the vortex axis circles steadily.
///
/// The object moves with the wind tangentially, so its relative wind is
/// (Vr, 0, Vz); with the centrifugal force, drag, the pressure force,
/// buoyancy and weight, the balance along the string's arc (study Eq. 3.27 /
/// 3.57) is solved for the string angle by a bracketed root finder on the
/// circle r^2 + h^2 = l^2. Each row's vortex is the file in --vortex-dir
/// whose swirl_ratio matches the row's, with Vmax taken from the row.
/// Rows are shaped like the study's Tables 3.2 (spheres) and 3.3 (cylinders):
/// diameter_mm,[length_mm,]mass_g,swirl_ratio,v_theta_max_mps,h_mm,
/// string_length_mm[,measured_r_mm][,thesis_calculated_r_mm].
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  debristrack hang --table ../shared/reference/table_3_2_sphere_hanging_validation.csv\n  debristrack hang --object sphere --diameter 25.4mm --mass 0.26g --string-length 889mm --drop 749mm --swirl 0.08 --vmax 2.04",
    // The shared object flags, worded for the single case; --length is
    // listed before --mass here (equal display order, then by name).
    mut_arg("object", |a| a.help("Single case: object shape")),
    mut_arg("diameter", |a| a.help("Single case: diameter (e.g. 25.4mm)")),
    mut_arg("length", |a| a.help("Single case: length, cylinders (e.g. 133.4mm)")),
    mut_arg("mass", |a| {
        let after_length = a.get_display_order() + 1;
        a.help("Single case: mass (e.g. 0.26g)").display_order(after_length)
    })
)]
pub struct Args {
    /// A table of cases (CSV).
    #[arg(long, value_name = "FILE.csv", conflicts_with_all = ["object", "string_length", "drop"])]
    pub table: Option<PathBuf>,
    #[command(flatten)]
    pub shape: ObjectShapeArgs,
    /// Single case: string length l.
    #[arg(long, value_parser = parse_length_m)]
    pub string_length: Option<f64>,
    /// Single case: measured vertical drop h from the suspension point (gives the measured r).
    #[arg(long, value_parser = parse_length_m)]
    pub drop: Option<f64>,
    /// Single case: swirl ratio (picks the vortex file).
    #[arg(long)]
    pub swirl: Option<f64>,
    /// Single case: maximum tangential speed, m/s.
    #[arg(long, value_name = "M/S")]
    pub vmax: Option<f64>,
    #[command(flatten)]
    pub vortices: HangVortexArgs,
    #[command(flatten)]
    pub forces: ForceArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = TableFormat::Md)]
    pub format: TableFormat,
    /// Output file (default: standard output).
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: Option<PathBuf>,
}

/// The single case of the flags as a row.
fn single_row(a: &Args) -> Result<HangRow> {
    let need = |v: Option<f64>, flag: &str| -> Result<f64> {
        v.ok_or_else(|| {
            usage(format!(
                "{flag} is required for a single case (or give --table)"
            ))
        })
    };
    let o = &a.shape;
    let is_cyl = match o.object {
        Some(ObjectArg::Cylinder) => true,
        Some(ObjectArg::Sphere) => false,
        None => {
            return Err(usage(
                "give --table FILE or a single case with --object sphere|cylinder",
            ))
        }
    };
    let l = need(a.string_length, "--string-length")?;
    let h = need(a.drop, "--drop")?;
    if !(h > 0.0 && h < l) {
        return Err(usage(
            "--drop must be positive and shorter than --string-length",
        ));
    }
    let length_m = match (is_cyl, o.length) {
        (true, Some(v)) => Some(v),
        (true, None) => return Err(usage("--length is required for a cylinder")),
        (false, Some(_)) => return Err(usage("a sphere has no --length")),
        (false, None) => None,
    };
    Ok(HangRow {
        line: 0,
        diameter_m: need(o.diameter, "--diameter")?,
        length_m,
        mass_kg: need(o.mass, "--mass")?,
        swirl_ratio: a
            .swirl
            .ok_or_else(|| usage("--swirl is required for a single case"))?,
        v_theta_max_mps: a
            .vmax
            .ok_or_else(|| usage("--vmax is required for a single case"))?,
        drop_m: h,
        string_length_m: l,
        measured_r_m: (l * l - h * h).sqrt(),
        thesis_r_m: None,
    })
}

/// The flags as a checked run: the rows (the table, or the single case),
/// the models and the vortex folder. Refuses an output that is the table.
pub fn config_from_args(a: &Args) -> Result<HangRowsConfig> {
    let mut plan = PathPlan::new();
    plan.read_opt(a.table.as_ref()).write(a.output.as_ref());
    a.vortices.add_inputs(&mut plan);
    let forces = a.forces.settings();
    forces.add_inputs(&mut plan);
    plan.check()?;
    let rows = match &a.table {
        Some(t) => read_hang_table(t)?,
        None => vec![single_row(a)?],
    };
    Ok(HangRowsConfig::with_forces(
        rows,
        a.vortices.vortex_dir.clone(),
        a.vortices.suspension_height,
        &forces,
    )?
    .with_table(a.table.clone()))
}

/// Parse the flags and solve every row they name.
pub fn solve_args(a: &Args) -> Result<HangRun> {
    Ok(solve_rows(&config_from_args(a)?)?)
}

/// Run `hang`.
pub fn run(a: Args) -> Result<()> {
    let run = solve_args(&a)?;
    let text = match a.format {
        TableFormat::Md => markdown_table(&run.solved, &run.models),
        TableFormat::Csv => csv_table(&run.solved),
    };
    let mut out = Output::create(a.output.as_deref())?;
    std::io::Write::write_all(out.writer(), text.as_bytes())?;
    out.finish()?;
    Ok(())
}
