//! Small statistics shared across the crate: one [`median`] with one
//! convention, and one [`percent_difference`].
//!
//! No thesis equation lives here; the study took medians by hand. The
//! convention, used everywhere in the crate:
//!
//! * an odd count gives the middle value, an even count the **mean of the two
//!   middle values**;
//! * an empty input, or one holding a NaN, gives `None` (a NaN has no rank);
//! * infinities are ordinary values.
//!
//! The input slice is reordered (partially sorted) in place; callers that
//! need the original order pass a copy. Per-pixel medians of 8-bit images
//! (the background model) are a different thing, a pixel value, and stay
//! with the image code.

/// Scale from a median absolute deviation to the standard deviation of a
/// normal distribution (1 / Φ⁻¹(3/4)).
pub const MAD_TO_SIGMA: f64 = 1.4826;

/// `value`'s difference from `reference` as a percentage of `reference`
/// (the study's "% difference" of simulated from measured); infinite or NaN
/// when `reference` is zero.
pub fn percent_difference(value: f64, reference: f64) -> f64 {
    100.0 * (value - reference) / reference
}

/// Median of `values` (see the module docs for the convention). Runs in
/// O(n) by selection; `values` is reordered.
pub fn median(values: &mut [f64]) -> Option<f64> {
    let n = values.len();
    if n == 0 || values.iter().any(|v| v.is_nan()) {
        return None;
    }
    let mid = n / 2;
    let (lower, upper, _) = values.select_nth_unstable_by(mid, f64::total_cmp);
    let upper = *upper;
    if n % 2 == 1 {
        return Some(upper);
    }
    // the largest value of the lower half is the other middle value
    let below = lower.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    Some(0.5 * (below + upper))
}

#[cfg(test)]
mod tests {
    use super::{median, percent_difference};
    use approx::assert_relative_eq;

    #[test]
    fn percent_difference_is_of_the_reference() {
        assert_relative_eq!(percent_difference(1.1, 1.0), 10.0, epsilon = 1e-12);
        assert_relative_eq!(percent_difference(0.9, 1.2), -25.0, epsilon = 1e-12);
        assert!(!percent_difference(1.0, 0.0).is_finite());
    }

    #[test]
    fn odd_count_gives_the_middle_value() {
        assert_relative_eq!(median(&mut [3.0, 1.0, 2.0]).unwrap(), 2.0);
        assert_relative_eq!(median(&mut [5.0]).unwrap(), 5.0);
    }

    #[test]
    fn even_count_gives_the_mean_of_the_middle_two() {
        assert_relative_eq!(median(&mut [4.0, 1.0, 3.0, 2.0]).unwrap(), 2.5);
        assert_relative_eq!(median(&mut [1.0, 1.0]).unwrap(), 1.0);
        assert_relative_eq!(median(&mut [-1.0, 7.0]).unwrap(), 3.0);
    }

    #[test]
    fn empty_or_nan_gives_none() {
        assert_eq!(median(&mut []), None);
        assert_eq!(median(&mut [1.0, f64::NAN, 2.0]), None);
    }

    #[test]
    fn infinities_are_values() {
        assert_eq!(
            median(&mut [f64::INFINITY, 1.0, f64::INFINITY]),
            Some(f64::INFINITY)
        );
        assert_eq!(median(&mut [f64::NEG_INFINITY, 0.0, 2.0]), Some(0.0));
    }

    #[test]
    fn matches_a_full_sort() {
        let mut x = 0.37_f64;
        for n in 1..40 {
            let v: Vec<f64> = (0..n)
                .map(|_| {
                    x = (x * 3.9 * (1.0 - x)).clamp(0.01, 0.99);
                    (x * 10.0).round()
                })
                .collect();
            let mut s = v.clone();
            s.sort_by(f64::total_cmp);
            let want = if n % 2 == 1 {
                s[n / 2]
            } else {
                0.5 * (s[n / 2 - 1] + s[n / 2])
            };
            assert_relative_eq!(median(&mut v.clone()).unwrap(), want);
        }
    }
}
