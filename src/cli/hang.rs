//! `debristrack hang`: hanging-object equilibria, the study's Tables 3.2 and
//! 3.3.

use super::exit::usage;
use super::format::TableFormat;
use super::model_args::ObjectArg;
use anyhow::{Context, Result};
use debristrack::aero::drag_fast::FastDragCurve;
use debristrack::aero::DragCurve;
use debristrack::equilibrium::table::{read_hang_table, HangRow};
use debristrack::equilibrium::{solve_hang, HangSetup, DEFAULT_SUSPENSION_HEIGHT_M};
use debristrack::flight::Air;
use debristrack::io::{ensure_not_input, Output};
use debristrack::object::{ObjectKind, ObjectSpec, RotationMode};
use debristrack::units::{parse_length_m, parse_mass_kg};
use debristrack::wind::VortexConfig;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Largest difference between a row's swirl ratio and a vortex file's for
/// the file to be chosen.
pub const SWIRL_MATCH_TOL: f64 = 0.01;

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
    after_help = "Examples:\n  debristrack hang --table ../shared/reference/table_3_2_sphere_hanging_validation.csv\n  debristrack hang --object sphere --diameter 25.4mm --mass 0.26g --string-length 889mm --drop 749mm --swirl 0.08 --vmax 2.04"
)]
pub struct Args {
    /// A table of cases (CSV).
    #[arg(long, value_name = "FILE.csv", conflicts_with_all = ["object", "string_length", "drop"])]
    pub table: Option<PathBuf>,
    /// Single case: object shape.
    #[arg(long, value_enum)]
    pub object: Option<ObjectArg>,
    /// Single case: diameter (e.g. 25.4mm).
    #[arg(long)]
    pub diameter: Option<String>,
    /// Single case: length, cylinders (e.g. 133.4mm).
    #[arg(long)]
    pub length: Option<String>,
    /// Single case: mass (e.g. 0.26g).
    #[arg(long)]
    pub mass: Option<String>,
    /// Single case: string length l.
    #[arg(long)]
    pub string_length: Option<String>,
    /// Single case: measured vertical drop h from the suspension point (gives the measured r).
    #[arg(long)]
    pub drop: Option<String>,
    /// Single case: swirl ratio (picks the vortex file).
    #[arg(long)]
    pub swirl: Option<f64>,
    /// Single case: maximum tangential speed, m/s.
    #[arg(long)]
    pub vmax: Option<f64>,
    /// Folder of vortex files (vortex-*.toml with a swirl_ratio).
    #[arg(long, value_name = "DIR", default_value = "calibration")]
    pub vortex_dir: PathBuf,
    /// Height of the suspension point above the floor (the study does not give it).
    #[arg(long, default_value = "1.7m")]
    pub suspension_height: String,
    /// Leave out the pressure force.
    #[arg(long)]
    pub no_pressure_force: bool,
    /// Sphere drag curve from a CSV reynolds,cd (default: Clift & Gauvin 1970).
    #[arg(long, value_name = "FILE")]
    pub drag_table: Option<PathBuf>,
    /// Cylinder coefficient table (default: the shipped model).
    #[arg(long, value_name = "FILE")]
    pub coefficients: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = TableFormat::Md)]
    pub format: TableFormat,
    /// Output file (default: standard output).
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: Option<PathBuf>,
}

/// The vortex file in `dir` whose swirl ratio is within [`SWIRL_MATCH_TOL`] of `swirl`.
pub fn vortex_for_swirl(dir: &Path, swirl: f64) -> Result<VortexConfig> {
    let entries = std::fs::read_dir(dir)
        .with_context(|| format!("cannot list vortex folder {}", dir.display()))?;
    let mut names: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("vortex-") && n.ends_with(".toml"))
        })
        .collect();
    names.sort();
    let mut seen = Vec::new();
    for p in names {
        let v = VortexConfig::read(&p)?;
        if let Some(s) = v.swirl_ratio {
            if (s - swirl).abs() <= SWIRL_MATCH_TOL {
                return Ok(v);
            }
            seen.push(format!("{} ({s})", p.display()));
        }
    }
    Err(usage(format!(
        "no vortex file in {} has swirl ratio {swirl} (within {SWIRL_MATCH_TOL}); found: {}",
        dir.display(),
        if seen.is_empty() {
            "none".to_string()
        } else {
            seen.join(", ")
        }
    )))
}

/// One solved row.
pub struct Solved {
    /// The input row.
    pub row: HangRow,
    /// The equilibrium radius, m.
    pub calculated_r_m: f64,
    /// The vortex file used.
    pub vortex: String,
}

