//! Parsing of command-line quantities with unit suffixes.
//!
//! The study states sizes in mm and masses in g, so the CLI accepts
//! `25.4mm`, `0.19g`, `305mm`, `1.5m`, `2cm`, `0.3kg`. A bare number is taken
//! in the SI base unit (metres, kilograms). Library code never sees suffixes.

use thiserror::Error;

/// A quantity that could not be parsed.
#[derive(Debug, Error, PartialEq)]
pub enum UnitError {
    /// The text is not a number with a known suffix.
    #[error(
        "cannot read {text:?} as a {kind}: expected a number with an optional suffix ({suffixes})"
    )]
    Malformed {
        /// The text given.
        text: String,
        /// Length or mass.
        kind: &'static str,
        /// The accepted suffixes.
        suffixes: &'static str,
    },
    /// The number is NaN or infinite.
    #[error("{text:?} is not a finite {kind}")]
    NotFinite {
        /// The text given.
        text: String,
        /// Length or mass.
        kind: &'static str,
    },
}

crate::error::input_fault_always!(UnitError);

/// Length suffixes with their power of ten to metres.
const LENGTH_UNITS: &[(&str, i32)] = &[("mm", -3), ("cm", -2), ("km", 3), ("m", 0)];
/// Mass suffixes with their power of ten to kilograms.
const MASS_UNITS: &[(&str, i32)] = &[("mg", -6), ("kg", 0), ("g", -3)];

/// The number `num` times `10^shift`, rounded once from the user's digits
/// (the decimal point moved in the text), so that `46mm` is the double
/// nearest 0.046 and messages show the user's digits rather than the noise
/// of a multiplication (`0.045999999999999999`). `None` if `num` is not a
/// plain decimal number.
fn shift_decimal(num: &str, shift: i32) -> Option<f64> {
    let (mantissa, exp) = match num.find(['e', 'E']) {
        Some(i) => (&num[..i], num[i + 1..].parse::<i32>().ok()?),
        None => (num, 0),
    };
    let plain = |c: char| c.is_ascii_digit() || matches!(c, '.' | '-' | '+');
    if mantissa.is_empty() || !mantissa.chars().all(plain) {
        return None;
    }
    format!("{mantissa}e{}", exp.checked_add(shift)?)
        .parse()
        .ok()
}

fn parse_with(
    text: &str,
    units: &[(&str, i32)],
    kind: &'static str,
    suffixes: &'static str,
) -> Result<f64, UnitError> {
    let t = text.trim();
    let malformed = || UnitError::Malformed {
        text: text.to_string(),
        kind,
        suffixes,
    };
    let (num, shift) = units
        .iter()
        .find_map(|(s, f)| t.strip_suffix(s).map(|n| (n.trim_end(), *f)))
        .unwrap_or((t, 0));
    let value: f64 = num.parse().map_err(|_| malformed())?;
    if !value.is_finite() {
        return Err(UnitError::NotFinite {
            text: text.to_string(),
            kind,
        });
    }
    let scaled = shift_decimal(num, shift).unwrap_or(value * 10f64.powi(shift));
    if !scaled.is_finite() {
        return Err(UnitError::NotFinite {
            text: text.to_string(),
            kind,
        });
    }
    Ok(scaled)
}

/// Parse a length: `25.4mm`, `2.5cm`, `1.5m`, or a bare number in metres.
pub fn parse_length_m(text: &str) -> Result<f64, UnitError> {
    parse_with(text, LENGTH_UNITS, "length", "mm, cm, m, km")
}

/// Parse a mass: `0.19g`, `190mg`, `0.3kg`, or a bare number in kilograms.
pub fn parse_mass_kg(text: &str) -> Result<f64, UnitError> {
    parse_with(text, MASS_UNITS, "mass", "mg, g, kg")
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn suffixes_keep_the_users_digits() {
        assert_eq!(parse_length_m("1001mm").unwrap().to_string(), "1.001");
        assert_eq!(parse_length_m("46mm").unwrap().to_string(), "0.046");
        assert_eq!(parse_mass_kg("0.1mg").unwrap().to_string(), "0.0000001");
        assert_eq!(parse_length_m("2.5e2mm").unwrap(), 0.25);
        assert_eq!(parse_length_m("-3cm").unwrap(), -0.03);
        assert!(parse_length_m("1e308km").is_err());
    }

    #[test]
    fn lengths_and_masses() {
        assert_relative_eq!(parse_length_m("25.4mm").unwrap(), 0.0254, epsilon = 1e-15);
        assert_relative_eq!(parse_length_m("1.5").unwrap(), 1.5);
        assert_relative_eq!(parse_length_m("2 cm").unwrap(), 0.02, epsilon = 1e-15);
        assert_relative_eq!(parse_mass_kg("0.19g").unwrap(), 0.00019, epsilon = 1e-18);
        assert_relative_eq!(parse_mass_kg("190mg").unwrap(), 0.00019, epsilon = 1e-18);
        assert!(parse_length_m("12furlongs").is_err());
        assert!(parse_length_m("nanmm").is_err());
        assert!(parse_mass_kg("").is_err());
    }
}
