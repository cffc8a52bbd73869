//! An ensemble's per-time quantile bands as CSV, the one writer of
//! `simulate --ensemble/--predictive` and the report's `band.csv`:
//! `time_s,members,members_landed`, then the 5/25/50/75/95 % quantiles of
//! radial location, radius and height (`radial_location_p05_m`, ...), 6
//! decimals, an empty cell where a quantile is not finite.
//!
//! No thesis equation; the quantiles are [`super::EnsembleSummary`]'s.

use super::EnsembleSummary;
use std::fmt::Write as _;

/// The quantities of a band row, in column order.
const QUANTITIES: [&str; 3] = ["radial_location", "radius", "height"];
/// The quantiles of a band row, in column order.
const QUANTILES: [&str; 5] = ["p05", "p25", "p50", "p75", "p95"];
/// Decimals of every value.
const DECIMALS: usize = 6;

/// Which rows a band CSV holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BandRows {
    /// Every time of the summary.
    All,
    /// Up to the first time every member is on the floor.
    UntilAllLanded,
}

/// The band CSV of `summary`, its times shifted by `t0_s` (the experiment's
/// clock for a comparison; 0 for a flight from rest).
pub fn band_csv(summary: &EnsembleSummary, t0_s: f64, rows: BandRows) -> String {
    let mut t = String::from("time_s,members,members_landed");
    for q in QUANTITIES {
        for p in QUANTILES {
            let _ = write!(t, ",{q}_{p}_m");
        }
    }
    t.push('\n');
    for (k, time) in summary.times.iter().enumerate() {
        let Some(q) = summary.quantiles.get(k) else {
            break;
        };
        let landed = summary.landed.get(k).copied().unwrap_or(0);
        let _ = write!(t, "{:.6},{},{landed}", time + t0_s, summary.members);
        for v in q.iter().flatten() {
            if v.is_finite() {
                let _ = write!(t, ",{v:.DECIMALS$}");
            } else {
                t.push(',');
            }
        }
        t.push('\n');
        if rows == BandRows::UntilAllLanded && landed == summary.members {
            break; // every member is on the floor from here on
        }
    }
    t
}
