//! The comparison as Markdown, CSV (with `csv::Writer` and serde rows, see
//! [`crate::io::csv_write`]) and JSON. No thesis equation: the figures are
//! computed by [`super::run`]; this only lays them out.

use super::run::CompareRun;
use super::{Comparison, AGREEMENT_SIGMAS};
use crate::io::csv_write::{write_rows, Fixed};
use serde::Serialize;
use std::fmt::Write as _;

/// A value with `digits` decimals, or `-` (none, or not finite): the one
/// cell form of the comparison's Markdown and HTML tables.
pub(crate) fn opt(v: Option<f64>, digits: usize) -> String {
    match v {
        Some(v) if v.is_finite() => format!("{v:.digits$}"),
        _ => "-".into(),
    }
}

/// A signed percentage with one decimal, or `-`.
pub(crate) fn opt_pct(v: Option<f64>) -> String {
    match v {
        Some(v) if v.is_finite() => format!("{v:+.1}"),
        _ => "-".into(),
    }
}

/// Fewest decimals of a value shown with its uncertainty (a millimetre).
pub const SIGMA_MIN_DECIMALS: i32 = 3;
/// Most decimals of a value shown with its uncertainty (a micrometre).
pub const SIGMA_MAX_DECIMALS: i32 = 6;

/// `value ± sigma`, both to the decimal of the sigma's second significant
/// digit (within [`SIGMA_MIN_DECIMALS`]..=[`SIGMA_MAX_DECIMALS`]); the bare
/// value with the minimum decimals when there is no sigma.
pub fn format_with_sigma(value: f64, sigma: Option<f64>) -> String {
    let Some(s) = sigma.filter(|s| s.is_finite()) else {
        return format!("{value:.0$}", SIGMA_MIN_DECIMALS as usize);
    };
    let lead = if s > 0.0 { s.log10().floor() as i32 } else { 0 };
    let d = (1 - lead).clamp(SIGMA_MIN_DECIMALS, SIGMA_MAX_DECIMALS) as usize;
    format!("{value:.d$} ± {s:.d$}")
}

/// A row's agreement mark: `yes`, `no`, or `-` without a sigma.
pub fn agreement_mark(within: Option<bool>) -> &'static str {
    match within {
        Some(true) => "yes",
        Some(false) => "no",
        None => "-",
    }
}

/// The summary sentence of the sigma test, when any row has a sigma.
pub fn describe_agreement(c: &Comparison) -> Option<String> {
    c.sigma_agreement.map(|a| {
        format!(
            "The simulation lies within {AGREEMENT_SIGMAS}σ of the measurement at {} of the {} rows with a measurement uncertainty.",
            a.within, a.rows
        )
    })
}

/// What σ is and what the within-2σ test leaves out.
pub const SIGMA_NOTE: &str = "σ: the measurement's standard uncertainty, propagated from the pixel sigma by `track` (first order); the within-2σ test uses the measurement's uncertainty only, not any uncertainty of the model or its inputs.";

