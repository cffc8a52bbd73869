//! Writing a fitted vortex file: the starting file's text with the fitted
//! values put in (top-level `core_radius_m` / `v_theta_max_mps`, and a new
//! `[parameters]` table replacing any old one) and a `[provenance]` table
//! naming the data, the objective, the free parameters with their standard
//! errors, the cross-validated figures and the tool version. The result is
//! read back and each fitted value checked, so a file the line editor
//! cannot handle is refused, never written wrong.
//!
//! Left to callers: where the file goes ([`crate::io::Output`]).

use super::problem::{FreeParam, Problem};
use super::FitError;
use crate::wind::params::UpdraftMode;
use crate::wind::{ParamSlot, VortexConfig};
use std::fmt::Write as _;
use std::path::Path;

/// What the provenance table records.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Provenance {
    /// The data files, one per entry.
    pub data: Vec<String>,
    /// The objective, one line.
    pub objective: String,
    /// Cross-validated figures, one line each.
    pub cross_validation: Vec<String>,
    /// In-sample figures, one line each.
    pub in_sample: Vec<String>,
    /// Warnings of the fit.
    pub warnings: Vec<String>,
    /// Further provenance lists (starts, basins, priors, sampler, the
    /// fitted files' blake3 hashes), key and lines.
    pub extra: Vec<(String, Vec<String>)>,
    /// The posterior to write as `[posterior]`, if sampled.
    pub posterior: Option<PosteriorOut>,
}

/// The `[posterior]` table to write: parameter names, draws, whether the
/// sampler called its chain converged, the sampler, notes.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PosteriorOut {
    /// Parameter names.
    pub parameters: Vec<String>,
    /// Draws.
    pub draws: Vec<Vec<f64>>,
    /// Converged.
    pub converged: bool,
    /// The sampler, one line.
    pub sampler: String,
    /// Diagnostics and basins, one line each.
    pub notes: Vec<String>,
}

fn toml_str(s: &str) -> String {
    toml::Value::String(s.to_string()).to_string()
}

fn toml_list(v: &[String]) -> String {
    format!(
        "[{}]",
        v.iter().map(|s| toml_str(s)).collect::<Vec<_>>().join(", ")
    )
}

/// The text of `base` (read from `base_text`, named `path` in errors) with
/// `params` set for `problem.free`, and `prov`.
pub fn fitted_vortex_text(
    path: &Path,
    base_text: &str,
    base: &VortexConfig,
    problem: &Problem,
    params: &[f64],
    std_errors: &[Option<f64>],
    prov: &Provenance,
) -> Result<String, FitError> {
    let fitted = problem.vortex_at(base, params);
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# Fitted by debristrack {} `fit` from {}: the free parameters below were\n# estimated from the data named in [provenance]; everything else is {}.\n# In-sample figures are not a validation; the cross-validated ones are.\n",
        env!("CARGO_PKG_VERSION"),
        path.display(),
        path.display()
    );
    let mut skipping = false;
    let mut in_top = true;
    for line in base_text.lines() {
        let t = line.trim_start();
        if t.starts_with('[') {
            in_top = false;
            let name = t
                .trim_start_matches('[')
                .split(']')
                .next()
                .unwrap_or("")
                .trim();
            let table = name.split('.').next().unwrap_or("").trim();
            skipping = matches!(table, "parameters" | "provenance" | "priors" | "posterior");
            if skipping {
                continue;
            }
        }
        if skipping {
            continue;
        }
        if in_top {
            let key = t.split('=').next().unwrap_or("").trim();
            let slot = match key {
                "core_radius_m" => Some(ParamSlot::CoreRadius),
                "v_theta_max_mps" => Some(ParamSlot::VThetaMax),
                _ => None,
            };
            if let Some(slot) = slot {
                if problem.free.iter().any(|f| f.spec.slot == slot) {
                    let _ = writeln!(
                        out,
                        "{key} = {}    # fitted (was: {})",
                        fitted.param(slot),
                        t
                    );
                    continue;
                }
            }
        }
        out.push_str(line);
        out.push('\n');
    }
    write_parameters(&mut out, &fitted, problem, params, std_errors);
    write_priors(&mut out, problem);
    if let Some(post) = &prov.posterior {
        write_posterior(&mut out, post);
    }
    write_provenance(&mut out, problem, prov);
    check_read_back(path, &out, &fitted, &problem.free)?;
    Ok(out)
}

/// `[priors]`: the constraints and the prior of every free parameter, as
/// the fit used them (narrowed by `--bound`).
fn write_priors(out: &mut String, problem: &Problem) {
    out.push_str(
        "\n[priors]                    # the priors the fit used (debristrack::wind::priors)\n",
    );
    if let Some(c) = &problem.constraints {
        let _ = writeln!(out, "flux_limit = {}", c.flux_limit);
        let _ = writeln!(out, "continuity = {}", c.continuity);
    }
    for f in &problem.free {
        let shape = match f.prior.shape {
            crate::wind::PriorShape::Uniform { .. } => format!("uniform = [{}, {}]", f.min, f.max),
            crate::wind::PriorShape::Normal { mean, sd } => format!("normal = [{mean}, {sd}]"),
        };
        let (lo, hi) = f.prior.support();
        let source = if (f.min, f.max) == (lo, hi) {
            f.prior.source.clone()
        } else {
            format!(
                "{}; narrowed by --bound to {}..{}",
                f.prior.source, f.min, f.max
            )
        };
        let _ = writeln!(
            out,
            "{} = {{ {shape}, source = {} }}",
            f.spec.name,
            toml_str(&source)
        );
    }
}

