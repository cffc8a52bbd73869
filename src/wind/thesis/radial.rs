//! Radial velocity of the study's vortex at its stations, Eq. 3.4 with the
//! Table 3.1 constants, and the slopes that join the stations.
//!
//! At station `j` (`x_j = r_j/rc`, `C1`, `C2`, `n`),
//! `Vr = C1 (z/rc)^n erfc(C2 z/rc) Vtheta(r_j)`. Between stations the
//! radial mass flux `m = x Vr / Vmax` is a cubic Hermite in `x` whose node
//! slopes ([`NodeSlope`]) are Catmull-Rom inside, `2 m_1 / x_1` at the first
//! station (matching `m = m_1 (x / x_1)^2` inside it) and the tail's slope at
//! the last (Eq. 3.4 continued with `Vmax(r) = Vtheta(r)`).
//!
//! Left to callers: the height profiles' tables ([`super::vertical`]) and
//! evaluating the interpolation ([`super::ThesisVortex`]).

use super::tangential::TangentialShape;
use crate::wind::special::erfc;
use crate::wind::ParamError;

/// Most radial stations a profile table may have.
pub const MAX_STATIONS: usize = 16;

/// Table 3.1 (Vane 5): the radial-velocity constants at `r/rc = 1, 2, 3, 4`.
pub const TABLE_3_1: [RadialStation; 4] = [
    RadialStation {
        r_over_rc: 1.0,
        c1: 18.84,
        c2: 2.28,
        n: 3.21,
    },
    RadialStation {
        r_over_rc: 2.0,
        c1: -2.35,
        c2: 3.74,
        n: 1.00,
    },
    RadialStation {
        r_over_rc: 3.0,
        c1: -2.40,
        c2: 3.16,
        n: 0.69,
    },
    RadialStation {
        r_over_rc: 4.0,
        c1: -0.40,
        c2: 0.17,
        n: 0.02,
    },
];

/// One radial station of Eq. 3.4: at `r = r_over_rc * rc`,
/// `Vr = c1 (z/rc)^n erfc(c2 z/rc) Vtheta(r)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RadialStation {
    /// Station radius over the core radius.
    pub r_over_rc: f64,
    /// `C1` (sign gives the direction: positive is outward).
    pub c1: f64,
    /// `C2`, > 0.
    pub c2: f64,
    /// `n`, >= 0.
    pub n: f64,
}

impl RadialStation {
    /// `Vr / Vmax(r)` at `zeta = z/rc` (0 for `zeta <= 0` unless `n = 0`).
    pub fn profile(&self, zeta: f64) -> f64 {
        let zeta = zeta.max(0.0);
        self.c1 * zeta.powf(self.n) * erfc(self.c2 * zeta)
    }
}

/// The slope `dm/dx` at a station node as a combination of two station
/// values: `w_lo * vals[lo] + w_hi * vals[hi]`.
#[derive(Debug, Clone, Copy)]
pub(super) struct NodeSlope {
    /// First station combined.
    pub lo: usize,
    /// Its weight.
    pub w_lo: f64,
    /// Second station combined.
    pub hi: usize,
    /// Its weight.
    pub w_hi: f64,
}

impl NodeSlope {
    /// The slope for station values `vals`.
    pub(super) fn of(&self, vals: &[f64; MAX_STATIONS]) -> f64 {
        self.w_lo * vals[self.lo] + self.w_hi * vals[self.hi]
    }
}

/// The slope of `m` at each station node `xs` (at least one, increasing):
/// the core's at the first, Catmull-Rom inside, the tail's at the last
/// (`tail_norm = x_K v(x_K)` for the tangential `shape`).
pub(super) fn build_node_slopes(
    xs: &[f64],
    tail_norm: f64,
    shape: &TangentialShape,
) -> Vec<NodeSlope> {
    let last = xs.len() - 1;
    let xk = xs[last];
    (0..=last)
        .map(|j| {
            if j == last {
                // Matches the tail m = M_K x v(x) / (x_K v(x_K)).
                NodeSlope {
                    lo: last,
                    w_lo: shape.x_v_slope(xk) / tail_norm,
                    hi: last,
                    w_hi: 0.0,
                }
            } else if j == 0 {
                // Matches the core m = M_1 (x / x_1)^2.
                NodeSlope {
                    lo: 0,
                    w_lo: 2.0 / xs[0],
                    hi: 0,
                    w_hi: 0.0,
                }
            } else {
                // Catmull-Rom.
                let w = 1.0 / (xs[j + 1] - xs[j - 1]);
                NodeSlope {
                    lo: j - 1,
                    w_lo: -w,
                    hi: j + 1,
                    w_hi: w,
                }
            }
        })
        .collect()
}

/// Station checks: count, increasing positive radii, finite constants,
/// `C2 > 0`, `n >= 0`.
pub(crate) fn validate_stations(stations: &[RadialStation]) -> Result<(), ParamError> {
    if stations.is_empty() || stations.len() > MAX_STATIONS {
        return Err(ParamError::new(
            "radial.r_over_rc",
            format!("{} stations", stations.len()),
            format!("need 1 to {MAX_STATIONS} stations"),
        ));
    }
    let mut prev = 0.0;
    for (i, s) in stations.iter().enumerate() {
        if !(s.r_over_rc.is_finite() && s.r_over_rc > prev) {
            return Err(ParamError::new(
                format!("radial.r_over_rc[{i}]"),
                s.r_over_rc,
                "must be finite, > 0 and increasing",
            ));
        }
        prev = s.r_over_rc;
        if !s.c1.is_finite() {
            return Err(ParamError::new(
                format!("radial.c1[{i}]"),
                s.c1,
                "must be finite",
            ));
        }
        if !(s.c2.is_finite() && s.c2 > 0.0) {
            return Err(ParamError::new(
                format!("radial.c2[{i}]"),
                s.c2,
                "must be finite and > 0",
            ));
        }
        if !(s.n.is_finite() && s.n >= 0.0) {
            return Err(ParamError::new(
                format!("radial.n[{i}]"),
                s.n,
                "must be finite and >= 0",
            ));
        }
    }
    Ok(())
}