/// The thesis-style table with final rows, summary and models.
pub fn markdown(run: &CompareRun) -> String {
    let c = &run.comparison;
    let thesis = c.rows.iter().any(|r| r.thesis_m.is_some());
    let band = c.rows.iter().any(|r| r.band_m.is_some());
    let sigma = c.sigma_agreement.is_some();
    let mut s = format!("## {}\n\n", run.name);
    for l in run.headlines() {
        let _ = writeln!(s, "{l}.\n");
    }
    let predictive = c.rows.iter().any(|r| r.predictive_m.is_some());
    let _ = write!(
        s,
        "| time (s) | {} |",
        if sigma {
            "experimental ± 1σ (m)"
        } else {
            "experimental (m)"
        }
    );
    if thesis {
        s.push_str(" thesis numerical (m) | thesis % diff |");
    }
    let _ = write!(s, " {} | % diff |", numerical_heading(c));
    if sigma {
        let _ = write!(s, " within {AGREEMENT_SIGMAS}σ |");
    }
    if band {
        s.push_str(" 5-95 % band (m) |");
    }
    if predictive {
        s.push_str(" posterior predictive 5-95 % (m) |");
    }
    s.push('\n');
    let cols = 4
        + if thesis { 2 } else { 0 }
        + usize::from(band)
        + usize::from(sigma)
        + usize::from(predictive);
    s.push_str(&"|---".repeat(cols));
    s.push_str("|\n");
    for r in &c.rows {
        let _ = write!(
            s,
            "| {:.3} | {} |",
            r.time_s,
            format_with_sigma(r.experimental_m, r.sigma_m)
        );
        if thesis {
            let _ = write!(
                s,
                " {} | {} |",
                opt(r.thesis_m, 3),
                opt(r.thesis_percent, 1)
            );
        }
        let mark = if r.simulated_landed { " (landed)" } else { "" };
        let _ = write!(s, " {:.3}{mark} | {:+.1} |", r.numerical_m, r.percent);
        if sigma {
            let _ = write!(s, " {} |", agreement_mark(r.within_sigmas));
        }
        if band {
            match r.band_m {
                Some(b) => {
                    let _ = write!(s, " {:.3} - {:.3} |", b[0], b[4]);
                }
                None => s.push_str(" - |"),
            }
        }
        if predictive {
            match r.predictive_m {
                Some(b) => {
                    let _ = write!(s, " {:.3} - {:.3} |", b[0], b[4]);
                }
                None => s.push_str(" - |"),
            }
        }
        s.push('\n');
    }
    let f = &c.final_time;
    let _ = writeln!(
        s,
        "\n| final | experimental | debristrack | % diff |\n|---|---|---|---|\n| {} | {:.3} | {:.3} | {:+.1} |",
        final_label("time (s)", f),
        f.experimental,
        f.numerical,
        f.percent
    );
    if let Some(v) = &c.final_velocity {
        let _ = writeln!(
            s,
            "| {} | {:.3} | {:.3} | {:+.1} |",
            velocity_label("velocity (m/s)", v),
            v.experimental,
            v.numerical,
            v.percent
        );
    }
    let _ = writeln!(
        s,
        "\nMean |% diff| {:.1} % (max {:.1} %), RMS error {:.4} m over {} rows{}.",
        c.mean_abs_percent,
        c.max_abs_percent,
        c.rms_m,
        c.rows.len(),
        c.thesis_mean_abs_percent.map_or(String::new(), |t| format!(
            "; the study's own mean |% diff| over the same rows {t:.1} %"
        ))
    );
    if c.rows_after_landing > 0 {
        let _ = writeln!(
            s,
            "{} row(s) marked (landed) come after the simulated landing: the simulation is held at its impact point there.",
            c.rows_after_landing
        );
    }
    if c.rows_beyond_simulation > 0 {
        let _ = writeln!(
            s,
            "{} experimental point(s) come after the simulation's time limit and are not compared.",
            c.rows_beyond_simulation
        );
    }
    if let Some(cov) = c.band_coverage {
        let _ = writeln!(
            s,
            "{:.0} % of the experimental points lie inside the ensemble's 5-95 % band.",
            cov * 100.0
        );
    }
    if let Some(p) = describe_predictive_coverage(run) {
        let _ = writeln!(s, "{p}");
    }
    if let Some(a) = describe_agreement(c) {
        let _ = writeln!(s, "{a}");
    }
    let _ = write!(
        s,
        "\n% diff = 100 (numerical - experimental) / experimental. {FINALS_NOTE}"
    );
    if sigma {
        let _ = write!(s, " {SIGMA_NOTE}");
    }
    s.push_str("\n\nInputs:\n");
    for l in &run.inputs {
        let _ = writeln!(s, "- {l}");
    }
    s.push_str("\nModels:\n");
    for l in &run.models {
        let _ = writeln!(s, "- {l}");
    }
    s
}

