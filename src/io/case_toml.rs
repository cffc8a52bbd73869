//! The object-and-start case file of `simulate --case` and `compare --case`:
//!
//! ```toml
//! name = "Test 1"                 # optional
//! [object]
//! kind = "sphere"                 # sphere | cylinder
//! diameter = "25.4mm"             # a length with unit, or a bare number in m
//! mass = "0.19g"                  # a mass with unit, or a bare number in kg
//! # length = "38.1mm"             # cylinders only
//! # rotation = "fixed"            # cylinders: fixed (axis along x) | free
//! [start]
//! r0 = "305mm"                    # radius from the vortex axis
//! h0 = "279.5mm"                  # height of the centre above the floor
//! theta0_rad = 0.0                # optional
//! ```
//!
//! Unknown keys are errors; sizes and masses must be positive; the object
//! must start clear of the floor.

use crate::io::toml_error::parse_toml;
use crate::units::{parse_length_m, parse_mass_kg, UnitError};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use thiserror::Error;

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

/// A whole case.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseSpec {
    /// Optional name.
    pub name: Option<String>,
    /// The object.
    pub object: ObjectSpec,
    /// The start.
    pub start: StartSpec,
}

/// A bad object, start or case file.
#[derive(Debug, Error)]
pub enum CaseError {
    /// The file cannot be read.
    #[error("{path}: cannot read: {source}")]
    Read {
        /// File.
        path: PathBuf,
        /// Cause.
        source: std::io::Error,
    },
    /// Syntax, unknown or missing keys.
    #[error("{path}:{line}:{column}: {message}")]
    Parse {
        /// File.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// Message.
        message: String,
    },
    /// A quantity that cannot be read.
    #[error("{context}: {source}")]
    Unit {
        /// Where.
        context: String,
        /// Cause.
        source: UnitError,
    },
    /// A value out of range.
    #[error("{what} = {value} {why}")]
    Invalid {
        /// Which value.
        what: &'static str,
        /// Its value.
        value: f64,
        /// The rule.
        why: &'static str,
    },
    /// A length given for a sphere or missing for a cylinder.
    #[error("{0}")]
    Shape(&'static str),
}

/// A number in SI units or a text with a unit suffix.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
enum Quantity {
    Number(f64),
    Text(String),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectToml {
    kind: ObjectKind,
    diameter: Quantity,
    mass: Quantity,
    length: Option<Quantity>,
    #[serde(default)]
    rotation: RotationMode,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StartToml {
    r0: Quantity,
    h0: Quantity,
    #[serde(default)]
    theta0_rad: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CaseToml {
    name: Option<String>,
    object: ObjectToml,
    start: StartToml,
}

fn length(q: &Quantity, context: &str) -> Result<f64, CaseError> {
    match q {
        Quantity::Number(v) => Ok(*v),
        Quantity::Text(t) => parse_length_m(t).map_err(|source| CaseError::Unit {
            context: context.to_string(),
            source,
        }),
    }
}

fn mass(q: &Quantity, context: &str) -> Result<f64, CaseError> {
    match q {
        Quantity::Number(v) => Ok(*v),
        Quantity::Text(t) => parse_mass_kg(t).map_err(|source| CaseError::Unit {
            context: context.to_string(),
            source,
        }),
    }
}

fn positive(what: &'static str, value: f64) -> Result<f64, CaseError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(CaseError::Invalid {
            what,
            value,
            why: "must be a finite number greater than zero",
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
    ) -> Result<ObjectSpec, CaseError> {
        let length_m = match (kind, length_m) {
            (ObjectKind::Sphere, Some(_)) => {
                return Err(CaseError::Shape("a sphere has no length; drop the length"))
            }
            (ObjectKind::Cylinder, None) => {
                return Err(CaseError::Shape("a cylinder needs a length"))
            }
            (_, l) => l.map(|l| positive("length", l)).transpose()?,
        };
        if kind == ObjectKind::Sphere && rotation == RotationMode::Free {
            return Err(CaseError::Shape(
                "free rotation applies to cylinders only (a non-spinning sphere has no moments)",
            ));
        }
        Ok(ObjectSpec {
            kind,
            diameter_m: positive("diameter", diameter_m)?,
            length_m,
            mass_kg: positive("mass", mass_kg)?,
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
    ) -> Result<StartSpec, CaseError> {
        if !(r0_m.is_finite() && r0_m >= 0.0) {
            return Err(CaseError::Invalid {
                what: "r0",
                value: r0_m,
                why: "must be a finite radius >= 0",
            });
        }
        if !theta0_rad.is_finite() {
            return Err(CaseError::Invalid {
                what: "theta0",
                value: theta0_rad,
                why: "must be finite",
            });
        }
        if !(h0_m.is_finite() && h0_m >= object.start_half_height_m()) {
            return Err(CaseError::Invalid {
                what: "h0",
                value: h0_m,
                why: "puts the object below the floor: the centre must be at least half a diameter up",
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

/// Read a case file.
pub fn read_case(path: &Path) -> Result<CaseSpec, CaseError> {
    let text = std::fs::read_to_string(path).map_err(|source| CaseError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    parse_case(path, &text)
}

/// Parse case TOML text (named `path` in errors).
pub fn parse_case(path: &Path, text: &str) -> Result<CaseSpec, CaseError> {
    let t: CaseToml = parse_toml(text).map_err(|f| CaseError::Parse {
        path: path.to_path_buf(),
        line: f.line,
        column: f.column,
        message: f.message,
    })?;
    let ctx = |k: &str| format!("{}: [object] {k}", path.display());
    let object = ObjectSpec::new(
        t.object.kind,
        length(&t.object.diameter, &ctx("diameter"))?,
        t.object
            .length
            .as_ref()
            .map(|l| length(l, &ctx("length")))
            .transpose()?,
        mass(&t.object.mass, &ctx("mass"))?,
        t.object.rotation,
    )?;
    let sctx = |k: &str| format!("{}: [start] {k}", path.display());
    let start = StartSpec::new(
        &object,
        length(&t.start.r0, &sctx("r0"))?,
        length(&t.start.h0, &sctx("h0"))?,
        t.start.theta0_rad,
    )?;
    Ok(CaseSpec {
        name: t.name,
        object,
        start,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn test1_case_parses_and_bad_cases_fail() {
        let p = Path::new("case.toml");
        let good = "name = \"Test 1\"\n[object]\nkind = \"sphere\"\ndiameter = \"25.4mm\"\nmass = \"0.19g\"\n[start]\nr0 = \"305mm\"\nh0 = 0.2795\n";
        let c = parse_case(p, good).unwrap();
        assert!((c.object.diameter_m - 0.0254).abs() < 1e-15);
        assert!((c.start.h0_m - 0.2795).abs() < 1e-15);
        for bad in [
            good.replace("sphere", "cube"),
            good.replace("0.19g", "-0.19g"),
            good.replace("0.2795", "0.005"),
            good.replace("0.19g", "0.19 furlong"),
            format!("{good}colour = 3\n"),
            good.replace("kind = \"sphere\"", "kind = \"cylinder\""),
        ] {
            assert!(parse_case(p, &bad).is_err(), "{bad}");
        }
        let e = parse_case(p, &format!("{good}colour = 3\n")).unwrap_err();
        assert!(e.to_string().contains("case.toml:9:"), "{e}");
    }
}
