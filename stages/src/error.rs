//! The one error type of the domain crate: a value outside its allowed range.
//!
//! Every validating constructor in `stages` returns [`ModelError`], whose
//! message names the quantity, the offending value with its unit, and the
//! range that is allowed, so the caller (CLI, experiment loader) can pass it
//! on verbatim.

use std::fmt;

/// A parameter that failed validation.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelError {
    /// Human name of the quantity, e.g. `"sprung mass"`.
    pub quantity: &'static str,
    /// Short symbol or field name, e.g. `"ms"`.
    pub symbol: &'static str,
    /// The value that was rejected.
    pub value: f64,
    /// Unit of the value, e.g. `"kg"`.
    pub unit: &'static str,
    /// The allowed range in words, e.g. `"a finite number > 0"`.
    pub allowed: String,
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // "controller hysteresis = 10", not "… hysteresis hysteresis = 10 ".
        if self.quantity.ends_with(self.symbol) {
            write!(f, "{} = {}", self.quantity, self.value)?;
        } else {
            write!(f, "{} {} = {}", self.quantity, self.symbol, self.value)?;
        }
        if !self.unit.is_empty() {
            write!(f, " {}", self.unit)?;
        }
        write!(f, " is out of range: it must be {}", self.allowed)
    }
}

impl std::error::Error for ModelError {}

/// Checks that `value` is finite and strictly positive.
pub fn positive(
    quantity: &'static str,
    symbol: &'static str,
    value: f64,
    unit: &'static str,
) -> Result<f64, ModelError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ModelError {
            quantity,
            symbol,
            value,
            unit,
            allowed: "a finite number > 0".into(),
        })
    }
}

/// Checks that `value` is finite and `>= 0`.
pub fn non_negative(
    quantity: &'static str,
    symbol: &'static str,
    value: f64,
    unit: &'static str,
) -> Result<f64, ModelError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ModelError {
            quantity,
            symbol,
            value,
            unit,
            allowed: "a finite number >= 0".into(),
        })
    }
}

/// Checks that `lo <= value <= hi` (and finite).
pub fn within(
    quantity: &'static str,
    symbol: &'static str,
    value: f64,
    unit: &'static str,
    lo: f64,
    hi: f64,
) -> Result<f64, ModelError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(ModelError {
            quantity,
            symbol,
            value,
            unit,
            allowed: format!("a finite number in [{lo}, {hi}]"),
        })
    }
}
