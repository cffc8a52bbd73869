//! Reading a fit's data: the experiments of a batch file (each with its case
//! and optional landing time and speed) and hanging tables (each row in the
//! vortex file of its swirl ratio, with the row's Vmax), and checking the
//! free parameters against them.
//!
//! Left to callers: choosing the files and the free set.

use super::problem::{FlightItem, FreeParam, HangItem, Item};
use super::FitError;
use crate::compare::read_experiment;
use crate::equilibrium::rows::{object_of, vortex_for_swirl, SWIRL_MATCH_TOL};
use crate::equilibrium::table::read_hang_table;
use crate::io::batch::Batch;
use crate::object::case_toml::read_case;
use crate::wind::{ParamSlot, VortexConfig};
use std::path::Path;

/// The flights of `batch`, each in `vortex`.
pub fn load_flights(batch: &Batch, vortex: &VortexConfig) -> Result<Vec<Item>, FitError> {
    let mut out = Vec::with_capacity(batch.experiments.len());
    for e in &batch.experiments {
        let experiment = read_experiment(&e.file)?;
        let label = e
            .name
            .clone()
            .unwrap_or_else(|| e.file.display().to_string());
        let Some(case_path) = &e.case else {
            return Err(FitError::NoCase {
                path: batch.path.clone(),
                name: label,
            });
        };
        let case = read_case(case_path)?;
        out.push(Item::Flight(FlightItem {
            name: e.name.clone().or(case.name.clone()).unwrap_or(label),
            experiment,
            object: case.object,
            start: case.start,
            final_time_s: e.final_time_s,
            final_velocity_mps: e.final_velocity_mps,
            vortex: vortex.clone(),
        }));
    }
    Ok(out)
}

/// `batch`'s flights in `vortex` with the recommended free set for
/// flights ([`super::recommended_free`]) over their default priors: the
/// problem `fit --batch` builds without `--free` or `--bound`.
pub fn recommended_flight_problem(
    batch: &Batch,
    vortex: &VortexConfig,
) -> Result<super::Problem, FitError> {
    let items = load_flights(batch, vortex)?;
    let names: Vec<String> = super::recommended_free(true)
        .iter()
        .map(|s| s.to_string())
        .collect();
    let free = free_params(&names, &[], &items)?;
    Ok(super::Problem::new(items, free))
}

/// The rows of hanging table `path` (rows at `swirl` only, when given), each
/// in the vortex file of `vortex_dir` that matches its swirl ratio.
pub fn load_hang(
    path: &Path,
    vortex_dir: &Path,
    swirl: Option<f64>,
) -> Result<Vec<Item>, FitError> {
    let rows = read_hang_table(path)?;
    let mut out = Vec::new();
    for row in &rows {
        if swirl.is_some_and(|s| (s - row.swirl_ratio).abs() > SWIRL_MATCH_TOL) {
            continue;
        }
        if !row.measured_r_m.is_finite() {
            return Err(FitError::NoMeasured {
                path: path.to_path_buf(),
                line: row.line,
            });
        }
        let mut vortex = vortex_for_swirl(vortex_dir, row.swirl_ratio)?;
        vortex.set_v_theta_max(row.v_theta_max_mps);
        let object =
            object_of(row).map_err(|source| crate::equilibrium::rows::HangRowsError::Object {
                table: Some(path.to_path_buf()),
                line: row.line,
                source,
            })?;
        out.push(Item::Hang(HangItem {
            name: format!("{}:{}", path.display(), row.line),
            row: *row,
            object,
            vortex,
        }));
    }
    if let (Some(s), true) = (swirl, out.is_empty()) {
        let mut have: Vec<String> = rows.iter().map(|r| format!("{}", r.swirl_ratio)).collect();
        have.dedup();
        return Err(FitError::NoRowsForSwirl {
            path: path.to_path_buf(),
            swirl: s,
            have: have.join(", "),
        });
    }
    Ok(out)
}

/// The free parameters named in `names` with their default bounds, checked
/// against every item's vortex; `bounds` overrides `(name, min, max)`.
pub fn free_params(
    names: &[String],
    bounds: &[(String, f64, f64)],
    items: &[Item],
) -> Result<Vec<FreeParam>, FitError> {
    let mut out: Vec<FreeParam> = Vec::new();
    for name in names {
        for item in items {
            let spec = item
                .vortex()
                .param_spec(name)
                .map_err(|e| FitError::Param {
                    name: name.clone(),
                    reason: e.reason,
                })?;
            if spec.slot == ParamSlot::VThetaMax && matches!(item, Item::Hang(_)) {
                return Err(FitError::VmaxInHang);
            }
            if !out.iter().any(|f| f.spec.name == spec.name) {
                let priors = item.vortex().priors().map_err(|e| FitError::Param {
                    name: name.clone(),
                    reason: format!("has no valid prior: {e}"),
                })?;
                let Some(prior) = priors.for_slot(spec.slot) else {
                    return Err(FitError::Param {
                        name: name.clone(),
                        reason: "has no prior in this vortex".into(),
                    });
                };
                out.push(FreeParam::new(prior.clone()));
            }
        }
    }
    for (name, lo, hi) in bounds {
        let canonical = crate::wind::params::canonical_name(name);
        let Some(f) = out.iter_mut().find(|f| f.spec.name == canonical) else {
            return Err(FitError::Param {
                name: name.clone(),
                reason: "has a --bound but is not free".into(),
            });
        };
        if lo.partial_cmp(hi) != Some(std::cmp::Ordering::Less) {
            return Err(FitError::Bounds {
                name: name.clone(),
                min: *lo,
                max: *hi,
            });
        }
        let (plo, phi) = f.prior.support();
        if *lo < plo || *hi > phi {
            return Err(FitError::Param {
                name: name.clone(),
                reason: format!(
                    "--bound {lo}:{hi} reaches outside its prior's support {plo}..{phi}; --bound only narrows (widen the prior in the vortex file's [priors], within the physical range {}..{})",
                    f.spec.min, f.spec.max
                ),
            });
        }
        f.min = *lo;
        f.max = *hi;
    }
    Ok(out)
}

/// Parse `NAME=MIN:MAX`.
pub fn parse_bound(text: &str) -> Result<(String, f64, f64), FitError> {
    let bad = || FitError::BoundSyntax {
        text: text.to_string(),
    };
    let (name, range) = text.split_once('=').ok_or_else(bad)?;
    let (lo, hi) = range.split_once(':').ok_or_else(bad)?;
    let lo: f64 = lo.trim().parse().map_err(|_| bad())?;
    let hi: f64 = hi.trim().parse().map_err(|_| bad())?;
    if !(lo.is_finite() && hi.is_finite()) || name.trim().is_empty() {
        return Err(bad());
    }
    Ok((name.trim().to_string(), lo, hi))
}

/// Every flight must have more frames than there are free parameters.
pub fn check_points(items: &[Item], free: usize) -> Result<(), FitError> {
    for item in items {
        if let Item::Flight(f) = item {
            let points = f.experiment.times_s.len();
            if points < free {
                return Err(FitError::TooFewPoints {
                    path: f.experiment.source.clone(),
                    points,
                    free,
                });
            }
        }
    }
    Ok(())
}
