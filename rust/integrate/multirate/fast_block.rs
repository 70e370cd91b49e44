//! The controller block of the multirate scheme in a compact, fully unrolled form.
//!
//! [`ClosedLoop::fast_rhs`] serves every model, so it reads its offsets and constants
//! through the layout at run time. The sub-step loop of the multirate scheme calls it four
//! times per sub-step, well over a hundred thousand times per run, and there that
//! generality is most of the cost. For the common shape — a first-order filter `D(s)`
//! (the paper's `1/s`), with or without an input lag — this module holds the block's
//! constants by value and its state in a small array whose layout is known at compile
//! time (plant order `N`, lag or not), so every loop unrolls and nothing is bounds-checked.
//!
//! The plant enters the block only through `kmᵀx`, `Pbᵀx` and `‖x‖∞` ([`Inputs`]), formed
//! once per instant from the interpolated plant state and shared by the RK4 stages that
//! read the same instant.
//!
//! [`ClosedLoop::fast_rhs`]: crate::integrate::closed_loop::ClosedLoop::fast_rhs

use crate::control::projection::ProjectionSet;
use crate::integrate::closed_loop::ClosedLoop;
use crate::model::plant::InputChannel;

/// The compact controller state `[ua (if LAG) | x̂ (N) | ω̂ θ̂ σ̂ | ξ]` of length
/// `F = LAG + N + 4`; the same order as the fast part of the full state, so it is a plain
/// copy of `s[slow_end..dim]`.
pub(crate) type Compact<const F: usize> = [f64; F];

/// What the block reads from the plant and the reference at one instant.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Inputs {
    /// `kmᵀx`.
    pub km_x: f64,
    /// `(Pb)ᵀx`.
    pub pb_x: f64,
    /// `‖x‖∞`.
    pub x_inf: f64,
    /// `kg · r`, the reference scaled by the feedforward gain.
    pub kg_r: f64,
    /// The delayed plant input `u(t − τ)` that drives the lag (read only with a delay).
    pub u_in: f64,
}

/// The controller block's constants for plant order `N`, with (`LAG`) or without an
/// input-lag state; `F` is the length of its state (sized exactly, so that no padding is
/// initialised or copied in the inner loop). `CANON`: `Am` and `b` are in controllable
/// canonical form (rows `0..N−1` of `Am` shift, `b = b_N e_N`, as in the paper), so the
/// predictor's first `N − 1` rates are plain copies instead of dot products with zeros.
#[derive(Debug, Clone)]
pub(crate) struct FastBlock<const N: usize, const LAG: bool, const CANON: bool, const F: usize> {
    am: [[f64; N]; N],
    b: [f64; N],
    pb: [f64; N],
    gamma: f64,
    sets: [ProjectionSet; 3],
    omega_a: f64,
    /// `u_ad = c_d ξ`, `ξ̇ = v − a_d ξ` for the filter `c_d/(s + a_d)`.
    c_d: f64,
    a_d: f64,
    k: f64,
    /// The plant input is delayed: the lag reads [`Inputs::u_in`] instead of `u`.
    delayed: bool,
}

