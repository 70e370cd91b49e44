//! A run's outcome (`SimOutcome`) as the dict the simulation functions return.

use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::run::simulate::SimOutcome;

/// A run's outcome as the dict `simulate` returns.
pub(super) fn outcome_dict(py: Python<'_>, out: SimOutcome) -> PyResult<Bound<'_, PyDict>> {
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
