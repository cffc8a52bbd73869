//! Camera 2's pixel at a fractional frame, and the streaming pairing of two
//! pixel logs by fractional sync frames (docs/design.md §3, §13).
//!
//! Camera-1 frame `f` shows the instant camera 2 shows at fractional frame
//! `g = f - sync1 + sync2`. With `g0 = floor(g)`, `t = g - g0`:
//!
//! * `t = 0` and frame `g0` logged: the pixel as logged (`exact`);
//! * frames `g0 - 1 ..= g0 + 2` logged (four consecutive): the Lagrange cubic
//!   through them, evaluated at `t` (`cubic`);
//! * only three consecutive frames around `g` (`g0`, `g0 + 1` and one
//!   neighbour; next to a gap or an end of the log): the quadratic through
//!   them (`quadratic`);
//! * otherwise the row is dropped (a line through two frames would be off by
//!   about a pixel at the speeds where sub-frame sync matters).
//!
//! No interpolant ever spans a missing frame. Every interpolant passes
//! through the logged pixels, so the pixel is continuous in `g`. No thesis
//! equation; the study paired whole frames. Mapping and triangulating the
//! pairs is the caller's ([`super::build_track`]).

use super::pairing::{Pair, PairCounts};
use crate::io::CsvError;
use crate::pixel_log::{PixelLogReader, PixelObs};
use crate::track::PairKind;
use std::collections::VecDeque;
use std::io::BufRead;

/// Fewest consecutive camera-2 frames an interpolated pixel is made from.
pub const MIN_INTERP_FRAMES: usize = 3;

/// Frames of camera 2 (relative to `g0`) the interpolants may use.
const NODES: [i64; 4] = [-1, 0, 1, 2];

/// Lagrange weights of `nodes` (at most four) at `t`, in node order; the
/// entries past `nodes.len()` are 0.
fn lagrange_weights(nodes: &[i64], t: f64) -> [f64; 4] {
    let mut w = [0.0; 4];
    for (wj, &xj) in w.iter_mut().zip(nodes) {
        *wj = nodes
            .iter()
            .filter(|&&xm| xm != xj)
            .map(|&xm| (t - xm as f64) / (xj - xm) as f64)
            .product();
    }
    w
}

/// Camera 2's pixel found at a fractional frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interpolated {
    /// The pixel, with the frame (and log line) nearest the instant.
    pub obs: PixelObs,
    /// How it was found.
    pub kind: PairKind,
    /// The pixel's image velocity at the instant, px per frame: the
    /// derivative of the interpolant (at a logged frame, of the cubic,
    /// quadratic or line through its logged neighbours); `None` with no
    /// logged neighbour. Used for the covariance of an uncertain sync.
    pub velocity_px_per_frame: Option<[f64; 2]>,
}

/// Derivative of the Lagrange weights of `nodes` (at most four) at `t`, in
/// node order; the entries past `nodes.len()` are 0.
fn lagrange_slopes(nodes: &[i64], t: f64) -> [f64; 4] {
    let mut w = [0.0; 4];
    for (wj, &xj) in w.iter_mut().zip(nodes) {
        *wj = nodes
            .iter()
            .filter(|&&xk| xk != xj)
            .map(|&xk| {
                let rest: f64 = nodes
                    .iter()
                    .filter(|&&xm| xm != xj && xm != xk)
                    .map(|&xm| (t - xm as f64) / (xj - xm) as f64)
                    .product();
                rest / (xj - xk) as f64
            })
            .sum();
    }
    w
}

/// Weighted sum of the pixels at frames `g0 + nodes`.
fn combine(
    at: &dyn Fn(i64) -> Option<PixelObs>,
    g0: i64,
    nodes: &[i64],
    w: &[f64],
) -> Option<[f64; 2]> {
    let (mut u, mut v) = (0.0, 0.0);
    for (&n, wj) in nodes.iter().zip(w) {
        let o = at(g0 + n)?;
        u += wj * o.u_px;
        v += wj * o.v_px;
    }
    Some([u, v])
}

/// Node sets tried, in order, for the velocity at a logged frame.
const VELOCITY_NODES_AT_FRAME: [&[i64]; 6] = [
    &NODES,
    &[-1, 0, 1],
    &[0, 1, 2],
    &[-2, -1, 0],
    &[0, 1],
    &[-1, 0],
];

