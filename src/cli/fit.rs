//! `debristrack fit`: learn the unmeasured vortex parameters from measured
//! flights and hanging tables, with standard errors and cross-validation.
//!
//! This file holds the arguments and the command's order of work:
//! [`super::fit_inputs`] checks the arguments, reads every input once and
//! builds the problem; the library fits it ([`debristrack::fit::run_fit`])
//! and renders the report ([`debristrack::fit::write`]);
//! [`super::fit_output`] prints the summary and writes the fitted vortex
//! files. No thesis equation.

use super::exit::usage;
use super::exit::Result;
use super::fit_inputs::{build_problem, check_numbers, read_inputs};
use super::fit_output::{header_lines, print_basins, print_summary, write_vortices};
use super::format::ReportFormat;
use super::model_args::{ForceArgs, HangVortexArgs, PRINTED_VORTEX};
use clap::ValueEnum;
use debristrack::fit::density::Noise;
use debristrack::fit::sample::SampleOptions;
use debristrack::fit::write::{csv, json, markdown};
use debristrack::fit::{run_fit, FitOptions, FitRequest};
use debristrack::io::Output;
use debristrack::units::parse_length_m;
use std::path::PathBuf;

/// Most starts of one fit: each is a whole Levenberg-Marquardt run, so
/// the run time grows with it.
pub const MAX_STARTS: usize = 1000;

/// The likelihood's noise model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum NoiseArg {
    /// Sigmas times a common unknown scale, integrated out.
    Scaled,
    /// Sigmas as given.
    Fixed,
}

/// Most posterior draws kept.
pub const MAX_POSTERIOR_DRAWS: usize = 100_000;
/// Most steps of the posterior chain.
pub const MAX_STEPS: usize = 1_000_000;

/// Cross-validation scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CrossValidate {
    /// Leave one out: each experiment (flights) or row (hanging tables) is
    /// predicted by a fit made without it.
    Loo,
}

