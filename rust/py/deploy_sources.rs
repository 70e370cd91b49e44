//! The files of the controller crate `fuzzy-l1-deploy` (`deploy/`), embedded as they were
//! when this extension was compiled, for the Rust export to vendor: the exported crate
//! runs exactly the controller that the simulation ran.

use pyo3::prelude::*;

/// `(path inside the crate, text)` of every file of `deploy/` the crate needs to build
/// and test (the test module included: `lib.rs` names it).
const SOURCES: &[(&str, &str)] = &[
    ("Cargo.toml", include_str!("../../deploy/Cargo.toml")),
    ("src/lib.rs", include_str!("../../deploy/src/lib.rs")),
    (
        "src/controller.rs",
        include_str!("../../deploy/src/controller.rs"),
    ),
    ("src/design.rs", include_str!("../../deploy/src/design.rs")),
    ("src/exp.rs", include_str!("../../deploy/src/exp.rs")),
    ("src/filter.rs", include_str!("../../deploy/src/filter.rs")),
    ("src/flc.rs", include_str!("../../deploy/src/flc.rs")),
    ("src/pwl.rs", include_str!("../../deploy/src/pwl.rs")),
    ("src/real.rs", include_str!("../../deploy/src/real.rs")),
    ("src/tests.rs", include_str!("../../deploy/src/tests.rs")),
];

/// The controller crate's files as `(path, text)` pairs.
#[pyfunction]
fn deploy_sources() -> Vec<(&'static str, &'static str)> {
    SOURCES.to_vec()
}

pub(super) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(deploy_sources, m)?)?;
    Ok(())
}
