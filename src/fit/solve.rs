//! Bounded nonlinear least squares over a [`Problem`]: Levenberg-Marquardt
//! from several starts (the `levenberg-marquardt` crate on nalgebra), then
//! standard errors, correlations and identifiability checks at the best
//! solution.
//!
//! * **Bounds** by the transform `p = lo + (hi - lo) (1 + sin u) / 2`: the
//!   solver moves `u` freely and `p` never leaves `[lo, hi]`.
//! * **Jacobian** by forward differences in `p` with a step of
//!   [`FD_STEP_OF_RANGE`] of the bound range (pointed inward at a bound),
//!   columns computed in parallel; the chain rule gives it in `u`.
//! * **Priors and constraints** ([`crate::wind::priors`]): the bounds are
//!   each prior's support narrowed by `--bound`; a normal prior adds the
//!   residual `s (x - mean) / sd` (`s` the residuals' spread at the start,
//!   so it weighs as under the scaled likelihood of [`super::density`]);
//!   the flux limit adds a penalty residual that is zero inside it.
//! * **Starts**: the vortex file's values, then `starts - 1` quasi-random
//!   points over the bounds that keep the constraints, all run in parallel
//!   (rayon); the lowest cost wins, and [`super::explore`] groups the
//!   converged points into basins.
//! * **Standard errors**: `Cov = s^2 (J^T J)^-1` at the solution (`J` in
//!   `p`), `s^2 = SSR / (m - n)`, so they scale with the residuals' own
//!   spread whatever the sigmas. A parameter within [`ON_BOUND_OF_RANGE`]
//!   of a bound gets none (the quadratic model does not hold there), and a
//!   warning. The column-scaled `J^T J` is eigen-decomposed: a condition
//!   number over [`ILL_CONDITIONED`] names the parameters of the weakest
//!   direction as not determined by the data, and so does a correlation
//!   above [`HIGH_CORRELATION`] in magnitude.
//!
//! Left to callers: choosing data and free parameters, cross-validation
//! ([`super::cross`]).

use super::problem::Problem;
use super::FitError;
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{DMatrix, DVector, Dyn, Owned, SymmetricEigen};

/// Finite-difference step, as a fraction of a parameter's bound range.
pub const FD_STEP_OF_RANGE: f64 = 1e-4;
/// A parameter this close to a bound (fraction of its range) is on it.
pub const ON_BOUND_OF_RANGE: f64 = 1e-3;
/// Condition number of the column-scaled `J^T J` above which the data do
/// not determine every parameter.
pub const ILL_CONDITIONED: f64 = 1e8;
/// |correlation| above which two parameters are not told apart.
pub const HIGH_CORRELATION: f64 = 0.995;
/// Residual evaluations per start, per (free parameter + 1).
pub const PATIENCE: usize = 30;
/// Default number of starts: enough quasi-random points to find the
/// distinct minima of a 5-7 parameter wind (docs/design.md §15).
pub const DEFAULT_STARTS: usize = 64;
/// Starts are drawn this far inside the bounds (fraction of the range).
const START_MARGIN_OF_RANGE: f64 = 0.05;
/// Quasi-random points tried per start wanted (points that break a
/// constraint are skipped).
pub const START_TRIES: usize = 8;
/// Weight of the solver's penalty residual per unit of flux excess (flux
/// over the flow rate, as a share of it): 1 % over costs as much as a
/// residual of [`FLUX_PENALTY`] / 100 sigmas.
pub const FLUX_PENALTY: f64 = 300.0;

/// How to fit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FitOptions {
    /// Number of starts (at least 1).
    pub starts: usize,
    /// Seed of the random starts.
    pub seed: u64,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            starts: DEFAULT_STARTS,
            seed: 1,
        }
    }
}

/// One start's outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct StartReport {
    /// Where it began.
    pub from: Vec<f64>,
    /// Where it ended.
    pub to: Vec<f64>,
    /// Its cost `sum r^2`.
    pub cost: f64,
    /// Why the solver stopped.
    pub termination: String,
}

/// A finished fit.
#[derive(Debug, Clone, PartialEq)]
pub struct FitResult {
    /// The estimate, one per free parameter.
    pub params: Vec<f64>,
    /// Standard errors (None: on a bound or not determined).
    pub std_errors: Vec<Option<f64>>,
    /// Correlation matrix (NaN where undefined).
    pub correlation: Vec<Vec<f64>>,
    /// Cost `sum r^2` at the starting values of start 0.
    pub initial_cost: f64,
    /// Cost at the estimate.
    pub cost: f64,
    /// Observations.
    pub observations: usize,
    /// `sqrt(cost / (m - n))`: the residuals' spread in units of their sigmas.
    pub residual_scale: f64,
    /// Condition number of the column-scaled `J^T J`.
    pub condition: f64,
    /// Identifiability and bound warnings, one per line.
    pub warnings: Vec<String>,
    /// Every start.
    pub starts: Vec<StartReport>,
}

