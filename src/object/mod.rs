//! The debris object and its start: shape (sphere or cylinder), size, mass,
//! how a cylinder's attitude evolves, and where the flight begins.
//!
//! [`ObjectSpec::new`] and [`StartSpec::new`] are the only ways to make
//! these values, and they check them: sizes within [`MIN_SIZE_M`] to
//! [`MAX_SIZE_M`], masses within [`MIN_MASS_KG`] to [`MAX_MASS_KG`],
//! a length exactly for cylinders, free rotation only for cylinders, a
//! finite start with `r0 >= 0` and the object clear of the floor. The start
//! is at rest, given in the vortex frame's cylindrical coordinates (docs/design.md §2);
//! [`StartSpec::position_m`] turns it into Cartesian vortex-frame metres.
//!
//! No thesis equation is implemented here. Reading these values from a file
//! is [`crate::object::case_toml`]'s job, from flags the command line's; the
//! forces on the object (volume, area, inertia, coefficients) are left to
//! [`crate::aero`] and the flight to [`crate::flight`].

pub mod case_toml;

use crate::error::OutOfRange;
use crate::value_text::show_value;
use serde::Deserialize;
use thiserror::Error;

/// Smallest object diameter or length accepted, m (1 mm: smaller debris is
/// not resolved by the cameras or the drag models).
pub const MIN_SIZE_M: f64 = 1e-3;
/// Largest object diameter or length accepted, m (1 m: larger than any
/// model that fits a laboratory simulator).
pub const MAX_SIZE_M: f64 = 1.0;
/// Smallest object mass accepted, kg (1 mg).
pub const MIN_MASS_KG: f64 = 1e-6;
/// Largest object mass accepted, kg (10 kg).
pub const MAX_MASS_KG: f64 = 10.0;
/// Largest start radius or height accepted, m (100 m: a laboratory
/// simulator is a few metres across).
pub const MAX_START_M: f64 = 100.0;
/// Rule text of a start radius.
const RULE_RADIUS: &str = "must be a finite radius >= 0";
/// Rule text of a start azimuth.
const RULE_FINITE: &str = "must be finite";
/// Rule text of a start height below the floor.
const RULE_ABOVE_FLOOR: &str =
    "puts the object below the floor: the centre must be at least half a diameter up";

/// The shape of a debris object.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ObjectKind {
    /// A smooth sphere.
    Sphere,
    /// A solid circular cylinder.
    Cylinder,
}

/// How a cylinder's attitude evolves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RotationMode {
    /// Axis held along global x, as the study flew it.
    #[default]
    Fixed,
    /// Rigid-body rotation driven by the aerodynamic moments.
    Free,
}

/// A checked debris object.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObjectSpec {
    /// Shape.
    pub kind: ObjectKind,
    /// Diameter, m.
    pub diameter_m: f64,
    /// Length, m (cylinders).
    pub length_m: Option<f64>,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Cylinder attitude mode.
    pub rotation: RotationMode,
}

/// A checked start: at rest at this place.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StartSpec {
    /// Radius from the vortex axis, m.
    pub r0_m: f64,
    /// Height of the centre above the floor, m.
    pub h0_m: f64,
    /// Azimuth, rad.
    pub theta0_rad: f64,
}

