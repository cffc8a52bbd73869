//! The basins, launch predictions and posterior of a fit as text lines:
//! what `fit` prints on stderr and appends to its Markdown report, and the
//! lines the fitted vortex's provenance keeps (docs/design.md §15).
//!
//! Every figure of a basin is in-sample (it was fitted to the data); a
//! launch figure is a prediction (no data of that launch was used). Left
//! to callers: where the lines go.

use super::explore::{comparable, Basin};
use super::launch::LaunchPrediction;
use super::run::{FitGroup, FitReport};

/// One line per basin: evidence, mass, cost, in-sample error, parameters
/// ± standard error, starts, and notes.
pub fn basin_lines(report: &FitReport, g: &FitGroup) -> Vec<String> {
    let close = comparable(&g.basins);
    let mut out = vec![format!(
        "basins [{}]: {} distinct minima from {} starts (likelihood: {}); evidence by the Laplace approximation, prior included; figures in-sample",
        g.label,
        g.basins.len(),
        g.result.starts.len(),
        report.noise.describe()
    )];
    for (b, basin) in g.basins.iter().enumerate() {
        out.push(format!(
            "  {}",
            describe_basin(report, b, basin, close.contains(&b))
        ));
    }
    out
}

/// Estimates in a line: `name = value ± se, ...` (no std error said so).
pub fn describe_estimates(
    free: &[crate::fit::FreeParam],
    params: &[f64],
    std_errors: &[Option<f64>],
) -> String {
    free.iter()
        .zip(params)
        .zip(std_errors)
        .map(|((f, v), e)| {
            format!(
                "{} = {v:.4}{}",
                f.spec.name,
                e.map_or(" (no std error)".into(), |e| format!(" ± {e:.4}"))
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// One basin in a line.
fn describe_basin(report: &FitReport, b: usize, basin: &Basin, comparable: bool) -> String {
    let params = describe_estimates(&report.problem.free, &basin.params, &basin.std_errors);
    format!(
        "basin {}: log evidence {}{}, cost {:.2}, in-sample mean |% diff| {}, {} start(s){}; {}{}",
        b + 1,
        basin.log_evidence.map_or("-".into(), |z| format!("{z:.2}")),
        basin
            .mass
            .map_or(String::new(), |m| format!(" (mass {:.1} %)", 100.0 * m)),
        basin.cost,
        basin
            .in_sample_pct
            .map_or("-".into(), |x| format!("{x:.1} %")),
        basin.starts,
        if comparable {
            ", comparable to the best"
        } else {
            ""
        },
        params,
        if basin.notes.is_empty() {
            String::new()
        } else {
            format!(" [{}]", basin.notes.join("; "))
        }
    )
}

/// One line per (launch, basin) prediction and per posterior prediction,
/// then the disagreement warnings.
pub fn launch_lines(report: &FitReport, g: &FitGroup) -> Vec<String> {
    if report.launches.is_empty() {
        return Vec::new();
    }
    let mut out = vec![format!(
        "predicted launches [{}] (no data of these launches was used; bands 5-95 %):",
        g.label
    )];
    for (k, launch) in report.launches.iter().enumerate() {
        for p in g.launch_predictions.iter().filter(|p| p.launch == k) {
            out.push(format!(
                "  {}: basin {}: {}",
                launch.name,
                p.basin + 1,
                describe_prediction(p)
            ));
        }
        for p in g.posterior_launches.iter().filter(|p| p.launch == k) {
            out.push(format!(
                "  {}: posterior predictive: {}",
                launch.name,
                describe_prediction(p)
            ));
        }
    }
    out.extend(g.launch_warnings.iter().cloned());
    out
}

fn describe_prediction(p: &LaunchPrediction) -> String {
    let band = |q: Option<[f64; 3]>, scale: f64, unit: &str| {
        q.map_or(String::new(), |q| {
            format!(" [{:.3}..{:.3} {unit}]", q[0] * scale, q[2] * scale)
        })
    };
    format!(
        "lands at {}{}, radial location at landing {:.1} mm{} ({} draws)",
        p.landing_s
            .map_or("- (not within the time limit)".into(), |t| format!(
                "{t:.3} s"
            )),
        band(p.landing_s_band, 1.0, "s"),
        p.landing_r_m * 1e3,
        band(p.landing_r_band, 1e3, "mm"),
        p.draws
    )
}

/// The posterior's lines: sampler, diagnostics, verdict.
pub fn posterior_lines(report: &FitReport, g: &FitGroup) -> Vec<String> {
    let Some(post) = &g.posterior else {
        return Vec::new();
    };
    let d = &post.diagnostics;
    let names: Vec<&str> = report
        .problem
        .free
        .iter()
        .map(|f| f.spec.name.as_str())
        .collect();
    let per = |v: &[f64], digits: usize| -> String {
        names
            .iter()
            .zip(v)
            .map(|(n, x)| format!("{n} {x:.digits$}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut out = vec![
        format!("posterior [{}]: {}", g.label, post.describe()),
        format!("  autocorrelation time (steps): {}", per(&d.tau, 1)),
        format!("  effective sample size: {}", per(&d.ess, 0)),
        format!("  split R-hat: {}", per(&d.rhat, 3)),
        format!(
            "  acceptance {:.3}, {} steps kept after burn-in",
            d.acceptance, d.kept_steps
        ),
    ];
    if d.converged {
        out.push("  converged: every diagnostic passes".into());
    } else {
        out.push(
            "  NOT converged (the draws are kept but must not be trusted as a posterior):".into(),
        );
        out.extend(d.reasons.iter().map(|r| format!("    {r}")));
    }
    out
}
