//! Posterior draws of a vortex's parameters: a vortex file's `[posterior]`
//! table, as `fit --posterior N` writes it (docs/design.md §15), and the
//! vortices it stands for.
//!
//! ```toml
//! [posterior]
//! parameters = ["vr_scale_1", "updraft_mps", "cd_scale"]
//! draws = [
//!   [-1.2, 3.1, 1.4],
//!   [-1.1, 2.7, 1.5],
//! ]
//! converged = true
//! sampler = "affine-invariant ensemble (stretch move), 32 walkers, ..."
//! notes = ["basin 1: ...", "tau ...", "R-hat ..."]
//! ```
//!
//! Each draw gives one value per named parameter; the other values of the
//! file are shared by every draw. The names must be parameters of the
//! file's model, once each, and every value finite and inside its physical
//! range; anything else is an error at the key (or the draw) at fault.
//! `converged = false` marks draws the sampler could not call converged:
//! they are used, and every command that uses them says so.
//!
//! Left to callers: flying the draws and summarising them
//! ([`crate::sim::ensemble`], `compare --predictive`).

use super::config::VortexConfig;
use super::error::ParamError;
use super::params::ParamSlot;

/// The keys a `[posterior]` table may have besides `parameters` and `draws`.
const NOTE_KEYS: [&str; 3] = ["converged", "sampler", "notes"];

/// Posterior draws of some of a vortex's parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Posterior {
    /// Parameter names, catalogue spelling.
    pub parameters: Vec<String>,
    /// Their slots.
    pub slots: Vec<ParamSlot>,
    /// The draws, one value per parameter each.
    pub draws: Vec<Vec<f64>>,
    /// Whether the sampler called its chain converged.
    pub converged: bool,
    /// The sampler, as the file says.
    pub sampler: Option<String>,
    /// Free notes (diagnostics, basins, provenance).
    pub notes: Vec<String>,
}

impl Posterior {
    /// `n` draws' indices, spread evenly over the draws (when `n` exceeds
    /// the number of draws, they repeat in turn).
    pub fn pick(&self, n: usize) -> Vec<usize> {
        let d = self.draws.len();
        if d == 0 {
            return Vec::new();
        }
        (0..n)
            .map(|i| if n <= d { i * d / n } else { i % d })
            .collect()
    }

    /// One line for headers: "posterior: 1000 draws of vr_scale_1, ...".
    pub fn describe(&self) -> String {
        format!(
            "posterior: {} draws of {}{}",
            self.draws.len(),
            self.parameters.join(", "),
            if self.converged {
                ""
            } else {
                " (the sampler did NOT call its chain converged)"
            }
        )
    }
}

impl VortexConfig {
    /// The `[posterior]` table, read and checked, or `None` without one.
    pub fn posterior(&self) -> Result<Option<Posterior>, ParamError> {
        let Some(table) = &self.posterior else {
            return Ok(None);
        };
        for k in table.keys() {
            if !matches!(k.as_str(), "parameters" | "draws") && !NOTE_KEYS.contains(&k.as_str()) {
                return Err(ParamError::new(
                    format!("posterior.{k}"),
                    k.clone(),
                    "unknown key; [posterior] has parameters, draws, converged, sampler and notes",
                ));
            }
        }
        let names: Vec<String> = match table.get("parameters").and_then(|v| v.as_array()) {
            Some(a) => a
                .iter()
                .map(|v| {
                    v.as_str().map(str::to_string).ok_or_else(|| {
                        ParamError::new(
                            "posterior.parameters",
                            v.to_string(),
                            "must be parameter names (strings)",
                        )
                    })
                })
                .collect::<Result<_, _>>()?,
            None => {
                return Err(ParamError::new(
                    "posterior.parameters",
                    "missing",
                    "needs parameters = [\"name\", ...], one per draw column",
                ))
            }
        };
        let mut specs = Vec::new();
        for (i, name) in names.iter().enumerate() {
            let spec = self.param_spec(name).map_err(|e| {
                ParamError::new(format!("posterior.parameters[{i}]"), name.clone(), e.reason)
            })?;
            if specs.iter().any(|s: &super::ParamSpec| s.slot == spec.slot) {
                return Err(ParamError::new(
                    format!("posterior.parameters[{i}]"),
                    name.clone(),
                    "is named twice",
                ));
            }
            specs.push(spec);
        }
        if specs.is_empty() {
            return Err(ParamError::new(
                "posterior.parameters",
                "[]",
                "names no parameter",
            ));
        }
        let rows = table
            .get("draws")
            .and_then(|v| v.as_array())
            .ok_or_else(|| {
                ParamError::new(
                    "posterior.draws",
                    "missing",
                    "needs draws = [[...], ...], one row per draw",
                )
            })?;
        if rows.is_empty() {
            return Err(ParamError::new("posterior.draws", "[]", "holds no draw"));
        }
        let mut draws = Vec::with_capacity(rows.len());
        for (i, row) in rows.iter().enumerate() {
            let key = format!("posterior.draws[{i}]");
            let values: Vec<f64> = match row.as_array() {
                Some(a) => a
                    .iter()
                    .map(|x| x.as_float().or_else(|| x.as_integer().map(|v| v as f64)))
                    .collect::<Option<_>>()
                    .ok_or_else(|| {
                        ParamError::new(key.clone(), row.to_string(), "must hold numbers only")
                    })?,
                None => {
                    return Err(ParamError::new(
                        key,
                        row.to_string(),
                        "must be an array of numbers",
                    ))
                }
            };
            if values.len() != specs.len() {
                return Err(ParamError::new(
                    key,
                    format!("{} values", values.len()),
                    format!(
                        "needs one value per name of posterior.parameters ({})",
                        specs.len()
                    ),
                ));
            }
            for (v, s) in values.iter().zip(&specs) {
                if !(v.is_finite() && *v >= s.min && *v <= s.max) {
                    return Err(ParamError::new(
                        key,
                        v.to_string(),
                        format!(
                            "{} must be finite and inside its physical range {}..{}",
                            s.name, s.min, s.max
                        ),
                    ));
                }
            }
            draws.push(values);
        }
        let converged = match table.get("converged") {
            None => false,
            Some(v) => v.as_bool().ok_or_else(|| {
                ParamError::new(
                    "posterior.converged",
                    v.to_string(),
                    "must be true or false",
                )
            })?,
        };
        let sampler = match table.get("sampler") {
            None => None,
            Some(v) => Some(v.as_str().map(str::to_string).ok_or_else(|| {
                ParamError::new("posterior.sampler", v.to_string(), "must be a string")
            })?),
        };
        let notes = match table.get("notes") {
            None => Vec::new(),
            Some(v) => v
                .as_array()
                .and_then(|a| {
                    a.iter()
                        .map(|x| x.as_str().map(str::to_string))
                        .collect::<Option<Vec<_>>>()
                })
                .ok_or_else(|| {
                    ParamError::new("posterior.notes", v.to_string(), "must be strings")
                })?,
        };
        Ok(Some(Posterior {
            parameters: specs.iter().map(|s| s.name.clone()).collect(),
            slots: specs.iter().map(|s| s.slot).collect(),
            draws,
            converged,
            sampler,
            notes,
        }))
    }

