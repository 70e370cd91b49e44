//! `fuzzy_l1._core.Model`: a validated, designed model, shared (behind an `Arc`) by the
//! simulation and cost functions of `mod.rs` and the paper cases of `paper.rs`.

use std::sync::Arc;

use pyo3::prelude::*;

use crate::control::design;
use crate::model::{IntegratorSpec, Model};

use super::convert;
use super::errors::IntoPyResult;

/// A validated, designed model (immutable).
#[pyclass(name = "Model", module = "fuzzy_l1._core", frozen)]
pub(super) struct PyModel {
    pub(super) inner: Arc<Model>,
}

fn rows(v: &[f64], n: usize) -> Vec<Vec<f64>> {
    v.chunks(n).map(<[f64]>::to_vec).collect()
}

#[pymethods]
impl PyModel {
    /// Builds the model from the dict of `Scenario.to_core()`; raises typed errors.
    #[new]
    fn new(spec: Bound<'_, PyAny>) -> PyResult<Self> {
        let spec = convert::model_spec(&spec).into_py_result()?;
        let model = Model::new(&spec).into_py_result()?;
        Ok(PyModel {
            inner: Arc::new(model),
        })
    }

    /// Plant order n.
    #[getter]
    fn n(&self) -> usize {
        self.inner.plant.n
    }

    /// Nominal feedback km, shape (n,).
    #[getter]
    fn km(&self) -> Vec<f64> {
        self.inner.plant.km[..self.inner.plant.n].to_vec()
    }

    /// Desired closed loop Am = A − b kmᵀ, n × n.
    #[getter]
    fn am(&self) -> Vec<Vec<f64>> {
        let n = self.inner.plant.n;
        (0..n).map(|i| self.inner.l1.am[i][..n].to_vec()).collect()
    }

    /// Lyapunov matrix P, n × n.
    #[getter]
    fn p(&self) -> Vec<Vec<f64>> {
        rows(&self.inner.p, self.inner.plant.n)
    }

    /// Feedforward gain kg = −1/(c Am⁻¹ b).
    #[getter]
    fn kg(&self) -> f64 {
        self.inner.l1.kg
    }

    /// Eigenvalues of Am as (re, im) pairs.
    #[getter]
    fn poles(&self) -> Vec<(f64, f64)> {
        let n = self.inner.plant.n;
        let am = nalgebra::DMatrix::from_fn(n, n, |i, j| self.inner.l1.am[i][j]);
        design::eigenvalues(&am)
            .into_iter()
            .map(|p| (p.re, p.im))
            .collect()
    }

    /// Samples over the horizon, t = 0 included.
    #[getter]
    fn n_samples(&self) -> usize {
        self.inner.n_samples()
    }

    /// The integrator the runs use, "rk4" or "multirate": RK4 also when the multirate
    /// scheme was asked for on a shape it is not shown accurate on (see integrator_note).
    #[getter]
    fn integrator(&self) -> &'static str {
        match self.inner.integrator {
            IntegratorSpec::Rk4 => "rk4",
            IntegratorSpec::Multirate(_) => "multirate",
        }
    }

    /// Why the runs use RK4 although the multirate scheme was asked for; None otherwise.
    #[getter]
    fn integrator_note(&self) -> Option<String> {
        self.inner.integrator_note.clone()
    }

    /// Ticks of the time grid over the horizon (RK4: steps of dt).
    #[getter]
    fn n_ticks(&self) -> u64 {
        self.inner.timing.n_ticks
    }
}
