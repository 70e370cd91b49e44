//! The one place where a [`CoreError`] becomes a Python exception.
//!
//! The exception classes live in `fuzzy_l1.errors` (they need multiple inheritance,
//! e.g. `ShapeError(ConfigError)` with `ConfigError(FuzzyL1Error, ValueError)`), so the
//! binding looks them up by name when an error actually happens.

use pyo3::exceptions::{PyKeyboardInterrupt, PyValueError};
use pyo3::prelude::*;

use crate::error::CoreError;

/// Converts a core error into the matching `fuzzy_l1.errors` exception.
pub fn to_pyerr(err: CoreError) -> PyErr {
    let class = match &err {
        CoreError::Cancelled => return PyKeyboardInterrupt::new_err("interrupted"),
        CoreError::NonFinite { .. } => "NonFiniteError",
        CoreError::OutOfRange { .. } => "OutOfRangeError",
        CoreError::Shape { .. } => "ShapeError",
        CoreError::Design { .. } => "DesignError",
        CoreError::Invalid { .. } => "ConfigError",
    };
    let message = err.to_string();
    let field = err.field().map(str::to_owned);
    Python::attach(|py| {
        let built = py
            .import("fuzzy_l1.errors")
            .and_then(|m| m.getattr(class))
            .and_then(|cls| cls.call1((message.clone(), field)));
        match built {
            Ok(exc) => PyErr::from_value(exc),
            Err(_) => PyValueError::new_err(message),
        }
    })
}

/// `Result<T, CoreError>` → `PyResult<T>`.
pub trait IntoPyResult<T> {
    fn into_py_result(self) -> PyResult<T>;
}

impl<T> IntoPyResult<T> for Result<T, CoreError> {
    fn into_py_result(self) -> PyResult<T> {
        self.map_err(to_pyerr)
    }
}