/// Camera 2's pixel at fractional frame `g`, from `obs` (sorted by frame,
/// as the log reader guarantees), with how it was found and its image
/// velocity; `None` when fewer than [`MIN_INTERP_FRAMES`] consecutive
/// frames surround `g`.
pub fn interpolate_obs(obs: &[PixelObs], g: f64) -> Option<Interpolated> {
    let g0f = g.floor();
    let t = g - g0f;
    // Frames are i64 and `g` is bounded by the caller's checked syncs.
    let g0 = g0f as i64;
    let at = |frame: i64| {
        obs.binary_search_by_key(&frame, |o| o.frame)
            .ok()
            .map(|i| obs[i])
    };
    let here = at(g0)?;
    if t == 0.0 {
        let velocity = VELOCITY_NODES_AT_FRAME.iter().find_map(|nodes| {
            nodes.iter().all(|&n| at(g0 + n).is_some()).then_some(())?;
            combine(&at, g0, nodes, &lagrange_slopes(nodes, 0.0))
        });
        return Some(Interpolated {
            obs: here,
            kind: PairKind::Exact,
            velocity_px_per_frame: velocity,
        });
    }
    let next = at(g0 + 1)?;
    let (before, after) = (at(g0 - 1), at(g0 + 2));
    let (nodes, kind): (&[i64], PairKind) = match (before, after) {
        (Some(_), Some(_)) => (&NODES, PairKind::Cubic),
        (Some(_), None) => (&NODES[..3], PairKind::Quadratic),
        (None, Some(_)) => (&NODES[1..], PairKind::Quadratic),
        (None, None) => return None,
    };
    let [u, v] = combine(&at, g0, nodes, &lagrange_weights(nodes, t))?;
    let velocity = combine(&at, g0, nodes, &lagrange_slopes(nodes, t));
    let nearest = if t < 0.5 { here } else { next };
    Some(Interpolated {
        obs: PixelObs {
            u_px: u,
            v_px: v,
            ..nearest
        },
        kind,
        velocity_px_per_frame: velocity,
    })
}

/// A pairing of two streamed logs by fractional sync frames: camera 1's
/// frames as logged, camera 2's interpolated at their instants. Memory
/// holds a few camera-2 frames.
pub struct InterpPairing<R1, R2> {
    log1: PixelLogReader<R1>,
    log2: PixelLogReader<R2>,
    /// `sync2 - sync1`, frames.
    delta: f64,
    /// Camera-2 frames around the current instant.
    window: VecDeque<PixelObs>,
    /// Whether each frame of `window` was used by a pair.
    used: VecDeque<bool>,
    log2_done: bool,
    counts: PairCounts,
}

impl<R1: BufRead, R2: BufRead> InterpPairing<R1, R2> {
    /// Pair `log1` and `log2` with camera-1 frame `f` at camera-2 frame
    /// `f - sync1 + sync2`.
    pub fn new(log1: PixelLogReader<R1>, log2: PixelLogReader<R2>, sync1: f64, sync2: f64) -> Self {
        InterpPairing {
            log1,
            log2,
            delta: sync2 - sync1,
            window: VecDeque::new(),
            used: VecDeque::new(),
            log2_done: false,
            counts: PairCounts::default(),
        }
    }

    fn read2(&mut self) -> Result<(), CsvError> {
        match self.log2.next_obs()? {
            Some(o) => {
                self.counts.seen2 += 1;
                self.window.push_back(o);
                self.used.push_back(false);
            }
            None => self.log2_done = true,
        }
        Ok(())
    }

    fn evict_before(&mut self, frame: i64) {
        while self.window.front().is_some_and(|o| o.frame < frame) {
            self.window.pop_front();
            if let Some(used) = self.used.pop_front() {
                self.counts.only2 += usize::from(!used);
            }
        }
    }

    /// The next pair in camera-1 frame order (its key is the camera-1
    /// frame), or `None` when camera 1's log is exhausted (the rest of
    /// camera 2's is counted as unpaired).
    pub fn next_pair(&mut self) -> Result<Option<Pair>, CsvError> {
        loop {
            let Some(a) = self.log1.next_obs()? else {
                while !self.log2_done {
                    self.read2()?;
                }
                self.evict_before(i64::MAX);
                return Ok(None);
            };
            self.counts.seen1 += 1;
            let g = a.frame as f64 + self.delta;
            let g0 = g.floor() as i64;
            let last_node = g0.saturating_add(NODES[3]);
            // Evict while reading, so frames far before the instant never
            // pile up.
            loop {
                self.evict_before(g0.saturating_add(NODES[0]));
                if self.log2_done || self.window.back().is_some_and(|o| o.frame > last_node) {
                    break;
                }
                self.read2()?;
            }
            let Some(found) = interpolate_obs(self.window.make_contiguous(), g) else {
                self.counts.only1 += 1;
                continue;
            };
            let kind = found.kind;
            for (o, used) in self.window.iter().zip(self.used.iter_mut()) {
                *used |= o.frame == g0 || (kind != PairKind::Exact && o.frame == g0 + 1);
            }
            return Ok(Some(Pair {
                key: a.frame,
                obs1: a,
                obs2: found.obs,
                kind,
                velocity2_px_per_frame: found.velocity_px_per_frame,
            }));
        }
    }

