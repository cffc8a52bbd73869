//! Seeded ensembles of runs reduced to per-time quantile bands (docs/design.md §11).
//!
//! Each member `i` gets the seed [`member_seed`]`(seed, i)`, a fixed mix, so
//! results do not depend on thread count or scheduling. A member pushes
//! `(t, [radial location, radius, height])` samples in increasing time; they
//! are put on the output grid `times` by linear interpolation between
//! consecutive pushes (a push within [`GRID_TIME_TOL_S`] of a grid time is
//! taken as is, so a member sampling at the grid times is used exactly).
//! After its last sample a member is held at its last value: a member that
//! landed stays on the floor at its impact point, and `landed[k]` counts the
//! members whose samples ended before `times[k]` (ground impact, or a time
//! limit shorter than the grid). A member's first sample must be at or
//! before `times[0]`.
//!
//! Statistics are accumulated in mergeable histograms
//! ([`crate::sim::quantiles`]), one per (time, quantity), in at most one
//! accumulator per worker thread: memory is
//! `threads × times × 3 × (bins + 2) × 4` bytes plus one member's grid,
//! independent of the number of members. A member that fails (its own
//! error, or bad samples) is counted in `failed` and left out of the
//! statistics; the lowest-numbered failure is kept. Only when every member
//! fails does the ensemble fail.

use super::quantiles::{Histogram, HistogramRange, MAX_ABS_VALUE, QUANTILE_LEVELS};
use super::SimError;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// How an ensemble tells its caller that members have finished: called
/// from the worker threads with (members done, members in all). The library
/// draws nothing; the command line draws a bar on a terminal.
pub type Progress<'a> = &'a (dyn Fn(usize, usize) + Sync);

/// A [`Progress`] that reports nothing.
pub fn no_progress(_done: usize, _total: usize) {}

/// A pushed sample time within this of a grid time counts as that grid time, s.
pub const GRID_TIME_TOL_S: f64 = 1e-9;
/// Largest accumulator (histograms of one worker) accepted, bytes.
pub const MAX_ACCUMULATOR_BYTES: usize = 1 << 30;
/// Default largest ensemble (100 000 members): ten times the largest the
/// study-style bands need (1000 members resolve the 5 % and 95 % quantiles
/// to about 0.7 %); about two minutes on two cores at the default step.
pub const DEFAULT_MAX_MEMBERS: usize = 100_000;
/// The seed of member `index` of an ensemble seeded with `seed`
/// ([`crate::rng::stream_seed`]).
pub fn member_seed(seed: u64, index: usize) -> u64 {
    crate::rng::stream_seed(seed, index as u64)
}

/// Histogram ranges of the three quantities.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EnsembleOptions {
    /// Ranges of radial location, radius and height, m.
    pub ranges: [HistogramRange; 3],
}

impl EnsembleOptions {
    /// Bytes of one accumulator for a grid of `n_times` times.
    pub fn accumulator_bytes(&self, n_times: usize) -> usize {
        n_times * self.ranges.iter().map(|r| r.bytes()).sum::<usize>()
    }
}

/// A member that failed.
#[derive(Debug, Clone, PartialEq)]
pub struct MemberFailure {
    /// Member index.
    pub index: usize,
    /// Its seed.
    pub seed: u64,
    /// What went wrong.
    pub error: SimError,
}

/// Per-time statistics of an ensemble.
#[derive(Debug, Clone, PartialEq)]
pub struct EnsembleSummary {
    /// Output grid, s.
    pub times: Vec<f64>,
    /// `quantiles[k][q][j]`: level `QUANTILE_LEVELS[j]` (5, 25, 50, 75, 95 %)
    /// of quantity `q` (0 radial location, 1 radius, 2 height) at `times[k]`.
    pub quantiles: Vec<[[f64; 5]; 3]>,
    /// Mean of each quantity at each time.
    pub mean: Vec<[f64; 3]>,
    /// Exact minimum of each quantity at each time.
    pub min: Vec<[f64; 3]>,
    /// Exact maximum of each quantity at each time.
    pub max: Vec<[f64; 3]>,
    /// Members held at their last value (landed) at each time.
    pub landed: Vec<usize>,
    /// Members that succeeded (and make up the statistics).
    pub members: usize,
    /// Members that failed.
    pub failed: usize,
    /// The lowest-numbered failure, if any.
    pub first_error: Option<MemberFailure>,
    /// Quantile resolution (bin width) of each quantity inside its range.
    pub resolution: [f64; 3],
}

