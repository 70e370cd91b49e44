//! The Python extension `fuzzy_l1._core`: the only code in the crate that knows Python.
//!
//! Pattern of every heavy call: extract owned Rust values, run the core on a worker
//! thread with the interpreter lock released, and wake every few tens of milliseconds to
//! let Python deliver signals; Ctrl-C sets the core's cancel flag and raises
//! `KeyboardInterrupt`.

mod analysis;
mod convert;
mod deploy;
mod deploy_sources;
mod errors;
mod expr;
mod fuzzy;
mod interrupt;
mod kinds;
mod model;
mod outcome;
mod paper;
mod robust;

use std::sync::Arc;

use numpy::{PyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::error::CoreError;
use crate::fuzzy::{
    paper_output_mfs, paper_params_from_slice, PAPER_BOUNDS, PAPER_REFERENCE_PARAMS,
};
use crate::run::batch;
use crate::run::simulate::simulate as core_simulate;

use errors::{to_pyerr, IntoPyResult};
use fuzzy::{schedule_of, PyFuzzySystem};
use interrupt::run_interruptible;
use model::PyModel;
use outcome::outcome_dict;

/// Simulates `model` with the fixed gain (`system=None`) or a fuzzy system; returns a
/// dict of numpy arrays (`t, r, y, e, u, u_ad, k, x, x_hat, omega_hat, theta_hat,
/// sigma_hat, noise`), `cost`, `metrics`, `diverged`, `t_diverged`, `above_penalty`,
/// `integrator` (`"rk4"` or `"multirate"`, the one the result came from) and
/// `integrator_note`.
#[pyfunction]
#[pyo3(signature = (model, system=None, record=true))]
fn simulate<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyModel>,
    system: Option<PyRef<'py, PyFuzzySystem>>,
    record: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let m = Arc::clone(&model.inner);
    let gain = schedule_of(system);
    let out = run_interruptible(py, |cancel| core_simulate(&m, &gain, record, Some(cancel)))?;
    outcome_dict(py, out)
}

/// Costs of the paper FLC for each row of `params` (shape `(n, 9)`), on `workers`
/// threads (None: rayon's default). Bit-identical for any thread count.
#[pyfunction]
#[pyo3(signature = (model, params, workers=None))]
fn cost_batch<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyModel>,
    params: PyReadonlyArray2<'py, f64>,
    workers: Option<usize>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let arr = params.as_array();
    if arr.ncols() != 9 {
        return Err(to_pyerr(CoreError::shape(
            "params",
            "shape (n, 9)",
            format!("({}, {})", arr.nrows(), arr.ncols()),
        )));
    }
    if arr.nrows() > batch::MAX_ROWS {
        return Err(to_pyerr(CoreError::OutOfRange {
            field: "params".into(),
            value: arr.nrows() as f64,
            allowed: format!("at most {} rows", batch::MAX_ROWS),
        }));
    }
    let rows: Vec<[f64; 9]> = arr
        .rows()
        .into_iter()
        .map(|r| std::array::from_fn(|j| r[j]))
        .collect();
    let m = Arc::clone(&model.inner);
    let costs = run_interruptible(py, |cancel| {
        batch::with_threads(workers, || batch::paper_cost_batch(&m, &rows, cancel))?
    })?;
    Ok(PyArray1::from_vec(py, costs))
}

/// Cost of one fuzzy system (or the fixed gain) without recording a trajectory.
#[pyfunction]
#[pyo3(signature = (model, system=None))]
fn cost<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyModel>,
    system: Option<PyRef<'py, PyFuzzySystem>>,
) -> PyResult<f64> {
    let m = Arc::clone(&model.inner);
    let gain = schedule_of(system);
    run_interruptible(py, |cancel| {
        core_simulate(&m, &gain, false, Some(cancel)).map(|o| o.metrics.cost)
    })
}

/// The five paper output triangles (rows Z, VS, S, L, VL) from the 9 parameters.
#[pyfunction]
fn py_paper_output_mfs(params: Vec<f64>) -> PyResult<Vec<[f64; 3]>> {
    let p = paper_params_from_slice(&params).into_py_result()?;
    crate::fuzzy::paper_system(&p).into_py_result()?;
    Ok(paper_output_mfs(&p).to_vec())
}

/// The Pomet–Praly projection `Proj(p, y)` for the set `[lower, upper]` with tolerance
/// `eps` (exposed for property tests and for users checking their own sets).
#[pyfunction]
fn project(lower: f64, upper: f64, eps: f64, p: f64, y: f64) -> PyResult<f64> {
    for (name, v) in [("lower", lower), ("upper", upper), ("eps", eps)] {
        crate::error::check_finite(name, v).into_py_result()?;
    }
    if !(upper > lower) || !(eps > 0.0) {
        return Err(to_pyerr(CoreError::invalid(
            "project",
            "needs lower < upper and eps > 0",
        )));
    }
    Ok(crate::control::projection::ProjectionSet::new(lower, upper, eps).project(p, y))
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyModel>()?;
    m.add_class::<PyFuzzySystem>()?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(cost_batch, m)?)?;
    m.add_function(wrap_pyfunction!(cost, m)?)?;
    m.add_function(wrap_pyfunction!(project, m)?)?;
    analysis::register(m)?;
    m.add_function(wrap_pyfunction!(expr::expr_eval, m)?)?;
    m.add_function(wrap_pyfunction!(expr::expr_rate, m)?)?;
    m.add_function(wrap_pyfunction!(expr::reference_eval, m)?)?;
    let f = wrap_pyfunction!(py_paper_output_mfs, m)?;
    m.add("paper_output_mfs", f)?;
    m.add("PAPER_BOUNDS", PAPER_BOUNDS.to_vec())?;
    m.add("PAPER_REFERENCE_PARAMS", PAPER_REFERENCE_PARAMS.to_vec())?;
    paper::register(m)?;
    robust::register(m)?;
    deploy::register(m)?;
    kinds::register(m)?;
    deploy_sources::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
