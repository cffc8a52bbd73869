//! Wind fields of laboratory tornado vortices: velocity, static pressure and
//! its gradient at any point and time, for the trajectory simulator and the
//! hanging-object equilibrium (study section 3.1; docs/design.md §6, §9).
//!
//! # Conventions
//!
//! Vortex frame: origin at the vortex centre on the floor, `z` up, SI units,
//! `f64`. Cylindrical `r = hypot(x, y)`, `theta = atan2(y, x)`, counter-
//! clockwise positive: `Vtheta > 0` swirls counter-clockwise seen from above.
//! `Vr > 0` is outward, `Vz > 0` up. Pressure is gauge (relative to some far
//! field value); only its gradient exerts a net force.
//!
//! # Models
//!
//! | model | file | velocity | pressure |
//! |---|---|---|---|
//! | the study's vortex | [`thesis`] | Eq. 3.1-3.3 (Vtheta), Eq. 3.4 + Table 3.1 (Vr), Vz from continuity | cyclostrophic, or Eq. 3.18 ([`cubic`]) |
//! | Rankine | [`rankine`] | solid body / potential, optional divergence-free inflow | cyclostrophic |
//! | Burgers-Rott | [`burgers_rott`] | `Vr = -a r`, `Vz = 2 a z`, Gaussian-core swirl | cyclostrophic (E1 closed form) |
//! | Baker & Sterling (2017) | [`baker_sterling`] | the model's U, V, W (`alpha = beta = 1`, `gamma = 2`) | cyclostrophic at each height |
//!
//! Wrappers: [`Translating`] (centre moving at constant velocity),
//! [`WithVertical`] (Vz from a [`VzTable`] or zero), [`WithCubicPressure`].
//! [`VortexConfig`] reads a vortex TOML file (keys in [`config`]) and
//! [`VortexConfig::build`] stacks model and wrappers into one
//! `Box<dyn WindField>`; [`WindField::describe`] lists every choice and
//! parameter of the result, for run headers (including which Vz was used).
//!
//! # Study equations implemented
//!
//! * Eq. 3.1-3.3, tangential velocity, with the flat part ending at
//!   `1.2^(1/0.9) rc = 1.224557 rc`, where the power law equals Vmax (the
//!   printed 1.224 leaves a 0.04 % step); Vtheta constant with height.
//! * Eq. 3.4 with Table 3.1, radial velocity at `r/rc = 1, 2, 3, 4`, reading
//!   "Vmax(r)" as the tangential speed at `r`.
//! * Eq. 3.18, the Vane-5 static-pressure cubic, constant with height.
//!
//! # Choices where the study is silent
//!
//! * **Vr between, inside and beyond the stations**: `r Vr` is interpolated
//!   C1 in `r` (cubic Hermite, Catmull-Rom slopes) between stations; inside
//!   the first station `Vr(r) = (r / r_1) Vr(r_1)` (zero on the axis);
//!   beyond the last, Eq. 3.4 with the last station's constants and
//!   `Vmax(r) = Vtheta(r)` (decays like `r^-0.9`). Vr is continuous
//!   everywhere and reproduces Eq. 3.4 at the stations (to ~1e-10 Vmax).
//! * **Vz**: the study interpolated measured data (Figure 3.4) that is not in
//!   the text. The default derives it from mass continuity of the radial
//!   model with `Vz = 0` on the floor (semi-analytically: per-station height
//!   integrals tabulated at build time, continuity residual < 1e-7 Vmax/rc);
//!   a user table (`r_m,z_m,vz_mps`, bilinear, clamped to its edges) or zero
//!   may replace it. With Table 3.1 the outflow at `rc` implies a uniform
//!   downdraft in the core of about `-0.23 Vmax` aloft.
//! * **Eq. 3.18's domain**: the cubic has no local maximum (its slope dips
//!   to +0.20 Pa/m at `r = 1.789 m`, then grows); it is clamped at that
//!   inflection, constant beyond (far-field value -8.57 Pa). A general cubic
//!   is clamped at its first local maximum, or where the user says.
//! * **Cyclostrophic pressure**: `P(r) = -int_r^inf rho Vtheta^2/r' dr'`
//!   (`rho` 1.2 kg/m^3 by default), closed form for every model here; it
//!   leaves out the pressure of the radial and vertical motion.
//! * **Below the floor** (`z < 0`, e.g. a step past ground impact) every
//!   model returns its value at `z = 0`.
//! * **Low-swirl vortices** (Vane 1 and 3, for `hang`): their profiles are
//!   not in the text; the calibration files reuse the Vane-5 shapes scaled
//!   to their `rc` with cyclostrophic pressure, and say so.
//!
//! # Left to callers
//!
//! Forces (the pressure force is the surface integral of [`WindField::pressure`]
//! or `-Volume * grad P` for a small body), turbulence (classify points with
//! [`WindField::core_radius_m`] about [`WindField::centre_m`]), picking a
//! vortex file by swirl ratio, the air density of drag and buoyancy, and any
//! time dependence other than translation (all models are steady).
//!
//! # Cost
//!
//! `velocity()` of the study's vortex costs about 100 ns (a few table reads
//! and one `powf`; measured by hand with the ignored `time_*` tests), the
//! analytic models 15-45 ns; building the study's vortex takes ~30 ms.

