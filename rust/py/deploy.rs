//! Bindings of the deployed controller: `DiscreteController` (the crate's own step, one
//! sample per call), the sampled-data simulation and the frozen-gain stability check.

use std::sync::Arc;

use numpy::PyArray2;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::errors::IntoPyResult;
use super::fuzzy::{schedule_of, PyFuzzySystem};
use super::interrupt::run_interruptible;
use super::model::PyModel;
use super::outcome::outcome_dict;
use crate::error::CoreError;
use crate::run::discrete_check;
use crate::run::discrete_controller::{controller, DynController, Precision};
use crate::run::discrete_design::DiscreteDesign;
use crate::run::sampled::{simulate_discrete as core_simulate_discrete, DiscreteRun};

/// One deployed controller (state and design), stepped from Python.
#[pyclass(name = "DiscreteController", module = "fuzzy_l1._core")]
pub(super) struct PyDiscreteController {
    design: DiscreteDesign,
    precision: Precision,
    ctl: Box<dyn DynController>,
}

fn matrix<'py>(py: Python<'py>, v: &[f64], n: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let rows: Vec<Vec<f64>> = v.chunks(n).map(<[f64]>::to_vec).collect();
    Ok(PyArray2::from_vec2(py, &rows)?)
}

#[pymethods]
impl PyDiscreteController {
    /// The controller of `model` under the fixed gain or `system` at sample time `ts`
    /// (s) in `dtype` (`"f32"` or `"f64"`); raises typed errors naming the field.
    #[new]
    #[pyo3(signature = (model, system, ts, dtype))]
    fn new(
        model: PyRef<'_, PyModel>,
        system: Option<PyRef<'_, PyFuzzySystem>>,
        ts: f64,
        dtype: &str,
    ) -> PyResult<Self> {
        let precision = Precision::from_name(dtype).into_py_result()?;
        let gain = schedule_of(system);
        let design = DiscreteDesign::new(&model.inner, &gain, ts).into_py_result()?;
        let ctl = controller(&design, precision);
        Ok(PyDiscreteController {
            design,
            precision,
            ctl,
        })
    }

    /// One sample: `u` for the measured `x` (n entries), `r` and `r_dot`.
    fn step(&mut self, x: Vec<f64>, r: f64, r_dot: f64) -> PyResult<f64> {
        if x.len() != self.design.n {
            return Err(CoreError::shape(
                "x",
                format!("{} entries", self.design.n),
                x.len().to_string(),
            ))
            .into_py_result();
        }
        Ok(self.ctl.step(&x, r, r_dot))
    }

    /// Back to rest.
    fn reset(&mut self) {
        self.ctl.reset();
    }

    /// `"f32"` or `"f64"`.
    #[getter]
    fn dtype(&self) -> &'static str {
        match self.precision {
            Precision::F32 => "f32",
            Precision::F64 => "f64",
        }
    }

    /// The state after the last step: `k`, `sigma` (n), `xi` (filter order), `u_ad`,
    /// `x_hat` (n), `steps`, `no_rule`.
    fn telemetry<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let t = self.ctl.telemetry();
        let d = PyDict::new(py);
        d.set_item("k", t.k)?;
        d.set_item("sigma", t.sigma)?;
        d.set_item("xi", t.xi)?;
        d.set_item("u_ad", t.u_ad)?;
        d.set_item("x_hat", t.x_hat)?;
        d.set_item("steps", t.steps)?;
        d.set_item("no_rule", t.no_rule)?;
        Ok(d)
    }

    /// The design in `f64`: matrices as `(n, n)` arrays (`am, e, phi, bbar, h, g`),
    /// vectors as lists, the filter and the schedule (with the fuzzy tables, or `None`).
    fn design<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = &self.design;
        let n = d.n;
        let out = PyDict::new(py);
        out.set_item("n", n)?;
        out.set_item("ts", d.ts)?;
        out.set_item("gain_every", d.gain_every)?;
        for (k, v) in [
            ("am", &d.am),
            ("e", &d.e),
            ("phi", &d.phi),
            ("bbar", &d.bbar),
            ("h", &d.h),
            ("g", &d.g),
        ] {
            out.set_item(k, matrix(py, v, n)?)?;
        }
        for (k, v) in [
            ("km", &d.km),
            ("c", &d.c),
            ("c_am", &d.c_am),
            ("c_bbar", &d.c_bbar),
        ] {
            out.set_item(k, v.clone())?;
        }
        out.set_item("kg", d.kg)?;
        let f = &d.filter;
        let filter = PyDict::new(py);
        filter.set_item("order", f.order)?;
        filter.set_item("den", f.den[..f.order].to_vec())?;
        filter.set_item("num", f.num[..f.order].to_vec())?;
        out.set_item("filter", filter)?;
        out.set_item("schedule", schedule_dict(py, &d.schedule)?)?;
        Ok(out)
    }

    /// The filter's discrete update at gain `k`: `(A, B, C)` as lists.
    fn filter_step(&self, k: f64) -> (Vec<Vec<f64>>, Vec<f64>, Vec<f64>) {
        let m = self.design.filter.order;
        let s = self.design.filter.step_at(k, self.design.ts);
        (
            (0..m).map(|i| s.a[i][..m].to_vec()).collect(),
            s.b[..m].to_vec(),
            s.c[..m].to_vec(),
        )
    }
}

