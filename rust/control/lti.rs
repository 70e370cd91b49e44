//! Small SISO linear blocks in controllable canonical form.
//!
//! Used for the control-law filter `D(s)`, the unmodeled dynamics `z(s) = N(s)/D(s) v(s)`
//! and nothing else: they are tiny (order ≤ [`MAX_ORDER`]) so the realisation is stored in
//! fixed arrays and stepping allocates nothing.

use crate::error::{check_all_finite, CoreError, Result};

/// Largest order of a block the simulator supports.
pub const MAX_ORDER: usize = 8;

/// `N(s)/D(s)` realised as `ζ̇ = A ζ + B v`, `y = C ζ + d v` with
/// `A` the companion matrix of the monic denominator (last row `−a₀ … −a_{m−1}`), `B = e_m`.
#[derive(Debug, Clone, PartialEq)]
pub struct Siso {
    order: usize,
    /// Monic denominator coefficients `a₀ … a_{m−1}` (lowest power first).
    den: [f64; MAX_ORDER],
    /// Output row `C` (lowest power first): the numerator remainder.
    num: [f64; MAX_ORDER],
    /// Direct feedthrough `d`, non-zero only for a biproper block.
    feedthrough: f64,
}

impl Siso {
    /// Builds the block from coefficient lists, highest power first (as in
    /// `scipy.signal.TransferFunction`). Leading zeros of `num` are ignored.
    ///
    /// `strictly_proper` demands `deg N < deg D`; otherwise `deg N ≤ deg D` is allowed.
    pub fn from_tf(field: &str, num: &[f64], den: &[f64], strictly_proper: bool) -> Result<Self> {
        check_all_finite(&format!("{field}.num"), num)?;
        check_all_finite(&format!("{field}.den"), den)?;
        let den = trim_leading_zeros(den);
        let num = trim_leading_zeros(num);
        if den.is_empty() {
            return Err(CoreError::invalid(
                format!("{field}.den"),
                "the denominator must not be zero",
            ));
        }
        let m = den.len() - 1;
        if m == 0 {
            return Err(CoreError::invalid(
                format!("{field}.den"),
                "the block must have at least one pole (a static gain has no state)",
            ));
        }
        if m > MAX_ORDER {
            return Err(CoreError::OutOfRange {
                field: format!("{field}.den"),
                value: m as f64,
                allowed: format!("order ≤ {MAX_ORDER}"),
            });
        }
        let deg_num = num.len().saturating_sub(1);
        if !num.is_empty() && (deg_num > m || (strictly_proper && deg_num == m)) {
            return Err(CoreError::invalid(
                format!("{field}.num"),
                if strictly_proper {
                    "the transfer function must be strictly proper (deg num < deg den)"
                } else {
                    "the transfer function must be proper (deg num ≤ deg den)"
                },
            ));
        }
        let lead = den[0];
        let mut a = [0.0; MAX_ORDER];
        for i in 0..m {
            a[i] = den[m - i] / lead;
        }
        // Numerator padded to degree m, lowest power first, divided by the leading coefficient.
        let mut b = [0.0; MAX_ORDER + 1];
        for (k, &c) in num.iter().rev().enumerate() {
            b[k] = c / lead;
        }
        let d = b[m];
        let mut c = [0.0; MAX_ORDER];
        for i in 0..m {
            c[i] = b[i] - d * a[i];
        }
        Ok(Siso {
            order: m,
            den: a,
            num: c,
            feedthrough: d,
        })
    }

    /// The integrator `1/s`, the paper's `D(s)`.
    pub fn integrator() -> Self {
        Siso::from_tf("filter", &[1.0], &[1.0, 0.0], true).expect("1/s is valid")
    }

    /// `(c, a)` of a strictly proper first-order block `c/(s + a)` (output `c ξ`,
    /// `ξ̇ = v − a ξ`), or `None` for any other shape.
    pub fn first_order(&self) -> Option<(f64, f64)> {
        (self.order == 1 && self.feedthrough == 0.0).then_some((self.num[0], self.den[0]))
    }

    /// The realisation's denominator `a₀ … a_{m−1}` and output row `c₀ … c_{m−1}` (lowest
    /// power first) and the feedthrough `d`.
    pub fn coefficients(&self) -> (&[f64], &[f64], f64) {
        (
            &self.den[..self.order],
            &self.num[..self.order],
            self.feedthrough,
        )
    }

    /// Number of states.
    pub fn order(&self) -> usize {
        self.order
    }

    /// Output `C ζ + d v`.
    #[inline(always)]
    pub fn output(&self, state: &[f64], input: f64) -> f64 {
        if self.order == 1 {
            // The paper's 1/s: the common case on the hot path.
            return self.feedthrough * input + self.num[0] * state[0];
        }
        let mut y = self.feedthrough * input;
        for i in 0..self.order {
            y += self.num[i] * state[i];
        }
        y
    }

    /// Writes `ζ̇ = A ζ + B v` into `deriv`.
    #[inline(always)]
    pub fn derivative(&self, state: &[f64], input: f64, deriv: &mut [f64]) {
        if self.order == 1 {
            deriv[0] = input - self.den[0] * state[0];
            return;
        }
        let m = self.order;
        let mut last = input;
        for i in 0..m {
            last -= self.den[i] * state[i];
        }
        deriv[..m - 1].copy_from_slice(&state[1..m]);
        deriv[m - 1] = last;
    }

