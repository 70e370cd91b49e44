//! The analysis of one `(k, ω)` point and of whole grids of them, in parallel.
//!
//! Each point is independent and deterministic, so the grid result does not depend on the
//! number of threads.

use rayon::prelude::*;

use super::l1_norm::{l1_norm, L1Bracket};
use super::margins::{margins, Margins};
use super::reference_loop::{Form, ReferenceLoop};
use crate::control::design;
use crate::error::{check_positive, CoreError, Result};
use crate::model::Model;

/// What to analyse.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    pub form: Form,
    /// Lipschitz bound `L` of the uncertainty (the paper's `θ‖x‖∞` regressor: `θ_b`).
    pub lipschitz: f64,
    /// Target relative width of the L1 bracket.
    pub rtol: f64,
}

/// The result at one `(k, ω)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    pub k: f64,
    pub omega: f64,
    /// Whether the reference loop is Hurwitz.
    pub hurwitz: bool,
    /// Largest real part of its eigenvalues (1/s).
    pub abscissa: f64,
    /// `‖T_f‖_L1` bracket (`None` when the loop is not Hurwitz: the norm is infinite).
    pub l1: Option<L1Bracket>,
    /// `λ = L ‖T_f‖_L1` (best estimate; ∞ if not Hurwitz).
    pub lambda: f64,
    /// `L × upper bound`: the certificate uses this.
    pub lambda_upper: f64,
    /// Hurwitz and `lambda_upper < 1`.
    pub certified: bool,
    pub margins: Margins,
}

/// Analyses the reference loop of `model` at `(k, ω)`.
pub fn analyse_point(model: &Model, k: f64, omega: f64, s: &Settings) -> Result<Point> {
    let lp = ReferenceLoop::new(model, k, omega, s.form)?;
    let abscissa = design::eigenvalues(&lp.a_closed)
        .iter()
        .map(|l| l.re)
        .fold(f64::NEG_INFINITY, f64::max);
    let hurwitz = abscissa < 0.0;
    let l1 = if hurwitz {
        let d = vec![0.0; lp.n];
        Some(l1_norm(&lp.a_closed, &lp.b_f, &lp.c_x, &d, s.rtol)?)
    } else {
        None
    };
    let (lambda, lambda_upper) = match &l1 {
        Some(b) => (s.lipschitz * b.value, s.lipschitz * b.upper),
        None => (f64::INFINITY, f64::INFINITY),
    };
    let margins = margins(&lp.a_open, &lp.b_open, &lp.c_open, &lp.a_closed, hurwitz);
    Ok(Point {
        k,
        omega,
        hurwitz,
        abscissa,
        l1,
        lambda,
        lambda_upper,
        certified: hurwitz && lambda_upper < 1.0,
        margins,
    })
}

/// Checks a list of gains or input gains: non-empty, finite, positive.
pub fn check_axis(field: &str, v: &[f64]) -> Result<()> {
    if v.is_empty() {
        return Err(CoreError::shape(field, "at least one value", "none"));
    }
    for (i, &x) in v.iter().enumerate() {
        check_positive(&format!("{field}[{i}]"), x)?;
    }
    Ok(())
}

/// Analyses every `(k, ω)` of `ks × omegas`, row-major (`k` outer), on the current rayon pool.
pub fn analyse_grid(model: &Model, ks: &[f64], omegas: &[f64], s: &Settings) -> Result<Vec<Point>> {
    check_axis("k", ks)?;
    check_axis("omega", omegas)?;
    check_positive("lipschitz", s.lipschitz)?;
    check_positive("rtol", s.rtol)?;
    let pairs: Vec<(f64, f64)> = ks
        .iter()
        .flat_map(|&k| omegas.iter().map(move |&w| (k, w)))
        .collect();
    pairs
        .par_iter()
        .map(|&(k, w)| analyse_point(model, k, w, s))
        .collect()
}
