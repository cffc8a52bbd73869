//! The comparison itself: the simulated path interpolated at the
//! experimental times (cubic Hermite on position with the velocity as its
//! derivative), % differences, final rows and summary figures.
//!
//! Every experimental row is compared. After a simulated landing the object
//! stays at its impact point (as in `fit`): a model that lands early pays
//! for every row it misses instead of dropping them. Only a simulation cut
//! by its time limit before the experiment ends leaves rows uncompared.
//!
//! Where the experiment carries standard uncertainties of its radial
//! locations, each such row says whether the simulation lies within
//! [`AGREEMENT_SIGMAS`] of them: a test against the measurement's own
//! uncertainty only (no model uncertainty is included).

use super::{CompareError, Experiment};
use crate::interp::{eval_hermite_basis, find_bracket, interpolate_hermite};
use crate::sim::{EnsembleSummary, Sample};
use crate::stats::percent_difference;
use crate::Vec3;

/// How many standard uncertainties of the measurement a simulated radial
/// location may lie from the experimental one and still agree with it (2:
/// about 95 % of a normal error; the report's error bars span the same).
/// The CSV/JSON field `within_2_sigma` is named after this value.
pub const AGREEMENT_SIGMAS: f64 = 2.0;

/// A simulated trajectory, as sampled.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SimulatedPath {
    /// Times, s.
    pub times_s: Vec<f64>,
    /// Positions, vortex frame, m.
    pub positions_m: Vec<Vec3>,
    /// Velocities, m/s.
    pub velocities_mps: Vec<Vec3>,
    /// Whether it ended on the floor (else at the time limit).
    pub landed: bool,
}

impl SimulatedPath {
    /// Add one sample (times must not decrease).
    pub fn push(&mut self, s: &Sample) {
        if self.times_s.last().is_some_and(|t| s.t_s <= *t) {
            return; // a repeated step boundary
        }
        self.times_s.push(s.t_s);
        self.positions_m.push(s.state.position_m);
        self.velocities_mps.push(s.state.velocity_mps);
    }

    /// End time, s.
    pub fn end_s(&self) -> f64 {
        self.times_s.last().copied().unwrap_or(0.0)
    }

    /// Position at `t` by cubic Hermite interpolation, `None` outside the path.
    pub fn position_at(&self, t: f64) -> Option<Vec3> {
        let n = self.times_s.len();
        if n == 0 || t < self.times_s[0] || t > self.times_s[n - 1] {
            return None;
        }
        if n == 1 {
            return Some(self.positions_m[0]);
        }
        let (k, s) = find_bracket(&self.times_s, t);
        let h = self.times_s[k + 1] - self.times_s[k];
        let (p0, p1) = (self.positions_m[k], self.positions_m[k + 1]);
        let (v0, v1) = (self.velocities_mps[k], self.velocities_mps[k + 1]);
        let w = eval_hermite_basis(s);
        Some(Vec3::from_fn(|i, _| {
            interpolate_hermite(w, p0[i], v0[i], p1[i], v1[i], h)
        }))
    }
}

/// One row of the comparison table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComparisonRow {
    /// Experimental time, s.
    pub time_s: f64,
    /// Experimental radial location, m.
    pub experimental_m: f64,
    /// Simulated radial location at that time, m.
    pub numerical_m: f64,
    /// `100 (numerical - experimental) / experimental`.
    pub percent: f64,
    /// The study's numerical value, m, when given.
    pub thesis_m: Option<f64>,
    /// Its % difference.
    pub thesis_percent: Option<f64>,
    /// Ensemble 5/25/50/75/95 % radial locations, m.
    pub band_m: Option<[f64; 5]>,
    /// Posterior predictive 5/25/50/75/95 % radial locations, m.
    pub predictive_m: Option<[f64; 5]>,
    /// Standard uncertainty of the experimental radial location, m, when
    /// the experiment has one for this row.
    pub sigma_m: Option<f64>,
    /// Whether `|numerical - experimental| <= AGREEMENT_SIGMAS * sigma_m`
    /// (`None` without a sigma).
    pub within_sigmas: Option<bool>,
    /// The simulated object had landed by this time and is held at its
    /// impact point.
    pub simulated_landed: bool,
}