    /// Poles (roots of the denominator) as `(re, im)` pairs.
    pub fn poles(&self) -> Vec<crate::control::design::Pole> {
        monic_roots(&self.den[..self.order])
    }

    /// Fails unless the block is stable in the sense the control-law filter needs: every
    /// pole has a negative real part, except at most one simple pole at `s = 0` (the
    /// integrator `1/s` of the paper, which the loop closes around).
    pub fn check_stable_or_integrator(&self, field: &str) -> Result<()> {
        let a = &self.den[..self.order];
        let at_zero = a.iter().take_while(|&&c| c == 0.0).count();
        if at_zero > 1 {
            return Err(CoreError::design(
                format!("{field}.den"),
                format!("the block must be stable, but it has {at_zero} poles at s = 0"),
            ));
        }
        if let Some(p) = monic_roots(&a[at_zero..]).iter().find(|p| !(p.re < 0.0)) {
            return Err(CoreError::design(
                format!("{field}.den"),
                format!(
                    "the block must be stable (poles with Re < 0, or one pole at s = 0), \
                     but it has the pole {:.6} {:+.6}i",
                    p.re, p.im
                ),
            ));
        }
        Ok(())
    }

    /// Fails unless every pole has a negative real part.
    pub fn check_stable(&self, field: &str) -> Result<()> {
        if let Some(p) = self.poles().iter().find(|p| !(p.re < 0.0)) {
            return Err(CoreError::design(
                format!("{field}.den"),
                format!(
                    "the block must be stable, but it has the pole {:.6} {:+.6}i",
                    p.re, p.im
                ),
            ));
        }
        Ok(())
    }
}

/// Roots of the monic polynomial `sᵐ + a_{m−1} sᵐ⁻¹ + … + a₀` (`a` lowest power first).
fn monic_roots(a: &[f64]) -> Vec<crate::control::design::Pole> {
    let m = a.len();
    if m == 0 {
        return Vec::new();
    }
    let mut comp = nalgebra::DMatrix::<f64>::zeros(m, m);
    for i in 0..m - 1 {
        comp[(i, i + 1)] = 1.0;
    }
    for i in 0..m {
        comp[(m - 1, i)] = -a[i];
    }
    crate::control::design::eigenvalues(&comp)
}

fn trim_leading_zeros(c: &[f64]) -> &[f64] {
    let first = c.iter().position(|&v| v != 0.0).unwrap_or(c.len());
    &c[first..]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_unmodeled_block_realisation() {
        // (s − 1)/(s² + 3s + 2): a = [2, 3], C = [−1, 1], d = 0.
        let g = Siso::from_tf("u", &[1.0, -1.0], &[1.0, 3.0, 2.0], false).unwrap();
        assert_eq!(g.order(), 2);
        assert_eq!(g.output(&[1.0, 0.0], 0.0), -1.0);
        assert_eq!(g.output(&[0.0, 1.0], 0.0), 1.0);
        let mut d = [0.0; 2];
        g.derivative(&[1.0, 2.0], 3.0, &mut d);
        assert_eq!(d, [2.0, 3.0 - 2.0 - 6.0]);
        g.check_stable("u").unwrap();
    }

    #[test]
    fn dc_gain_matches_transfer_function() {
        // Steady state of ζ̇ = Aζ + Bv with v = 1 gives y = N(0)/D(0).
        let g = Siso::from_tf("g", &[2.0, 5.0], &[1.0, 4.0, 3.0], false).unwrap();
        // ζ₁ = 1/a₀ at rest, ζ₂ = 0.
        let y = g.output(&[1.0 / 3.0, 0.0], 1.0);
        assert!((y - 5.0 / 3.0).abs() < 1e-15);
    }

    #[test]
    fn biproper_block_has_feedthrough() {
        // (2s + 1)/(s + 3) = 2 + (1 − 6)/(s + 3).
        let g = Siso::from_tf("g", &[2.0, 1.0], &[1.0, 3.0], false).unwrap();
        assert_eq!(g.output(&[0.0], 1.0), 2.0);
        assert_eq!(g.output(&[1.0], 0.0), -5.0);
        assert!(Siso::from_tf("g", &[2.0, 1.0], &[1.0, 3.0], true).is_err());
    }

    #[test]
    fn rejects_bad_blocks() {
        assert!(Siso::from_tf("g", &[1.0], &[0.0, 0.0], true).is_err());
        assert!(Siso::from_tf("g", &[1.0], &[2.0], true).is_err());
        assert!(Siso::from_tf("g", &[1.0, 0.0, 0.0], &[1.0, 1.0], false).is_err());
        assert!(Siso::from_tf("g", &[f64::NAN], &[1.0, 1.0], false).is_err());
        let unstable = Siso::from_tf("g", &[1.0], &[1.0, -1.0], true).unwrap();
        assert!(unstable.check_stable("g").is_err());
        assert!(Siso::integrator().check_stable("g").is_err());
    }
}