use crate::Vec3;

/// Inside an `impl WindField`: the flags of a steady axisymmetric model whose
/// pressure depends on the radius only (both `true`).
macro_rules! impl_steady_radial_flags {
    () => {
        fn is_axisymmetric_steady(&self) -> bool {
            true
        }
        fn pressure_is_radial(&self) -> bool {
            true
        }
    };
}

/// Inside an `impl WindField` for a wrapper: the listed methods, each
/// passed on unchanged to the wrapped field `self.$inner`.
macro_rules! forward_wind_field {
    ($inner:ident: $($method:ident),+ $(,)?) => {
        $(forward_wind_field!(@one $inner $method);)+
    };
    (@one $inner:ident velocity) => {
        fn velocity(&self, p: Vec3, t: f64) -> Vec3 {
            self.$inner.velocity(p, t)
        }
    };
    (@one $inner:ident pressure) => {
        fn pressure(&self, p: Vec3, t: f64) -> f64 {
            self.$inner.pressure(p, t)
        }
    };
    (@one $inner:ident pressure_gradient) => {
        fn pressure_gradient(&self, p: Vec3, t: f64) -> Vec3 {
            self.$inner.pressure_gradient(p, t)
        }
    };
    (@one $inner:ident core_radius_m) => {
        fn core_radius_m(&self) -> f64 {
            self.$inner.core_radius_m()
        }
    };
    (@one $inner:ident centre_m) => {
        fn centre_m(&self, t: f64) -> Vec3 {
            self.$inner.centre_m(t)
        }
    };
    (@one $inner:ident is_axisymmetric_steady) => {
        fn is_axisymmetric_steady(&self) -> bool {
            self.$inner.is_axisymmetric_steady()
        }
    };
    (@one $inner:ident pressure_is_radial) => {
        fn pressure_is_radial(&self) -> bool {
            self.$inner.pressure_is_radial()
        }
    };
}

pub mod baker_sterling;
pub mod burgers_rott;
#[cfg(test)]
pub(crate) mod checks;
pub mod config;
pub mod cubic;
pub mod error;
pub mod limits;
pub mod param_specs;
pub mod params;
pub mod posterior;
pub mod priors;
pub mod rankine;
pub mod special;
pub mod tabulated;
pub mod thesis;
pub mod translating;
pub mod uniform;
pub mod updraft;
pub mod vz_table;

pub use baker_sterling::BakerSterlingVortex;
pub use burgers_rott::BurgersRottVortex;
pub use config::{
    BakerSterlingConfig, BurgersRottConfig, ModelKind, PressureConfig, PressureModel, RadialConfig,
    RankineConfig, TranslationConfig, VerticalConfig, VerticalSource, VortexConfig,
};
pub use cubic::{CubicPressure, WithCubicPressure};
pub use error::{ParamError, WindError};
pub use params::{ParamSlot, ParamSpec, ParametersConfig, UpdraftMode};
pub use posterior::Posterior;
pub use priors::{ParamPrior, PriorShape, Priors};
pub use rankine::RankineVortex;
pub use thesis::{RadialStation, ThesisVortex};
pub use translating::{Translating, Translation};
pub use updraft::{Tuned, Updraft};
pub use vz_table::{VerticalOverride, VzTable, WithVertical};

/// Step of the central-difference [`WindField::pressure_gradient`] default, m.
pub const PRESSURE_GRADIENT_STEP_M: f64 = 1e-4;
/// Default air density, kg/m^3 (docs/design.md §7).
pub const DEFAULT_AIR_DENSITY_KGPM3: f64 = 1.2;

/// A steady or moving wind field in the vortex frame (origin at the vortex
/// centre on the floor, `z` up, SI units).
pub trait WindField: Send + Sync + std::fmt::Debug {
    /// Wind velocity, Cartesian vortex frame, m/s, at point `p` (m) and time `t` (s).
    fn velocity(&self, p: Vec3, t: f64) -> Vec3;
    /// Static pressure relative to the far field (gauge), Pa.
    fn pressure(&self, p: Vec3, t: f64) -> f64;
    /// Gradient of [`WindField::pressure`], Pa/m. The default is a central
    /// difference with step [`PRESSURE_GRADIENT_STEP_M`] along each axis;
    /// the models here override it analytically.
    fn pressure_gradient(&self, p: Vec3, t: f64) -> Vec3 {
        central_gradient(|q| self.pressure(q, t), p, PRESSURE_GRADIENT_STEP_M)
    }
    /// Core radius `rc`, m (e.g. for turbulence inside or outside the core).
    fn core_radius_m(&self) -> f64;
    /// Where the vortex axis meets the floor at time `t`, m (the origin unless
    /// the vortex translates). Callers that classify points as inside or
    /// outside the core measure the radius from here.
    fn centre_m(&self, _t: f64) -> Vec3 {
        Vec3::zeros()
    }
    /// Lines naming every model choice and parameter, for run headers and reports.
    fn describe(&self) -> Vec<String>;
    /// True when the velocity's cylindrical components depend on `(r, z)`
    /// about the origin only and not on time (no translation): the field may
    /// then be tabulated ([`tabulated::TabulatedWind`]).
    fn is_axisymmetric_steady(&self) -> bool {
        false
    }
    /// True when the pressure depends on the distance from the `z` axis only
    /// and not on height or time: pressure forces may then be tabulated
    /// against that distance.
    fn pressure_is_radial(&self) -> bool {
        false
    }
}

