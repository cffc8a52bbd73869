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
//! Unknown keys are errors. The values are checked by [`ObjectSpec::new`]
//! and [`StartSpec::new`] (sizes and masses positive, the object clear of
//! the floor), whose errors [`CaseError`] passes on unchanged. What the
//! object and start are lives in [`crate::object`]; flying them is left to
//! the callers.

use crate::io::toml_error::{parse_toml_file, read_toml_text, TomlFileError};
use crate::object::{ObjectError, ObjectKind, ObjectSpec, RotationMode, StartSpec};
use crate::units::{parse_length_m, parse_mass_kg, UnitError};
use serde::Deserialize;
use std::path::Path;
use thiserror::Error;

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
    /// The file cannot be read, or its TOML does not deserialise.
    #[error(transparent)]
    File(#[from] TomlFileError),
    /// A quantity that cannot be read.
    #[error("{context}")]
    Unit {
        /// Where.
        context: String,
        /// Cause.
        source: UnitError,
    },
    /// An object or start whose values break a rule.
    #[error(transparent)]
    Object(#[from] ObjectError),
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

/// Read a case file.
pub fn read_case(path: &Path) -> Result<CaseSpec, CaseError> {
    let text = read_toml_text(path)?;
    parse_case(path, &text)
}

/// Parse case TOML text (named `path` in errors).
pub fn parse_case(path: &Path, text: &str) -> Result<CaseSpec, CaseError> {
    let t: CaseToml = parse_toml_file(path, text)?;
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
