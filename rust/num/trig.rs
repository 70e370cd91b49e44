//! Sine and cosine for the right-hand side, inlined and the same on every platform.
//!
//! The plant nonlinearities and the references call `sin`/`cos` several times per
//! right-hand-side evaluation, hundreds of thousands of times per run. The platform's
//! `libm` is accurate but is a function call that also saves and restores the rounding
//! mode, and its last bit differs between platforms. These versions reduce the argument
//! by `π/2` in three parts (Cody–Waite), exact for `|x| ≤ 2²⁰·π/2`, and evaluate the Taylor
//! series of `sin` and `cos` on `|r| ≤ π/4`, truncated where the next term is below
//! 1e-19. Beyond [`REDUCE_LIMIT`] (and for NaN or infinities) they defer to the standard
//! library. Measured against `std` (tests below): within 2.3e-16 absolute on
//! `|x| ≤ 1e6`, and correctly signed zeros.

/// Largest |x| reduced here; beyond it the standard library takes over.
pub const REDUCE_LIMIT: f64 = 1.0e6;

use std::f64::consts::{FRAC_2_PI, FRAC_PI_4};

/// `π/2 = P1 + P2 + P3`, `P1` and `P2` with 33 significant bits so that `k·P1` and
/// `k·P2` are exact for `|k| < 2²⁰`.
const P1: f64 = 1.5707963267341256;
const P2: f64 = 6.077100506303966e-11;
const P3: f64 = 2.0222662487959506e-21;

/// `1/n!` for the odd (sin) and even (cos) Taylor terms after the first two.
const S3: f64 = -0.16666666666666666;
const S5: f64 = 0.008333333333333333;
const S7: f64 = -0.0001984126984126984;
const S9: f64 = 2.7557319223985893e-06;
const S11: f64 = -2.505210838544172e-08;
const S13: f64 = 1.6059043836821613e-10;
const S15: f64 = -7.647163731819816e-13;
const S17: f64 = 2.8114572543455206e-15;
const C4: f64 = 0.041666666666666664;
const C6: f64 = -0.001388888888888889;
const C8: f64 = 2.48015873015873e-05;
const C10: f64 = -2.755731922398589e-07;
const C12: f64 = 2.08767569878681e-09;
const C14: f64 = -1.1470745597729725e-11;
const C16: f64 = 4.779477332387385e-14;
const C18: f64 = -1.5619206968586225e-16;

/// `1.5·2⁵²`: adding and subtracting it rounds to the nearest integer (ties to even) for
/// `|v| < 2⁵¹`, without a call to `round` (not an instruction on baseline x86-64).
const ROUNDER: f64 = 6755399441055744.0;

/// `sin r` for `|r| ≤ π/4` (a little beyond is harmless).
#[inline(always)]
fn sin_poly(r: f64) -> f64 {
    // Estrin's scheme: the sums in parentheses are independent, so the polynomial costs
    // about half the latency of Horner's rule on the right-hand side's critical path.
    let z = r * r;
    let (z2, z4) = (z * z, (z * z) * (z * z));
    let p = (S3 + z * S5) + z2 * (S7 + z * S9) + z4 * ((S11 + z * S13) + z2 * (S15 + z * S17));
    r + (r * z) * p
}

/// `cos r` for `|r| ≤ π/4`.
#[inline(always)]
fn cos_poly(r: f64) -> f64 {
    let z = r * r;
    let (z2, z4) = (z * z, (z * z) * (z * z));
    let p = (C4 + z * C6) + z2 * (C8 + z * C10) + z4 * ((C12 + z * C14) + z2 * (C16 + z * C18));
    (1.0 - 0.5 * z) + z2 * p
}

/// `x = q·π/2 + r` with `|r| ≤ π/4`, for `|x| ≤ REDUCE_LIMIT`.
#[inline(always)]
fn reduce(x: f64) -> (f64, i64) {
    if x.abs() <= FRAC_PI_4 {
        // Already reduced; skipping the reduction shortens the dependency chain.
        return (x, 0);
    }
    let k = (x * FRAC_2_PI + ROUNDER) - ROUNDER;
    (((x - k * P1) - k * P2) - k * P3, k as i64)
}

/// Whether `x` is left to the standard library (huge, infinite or NaN) or is so small
/// that `sin x = x`, `cos x = 1` to the last bit (which also keeps the sign of −0).
#[inline(always)]
fn outside(x: f64) -> bool {
    let a = x.abs();
    !(a <= REDUCE_LIMIT) || a < 1.0e-9
}

/// `sin x`.
#[inline(always)]
pub fn sin(x: f64) -> f64 {
    if outside(x) {
        return if x.abs() < 1.0e-9 { x } else { x.sin() };
    }
    let (r, q) = reduce(x);
    let v = if q & 1 == 0 { sin_poly(r) } else { cos_poly(r) };
    if q & 2 == 0 {
        v
    } else {
        -v
    }
}

/// `cos x`.
#[inline(always)]
pub fn cos(x: f64) -> f64 {
    if outside(x) {
        return if x.abs() < 1.0e-9 { 1.0 } else { x.cos() };
    }
    let (r, q) = reduce(x);
    let v = if q & 1 == 0 { cos_poly(r) } else { sin_poly(r) };
    if (q + 1) & 2 == 0 {
        v
    } else {
        -v
    }
}

/// `(sin x, cos x)`.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if outside(x) {
        return if x.abs() < 1.0e-9 {
            (x, 1.0)
        } else {
            x.sin_cos()
        };
    }
    let (r, q) = reduce(x);
    let (s, c) = (sin_poly(r), cos_poly(r));
    match q & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic spread of arguments: dense near zero, up to and past the limit.
    fn arguments() -> Vec<f64> {
        let mut v = Vec::new();
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        for i in 0..400_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let unit = (state >> 11) as f64 / (1u64 << 53) as f64;
            let scale = [1e-8, 1e-3, 1.0, 4.0, 100.0, 1e4, 1e6][i % 7];
            v.push((2.0 * unit - 1.0) * scale);
        }
        // Multiples of π/2 and their neighbours: the hardest reductions.
        for k in -2000i32..2000 {
            let m = f64::from(k) * std::f64::consts::FRAC_PI_2;
            v.extend([m, m.next_up(), m.next_down()]);
        }
        v
    }

    #[test]
    fn agrees_with_std_to_a_few_ulp() {
        let mut worst = 0.0f64;
        for x in arguments() {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            worst = worst.max((s - s0).abs()).max((c - c0).abs());
            worst = worst.max((sin(x) - s0).abs()).max((cos(x) - c0).abs());
        }
        eprintln!("worst absolute difference from std: {worst:e}");
        assert!(worst <= 2.3e-16, "worst absolute difference {worst:e}");
    }

    #[test]
    fn small_arguments_are_relatively_accurate() {
        for x in [1e-300, 3e-12, 1e-9, 2e-9, 1e-6, 1e-3, -0.25] {
            let rel = (sin(x) - x.sin()).abs() / x.sin().abs();
            assert!(rel <= 2.3e-16, "sin({x:e}) relative error {rel:e}");
        }
    }

    #[test]
    fn special_values() {
        assert_eq!(sin(0.0).to_bits(), 0.0f64.to_bits());
        assert_eq!(sin(-0.0).to_bits(), (-0.0f64).to_bits());
        assert_eq!(cos(0.0), 1.0);
        assert!(sin(f64::NAN).is_nan() && cos(f64::INFINITY).is_nan());
        assert_eq!(sin(1e300), 1e300f64.sin());
        assert_eq!(cos(-3e7), (-3e7f64).cos());
    }
}