/// An object or start whose values break a rule.
#[derive(Debug, Error)]
pub enum ObjectError {
    /// A value out of range.
    #[error("{what} = {} {why}", show_value(*value))]
    Invalid {
        /// Which value.
        what: &'static str,
        /// Its value.
        value: f64,
        /// The rule.
        why: &'static str,
    },
    /// A value outside its physical range.
    #[error(transparent)]
    OutOfRange(#[from] OutOfRange),
    /// A length given for a sphere or missing for a cylinder, or free
    /// rotation asked of a sphere.
    #[error("{0}")]
    Shape(&'static str),
}

crate::error::input_fault_always!(ObjectError);

/// `value` if it is in `[min, max]` (so finite), else an
/// [`ObjectError::OutOfRange`] naming `what` and the range.
pub fn check_range(
    what: &'static str,
    value: f64,
    range: (f64, f64),
    unit: &'static str,
) -> Result<f64, ObjectError> {
    Ok(crate::error::check_range(what, value, range, unit)?)
}

/// A diameter or length checked against [`MIN_SIZE_M`], [`MAX_SIZE_M`].
fn check_size(what: &'static str, value: f64) -> Result<f64, ObjectError> {
    check_range(what, value, (MIN_SIZE_M, MAX_SIZE_M), "m")
}

impl ObjectSpec {
    /// Check an object's values.
    pub fn new(
        kind: ObjectKind,
        diameter_m: f64,
        length_m: Option<f64>,
        mass_kg: f64,
        rotation: RotationMode,
    ) -> Result<ObjectSpec, ObjectError> {
        let length_m = match (kind, length_m) {
            (ObjectKind::Sphere, Some(_)) => {
                return Err(ObjectError::Shape(
                    "a sphere has no length; drop the length",
                ))
            }
            (ObjectKind::Cylinder, None) => {
                return Err(ObjectError::Shape("a cylinder needs a length"))
            }
            (_, l) => l.map(|l| check_size("length", l)).transpose()?,
        };
        if kind == ObjectKind::Sphere && rotation == RotationMode::Free {
            return Err(ObjectError::Shape(
                "free rotation applies to cylinders only (a non-spinning sphere has no moments)",
            ));
        }
        Ok(ObjectSpec {
            kind,
            diameter_m: check_size("diameter", diameter_m)?,
            length_m,
            mass_kg: check_range("mass", mass_kg, (MIN_MASS_KG, MAX_MASS_KG), "kg")?,
            rotation,
        })
    }

    /// Height of the lowest point below the centre at the start attitude
    /// (sphere: radius; cylinder with axis horizontal: radius).
    pub fn start_half_height_m(&self) -> f64 {
        self.diameter_m / 2.0
    }

    /// A short description (`sphere D 25.4 mm, m 0.190 g`).
    pub fn describe(&self) -> String {
        let shape = match self.kind {
            ObjectKind::Sphere => "sphere".to_string(),
            ObjectKind::Cylinder => format!(
                "cylinder ({} rotation), L {:.1} mm,",
                match self.rotation {
                    RotationMode::Fixed => "fixed",
                    RotationMode::Free => "free",
                },
                self.length_m.unwrap_or(0.0) * 1e3
            ),
        };
        format!(
            "{shape} D {:.1} mm, m {:.3} g",
            self.diameter_m * 1e3,
            self.mass_kg * 1e3
        )
    }
}

impl StartSpec {
    /// Check a start for `object`: finite, radius >= 0, clear of the floor.
    pub fn new(
        object: &ObjectSpec,
        r0_m: f64,
        h0_m: f64,
        theta0_rad: f64,
    ) -> Result<StartSpec, ObjectError> {
        if !(r0_m.is_finite() && r0_m >= 0.0) {
            return Err(ObjectError::Invalid {
                what: "r0",
                value: r0_m,
                why: RULE_RADIUS,
            });
        }
        check_range("r0", r0_m, (0.0, MAX_START_M), "m")?;
        if !theta0_rad.is_finite() {
            return Err(ObjectError::Invalid {
                what: "theta0",
                value: theta0_rad,
                why: RULE_FINITE,
            });
        }
        if !(h0_m.is_finite() && h0_m >= object.start_half_height_m()) {
            return Err(ObjectError::Invalid {
                what: "h0",
                value: h0_m,
                why: RULE_ABOVE_FLOOR,
            });
        }
        check_range("h0", h0_m, (0.0, MAX_START_M), "m")?;
        Ok(StartSpec {
            r0_m,
            h0_m,
            theta0_rad,
        })
    }

    /// Start position in the vortex frame, m.
    pub fn position_m(&self) -> [f64; 3] {
        [
            self.r0_m * self.theta0_rad.cos(),
            self.r0_m * self.theta0_rad.sin(),
            self.h0_m,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn sphere() -> ObjectSpec {
        ObjectSpec::new(
            ObjectKind::Sphere,
            0.0254,
            None,
            0.19e-3,
            RotationMode::Fixed,
        )
        .unwrap()
    }

    #[test]
    fn objects_are_checked_with_the_documented_messages() {
        let cyl = |l, rot| ObjectSpec::new(ObjectKind::Cylinder, 0.0127, l, 0.09e-3, rot);
        assert!(cyl(Some(0.0381), RotationMode::Free).is_ok());
        let msg = |r: Result<ObjectSpec, ObjectError>| r.unwrap_err().to_string();
        assert_eq!(
            msg(cyl(None, RotationMode::Fixed)),
            "a cylinder needs a length"
        );
        assert_eq!(
            msg(cyl(Some(-1.0), RotationMode::Fixed)),
            "length = -1 m is out of range: must be in [0.001, 1] m"
        );
        assert!(msg(cyl(Some(1e6), RotationMode::Fixed)).contains("length = 1e6 m"));
        let light = ObjectSpec::new(
            ObjectKind::Sphere,
            0.0254,
            None,
            5e-324,
            RotationMode::Fixed,
        );
        assert!(msg(light).contains("mass = 5e-324 kg is out of range: must be in [1e-6, 10] kg"));
        assert_eq!(
            msg(ObjectSpec::new(
                ObjectKind::Sphere,
                0.0254,
                Some(0.01),
                1e-3,
                RotationMode::Fixed
            )),
            "a sphere has no length; drop the length"
        );
        assert!(msg(ObjectSpec::new(
            ObjectKind::Sphere,
            0.0254,
            None,
            1e-3,
            RotationMode::Free
        ))
        .starts_with("free rotation applies to cylinders only"));
        assert_eq!(
            msg(ObjectSpec::new(
                ObjectKind::Sphere,
                0.0254,
                None,
                f64::NAN,
                RotationMode::Fixed
            )),
            "mass = NaN kg is out of range: must be in [1e-6, 10] kg"
        );
        assert_eq!(sphere().describe(), "sphere D 25.4 mm, m 0.190 g");
    }

    #[test]
    fn starts_are_checked_and_placed_in_the_vortex_frame() {
        let o = sphere();
        let s = StartSpec::new(&o, 0.305, 0.2795, std::f64::consts::FRAC_PI_2).unwrap();
        let p = s.position_m();
        assert_relative_eq!(p[0], 0.0, epsilon = 1e-15);
        assert_relative_eq!(p[1], 0.305, max_relative = 1e-15);
        assert_relative_eq!(p[2], 0.2795, max_relative = 1e-15);
        assert!(StartSpec::new(&o, 0.305, o.start_half_height_m(), 0.0).is_ok());
        let e = StartSpec::new(&o, 0.305, 0.005, 0.0).unwrap_err();
        assert!(e
            .to_string()
            .starts_with("h0 = 0.005 puts the object below the floor"));
        assert!(StartSpec::new(&o, -0.1, 0.3, 0.0).is_err());
        assert!(StartSpec::new(&o, 0.1, 0.3, f64::INFINITY).is_err());
    }
}