/// Fit `problem`'s free parameters to items `subset`; start 0 is `from`
/// (default: the vortex file's values).
pub fn fit(
    problem: &Problem,
    subset: &[usize],
    opts: &FitOptions,
    from: Option<&[f64]>,
) -> Result<FitResult, FitError> {
    let n = problem.free.len();
    let m = problem.count_obs(subset);
    if n == 0 {
        return Err(FitError::NoFreeParameters);
    }
    if m < n {
        return Err(FitError::TooFewObservations {
            observations: m,
            free: n,
        });
    }
    let initial = clamp_inside(problem, from.unwrap_or(&problem.initial(subset)));
    let initial_cost = cost_of(&problem.residuals(subset, &initial));
    let froms = start_points(problem, subset, initial.clone(), opts)?;
    let starts: Vec<StartReport> = {
        use rayon::prelude::*;
        froms
            .into_par_iter()
            .map(|from| run_start(problem, subset, from))
            .collect()
    };
    let best = starts
        .iter()
        .min_by(|a, b| a.cost.total_cmp(&b.cost))
        .map(|s| s.to.clone())
        .unwrap_or(initial);
    let r = problem.residuals(subset, &best);
    let cost = cost_of(&r);
    let j = jacobian(problem, subset, &best, &r);
    let dof = (m - n) as f64;
    let s2 = if dof > 0.0 { cost / dof } else { f64::NAN };
    let (std_errors, correlation, condition, mut warnings) = uncertainty(problem, &best, &j, s2);
    if dof == 0.0 {
        warnings.push(format!(
            "{m} observations for {n} free parameters leave no degrees of freedom: the fit is exact and has no standard errors"
        ));
    }
    Ok(FitResult {
        params: best,
        std_errors,
        correlation,
        initial_cost,
        cost,
        observations: m,
        residual_scale: s2.sqrt(),
        condition,
        warnings,
        starts,
    })
}

/// The starts of a fit: `initial` (the vortex file's values), then
/// `opts.starts - 1` quasi-random points (a scrambled low-discrepancy
/// sequence, [`crate::bayes::quasi_random_points`]) spread over each free
/// parameter's bounds ([`super::FreeParam::spread`]), skipping points that
/// break a constraint of the priors (at most [`START_TRIES`] times the
/// starts are tried).
pub fn start_points(
    problem: &Problem,
    subset: &[usize],
    initial: Vec<f64>,
    opts: &FitOptions,
) -> Result<Vec<Vec<f64>>, FitError> {
    let want = opts.starts.max(1);
    let mut out = vec![initial];
    if want == 1 {
        return Ok(out);
    }
    let n = problem.free.len();
    let tries = (want - 1) * START_TRIES;
    let points =
        crate::bayes::quasi_random_points(tries, n, opts.seed).map_err(|e| FitError::Param {
            name: "starts".into(),
            reason: e.to_string(),
        })?;
    for u in points {
        if out.len() >= want {
            break;
        }
        let p: Vec<f64> = problem
            .free
            .iter()
            .zip(&u)
            .map(|(f, &x)| {
                f.spread(START_MARGIN_OF_RANGE + (1.0 - 2.0 * START_MARGIN_OF_RANGE) * x)
            })
            .collect();
        if problem.violation(subset, &p).is_none() {
            out.push(p);
        }
    }
    Ok(out)
}

/// `sum r^2`.
pub fn cost_of(r: &[f64]) -> f64 {
    r.iter().map(|x| x * x).sum()
}

/// `p` moved at least [`ON_BOUND_OF_RANGE`] inside each bound (the sine
/// transform has no slope on a bound).
fn clamp_inside(problem: &Problem, p: &[f64]) -> Vec<f64> {
    problem
        .free
        .iter()
        .zip(p)
        .map(|(f, &x)| {
            let e = 2.0 * ON_BOUND_OF_RANGE * (f.max - f.min);
            x.clamp(f.min + e, f.max - e)
        })
        .collect()
}