impl EnsembleSummary {
    /// Share of experimental points `(t, value)` of `quantity` that lie
    /// inside the 5-95 % band, the band interpolated linearly in time.
    /// Points outside `[times[0], times[last]]` or non-finite are left out;
    /// NaN when no point is left or `quantity > 2`.
    pub fn coverage(&self, quantity: usize, points: &[(f64, f64)]) -> f64 {
        if quantity > 2 || self.times.is_empty() {
            return f64::NAN;
        }
        let band = |k: usize| {
            self.quantiles
                .get(k)
                .and_then(|q| q.get(quantity))
                .map(|q| (q[0], q[4]))
        };
        let (t_first, t_last) = (self.times[0], self.times[self.times.len() - 1]);
        let (mut n, mut inside) = (0usize, 0usize);
        for &(t, v) in points {
            if !(t.is_finite() && v.is_finite() && t >= t_first && t <= t_last) {
                continue;
            }
            // k >= 1 because t >= times[0].
            let k = self.times.partition_point(|&x| x <= t);
            let limits = if k >= self.times.len() {
                band(self.times.len() - 1)
            } else {
                match (band(k - 1), band(k)) {
                    (Some(a), Some(b)) => {
                        let f = (t - self.times[k - 1]) / (self.times[k] - self.times[k - 1]);
                        Some((a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1)))
                    }
                    _ => None,
                }
            };
            let Some((lo, hi)) = limits else { continue };
            n += 1;
            if v >= lo && v <= hi {
                inside += 1;
            }
        }
        if n == 0 {
            f64::NAN
        } else {
            inside as f64 / n as f64
        }
    }
}

/// One member's samples on the grid, filled as they arrive.
struct MemberGrid<'a> {
    times: &'a [f64],
    values: Vec<[f64; 3]>,
    filled: usize,
    last: Option<(f64, [f64; 3])>,
    error: Option<SimError>,
}

impl<'a> MemberGrid<'a> {
    fn new(times: &'a [f64]) -> Self {
        MemberGrid {
            times,
            values: vec![[0.0; 3]; times.len()],
            filled: 0,
            last: None,
            error: None,
        }
    }

    fn reset(&mut self) {
        self.filled = 0;
        self.last = None;
        self.error = None;
    }

    fn fail(&mut self, t_s: f64, what: &'static str) {
        self.error = Some(SimError::BadSample { t_s, what });
    }

    fn push(&mut self, t: f64, v: [f64; 3]) {
        if self.error.is_some() {
            return;
        }
        if !t.is_finite()
            || v.iter()
                .any(|x| !(x.is_finite() && x.abs() <= MAX_ABS_VALUE))
        {
            return self.fail(t, "non-finite time or value, or |value| > 1e9");
        }
        match self.last {
            None if self.times[0] < t - GRID_TIME_TOL_S => {
                return self.fail(t, "first sample after the first grid time");
            }
            Some((tp, _)) if t < tp => return self.fail(t, "sample times decreasing"),
            Some((tp, _)) if t == tp => {
                // A second state at the same instant (a flight that lands
                // at its start emits its start and its impact at t = 0):
                // the later one stands.
                if let Some(k) = self.filled.checked_sub(1) {
                    if (self.times[k] - t).abs() <= GRID_TIME_TOL_S {
                        self.values[k] = v;
                    }
                }
                self.last = Some((t, v));
                return;
            }
            _ => {}
        }
        while self.filled < self.times.len() && self.times[self.filled] <= t + GRID_TIME_TOL_S {
            let tk = self.times[self.filled];
            self.values[self.filled] = match self.last {
                Some((tp, vp)) if (tk - t).abs() > GRID_TIME_TOL_S => {
                    let f = (tk - tp) / (t - tp);
                    [
                        vp[0] + f * (v[0] - vp[0]),
                        vp[1] + f * (v[1] - vp[1]),
                        vp[2] + f * (v[2] - vp[2]),
                    ]
                }
                _ => v,
            };
            self.filled += 1;
        }
        self.last = Some((t, v));
    }
}

