//! Quasi-random points in `[0, 1)^d` for the fit's many-start exploration:
//! an Owen-scrambled Sobol sequence (Sobol 1967; Owen 1995 scrambling in the
//! hash-based form of Burley 2020) from the `sobol_burley` crate.
//!
//! Why that crate: `sobol_burley` 0.5.0 (Nathan Vegdahl, MIT/Apache-2.0) has
//! no runtime dependencies and no unsafe code without its `simd` feature
//! (turned off here), is seedable (independent scrambles per seed) and
//! uses Joe & Kuo direction numbers. Its limits, checked here so it cannot
//! panic on a caller's request: at most [`MAX_POINTS`] points (2^16) and
//! [`MAX_DIMENSIONS`] dimensions, and `f32` output (24 bits, ample for start
//! points a local minimiser refines). A Halton sequence with random shifts
//! would need no crate but degrades in the 8-20 dimensions of a vortex fit;
//! scrambled Sobol does not. Each 1D projection of the first `2^m` points
//! is stratified: every interval `[i/2^m, (i+1)/2^m)` holds one point.
//!
//! Mapping the unit cube onto the prior box, and the local minimisation from
//! each point, are the caller's.

use super::BayesError;

/// Most points one scrambled sequence provides (`sobol_burley`'s limit).
pub const MAX_POINTS: usize = 1 << 16;

/// Most dimensions the direction numbers cover (`sobol_burley`'s limit).
pub const MAX_DIMENSIONS: usize = sobol_burley::NUM_DIMENSIONS as usize;

/// The first `n` points of the Owen-scrambled Sobol sequence in `dim`
/// dimensions, scrambled by `seed` (the same seed gives the same points).
/// Errors when `dim` is 0 or above [`MAX_DIMENSIONS`], or `n` above
/// [`MAX_POINTS`].
pub fn quasi_random_points(n: usize, dim: usize, seed: u64) -> Result<Vec<Vec<f64>>, BayesError> {
    if dim == 0 {
        return Err(BayesError::NoDimensions);
    }
    if dim > MAX_DIMENSIONS {
        return Err(BayesError::TooManyDimensions {
            dim,
            max: MAX_DIMENSIONS,
        });
    }
    if n > MAX_POINTS {
        return Err(BayesError::TooManyPoints { n, max: MAX_POINTS });
    }
    // The crate takes a 32-bit seed: fold the halves so every bit counts.
    let seed32 = (seed ^ (seed >> 32)) as u32;
    Ok((0..n as u32)
        .map(|i| {
            (0..dim as u32)
                .map(|k| f64::from(sobol_burley::sample(i, k, seed32)))
                .collect()
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;

    /// Largest departure from `n / 8` of the counts in 8 equal bins, over
    /// every axis.
    fn worst_bin_departure(points: &[Vec<f64>]) -> usize {
        let dim = points[0].len();
        let want = points.len() / 8;
        (0..dim)
            .map(|k| {
                let mut bins = [0usize; 8];
                for p in points {
                    bins[(p[k] * 8.0) as usize] += 1;
                }
                bins.iter().map(|&c| c.abs_diff(want)).max().unwrap()
            })
            .max()
            .unwrap()
    }

    #[test]
    fn points_are_in_the_cube_and_stratified() {
        for seed in [0, 1, 2012, u64::MAX] {
            let pts = quasi_random_points(64, 8, seed).unwrap();
            assert_eq!(pts.len(), 64);
            assert!(pts.iter().all(|p| p.len() == 8));
            assert!(pts.iter().flatten().all(|&v| (0.0..1.0).contains(&v)));
            assert_eq!(worst_bin_departure(&pts), 0, "seed {seed}");
        }
        // Plain uniform draws fail the same check (binomial sd 2.6 per bin).
        let mut rng = Rng::seed_from(5);
        let plain: Vec<Vec<f64>> = (0..64)
            .map(|_| (0..8).map(|_| rng.uniform()).collect())
            .collect();
        assert!(worst_bin_departure(&plain) >= 3);
    }

    #[test]
    fn seeds_repeat_and_differ() {
        let a = quasi_random_points(32, 3, 9).unwrap();
        assert_eq!(a, quasi_random_points(32, 3, 9).unwrap());
        assert_ne!(a, quasi_random_points(32, 3, 10).unwrap());
        // Seeds differing only in the high half scramble differently too.
        assert_ne!(a, quasi_random_points(32, 3, 9 + (1 << 40)).unwrap());
    }

    #[test]
    fn limits_are_errors() {
        assert_eq!(quasi_random_points(4, 0, 1), Err(BayesError::NoDimensions));
        assert!(matches!(
            quasi_random_points(4, MAX_DIMENSIONS + 1, 1),
            Err(BayesError::TooManyDimensions { .. })
        ));
        assert!(matches!(
            quasi_random_points(MAX_POINTS + 1, 2, 1),
            Err(BayesError::TooManyPoints { .. })
        ));
        assert!(quasi_random_points(0, 2, 1).unwrap().is_empty());
    }
}