/// One comparison row as written to CSV. The thesis, band and sigma columns are
/// left out (outer `None`) when no row has them, and empty (inner `None`)
/// on a row without them.
#[derive(Serialize)]
struct CompareCsvRow {
    time_s: Fixed<6>,
    experimental_radial_location_m: Fixed<6>,
    numerical_radial_location_m: Fixed<6>,
    percent_difference: Fixed<4>,
    simulated_landed: u8,
    #[serde(skip_serializing_if = "Option::is_none")]
    thesis_numerical_radial_location_m: Option<Option<Fixed<6>>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    thesis_percent_difference: Option<Option<Fixed<4>>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    band_m: Option<[Option<Fixed<6>>; 5]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    experimental_sigma_radial_location_m: Option<Option<Fixed<7>>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    within_2_sigma: Option<Option<u8>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    predictive_m: Option<[Option<Fixed<6>>; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    inside_predictive_5_95: Option<Option<u8>>,
}

/// One CSV row per experimental time.
pub fn csv(run: &CompareRun) -> String {
    let c = &run.comparison;
    let thesis = c.rows.iter().any(|r| r.thesis_m.is_some());
    let band = c.rows.iter().any(|r| r.band_m.is_some());
    let mut columns = vec![
        "time_s",
        "experimental_radial_location_m",
        "numerical_radial_location_m",
        "percent_difference",
        "simulated_landed",
    ];
    if thesis {
        columns.extend([
            "thesis_numerical_radial_location_m",
            "thesis_percent_difference",
        ]);
    }
    if band {
        columns.extend([
            "band_p05_m",
            "band_p25_m",
            "band_p50_m",
            "band_p75_m",
            "band_p95_m",
        ]);
    }
    let sigma = c.sigma_agreement.is_some();
    if sigma {
        columns.extend(["experimental_sigma_radial_location_m", "within_2_sigma"]);
    }
    let predictive = c.rows.iter().any(|r| r.predictive_m.is_some());
    if predictive {
        columns.extend([
            "predictive_5_m",
            "predictive_50_m",
            "predictive_95_m",
            "inside_predictive_5_95",
        ]);
    }
    let rows = c.rows.iter().map(|r| CompareCsvRow {
        time_s: Fixed(r.time_s),
        experimental_radial_location_m: Fixed(r.experimental_m),
        numerical_radial_location_m: Fixed(r.numerical_m),
        percent_difference: Fixed(r.percent),
        simulated_landed: u8::from(r.simulated_landed),
        thesis_numerical_radial_location_m: thesis.then(|| r.thesis_m.map(Fixed)),
        thesis_percent_difference: thesis.then(|| r.thesis_percent.map(Fixed)),
        band_m: band.then(|| r.band_m.map_or([None; 5], |b| b.map(|v| Some(Fixed(v))))),
        experimental_sigma_radial_location_m: sigma.then(|| r.sigma_m.map(Fixed)),
        within_2_sigma: sigma.then(|| r.within_sigmas.map(u8::from)),
        predictive_m: predictive.then(|| {
            r.predictive_m
                .map_or([None; 3], |b| [b[0], b[2], b[4]].map(|v| Some(Fixed(v))))
        }),
        inside_predictive_5_95: predictive.then(|| {
            r.predictive_m
                .map(|b| u8::from(r.experimental_m >= b[0] && r.experimental_m <= b[4]))
        }),
    });
    let mut out = Vec::new();
    // Writing to memory cannot fail, and every field is ASCII.
    let _ = write_rows(&mut out, &columns, rows);
    String::from_utf8(out).unwrap_or_default()
}

/// Everything as JSON.
pub fn json(run: &CompareRun) -> String {
    let c = &run.comparison;
    let rows: Vec<serde_json::Value> = c
        .rows
        .iter()
        .map(|r| {
            serde_json::json!({
                "time_s": r.time_s,
                "experimental_radial_location_m": r.experimental_m,
                "numerical_radial_location_m": r.numerical_m,
                "percent_difference": r.percent,
                "thesis_numerical_radial_location_m": r.thesis_m,
                "thesis_percent_difference": r.thesis_percent,
                "band_m": r.band_m,
                "experimental_sigma_radial_location_m": r.sigma_m,
                "within_2_sigma": r.within_sigmas,
                "predictive_m": r.predictive_m,
                "simulated_landed": r.simulated_landed,
            })
        })
        .collect();
    let fig = |f: &super::FinalFigure| serde_json::json!({"experimental": f.experimental, "numerical": f.numerical, "percent_difference": f.percent, "experimental_measured": f.measured});
    let v = serde_json::json!({
        "name": run.name,
        "rows": rows,
        "final_time_s": fig(&c.final_time),
        "final_velocity_mps": c.final_velocity.as_ref().map(fig),
        "mean_abs_percent_difference": c.mean_abs_percent,
        "max_abs_percent_difference": c.max_abs_percent,
        "rms_error_m": c.rms_m,
        "thesis_mean_abs_percent_difference": c.thesis_mean_abs_percent,
        "band_coverage": c.band_coverage,
        "predictive_coverage": c.predictive_coverage,
        "predictive_draws": run.predictive.as_ref().map(|p| p.draws),
        "predictive_converged": run.predictive.as_ref().map(|p| p.converged),
        "numerical_is_predictive_median": c.numerical_is_predictive_median,
        "fit_role": run.fit_role.map(|r| r.label()),
        "headlines": run.headlines(),
        "rows_with_sigma": c.sigma_agreement.map(|a| a.rows),
        "rows_within_2_sigma": c.sigma_agreement.map(|a| a.within),
        "sigma_note": c.sigma_agreement.map(|_| SIGMA_NOTE),
        "rows_after_landing": c.rows_after_landing,
        "rows_beyond_simulation": c.rows_beyond_simulation,
        "inputs": run.inputs,
        "models": run.models,
    });
    serde_json::to_string_pretty(&v).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}")) + "\n"
}