/// One worker's statistics.
struct Accumulator<'a> {
    hist: Vec<[Histogram; 3]>,
    landed: Vec<usize>,
    members: usize,
    failed: usize,
    first_error: Option<MemberFailure>,
    grid: MemberGrid<'a>,
}

impl<'a> Accumulator<'a> {
    fn new(times: &'a [f64], opts: &EnsembleOptions) -> Self {
        let r = opts.ranges;
        Accumulator {
            hist: (0..times.len())
                .map(|_| {
                    [
                        Histogram::new(r[0]),
                        Histogram::new(r[1]),
                        Histogram::new(r[2]),
                    ]
                })
                .collect(),
            landed: vec![0; times.len()],
            members: 0,
            failed: 0,
            first_error: None,
            grid: MemberGrid::new(times),
        }
    }

    fn keep_first(&mut self, f: MemberFailure) {
        if self.first_error.as_ref().is_none_or(|e| f.index < e.index) {
            self.first_error = Some(f);
        }
    }

    fn record_failure(&mut self, f: MemberFailure) {
        self.failed += 1;
        self.keep_first(f);
    }

    fn run_member<F>(&mut self, member: &F, index: usize, seed: u64)
    where
        F: Fn(usize, u64, &mut dyn FnMut(f64, [f64; 3])) -> Result<(), SimError> + Sync,
    {
        self.grid.reset();
        let grid = &mut self.grid;
        let result = member(index, seed, &mut |t, v| grid.push(t, v));
        let error = match (result, self.grid.error.take(), self.grid.last) {
            (Err(e), _, _) => Some(e),
            (Ok(()), Some(e), _) => Some(e),
            (Ok(()), None, None) => Some(SimError::BadSample {
                t_s: f64::NAN,
                what: "member pushed no samples",
            }),
            (Ok(()), None, Some(_)) => None,
        };
        if let Some(error) = error {
            return self.record_failure(MemberFailure { index, seed, error });
        }
        let own = self.grid.filled;
        let hold = self.grid.last.map(|(_, v)| v).unwrap_or([0.0; 3]);
        for k in 0..self.grid.times.len() {
            let v = if k < own { self.grid.values[k] } else { hold };
            for (h, x) in self.hist[k].iter_mut().zip(v) {
                h.push(x);
            }
            if k >= own {
                self.landed[k] += 1;
            }
        }
        self.members += 1;
    }

    fn merge(&mut self, other: Accumulator<'_>) {
        for (a, b) in self.hist.iter_mut().zip(&other.hist) {
            for (ha, hb) in a.iter_mut().zip(b) {
                ha.merge(hb);
            }
        }
        for (a, b) in self.landed.iter_mut().zip(&other.landed) {
            *a += b;
        }
        self.members += other.members;
        self.failed += other.failed;
        if let Some(f) = other.first_error {
            self.keep_first(f);
        }
    }
}

/// `Ok` when an ensemble of `members` is within `max_members`
/// ([`DEFAULT_MAX_MEMBERS`] unless raised), else [`SimError::TooManyMembers`].
pub fn check_ensemble_size(members: usize, max_members: usize) -> Result<(), SimError> {
    if members > max_members {
        return Err(SimError::TooManyMembers {
            members,
            max_members,
        });
    }
    Ok(())
}

fn validate(n: usize, times: &[f64], opts: &EnsembleOptions) -> Result<(), SimError> {
    if n == 0 {
        return Err(SimError::Config {
            what: "ensemble size (>= 1)",
            value: 0.0,
        });
    }
    if times.is_empty() {
        return Err(SimError::Config {
            what: "ensemble output grid (non-empty)",
            value: 0.0,
        });
    }
    for (i, &t) in times.iter().enumerate() {
        if !t.is_finite() || (i > 0 && t <= times[i - 1]) {
            return Err(SimError::Config {
                what: "ensemble output grid (finite, strictly increasing)",
                value: t,
            });
        }
    }
    for r in &opts.ranges {
        r.validate()?;
    }
    let bytes = opts.accumulator_bytes(times.len());
    if bytes > MAX_ACCUMULATOR_BYTES {
        return Err(SimError::Config {
            what: "ensemble histogram memory per worker (<= 1 GiB; fewer times or bins)",
            value: bytes as f64,
        });
    }
    Ok(())
}