/// `[posterior]`: the draws, one per line.
fn write_posterior(out: &mut String, post: &PosteriorOut) {
    out.push_str("\n[posterior]                 # posterior draws of the free parameters (debristrack::wind::posterior)\n");
    let _ = writeln!(out, "parameters = {}", toml_list(&post.parameters));
    let _ = writeln!(out, "converged = {}", post.converged);
    let _ = writeln!(out, "sampler = {}", toml_str(&post.sampler));
    let _ = writeln!(out, "notes = {}", toml_list(&post.notes));
    out.push_str("draws = [\n");
    for d in &post.draws {
        let v: Vec<String> = d.iter().map(|x| format!("{x}")).collect();
        let _ = writeln!(out, "  [{}],", v.join(", "));
    }
    out.push_str("]\n");
}

fn write_parameters(
    out: &mut String,
    v: &VortexConfig,
    problem: &Problem,
    params: &[f64],
    se: &[Option<f64>],
) {
    let p = &v.parameters;
    let note = |slot: ParamSlot| -> String {
        problem
            .free
            .iter()
            .position(|f| f.spec.slot == slot)
            .map_or(String::new(), |k| {
                format!(
                    "    # fitted {:.5}{}",
                    params[k],
                    se[k].map_or(" (no standard error)".into(), |e| format!(" +- {e:.5}"))
                )
            })
    };
    out.push_str("\n[parameters]                # the unmeasured parts of the wind (debristrack::wind::params)\n");
    if v.station_count() > 0 {
        let _ = writeln!(
            out,
            "decay_exponent = {}{}",
            p.decay_exponent,
            note(ParamSlot::DecayExponent)
        );
        let scales: Vec<String> = (0..v.station_count())
            .map(|j| format!("{}", v.param(ParamSlot::VrScale(j))))
            .collect();
        let fitted: Vec<String> = (0..v.station_count())
            .filter_map(|j| {
                let n = note(ParamSlot::VrScale(j));
                (!n.is_empty())
                    .then(|| format!("station {}:{}", j + 1, n.trim_start_matches("    # fitted")))
            })
            .collect();
        let _ = writeln!(
            out,
            "vr_scale = [{}]{}",
            scales.join(", "),
            if fitted.is_empty() {
                String::new()
            } else {
                format!("    # fitted {}", fitted.join(";"))
            }
        );
    }
    let _ = writeln!(
        out,
        "floor_layer_m = {}{}",
        p.floor_layer_m,
        note(ParamSlot::FloorLayer)
    );
    let _ = writeln!(
        out,
        "updraft_mode = {}",
        toml_str(match p.updraft_mode {
            UpdraftMode::Add => "add",
            UpdraftMode::Replace => "replace",
        })
    );
    for (key, slot, val) in [
        ("updraft_mps", ParamSlot::UpdraftSpeed, p.updraft_mps),
        (
            "updraft_radius_m",
            ParamSlot::UpdraftRadius,
            p.updraft_radius_m,
        ),
        (
            "updraft_width_m",
            ParamSlot::UpdraftWidth,
            p.updraft_width_m,
        ),
        (
            "updraft_depth_m",
            ParamSlot::UpdraftDepth,
            p.updraft_depth_m,
        ),
        ("updraft_peak_m", ParamSlot::UpdraftPeak, p.updraft_peak_m),
        ("cd_scale", ParamSlot::CdScale, p.cd_scale),
    ] {
        let _ = writeln!(out, "{key} = {val}{}", note(slot));
    }
    if let Some(q) = p.flow_rate_m3ps {
        let _ = writeln!(out, "flow_rate_m3ps = {q}");
    }
}

fn write_provenance(out: &mut String, problem: &Problem, prov: &Provenance) {
    out.push_str(
        "\n[provenance]                # where the fitted values came from (informational)\n",
    );
    let _ = writeln!(
        out,
        "tool = {}",
        toml_str(&format!("debristrack {} fit", env!("CARGO_PKG_VERSION")))
    );
    let _ = writeln!(out, "data = {}", toml_list(&prov.data));
    let _ = writeln!(out, "objective = {}", toml_str(&prov.objective));
    let free: Vec<String> = problem
        .free
        .iter()
        .map(|f: &FreeParam| format!("{} in {}..{}", f.spec.name, f.min, f.max))
        .collect();
    let _ = writeln!(out, "free = {}", toml_list(&free));
    let _ = writeln!(out, "in_sample = {}", toml_list(&prov.in_sample));
    let _ = writeln!(
        out,
        "cross_validation = {}",
        toml_list(&prov.cross_validation)
    );
    let _ = writeln!(out, "warnings = {}", toml_list(&prov.warnings));
    for (key, lines) in &prov.extra {
        let _ = writeln!(out, "{key} = {}", toml_list(lines));
    }
}

fn check_read_back(
    path: &Path,
    text: &str,
    fitted: &VortexConfig,
    free: &[FreeParam],
) -> Result<(), FitError> {
    let back = VortexConfig::parse(path, text).map_err(|e| FitError::Rewrite {
        path: path.to_path_buf(),
        why: e.to_string(),
    })?;
    for f in free {
        let (a, b) = (back.param(f.spec.slot), fitted.param(f.spec.slot));
        if a != b {
            return Err(FitError::Rewrite {
                path: path.to_path_buf(),
                why: format!(
                    "{} reads back as {a}, not {b} (is it set by a dotted key or inline table?)",
                    f.spec.name
                ),
            });
        }
    }
    Ok(())
}