/// The experiment's measured landing, where it was recorded apart from the
/// frames (the study's finals table; a batch entry's `final_time_s` and
/// `final_velocity_mps`). Without it the final figures are read off the
/// frames: the last observed frame's time, and the speed between the last
/// two points.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MeasuredFinals {
    /// Measured landing time on the experiment's clock, s.
    pub time_s: Option<f64>,
    /// Measured landing speed, m/s.
    pub velocity_mps: Option<f64>,
}

/// An experimental figure beside the simulated one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FinalFigure {
    /// Experimental value.
    pub experimental: f64,
    /// Simulated value.
    pub numerical: f64,
    /// `100 (numerical - experimental) / experimental`.
    pub percent: f64,
    /// The experimental value is a measured final ([`MeasuredFinals`]),
    /// not read off the frames.
    pub measured: bool,
}

impl FinalFigure {
    fn new(experimental: f64, numerical: f64, measured: bool) -> Self {
        FinalFigure {
            measured,
            experimental,
            numerical,
            percent: percent_difference(numerical, experimental),
        }
    }
}

/// A finished comparison.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// One row per experimental time (see the module doc).
    pub rows: Vec<ComparisonRow>,
    /// Rows after the simulated landing (compared with the impact point).
    pub rows_after_landing: usize,
    /// Experimental points after a simulation cut by its time limit (not
    /// compared).
    pub rows_beyond_simulation: usize,
    /// Final time, s (experiment: the measured landing, else the last
    /// observed frame).
    pub final_time: FinalFigure,
    /// Final speed, m/s.
    pub final_velocity: Option<FinalFigure>,
    /// Mean |% difference| over the rows.
    pub mean_abs_percent: f64,
    /// Largest |% difference|.
    pub max_abs_percent: f64,
    /// RMS of the radial-location error, m.
    pub rms_m: f64,
    /// The study's mean |% difference| over the same rows, when given.
    pub thesis_mean_abs_percent: Option<f64>,
    /// Share of experimental points inside the 5-95 % band.
    pub band_coverage: Option<f64>,
    /// Share of experimental points inside the posterior predictive
    /// 5-95 % band.
    pub predictive_coverage: Option<f64>,
    /// The rows' numerical values are the posterior predictive median
    /// (not the flight with the file's point values).
    pub numerical_is_predictive_median: bool,
    /// Rows with a measurement sigma, and how many of them have the
    /// simulation within [`AGREEMENT_SIGMAS`] of the measurement (`None`
    /// when no row has a sigma).
    pub sigma_agreement: Option<SigmaAgreement>,
}

/// The simulation against the measurement's uncertainty, over the rows that
/// have one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SigmaAgreement {
    /// Rows with the simulation within [`AGREEMENT_SIGMAS`] of the measurement.
    pub within: usize,
    /// Rows with a measurement sigma.
    pub rows: usize,
}

/// The bands a comparison is set against, each run on the experimental
/// times (quantity 0 the radial location).
#[derive(Debug, Clone, Copy, Default)]
pub struct Bands<'a> {
    /// The turbulent ensemble.
    pub ensemble: Option<&'a EnsembleSummary>,
    /// The posterior predictive ensemble.
    pub predictive: Option<&'a EnsembleSummary>,
    /// Take each row's numerical value from the predictive median instead
    /// of the simulated path (which still gives the final rows).
    pub median_as_numerical: bool,
}