/// The final velocity's row label: a measured landing speed is set beside
/// the simulated impact speed; a speed read off the last two frames beside
/// the simulated speed over the same two frame times.
pub fn velocity_label(what: &str, f: &super::FinalFigure) -> String {
    if f.measured {
        format!("{what}, measured (simulated: impact speed)")
    } else {
        format!("{what}, from the last two frames (simulated: over the same two frame times)")
    }
}

/// What the final rows compare, for notes.
pub const FINALS_NOTE: &str = "Final time: experiment's last observed frame (or the measured landing); simulation's ground impact (or time limit). Final velocity from the frames: the distance between the positions at the last two frame times over their time difference, for the experiment and the simulation alike; a measured landing speed is set beside the simulated impact speed.";

/// The share of experimental points inside the posterior predictive band,
/// as a sentence.
pub fn describe_predictive_coverage(run: &CompareRun) -> Option<String> {
    let (cov, p) = (
        run.comparison.predictive_coverage?,
        run.predictive.as_ref()?,
    );
    Some(format!(
        "{:.0} % of the experimental points lie inside the posterior predictive 5-95 % band ({} draws).",
        cov * 100.0,
        p.draws
    ))
}

/// The numerical column's heading: the simulation, or the posterior
/// predictive median.
pub fn numerical_heading(c: &Comparison) -> &'static str {
    if c.numerical_is_predictive_median {
        "debristrack predictive median (m)"
    } else {
        "debristrack (m)"
    }
}

/// A final figure's row label, saying whether the experimental value was
/// measured or read off the frames.
pub fn final_label(what: &str, f: &super::FinalFigure) -> String {
    if f.measured {
        format!("{what}, measured")
    } else {
        format!("{what}, from the frames")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_with_sigmas_share_the_sigmas_second_digit() {
        assert_eq!(
            format_with_sigma(0.473194, Some(0.0004565)),
            "0.47319 ± 0.00046"
        );
        assert_eq!(format_with_sigma(0.8124, Some(0.0021)), "0.8124 ± 0.0021");
        // Never coarser than a millimetre, never finer than a micrometre.
        assert_eq!(format_with_sigma(0.8124, Some(0.05)), "0.812 ± 0.050");
        assert_eq!(format_with_sigma(0.8124, Some(0.0)), "0.812 ± 0.000");
        assert_eq!(format_with_sigma(0.8, Some(1e-9)), "0.800000 ± 0.000000");
        assert_eq!(format_with_sigma(0.8124, None), "0.812");
        assert_eq!(format_with_sigma(0.8124, Some(f64::NAN)), "0.812");
        assert_eq!(agreement_mark(Some(true)), "yes");
        assert_eq!(agreement_mark(None), "-");
    }
}
