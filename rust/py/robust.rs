//! Many models in one call: the Monte Carlo evaluation, the robust fitness
//! (particles × draws) and the costs of a population of fuzzy systems, with the
//! interpreter lock released and Ctrl-C honoured.

use std::sync::Arc;

use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::error::CoreError;
use crate::model::Model;
use crate::run::batch;
use crate::run::batch_models;
use crate::run::score::Metrics;
use crate::run::simulate::SimOutcome;

use super::errors::{to_pyerr, IntoPyResult};
use super::fuzzy::{schedule_of, PyFuzzySystem};
use super::interrupt::run_interruptible;
use super::model::PyModel;

/// The float metrics of one run, by the names `simulate` uses.
fn float_metrics(m: &Metrics) -> [(&'static str, f64); 11] {
    [
        ("cost", m.cost),
        ("ise", m.ise),
        ("iae", m.iae),
        ("rms_e", m.rms_e),
        ("max_abs_e", m.max_abs_e),
        ("max_abs_u", m.max_abs_u),
        ("peak_abs_u", m.peak_abs_u),
        ("tv_u", m.tv_u),
        ("k_min", m.k_min),
        ("k_max", m.k_max),
        ("noise_rms", m.noise_rms),
    ]
}

/// The count metrics of one run.
fn count_metrics(m: &Metrics) -> [(&'static str, f64); 6] {
    [
        ("clamp_count", m.clamp_count as f64),
        ("no_rule_count", m.no_rule_count as f64),
        ("gain_updates", m.gain_updates as f64),
        ("n_samples", m.n_samples as f64),
        ("steps", m.steps as f64),
        ("substeps", m.substeps as f64),
    ]
}

/// Every metric of one run, floats then counts (as floats, so they share one array type).
fn metric_row(m: &Metrics) -> Vec<(&'static str, f64)> {
    let mut row = float_metrics(m).to_vec();
    row.extend(count_metrics(m));
    row
}

fn models_of(models: &[PyRef<'_, PyModel>]) -> Result<Vec<Arc<Model>>, CoreError> {
    if models.is_empty() {
        return Err(CoreError::OutOfRange {
            field: "models".into(),
            value: 0.0,
            allowed: "at least one model".into(),
        });
    }
    Ok(models.iter().map(|m| Arc::clone(&m.inner)).collect())
}

/// Every `stride`-th sample of `t`, `y` and `u` of each run, as `(n_runs, m)` arrays padded
/// with NaN (after a divergence, or for shorter horizons).
fn coarse<'py>(
    py: Python<'py>,
    d: &Bound<'py, PyDict>,
    out: &[SimOutcome],
    stride: usize,
) -> PyResult<()> {
    let width = out
        .iter()
        .filter_map(|o| o.trajectory.as_ref())
        .map(|tr| tr.t.len().div_ceil(stride))
        .max()
        .unwrap_or(0);
    for name in ["t", "y", "u"] {
        let mut v = vec![f64::NAN; out.len() * width];
        for (i, o) in out.iter().enumerate() {
            let Some(tr) = o.trajectory.as_ref() else {
                continue;
            };
            let src = match name {
                "t" => &tr.t,
                "y" => &tr.y,
                _ => &tr.u,
            };
            for (j, x) in src.iter().step_by(stride).enumerate() {
                v[i * width + j] = *x;
            }
        }
        d.set_item(name, PyArray1::from_vec(py, v).reshape([out.len(), width])?)?;
    }
    Ok(())
}

/// Runs every model of `models` under the fixed gain (`system=None`) or the fuzzy
/// `system`, on `workers` threads (None: rayon's default). Returns a dict of arrays of
/// one entry per model: `cost`, `diverged` (bool), `t_diverged` (NaN where none), and
/// `metrics` (a dict of the `simulate` metric names); with `stride`, also `t`, `y`, `u`
/// of shape `(n_models, m)`: every `stride`-th sample, NaN-padded. Bit-identical for any
/// thread count, and each entry equals `simulate` of its model.
#[pyfunction]
#[pyo3(signature = (models, system=None, stride=None, workers=None))]
pub(super) fn simulate_models<'py>(
    py: Python<'py>,
    models: Vec<PyRef<'py, PyModel>>,
    system: Option<PyRef<'py, PyFuzzySystem>>,
    stride: Option<usize>,
    workers: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    if stride == Some(0) {
        return Err(to_pyerr(CoreError::OutOfRange {
            field: "stride".into(),
            value: 0.0,
            allowed: ">= 1".into(),
        }));
    }
    let ms = models_of(&models).into_py_result()?;
    let gain = schedule_of(system);
    let out = run_interruptible(py, |cancel| {
        let refs: Vec<&Model> = ms.iter().map(|m| m.as_ref()).collect();
        batch::with_threads(workers, || {
            batch_models::simulate_models(&refs, &gain, stride.is_some(), cancel)
        })?
    })?;
    let d = PyDict::new(py);
    let metrics = PyDict::new(py);
    let names = metric_row(&Metrics::default());
    for (j, (name, _)) in names.iter().enumerate() {
        let v: Vec<f64> = out.iter().map(|o| metric_row(&o.metrics)[j].1).collect();
        metrics.set_item(*name, PyArray1::from_vec(py, v))?;
    }
    let cost: Vec<f64> = out.iter().map(|o| o.metrics.cost).collect();
    let diverged: Vec<bool> = out.iter().map(|o| o.diverged).collect();
    let t_div: Vec<f64> = out
        .iter()
        .map(|o| o.t_diverged.unwrap_or(f64::NAN))
        .collect();
    d.set_item("cost", PyArray1::from_vec(py, cost))?;
    d.set_item("diverged", PyArray1::from_vec(py, diverged))?;
    d.set_item("t_diverged", PyArray1::from_vec(py, t_div))?;
    d.set_item("metrics", metrics)?;
    if let Some(s) = stride {
        coarse(py, &d, &out, s)?;
    }
    Ok(d)
}

/// Costs of the paper FLC for each row of `params` (shape `(P, 9)`) on each model of
/// `models` (M of them): shape `(P, M)`, on `workers` threads. Bit-identical for any
/// thread count; column `j` equals `cost_batch(models[j], params)`.
#[pyfunction]
#[pyo3(signature = (models, params, workers=None))]
pub(super) fn cost_matrix<'py>(
    py: Python<'py>,
    models: Vec<PyRef<'py, PyModel>>,
    params: PyReadonlyArray2<'py, f64>,
    workers: Option<usize>,
) -> PyResult<Bound<'py, PyAny>> {
    let arr = params.as_array();
    if arr.ncols() != 9 {
        return Err(to_pyerr(CoreError::shape(
            "params",
            "shape (n, 9)",
            format!("({}, {})", arr.nrows(), arr.ncols()),
        )));
    }
    let rows: Vec<[f64; 9]> = arr
        .rows()
        .into_iter()
        .map(|r| std::array::from_fn(|j| r[j]))
        .collect();
    let gains = batch::paper_schedules(&rows).into_py_result()?;
    let ms = models_of(&models).into_py_result()?;
    let costs = run_interruptible(py, |cancel| {
        let refs: Vec<&Model> = ms.iter().map(|m| m.as_ref()).collect();
        batch::with_threads(workers, || batch_models::cost_matrix(&refs, &gains, cancel))?
    })?;
    let shape = [rows.len(), ms.len()];
    Ok(PyArray1::from_vec(py, costs).reshape(shape)?.into_any())
}

