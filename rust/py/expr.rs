//! `_core.expr_eval`, `_core.expr_rate` and `_core.reference_eval`: the expression
//! compiler and the reference signals seen from Python (for checks, plots and tests;
//! simulations compile their expressions once, in `convert.rs`).

use numpy::{PyArray1, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;

use crate::error::CoreError;
use crate::expr::{Context, Expr};

use super::convert::{reference, section_of};
use super::errors::{to_pyerr, IntoPyResult};

fn context_of(name: &str) -> PyResult<Context> {
    match name {
        "plant" => Ok(Context::Plant),
        "drive" => Ok(Context::Drive),
        "reference" => Ok(Context::Reference),
        _ => Err(to_pyerr(CoreError::invalid(
            "context",
            format!("unknown context {name:?}, allowed: plant, drive, reference"),
        ))),
    }
}

fn compile(source: &str, context: &str, n: usize, field: &str) -> PyResult<Expr> {
    let e = Expr::parse(source, context_of(context)?).map_err(|e| to_pyerr(e.into_core(field)))?;
    e.check_order(n, field).into_py_result()?;
    Ok(e)
}

/// Compiles `source` for `context` ("plant", "drive", "reference") against a plant of
/// order `x.shape[1]` and evaluates it at each row: `x` (m, n), `z`, `t`, `u` (m,).
/// Errors (syntax, unknown names, x index beyond n) name `field` and the column.
#[pyfunction]
#[pyo3(signature = (source, context, x, z, t, u, field="expr"))]
#[allow(clippy::too_many_arguments)]
pub fn expr_eval<'py>(
    py: Python<'py>,
    source: &str,
    context: &str,
    x: PyReadonlyArray2<'py, f64>,
    z: PyReadonlyArray1<'py, f64>,
    t: PyReadonlyArray1<'py, f64>,
    u: PyReadonlyArray1<'py, f64>,
    field: &str,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let x = x.as_array();
    let (z, t, u) = (z.as_array(), t.as_array(), u.as_array());
    let m = x.nrows();
    if z.len() != m || t.len() != m || u.len() != m {
        return Err(to_pyerr(CoreError::shape(
            "expr_eval",
            format!("z, t, u of length {m} (the rows of x)"),
            format!("{}, {}, {}", z.len(), t.len(), u.len()),
        )));
    }
    let e = compile(source, context, x.ncols(), field)?;
    let mut row = vec![0.0; x.ncols()];
    let out: Vec<f64> = (0..m)
        .map(|i| {
            for (j, v) in row.iter_mut().enumerate() {
                *v = x[(i, j)];
            }
            e.eval(&row, z[i], t[i], u[i])
        })
        .collect();
    Ok(PyArray1::from_vec(py, out))
}

/// The exact derivative `d/dt` of a reference expression, as text in the same syntax.
#[pyfunction]
#[pyo3(signature = (source, field="reference.expr"))]
pub fn expr_rate(source: &str, field: &str) -> PyResult<String> {
    let e = compile(source, "reference", 0, field)?;
    let d = e
        .derivative_t()
        .map_err(|err| to_pyerr(err.into_core(field)))?;
    Ok(d.source().to_string())
}

type RatePair<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// `(r(t), ṙ(t))` of the reference described by `spec` (the layout of
/// `Reference.to_core()`), at every time of `t`.
#[pyfunction]
pub fn reference_eval<'py>(
    py: Python<'py>,
    spec: Bound<'py, PyAny>,
    t: PyReadonlyArray1<'py, f64>,
) -> PyResult<RatePair<'py>> {
    let section = section_of(&spec, "reference".into()).into_py_result()?;
    let r = reference(&section).into_py_result()?;
    r.validate().into_py_result()?;
    let (vals, rates): (Vec<f64>, Vec<f64>) = t.as_array().iter().map(|&ti| r.eval(ti)).unzip();
    Ok((PyArray1::from_vec(py, vals), PyArray1::from_vec(py, rates)))
}
