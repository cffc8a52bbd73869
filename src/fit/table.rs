//! The residual table of a fit's report: one [`TableRow`] per compared
//! quantity of every item (fitted items, then the held-back predicted ones),
//! with the measured value, the predictions at the starting values and at
//! the estimate, and the leave-one-out prediction when there is one; and
//! [`mean_abs_percent`], the mean |% difference| the report and the fitted
//! vortex's provenance quote.
//!
//! Flights give a radial location per frame (the study's Tables 4.1-4.2)
//! plus final time and velocity; hanging rows a radius (Tables 3.2-3.3).
//! No thesis equation. Left to callers: rendering the rows
//! ([`super::write`]).

use super::cross::HeldOut;
use super::problem::{Item, ItemEval, ObsKind};
use super::run::{FitGroup, FitReport};
use crate::stats::percent_difference;

/// One table row: an observation of interest with its values.
#[derive(Debug, Clone, PartialEq)]
pub struct TableRow {
    /// Group label.
    pub group: String,
    /// Item name.
    pub item: String,
    /// "fitted" (in the fit), "predicted" (held back).
    pub role: &'static str,
    /// What is compared.
    pub quantity: &'static str,
    /// Frame time, s.
    pub time_s: Option<f64>,
    /// Hanging rows: swirl ratio.
    pub swirl_ratio: Option<f64>,
    /// Measured.
    pub measured: f64,
    /// With the starting values.
    pub default: f64,
    /// With the estimate.
    pub fitted: f64,
    /// Leave-one-out prediction.
    pub loo: Option<f64>,
}

/// `(time, measured, predicted)` of the comparable quantities of an eval:
/// radial locations per frame, final time and speed, hanging radius.
fn quantities(e: &ItemEval) -> Vec<(&'static str, Option<f64>, f64, f64)> {
    let mut v: Vec<_> = e
        .radial
        .iter()
        .map(|&(t, m, p)| ("radial_location_m", Some(t), m, p))
        .collect();
    for o in &e.obs {
        let q = match o.kind {
            ObsKind::FinalTime => "final_time_s",
            ObsKind::FinalVelocity => "final_velocity_mps",
            ObsKind::HangRadius => "hang_radius_m",
            _ => continue,
        };
        v.push((q, None, o.measured, o.predicted));
    }
    v
}

fn rows_of(
    group: &FitGroup,
    item: &Item,
    role: &'static str,
    before: &ItemEval,
    after: &ItemEval,
    loo: Option<&ItemEval>,
) -> Vec<TableRow> {
    let b = quantities(before);
    let a = quantities(after);
    let l = loo.map(quantities);
    let swirl = match item {
        Item::Hang(h) => Some(h.row.swirl_ratio),
        Item::Flight(_) => None,
    };
    b.iter()
        .zip(&a)
        .enumerate()
        .map(|(k, (b, a))| TableRow {
            group: group.label.clone(),
            item: item.name().to_string(),
            role,
            quantity: a.0,
            time_s: a.1,
            swirl_ratio: swirl,
            measured: a.2,
            default: b.3,
            fitted: a.3,
            loo: l.as_ref().and_then(|l| l.get(k)).map(|x| x.3),
        })
        .collect()
}

/// Every table row of `report`, fitted items first, then predicted ones.
pub fn table_rows(report: &FitReport) -> Vec<TableRow> {
    let mut out = Vec::new();
    for g in &report.groups {
        for (k, &i) in g.items.iter().enumerate() {
            let loo = g
                .held_out
                .as_ref()
                .and_then(|h| h.iter().find(|h| h.item == i))
                .and_then(|h: &HeldOut| h.eval.as_ref());
            out.extend(rows_of(
                g,
                &report.problem.items[i],
                "fitted",
                &g.before[k],
                &g.after[k],
                loo,
            ));
        }
    }
    for g in &report.groups {
        for (k, b, a) in &g.predictions {
            out.extend(rows_of(g, &report.predicted[*k], "predicted", b, a, None));
        }
    }
    out
}

/// Mean |% difference| of `pick(row)` against each row's measured value,
/// over the rows where it is given and finite.
pub fn mean_abs_percent(
    rows: &[&TableRow],
    pick: impl Fn(&TableRow) -> Option<f64>,
) -> Option<f64> {
    let v: Vec<f64> = rows
        .iter()
        .filter_map(|r| pick(r).map(|x| percent_difference(x, r.measured).abs()))
        .filter(|x| x.is_finite())
        .collect();
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

/// Mean |% difference| of the radial location over the frames of items
/// `subset`'s flights under parameters `p` (None without flights): the
/// figure each basin quotes (in-sample when `subset` was fitted).
pub fn mean_abs_percent_of(
    problem: &super::problem::Problem,
    subset: &[usize],
    p: &[f64],
) -> Option<f64> {
    let v: Vec<f64> = subset
        .iter()
        .flat_map(|&i| problem.eval_item(i, p).radial)
        .map(|(_, measured, predicted)| percent_difference(predicted, measured).abs())
        .filter(|x| x.is_finite())
        .collect();
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}
