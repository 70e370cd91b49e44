//! The uncertain plant of docs/MODEL.md §1 in its general form,
//! `ẋ = A x + b (W{u} + f(x, z, t))`, `y = c x`, `u = u_ad − kmᵀ x`.

use super::nonlinearity::{Drive, Nonlinearity};
use crate::control::lti::Siso;
use crate::num::{dot, MAX_N};

/// The unknown input channel `W{·}`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InputChannel {
    /// `W{u} = u`.
    Identity,
    /// First-order lag `ωa/(s + ωa)` with unit DC gain; `ωa` in rad/s. One extra state.
    Lag { omega_a: f64 },
    /// A static gain `W{u} = g u`.
    Gain(f64),
}

impl InputChannel {
    /// Number of states the channel adds.
    pub fn order(&self) -> usize {
        match self {
            InputChannel::Lag { .. } => 1,
            _ => 0,
        }
    }
}

/// Optional unmodeled dynamics `z(s) = N(s)/D(s) v(s)` driven by `v(x, t)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Unmodeled {
    pub block: Siso,
    pub drive: Drive,
}

/// A validated plant with its designed nominal feedback `km`.
///
/// Matrices live in fixed arrays (row-major `a[i][j]`) with the order `n` alongside, so the
/// right-hand side needs no heap access.
#[derive(Debug, Clone, PartialEq)]
pub struct Plant {
    pub n: usize,
    pub a: [[f64; MAX_N]; MAX_N],
    pub b: [f64; MAX_N],
    pub c: [f64; MAX_N],
    pub km: [f64; MAX_N],
    pub channel: InputChannel,
    pub unmodeled: Option<Unmodeled>,
    pub nonlinearity: Nonlinearity,
    /// Transport delay of `u` at the plant input (s); 0 for none.
    pub input_delay: f64,
}

impl Plant {
    /// `y = c x`.
    #[inline]
    pub fn output(&self, x: &[f64]) -> f64 {
        dot(&self.c[..self.n], x)
    }

    /// Total plant input `u = u_ad − kmᵀ x`.
    #[inline]
    pub fn total_input(&self, u_ad: f64, x: &[f64]) -> f64 {
        u_ad - dot(&self.km[..self.n], x)
    }
}
