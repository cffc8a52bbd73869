//! Known object paths in the vortex frame, for synthetic scenes.

use crate::Vec3;

/// Standard gravity used by the synthetic fall, m/s^2.
const GRAVITY_MPS2: f64 = 9.81;

/// A known path: a closed form, or samples of a simulated flight.
#[derive(Debug, Clone, PartialEq)]
pub enum PathSpec {
    /// Samples of a trajectory (e.g. from the simulator), interpolated
    /// linearly in time; times start at 0 and increase.
    Samples {
        /// Times, s.
        times_s: Vec<f64>,
        /// Positions, vortex frame, m.
        positions_m: Vec<Vec3>,
    },
    /// A hung object circling the vortex axis at constant height and radius
    /// (the study's stereo check, Table 2.2).
    Hanging {
        /// Circle radius, m.
        radius_m: f64,
        /// Height above the floor, m.
        height_m: f64,
        /// Revolutions filmed.
        revolutions: f64,
        /// Time of one revolution, s.
        period_s: f64,
    },
    /// A spiral fall from rest-like start: radius grows, height falls under a
    /// reduced gravity, the object swirls counter-clockwise, until the floor.
    Spiral {
        /// Start radius, m.
        r0_m: f64,
        /// Start height, m.
        h0_m: f64,
        /// Start angle, rad.
        theta0_rad: f64,
        /// Angular speed, rad/s.
        omega_radps: f64,
        /// Outward radial acceleration, m/s^2.
        radial_accel_mps2: f64,
        /// Net downward acceleration as a share of gravity.
        fall_share_of_g: f64,
        /// Height at which the path ends (object touches the floor), m.
        floor_m: f64,
    },
}

/// Rate at which a simulated flight is sampled to make a synthetic path, Hz.
pub const SIMULATED_PATH_RATE_HZ: f64 = 1000.0;

impl PathSpec {
    /// The simulator's flight of the case in `case_path` through `vortex`
    /// (every other model its default), sampled at
    /// [`SIMULATED_PATH_RATE_HZ`], as a known path.
    pub fn simulated(
        case_path: &std::path::Path,
        vortex: &crate::io::CalibrationSource,
    ) -> Result<PathSpec, crate::flight::settings::SettingsError> {
        use crate::flight::{Flight, FlightModel};
        use crate::sim::{RunConfig, SampleMode};
        let case = crate::object::case_toml::read_case(case_path)?;
        let wind = crate::wind::VortexConfig::read_source(vortex)?.build()?;
        let model = FlightModel {
            run: RunConfig {
                sample: SampleMode::Rate(SIMULATED_PATH_RATE_HZ),
                ..RunConfig::default()
            },
            ..FlightModel::default()
        };
        let flight = Flight::new(case.object, wind.as_ref(), &model)?;
        let (mut times_s, mut positions_m) = (Vec::new(), Vec::new());
        flight.fly(&case.start, 0, &mut |s| {
            times_s.push(s.t_s);
            positions_m.push(s.state.position_m);
        })?;
        Ok(PathSpec::Samples {
            times_s,
            positions_m,
        })
    }

    /// The study-like hanging circle: r = 0.37 m, h = 0.97 m, 3 revolutions.
    pub fn hanging_default() -> PathSpec {
        PathSpec::Hanging {
            radius_m: 0.37,
            height_m: 0.97,
            revolutions: 3.0,
            period_s: 1.2,
        }
    }

    /// A Test-1-like fall: from r0 = 0.305 m, h0 = 0.2795 m to the floor.
    pub fn spiral_default() -> PathSpec {
        PathSpec::Spiral {
            r0_m: 0.305,
            h0_m: 0.2795,
            theta0_rad: -1.2,
            omega_radps: 9.0,
            radial_accel_mps2: 1.2,
            fall_share_of_g: 0.35,
            floor_m: 0.0127,
        }
    }

    /// Duration of the path, s.
    pub fn duration_s(&self) -> f64 {
        match *self {
            PathSpec::Hanging {
                revolutions,
                period_s,
                ..
            } => revolutions * period_s,
            PathSpec::Spiral {
                h0_m,
                fall_share_of_g,
                floor_m,
                ..
            } => (2.0 * (h0_m - floor_m).max(0.0) / (fall_share_of_g * GRAVITY_MPS2)).sqrt(),
            PathSpec::Samples { ref times_s, .. } => times_s.last().copied().unwrap_or(0.0),
        }
    }

    /// Position at time `t`, vortex frame, m.
    pub fn position(&self, t: f64) -> Vec3 {
        match *self {
            PathSpec::Samples {
                ref times_s,
                ref positions_m,
            } => {
                let k = times_s.partition_point(|x| *x <= t);
                match (
                    k.checked_sub(1).and_then(|i| positions_m.get(i)),
                    positions_m.get(k),
                ) {
                    (Some(a), Some(b)) => {
                        let (t0, t1) = (times_s[k - 1], times_s[k]);
                        let w = if t1 > t0 { (t - t0) / (t1 - t0) } else { 0.0 };
                        Vec3::from_fn(|i, _| a[i] + (b[i] - a[i]) * w)
                    }
                    (Some(a), None) => *a,
                    (None, Some(b)) => *b,
                    (None, None) => Vec3::zeros(),
                }
            }
            PathSpec::Hanging {
                radius_m,
                height_m,
                period_s,
                ..
            } => {
                let th = 2.0 * std::f64::consts::PI * t / period_s;
                Vec3::new(radius_m * th.cos(), radius_m * th.sin(), height_m)
            }
            PathSpec::Spiral {
                r0_m,
                h0_m,
                theta0_rad,
                omega_radps,
                radial_accel_mps2,
                fall_share_of_g,
                ..
            } => {
                let r = r0_m + 0.5 * radial_accel_mps2 * t * t;
                let th = theta0_rad + omega_radps * t;
                let z = h0_m - 0.5 * fall_share_of_g * GRAVITY_MPS2 * t * t;
                Vec3::new(r * th.cos(), r * th.sin(), z)
            }
        }
    }

    /// A short name for files and reports.
    pub fn name(&self) -> &'static str {
        match self {
            PathSpec::Hanging { .. } => "hanging",
            PathSpec::Spiral { .. } => "spiral",
            PathSpec::Samples { .. } => "simulated",
        }
    }
}
