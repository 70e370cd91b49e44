//! The float types the controller runs in: a small trait of its own, implemented for
//! `f32` and `f64`, holding only what the controller uses.
//!
//! Every operation is a single IEEE operation (`+ − × ÷`, comparisons) or is written out
//! here from them, so a C transcription with `-ffp-contract=off` reproduces it bit for bit:
//! no fused multiply-add (Rust never contracts `a * b + c`), no library function.

use core::fmt::Debug;
use core::ops::{Add, AddAssign, Div, Mul, Neg, Sub};

/// A binary floating-point type: `f32` or `f64`.
pub trait Real:
    Copy
    + Debug
    + Default
    + PartialEq
    + PartialOrd
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
{
    /// 0.
    const ZERO: Self;
    /// 1.
    const ONE: Self;
    /// +∞.
    const INFINITY: Self;
    /// The high part of ln 2 (trailing bits zero, so `n · LN2_HI` is exact for `|n| < 2¹¹`).
    const LN2_HI: Self;
    /// `ln 2 − LN2_HI`.
    const LN2_LO: Self;
    /// 1 / ln 2.
    const INV_LN2: Self;
    /// Above this `exp` overflows (returns +∞).
    const EXP_MAX: Self;
    /// Below this `exp` is taken as 0 (the result would be subnormal or zero).
    const EXP_MIN: Self;
    /// The name of the type in C (`"float"`, `"double"`) and Rust.
    const NAME: &'static str;

    /// The nearest value of this type (round to nearest even).
    fn from_f64(v: f64) -> Self;
    /// The value as `f64` (exact).
    fn to_f64(self) -> f64;
    /// `max` with the IEEE 754 `maxNum` rule: a NaN operand loses.
    fn max(self, other: Self) -> Self;
    /// `min` with the `minNum` rule: a NaN operand loses.
    fn min(self, other: Self) -> Self;
    /// `self` clamped into `[lo, hi]` (needs `lo <= hi`).
    fn clamp(self, lo: Self, hi: Self) -> Self;
    /// Neither infinite nor NaN.
    fn is_finite(self) -> bool;
    /// NaN.
    fn is_nan(self) -> bool;
    /// `self · 2ⁿ` for an `n` whose power is a normal number (`−126 ≤ n ≤ 127` for
    /// `f32`, `−1022 ≤ n ≤ 1023` for `f64`): one exact multiplication by a power of two
    /// built from its bits.
    fn scale_pow2(self, n: i32) -> Self;
    /// `|self|`, written as a comparison (`-0.0` stays `-0.0`, NaN stays NaN).
    #[inline(always)]
    fn abs(self) -> Self {
        if self < Self::ZERO {
            -self
        } else {
            self
        }
    }
}

impl Real for f64 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    const INFINITY: Self = f64::INFINITY;
    // fdlibm's split of ln 2.
    const LN2_HI: Self = 6.931_471_803_691_238_164_90e-01;
    const LN2_LO: Self = 1.908_214_929_270_587_700_02e-10;
    const INV_LN2: Self = core::f64::consts::LOG2_E;
    const EXP_MAX: Self = 709.0;
    const EXP_MIN: Self = -708.0;
    const NAME: &'static str = "double";

    #[inline(always)]
    fn from_f64(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        self
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        f64::max(self, other)
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        f64::min(self, other)
    }
    #[inline(always)]
    fn clamp(self, lo: Self, hi: Self) -> Self {
        f64::clamp(self, lo, hi)
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
    #[inline(always)]
    fn is_nan(self) -> bool {
        f64::is_nan(self)
    }
    #[inline(always)]
    fn scale_pow2(self, n: i32) -> Self {
        self * f64::from_bits(((n + 1023) as u64) << 52)
    }
}

impl Real for f32 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    const INFINITY: Self = f32::INFINITY;
    // fdlibm's split of ln 2 for single precision.
    const LN2_HI: Self = 6.931_381_225_6e-01;
    const LN2_LO: Self = 9.058_000_614_5e-06;
    const INV_LN2: Self = core::f32::consts::LOG2_E;
    const EXP_MAX: Self = 88.0;
    const EXP_MIN: Self = -87.0;
    const NAME: &'static str = "float";

    #[inline(always)]
    fn from_f64(v: f64) -> Self {
        v as f32
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        self as f64
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        f32::max(self, other)
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        f32::min(self, other)
    }
    #[inline(always)]
    fn clamp(self, lo: Self, hi: Self) -> Self {
        f32::clamp(self, lo, hi)
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        f32::is_finite(self)
    }
    #[inline(always)]
    fn is_nan(self) -> bool {
        f32::is_nan(self)
    }
    #[inline(always)]
    fn scale_pow2(self, n: i32) -> Self {
        self * f32::from_bits(((n + 127) as u32) << 23)
    }
}
