//! A user's value quoted in a message, in a bounded form: `1e308` rather
//! than its 309 digits, `1.9e-7` rather than `0.00000019`.
//!
//! Every error message that repeats a number from the input goes through
//! [`show_value`] (or [`show_fixed`] where a fixed number of decimals reads
//! better), so a huge or tiny value never floods the terminal.

use std::fmt;

/// Magnitudes at or above this are shown in exponent form.
pub const EXPONENT_ABOVE: f64 = 1e6;

/// Non-zero magnitudes below this are shown in exponent form.
pub const EXPONENT_BELOW: f64 = 1e-3;

/// A value as a message shows it ([`show_value`], [`show_fixed`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShownValue {
    value: f64,
    decimals: Option<usize>,
}

/// `value` as a message shows it: the shortest exact form, or exponent form
/// (`{:e}`) when its magnitude is at least [`EXPONENT_ABOVE`] or below
/// [`EXPONENT_BELOW`] (zero, NaN and infinities as they are).
pub fn show_value(value: f64) -> ShownValue {
    ShownValue {
        value,
        decimals: None,
    }
}

/// `value` with `decimals` decimals, or in exponent form with as many
/// decimals under the rule of [`show_value`].
pub fn show_fixed(value: f64, decimals: usize) -> ShownValue {
    ShownValue {
        value,
        decimals: Some(decimals),
    }
}

/// `text` unchanged, unless it is a number that [`show_value`] would show
/// differently (a huge or tiny one): then in that form. For values that
/// reach a message already formatted as text.
pub fn show_number_text(text: String) -> String {
    match text.trim().parse::<f64>() {
        Ok(v) if show_value(v).is_extreme() => show_value(v).to_string(),
        _ => text,
    }
}

impl ShownValue {
    fn is_extreme(&self) -> bool {
        let a = self.value.abs();
        self.value.is_finite() && a != 0.0 && !(EXPONENT_BELOW..EXPONENT_ABOVE).contains(&a)
    }
}

impl fmt::Display for ShownValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.is_extreme(), self.decimals) {
            (true, None) => write!(f, "{:e}", self.value),
            (true, Some(d)) => write!(f, "{:.*e}", d, self.value),
            (false, None) => write!(f, "{}", self.value),
            (false, Some(d)) => write!(f, "{:.*}", d, self.value),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn huge_and_tiny_values_are_bounded() {
        assert_eq!(show_value(1e308).to_string(), "1e308");
        assert_eq!(show_value(-2.5e7).to_string(), "-2.5e7");
        assert_eq!(show_value(1.9e-7).to_string(), "1.9e-7");
        assert_eq!(show_value(0.19).to_string(), "0.19");
        assert_eq!(show_value(999999.0).to_string(), "999999");
        assert_eq!(show_value(0.0).to_string(), "0");
        assert_eq!(show_value(f64::NAN).to_string(), "NaN");
        assert_eq!(show_value(f64::NEG_INFINITY).to_string(), "-inf");
        assert_eq!(show_fixed(1e308, 3).to_string(), "1.000e308");
        assert_eq!(show_fixed(12.34567, 3).to_string(), "12.346");
        assert!(show_value(f64::MAX).to_string().len() < 30);
        assert_eq!(show_number_text(1e300.to_string()), "1e300");
        assert_eq!(show_number_text("0.5".into()), "0.5");
        assert_eq!(show_number_text("[1, 2]".into()), "[1, 2]");
    }
}
