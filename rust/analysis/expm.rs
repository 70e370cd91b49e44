//! The matrix exponential by scaling and squaring with the degree-13 Padé approximant
//! (Higham, "The scaling and squaring method for the matrix exponential revisited", 2005).
//!
//! Degree 13 with `θ₁₃ = 5.37` keeps the backward error below the unit roundoff for every
//! matrix once `‖A‖₁ / 2ˢ ≤ θ₁₃`; the small systems here (≤ 40 states) make the fixed
//! degree cheaper to reason about than the degree ladder of the full algorithm.

use nalgebra::DMatrix;

use crate::error::{CoreError, Result};

/// Padé coefficients `b₀ … b₁₃` of degree 13.
const B: [f64; 14] = [
    64_764_752_532_480_000.0,
    32_382_376_266_240_000.0,
    7_771_770_303_897_600.0,
    1_187_353_796_428_800.0,
    129_060_195_264_000.0,
    10_559_470_521_600.0,
    670_442_572_800.0,
    33_522_128_640.0,
    1_323_241_920.0,
    40_840_800.0,
    960_960.0,
    16_380.0,
    182.0,
    1.0,
];

/// Largest `‖A‖₁` for which the unscaled degree-13 approximant is accurate to roundoff.
const THETA_13: f64 = 5.371_920_351_148_152;

/// `e^A` of a square matrix.
///
/// Fails with `NonFinite` if `A` holds NaN or infinity (field `field`).
pub fn expm(field: &str, a: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let n = a.nrows();
    if a.iter().any(|v| !v.is_finite()) {
        return Err(CoreError::NonFinite {
            field: field.to_string(),
        });
    }
    if n == 0 {
        return Ok(DMatrix::zeros(0, 0));
    }
    let norm1 = one_norm(a);
    let s = if norm1 > THETA_13 {
        (norm1 / THETA_13).log2().ceil() as i32
    } else {
        0
    };
    let a = a * 2f64.powi(-s);
    let eye = DMatrix::<f64>::identity(n, n);
    let a2 = &a * &a;
    let a4 = &a2 * &a2;
    let a6 = &a4 * &a2;
    let u_inner = &a6 * (&a6 * B[13] + &a4 * B[11] + &a2 * B[9]);
    let u = &a * (u_inner + &a6 * B[7] + &a4 * B[5] + &a2 * B[3] + &eye * B[1]);
    let v_inner = &a6 * (&a6 * B[12] + &a4 * B[10] + &a2 * B[8]);
    let v = v_inner + &a6 * B[6] + &a4 * B[4] + &a2 * B[2] + &eye * B[0];
    let num = &v + &u;
    let den = &v - &u;
    let mut r = den.lu().solve(&num).ok_or_else(|| {
        CoreError::invalid(
            field,
            "the Padé denominator of the matrix exponential is singular",
        )
    })?;
    for _ in 0..s {
        r = &r * &r;
    }
    Ok(r)
}

/// The induced 1-norm (largest absolute column sum).
pub fn one_norm(a: &DMatrix<f64>) -> f64 {
    a.column_iter()
        .map(|c| c.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}