/// [`run_ensemble_with`] with the default histogram ranges (`[0, 3)` m,
/// 0.5 mm bins, for all three quantities).
pub fn run_ensemble<F>(
    n: usize,
    seed: u64,
    times: &[f64],
    member: F,
    progress: Progress<'_>,
) -> Result<EnsembleSummary, SimError>
where
    F: Fn(usize, u64, &mut dyn FnMut(f64, [f64; 3])) -> Result<(), SimError> + Sync,
{
    run_ensemble_with(
        &EnsembleOptions::default(),
        n,
        seed,
        times,
        member,
        progress,
    )
}

/// Run `n` members in parallel (rayon) and reduce them on the grid `times`.
/// `member(index, member_seed, push)` simulates one member and pushes its
/// `(t, [radial location, radius, height])` samples; `progress` hears of
/// each finished member.
pub fn run_ensemble_with<F>(
    opts: &EnsembleOptions,
    n: usize,
    seed: u64,
    times: &[f64],
    member: F,
    progress: Progress<'_>,
) -> Result<EnsembleSummary, SimError>
where
    F: Fn(usize, u64, &mut dyn FnMut(f64, [f64; 3])) -> Result<(), SimError> + Sync,
{
    use rayon::prelude::*;
    validate(n, times, opts)?;
    let done = AtomicUsize::new(0);
    // At most one accumulator per concurrently running member.
    let pool: Mutex<Vec<Accumulator<'_>>> = Mutex::new(Vec::new());
    (0..n).into_par_iter().for_each(|i| {
        let taken = pool.lock().unwrap_or_else(|e| e.into_inner()).pop();
        let mut acc = taken.unwrap_or_else(|| Accumulator::new(times, opts));
        acc.run_member(&member, i, member_seed(seed, i));
        pool.lock().unwrap_or_else(|e| e.into_inner()).push(acc);
        progress(done.fetch_add(1, Ordering::Relaxed) + 1, n);
    });
    let mut accs = pool.into_inner().unwrap_or_else(|e| e.into_inner());
    let mut total = accs.pop().unwrap_or_else(|| Accumulator::new(times, opts));
    for a in accs {
        total.merge(a);
    }
    if total.members == 0 {
        let (index, first) = match total.first_error {
            Some(f) => (f.index, f.error),
            None => (
                0,
                SimError::BadSample {
                    t_s: f64::NAN,
                    what: "no member ran",
                },
            ),
        };
        return Err(SimError::AllMembersFailed {
            n,
            index,
            first: Box::new(first),
        });
    }
    let mut quantiles = Vec::with_capacity(times.len());
    let (mut mean, mut min, mut max) = (Vec::new(), Vec::new(), Vec::new());
    for h in &total.hist {
        let mut q = [[0.0; 5]; 3];
        for (qq, hq) in q.iter_mut().zip(h) {
            for (v, p) in qq.iter_mut().zip(QUANTILE_LEVELS) {
                *v = hq.quantile(p);
            }
        }
        quantiles.push(q);
        mean.push([h[0].mean(), h[1].mean(), h[2].mean()]);
        min.push([h[0].min(), h[1].min(), h[2].min()]);
        max.push([h[0].max(), h[1].max(), h[2].max()]);
    }
    Ok(EnsembleSummary {
        times: times.to_vec(),
        quantiles,
        mean,
        min,
        max,
        landed: total.landed,
        members: total.members,
        failed: total.failed,
        first_error: total.first_error,
        resolution: [
            opts.ranges[0].bin_width(),
            opts.ranges[1].bin_width(),
            opts.ranges[2].bin_width(),
        ],
    })
}
