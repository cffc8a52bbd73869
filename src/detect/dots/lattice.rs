//! Orders dot centres into lattice columns and rows.
//!
//! 1. The 4 nearest neighbours of every dot give neighbour vectors; their
//!    directions modulo 90 deg (averaged as `exp(4 i theta)`) give the lattice
//!    orientation, robust to rotation and to the wrong-axis mix-ups of
//!    clustering modulo 180 deg.
//! 2. The axis nearer the image `u` axis (pointing right) is `e1` (columns),
//!    the other one pointing up (`v` decreasing) is `e2` (rows).
//! 3. From a seed dot near the middle the lattice is grown breadth-first. A
//!    neighbour node is predicted from already placed dots (linear
//!    extrapolation along the row/column and parallelogram completion), or
//!    from the local step vectors when nothing else is known, so perspective
//!    and barrel distortion are followed. The unique dot within
//!    [`MATCH_TOLERANCE`] of the local spacing is accepted; two candidates
//!    are ambiguous and nothing is placed. An empty node is bridged by jumps
//!    of up to [`MAX_JUMP`] steps (missing dots or rows). A dot already
//!    placed elsewhere is never placed twice.

use std::collections::{HashMap, VecDeque};

use nalgebra::{Matrix3, Matrix3x2, RowVector2, Vector3};

use super::centroid::solve3;
use super::neighbours::{add, knn, norm, scale, sub, Buckets, V2};
use super::DetectGridError;
use crate::stats::median;

/// Accept a dot within this fraction of the local spacing of the prediction.
pub(crate) const MATCH_TOLERANCE: f64 = 0.3;
/// Longest jump over missing nodes, in lattice steps.
pub(crate) const MAX_JUMP: i32 = 3;
/// Fewest placed 3x3 neighbours for the local affine check.
const MIN_AFFINE_NEIGHBOURS: usize = 4;
/// Neighbours considered per dot for the orientation estimate.
const K_NEIGHBOURS: usize = 4;
/// A neighbour counts for the orientation when closer than this multiple of
/// the dot's nearest-neighbour distance.
const NEIGHBOUR_RATIO: f64 = 1.3;
/// Minimum length of the mean `exp(4 i theta)` vector (1 = perfect lattice).
const MIN_ORIENTATION_COHERENCE: f64 = 0.4;
/// A neighbour vector belongs to an axis when within this angle of it, rad.
const AXIS_ANGLE_TOL: f64 = 0.35;
/// Number of seeds tried when the first one reaches few dots.
const MAX_SEEDS: usize = 6;
/// A growth that places this fraction of the dots stops the seed search.
const GOOD_COVERAGE: f64 = 0.6;

/// What became of one dot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Status {
    /// Placed at column, row (seed-relative).
    Placed(i32, i32),
    /// Matched by a node together with another dot.
    Ambiguous,
    /// Never matched.
    Unreached,
    /// Placed, then failed the local affine check.
    Inconsistent,
}

/// Result of [`order`].
pub(crate) struct Lattice {
    /// One per input point.
    pub status: Vec<Status>,
    /// Median distance between placed lattice neighbours, px.
    pub spacing_px: f64,
}

const DIRS: [(i32, i32); 4] = [(1, 0), (-1, 0), (0, 1), (0, -1)];

struct Grower<'a> {
    pts: &'a [V2],
    buckets: &'a Buckets,
    cell_of: HashMap<(i32, i32), usize>,
    node_of: Vec<Option<(i32, i32)>>,
    /// Step vectors (+column, +row) per point.
    steps: Vec<[V2; 2]>,
    ambiguous: Vec<bool>,
}

