//! The LTI reference system of a validated [`Model`] at a frozen filter gain `k` and input
//! gain `ω`, in two forms (docs/ANALYSIS.md §1–§2):
//!
//! - **model form**: the plant `ẋ = A x + b(W{ω u} + f)` with its own input channel `W`
//!   (identity, static gain or lag) and nominal feedback `u = u_ad − kmᵀx`; the controller
//!   with its estimate replaced by the true uncertainty, `η = kmᵀx + W{ω u} + f` (what the
//!   predictor estimates when Γ → ∞), and `u_ad = −k D(s)(η − kg r)`;
//! - **standard form**: `ẋ = Am x + b(ω u + f)`, `η = ω u + f`, `u = u_ad`, the setting of
//!   the L1 stability theorem (`x = H(1 − C_ω) f`).
//!
//! Both are built as the loop *opened at the plant input* (`u_in → u_out`, loop transfer
//! `L = −C_o(sI − A_o)⁻¹B_o`) and closed by `u_in = u_out`, so the margins and the closed
//! loop come from one realisation. State order: `[x (n) | ua (lag only) | ξ (order of D)]`.

use std::ops::AddAssign;

use nalgebra::{DMatrix, DVector};

use crate::control::lti::Siso;
use crate::error::{check_positive, Result};
use crate::model::plant::InputChannel;
use crate::model::Model;

/// Which loop to build.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Form {
    /// The plant as the model has it (A, km, input channel).
    Model,
    /// `ẋ = Am x + b(ω u + θᵀx + σ)` with `θ = 0` (the theorem's setting).
    Standard,
}

/// The reference loop at one `(k, ω)`.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceLoop {
    /// Plant order (the first `n` states are `x`).
    pub n: usize,
    /// Open loop at the plant input: `ṡ = A_o s + B_o u_in`, `u_out = C_o s`.
    pub a_open: DMatrix<f64>,
    pub b_open: DVector<f64>,
    pub c_open: DMatrix<f64>,
    /// Closed loop `A_o + B_o C_o`.
    pub a_closed: DMatrix<f64>,
    /// Input matrix of the uncertainty `f` (the map `T_f: f → x`).
    pub b_f: DVector<f64>,
    /// Input matrix of the reference `r`.
    pub b_r: DVector<f64>,
    /// Output matrix of `x` (`n × N`).
    pub c_x: DMatrix<f64>,
}

/// `(A_D, B_D, C_D)` of the filter, read through its public derivative and output.
fn filter_matrices(d: &Siso) -> (DMatrix<f64>, DVector<f64>, DVector<f64>) {
    let m = d.order();
    let mut a = DMatrix::zeros(m, m);
    let mut c = DVector::zeros(m);
    let mut e = vec![0.0; m];
    let mut der = vec![0.0; m];
    for j in 0..m {
        e.iter_mut().for_each(|v| *v = 0.0);
        e[j] = 1.0;
        d.derivative(&e, 0.0, &mut der);
        for i in 0..m {
            a[(i, j)] = der[i];
        }
        c[j] = d.output(&e, 0.0);
    }
    e.iter_mut().for_each(|v| *v = 0.0);
    d.derivative(&e, 1.0, &mut der);
    (a, DVector::from_column_slice(&der), c)
}

impl ReferenceLoop {
    /// Builds the loop of `model` at filter gain `k > 0` and input gain `ω > 0`.
    pub fn new(model: &Model, k: f64, omega: f64, form: Form) -> Result<Self> {
        check_positive("k", k)?;
        check_positive("omega", omega)?;
        let pl = &model.plant;
        let n = pl.n;
        let (ad, bd, cd) = filter_matrices(&model.l1.filter);
        let m = ad.nrows();
        let kg = model.l1.kg;
        let b = DVector::from_column_slice(&pl.b[..n]);
        let km = DVector::from_column_slice(&pl.km[..n]);
        let (a_plant, channel) = match form {
            Form::Model => (DMatrix::from_fn(n, n, |i, j| pl.a[i][j]), pl.channel),
            Form::Standard => (
                DMatrix::from_fn(n, n, |i, j| model.l1.am[i][j]),
                InputChannel::Identity,
            ),
        };
        let lag = matches!(channel, InputChannel::Lag { .. });
        let ua = n;
        let xi = n + lag as usize;
        let dim = xi + m;
        // W{ω u_in} = wc·s + wd·u_in.
        let mut wc = DVector::zeros(dim);
        let wd = match channel {
            InputChannel::Identity => omega,
            InputChannel::Gain(g) => g * omega,
            InputChannel::Lag { .. } => {
                wc[ua] = 1.0;
                0.0
            }
        };
        let mut a_o = DMatrix::zeros(dim, dim);
        let mut b_o = DVector::zeros(dim);
        let mut c_o = DMatrix::zeros(1, dim);
        a_o.view_mut((0, 0), (n, n)).copy_from(&a_plant);
        a_o.view_mut((0, 0), (n, dim))
            .add_assign(&(&b * wc.transpose()));
        b_o.rows_mut(0, n).copy_from(&(&b * wd));
        if let InputChannel::Lag { omega_a } = channel {
            a_o[(ua, ua)] = -omega_a;
            b_o[ua] = omega_a * omega;
        }
        // η = kmᵀx + W{ω u_in} (standard form: the km term is absent, η = ω u_in).
        let mut eta_c = wc.clone();
        if form == Form::Model {
            eta_c.rows_mut(0, n).add_assign(&km);
        }
        a_o.view_mut((xi, xi), (m, m)).copy_from(&ad);
        a_o.view_mut((xi, 0), (m, dim))
            .add_assign(&(&bd * eta_c.transpose() * (-k)));
        b_o.rows_mut(xi, m).add_assign(&(&bd * (-k * wd)));
        c_o.view_mut((0, xi), (1, m)).copy_from(&cd.transpose());
        if form == Form::Model {
            c_o.view_mut((0, 0), (1, n)).copy_from(&(-km.transpose()));
        }
        let a_c = &a_o + &b_o * &c_o;
        let mut b_f = DVector::zeros(dim);
        b_f.rows_mut(0, n).copy_from(&b);
        b_f.rows_mut(xi, m).copy_from(&(&bd * (-k)));
        let mut b_r = DVector::zeros(dim);
        b_r.rows_mut(xi, m).copy_from(&(&bd * (k * kg)));
        let c_x = DMatrix::from_fn(n, dim, |i, j| if i == j { 1.0 } else { 0.0 });
        Ok(ReferenceLoop {
            n,
            a_open: a_o,
            b_open: b_o,
            c_open: c_o,
            a_closed: a_c,
            b_f,
            b_r,
            c_x,
        })
    }
}