impl Solved {
    /// `100 (calculated - measured) / measured`.
    pub fn percent(&self) -> f64 {
        100.0 * (self.calculated_r_m - self.row.measured_r_m) / self.row.measured_r_m
    }
}

fn object_of(row: &HangRow) -> Result<ObjectSpec> {
    let kind = if row.length_m.is_some() {
        ObjectKind::Cylinder
    } else {
        ObjectKind::Sphere
    };
    Ok(ObjectSpec::new(
        kind,
        row.diameter_m,
        row.length_m,
        row.mass_kg,
        RotationMode::Fixed,
    )?)
}

fn single_row(a: &Args) -> Result<HangRow> {
    let need = |v: &Option<String>, flag: &str| -> Result<String> {
        v.clone().ok_or_else(|| {
            usage(format!(
                "{flag} is required for a single case (or give --table)"
            ))
        })
    };
    let is_cyl = match a.object {
        Some(ObjectArg::Cylinder) => true,
        Some(ObjectArg::Sphere) => false,
        None => {
            return Err(usage(
                "give --table FILE or a single case with --object sphere|cylinder",
            ))
        }
    };
    let l = parse_length_m(&need(&a.string_length, "--string-length")?)?;
    let h = parse_length_m(&need(&a.drop, "--drop")?)?;
    if !(h > 0.0 && h < l) {
        return Err(usage(
            "--drop must be positive and shorter than --string-length",
        ));
    }
    let length_m = match (is_cyl, &a.length) {
        (true, Some(s)) => Some(parse_length_m(s)?),
        (true, None) => return Err(usage("--length is required for a cylinder")),
        (false, Some(_)) => return Err(usage("a sphere has no --length")),
        (false, None) => None,
    };
    Ok(HangRow {
        line: 0,
        diameter_m: parse_length_m(&need(&a.diameter, "--diameter")?)?,
        length_m,
        mass_kg: parse_mass_kg(&need(&a.mass, "--mass")?)?,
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

fn markdown(rows: &[Solved], header: &[String]) -> String {
    let mut s = String::new();
    let cyl = rows.iter().any(|r| r.row.length_m.is_some());
    let thesis = rows.iter().any(|r| r.row.thesis_r_m.is_some());
    s.push_str("| D (mm) |");
    if cyl {
        s.push_str(" L (mm) |");
    }
    s.push_str(" m (g) | S | Vmax (m/s) | h (mm) | l (mm) | measured r (mm) | calculated r (mm) | % diff |");
    if thesis {
        s.push_str(" thesis r (mm) | thesis % diff |");
    }
    s.push('\n');
    let cols = 9 + usize::from(cyl) + if thesis { 2 } else { 0 };
    s.push_str(&"|---".repeat(cols));
    s.push_str("|\n");
    let (mut worst, mut worst_thesis): (f64, f64) = (0.0, 0.0);
    for r in rows {
        let w = &r.row;
        let pct = 100.0 * (r.calculated_r_m - w.measured_r_m) / w.measured_r_m;
        worst = worst.max(pct.abs());
        let _ = write!(s, "| {:.1} |", w.diameter_m * 1e3);
        if cyl {
            let _ = write!(
                s,
                " {} |",
                w.length_m.map_or("-".into(), |l| format!("{:.1}", l * 1e3))
            );
        }
        let _ = write!(
            s,
            " {:.2} | {} | {:.2} | {:.0} | {:.0} | {:.0} | {:.0} | {:+.2} |",
            w.mass_kg * 1e3,
            w.swirl_ratio,
            w.v_theta_max_mps,
            w.drop_m * 1e3,
            w.string_length_m * 1e3,
            w.measured_r_m * 1e3,
            r.calculated_r_m * 1e3,
            pct
        );
        if thesis {
            match w.thesis_r_m {
                Some(t) => {
                    let tp = 100.0 * (t - w.measured_r_m) / w.measured_r_m;
                    worst_thesis = worst_thesis.max(tp.abs());
                    let _ = write!(s, " {:.0} | {:+.2} |", t * 1e3, tp);
                }
                None => s.push_str(" - | - |"),
            }
        }
        s.push('\n');
    }
    let _ = writeln!(
        s,
        "\nLargest |% diff|: ours {worst:.2} %{}.",
        if thesis {
            format!(", the study's {worst_thesis:.2} % (recomputed from its printed r)")
        } else {
            String::new()
        }
    );
    s.push_str("% diff = 100 (calculated - measured) / measured; measured r = sqrt(l^2 - h^2) unless the table gives it.\n\nModels:\n");
    for l in header {
        let _ = writeln!(s, "- {l}");
    }
    s
}

fn csv(rows: &[Solved]) -> String {
    let mut s = String::from("line,diameter_mm,length_mm,mass_g,swirl_ratio,v_theta_max_mps,h_mm,string_length_mm,measured_r_mm,calculated_r_mm,percent_difference,thesis_calculated_r_mm,thesis_percent_difference,vortex\n");
    for r in rows {
        let w = &r.row;
        let pct = 100.0 * (r.calculated_r_m - w.measured_r_m) / w.measured_r_m;
        let (tr, tp) = match w.thesis_r_m {
            Some(t) => (
                format!("{:.1}", t * 1e3),
                format!("{:.3}", 100.0 * (t - w.measured_r_m) / w.measured_r_m),
            ),
            None => (String::new(), String::new()),
        };
        let _ = writeln!(
            s,
            "{},{:.2},{},{:.3},{},{},{:.1},{:.1},{:.1},{:.2},{:.3},{},{},{}",
            w.line,
            w.diameter_m * 1e3,
            w.length_m
                .map_or(String::new(), |l| format!("{:.2}", l * 1e3)),
            w.mass_kg * 1e3,
            w.swirl_ratio,
            w.v_theta_max_mps,
            w.drop_m * 1e3,
            w.string_length_m * 1e3,
            w.measured_r_m * 1e3,
            r.calculated_r_m * 1e3,
            pct,
            tr,
            tp,
            r.vortex
        );
    }
    s
}

/// Run `hang`.
pub fn run(a: Args) -> Result<()> {
    let (solved, header) = solve_rows(&a)?;
    let text = match a.format {
        TableFormat::Md => markdown(&solved, &header),
        TableFormat::Csv => csv(&solved),
    };
    let mut out = Output::create(a.output.as_deref())?;
    std::io::Write::write_all(out.writer(), text.as_bytes())?;
    out.finish()?;
    Ok(())
}

/// Solve every row the arguments name; returns the rows and the model lines.
pub fn solve_rows(a: &Args) -> Result<(Vec<Solved>, Vec<String>)> {
    let rows = match &a.table {
        Some(t) => read_hang_table(t)?,
        None => vec![single_row(a)?],
    };
    if let (Some(o), Some(t)) = (&a.output, &a.table) {
        ensure_not_input(o, &[t.as_path()])?;
    }
    let suspension = parse_length_m(&a.suspension_height)?;
    let drag = FastDragCurve::new(super::model_args::drag_curve(a.drag_table.as_deref())?.as_ref());
    let coefficients = super::model_args::cylinder_table(a.coefficients.as_deref())?;
    let setup = HangSetup {
        suspension_height_m: suspension,
        air: Air::default(),
        drag: &drag,
        coefficients: &coefficients,
        pressure_force: !a.no_pressure_force,
    };
    let mut solved = Vec::new();
    let mut header = vec![
        format!("suspension point {:.3} m above the floor (an input: the study does not state it; default {DEFAULT_SUSPENSION_HEIGHT_M} m)", suspension),
        "relative wind (Vr, 0, Vz): the object moves with the wind tangentially; centrifugal m Vtheta^2 / r".into(),
        format!("sphere drag: {}", drag.describe()),
        format!("cylinder: axis along the string; coefficients {}", coefficients.describe()),
        if a.no_pressure_force { "pressure force: off".into() } else { "pressure force: sphere surface quadrature; cylinder -V grad P".into() },
        "buoyancy of the object's own volume, rho = 1.2 kg/m^3, g = 9.81 m/s^2".into(),
    ];
    let mut described: Vec<PathBuf> = Vec::new();
    for row in rows {
        let mut vortex = vortex_for_swirl(&a.vortex_dir, row.swirl_ratio)?;
        let path = vortex
            .source_path()
            .map(Path::to_path_buf)
            .unwrap_or_default();
        vortex.set_v_theta_max(row.v_theta_max_mps);
        let wind = vortex.build()?;
        if !described.contains(&path) {
            header.push(format!("swirl {}: {}", row.swirl_ratio, path.display()));
            header.extend(wind.describe().into_iter().map(|l| format!("  {l}")));
            described.push(path.clone());
        }
        let object = object_of(&row)?;
        let eq = solve_hang(&object, row.string_length_m, wind.as_ref(), &setup)
            .map_err(|e| usage(format!("line {}: {e}", row.line)))?;
        solved.push(Solved {
            row,
            calculated_r_m: eq.r_m,
            vortex: path.display().to_string(),
        });
    }
    Ok((solved, header))
}

/// The Markdown table of solved rows.
pub fn markdown_of(solved: &[Solved], header: &[String]) -> String {
    markdown(solved, header)
}
