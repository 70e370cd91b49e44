//! The control-law filter discretised exactly by zero-order hold, for the gain `k` in
//! force (docs/MODEL.md §2.4 and the discrete law of docs/DEPLOY.md).
//!
//! With the adaptation lumped into `σ̂` (no `ω̂`), the continuous law
//! `u_ad = k D(s) (kg r − σ̂_m − u_ad)` closes the filter loop `C(s) = k D / (1 + k D)`. For
//! `D = (A_d, b_d, c_d)` in controllable canonical form (`b_d = e_m`) that loop is
//! `ζ̇ = (A_d − k b_d c_d) ζ + k b_d w`, `u_ad = c_d ζ`, with input `w = kg r − σ̂_m`
//! held over the sample. Its ZOH discretisation is recomputed only when `k` changes.

use crate::exp::exp;
use crate::real::Real;

/// Highest filter order the controller holds.
pub const MAX_FILTER: usize = 4;

/// A strictly proper `D(s) = (c_{m−1} s^{m−1} + … + c₀) / (s^m + a_{m−1} s^{m−1} + … + a₀)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilterDesign<F> {
    /// `m`, 1 to [`MAX_FILTER`].
    pub order: usize,
    /// Monic denominator `a₀ … a_{m−1}`, lowest power first.
    pub den: [F; MAX_FILTER],
    /// Numerator `c₀ … c_{m−1}`, lowest power first (the output row of the realisation).
    pub num: [F; MAX_FILTER],
}

/// The filter's discrete update for one `k`: `ξ ← A ξ + B w`, `u_ad = C ξ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilterStep<F> {
    pub a: [[F; MAX_FILTER]; MAX_FILTER],
    pub b: [F; MAX_FILTER],
    pub c: [F; MAX_FILTER],
}

impl<F: Real> FilterDesign<F> {
    /// The ZOH update at gain `k` for the sample time `ts`.
    ///
    /// First order (`D = c₀/(s + a₀)`): the state is `u_ad` itself, the pole
    /// `p = a₀ + k·c₀`, `A = e^{−(p·ts)}`, `B = (1 − A)·((c₀·k)/p)` (`B = c₀·k·ts` if
    /// `p = 0`), `C = 1`; for the paper's `1/s` this is `ξ ← a ξ + (1 − a) w`,
    /// `a = e^{−k Ts}`. Higher order: Van Loan's block exponential of
    /// `[[A_f ts, B_f ts], [0, 0]]` by scaling and squaring (see [`expm_aug`]).
    pub fn step_at(&self, k: F, ts: F) -> FilterStep<F> {
        let mut out = FilterStep {
            a: [[F::ZERO; MAX_FILTER]; MAX_FILTER],
            b: [F::ZERO; MAX_FILTER],
            c: [F::ZERO; MAX_FILTER],
        };
        let m = self.order;
        if m == 1 {
            let p = self.den[0] + k * self.num[0];
            let a = exp(-(p * ts));
            out.a[0][0] = a;
            out.b[0] = if p == F::ZERO {
                self.num[0] * k * ts
            } else {
                (F::ONE - a) * ((self.num[0] * k) / p)
            };
            out.c[0] = F::ONE;
            return out;
        }
        let mut aug = [[F::ZERO; AUG]; AUG];
        for i in 0..m - 1 {
            aug[i][i + 1] = ts;
        }
        for j in 0..m {
            aug[m - 1][j] = -(self.den[j] + k * self.num[j]) * ts;
        }
        aug[m - 1][m] = k * ts;
        let e = expm_aug(&aug, m + 1);
        for i in 0..m {
            for j in 0..m {
                out.a[i][j] = e[i][j];
            }
            out.b[i] = e[i][m];
            out.c[i] = self.num[i];
        }
        out
    }
}

const AUG: usize = MAX_FILTER + 1;

/// Taylor degree of the scaled exponential: the first omitted term is below 1e-17 for a
/// scaled norm ≤ 1/2.
const TAYLOR_DEGREE: usize = 14;

/// `e^M` for the leading `n × n` block of `m`: the infinity norm scaled down by `2^s`
/// to at most 1/2, `T = I + M(I + M/2(I + … (I + M/14)))` (Horner, each product summed
/// over the inner index ascending), then `s` squarings.
pub fn expm_aug<F: Real>(m: &[[F; AUG]; AUG], n: usize) -> [[F; AUG]; AUG] {
    let mut norm = F::ZERO;
    for row in m.iter().take(n) {
        let mut s = F::ZERO;
        for v in row.iter().take(n) {
            s += v.abs();
        }
        norm = norm.max(s);
    }
    let half = F::from_f64(0.5);
    let mut s = 0i32;
    while norm > half && s < 60 {
        norm = norm * half;
        s += 1;
    }
    let mut a = [[F::ZERO; AUG]; AUG];
    for i in 0..n {
        for j in 0..n {
            a[i][j] = m[i][j].scale_pow2(-s);
        }
    }
    let mut t = identity(n);
    for d in (1..=TAYLOR_DEGREE).rev() {
        let p = matmul(&a, &t, n);
        let inv = F::ONE / F::from_f64(d as f64);
        t = identity(n);
        for i in 0..n {
            for j in 0..n {
                t[i][j] += p[i][j] * inv;
            }
        }
    }
    for _ in 0..s {
        t = matmul(&t, &t, n);
    }
    t
}

fn identity<F: Real>(n: usize) -> [[F; AUG]; AUG] {
    let mut t = [[F::ZERO; AUG]; AUG];
    for (i, row) in t.iter_mut().enumerate().take(n) {
        row[i] = F::ONE;
    }
    t
}

fn matmul<F: Real>(a: &[[F; AUG]; AUG], b: &[[F; AUG]; AUG], n: usize) -> [[F; AUG]; AUG] {
    let mut c = [[F::ZERO; AUG]; AUG];
    for i in 0..n {
        for j in 0..n {
            let mut acc = F::ZERO;
            for k in 0..n {
                acc += a[i][k] * b[k][j];
            }
            c[i][j] = acc;
        }
    }
    c
}