impl Grower<'_> {
    fn pos(&self, c: (i32, i32)) -> Option<V2> {
        self.cell_of.get(&c).map(|&k| self.pts[k])
    }

    fn step(&self, k: usize, d: (i32, i32)) -> V2 {
        let s = self.steps[k];
        match d {
            (1, 0) => s[0],
            (-1, 0) => scale(s[0], -1.0),
            (0, 1) => s[1],
            _ => scale(s[1], -1.0),
        }
    }

    /// Predicted position of node `t`, reached from placed point `k` by `n`
    /// steps along `d`.
    fn predict(&self, t: (i32, i32), k: usize, d: (i32, i32), n: i32) -> V2 {
        let mut acc = [0.0, 0.0];
        let mut cnt = 0.0;
        if n == 1 {
            for &dd in &DIRS {
                let nb = (t.0 - dd.0, t.1 - dd.1);
                let Some(pn) = self.pos(nb) else { continue };
                if let Some(pnn) = self.pos((nb.0 - dd.0, nb.1 - dd.1)) {
                    acc = add(acc, sub(scale(pn, 2.0), pnn));
                    cnt += 1.0;
                }
                for &pp in &DIRS {
                    if pp.0 * dd.0 + pp.1 * dd.1 != 0 {
                        continue;
                    }
                    let side = (t.0 - pp.0, t.1 - pp.1);
                    let diag = (nb.0 - pp.0, nb.1 - pp.1);
                    if let (Some(ps), Some(pd)) = (self.pos(side), self.pos(diag)) {
                        acc = add(acc, sub(add(pn, ps), pd));
                        cnt += 1.0;
                    }
                }
            }
        }
        if cnt > 0.0 {
            scale(acc, 1.0 / cnt)
        } else {
            add(self.pts[k], scale(self.step(k, d), f64::from(n)))
        }
    }

    fn refine_steps(&mut self, k: usize, t: (i32, i32)) {
        for axis in 0..2 {
            let e = if axis == 0 { (1, 0) } else { (0, 1) };
            let fwd = self.pos((t.0 + e.0, t.1 + e.1));
            let back = self.pos((t.0 - e.0, t.1 - e.1));
            let p = self.pts[k];
            let s = match (fwd, back) {
                (Some(f), Some(b)) => Some(scale(sub(f, b), 0.5)),
                (Some(f), None) => Some(sub(f, p)),
                (None, Some(b)) => Some(sub(p, b)),
                (None, None) => None,
            };
            if let Some(s) = s {
                self.steps[k][axis] = s;
            }
        }
    }

    fn place(&mut self, k: usize, t: (i32, i32), steps: [V2; 2]) {
        self.cell_of.insert(t, k);
        self.node_of[k] = Some(t);
        self.steps[k] = steps;
        self.refine_steps(k, t);
    }

    /// Tries the neighbours of placed point `k`; returns newly placed points.
    fn expand(&mut self, k: usize) -> Vec<usize> {
        let mut new = Vec::new();
        let Some(c) = self.node_of[k] else { return new };
        for &d in &DIRS {
            for n in 1..=MAX_JUMP {
                let t = (c.0 + d.0 * n, c.1 + d.1 * n);
                if self.cell_of.contains_key(&t) {
                    break;
                }
                let step = self.step(k, d);
                let tol = MATCH_TOLERANCE * norm(step);
                let pred = self.predict(t, k, d, n);
                let cands = self.buckets.within(self.pts, pred, tol);
                match cands.len() {
                    0 => continue, // empty node: try to jump over it
                    1 => {
                        let q = cands[0].0;
                        if self.node_of[q].is_none() {
                            let along = scale(sub(self.pts[q], self.pts[k]), 1.0 / f64::from(n));
                            let mut st = self.steps[k];
                            let axis = if d.0 != 0 { 0 } else { 1 };
                            st[axis] = if d.0 + d.1 > 0 {
                                along
                            } else {
                                scale(along, -1.0)
                            };
                            self.place(q, t, st);
                            new.push(q);
                        }
                        break;
                    }
                    _ => {
                        for &(q, _) in &cands {
                            self.ambiguous[q] = true;
                        }
                        break;
                    }
                }
            }
        }
        new
    }
}