impl<W: WindField + ?Sized> WindField for Box<W> {
    fn velocity(&self, p: Vec3, t: f64) -> Vec3 {
        (**self).velocity(p, t)
    }
    fn pressure(&self, p: Vec3, t: f64) -> f64 {
        (**self).pressure(p, t)
    }
    fn pressure_gradient(&self, p: Vec3, t: f64) -> Vec3 {
        (**self).pressure_gradient(p, t)
    }
    fn core_radius_m(&self) -> f64 {
        (**self).core_radius_m()
    }
    fn centre_m(&self, t: f64) -> Vec3 {
        (**self).centre_m(t)
    }
    fn describe(&self) -> Vec<String> {
        (**self).describe()
    }
    fn is_axisymmetric_steady(&self) -> bool {
        (**self).is_axisymmetric_steady()
    }
    fn pressure_is_radial(&self) -> bool {
        (**self).pressure_is_radial()
    }
}

/// Central-difference gradient of `f` at `p` with step `h` on each axis.
pub fn central_gradient(f: impl Fn(Vec3) -> f64, p: Vec3, h: f64) -> Vec3 {
    let mut g = [0.0; 3];
    for (axis, gi) in g.iter_mut().enumerate() {
        let mut a = p;
        let mut b = p;
        a[axis] += h;
        b[axis] -= h;
        *gi = (f(a) - f(b)) / (2.0 * h);
    }
    g.into()
}

/// Cylindrical components `(Vr, Vtheta, Vz)` of a Cartesian vector `v` at
/// point `p` (radial outward, tangential counter-clockwise seen from above).
/// On the axis (`hypot(x, y) = 0`) the radial direction is taken as `+x`.
pub fn to_cylindrical(p: Vec3, v: Vec3) -> Vec3 {
    let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
    let (c, s) = if r > 0.0 {
        (p[0] / r, p[1] / r)
    } else {
        (1.0, 0.0)
    };
    Vec3::new(v[0] * c + v[1] * s, -v[0] * s + v[1] * c, v[2])
}

/// Cartesian vector at `p` from cylindrical components `(vr, vtheta, vz)`.
/// On the axis the horizontal part is zero (an axisymmetric field that is
/// continuous there has no horizontal velocity on the axis).
pub(crate) fn from_cylindrical(p: Vec3, vr: f64, vtheta: f64, vz: f64) -> Vec3 {
    let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
    if r > 0.0 {
        let (c, s) = (p[0] / r, p[1] / r);
        Vec3::new(vr * c - vtheta * s, vr * s + vtheta * c, vz)
    } else {
        Vec3::new(0.0, 0.0, vz)
    }
}

/// Velocity at `p` of an axisymmetric model given by its cylindrical
/// components `(Vr, Vtheta, Vz)` as a function of radius and height.
pub(crate) fn eval_axisymmetric(p: Vec3, cylindrical: impl Fn(f64, f64) -> Vec3) -> Vec3 {
    let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
    let [vr, vt, vz]: [f64; 3] = cylindrical(r, p[2]).into();
    from_cylindrical(p, vr, vt, vz)
}

/// Last line of every model's [`WindField::describe`]: what it does below the floor.
pub(crate) const BELOW_FLOOR_NOTE: &str = "below the floor (z < 0) the field is evaluated at z = 0";

/// Height at which the models are evaluated: `z` itself, or the floor (0)
/// for points below it (and for NaN).
pub(crate) fn height_above_floor(z: f64) -> f64 {
    z.max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn cylindrical_round_trip() {
        let p = Vec3::new(0.3, -0.4, 1.0);
        let v = from_cylindrical(p, -1.5, 2.5, 0.7);
        let c = to_cylindrical(p, v);
        assert_relative_eq!(c[0], -1.5, epsilon = 1e-12);
        assert_relative_eq!(c[1], 2.5, epsilon = 1e-12);
        assert_relative_eq!(c[2], 0.7, epsilon = 1e-12);
        // Counter-clockwise seen from above: at +x the tangential wind is +y.
        let v = from_cylindrical(Vec3::new(1.0, 0.0, 0.0), 0.0, 1.0, 0.0);
        assert_relative_eq!(v[1], 1.0);
        assert_eq!(
            from_cylindrical(Vec3::new(0.0, 0.0, 1.0), 1.0, 1.0, 2.0),
            Vec3::new(0.0, 0.0, 2.0)
        );
    }
}
