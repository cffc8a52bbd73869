//! A fit's report as Markdown, CSV and JSON: each parameter with its
//! standard error and bounds, the correlation matrix, the warnings, the
//! residual tables before and after the fit, and the leave-one-out and
//! held-back predictions beside the in-sample ones.
//!
//! The rows come from [`super::table`] (re-exported here); the CSV holds
//! one of its tables (flights or hanging rows). No thesis equation. Left to
//! callers: where the text goes.

use super::problem::Item;
use super::run::FitReport;
pub use super::table::{mean_abs_percent, table_rows, TableRow};
use crate::stats::percent_difference;
use serde::Serialize;
use std::fmt::Write as _;

/// `x` with four decimals, or "-" when it is not finite.
fn num(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.4}")
    } else {
        "-".into()
    }
}

/// `f(x)`, or "-" when there is no `x`.
fn opt(x: Option<f64>, f: impl Fn(f64) -> String) -> String {
    x.map_or("-".into(), f)
}

/// The report as Markdown. `header` lines (data, models, weights) come first.
pub fn markdown(report: &FitReport, header: &[String]) -> String {
    let mut s = String::from("# debristrack fit\n\n");
    for l in header {
        let _ = writeln!(s, "- {l}");
    }
    let rows = table_rows(report);
    for g in &report.groups {
        let r = &g.result;
        let _ = writeln!(s, "\n## Group: {} ({} items)\n", g.label, g.items.len());
        let _ = writeln!(
            s,
            "Cost (sum of squared weighted residuals) {:.4} at the starting values, {:.4} fitted; {} observations; residual scale {:.3} (1 = residuals as large as their sigmas); condition number {:.3e}.\n",
            r.initial_cost, r.cost, r.observations, r.residual_scale, r.condition
        );
        s.push_str("| parameter | start | estimate | std error | bounds | meaning |\n|---|---|---|---|---|---|\n");
        let start = report.problem.initial(&g.items);
        for (k, f) in report.problem.free.iter().enumerate() {
            let _ = writeln!(
                s,
                "| {} | {} | {:.5} | {} | {}..{} | {}{} |",
                f.spec.name,
                num(start[k]),
                r.params[k],
                opt(r.std_errors[k], |e| format!("{e:.5}")),
                f.min,
                f.max,
                f.spec.meaning,
                if f.spec.unit.is_empty() {
                    String::new()
                } else {
                    format!(" ({})", f.spec.unit)
                }
            );
        }
        if report.problem.free.len() > 1 {
            s.push_str("\nCorrelation:\n\n|  |");
            for f in &report.problem.free {
                let _ = write!(s, " {} |", f.spec.name);
            }
            s.push_str("\n|---|");
            s.push_str(&"---|".repeat(report.problem.free.len()));
            s.push('\n');
            for (i, f) in report.problem.free.iter().enumerate() {
                let _ = write!(s, "| {} |", f.spec.name);
                for c in &r.correlation[i] {
                    let _ = write!(
                        s,
                        " {} |",
                        if c.is_finite() {
                            format!("{c:.3}")
                        } else {
                            "-".into()
                        }
                    );
                }
                s.push('\n');
            }
        }
        if r.warnings.is_empty() {
            s.push_str("\nNo identifiability or bound warnings.\n");
        } else {
            s.push_str("\n**Warnings**\n\n");
            for w in &r.warnings {
                let _ = writeln!(s, "- {w}");
            }
        }
        let _ = writeln!(s, "\nStarts ({}):\n", r.starts.len());
        for (k, st) in r.starts.iter().enumerate() {
            let _ = writeln!(
                s,
                "- start {k}: cost {:.4} ({}), from [{}]",
                st.cost,
                st.termination,
                st.from
                    .iter()
                    .map(|x| format!("{x:.4}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
        let mine: Vec<&TableRow> = rows.iter().filter(|t| t.group == g.label).collect();
        summary_table(&mut s, &mine, report.cross_validated);
        s.push_str("\n| item | role | quantity | time_s | measured | starting values | % | fitted (in-sample) | % | leave-one-out | % |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
        for t in &mine {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {:.1} | {} | {:.1} | {} | {} |",
                t.item,
                t.role,
                t.quantity,
                opt(t.time_s, |x| format!("{x:.3}")),
                num(t.measured),
                num(t.default),
                percent_difference(t.default, t.measured),
                num(t.fitted),
                percent_difference(t.fitted, t.measured),
                opt(t.loo, num),
                opt(t.loo, |x| format!(
                    "{:.1}",
                    percent_difference(x, t.measured)
                ))
            );
        }
    }
    s.push_str("\nIn-sample figures come from the fit itself and are not a validation. Leave-one-out figures predict each item with a fit made without it; predicted rows were never fitted.\n");
    s
}

/// Per item and quantity: mean |% diff| with the starting values, fitted
/// and left out.
fn summary_table(s: &mut String, rows: &[&TableRow], loo: bool) {
    s.push_str(
        "\n| item | role | quantity | rows | mean abs % (start) | mean abs % (fitted, in-sample) |",
    );
    s.push_str(if loo {
        " mean abs % (leave-one-out) |\n|---|---|---|---|---|---|---|\n"
    } else {
        "\n|---|---|---|---|---|---|\n"
    });
    let mut keys: Vec<(String, &str, &str)> = Vec::new();
    for r in rows {
        let k = (r.item.clone(), r.role, r.quantity);
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    for (item, role, q) in keys {
        let sel: Vec<&TableRow> = rows
            .iter()
            .copied()
            .filter(|r| r.item == item && r.quantity == q && r.role == role)
            .collect();
        let _ = write!(
            s,
            "| {item} | {role} | {q} | {} | {} | {} |",
            sel.len(),
            opt(mean_abs_percent(&sel, |r| Some(r.default)), |x| format!(
                "{x:.1}"
            )),
            opt(mean_abs_percent(&sel, |r| Some(r.fitted)), |x| format!(
                "{x:.1}"
            ))
        );
        if loo {
            let _ = write!(
                s,
                " {} |",
                opt(mean_abs_percent(&sel, |r| r.loo), |x| format!("{x:.1}"))
            );
        }
        s.push('\n');
    }
}

#[derive(Serialize)]
struct FlightCsvRow<'a> {
    group: &'a str,
    experiment: &'a str,
    role: &'a str,
    quantity: &'a str,
    time_s: Option<f64>,
    measured: f64,
    default: f64,
    default_percent_difference: f64,
    fitted: f64,
    fitted_percent_difference: f64,
    loo: Option<f64>,
    loo_percent_difference: Option<f64>,
}

#[derive(Serialize)]
struct HangCsvRow<'a> {
    group: &'a str,
    row: &'a str,
    role: &'a str,
    diameter_mm: f64,
    length_mm: Option<f64>,
    mass_g: f64,
    swirl_ratio: f64,
    v_theta_max_mps: f64,
    measured_r_mm: f64,
    default_r_mm: f64,
    default_percent_difference: f64,
    fitted_r_mm: f64,
    fitted_percent_difference: f64,
    loo_r_mm: Option<f64>,
    loo_percent_difference: Option<f64>,
}

/// The residual table as CSV: the hanging layout when the data are hanging
/// rows, else the flights layout. `Err` names why when they are both.
pub fn csv(report: &FitReport) -> Result<String, String> {
    let rows = table_rows(report);
    let hang = rows.iter().any(|r| r.quantity == "hang_radius_m");
    let flights = rows.iter().any(|r| r.quantity != "hang_radius_m");
    if hang && flights {
        return Err("--format csv holds one table: fit flights and hanging tables in separate runs, or use --format json or md".into());
    }
    let mut w = csv::Writer::from_writer(Vec::new());
    let all: Vec<&Item> = report
        .problem
        .items
        .iter()
        .chain(&report.predicted)
        .collect();
    let mut res = Ok(());
    for r in &rows {
        let out = if hang {
            let Some(Item::Hang(h)) = all.iter().find(|i| i.name() == r.item) else {
                continue;
            };
            let mm = |x: f64| x * 1e3;
            w.serialize(HangCsvRow {
                group: &r.group,
                row: &r.item,
                role: r.role,
                diameter_mm: mm(h.row.diameter_m),
                length_mm: h.row.length_m.map(mm),
                mass_g: h.row.mass_kg * 1e3,
                swirl_ratio: h.row.swirl_ratio,
                v_theta_max_mps: h.row.v_theta_max_mps,
                measured_r_mm: mm(r.measured),
                default_r_mm: mm(r.default),
                default_percent_difference: percent_difference(r.default, r.measured),
                fitted_r_mm: mm(r.fitted),
                fitted_percent_difference: percent_difference(r.fitted, r.measured),
                loo_r_mm: r.loo.map(mm),
                loo_percent_difference: r.loo.map(|x| percent_difference(x, r.measured)),
            })
        } else {
            w.serialize(FlightCsvRow {
                group: &r.group,
                experiment: &r.item,
                role: r.role,
                quantity: r.quantity,
                time_s: r.time_s,
                measured: r.measured,
                default: r.default,
                default_percent_difference: percent_difference(r.default, r.measured),
                fitted: r.fitted,
                fitted_percent_difference: percent_difference(r.fitted, r.measured),
                loo: r.loo,
                loo_percent_difference: r.loo.map(|x| percent_difference(x, r.measured)),
            })
        };
        if let Err(e) = out {
            res = Err(e.to_string());
            break;
        }
    }
    res?;
    let bytes = w.into_inner().map_err(|e| e.to_string())?;
    String::from_utf8(bytes).map_err(|e| e.to_string())
}

/// The report as JSON.
pub fn json(report: &FitReport, header: &[String]) -> String {
    let p = &report.problem;
    let groups: Vec<serde_json::Value> = report
        .groups
        .iter()
        .map(|g| {
            let r = &g.result;
            let params: Vec<serde_json::Value> = p
                .free
                .iter()
                .enumerate()
                .map(|(k, f)| {
                    serde_json::json!({
                        "name": f.spec.name, "unit": f.spec.unit, "meaning": f.spec.meaning,
                        "start": p.initial(&g.items)[k], "estimate": r.params[k],
                        "std_error": r.std_errors[k], "min": f.min, "max": f.max,
                    })
                })
                .collect();
            let corr: Vec<Vec<Option<f64>>> = r
                .correlation
                .iter()
                .map(|row| row.iter().map(|c| c.is_finite().then_some(*c)).collect())
                .collect();
            serde_json::json!({
                "group": g.label, "swirl_ratio": g.swirl, "items": g.items.len(),
                "parameters": params, "correlation": corr, "warnings": r.warnings,
                "initial_cost": r.initial_cost, "cost": r.cost, "observations": r.observations,
                "residual_scale": r.residual_scale, "condition_number": r.condition.is_finite().then_some(r.condition),
                "starts": r.starts.iter().map(|s| serde_json::json!({"from": s.from, "to": s.to, "cost": s.cost, "termination": s.termination})).collect::<Vec<_>>(),
            })
        })
        .collect();
    let rows: Vec<serde_json::Value> = table_rows(report)
        .iter()
        .map(|t| {
            serde_json::json!({
                "group": t.group, "item": t.item, "role": t.role, "quantity": t.quantity,
                "time_s": t.time_s, "swirl_ratio": t.swirl_ratio, "measured": t.measured,
                "default": finite(t.default), "fitted": finite(t.fitted), "loo": t.loo.and_then(finite),
            })
        })
        .collect();
    let v = serde_json::json!({
        "header": header,
        "weights": {
            "sigma_position_m": p.weights.position_m, "sigma_final_time_s": p.weights.final_time_s,
            "sigma_final_velocity_mps": p.weights.final_velocity_mps, "sigma_hang_radius_m": p.weights.hang_radius_m,
        },
        "cross_validated": report.cross_validated,
        "groups": groups,
        "rows": rows,
    });
    serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"
}

/// `x` when finite (JSON has no NaN or infinity).
fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}