/// Costs `J` of the runs `pairs[k] = (m, s)`: the fuzzy system `systems[s]` (None: the fixed
/// gain) on `models[m]`, in order, on `workers` threads with the interpreter lock released.
/// Shape `(len(pairs),)`; bit-identical for any thread count, and each entry equals
/// `simulate` of its pair. Indices out of range raise `OutOfRangeError` naming the pair.
#[pyfunction]
#[pyo3(signature = (models, systems, pairs, workers=None))]
pub(super) fn cost_pairs<'py>(
    py: Python<'py>,
    models: Vec<PyRef<'py, PyModel>>,
    systems: Vec<Option<PyRef<'py, PyFuzzySystem>>>,
    pairs: Vec<(usize, usize)>,
    workers: Option<usize>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let ms = models_of(&models).into_py_result()?;
    let gains: Vec<_> = systems.into_iter().map(schedule_of).collect();
    let costs = run_interruptible(py, |cancel| {
        let refs: Vec<&Model> = ms.iter().map(|m| m.as_ref()).collect();
        batch::with_threads(workers, || {
            batch_models::cost_pairs(&refs, &gains, &pairs, cancel)
        })?
    })?;
    Ok(PyArray1::from_vec(py, costs))
}

/// Adds the many-model functions to the module `m`.
pub(super) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate_models, m)?)?;
    m.add_function(wrap_pyfunction!(cost_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(cost_pairs, m)?)?;
    Ok(())
}
