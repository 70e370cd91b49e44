//! Python bindings of the design analysis (`crate::analysis`): owned values are extracted
//! first, then the core runs with the interpreter lock released.

use std::sync::Arc;

use nalgebra::{DMatrix, DVector};
use numpy::{PyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::errors::IntoPyResult;
use super::model::PyModel;
use crate::analysis::{self, Form, ReferenceLoop, Settings};
use crate::error::CoreError;

fn form_of(form: &str) -> PyResult<Form> {
    match form {
        "model" => Ok(Form::Model),
        "standard" => Ok(Form::Standard),
        other => Err(CoreError::invalid(
            "form",
            format!("{other:?} is not one of 'model', 'standard'"),
        ))
        .into_py_result(),
    }
}

fn matrix(a: &PyReadonlyArray2<'_, f64>) -> DMatrix<f64> {
    let v = a.as_array();
    DMatrix::from_fn(v.nrows(), v.ncols(), |i, j| v[(i, j)])
}

/// `(value, lower, upper, info)` of the L1 norm of `(A, B, C, D)`; `B` one input column,
/// `C` `(p, n)`, `D` `p` entries. Raises `DesignError` for an unstable `A`.
#[pyfunction]
#[pyo3(signature = (a, b, c, d, rtol=analysis::DEFAULT_RTOL))]
pub fn l1_norm<'py>(
    py: Python<'py>,
    a: PyReadonlyArray2<'py, f64>,
    b: Vec<f64>,
    c: PyReadonlyArray2<'py, f64>,
    d: Vec<f64>,
    rtol: f64,
) -> PyResult<(f64, f64, f64, Bound<'py, PyDict>)> {
    let (a, c) = (matrix(&a), matrix(&c));
    let b = DVector::from_vec(b);
    crate::error::check_positive("rtol", rtol).into_py_result()?;
    let br = py
        .detach(|| analysis::l1_norm(&a, &b, &c, &d, rtol))
        .into_py_result()?;
    let info = PyDict::new(py);
    info.set_item("output_lower", br.output_lower.clone())?;
    info.set_item("output_upper", br.output_upper.clone())?;
    info.set_item("horizon", br.horizon)?;
    info.set_item("intervals", br.intervals)?;
    info.set_item("sign_changes", br.sign_changes)?;
    Ok((br.value, br.lower, br.upper, info))
}

/// Margins of the open loop `(A_o, B_o, C_o)`, `L = −C_o(sI − A_o)⁻¹B_o`, closed by unit
/// negative feedback: dict of `tdm`, `tdm_crossover`, `phase_margin`, `crossover`,
/// `gain_margin_upper`, `gain_margin_lower`, `phase_crossover`, `stable`.
#[pyfunction]
pub fn loop_margins<'py>(
    py: Python<'py>,
    a: PyReadonlyArray2<'py, f64>,
    b: Vec<f64>,
    c: Vec<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let a = matrix(&a);
    let n = a.nrows();
    if a.ncols() != n || b.len() != n || c.len() != n {
        return Err(CoreError::shape(
            "A, B, C",
            format!("A {n}x{n}, B and C {n} entries"),
            format!("A {}x{}, B {}, C {}", n, a.ncols(), b.len(), c.len()),
        ))
        .into_py_result();
    }
    for (f, v) in [
        ("A", a.as_slice()),
        ("B", b.as_slice()),
        ("C", c.as_slice()),
    ] {
        crate::error::check_all_finite(f, v).into_py_result()?;
    }
    let (b, c) = (DVector::from_vec(b), DMatrix::from_row_slice(1, n, &c));
    let m = py.detach(|| {
        let closed = &a + &b * &c;
        let stable = crate::control::design::eigenvalues(&closed)
            .iter()
            .all(|l| l.re < 0.0);
        (analysis::margins(&a, &b, &c, &closed, stable), stable)
    });
    let d = margins_dict(py, &m.0)?;
    d.set_item("stable", m.1)?;
    Ok(d)
}

fn margins_dict<'py>(py: Python<'py>, m: &analysis::Margins) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in [
        ("tdm", m.tdm),
        ("tdm_crossover", m.tdm_crossover),
        ("phase_margin", m.phase_margin),
        ("crossover", m.crossover),
        ("gain_margin_upper", m.gain_margin_upper),
        ("gain_margin_lower", m.gain_margin_lower),
        ("phase_crossover", m.phase_crossover),
    ] {
        d.set_item(k, v)?;
    }
    Ok(d)
}