    /// Counts so far (complete once [`InterpPairing::next_pair`] returned
    /// `None`).
    pub fn counts(&self) -> PairCounts {
        self.counts
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn log(frames: &[i64], f: impl Fn(f64) -> [f64; 2]) -> Vec<PixelObs> {
        frames
            .iter()
            .map(|&k| {
                let [u, v] = f(k as f64);
                PixelObs {
                    frame: k,
                    u_px: u,
                    v_px: v,
                    line: k as usize + 2,
                    sigma_px: None,
                }
            })
            .collect()
    }

    #[test]
    fn cubic_is_exact_for_cubics_and_quadratic_for_quadratics() {
        let cubic = |x: f64| [2.0 + x - 0.5 * x * x + 0.1 * x * x * x, 3.0 * x];
        let obs = log(&[3, 4, 5, 6, 7], cubic);
        let Interpolated {
            obs: o, kind: k, ..
        } = interpolate_obs(&obs, 5.37).unwrap();
        assert_eq!(k, PairKind::Cubic);
        assert_relative_eq!(o.u_px, cubic(5.37)[0], epsilon = 1e-9);
        assert_relative_eq!(o.v_px, cubic(5.37)[1], epsilon = 1e-9);
        assert_eq!(o.frame, 5);
        // The velocity is the cubic's derivative, between frames and at one.
        let slope = |x: f64| [1.0 - x + 0.3 * x * x, 3.0];
        for g in [5.37, 5.0] {
            let w = interpolate_obs(&obs, g)
                .unwrap()
                .velocity_px_per_frame
                .unwrap();
            assert_relative_eq!(w[0], slope(g)[0], epsilon = 1e-9);
            assert_relative_eq!(w[1], slope(g)[1], epsilon = 1e-9);
        }
        // At the end of the log: the quadratic through 5, 6, 7.
        let quad = |x: f64| [1.0 - x * x, 0.5 * x];
        let obs = log(&[3, 4, 5, 6, 7], quad);
        let Interpolated {
            obs: o, kind: k, ..
        } = interpolate_obs(&obs, 6.8).unwrap();
        assert_eq!((k, o.frame), (PairKind::Quadratic, 7));
        assert_relative_eq!(o.u_px, quad(6.8)[0], epsilon = 1e-9);
        // Exact frames are returned as logged, fractional ones past the end
        // or across a gap are not made.
        assert_eq!(interpolate_obs(&obs, 7.0).unwrap().kind, PairKind::Exact);
        assert!(interpolate_obs(&obs, 7.2).is_none());
        // At the last frame the velocity comes from its logged neighbours
        // (the quadratic through 5, 6, 7 here); a lone frame has none.
        let end = interpolate_obs(&obs, 7.0)
            .unwrap()
            .velocity_px_per_frame
            .unwrap();
        assert_relative_eq!(end[0], -14.0, epsilon = 1e-9);
        let pair = log(&[3, 4], quad);
        let line = interpolate_obs(&pair, 4.0)
            .unwrap()
            .velocity_px_per_frame
            .unwrap();
        assert_relative_eq!(line[0], quad(4.0)[0] - quad(3.0)[0], epsilon = 1e-9);
        let lone = log(&[3], quad);
        assert_eq!(
            interpolate_obs(&lone, 3.0).unwrap().velocity_px_per_frame,
            None
        );
        let gappy = log(&[3, 4, 6, 7, 8], quad);
        assert!(interpolate_obs(&gappy, 4.5).is_none());
        assert!(interpolate_obs(&gappy, 3.5).is_none());
        assert_eq!(
            interpolate_obs(&gappy, 6.5).unwrap().kind,
            PairKind::Quadratic
        );
    }

    #[test]
    fn streaming_pairs_match_the_slice_interpolation_and_count_leftovers() {
        let f = |x: f64| [10.0 * x.sin(), x * x];
        let l1 = log(&(0..20).collect::<Vec<_>>(), f);
        let frames2: Vec<i64> = (20..45).filter(|k| *k != 30).collect();
        let l2 = log(&frames2, |x| f(x - 25.4));
        let text = |l: &[PixelObs]| {
            let mut s = String::from("frame,u_px,v_px\n");
            for o in l {
                s.push_str(&format!("{},{},{}\n", o.frame, o.u_px, o.v_px));
            }
            s
        };
        let (t1, t2) = (text(&l1), text(&l2));
        let r1 = PixelLogReader::from_reader("l1".as_ref(), t1.as_bytes()).unwrap();
        let r2 = PixelLogReader::from_reader("l2".as_ref(), t2.as_bytes()).unwrap();
        let mut p = InterpPairing::new(r1, r2, 0.0, 25.4);
        let mut n = 0;
        while let Some(pair) = p.next_pair().unwrap() {
            let Interpolated {
                obs: o, kind: k, ..
            } = interpolate_obs(&l2, pair.key as f64 + 25.4).unwrap();
            assert_eq!(pair.kind, k);
            assert_eq!((pair.obs2.frame, pair.obs2.u_px), (o.frame, o.u_px));
            assert!(o.frame != 30);
            n += 1;
        }
        let c = p.counts();
        assert_eq!((c.seen1, c.seen2), (20, 24));
        // Camera-1 frames 0..=18 need camera-2 frames up to 44; frame 4
        // (g = 29.4) and 5 (g = 30.4) touch the gap at 30 and frame 19
        // (g = 44.4) is past the end.
        assert_eq!(c.only1 + n, 20);
        assert_eq!(c.only1, 3, "{c:?}");
        assert_eq!(c.only2, 5, "{c:?}");
    }
}