/// Placed dots that disagree with the affine fit of their placed 3x3
/// neighbourhood by more than [`MATCH_TOLERANCE`] of the local spacing (needs
/// at least [`MIN_AFFINE_NEIGHBOURS`] neighbours; others are not checked).
fn inconsistent(g: &Grower) -> Vec<usize> {
    let mut bad = Vec::new();
    for (&(i, j), &k) in &g.cell_of {
        // affine fit p = c0 + c1 di + c2 dj (u and v as two right-hand sides)
        let mut ata = Matrix3::<f64>::zeros();
        let mut atb = Matrix3x2::<f64>::zeros();
        let mut cnt = 0;
        for di in -1..=1 {
            for dj in -1..=1 {
                if di == 0 && dj == 0 {
                    continue;
                }
                let Some(p) = g.pos((i + di, j + dj)) else {
                    continue;
                };
                let row = Vector3::new(1.0, f64::from(di), f64::from(dj));
                ata += row * row.transpose();
                atb += row * RowVector2::new(p[0], p[1]);
                cnt += 1;
            }
        }
        if cnt < MIN_AFFINE_NEIGHBOURS {
            continue;
        }
        let Some(fit) = solve3(&ata, &atb) else {
            continue;
        };
        let spacing = 0.5 * (fit.row(1).norm() + fit.row(2).norm());
        let p = g.pts[k];
        if (p[0] - fit[(0, 0)]).hypot(p[1] - fit[(0, 1)]) > MATCH_TOLERANCE * spacing {
            bad.push(k);
        }
    }
    bad
}

/// Lattice orientation: `(e1 step, e2 step)` global mean step vectors.
fn orientation(pts: &[V2], nn: &[Vec<(usize, f64)>]) -> Result<(V2, V2), DetectGridError> {
    let mut vecs: Vec<V2> = Vec::new();
    for (i, list) in nn.iter().enumerate() {
        let Some(&(_, d0)) = list.first() else {
            continue;
        };
        for &(j, d) in list {
            if d <= NEIGHBOUR_RATIO * d0 && d > 0.0 {
                vecs.push(sub(pts[j], pts[i]));
            }
        }
    }
    if vecs.is_empty() {
        return Err(DetectGridError::NoLattice {
            why: "no neighbour vectors".into(),
        });
    }
    let (mut c, mut s) = (0.0, 0.0);
    for v in &vecs {
        let th = 4.0 * v[1].atan2(v[0]);
        c += th.cos();
        s += th.sin();
    }
    let coherence = c.hypot(s) / vecs.len() as f64;
    if coherence < MIN_ORIENTATION_COHERENCE {
        return Err(DetectGridError::NoLattice {
            why: format!(
                "neighbour directions are not a square lattice (coherence {coherence:.2})"
            ),
        });
    }
    let th0 = s.atan2(c) / 4.0;
    let a = [th0.cos(), th0.sin()];
    let b = [-th0.sin(), th0.cos()];
    let (mut e1, mut e2) = if a[0].abs() >= b[0].abs() {
        (a, b)
    } else {
        (b, a)
    };
    if e1[0] < 0.0 {
        e1 = scale(e1, -1.0);
    }
    if e2[1] > 0.0 {
        e2 = scale(e2, -1.0);
    }
    let axis_mean = |e: V2| -> Option<V2> {
        let (mut acc, mut n) = ([0.0, 0.0], 0.0);
        for v in &vecs {
            let l = norm(*v);
            let cosang = (v[0] * e[0] + v[1] * e[1]) / l;
            if cosang.abs() >= AXIS_ANGLE_TOL.cos() {
                acc = add(acc, scale(*v, cosang.signum()));
                n += 1.0;
            }
        }
        (n > 0.0).then(|| scale(acc, 1.0 / n))
    };
    match (axis_mean(e1), axis_mean(e2)) {
        (Some(s1), Some(s2)) => Ok((s1, s2)),
        _ => Err(DetectGridError::NoLattice {
            why: "only one lattice direction found".into(),
        }),
    }
}

