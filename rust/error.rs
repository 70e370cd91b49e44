//! Every way an input to the core can be wrong, each naming the offending field.
//!
//! The Python layer maps each variant to one exception class once, at the boundary
//! (`rust/py/errors.rs`), so the core never needs to know about Python.

use std::fmt;

/// An error raised while validating or running a model.
///
/// `field` is a dotted path into the scenario (`"plant.A"`, `"l1.omega_bounds"`,
/// `"fuzzy.output.VL"`) so that a user can find the value to fix.
#[derive(Debug, Clone, PartialEq)]
pub enum CoreError {
    /// A value that must be finite is NaN or infinite.
    NonFinite { field: String },
    /// A scalar outside its allowed range; `allowed` reads like `"> 0"` or `"[0.1, 10]"`.
    OutOfRange {
        field: String,
        value: f64,
        allowed: String,
    },
    /// An array or list of the wrong size.
    Shape {
        field: String,
        expected: String,
        got: String,
    },
    /// The controller cannot be designed for this plant (non-Hurwitz `Am`,
    /// uncontrollable pair, undefined feedforward gain, singular Lyapunov equation).
    Design { field: String, reason: String },
    /// Anything else that is structurally invalid (unordered membership function,
    /// unknown label, period not a multiple of the step, ...).
    Invalid { field: String, reason: String },
    /// A long computation was cancelled from outside (Ctrl-C).
    Cancelled,
}

impl CoreError {
    /// The field this error is about, if any.
    pub fn field(&self) -> Option<&str> {
        match self {
            CoreError::NonFinite { field }
            | CoreError::OutOfRange { field, .. }
            | CoreError::Shape { field, .. }
            | CoreError::Design { field, .. }
            | CoreError::Invalid { field, .. } => Some(field),
            CoreError::Cancelled => None,
        }
    }

    pub(crate) fn invalid(field: impl Into<String>, reason: impl Into<String>) -> Self {
        CoreError::Invalid {
            field: field.into(),
            reason: reason.into(),
        }
    }

    pub(crate) fn design(field: impl Into<String>, reason: impl Into<String>) -> Self {
        CoreError::Design {
            field: field.into(),
            reason: reason.into(),
        }
    }

    pub(crate) fn shape(
        field: impl Into<String>,
        expected: impl Into<String>,
        got: impl Into<String>,
    ) -> Self {
        CoreError::Shape {
            field: field.into(),
            expected: expected.into(),
            got: got.into(),
        }
    }
}

/// A number as messages show it: the shortest digits that read back to the same value,
/// in exponent form outside `[1e-4, 1e16)` (the `%g` convention, Python's `repr`), so that
/// `1e-300` is written as `1e-300`, not as 300 zeros (Rust's plain `{}` of an `f64`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct G(pub f64);

impl fmt::Display for G {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        let a = v.abs();
        if v == 0.0 || !v.is_finite() || (1e-4..1e16).contains(&a) {
            write!(f, "{v}")
        } else {
            write!(f, "{v:e}")
        }
    }
}

impl fmt::Display for CoreError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CoreError::NonFinite { field } => write!(f, "{field}: must be finite (got NaN or inf)"),
            CoreError::OutOfRange {
                field,
                value,
                allowed,
            } => write!(
                f,
                "{field}: {} is out of range, allowed {allowed}",
                G(*value)
            ),
            CoreError::Shape {
                field,
                expected,
                got,
            } => write!(f, "{field}: expected {expected}, got {got}"),
            CoreError::Design { field, reason } => write!(f, "{field}: {reason}"),
            CoreError::Invalid { field, reason } => write!(f, "{field}: {reason}"),
            CoreError::Cancelled => write!(f, "cancelled"),
        }
    }
}

impl std::error::Error for CoreError {}

/// Shorthand used throughout the crate.
pub type Result<T> = std::result::Result<T, CoreError>;

/// Checks that `value` is finite.
pub(crate) fn check_finite(field: &str, value: f64) -> Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(CoreError::NonFinite {
            field: field.to_string(),
        })
    }
}

/// Checks that every entry of `values` is finite, naming the first bad index.
pub(crate) fn check_all_finite(field: &str, values: &[f64]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(CoreError::NonFinite {
            field: format!("{field}[{i}]"),
        }),
    }
}

/// Checks `value > 0` (and finite).
pub(crate) fn check_positive(field: &str, value: f64) -> Result<()> {
    check_finite(field, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(CoreError::OutOfRange {
            field: field.to_string(),
            value,
            allowed: "> 0".to_string(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::G;

    #[test]
    fn numbers_print_in_g_style() {
        for (v, want) in [
            (1e-300, "1e-300"),
            (-2.5e-7, "-2.5e-7"),
            (1e20, "1e20"),
            (0.01, "0.01"),
            (8.0, "8"),
            (1e-4, "0.0001"),
            (123456.789, "123456.789"),
            (0.0, "0"),
            (f64::INFINITY, "inf"),
        ] {
            assert_eq!(G(v).to_string(), want);
        }
    }
}