/// Estimate the parts of the vortex the study measured but did not print
/// (Vz, the low-swirl profiles, the drag it flew with) from experiments, by
/// bounded Levenberg-Marquardt least squares from several starts.
///
/// Data: flights from a batch file (--batch, as `report --batch`; each
/// entry needs its case, and may give final_time_s and final_velocity_mps,
/// the measured landing time and speed, which become residuals too), and
/// hanging tables (--hang, shaped like the study's Tables 3.2 and 3.3; each
/// row in the --vortex-dir file of its swirl ratio, with the row's Vmax).
/// Residuals are (predicted - measured) / sigma at the experimental frame
/// times: x, y, z for a track, the radial location for a bare series. After
/// a simulated landing the object stays where it landed, so a model that
/// lands early pays for every frame it misses.
///
/// Parameters (--free; without it the recommended set for the data is used
/// and named on stderr): rc, vmax, decay_exponent, floor_layer_m,
/// vr_scale_1..vr_scale_4, updraft_mps, updraft_radius_m, updraft_width_m,
/// updraft_depth_m, updraft_peak_m, cd_scale. Each has physical default
/// bounds (printed in the report); --bound NAME=MIN:MAX narrows them.
///
/// The report gives each estimate with its standard error (scaled by the
/// residuals' spread), the correlation matrix, warnings for parameters the
/// data cannot determine or that end on a bound, and the residual tables
/// with the starting values, fitted (in-sample) and, with --cross-validate
/// loo, left out. --predict TABLE.csv adds rows that are predicted, never
/// fitted (e.g. fit on the spheres, predict the cylinders). --write-vortex
/// writes the fitted vortex file with its provenance, for simulate,
/// compare, report and hang.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  debristrack fit --batch samples/thesis/tests.toml --cross-validate loo\n  debristrack fit --batch samples/thesis/tests.toml --free updraft_mps,updraft_radius_m --write-vortex my-vortex.toml\n  debristrack fit --hang samples/thesis/hang-spheres.csv --per-swirl --cross-validate loo --format csv\n  debristrack fit --hang samples/thesis/hang-spheres.csv --per-swirl --predict samples/thesis/hang-cylinders.csv"
)]
pub struct Args {
    /// Measured flights: a batch TOML (as `report --batch`).
    #[arg(long, value_name = "FILE.toml")]
    pub batch: Option<PathBuf>,
    /// A hanging table to fit (repeatable).
    #[arg(long, value_name = "TABLE.csv")]
    pub hang: Vec<PathBuf>,
    /// A hanging table to predict, not fit (repeatable).
    #[arg(long, value_name = "TABLE.csv")]
    pub predict: Vec<PathBuf>,
    /// Free parameters, comma-separated (default: the recommended set).
    #[arg(long, value_name = "P1,P2", value_delimiter = ',')]
    pub free: Vec<String>,
    /// Narrow a parameter's bounds, NAME=MIN:MAX (repeatable).
    #[arg(long, value_name = "NAME=MIN:MAX")]
    pub bound: Vec<String>,
    /// Fit each swirl ratio of the hanging rows on its own.
    #[arg(long)]
    pub per_swirl: bool,
    /// Use only hanging rows at this swirl ratio.
    #[arg(long)]
    pub swirl: Option<f64>,
    /// Cross-validate.
    #[arg(long, value_enum)]
    pub cross_validate: Option<CrossValidate>,
    /// Vortex of the flights.
    /// A TOML file or `built-in:NAME` (default: the shipped as-printed
    /// Vane-5 vortex).
    #[arg(long, value_name = "V.toml", default_value = PRINTED_VORTEX, value_parser = debristrack::io::parse_source)]
    pub vortex: debristrack::io::CalibrationSource,
    #[command(flatten)]
    pub vortices: HangVortexArgs,
    #[command(flatten)]
    pub forces: ForceArgs,
    /// Number of starts (the file's values, then quasi-random points over
    /// the priors that keep their constraints), run in parallel and grouped
    /// into basins, at most 1000.
    #[arg(long, default_value_t = debristrack::fit::solve::DEFAULT_STARTS)]
    pub starts: usize,
    /// Launches without measurements to predict per basin (and from the
    /// posterior): a TOML of [[launch]] entries, each with a case file
    /// (e.g. samples/thesis/launches.toml, the study's Tests 3-6).
    #[arg(long, value_name = "FILE.toml")]
    pub predict_launch: Option<PathBuf>,
    /// Sample the posterior and keep N draws (an affine-invariant ensemble
    /// sampler started from the basins); with --write-vortex they go into
    /// the fitted file's [posterior], for `compare/simulate/report
    /// --predictive`.
    #[arg(long, value_name = "N")]
    pub posterior: Option<usize>,
    /// Steps of the posterior chain, burn-in (the first 30 %) included.
    #[arg(long, default_value_t = debristrack::fit::sample::DEFAULT_STEPS)]
    pub steps: usize,
    /// Walkers of the posterior sampler (default: 4 per free parameter, at
    /// least 16; even).
    #[arg(long, default_value_t = 0)]
    pub walkers: usize,
    /// The likelihood's noise: `scaled` integrates a common unknown scale
    /// on the sigmas out (the data say how well the model can fit), `fixed`
    /// takes the sigmas as exact.
    #[arg(long, value_enum, default_value_t = NoiseArg::Scaled)]
    pub noise: NoiseArg,
    /// Seed of the random starts.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Sigma of a tracked position or radial location (weights its residual).
    #[arg(long, default_value = "10mm", value_parser = parse_length_m)]
    pub sigma_position: f64,
    /// Sigma of a landing time, s.
    #[arg(long, default_value_t = debristrack::fit::problem::DEFAULT_SIGMA_FINAL_TIME_S)]
    pub sigma_final_time: f64,
    /// Sigma of a landing speed, m/s.
    #[arg(long, default_value_t = debristrack::fit::problem::DEFAULT_SIGMA_FINAL_VELOCITY_MPS)]
    pub sigma_final_velocity: f64,
    /// Sigma of a hanging radius.
    #[arg(long, default_value = "10mm", value_parser = parse_length_m)]
    pub sigma_hang_radius: f64,
    /// Write the fitted vortex file here (a folder when fitting per swirl).
    #[arg(long, value_name = "OUT.toml")]
    pub write_vortex: Option<PathBuf>,
    /// Output format: md, the parameters, correlations, warnings and
    /// residual tables; csv, the residual table (one row per frame quantity
    /// or hanging row); json, everything.
    #[arg(long, value_enum, default_value_t = ReportFormat::Md)]
    pub format: ReportFormat,
    /// Output file (default: standard output).
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: Option<PathBuf>,
}

/// Run `fit`.
pub fn run(a: Args) -> Result<()> {
    check_numbers(&a)?;
    let inputs = read_inputs(&a)?;
    let problem = build_problem(&a, inputs.items, &inputs.predict)?;
    let noise = match a.noise {
        NoiseArg::Scaled => Noise::Scaled,
        NoiseArg::Fixed => Noise::Fixed,
    };
    let report = run_fit(FitRequest {
        problem,
        per_swirl: a.per_swirl,
        cross_validate: a.cross_validate.is_some(),
        predict: inputs.predict,
        options: FitOptions {
            starts: a.starts,
            seed: a.seed,
        },
        noise,
        launches: inputs.launches,
        posterior: a.posterior.map(|draws| SampleOptions {
            draws,
            walkers: a.walkers,
            steps: a.steps,
            seed: a.seed,
            noise,
        }),
    })?;
    let header = header_lines(&a, &report, &inputs.data);
    print_summary(&report);
    print_basins(&report);
    let text = match a.format {
        ReportFormat::Md => markdown(&report, &header),
        ReportFormat::Csv => csv(&report).map_err(usage)?,
        ReportFormat::Json => json(&report, &header),
    };
    if let Some(dest) = &a.write_vortex {
        write_vortices(
            dest,
            &report,
            &inputs.data,
            &inputs.fitted_files,
            &inputs.plan,
        )?;
    }
    let mut out = Output::create(a.output.as_deref())?;
    out.writer().write_all(text.as_bytes())?;
    out.finish()?;
    Ok(())
}
