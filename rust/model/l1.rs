//! The L1 adaptive controller of docs/MODEL.md §2: state predictor, projection-based adaptive laws
//! and the control-law filter `u_ad(s) = −k D(s)(η̂(s) − kg r(s))`.

use crate::control::lti::Siso;
use crate::control::projection::ProjectionSet;
use crate::num::MAX_N;

/// The designed controller: everything the right-hand side needs, precomputed.
#[derive(Debug, Clone, PartialEq)]
pub struct L1Controller {
    /// Desired closed loop `Am = A − b kmᵀ`, row-major.
    pub am: [[f64; MAX_N]; MAX_N],
    /// `P b`, where `P` solves `Amᵀ P + P Am = −Q`.
    pub pb: [f64; MAX_N],
    /// Feedforward gain `kg = −1/(c Am⁻¹ b)`.
    pub kg: f64,
    /// Adaptation gain Γ.
    pub gamma: f64,
    /// Sets of ω̂, θ̂ and σ̂.
    pub omega_set: ProjectionSet,
    pub theta_set: ProjectionSet,
    pub sigma_set: ProjectionSet,
    /// The strictly proper filter `D(s)`.
    pub filter: Siso,
}

/// The adaptive-law right-hand sides `(ω̂̇, θ̂̇, σ̂̇)` for the current estimates.
///
/// `xt_pb` is `x̃ᵀ P b` with `x̃ = x̂ − x`; `x_inf` is `‖x‖∞`.
#[inline]
pub fn adaptive_laws(
    ctrl: &L1Controller,
    estimates: [f64; 3],
    xt_pb: f64,
    u_ad: f64,
    x_inf: f64,
) -> [f64; 3] {
    let [w, th, sg] = estimates;
    let g = ctrl.gamma;
    [
        g * ctrl.omega_set.project(w, -xt_pb * u_ad),
        g * ctrl.theta_set.project(th, -xt_pb * x_inf),
        g * ctrl.sigma_set.project(sg, -xt_pb),
    ]
}