impl<const N: usize, const LAG: bool, const CANON: bool, const F: usize>
    FastBlock<N, LAG, CANON, F>
{
    /// Offset of `x̂`.
    const X: usize = LAG as usize;
    /// Offset of ω̂ (θ̂, σ̂ follow).
    const E: usize = Self::X + N;
    /// Offset of the filter state ξ (the last entry).
    const XI: usize = Self::E + 3;

    /// The block of `cl`, or `None` when its shape is not the compact one (filter order
    /// other than 1, or a plant order, channel, form or length other than `N`, `LAG`,
    /// `CANON`, `F`).
    pub fn new(cl: &ClosedLoop<'_>) -> Option<Self> {
        let m = cl.model;
        if F != Self::XI + 1 || cl.layout.dim - cl.layout.slow_end != F {
            return None;
        }
        let (c_d, a_d) = m.l1.filter.first_order()?;
        let omega_a = match m.plant.channel {
            InputChannel::Lag { omega_a } if LAG => omega_a,
            InputChannel::Identity | InputChannel::Gain(_) if !LAG => 0.0,
            _ => return None,
        };
        if m.plant.n != N {
            return None;
        }
        let canonical = (0..N - 1).all(|i| {
            m.plant.b[i] == 0.0 && (0..N).all(|j| m.l1.am[i][j] == f64::from(u8::from(j == i + 1)))
        });
        if CANON && !canonical {
            return None;
        }
        Some(FastBlock {
            am: std::array::from_fn(|i| std::array::from_fn(|j| m.l1.am[i][j])),
            b: std::array::from_fn(|i| m.plant.b[i]),
            pb: std::array::from_fn(|i| m.l1.pb[i]),
            gamma: m.l1.gamma,
            sets: [m.l1.omega_set, m.l1.theta_set, m.l1.sigma_set],
            omega_a,
            c_d,
            a_d,
            k: cl.k,
            delayed: m.plant.input_delay > 0.0,
        })
    }

    /// `u_ad` of the compact state `f`.
    #[inline(always)]
    pub fn u_ad(&self, f: &Compact<F>) -> f64 {
        self.c_d * f[Self::XI]
    }

    /// The coupling signal the plant reads: `ua` with a lag, `u_ad` otherwise.
    #[inline(always)]
    pub fn coupling(&self, f: &Compact<F>) -> f64 {
        if LAG {
            f[0]
        } else {
            self.u_ad(f)
        }
    }

    /// The block's derivative at `f` with the plant and reference signals `p`; the same
    /// equations as [`ClosedLoop::fast_rhs`](crate::integrate::closed_loop::ClosedLoop::fast_rhs).
    #[inline(always)]
    fn rhs(&self, f: &Compact<F>, p: &Inputs, d: &mut Compact<F>) {
        let (x, e, xi) = (Self::X, Self::E, Self::XI);
        let u_ad = self.u_ad(f);
        if LAG {
            let u = if self.delayed { p.u_in } else { u_ad - p.km_x };
            d[0] = self.omega_a * (u - f[0]);
        }
        let mut xt_pb = -p.pb_x;
        for i in 0..N {
            xt_pb += f[x + i] * self.pb[i];
        }
        let (w, th, sg) = (f[e], f[e + 1], f[e + 2]);
        let eta = w * u_ad + th * p.x_inf + sg;
        let first = if CANON {
            for i in 0..N - 1 {
                d[x + i] = f[x + i + 1];
            }
            N - 1
        } else {
            0
        };
        for i in first..N {
            let mut v = self.b[i] * eta;
            for j in 0..N {
                v += self.am[i][j] * f[x + j];
            }
            d[x + i] = v;
        }
        // Γ·Proj(p, y) = Proj(p, Γ·y) for Γ > 0: scale once instead of three times.
        let gy = self.gamma * xt_pb;
        d[e] = self.sets[0].project(w, -gy * u_ad);
        d[e + 1] = self.sets[1].project(th, -gy * p.x_inf);
        d[e + 2] = self.sets[2].project(sg, -gy);
        d[xi] = -self.k * (eta - p.kg_r) - self.a_d * f[xi];
    }

    /// One classical RK4 step of length `h` with the inputs at its start, middle and end.
    #[inline(always)]
    pub fn rk4(&self, h: f64, p: [&Inputs; 3], f: &mut Compact<F>) {
        let half = 0.5 * h;
        let (mut k1, mut k2, mut k3, mut k4) = ([0.0; F], [0.0; F], [0.0; F], [0.0; F]);
        let mut tmp = [0.0; F];
        self.rhs(f, p[0], &mut k1);
        for i in 0..F {
            tmp[i] = f[i] + half * k1[i];
        }
        self.rhs(&tmp, p[1], &mut k2);
        for i in 0..F {
            tmp[i] = f[i] + half * k2[i];
        }
        self.rhs(&tmp, p[1], &mut k3);
        for i in 0..F {
            tmp[i] = f[i] + h * k3[i];
        }
        self.rhs(&tmp, p[2], &mut k4);
        let sixth = h / 6.0;
        for i in 0..F {
            f[i] += sixth * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
    }
}
