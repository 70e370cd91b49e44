//! The `kind` strings each section of the model spec accepts, as `fuzzy_l1._core.KINDS`,
//! so the Python dataclasses and the file reader check against the core's list instead
//! of keeping their own. The order is the one error messages list them in. A Python test
//! (tests/model/test_kinds.py) checks that the conversions in `convert.rs` and `fuzzy.rs`
//! accept exactly these.

use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Section -> accepted kinds.
pub const KINDS: [(&str, &[&str]); 7] = [
    (
        "nonlinearity",
        &["paper1", "paper2", "zero", "linear", "expr"],
    ),
    ("drive", &["paper2", "linear", "expr"]),
    ("input_channel", &["identity", "lag", "gain"]),
    (
        "reference",
        &["cosine", "sine", "step", "square", "sum", "expr", "sampled"],
    ),
    ("interpolation", &["linear", "pchip"]),
    ("integrator", &["rk4", "multirate"]),
    (
        "term",
        &[
            "triangle",
            "trapezoid",
            "gaussian",
            "gauss2mf",
            "gbellmf",
            "sigmf",
            "dsigmf",
            "psigmf",
            "smf",
            "zmf",
            "pimf",
            "constant",
        ],
    ),
];

/// Adds `KINDS` (a dict of lists) to the module `m`.
pub(super) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let d = PyDict::new(m.py());
    for (section, kinds) in KINDS {
        d.set_item(section, kinds.to_vec())?;
    }
    m.add("KINDS", d)?;
    Ok(())
}