fn pwl_list(p: &fuzzy_l1_deploy::Pwl<f64>) -> (&'static str, Vec<f64>) {
    match *p {
        fuzzy_l1_deploy::Pwl::Triangle { l, c, h } => ("triangle", vec![l, c, h]),
        fuzzy_l1_deploy::Pwl::Trapezoid { a, b, c, d } => ("trapezoid", vec![a, b, c, d]),
    }
}

fn schedule_dict<'py>(
    py: Python<'py>,
    s: &fuzzy_l1_deploy::Schedule<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("k_fixed", s.k_fixed)?;
    d.set_item("kp", s.kp)?;
    d.set_item("kd", s.kd)?;
    d.set_item("ke", s.ke)?;
    let Some(t) = &s.flc else {
        d.set_item("flc", py.None())?;
        return Ok(d);
    };
    let f = PyDict::new(py);
    let inputs: Vec<Vec<(&str, Vec<f64>)>> = (0..2)
        .map(|i| {
            t.in_terms[i][..t.n_in_terms[i]]
                .iter()
                .map(pwl_list)
                .collect()
        })
        .collect();
    f.set_item("in_universe", t.in_universe.to_vec())?;
    f.set_item("in_terms", inputs)?;
    f.set_item("out_universe", t.out_universe.to_vec())?;
    let outs: Vec<(&str, Vec<f64>)> = t.out_terms[..t.n_out_terms].iter().map(pwl_list).collect();
    f.set_item("out_terms", outs)?;
    // Small integers as Python ints (a list of u8 would become `bytes`).
    let ante: Vec<[u32; 2]> = t.antecedents[..t.n_rules]
        .iter()
        .map(|a| a.map(u32::from))
        .collect();
    let cons: Vec<u32> = t.consequents[..t.n_rules]
        .iter()
        .map(|&c| c as u32)
        .collect();
    f.set_item("antecedents", ante)?;
    f.set_item("consequents", cons)?;
    f.set_item("weights", t.weights[..t.n_rules].to_vec())?;
    f.set_item("no_term", fuzzy_l1_deploy::NO_TERM as u32)?;
    f.set_item("and", format!("{:?}", t.and).to_lowercase())?;
    f.set_item("implication", format!("{:?}", t.clip).to_lowercase())?;
    let agg = match t.combine {
        fuzzy_l1_deploy::Combine::Max => "max",
        fuzzy_l1_deploy::Combine::BoundedSum => "bounded_sum",
        fuzzy_l1_deploy::Combine::Sum => "sum",
    };
    f.set_item("aggregation", agg)?;
    d.set_item("flc", f)?;
    Ok(d)
}

/// The sampled-data run of `model` with the deployed controller; the dict of `simulate`.
#[pyfunction]
#[pyo3(signature = (model, system, ts, dtype="f64", delay_samples=0, record=true))]
fn simulate_discrete<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyModel>,
    system: Option<PyRef<'py, PyFuzzySystem>>,
    ts: f64,
    dtype: &str,
    delay_samples: u32,
    record: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let run = DiscreteRun {
        ts,
        precision: Precision::from_name(dtype).into_py_result()?,
        delay_samples,
    };
    let m = Arc::clone(&model.inner);
    let gain = schedule_of(system);
    let out = run_interruptible(py, |cancel| {
        core_simulate_discrete(&m, &gain, &run, record, Some(cancel))
    })?;
    outcome_dict(py, out)
}

/// Spectral radius of the frozen-`k` loop at `ts` for each gain of `ks`.
#[pyfunction]
#[pyo3(signature = (model, ts, ks, delay_samples=0))]
fn discrete_radius(
    py: Python<'_>,
    model: PyRef<'_, PyModel>,
    ts: f64,
    ks: Vec<f64>,
    delay_samples: u32,
) -> PyResult<Vec<f64>> {
    let m = Arc::clone(&model.inner);
    py.detach(|| {
        ks.iter()
            .map(|&k| discrete_check::spectral_radius(&m, ts, k, delay_samples))
            .collect::<Result<Vec<f64>, CoreError>>()
    })
    .into_py_result()
}

/// The frozen-`k` loop's one-sample matrix (for oracles and plots).
#[pyfunction]
#[pyo3(signature = (model, ts, k, delay_samples=0))]
fn discrete_loop_matrix<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyModel>,
    ts: f64,
    k: f64,
    delay_samples: u32,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let a = discrete_check::loop_matrix(&model.inner, ts, k, delay_samples).into_py_result()?;
    let rows: Vec<Vec<f64>> = (0..a.nrows())
        .map(|i| a.row(i).iter().copied().collect())
        .collect();
    Ok(PyArray2::from_vec2(py, &rows)?)
}

/// The largest `Ts` in `[lo, hi]` below which the frozen loop is stable for every `k`.
#[pyfunction]
#[pyo3(signature = (model, ks, delay_samples, lo, hi, scan=120))]
fn largest_stable_ts(
    py: Python<'_>,
    model: PyRef<'_, PyModel>,
    ks: Vec<f64>,
    delay_samples: u32,
    lo: f64,
    hi: f64,
    scan: usize,
) -> PyResult<Option<f64>> {
    let m = Arc::clone(&model.inner);
    run_interruptible(py, |_| {
        discrete_check::largest_stable_ts(&m, &ks, delay_samples, [lo, hi], scan)
    })
}

pub(super) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyDiscreteController>()?;
    m.add_function(wrap_pyfunction!(simulate_discrete, m)?)?;
    m.add_function(wrap_pyfunction!(discrete_radius, m)?)?;
    m.add_function(wrap_pyfunction!(discrete_loop_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(largest_stable_ts, m)?)?;
    Ok(())
}
