//! The one place where a [`CoreError`] becomes a Python exception.
//!
//! The exception classes live in `fuzzy_l1.errors` (they need multiple inheritance,
//! e.g. `ShapeError(ConfigError)` with `ConfigError(FuzzyL1Error, ValueError)`), so they
//! are imported from there: each class once, on its first use, and cached by pyo3. A missing
//! class is a broken installation and fails loudly instead of degrading to `ValueError`.

use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::import_exception;
use pyo3::prelude::*;

use crate::error::CoreError;

import_exception!(fuzzy_l1.errors, ConfigError);
import_exception!(fuzzy_l1.errors, DesignError);
import_exception!(fuzzy_l1.errors, NonFiniteError);
import_exception!(fuzzy_l1.errors, OutOfRangeError);
import_exception!(fuzzy_l1.errors, ShapeError);

/// Converts a core error into the matching `fuzzy_l1.errors` exception, built with the
/// arguments `(message, field)` (`field` is `None` when the error names none).
pub fn to_pyerr(err: CoreError) -> PyErr {
    let message = err.to_string();
    let args = (message, err.field().map(str::to_owned));
    match err {
        CoreError::Cancelled => PyKeyboardInterrupt::new_err("interrupted"),
        CoreError::NonFinite { .. } => NonFiniteError::new_err(args),
        CoreError::OutOfRange { .. } => OutOfRangeError::new_err(args),
        CoreError::Shape { .. } => ShapeError::new_err(args),
        CoreError::Design { .. } => DesignError::new_err(args),
        CoreError::Invalid { .. } => ConfigError::new_err(args),
    }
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
