//! Van Loan's block-exponential integrals: for a step `τ`,
//! `exp([[A, I], [0, 0]] τ) = [[e^{Aτ}, ∫₀^τ e^{As} ds], [0, I]]`,
//! so one exponential of twice the size gives the propagator and its exact integral
//! (C. Van Loan, "Computing integrals involving the matrix exponential", IEEE TAC 1978).

use nalgebra::DMatrix;

use super::expm::expm;
use crate::error::Result;

/// The propagator `Φ = e^{Aτ}` and its integral `Ψ = ∫₀^τ e^{As} ds`, both `n × n`.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    pub phi: DMatrix<f64>,
    pub psi: DMatrix<f64>,
}

/// `Φ(τ)` and `Ψ(τ)` of `A` (`n × n`) for the step `tau` (s).
pub fn step(a: &DMatrix<f64>, tau: f64) -> Result<Step> {
    let n = a.nrows();
    let mut m = DMatrix::<f64>::zeros(2 * n, 2 * n);
    m.view_mut((0, 0), (n, n)).copy_from(&(a * tau));
    for i in 0..n {
        m[(i, n + i)] = tau;
    }
    let e = expm("analysis.A", &m)?;
    Ok(Step {
        phi: e.view((0, 0), (n, n)).into_owned(),
        psi: e.view((0, n), (n, n)).into_owned(),
    })
}
