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
//! the floor), whose errors [`CaseError::Value`] wraps with the file, line,
//! column and key of the value at fault. What the
//! object and start are lives in [`crate::object`]; flying them is left to
//! the callers.

use super::{ObjectError, ObjectKind, ObjectSpec, RotationMode, StartSpec};
use crate::error::Location;
use crate::io::toml_error::{line_col, parse_toml_file, read_toml_text, TomlFileError};
use crate::units::{parse_length_m, parse_mass_kg, UnitError};
use serde::Deserialize;
use std::path::Path;
use thiserror::Error;
use toml::Spanned;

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
    #[error("{at}: [{table}] {key} = {text:?}")]
    Unit {
        /// Where the value sits: file, line and column.
        at: Box<Location>,
        /// Its table, `object` or `start`.
        table: &'static str,
        /// Its key.
        key: &'static str,
        /// The text as written.
        text: String,
        /// Cause.
        source: UnitError,
    },
    /// A value of the file that breaks a rule of the object or start (the
    /// rule, its cause, names the key and the value in SI units).
    #[error("{at}: [{table}]")]
    Value {
        /// Where the value sits: file, line and column.
        at: Box<Location>,
        /// Its table, `object` or `start`.
        table: &'static str,
        /// Its key.
        key: &'static str,
        /// The rule it breaks.
        source: ObjectError,
    },
    /// An object or start whose values break a rule (from the flags).
    #[error(transparent)]
    Object(#[from] ObjectError),
}

crate::error::input_fault_always!(CaseError);

/// A number in SI units or a text with a unit suffix.
#[derive(Debug, Clone)]
enum Quantity {
    Number(f64),
    Text(String),
}

/// What a quantity of a case file must be, for the parser's message.
const QUANTITY_FORM: &str =
    "a number in SI units (m, kg) or a text with a unit, such as \"25.4mm\" or \"0.19g\"";

impl<'de> Deserialize<'de> for Quantity {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct QuantityVisitor;
        impl serde::de::Visitor<'_> for QuantityVisitor {
            type Value = Quantity;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(QUANTITY_FORM)
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Quantity, E> {
                Ok(Quantity::Number(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Quantity, E> {
                Ok(Quantity::Number(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Quantity, E> {
                Ok(Quantity::Number(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Quantity, E> {
                Ok(Quantity::Text(v.to_string()))
            }
        }
        d.deserialize_any(QuantityVisitor)
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectToml {
    kind: Spanned<ObjectKind>,
    diameter: Spanned<Quantity>,
    mass: Spanned<Quantity>,
    length: Option<Spanned<Quantity>>,
    #[serde(default)]
    rotation: Option<Spanned<RotationMode>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StartToml {
    r0: Spanned<Quantity>,
    h0: Spanned<Quantity>,
    #[serde(default)]
    theta0_rad: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CaseToml {
    name: Option<String>,
    object: ObjectToml,
    start: StartToml,
}

/// Places of a case file's values, to name the one at fault.
struct Places<'a> {
    path: &'a Path,
    text: &'a str,
}

impl Places<'_> {
    /// The place of a value whose span is `span`.
    fn at(&self, span: std::ops::Range<usize>) -> Box<Location> {
        let (line, column) = line_col(self.text, span.start);
        Box::new(Location::new(self.path, line, column))
    }

    /// The quantity at `q` in SI units, read with `parse`.
    fn quantity(
        &self,
        q: &Spanned<Quantity>,
        table: &'static str,
        key: &'static str,
        parse: fn(&str) -> Result<f64, UnitError>,
    ) -> Result<f64, CaseError> {
        match q.get_ref() {
            Quantity::Number(v) => Ok(*v),
            Quantity::Text(t) => parse(t).map_err(|source| CaseError::Unit {
                at: self.at(q.span()),
                table,
                key,
                text: t.clone(),
                source,
            }),
        }
    }
}

/// Read a case file.
pub fn read_case(path: &Path) -> Result<CaseSpec, CaseError> {
    let text = read_toml_text(path)?;
    parse_case(path, &text)
}

/// The value an object or start fault is about, if it is about one.
fn value_name(e: &ObjectError) -> Option<&'static str> {
    match e {
        ObjectError::Invalid { what, .. } => Some(what),
        ObjectError::OutOfRange(r) => Some(r.what),
        ObjectError::Shape(_) => None,
    }
}

/// Parse case TOML text (named `path` in errors). A value that breaks a
/// rule is named by its file, line, column, table and key.
pub fn parse_case(path: &Path, text: &str) -> Result<CaseSpec, CaseError> {
    let t: CaseToml = parse_toml_file(path, text)?;
    let places = Places { path, text };
    let o = &t.object;
    let object_fault = |source: ObjectError| {
        let (key, span) = match (value_name(&source), &o.length, &o.rotation) {
            (Some("diameter"), ..) => ("diameter", o.diameter.span()),
            (Some("mass"), ..) => ("mass", o.mass.span()),
            // A bad length, or a length given for a sphere.
            (what, Some(l), _) if *o.kind.get_ref() == ObjectKind::Sphere || what.is_some() => {
                ("length", l.span())
            }
            // Free rotation asked of a sphere.
            (_, _, Some(r)) if *o.kind.get_ref() == ObjectKind::Sphere => ("rotation", r.span()),
            // A cylinder without a length.
            _ => ("kind", o.kind.span()),
        };
        CaseError::Value {
            at: places.at(span),
            table: "object",
            key,
            source,
        }
    };
    let object = ObjectSpec::new(
        *o.kind.get_ref(),
        places.quantity(&o.diameter, "object", "diameter", parse_length_m)?,
        o.length
            .as_ref()
            .map(|l| places.quantity(l, "object", "length", parse_length_m))
            .transpose()?,
        places.quantity(&o.mass, "object", "mass", parse_mass_kg)?,
        o.rotation
            .as_ref()
            .map(|r| *r.get_ref())
            .unwrap_or_default(),
    )
    .map_err(object_fault)?;
    let st = &t.start;
    let start = StartSpec::new(
        &object,
        places.quantity(&st.r0, "start", "r0", parse_length_m)?,
        places.quantity(&st.h0, "start", "h0", parse_length_m)?,
        st.theta0_rad.as_ref().map_or(0.0, |v| *v.get_ref()),
    )
    .map_err(|source| {
        let (key, span) = match value_name(&source) {
            Some("r0") => ("r0", st.r0.span()),
            Some("theta0") => (
                "theta0_rad",
                st.theta0_rad.as_ref().map_or(st.r0.span(), |v| v.span()),
            ),
            _ => ("h0", st.h0.span()),
        };
        CaseError::Value {
            at: places.at(span),
            table: "start",
            key,
            source,
        }
    })?;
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
        let chain = |t: &str| crate::error::describe_chain(&parse_case(p, t).unwrap_err());
        let e = chain(&good.replace("0.19g", "-0.19g"));
        assert!(e.contains("case.toml:5:8: [object]: mass = -1.9e-4"), "{e}");
        let e = chain(&good.replace("0.2795", "0.005"));
        assert!(e.contains("case.toml:8:6: [start]: h0 = 0.005"), "{e}");
        let e = chain(&good.replace("\"25.4mm\"", "true"));
        assert!(
            e.contains(
                "case.toml:4:12: invalid type: boolean `true`, expected a number in SI units"
            ),
            "{e}"
        );
    }
}