/// Compare `exp` with `sim`; `band` is an ensemble run on the experimental
/// times (its quantity 0 is the radial location); `finals` are the measured
/// landing figures when the experiment has them.
pub fn compare(
    exp: &Experiment,
    sim: &SimulatedPath,
    band: Option<&EnsembleSummary>,
    finals: MeasuredFinals,
) -> Result<Comparison, CompareError> {
    let bands = Bands {
        ensemble: band,
        ..Bands::default()
    };
    compare_bands(exp, sim, bands, finals)
}

/// The share of `rows` whose experimental value lies inside the 5-95 %
/// levels that `levels` gives them.
fn coverage(rows: &[ComparisonRow], levels: impl Fn(&ComparisonRow) -> Option<[f64; 5]>) -> f64 {
    let inside = rows
        .iter()
        .filter(|r| levels(r).is_some_and(|b| r.experimental_m >= b[0] && r.experimental_m <= b[4]))
        .count();
    inside as f64 / rows.len().max(1) as f64
}

/// [`CompareError::NeverFlies`] when `sim` lands by the experiment's
/// first time (a start on the floor): nothing to compare.
pub fn check_flies(exp: &Experiment, sim: &SimulatedPath) -> Result<(), CompareError> {
    if sim.landed && sim.end_s() <= exp.times_s[0] {
        return Err(CompareError::NeverFlies { t_s: sim.end_s() });
    }
    Ok(())
}

/// As [`compare`], with every band of `bands`.
pub fn compare_bands(
    exp: &Experiment,
    sim: &SimulatedPath,
    bands: Bands,
    finals: MeasuredFinals,
) -> Result<Comparison, CompareError> {
    let band = bands.ensemble;
    let level =
        |b: Option<&EnsembleSummary>, k: usize| b.and_then(|b| b.quantiles.get(k).map(|q| q[0]));
    let median = bands.predictive.filter(|_| bands.median_as_numerical);
    check_flies(exp, sim)?;
    let mut rows = Vec::new();
    let mut beyond = 0;
    let impact = sim.positions_m.last().copied().filter(|_| sim.landed);
    for (k, &t) in exp.times_s.iter().enumerate() {
        let mut landed = impact.is_some() && t > sim.end_s();
        let Some(p) = sim.position_at(t).or(impact) else {
            beyond += 1;
            continue;
        };
        let e = exp.radial_m[k];
        let predictive_m = level(bands.predictive, k);
        let n = match (median, predictive_m) {
            (Some(m), Some(q)) => {
                // Most members are on the floor (and held there).
                landed = m.landed.get(k).is_some_and(|l| 2 * l > m.members);
                q[2]
            }
            _ => p.norm(),
        };
        let thesis_m = exp
            .thesis_m
            .as_ref()
            .and_then(|v| v.get(k).copied())
            .filter(|v| v.is_finite());
        let sigma_m = exp.sigma_radial_at(k);
        rows.push(ComparisonRow {
            time_s: t,
            experimental_m: e,
            numerical_m: n,
            percent: percent_difference(n, e),
            thesis_m,
            thesis_percent: thesis_m.map(|v| percent_difference(v, e)),
            band_m: level(band, k),
            predictive_m,
            sigma_m,
            within_sigmas: sigma_m.map(|s| (n - e).abs() <= AGREEMENT_SIGMAS * s),
            simulated_landed: landed,
        });
    }
    let m = rows.len().max(1) as f64;
    let mean_abs_percent = rows.iter().map(|r| r.percent.abs()).sum::<f64>() / m;
    let max_abs_percent = rows.iter().map(|r| r.percent.abs()).fold(0.0, f64::max);
    let rms_m = (rows
        .iter()
        .map(|r| (r.numerical_m - r.experimental_m).powi(2))
        .sum::<f64>()
        / m)
        .sqrt();
    let thesis: Vec<f64> = rows.iter().filter_map(|r| r.thesis_percent).collect();
    let thesis_mean_abs_percent = (!thesis.is_empty())
        .then(|| thesis.iter().map(|p| p.abs()).sum::<f64>() / thesis.len() as f64);
    let band_coverage = band.map(|_| coverage(&rows, |r| r.band_m));
    let predictive_coverage = bands
        .predictive
        .map(|_| coverage(&rows, |r| r.predictive_m));
    let sigma_agreement = rows
        .iter()
        .any(|r| r.within_sigmas.is_some())
        .then(|| SigmaAgreement {
            within: rows
                .iter()
                .filter(|r| r.within_sigmas == Some(true))
                .count(),
            rows: rows.iter().filter(|r| r.within_sigmas.is_some()).count(),
        });
    let after = rows.iter().filter(|r| r.simulated_landed).count();
    let exp_end = exp.times_s.last().copied().unwrap_or(0.0);
    let sim_speed = sim.velocities_mps.last().map_or(0.0, |v| v.norm());
    let final_time = match finals.time_s {
        Some(t) => FinalFigure::new(t, sim.end_s(), true),
        None => FinalFigure::new(exp_end, sim.end_s(), false),
    };
    let final_velocity = match finals.velocity_mps {
        Some(v) => Some(FinalFigure::new(v, sim_speed, true)),
        None => exp
            .final_velocity_mps()
            .and_then(|v| frame_speed(exp, sim, impact).map(|s| FinalFigure::new(v, s, false))),
    };
    let c = Comparison {
        rows,
        rows_after_landing: after,
        rows_beyond_simulation: beyond,
        final_time,
        final_velocity,
        mean_abs_percent,
        max_abs_percent,
        rms_m,
        thesis_mean_abs_percent,
        band_coverage,
        predictive_coverage,
        numerical_is_predictive_median: median.is_some(),
        sigma_agreement,
    };
    check_finite(&c)?;
    Ok(c)
}

