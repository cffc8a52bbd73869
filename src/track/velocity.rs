//! Velocities of a streamed track by finite differences on the actual frame
//! times: the three-point central difference for unequal steps inside
//! (second order), one-sided differences at the two ends. Across a gap the
//! same formula uses the real time step, so it stays consistent but is less
//! accurate there (rows after a gap are flagged by the caller).

use crate::track::{StereoCols, TrackRow};
use crate::Vec3;

#[derive(Debug, Clone, Copy)]
struct Item {
    time_s: f64,
    frame: Option<i64>,
    position_m: Vec3,
    stereo: Option<StereoCols>,
}

/// A window of three points that emits each row once its successor is known.
#[derive(Debug, Default)]
pub struct VelocityWindow {
    prev: Option<Item>,
    pending: Option<Item>,
}

fn diff(a: &Item, b: &Item) -> Vec3 {
    let dt = b.time_s - a.time_s;
    Vec3::from_fn(|i, _| (b.position_m[i] - a.position_m[i]) / dt)
}

/// Velocity at `cur` from its neighbours (either may be missing).
fn velocity(prev: Option<&Item>, cur: &Item, next: Option<&Item>) -> Vec3 {
    match (prev, next) {
        (Some(p), Some(n)) => {
            let h0 = cur.time_s - p.time_s;
            let h1 = n.time_s - cur.time_s;
            let back = diff(p, cur);
            let fwd = diff(cur, n);
            Vec3::from_fn(|i, _| (back[i] * h1 + fwd[i] * h0) / (h0 + h1))
        }
        (Some(p), None) => diff(p, cur),
        (None, Some(n)) => diff(cur, n),
        (None, None) => Vec3::zeros(),
    }
}

fn row(item: &Item, velocity_mps: Vec3) -> TrackRow {
    TrackRow {
        time_s: item.time_s,
        frame: item.frame,
        position_m: item.position_m,
        velocity_mps,
        stereo: item.stereo,
    }
}

impl VelocityWindow {
    /// Add the next point (times must increase); returns the previous point's
    /// finished row, if any.
    pub fn push(
        &mut self,
        time_s: f64,
        frame: Option<i64>,
        position_m: Vec3,
        stereo: Option<StereoCols>,
    ) -> Option<TrackRow> {
        let new = Item {
            time_s,
            frame,
            position_m,
            stereo,
        };
        let out = self
            .pending
            .map(|cur| row(&cur, velocity(self.prev.as_ref(), &cur, Some(&new))));
        if self.pending.is_some() {
            self.prev = self.pending;
        }
        self.pending = Some(new);
        out
    }

    /// The last row, with a backward difference.
    pub fn finish(&mut self) -> Option<TrackRow> {
        let cur = self.pending.take()?;
        Some(row(&cur, velocity(self.prev.as_ref(), &cur, None)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn quadratic_path_gets_exact_central_velocities() {
        // x = t^2: the unequal-step central difference is exact for quadratics.
        let times = [0.0, 0.1, 0.25, 0.3, 0.5];
        let mut w = VelocityWindow::default();
        let mut rows = Vec::new();
        for &t in &times {
            rows.extend(w.push(t, None, Vec3::new(t * t, 2.0 * t, 0.0), None));
        }
        rows.extend(w.finish());
        assert_eq!(rows.len(), times.len());
        for r in &rows[1..rows.len() - 1] {
            assert_relative_eq!(r.velocity_mps[0], 2.0 * r.time_s, epsilon = 1e-12);
            assert_relative_eq!(r.velocity_mps[1], 2.0, epsilon = 1e-12);
        }
        // One-sided at the ends.
        assert_relative_eq!(rows[0].velocity_mps[0], 0.1, epsilon = 1e-12);
        assert_relative_eq!(rows[4].velocity_mps[0], 0.8, epsilon = 1e-12);
    }
}