    /// This vortex with draw `values` of `posterior` set (and no posterior
    /// or priors of its own, so copies stay small).
    pub fn with_draw(&self, posterior: &Posterior, values: &[f64]) -> VortexConfig {
        let mut v = self.clone();
        v.posterior = None;
        for (&slot, &x) in posterior.slots.iter().zip(values) {
            v.set_param(slot, x);
        }
        v
    }

    /// `n` vortices from the posterior's draws ([`Posterior::pick`]), or
    /// `None` when the file has no posterior.
    pub fn posterior_vortices(&self, n: usize) -> Result<Option<Vec<VortexConfig>>, ParamError> {
        let Some(post) = self.posterior()? else {
            return Ok(None);
        };
        Ok(Some(
            post.pick(n)
                .into_iter()
                .map(|i| self.with_draw(&post, &post.draws[i]))
                .collect(),
        ))
    }
}

#[cfg(test)]
mod tests {

    #[test]
    fn the_shipped_default_carries_a_converged_posterior() {
        let file = crate::io::builtin::find_builtin("vortex-vane5-fitted").unwrap();
        let v = crate::wind::VortexConfig::parse_builtin(file).unwrap();
        let p = v.posterior().unwrap().expect("a [posterior]");
        assert!(p.converged);
        assert!(p.draws.len() >= 1000, "{} draws", p.draws.len());
        assert_eq!(
            v.posterior_vortices(200).unwrap().map(|d| d.len()),
            Some(200)
        );
    }
    use super::*;

    fn with_posterior(text: &str) -> Result<VortexConfig, crate::wind::WindError> {
        let base = include_str!("../../calibration/vortex-vane5.toml");
        VortexConfig::parse(
            std::path::Path::new("v.toml"),
            &format!("{base}\n[posterior]\n{text}\n"),
        )
    }

    #[test]
    fn draws_set_the_named_parameters() {
        let c = with_posterior(
            "parameters = [\"updraft_mps\", \"cd_scale\"]\ndraws = [\n  [1.0, 1.2],\n  [2.0, 1.3],\n  [3.0, 1.4],\n]\nconverged = true",
        )
        .unwrap();
        let p = c.posterior().unwrap().unwrap();
        assert_eq!(p.draws.len(), 3);
        assert!(p.converged);
        let vs = c.posterior_vortices(3).unwrap().unwrap();
        assert_eq!(vs[1].parameters.updraft_mps, 2.0);
        assert_eq!(vs[2].parameters.cd_scale, 1.4);
        assert!(vs[0].posterior.is_none());
        assert_eq!(p.pick(2), vec![0, 1]);
        assert_eq!(p.pick(5), vec![0, 1, 2, 0, 1]);
    }

    #[test]
    fn names_that_do_not_match_are_refused_at_their_line() {
        for (bad, line) in [
            ("parameters = [\"updraft\"]\ndraws = [[1.0]]", 0),
            (
                "parameters = [\"cd_scale\", \"cd_scale\"]\ndraws = [[1.0, 1.0]]",
                0,
            ),
            (
                "parameters = [\"cd_scale\"]\ndraws = [\n  [1.0],\n  [1.0, 2.0],\n]",
                3,
            ),
            ("parameters = [\"cd_scale\"]\ndraws = [[99.0]]", 0),
            ("parameters = [\"cd_scale\"]\ndraws = [[1.0]]\nextra = 1", 0),
        ] {
            let e = with_posterior(bad).unwrap_err().to_string();
            assert!(e.starts_with("v.toml:"), "{e}");
            assert!(!e.starts_with("v.toml:0:"), "{bad}: {e}");
            if line > 0 {
                // the draw's own line: a blank line, the header, parameters, draws
                let base_lines = include_str!("../../calibration/vortex-vane5.toml")
                    .lines()
                    .count();
                let want = format!("v.toml:{}:", base_lines + 3 + line);
                assert!(e.starts_with(&want), "{bad}: {e} (want {want})");
            }
        }
    }
}
