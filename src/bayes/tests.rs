//! End-to-end checks of the sampler and its diagnostics against posteriors
//! with known moments: a correlated Gaussian and a banana (each moment within
//! 4 Monte Carlo standard errors, the error from the chain's own
//! autocorrelation time), a prior box with `-inf` outside, and walkers stuck
//! in two modes. Also the cost report of the autocorrelation estimate. The
//! unit tests of each file sit in that file.

use super::chain::Chain;
use super::diagnostics::{diagnose_chain, estimate_autocorr_time};
use super::start::{start_ball, BallCentre};
use super::stretch::{run_stretch, SamplerOptions};
use nalgebra::DMatrix;

/// Mean of `g` over the kept draws and its Monte Carlo standard error
/// `sd(g) / sqrt(ESS_g)`, with `ESS_g = walkers x kept / tau_g` from
/// `g`'s own walker series.
fn mean_and_error(chain: &Chain, burn: usize, g: impl Fn(&[f64]) -> f64) -> (f64, f64) {
    let series: Vec<Vec<f64>> = (0..chain.walkers)
        .map(|w| {
            (burn..chain.steps)
                .map(|s| g(chain.position(s, w)))
                .collect()
        })
        .collect();
    let flat = series.concat();
    let n = flat.len() as f64;
    let mean = flat.iter().sum::<f64>() / n;
    let sd = (flat.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    let tau = estimate_autocorr_time(&series).tau;
    (mean, sd / (n / tau).sqrt())
}

/// Asserts `E[g] = want` within 4 Monte Carlo standard errors.
fn assert_moment(chain: &Chain, burn: usize, what: &str, want: f64, g: impl Fn(&[f64]) -> f64) {
    let (mean, se) = mean_and_error(chain, burn, g);
    println!(
        "{what}: {mean:.4} vs {want} (se {se:.4}, {:.2} se off)",
        (mean - want) / se
    );
    assert!(
        (mean - want).abs() < 4.0 * se,
        "{what}: {mean} vs {want} (se {se})"
    );
    // The error bars must be tight enough for the check to mean something.
    assert!(se < 0.05 * want.abs().max(1.0), "{what}: se {se}");
}

/// `n` walkers in a small ball around `mean`.
fn small_ball(
    mean: Vec<f64>,
    n: usize,
    seed: u64,
    inside: &dyn Fn(&[f64]) -> bool,
) -> Vec<Vec<f64>> {
    let dim = mean.len();
    let centre = BallCentre {
        mean,
        covariance: DMatrix::identity(dim, dim) * 0.01,
        count: n,
    };
    start_ball(&[centre], seed, inside).unwrap()
}

#[test]
fn correlated_gaussian_moments_are_recovered() {
    // Means (1, -2), sds (1, 3), correlation 0.8: covariance [[1, 2.4], [2.4, 9]].
    let det = 9.0 - 2.4 * 2.4;
    let log_p = |p: &[f64]| {
        let (dx, dy) = (p[0] - 1.0, p[1] + 2.0);
        -0.5 * (9.0 * dx * dx - 4.8 * dx * dy + dy * dy) / det
    };
    let start = small_ball(vec![0.0, 0.0], 32, 1, &|_| true);
    let chain = run_stretch(log_p, &start, &SamplerOptions::new(32, 4_000, 42)).unwrap();
    let burn = 1_000;
    let d = diagnose_chain(&chain, burn, &["x", "y"]);
    assert!(d.converged, "{:?}", d.reasons);
    assert!(
        d.rhat.iter().all(|r| (r - 1.0).abs() < 0.02),
        "{:?}",
        d.rhat
    );
    assert!(d.ess.iter().all(|&e| e > 1_000.0), "{:?}", d.ess);
    println!("gaussian: {d:?}");
    assert_moment(&chain, burn, "E x", 1.0, |p| p[0]);
    assert_moment(&chain, burn, "E y", -2.0, |p| p[1]);
    assert_moment(&chain, burn, "Var x", 1.0, |p| (p[0] - 1.0).powi(2));
    assert_moment(&chain, burn, "Var y", 9.0, |p| (p[1] + 2.0).powi(2));
    assert_moment(&chain, burn, "Cov xy", 2.4, |p| (p[0] - 1.0) * (p[1] + 2.0));
    // Goodman & Weare's stretch in 2D accepts roughly half the proposals.
    assert!(
        (0.3..0.8).contains(&chain.acceptance()),
        "{}",
        chain.acceptance()
    );
}

#[test]
fn banana_moments_are_recovered() {
    // x ~ N(0, a^2), y | x ~ N(b (x^2 - a^2), 1): E y = 0, Var y = 1 + 2 b^2 a^4.
    let (a, b) = (1.0, 1.0);
    let log_p = |p: &[f64]| {
        let r = p[1] - b * (p[0] * p[0] - a * a);
        -p[0] * p[0] / (2.0 * a * a) - 0.5 * r * r
    };
    let start = small_ball(vec![0.0, 0.0], 32, 2, &|_| true);
    let chain = run_stretch(log_p, &start, &SamplerOptions::new(32, 8_000, 7)).unwrap();
    let burn = 2_000;
    let d = diagnose_chain(&chain, burn, &["x", "y"]);
    println!("banana: {d:?}");
    assert!(d.converged, "{:?}", d.reasons);
    assert_moment(&chain, burn, "E x", 0.0, |p| p[0]);
    assert_moment(&chain, burn, "E y", 0.0, |p| p[1]);
    assert_moment(&chain, burn, "Var x", a * a, |p| p[0] * p[0]);
    assert_moment(&chain, burn, "Var y", 1.0 + 2.0 * b * b * a.powi(4), |p| {
        p[1] * p[1]
    });
}

#[test]
fn minus_infinity_outside_a_box_is_never_entered() {
    // Peak at the box corner (1, 1), so half the proposals point outside.
    let inside = |p: &[f64]| p.iter().all(|v| (0.0..=1.0).contains(v));
    let log_p = |p: &[f64]| {
        if inside(p) {
            -((p[0] - 1.0).powi(2) + (p[1] - 1.0).powi(2)) / (2.0 * 0.09)
        } else {
            f64::NEG_INFINITY
        }
    };
    let start = small_ball(vec![0.5, 0.5], 16, 3, &inside);
    let chain = run_stretch(log_p, &start, &SamplerOptions::new(16, 2_000, 5)).unwrap();
    assert!(chain.positions.iter().all(|v| (0.0..=1.0).contains(v)));
    assert!(chain.log_prob.iter().all(|v| v.is_finite()));
    assert_eq!(chain.invalid_proposals, 0);
    assert!(chain.acceptance() > 0.1 && chain.acceptance() < 0.9);
    // The walkers did move toward the corner.
    let (mx, _) = mean_and_error(&chain, 500, |p| p[0]);
    assert!(mx > 0.7, "{mx}");
}

#[test]
fn walkers_in_separate_modes_are_flagged() {
    // Two unit Gaussians 10 apart: a stretch move can only reach a
    // partner's mode by landing next to the partner, which it never does.
    let log_p = |p: &[f64]| {
        let l1 = -0.5 * ((p[0] + 5.0).powi(2) + p[1] * p[1]);
        let l2 = -0.5 * ((p[0] - 5.0).powi(2) + p[1] * p[1]);
        l1.max(l2) + (1.0 + (-(l1 - l2).abs()).exp()).ln()
    };
    let cov = DMatrix::identity(2, 2) * 0.1;
    let centres = [
        BallCentre {
            mean: vec![-5.0, 0.0],
            covariance: cov.clone(),
            count: 16,
        },
        BallCentre {
            mean: vec![5.0, 0.0],
            covariance: cov,
            count: 16,
        },
    ];
    let start = start_ball(&centres, 4, &|_| true).unwrap();
    let chain = run_stretch(log_p, &start, &SamplerOptions::new(32, 3_000, 9)).unwrap();
    let d = diagnose_chain(&chain, 500, &["x", "y"]);
    println!("two modes: {d:?}");
    assert!(d.rhat[0] > 1.1, "{:?}", d.rhat);
    assert!(!d.converged);
    assert!(
        d.reasons.iter().any(|r| r.contains("split-R-hat of x")),
        "{:?}",
        d.reasons
    );
    // Both modes still hold walkers: a walker crosses only via a rare
    // accepted proposal near the midpoint (z close to 1/2).
    let last = chain.steps - 1;
    let left = (0..32)
        .filter(|&w| chain.position(last, w)[0] < 0.0)
        .count();
    assert!((8..=24).contains(&left), "{left}");
}

/// Two well separated 2D Gaussian modes holding 70 % and 30 % of the mass:
/// with walkers started in the light mode alone the stretch move keeps
/// them there (R-hat is fine but the weight is wrong), while mode-jumping
/// sweeps from an even mixture over both modes recover the 70/30 split
/// within its Monte Carlo error and let the diagnostics pass.
#[test]
fn jumps_recover_the_weights_of_separated_modes() {
    use super::jump::JumpProposal;
    use super::stretch::run_sampler;
    let centre = [[-4.0, 0.0], [4.0, 1.0]];
    let weight = [0.7f64, 0.3];
    let log_p = |p: &[f64]| {
        let terms: Vec<f64> = (0..2)
            .map(|m| {
                let d0 = p[0] - centre[m][0];
                let d1 = p[1] - centre[m][1];
                weight[m].ln() - 0.5 * (d0 * d0 + d1 * d1) / 0.25
            })
            .collect();
        let top = terms[0].max(terms[1]);
        top + terms.iter().map(|t| (t - top).exp()).sum::<f64>().ln()
    };
    let start = small_ball(centre[1].to_vec(), 16, 4, &|_| true);
    let cov = DMatrix::identity(2, 2) * 0.25;
    let q = JumpProposal::new(&[
        (0.5, centre[0].to_vec(), cov.clone()),
        (0.5, centre[1].to_vec(), cov),
    ])
    .unwrap();
    let opts = SamplerOptions {
        jump_every: 1,
        ..SamplerOptions::new(16, 3000, 9)
    };
    let stuck = run_stretch(log_p, &start, &opts).unwrap();
    let (light_share, _) = mean_and_error(&stuck, 500, |p| f64::from(p[0] > 0.0));
    assert!(
        light_share > 0.99,
        "stretch alone left the light mode: {light_share}"
    );
    let chain = run_sampler(log_p, &start, &opts, Some(&q)).unwrap();
    assert!(chain.jump_acceptance().unwrap() > 0.3);
    assert_moment(&chain, 500, "share in the heavy mode", 0.7, |p| {
        f64::from(p[0] < 0.0)
    });
    let d = diagnose_chain(&chain, 500, &["x", "y"]);
    assert!(d.rhat.iter().all(|r| *r < 1.05), "{:?}", d.rhat);
}
