//! Clustering of converged local minima into basins, for the fit's
//! many-start exploration: which distinct solutions exist, how deep each is
//! and how many starts reached it.
//!
//! Greedy leader clustering: every coordinate is divided by its `scale`
//! (the prior range, say, so distances are fractions of it); the points are
//! visited in increasing cost (ties by index) and each joins the basin whose
//! best point is nearest in the scaled Euclidean distance, if that distance
//! is at most `radius`, else founds a new basin. The first point of a basin
//! is therefore its best, and basins come out sorted by best cost. A point
//! with a non-finite cost or coordinate (a failed minimisation) joins no
//! basin and is listed in [`Clustering::skipped`]. Deciding which starts
//! converged, and what a basin means (a second mode, a boundary minimum),
//! are the caller's.

use super::BayesError;

/// Default basin radius in scaled units: minima closer than 5% of the
/// scaled box are taken as one solution.
pub const DEFAULT_BASIN_RADIUS: f64 = 0.05;

/// One basin of converged minima.
#[derive(Debug, Clone, PartialEq)]
pub struct Basin {
    /// Indices of the member points, best (lowest cost) first.
    pub members: Vec<usize>,
    /// Index of the best member (`members[0]`).
    pub best: usize,
    /// Cost of the best member.
    pub best_cost: f64,
}

/// The basins and the points left out.
#[derive(Debug, Clone, PartialEq)]
pub struct Clustering {
    /// Basins, lowest best cost first.
    pub basins: Vec<Basin>,
    /// Indices of points with a non-finite cost or coordinate.
    pub skipped: Vec<usize>,
}

/// Clusters `points` (with `costs`) into basins; see the module doc. Errors
/// when the lengths disagree, a scale is not positive and finite, or the
/// radius is negative or not finite.
pub fn cluster_minima(
    points: &[Vec<f64>],
    costs: &[f64],
    scale: &[f64],
    radius: f64,
) -> Result<Clustering, BayesError> {
    if points.len() != costs.len() {
        return Err(BayesError::CostCount {
            points: points.len(),
            costs: costs.len(),
        });
    }
    if let Some((index, &value)) = scale
        .iter()
        .enumerate()
        .find(|(_, s)| !(s.is_finite() && **s > 0.0))
    {
        return Err(BayesError::NotPositive {
            what: "scale",
            index,
            value,
        });
    }
    if !(radius.is_finite() && radius >= 0.0) {
        return Err(BayesError::NotPositive {
            what: "radius",
            index: 0,
            value: radius,
        });
    }
    if let Some((index, p)) = points
        .iter()
        .enumerate()
        .find(|(_, p)| p.len() != scale.len())
    {
        return Err(BayesError::WrongLength {
            what: "point",
            index,
            len: p.len(),
            expected: scale.len(),
        });
    }
    let usable = |i: usize| costs[i].is_finite() && points[i].iter().all(|v| v.is_finite());
    let (mut order, skipped): (Vec<usize>, Vec<usize>) =
        (0..points.len()).partition(|&i| usable(i));
    order.sort_by(|&a, &b| costs[a].total_cmp(&costs[b]).then(a.cmp(&b)));
    let mut basins: Vec<Basin> = Vec::new();
    for i in order {
        let nearest = basins
            .iter_mut()
            .map(|b| {
                let d = measure_scaled_distance(&points[i], &points[b.best], scale);
                (d, b)
            })
            .min_by(|a, b| a.0.total_cmp(&b.0));
        match nearest {
            Some((d, basin)) if d <= radius => basin.members.push(i),
            _ => basins.push(Basin {
                members: vec![i],
                best: i,
                best_cost: costs[i],
            }),
        }
    }
    Ok(Clustering { basins, skipped })
}

