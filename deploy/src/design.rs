//! `Design`: everything the controller needs, as plain constants (computed offline in
//! `f64` by the simulator and rounded once to the controller's float type).

use crate::filter::FilterDesign;
use crate::flc::Schedule;
use crate::real::Real;

/// The discrete L1 design for a plant of order `N` (1 to 8).
///
/// With `Am = A − b kmᵀ`, `E = e^{Am Ts}`, `Φ = ∫₀^Ts e^{Am τ} dτ`, `B̄ = [b, b⊥]` (`b⊥` an
/// orthonormal completion of `b` to a basis, orthogonal to it):
/// `G = −B̄⁻¹ Φ⁻¹ E` and `H = Φ B̄`. Matrices are row-major, `m[i][j]` row `i`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Design<F, const N: usize> {
    /// Sample time `Ts` (s).
    pub ts: F,
    /// Samples per gain update (`gain_period / Ts`, at least 1); the first update is at
    /// sample 0.
    pub gain_every: u32,
    /// `E = e^{Am Ts}`.
    pub e: [[F; N]; N],
    /// `H = Φ B̄`.
    pub h: [[F; N]; N],
    /// `G = −B̄⁻¹ Φ⁻¹ E`: `[σ̂_m; σ̂_um] = G x̃`.
    pub g: [[F; N]; N],
    /// Nominal state feedback `km`: `u = u_ad − kmᵀ x`.
    pub km: [F; N],
    /// Output row `c`: `y = c x`.
    pub c: [F; N],
    /// Feedforward gain `kg`.
    pub kg: F,
    /// `c Am`, for the estimated error rate `ė = ṙ − (c Am x + c B̄ [u_ad + σ̂_m; σ̂_um])`.
    pub c_am: [F; N],
    /// `c B̄`.
    pub c_bbar: [F; N],
    /// The filter `D(s)`.
    pub filter: FilterDesign<F>,
    /// The gain schedule.
    pub schedule: Schedule<F>,
}

impl<F: Real, const N: usize> Design<F, N> {
    /// The plant order.
    pub const ORDER: usize = N;
}