/// The reference loop of `model` at `(k, omega)` as dense matrices (rows of lists).
#[pyfunction]
#[pyo3(signature = (model, k, omega=1.0, form="model"))]
pub fn reference_loop<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyModel>,
    k: f64,
    omega: f64,
    form: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let lp = ReferenceLoop::new(&model.inner, k, omega, form_of(form)?).into_py_result()?;
    let rows = |m: &DMatrix<f64>| -> Vec<Vec<f64>> {
        (0..m.nrows())
            .map(|i| m.row(i).iter().copied().collect())
            .collect()
    };
    let d = PyDict::new(py);
    d.set_item("a_open", rows(&lp.a_open))?;
    d.set_item("b_open", lp.b_open.as_slice().to_vec())?;
    d.set_item("c_open", lp.c_open.as_slice().to_vec())?;
    d.set_item("a_closed", rows(&lp.a_closed))?;
    d.set_item("b_f", lp.b_f.as_slice().to_vec())?;
    d.set_item("b_r", lp.b_r.as_slice().to_vec())?;
    d.set_item("c_x", rows(&lp.c_x))?;
    Ok(d)
}

/// The analysis over the grid `ks × omegas` (k outer): a dict of flat arrays of length
/// `len(ks) * len(omegas)`.
#[pyfunction]
#[pyo3(signature = (model, ks, omegas, lipschitz, form="model", rtol=analysis::DEFAULT_RTOL, workers=None))]
#[allow(clippy::too_many_arguments)]
pub fn analysis_grid<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyModel>,
    ks: Vec<f64>,
    omegas: Vec<f64>,
    lipschitz: f64,
    form: &str,
    rtol: f64,
    workers: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let m = Arc::clone(&model.inner);
    let s = Settings {
        form: form_of(form)?,
        lipschitz,
        rtol,
    };
    let pts = py
        .detach(|| {
            crate::run::batch::with_threads(workers, || {
                analysis::analyse_grid(&m, &ks, &omegas, &s)
            })
        })
        .into_py_result()?
        .into_py_result()?;
    let col = |f: &dyn Fn(&analysis::Point) -> f64| -> Vec<f64> { pts.iter().map(f).collect() };
    let d = PyDict::new(py);
    let nan = f64::NAN;
    let fields: [(&str, Vec<f64>); 15] = [
        ("hurwitz", col(&|p| p.hurwitz as u8 as f64)),
        ("abscissa", col(&|p| p.abscissa)),
        (
            "l1",
            col(&|p| p.l1.as_ref().map_or(f64::INFINITY, |b| b.value)),
        ),
        (
            "l1_lower",
            col(&|p| p.l1.as_ref().map_or(f64::INFINITY, |b| b.lower)),
        ),
        (
            "l1_upper",
            col(&|p| p.l1.as_ref().map_or(f64::INFINITY, |b| b.upper)),
        ),
        ("lambda", col(&|p| p.lambda)),
        ("lambda_upper", col(&|p| p.lambda_upper)),
        ("certified", col(&|p| p.certified as u8 as f64)),
        ("tdm", col(&|p| p.margins.tdm)),
        ("tdm_crossover", col(&|p| p.margins.tdm_crossover)),
        ("phase_margin", col(&|p| p.margins.phase_margin)),
        ("crossover", col(&|p| p.margins.crossover)),
        ("gain_margin_upper", col(&|p| p.margins.gain_margin_upper)),
        ("gain_margin_lower", col(&|p| p.margins.gain_margin_lower)),
        (
            "sign_changes",
            col(&|p| p.l1.as_ref().map_or(nan, |b| b.sign_changes as f64)),
        ),
    ];
    for (k, v) in fields {
        d.set_item(k, PyArray1::from_vec(py, v))?;
    }
    Ok(d)
}

/// Local slopes `‖∇ₓ f‖₁` of the plant nonlinearity at trajectory samples
/// (`t` (ns,), `x` (ns, n), `u` (ns,)).
#[pyfunction]
pub fn lipschitz_slopes<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyModel>,
    t: Vec<f64>,
    x: PyReadonlyArray2<'py, f64>,
    u: Vec<f64>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let xv = x.as_array();
    let flat: Vec<f64> = xv.iter().copied().collect();
    let m = Arc::clone(&model.inner);
    let s = py
        .detach(|| analysis::lipschitz::local_slopes(&m, &t, &flat, &u))
        .into_py_result()?;
    Ok(PyArray1::from_vec(py, s))
}

/// Registers the analysis functions on the extension module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(l1_norm, m)?)?;
    m.add_function(wrap_pyfunction!(loop_margins, m)?)?;
    m.add_function(wrap_pyfunction!(reference_loop, m)?)?;
    m.add_function(wrap_pyfunction!(analysis_grid, m)?)?;
    m.add_function(wrap_pyfunction!(lipschitz_slopes, m)?)?;
    Ok(())
}