fn run_start(problem: &Problem, subset: &[usize], from: Vec<f64>) -> StartReport {
    let u: Vec<f64> = problem
        .free
        .iter()
        .zip(&from)
        .map(|(f, &p)| {
            (2.0 * (p - f.min) / (f.max - f.min) - 1.0)
                .clamp(-1.0, 1.0)
                .asin()
        })
        .collect();
    let m = problem.count_obs(subset).max(1) as f64;
    let prior_scale = (cost_of(&problem.residuals(subset, &from)) / m)
        .sqrt()
        .max(1.0);
    let mut lm = Bounded {
        problem,
        subset,
        u: DVector::from_vec(u),
        p: from.clone(),
        r: DVector::zeros(0),
        prior_scale,
    };
    lm.set_params(&lm.u.clone());
    let solver = LevenbergMarquardt::new()
        .with_patience(PATIENCE)
        .with_ftol(1e-10)
        .with_xtol(1e-8);
    let (done, report) = solver.minimize(lm);
    StartReport {
        from,
        cost: cost_of(&problem.residuals(subset, &done.p)),
        to: done.p.clone(),
        termination: format!("{:?}", report.termination),
    }
}

/// The solver's view: unbounded `u`, physical `p`.
struct Bounded<'a> {
    problem: &'a Problem,
    subset: &'a [usize],
    u: DVector<f64>,
    p: Vec<f64>,
    r: DVector<f64>,
    /// The residuals' spread at the start, which scales the normal priors'
    /// residuals (module docs).
    prior_scale: f64,
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Bounded<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, u: &DVector<f64>) {
        self.u = u.clone();
        self.p = self
            .problem
            .free
            .iter()
            .zip(u.iter())
            .map(|(f, &ui)| f.min + (f.max - f.min) * 0.5 * (1.0 + ui.sin()))
            .collect();
        self.r = DVector::from_vec(solver_residuals(
            self.problem,
            self.subset,
            &self.p,
            self.prior_scale,
        ));
    }

    fn params(&self) -> DVector<f64> {
        self.u.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        Some(self.r.clone())
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let scale = self.prior_scale;
        let mut j = jacobian_of(
            &|q: &[f64]| solver_residuals(self.problem, self.subset, q, scale),
            self.problem,
            &self.p,
            self.r.as_slice(),
        );
        for (c, f) in self.problem.free.iter().enumerate() {
            let dp_du = 0.5 * (f.max - f.min) * self.u[c].cos();
            j.column_mut(c).scale_mut(dp_du);
        }
        Some(j)
    }
}

/// The residuals the solver minimises: the data's, then one per normal
/// prior (`(x - mean) / sd` times `scale`, the residuals' spread, so that it
/// weighs as the prior does against a likelihood of that spread), then the
/// flux-limit penalty ([`FLUX_PENALTY`] times the excess).
pub fn solver_residuals(problem: &Problem, subset: &[usize], p: &[f64], scale: f64) -> Vec<f64> {
    let mut r = problem.residuals(subset, p);
    for (f, &x) in problem.free.iter().zip(p) {
        if let crate::wind::PriorShape::Normal { mean, sd } = f.prior.shape {
            r.push(scale * (x - mean) / sd);
        }
    }
    if problem.constraints.as_ref().is_some_and(|c| c.flux_limit) {
        r.push(FLUX_PENALTY * problem.flux_excess(subset, p));
    }
    r
}

/// Forward-difference Jacobian of the data residuals in `p`.
pub fn jacobian(problem: &Problem, subset: &[usize], p: &[f64], r0: &[f64]) -> DMatrix<f64> {
    jacobian_of(&|q: &[f64]| problem.residuals(subset, q), problem, p, r0)
}

/// Forward-difference Jacobian of `residuals` at `p` (`r0` its value
/// there), with the step of [`FD_STEP_OF_RANGE`] of each bound range
/// pointed inward at a bound; columns in parallel (rayon, so fits run in
/// parallel without oversubscribing the cores).
fn jacobian_of(
    residuals: &(dyn Fn(&[f64]) -> Vec<f64> + Sync),
    problem: &Problem,
    p: &[f64],
    r0: &[f64],
) -> DMatrix<f64> {
    use rayon::prelude::*;
    let n = p.len();
    let cols: Vec<Vec<f64>> = (0..n)
        .into_par_iter()
        .map(|c| {
            let f = &problem.free[c];
            let mut h = FD_STEP_OF_RANGE * (f.max - f.min);
            if p[c] + h > f.max {
                h = -h;
            }
            let mut q = p.to_vec();
            q[c] += h;
            let r1 = residuals(&q);
            r1.iter().zip(r0).map(|(a, b)| (a - b) / h).collect()
        })
        .collect();
    let m = r0.len();
    DMatrix::from_fn(m, n, |i, c| cols[c].get(i).copied().unwrap_or(0.0))
}

