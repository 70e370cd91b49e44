//! The paper's fuzzy controller facts as module constants of `fuzzy_l1._core`, so the
//! Python package reads them from the one definition in `crate::fuzzy::paper` instead of
//! keeping a copy.

use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::fuzzy::paper::{
    paper_output_mfs, PAPER_INPUT_MFS, PAPER_INPUT_UNIVERSE, PAPER_OUTPUT_UNIVERSE,
    PAPER_PARAM_NAMES, PAPER_RULE_TABLE, PAPER_TABLE_ORDER, PAPER_TERMS,
};
use crate::fuzzy::DEFAULT_RESOLUTION;
use crate::model::{Model, ModelSpec};

use super::errors::IntoPyResult;
use super::model::PyModel;

/// The five output triangles `[l, c, h]` (Z, VS, S, L, VL) of the tied family from the 9
/// parameters, without the bounds check of `paper_output_mfs` (any 9 numbers).
#[pyfunction]
fn paper_family_mfs(params: [f64; 9]) -> Vec<Vec<f64>> {
    paper_output_mfs(&params).map(|t| t.to_vec()).to_vec()
}

/// The core's own definition of paper case 1, 2 or 3 (`ModelSpec::paper`: 8 s, the
/// multirate integrator; RK4 for case 3), designed; the package defines the cases by its
/// shipped files, and a test checks the two agree.
#[pyfunction]
fn paper_model(case: u32) -> PyResult<PyModel> {
    let spec = ModelSpec::paper(case).into_py_result()?;
    let model = Model::new(&spec).into_py_result()?;
    Ok(PyModel {
        inner: std::sync::Arc::new(model),
    })
}

/// Adds the paper constants to the module `m`.
pub(super) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(paper_family_mfs, m)?)?;
    m.add_function(wrap_pyfunction!(paper_model, m)?)?;
    m.add("PAPER_PARAM_NAMES", PAPER_PARAM_NAMES.to_vec())?;
    m.add("PAPER_TERMS", PAPER_TERMS.to_vec())?;
    m.add(
        "PAPER_INPUT_MFS",
        PAPER_INPUT_MFS.map(|t| t.to_vec()).to_vec(),
    )?;
    m.add("PAPER_INPUT_UNIVERSE", PAPER_INPUT_UNIVERSE.to_vec())?;
    m.add("PAPER_OUTPUT_UNIVERSE", PAPER_OUTPUT_UNIVERSE.to_vec())?;
    m.add("PAPER_TABLE_ORDER", PAPER_TABLE_ORDER.to_vec())?;
    m.add(
        "PAPER_RULE_TABLE",
        PAPER_RULE_TABLE.map(|r| r.to_vec()).to_vec(),
    )?;
    // The operators of `paper_system_with_outputs` (classic Mamdani).
    let ops = PyDict::new(m.py());
    ops.set_item("and_op", "min")?;
    ops.set_item("implication", "min")?;
    ops.set_item("aggregation", "max")?;
    ops.set_item("defuzzifier", "centroid")?;
    ops.set_item("resolution", DEFAULT_RESOLUTION)?;
    m.add("PAPER_OPERATORS", ops)?;
    Ok(())
}