/// The simulated speed over the experiment's last two frame times, as
/// [`Experiment::final_velocity_mps`] measures it: the distance between the
/// simulated positions there over their time difference (the change of
/// radial location for a bare series); `None` when the simulation does not
/// reach them.
fn frame_speed(exp: &Experiment, sim: &SimulatedPath, impact: Option<Vec3>) -> Option<f64> {
    let n = exp.times_s.len();
    let (t0, t1) = (
        *exp.times_s.get(n.checked_sub(2)?)?,
        *exp.times_s.get(n - 1)?,
    );
    let at = |t: f64| sim.position_at(t).or(impact);
    let (p0, p1) = (at(t0)?, at(t1)?);
    let d = match exp.positions_m {
        Some(_) => (p1 - p0).norm(),
        None => (p1.norm() - p0.norm()).abs(),
    };
    Some(d / (t1 - t0))
}

/// Every figure of `c` finite, else [`CompareError::NotFinite`] naming the
/// first that is not.
fn check_finite(c: &Comparison) -> Result<(), CompareError> {
    let bad = |what: String, value: f64| Err(CompareError::NotFinite { what, value });
    for r in &c.rows {
        for v in [r.numerical_m, r.percent] {
            if !v.is_finite() {
                let what = format!(
                    "percent difference at t = {} s (experimental {} m)",
                    r.time_s, r.experimental_m
                );
                return bad(what, v);
            }
        }
    }
    let finals = [
        ("final time", Some(&c.final_time)),
        ("final velocity", c.final_velocity.as_ref()),
    ];
    for (what, f) in finals {
        if let Some(f) = f {
            if !(f.numerical.is_finite() && f.percent.is_finite()) {
                let what = format!(
                    "{what} percent difference (experimental {})",
                    f.experimental
                );
                return bad(what, f.percent);
            }
        }
    }
    for (what, v) in [
        ("mean |% difference|", c.mean_abs_percent),
        ("max |% difference|", c.max_abs_percent),
        ("rms difference", c.rms_m),
    ] {
        if !v.is_finite() {
            return bad(what.to_string(), v);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests;
