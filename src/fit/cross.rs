//! Leave-one-out cross-validation: each item (a flight, or a hanging row)
//! is predicted by a fit made on the others of its group, never on itself.
//! The fits start from the full fit's estimate (start 0) and from the same
//! random starts as the full fit.
//!
//! Left to callers: comparing these predictions with the in-sample ones
//! ([`super::write`]).

use super::problem::{ItemEval, Problem};
use super::solve::{fit, FitOptions};
use super::FitError;

/// One held-out item's prediction.
#[derive(Debug, Clone, PartialEq)]
pub struct HeldOut {
    /// The item held out.
    pub item: usize,
    /// The estimate made without it (None: too little data left to fit).
    pub params: Option<Vec<f64>>,
    /// Its observations under that estimate.
    pub eval: Option<ItemEval>,
}

/// Leave each item of `subset` out in turn, fit on the rest from `from`, and
/// predict it.
pub fn leave_one_out(
    problem: &Problem,
    subset: &[usize],
    from: &[f64],
    opts: &FitOptions,
) -> Result<Vec<HeldOut>, FitError> {
    let mut out = Vec::with_capacity(subset.len());
    for &held in subset {
        let rest: Vec<usize> = subset.iter().copied().filter(|&i| i != held).collect();
        if problem.count_obs(&rest) < problem.free.len() {
            out.push(HeldOut {
                item: held,
                params: None,
                eval: None,
            });
            continue;
        }
        let r = fit(problem, &rest, opts, Some(from))?;
        let eval = problem.eval_item(held, &r.params);
        out.push(HeldOut {
            item: held,
            params: Some(r.params),
            eval: Some(eval),
        });
    }
    Ok(out)
}