/// Orders `pts` into a lattice (see the module docs).
pub(crate) fn order(pts: &[V2]) -> Result<Lattice, DetectGridError> {
    let n = pts.len();
    if n < 2 {
        return Err(DetectGridError::TooFewDots {
            found: n,
            needed: super::MIN_DOTS,
        });
    }
    let nn = knn(pts, K_NEIGHBOURS);
    let (s1, s2) = orientation(pts, &nn)?;
    let spacing0 = 0.5 * (norm(s1) + norm(s2));
    if !(spacing0.is_finite() && spacing0 > 0.0) {
        return Err(DetectGridError::NoLattice {
            why: "zero spacing".into(),
        });
    }
    let buckets = Buckets::new(pts, spacing0);

    // seeds: dots nearest the middle of the dot cloud first
    let mut mid = [0.0, 0.0];
    for p in pts {
        mid = add(mid, *p);
    }
    mid = scale(mid, 1.0 / n as f64);
    let mut by_mid: Vec<usize> = (0..n).collect();
    by_mid.sort_by(|&a, &b| norm(sub(pts[a], mid)).total_cmp(&norm(sub(pts[b], mid))));
    let has_all_neighbours = |k: usize| {
        [s1, scale(s1, -1.0), s2, scale(s2, -1.0)].iter().all(|s| {
            buckets
                .within(pts, add(pts[k], *s), MATCH_TOLERANCE * norm(*s))
                .len()
                == 1
        })
    };
    let mut seeds: Vec<usize> = by_mid
        .iter()
        .copied()
        .filter(|&k| has_all_neighbours(k))
        .take(MAX_SEEDS)
        .collect();
    if seeds.is_empty() {
        seeds = by_mid.iter().copied().take(MAX_SEEDS).collect();
    }

    let mut best: Option<Grower> = None;
    let mut best_count = 0usize;
    for &seed in &seeds {
        let mut g = Grower {
            pts,
            buckets: &buckets,
            cell_of: HashMap::new(),
            node_of: vec![None; n],
            steps: vec![[s1, s2]; n],
            ambiguous: vec![false; n],
        };
        g.place(seed, (0, 0), [s1, s2]);
        let mut queue = VecDeque::from([seed]);
        while let Some(k) = queue.pop_front() {
            queue.extend(g.expand(k));
        }
        let count = g.cell_of.len();
        if count > best_count {
            best_count = count;
            best = Some(g);
        }
        if count as f64 >= GOOD_COVERAGE * n as f64 {
            break;
        }
    }
    let g = best.ok_or_else(|| DetectGridError::NoLattice {
        why: "no seed".into(),
    })?;
    if g.cell_of.len() < 2 {
        return Err(DetectGridError::NoLattice {
            why: "no dot has a lattice neighbour".into(),
        });
    }
    let mut g = g;
    let bad = inconsistent(&g);
    for &k in &bad {
        if let Some(c) = g.node_of[k].take() {
            g.cell_of.remove(&c);
        }
    }
    let mut dists = Vec::new();
    for (&(i, j), &k) in &g.cell_of {
        for nb in [(i + 1, j), (i, j + 1)] {
            if let Some(&q) = g.cell_of.get(&nb) {
                dists.push(norm(sub(pts[q], pts[k])));
            }
        }
    }
    let spacing_px = median(&mut dists).unwrap_or(spacing0);
    let status = (0..n)
        .map(|k| match g.node_of[k] {
            Some((i, j)) => Status::Placed(i, j),
            None if bad.contains(&k) => Status::Inconsistent,
            None if g.ambiguous[k] => Status::Ambiguous,
            None => Status::Unreached,
        })
        .collect();
    Ok(Lattice { status, spacing_px })
}
