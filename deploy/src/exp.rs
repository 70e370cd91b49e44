//! `exp`, the one transcendental function the controller needs (the filter pole
//! `e^{−p Ts}` when the gain changes), written out so that it is the same on every
//! platform and in the C export.
//!
//! Cody–Waite reduction `x = n ln 2 + r`, `|r| ≤ ln 2 / 2`, with `n` rounded half away
//! from zero and ln 2 split in two (the product `n · LN2_HI` is exact); then the Taylor
//! polynomial of degree 13 in Horner form (the first omitted term is below 4e-18 on the
//! reduced range) and one exact scaling by `2ⁿ`. Measured against the standard library on
//! `[−700, 700]`: within 2 ulp for `f64` (see the tests).

use crate::real::Real;

/// `1/k!` for `k = 13, 12, …, 0`, the Horner order.
const INV_FACT: [f64; 14] = [
    1.0 / 6_227_020_800.0,
    1.0 / 479_001_600.0,
    1.0 / 39_916_800.0,
    1.0 / 3_628_800.0,
    1.0 / 362_880.0,
    1.0 / 40_320.0,
    1.0 / 5_040.0,
    1.0 / 720.0,
    1.0 / 120.0,
    1.0 / 24.0,
    1.0 / 6.0,
    0.5,
    1.0,
    1.0,
];

/// `e^x`: NaN for NaN, +∞ above `F::EXP_MAX`, 0 below `F::EXP_MIN`.
///
/// Order of operations (the C export copies it): `t = x · INV_LN2`; `n = (int)(t + 0.5)`
/// for `t ≥ 0`, `(int)(t − 0.5)` otherwise (truncation toward zero); `r = (x − n·LN2_HI) −
/// n·LN2_LO`; `p = c₁₃`; `p = p·r + c_j` for `j = 12 … 0`; result `p · 2ⁿ`.
pub fn exp<F: Real>(x: F) -> F {
    if x.is_nan() {
        return x;
    }
    if x > F::EXP_MAX {
        return F::INFINITY;
    }
    if x < F::EXP_MIN {
        return F::ZERO;
    }
    let t = x * F::INV_LN2;
    let half = F::from_f64(0.5);
    let n = if t >= F::ZERO {
        (t + half).to_f64() as i32
    } else {
        (t - half).to_f64() as i32
    };
    let nf = F::from_f64(n as f64);
    let r = (x - nf * F::LN2_HI) - nf * F::LN2_LO;
    let mut p = F::from_f64(INV_FACT[0]);
    for &c in &INV_FACT[1..] {
        p = p * r + F::from_f64(c);
    }
    p.scale_pow2(n)
}
