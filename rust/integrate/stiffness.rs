//! The stiffness estimate of docs/MODEL.md §6.3: the rate of the fast, lightly damped
//! adaptation mode, read from the current state.
//!
//! The multirate scheme sizes its controller sub-steps by it, and the guarded default path
//! (`run::guarded`) sizes RK4's step by it, so that both see the same figure.

use nalgebra::DMatrix;

use crate::control::design;
use crate::integrate::closed_loop::ClosedLoop;
use crate::model::plant::InputChannel;
use crate::num::dot;

/// The model constants of the estimate.
#[derive(Debug, Clone, Copy)]
pub struct Stiffness {
    /// `Γ · |bᵀPb|`.
    gamma_bpb: f64,
    /// A bound on the other fast rates: a bound on the rates of `Am` plus the lag rate.
    base_rate: f64,
}

/// How [`Stiffness`] bounds the rates of `Am`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AmRate {
    /// The row-sum norm: cheap, and what the multirate scheme's sub-step count reads.
    RowSum,
    /// The largest pole modulus: tight. The row-sum norm of a companion-form `Am` grows
    /// like the product of its poles (1e12 for eight poles near −30), which would ask RK4
    /// for steps many orders of magnitude finer than the loop needs.
    Spectral,
}

impl Stiffness {
    /// The constants of `cl`'s model, with `Am`'s rates bounded as `am`.
    pub fn new(cl: &ClosedLoop<'_>, am: AmRate) -> Self {
        let m = cl.model;
        let n = m.plant.n;
        let bpb = dot(&m.plant.b[..n], &m.l1.pb[..n]);
        let am_norm = match am {
            AmRate::RowSum => (0..n)
                .map(|i| m.l1.am[i][..n].iter().map(|v| v.abs()).sum::<f64>())
                .fold(0.0f64, f64::max),
            AmRate::Spectral => {
                let a = DMatrix::from_fn(n, n, |i, j| m.l1.am[i][j]);
                design::eigenvalues(&a)
                    .iter()
                    .map(|p| p.re.hypot(p.im))
                    .fold(0.0f64, f64::max)
            }
        };
        let lag = match m.plant.channel {
            InputChannel::Lag { omega_a } => omega_a,
            _ => 0.0,
        };
        Stiffness {
            gamma_bpb: m.l1.gamma * bpb.abs(),
            base_rate: am_norm + lag,
        }
    }

    /// `ω_f` (rad/s) at state `s` under the gain `cl.k`:
    /// `√(Γ |bᵀPb| (u_ad² + ‖x‖∞² + 1))` plus the other fast rates and the filter pole
    /// `k · ω̂_max`. Not finite when the state is not.
    #[inline]
    pub fn rate(&self, cl: &ClosedLoop<'_>, s: &[f64]) -> f64 {
        let n = cl.layout.n;
        let u_ad = cl.u_ad(s);
        let x_inf = s[..n].iter().fold(0.0f64, |a, v| a.max(v.abs()));
        // The filter pole k·ω̂ grows with the gain; count it too.
        let filter = cl.k * cl.model.l1.omega_set.upper();
        (self.gamma_bpb * (u_ad * u_ad + x_inf * x_inf + 1.0)).sqrt() + self.base_rate + filter
    }
}
