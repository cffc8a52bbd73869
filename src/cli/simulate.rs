//! `debristrack simulate`: one flight, or a turbulent ensemble, through the
//! vortex model.

use super::exit::usage;
use super::exit::Result;
use super::model_args::FlightArgs;
use super::predictive_args::warn_if_unconverged;
use debristrack::flight::predictive::{run_predictive, PredictiveRequest};
use debristrack::flight::Flight;
use debristrack::io::{Output, PathPlan};
use debristrack::sim::band_csv::{band_csv, BandRows};
use debristrack::sim::{check_output_rows, SampleMode, DEFAULT_MAX_ROWS};
use debristrack::track::{write_track_header, write_track_row, TrackRow};
use std::path::PathBuf;

/// Fly a sphere or a 3:1 cylinder through the vortex model, from rest.
///
/// Newton's law in the inertial vortex frame: drag (sphere Cd(Re); cylinder
/// force and moment coefficients by pitch and yaw), the vortex's pressure
/// force, buoyancy and gravity. The flight ends at ground impact (located
/// inside the step) or at --t-max. The CSV has the track columns time_s,
/// frame (empty), x_m, y_m, z_m, radius_m, theta_rad, radial_location_m,
/// vx_mps, vy_mps, vz_mps, speed_mps. The models used are printed on stderr.
///
/// With --ensemble N, N members fly through seeded turbulence and the CSV
/// holds per-time quantiles (5/25/50/75/95 %) of radial location, radius and
/// height, at --sample-rate (default 30 Hz). With --predictive N, N draws of
/// the vortex's [posterior] are flown (turbulence on top when --ensemble or
/// --turbulence asks for it) and the CSV holds the same quantiles of them.
/// A vortex with a [posterior] is still flown once at its point values
/// unless --predictive is given.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples (the study's Test 1 sphere):\n  debristrack simulate --object sphere --diameter 25.4mm --mass 0.19g --r0 305mm --h0 279.5mm\n  debristrack simulate --case samples/thesis/test1.toml --integrator thesis --sample-rate 30\n  debristrack simulate --case samples/thesis/test1.toml --ensemble 1000 --seed 7 -o band.csv"
)]
pub struct Args {
    #[command(flatten)]
    pub flight: FlightArgs,
    /// Output sample rate, Hz (default: every integrator step; 30 for ensembles).
    #[arg(long, value_name = "HZ")]
    pub sample_rate: Option<f64>,
    /// Most output rows: sample rate x --t-max rows over this are refused
    /// (exit 2) before the run starts.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_ROWS)]
    pub max_rows: u64,
    /// Output CSV (default: standard output).
    #[arg(short = 'o', long = "output", value_name = "OUT.csv")]
    pub output: Option<PathBuf>,
    /// Print no run header on stderr.
    #[arg(short, long)]
    pub quiet: bool,
}

/// Run `simulate`.
pub fn run(a: Args) -> Result<()> {
    let settings = a.flight.settings();
    let case = settings.case(true)?;
    if let Some(hz) = a.sample_rate {
        if !(hz.is_finite() && hz > 0.0) {
            return Err(usage("--sample-rate must be a positive number of Hz"));
        }
    }
    let mut plan = PathPlan::new();
    plan.write(a.output.as_ref());
    settings.add_inputs(&mut plan);
    plan.check()?;
    let vortex = settings.model.vortex_config()?;
    let wind = vortex.build()?;
    let sample = match (a.sample_rate, a.flight.ensemble.ensemble) {
        (Some(hz), _) => SampleMode::Rate(hz),
        (None, Some(_)) => SampleMode::Rate(30.0),
        (None, None) => SampleMode::EveryStep,
    };
    let model = settings.flight_model(sample, &vortex)?;
    let hz = match sample {
        SampleMode::Rate(hz) => hz,
        SampleMode::EveryStep => 30.0,
    };
    check_output_rows(model.run.sample_rows(hz), a.max_rows)?;
    let flight = Flight::new(case.object, wind.as_ref(), &model)?;
    let plan = match a.flight.predictive.predictive {
        Some(_) => settings.predictive.plan(&vortex)?,
        None => None,
    };
    warn_if_unconverged(plan.as_ref().map(|p| p.converged));
    if !a.quiet {
        errln!(
            "simulate: {}",
            case.name.as_deref().unwrap_or("case from the command line")
        );
        errln!(
            "  start at rest: r0 {:.1} mm, h0 {:.1} mm, theta0 {} rad",
            case.start.r0_m * 1e3,
            case.start.h0_m * 1e3,
            case.start.theta0_rad
        );
        for l in flight.describe() {
            errln!("  {l}");
        }
    }
    let mut out = Output::create(a.output.as_deref())?;
    let times: Vec<f64> = (0..)
        .map(|k| k as f64 / hz)
        .take_while(|t| *t <= model.run.t_max_s + 1e-12)
        .collect();
    let bar = super::progress::MemberBar::new(!a.quiet);
    let progress = |d, n| bar.advance(d, n);
    if let Some(p) = plan {
        let req = PredictiveRequest {
            object: case.object,
            start: case.start,
            vortices: &p.vortices,
            model: &model,
            times: &times,
            seed: a.flight.ensemble.seed,
        };
        let summary = run_predictive(&req, &progress)?;
        out.writer()
            .write_all(band_csv(&summary, 0.0, BandRows::UntilAllLanded).as_bytes())?;
        out.finish()?;
        if !a.quiet {
            errln!(
                "  posterior predictive: {} draws of the vortex's [posterior]{} ({} failed), seed {}{}",
                summary.members,
                if model.turbulence.is_some() { " with turbulence on top" } else { "" },
                summary.failed,
                a.flight.ensemble.seed,
                if p.converged { "" } else { "; NOT converged" }
            );
        }
        return Ok(());
    }
    match a.flight.ensemble.ensemble {
        None => {
            write_track_header(out.writer(), false)?;
            let mut err: Option<std::io::Error> = None;
            let w = out.writer();
            let outcome = flight.fly(&case.start, a.flight.ensemble.seed, &mut |s| {
                if err.is_none() {
                    let row = TrackRow {
                        time_s: s.t_s,
                        frame: None,
                        position_m: s.state.position_m,
                        velocity_mps: s.state.velocity_mps,
                        stereo: None,
                    };
                    if let Err(e) = write_track_row(w, &row) {
                        err = Some(e);
                    }
                }
            })?;
            if let Some(e) = err {
                return Err(e.into());
            }
            out.finish()?;
            if !a.quiet {
                let st = outcome.end.state();
                errln!(
                    "  end: {} at t = {:.4} s, speed {:.3} m/s, radial location {:.4} m; {} steps ({} rejected)",
                    if outcome.end.landed() { "ground impact" } else { "time limit" },
                    outcome.end.t_s(),
                    st.speed_mps(),
                    st.position_m.norm(),
                    outcome.steps,
                    outcome.rejected_steps
                );
            }
        }
        Some(n) => {
            let start = case.start;
            let summary =
                flight.run_ensemble(&start, n, a.flight.ensemble.seed, &times, &progress)?;
            out.writer()
                .write_all(band_csv(&summary, 0.0, BandRows::UntilAllLanded).as_bytes())?;
            out.finish()?;
            if !a.quiet {
                errln!(
                    "  ensemble: {} members ({} failed), seed {}, quantile resolution {:.2} mm",
                    summary.members,
                    summary.failed,
                    a.flight.ensemble.seed,
                    summary.resolution[0] * 1e3
                );
                if let Some(f) = &summary.first_error {
                    errln!("  first failure: {f:?}");
                }
            }
        }
    }
    Ok(())
}
