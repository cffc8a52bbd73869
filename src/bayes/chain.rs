//! The stored output of an ensemble sampler run: every walker's position and
//! log probability at every step, and the acceptance count.
//!
//! Layout is step-major: `positions[(step * walkers + walker) * dim + k]` and
//! `log_prob[step * walkers + walker]`. Step 0 is the state after the first
//! update, not the start ensemble (the start is the caller's). Burn-in and
//! thinning are the caller's choice: [`Chain::flat_draws`] and
//! [`Chain::walker_series`] take them as arguments; the diagnostics of
//! [`crate::bayes::diagnostics`] say whether the choice was long enough.

/// Positions and log probabilities of all walkers at all steps.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    /// Parameters per walker.
    pub dim: usize,
    /// Walkers in the ensemble.
    pub walkers: usize,
    /// Steps stored.
    pub steps: usize,
    /// Positions, `[step][walker][dim]` flattened.
    pub positions: Vec<f64>,
    /// Log probabilities, `[step][walker]` flattened.
    pub log_prob: Vec<f64>,
    /// Proposals accepted, over all steps and walkers.
    pub accepted: usize,
    /// Proposals whose log probability was NaN or `+inf` (rejected like
    /// `-inf`, but counted: a model that returns them has a fault).
    pub invalid_proposals: usize,
    /// Mode-jumping proposals made ([`super::jump`]; 0 without jumps).
    pub jump_proposals: usize,
    /// Of those, accepted.
    pub jumps_accepted: usize,
}

impl Chain {
    /// Walker `walker`'s position after step `step` (an empty slice when
    /// either index is out of range).
    pub fn position(&self, step: usize, walker: usize) -> &[f64] {
        if step >= self.steps || walker >= self.walkers {
            return &[];
        }
        let start = (step * self.walkers + walker) * self.dim;
        self.positions.get(start..start + self.dim).unwrap_or(&[])
    }

    /// Walker `walker`'s log probability after step `step` (NaN when out of
    /// range).
    pub fn log_prob_at(&self, step: usize, walker: usize) -> f64 {
        if step >= self.steps || walker >= self.walkers {
            return f64::NAN;
        }
        self.log_prob
            .get(step * self.walkers + walker)
            .copied()
            .unwrap_or(f64::NAN)
    }

    /// Fraction of stretch proposals accepted (0 for an empty chain).
    pub fn acceptance(&self) -> f64 {
        let proposals = (self.steps * self.walkers).saturating_sub(self.jump_proposals);
        if proposals == 0 {
            0.0
        } else {
            self.accepted as f64 / proposals as f64
        }
    }

    /// Fraction of mode-jumping proposals accepted (None without jumps).
    pub fn jump_acceptance(&self) -> Option<f64> {
        (self.jump_proposals > 0).then(|| self.jumps_accepted as f64 / self.jump_proposals as f64)
    }

    /// Draws after the first `burn` steps, every `thin`-th step (a `thin` of
    /// 0 is taken as 1), step-major: all walkers of one kept step, then the
    /// next step.
    pub fn flat_draws(&self, burn: usize, thin: usize) -> Vec<Vec<f64>> {
        let thin = thin.max(1);
        (burn..self.steps)
            .step_by(thin)
            .flat_map(|s| (0..self.walkers).map(move |w| (s, w)))
            .map(|(s, w)| self.position(s, w).to_vec())
            .collect()
    }

    /// Parameter `k` of every walker after the first `burn` steps, one
    /// series per walker (the input of the autocorrelation and R-hat
    /// estimates). Empty series when `k` is out of range or nothing is kept.
    pub fn walker_series(&self, k: usize, burn: usize) -> Vec<Vec<f64>> {
        (0..self.walkers)
            .map(|w| {
                (burn..self.steps)
                    .filter_map(|s| self.position(s, w).get(k).copied())
                    .collect()
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A chain whose coordinate values encode (step, walker, k).
    fn coded_chain() -> Chain {
        let (steps, walkers, dim) = (4, 3, 2);
        let mut positions = Vec::new();
        let mut log_prob = Vec::new();
        for s in 0..steps {
            for w in 0..walkers {
                for k in 0..dim {
                    positions.push((100 * s + 10 * w + k) as f64);
                }
                log_prob.push(-((10 * s + w) as f64));
            }
        }
        Chain {
            dim,
            walkers,
            steps,
            positions,
            log_prob,
            accepted: 6,
            invalid_proposals: 0,
            jump_proposals: 0,
            jumps_accepted: 0,
        }
    }

    #[test]
    fn indexing_is_step_major() {
        let c = coded_chain();
        assert_eq!(c.position(2, 1), &[210.0, 211.0]);
        assert_eq!(c.log_prob_at(3, 2), -32.0);
        assert!(c.position(4, 0).is_empty());
        assert!(c.position(0, 3).is_empty());
        assert!(c.log_prob_at(0, 5).is_nan());
        assert_eq!(c.acceptance(), 0.5);
    }

    #[test]
    fn flat_draws_burn_and_thin() {
        let c = coded_chain();
        let d = c.flat_draws(1, 2);
        // Steps 1 and 3, three walkers each.
        assert_eq!(d.len(), 6);
        assert_eq!(d[0], vec![100.0, 101.0]);
        assert_eq!(d[2], vec![120.0, 121.0]);
        assert_eq!(d[3], vec![300.0, 301.0]);
        assert_eq!(c.flat_draws(0, 0).len(), 12);
        assert!(c.flat_draws(9, 1).is_empty());
    }

    #[test]
    fn walker_series_follow_one_walker() {
        let c = coded_chain();
        let s = c.walker_series(1, 2);
        assert_eq!(s.len(), 3);
        assert_eq!(s[2], vec![221.0, 321.0]);
        assert!(c.walker_series(2, 0).iter().all(Vec::is_empty));
    }
}
