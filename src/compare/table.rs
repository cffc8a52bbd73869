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
            percent: pct(numerical, experimental),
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

fn pct(numerical: f64, experimental: f64) -> f64 {
    100.0 * (numerical - experimental) / experimental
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
    if sim.landed && sim.end_s() <= exp.times_s[0] {
        return Err(CompareError::NeverFlies { t_s: sim.end_s() });
    }
    let mut rows = Vec::new();
    let mut beyond = 0;
    let impact = sim.positions_m.last().copied().filter(|_| sim.landed);
    for (k, &t) in exp.times_s.iter().enumerate() {
        let landed = impact.is_some() && t > sim.end_s();
        let Some(p) = sim.position_at(t).or(impact) else {
            beyond += 1;
            continue;
        };
        let e = exp.radial_m[k];
        let n = p.norm();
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
            percent: pct(n, e),
            thesis_m,
            thesis_percent: thesis_m.map(|v| pct(v, e)),
            band_m: band.and_then(|b| b.quantiles.get(k).map(|q| q[0])),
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
    let band_coverage = band.map(|_| {
        let inside = rows
            .iter()
            .filter(|r| {
                r.band_m
                    .is_some_and(|b| r.experimental_m >= b[0] && r.experimental_m <= b[4])
            })
            .count();
        inside as f64 / m
    });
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
            .map(|v| FinalFigure::new(v, sim_speed, false)),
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
        sigma_agreement,
    };
    check_finite(&c)?;
    Ok(c)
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
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn hermite_is_exact_for_cubics_and_rows_hold_the_impact_point() {
        // x(t) = t^3 - t: Hermite with exact velocities is exact.
        let mut sim = SimulatedPath::default();
        for k in 0..=10 {
            let t = f64::from(k) * 0.1;
            sim.times_s.push(t);
            sim.positions_m
                .push(Vec3::new(1.0 + t * t * t - t, 0.0, 0.5));
            sim.velocities_mps
                .push(Vec3::new(3.0 * t * t - 1.0, 0.0, 0.0));
        }
        sim.landed = true;
        let p = sim.position_at(0.537).unwrap();
        assert_relative_eq!(p[0], 1.0 + 0.537f64.powi(3) - 0.537, epsilon = 1e-12);
        let exp = Experiment {
            source: "e.csv".into(),
            times_s: vec![0.0, 0.5, 1.0, 1.2],
            radial_m: vec![1.1, 1.0, 1.2, 1.3],
            positions_m: None,
            thesis_m: Some(vec![1.1, 1.05, f64::NAN, 1.2]),
            sigma_radial_m: None,
            sigma_xyz_m: None,
        };
        let c = compare(&exp, &sim, None, MeasuredFinals::default()).unwrap();
        assert_eq!(c.rows.len(), 4);
        assert_eq!(c.rows_after_landing, 1);
        assert_eq!(c.rows_beyond_simulation, 0);
        assert_eq!(c.rows[2].thesis_m, None);
        assert!(!c.rows[2].simulated_landed && c.rows[3].simulated_landed);
        // After landing the simulation stays at its impact point x(1) = 1.
        assert_relative_eq!(
            c.rows[3].numerical_m,
            (1.0f64 + 0.25).sqrt(),
            epsilon = 1e-12
        );
        assert_relative_eq!(
            c.rows[3].percent,
            pct((1.25f64).sqrt(), 1.3),
            epsilon = 1e-12
        );
        // A simulation cut by its time limit compares nothing after its end.
        sim.landed = false;
        let c = compare(&exp, &sim, None, MeasuredFinals::default()).unwrap();
        assert_eq!(
            (c.rows.len(), c.rows_after_landing, c.rows_beyond_simulation),
            (3, 0, 1)
        );
        assert_relative_eq!(c.final_time.numerical, 1.0);
        assert_relative_eq!(c.final_time.experimental, 1.2);
        assert!(!c.final_time.measured);
        // Measured finals replace the figures read off the frames.
        let finals = MeasuredFinals {
            time_s: Some(1.25),
            velocity_mps: Some(2.0),
        };
        let m = compare(&exp, &sim, None, finals).unwrap();
        assert_relative_eq!(m.final_time.experimental, 1.25);
        assert_relative_eq!(m.final_time.percent, 100.0 * (1.0 - 1.25) / 1.25);
        let v = m.final_velocity.unwrap();
        assert!(m.final_time.measured && v.measured);
        assert_relative_eq!(v.experimental, 2.0);
        assert_eq!(m.rows, c.rows);
        let r1 = &c.rows[1];
        assert_relative_eq!(
            r1.percent,
            100.0 * (r1.numerical_m - 1.0) / 1.0,
            epsilon = 1e-12
        );
    }

    #[test]
    fn rows_with_a_sigma_say_whether_the_simulation_is_within_two() {
        // The simulation sits at radial location 1.0 m throughout.
        let mut sim = SimulatedPath::default();
        for k in 0..=10 {
            sim.times_s.push(f64::from(k) * 0.1);
            sim.positions_m.push(Vec3::new(0.6, 0.0, 0.8));
            sim.velocities_mps.push(Vec3::zeros());
        }
        let exp = Experiment {
            source: "e.csv".into(),
            times_s: vec![0.0, 0.1, 0.2, 0.3],
            radial_m: vec![1.01, 1.03, 0.99, 1.2],
            positions_m: None,
            thesis_m: None,
            // 0.01 off with 2 sigma 0.012 (in); 0.03 off with 2 sigma 0.02
            // (out); no sigma; 0.2 off with 2 sigma 0.4 (in).
            sigma_radial_m: Some(vec![0.006, 0.01, f64::NAN, 0.2]),
            sigma_xyz_m: None,
        };
        let c = compare(&exp, &sim, None, MeasuredFinals::default()).unwrap();
        let within: Vec<Option<bool>> = c.rows.iter().map(|r| r.within_sigmas).collect();
        assert_eq!(within, [Some(true), Some(false), None, Some(true)]);
        assert_eq!(c.rows[2].sigma_m, None);
        assert_relative_eq!(c.rows[3].sigma_m.unwrap(), 0.2);
        assert_eq!(
            c.sigma_agreement,
            Some(SigmaAgreement { within: 2, rows: 3 })
        );
        let bare = Experiment {
            sigma_radial_m: None,
            ..exp
        };
        let c = compare(&bare, &sim, None, MeasuredFinals::default()).unwrap();
        assert_eq!(c.sigma_agreement, None);
        assert!(c.rows.iter().all(|r| r.within_sigmas.is_none()));
    }
}
