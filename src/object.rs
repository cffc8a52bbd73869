//! The debris object and its start: shape (sphere or cylinder), size, mass,
//! how a cylinder's attitude evolves, and where the flight begins.
//!
//! [`ObjectSpec::new`] and [`StartSpec::new`] are the only ways to make
//! these values, and they check them: sizes and masses finite and positive,
//! a length exactly for cylinders, free rotation only for cylinders, a
//! finite start with `r0 >= 0` and the object clear of the floor. The start
//! is at rest, given in the vortex frame's cylindrical coordinates (docs/design.md §2);
//! [`StartSpec::position_m`] turns it into Cartesian vortex-frame metres.
//!
//! No thesis equation is implemented here. Reading these values from a file
//! is [`crate::io::case_toml`]'s job, from flags the command line's; the
//! forces on the object (volume, area, inertia, coefficients) are left to
//! [`crate::aero`] and the flight to [`crate::flight`].

use crate::value_text::show_value;
use serde::Deserialize;
use thiserror::Error;

/// Rule text of a size or mass that must be positive.
const RULE_POSITIVE: &str = "must be a finite number greater than zero";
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
    /// A length given for a sphere or missing for a cylinder, or free
    /// rotation asked of a sphere.
    #[error("{0}")]
    Shape(&'static str),
}

/// `value` if it is finite and positive, else an [`ObjectError::Invalid`] naming `what`.
fn check_positive(what: &'static str, value: f64) -> Result<f64, ObjectError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ObjectError::Invalid {
            what,
            value,
            why: RULE_POSITIVE,
        })
    }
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
            (_, l) => l.map(|l| check_positive("length", l)).transpose()?,
        };
        if kind == ObjectKind::Sphere && rotation == RotationMode::Free {
            return Err(ObjectError::Shape(
                "free rotation applies to cylinders only (a non-spinning sphere has no moments)",
            ));
        }
        Ok(ObjectSpec {
            kind,
            diameter_m: check_positive("diameter", diameter_m)?,
            length_m,
            mass_kg: check_positive("mass", mass_kg)?,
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
            "length = -1 must be a finite number greater than zero"
        );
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
            "mass = NaN must be a finite number greater than zero"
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
