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
mod paper;
mod robust;

use std::sync::Arc;

use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray2};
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

/// A run's outcome as the dict `simulate` returns.
pub(super) fn outcome_dict(
    py: Python<'_>,
    out: crate::run::simulate::SimOutcome,
) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    let mt = &out.metrics;
    let metrics = PyDict::new(py);
    for (k, v) in [
        ("cost", mt.cost),
        ("ise", mt.ise),
        ("iae", mt.iae),
        ("rms_e", mt.rms_e),
        ("max_abs_e", mt.max_abs_e),
        ("max_abs_u", mt.max_abs_u),
        ("peak_abs_u", mt.peak_abs_u),
        ("tv_u", mt.tv_u),
        ("k_min", mt.k_min),
        ("k_max", mt.k_max),
        ("noise_rms", mt.noise_rms),
    ] {
        metrics.set_item(k, v)?;
    }
    for (k, v) in [
        ("clamp_count", mt.clamp_count),
        ("no_rule_count", mt.no_rule_count),
        ("gain_updates", mt.gain_updates),
        ("n_samples", mt.n_samples),
        ("steps", mt.steps),
        ("substeps", mt.substeps),
    ] {
        metrics.set_item(k, v)?;
    }
    d.set_item("cost", mt.cost)?;
    d.set_item("metrics", metrics)?;
    d.set_item("diverged", out.diverged)?;
    d.set_item("t_diverged", out.t_diverged)?;
    d.set_item(
        "above_penalty",
        crate::run::score::above_penalty(mt.cost, out.diverged),
    )?;
    let used = match out.integrator {
        crate::model::IntegratorSpec::Rk4 => "rk4",
        crate::model::IntegratorSpec::Multirate(_) => "multirate",
    };
    d.set_item("integrator", used)?;
    d.set_item("integrator_note", out.note)?;
    if let Some(tr) = out.trajectory {
        let n = tr.n;
        let ns = tr.t.len();
        for (k, v) in [
            ("t", tr.t),
            ("r", tr.r),
            ("y", tr.y),
            ("e", tr.e),
            ("u", tr.u),
            ("u_ad", tr.u_ad),
            ("k", tr.k),
            ("omega_hat", tr.omega_hat),
            ("theta_hat", tr.theta_hat),
            ("sigma_hat", tr.sigma_hat),
        ] {
            d.set_item(k, PyArray1::from_vec(py, v))?;
        }
        d.set_item("x", PyArray1::from_vec(py, tr.x).reshape([ns, n])?)?;
        d.set_item("x_hat", PyArray1::from_vec(py, tr.x_hat).reshape([ns, n])?)?;
        d.set_item("noise", PyArray1::from_vec(py, tr.noise).reshape([ns, n])?)?;
    }
    Ok(d)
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