type Uncertainty = (Vec<Option<f64>>, Vec<Vec<f64>>, f64, Vec<String>);

/// Standard errors, correlations, condition number and warnings at `p`.
fn uncertainty(problem: &Problem, p: &[f64], j: &DMatrix<f64>, s2: f64) -> Uncertainty {
    let n = p.len();
    let names: Vec<&str> = problem.free.iter().map(|f| f.spec.name.as_str()).collect();
    let mut warnings = Vec::new();
    let norms: Vec<f64> = (0..n).map(|c| j.column(c).norm()).collect();
    for (c, &nrm) in norms.iter().enumerate() {
        if nrm.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            warnings.push(format!(
                "{} is not determined by the data: changing it changes no residual",
                names[c]
            ));
        }
    }
    let d = DVector::from_iterator(
        n,
        norms.iter().map(|&x| if x > 0.0 { 1.0 / x } else { 0.0 }),
    );
    let jtj = j.transpose() * j;
    let a = DMatrix::from_fn(n, n, |i, k| d[i] * jtj[(i, k)] * d[k]);
    let eig = SymmetricEigen::new(a.clone());
    let (mut lo, mut hi, mut lo_at) = (f64::INFINITY, 0.0f64, 0);
    for (i, &l) in eig.eigenvalues.iter().enumerate() {
        if l < lo {
            lo = l;
            lo_at = i;
        }
        hi = hi.max(l);
    }
    let condition = if lo > 0.0 { hi / lo } else { f64::INFINITY };
    if condition > ILL_CONDITIONED {
        let v = eig.eigenvectors.column(lo_at);
        let weak: Vec<&str> = (0..n)
            .filter(|&i| v[i].abs() > 0.3)
            .map(|i| names[i])
            .collect();
        warnings.push(format!(
            "the data cannot determine {} (J^T J is ill-conditioned, condition number {:.1e}): \
             their combination along the weakest direction leaves the residuals unchanged",
            weak.join(" and "),
            condition
        ));
    }
    // Pseudo-inverse of the scaled matrix over the well-determined directions.
    let mut inv = DMatrix::zeros(n, n);
    for (i, &l) in eig.eigenvalues.iter().enumerate() {
        if l > hi / ILL_CONDITIONED && l > 0.0 {
            let v = eig.eigenvectors.column(i);
            inv += (v * v.transpose()) / l;
        }
    }
    let cov = DMatrix::from_fn(n, n, |i, k| s2 * d[i] * inv[(i, k)] * d[k]);
    let on_bound: Vec<bool> = problem
        .free
        .iter()
        .zip(p)
        .map(|(f, &x)| {
            let e = ON_BOUND_OF_RANGE * (f.max - f.min);
            x <= f.min + e || x >= f.max - e
        })
        .collect();
    for (c, f) in problem.free.iter().enumerate() {
        if on_bound[c] {
            let which = if p[c] - f.min < f.max - p[c] {
                f.min
            } else {
                f.max
            };
            warnings.push(format!(
                "{} ends on its bound {} (bounds {}..{}): its standard error is not valid, and the model family may be compensating for something it lacks",
                f.spec.name, which, f.min, f.max
            ));
        }
    }
    let determined = |c: usize| {
        norms[c] > 0.0
            && !(condition > ILL_CONDITIONED && eig.eigenvectors.column(lo_at)[c].abs() > 0.3)
    };
    let std_errors = (0..n)
        .map(|c| {
            let v = cov[(c, c)];
            (determined(c) && !on_bound[c] && v.is_finite() && v > 0.0).then(|| v.sqrt())
        })
        .collect();
    let mut correlation = vec![vec![f64::NAN; n]; n];
    for i in 0..n {
        for k in 0..n {
            let q = cov[(i, i)] * cov[(k, k)];
            if q > 0.0 {
                correlation[i][k] = cov[(i, k)] / q.sqrt();
            }
        }
    }
    for i in 0..n {
        for k in i + 1..n {
            let c = correlation[i][k];
            if c.abs() > HIGH_CORRELATION {
                warnings.push(format!(
                    "{} and {} are not told apart by the data (correlation {:.4})",
                    names[i], names[k], c
                ));
            }
        }
    }
    (std_errors, correlation, condition, warnings)
}