/// Euclidean distance between `a` and `b` with coordinate `k` divided by
/// `scale[k]`.
fn measure_scaled_distance(a: &[f64], b: &[f64], scale: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .zip(scale)
        .map(|((x, y), s)| ((x - y) / s).powi(2))
        .sum::<f64>()
        .sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bayes::quasi_random_points;
    use approx::assert_relative_eq;

    /// The double well `(x^2 - 1)^2 + y^2 / 2 + x / 10` (deeper near x = -1).
    fn double_well(p: &[f64]) -> f64 {
        (p[0] * p[0] - 1.0).powi(2) + 0.5 * p[1] * p[1] + 0.1 * p[0]
    }

    /// Its gradient.
    fn double_well_gradient(p: &[f64]) -> [f64; 2] {
        [4.0 * p[0] * (p[0] * p[0] - 1.0) + 0.1, p[1]]
    }

    /// Plain gradient descent with a fixed step (the wells have curvature
    /// at most 8 near the minima, so 0.05 is stable there).
    fn descend(mut p: Vec<f64>) -> Vec<f64> {
        for _ in 0..5_000 {
            let g = double_well_gradient(&p);
            p[0] -= 0.05 * g[0];
            p[1] -= 0.05 * g[1];
        }
        p
    }

    #[test]
    fn double_well_gives_two_basins_deeper_first() {
        // 64 quasi-random starts in [-2, 2]^2.
        let starts = quasi_random_points(64, 2, 7).unwrap();
        let minima: Vec<Vec<f64>> = starts
            .iter()
            .map(|u| descend(u.iter().map(|v| 4.0 * v - 2.0).collect()))
            .collect();
        let costs: Vec<f64> = minima.iter().map(|p| double_well(p)).collect();
        let c = cluster_minima(&minima, &costs, &[4.0, 4.0], DEFAULT_BASIN_RADIUS).unwrap();
        assert_eq!(c.basins.len(), 2, "{:?}", c.basins);
        assert!(c.skipped.is_empty());
        let (deep, shallow) = (&c.basins[0], &c.basins[1]);
        assert!(minima[deep.best][0] < -0.9 && minima[shallow.best][0] > 0.9);
        assert!(deep.best_cost < shallow.best_cost);
        // The deep well's minimum: x solves 4x(x^2-1) = -0.1 near -1.
        let x = minima[deep.best][0];
        assert_relative_eq!(4.0 * x * (x * x - 1.0), -0.1, epsilon = 1e-9);
        assert_eq!(deep.members.len() + shallow.members.len(), 64);
        // Starts left of the barrier (x ≈ 0.025) go to the deep well.
        let left = starts.iter().filter(|u| 4.0 * u[0] - 2.0 < 0.0).count();
        assert!(
            deep.members.len().abs_diff(left) <= 1,
            "{} vs {left}",
            deep.members.len()
        );
        assert_eq!(deep.members[0], deep.best);
        assert!(deep.members.windows(2).all(|w| costs[w[0]] <= costs[w[1]]));
    }

    #[test]
    fn close_minima_merge_and_far_ones_do_not() {
        let points = vec![
            vec![0.50, 0.50],
            vec![0.51, 0.50],
            vec![0.70, 0.50],
            vec![0.0, 0.0],
        ];
        let costs = [2.0, 1.0, 3.0, f64::NAN];
        let c = cluster_minima(&points, &costs, &[1.0, 1.0], DEFAULT_BASIN_RADIUS).unwrap();
        assert_eq!(c.skipped, vec![3]);
        assert_eq!(c.basins.len(), 2);
        assert_eq!(c.basins[0].members, vec![1, 0]);
        assert_eq!(c.basins[0].best, 1);
        assert_eq!(c.basins[1].members, vec![2]);
        // Scale matters: a range of 10 makes 0.2 apart a 0.02 step.
        let c = cluster_minima(&points, &costs, &[10.0, 10.0], DEFAULT_BASIN_RADIUS).unwrap();
        assert_eq!(c.basins.len(), 1);
        assert_eq!(c.basins[0].members, vec![1, 0, 2]);
    }

    #[test]
    fn bad_inputs_are_errors() {
        let p = vec![vec![0.0, 0.0]];
        assert!(matches!(
            cluster_minima(&p, &[1.0, 2.0], &[1.0, 1.0], 0.05),
            Err(BayesError::CostCount {
                points: 1,
                costs: 2
            })
        ));
        assert!(matches!(
            cluster_minima(&p, &[1.0], &[1.0, 0.0], 0.05),
            Err(BayesError::NotPositive {
                what: "scale",
                index: 1,
                ..
            })
        ));
        assert!(matches!(
            cluster_minima(&p, &[1.0], &[1.0], 0.05),
            Err(BayesError::WrongLength { what: "point", .. })
        ));
        assert!(matches!(
            cluster_minima(&p, &[1.0], &[1.0, 1.0], f64::NAN),
            Err(BayesError::NotPositive { what: "radius", .. })
        ));
        assert!(cluster_minima(&[], &[], &[1.0], 0.05)
            .unwrap()
            .basins
            .is_empty());
    }
}
