//! The unknown nonlinearity `f(x, z, t)` of the plant and the signal `v(x, t)` that drives
//! the unmodeled dynamics (SPEC §1).
//!
//! Both are closed enums dispatched once per right-hand-side evaluation; a `match` on a
//! small enum costs next to nothing against the trigonometry inside, and new kinds (for
//! example compiled expressions) slot in as further variants without touching the
//! integrator.

use crate::error::{check_all_finite, CoreError, Result};

/// The plant nonlinearity `f(x, z, t)`.
#[derive(Debug, Clone, PartialEq)]
pub enum Nonlinearity {
    /// `f = 0`.
    Zero,
    /// `f = wᵀ x`, a linear uncertainty (handy for tests with a known solution).
    Linear(Vec<f64>),
    /// Paper case 1: `2x₁² + 2x₂² + x₁ sin(x₁²) + x₂ cos(x₂²)`.
    Paper1,
    /// Paper cases 2–3, time-varying, with the unmodeled output `z`:
    /// `(sin 0.4t + 1)x₁² + (2cos 0.35t + 0.5)x₂² + (sin 0.3t + 0.3)x₁ sin(x₁²)
    ///  + sin 0.35t cos 0.4t + 0.5 x₂ cos(x₂² + 0.5 cos 0.3t) + sin 0.3t cos 0.4t z²`.
    Paper2,
}

impl Nonlinearity {
    /// Checks the nonlinearity against the plant order `n`.
    pub fn validate(&self, n: usize) -> Result<()> {
        match self {
            Nonlinearity::Zero => Ok(()),
            Nonlinearity::Linear(w) => {
                if w.len() != n {
                    return Err(CoreError::shape(
                        "plant.nonlinearity",
                        format!("{n} weights"),
                        format!("{}", w.len()),
                    ));
                }
                check_all_finite("plant.nonlinearity", w)
            }
            Nonlinearity::Paper1 | Nonlinearity::Paper2 => {
                if n < 2 {
                    return Err(CoreError::invalid(
                        "plant.nonlinearity",
                        "the paper nonlinearities need at least 2 states (x1, x2)",
                    ));
                }
                Ok(())
            }
        }
    }

    /// Whether the nonlinearity reads the unmodeled output `z`.
    pub fn uses_z(&self) -> bool {
        matches!(self, Nonlinearity::Paper2)
    }

    /// `f(x, z, t)`.
    #[inline]
    pub fn eval(&self, x: &[f64], z: f64, t: f64) -> f64 {
        match self {
            Nonlinearity::Zero => 0.0,
            Nonlinearity::Linear(w) => w.iter().zip(x).map(|(a, b)| a * b).sum(),
            Nonlinearity::Paper1 => {
                let (x1, x2) = (x[0], x[1]);
                let (s1, c2) = ((x1 * x1).sin(), (x2 * x2).cos());
                2.0 * x1 * x1 + 2.0 * x2 * x2 + x1 * s1 + x2 * c2
            }
            Nonlinearity::Paper2 => {
                let (x1, x2) = (x[0], x[1]);
                let (s03, c03) = (0.3 * t).sin_cos();
                let (s035, c035) = (0.35 * t).sin_cos();
                let (s04, c04) = (0.4 * t).sin_cos();
                (s04 + 1.0) * x1 * x1
                    + (2.0 * c035 + 0.5) * x2 * x2
                    + (s03 + 0.3) * x1 * (x1 * x1).sin()
                    + s035 * c04
                    + 0.5 * x2 * (x2 * x2 + 0.5 * c03).cos()
                    + s03 * c04 * z * z
            }
        }
    }
}

/// The signal `v(x, t)` that drives the unmodeled block.
#[derive(Debug, Clone, PartialEq)]
pub enum Drive {
    /// `v = gᵀ x`.
    Linear(Vec<f64>),
    /// Paper cases 2–3: `v = x₁ sin 0.2t + x₂`.
    Paper2,
}

impl Drive {
    /// Checks the drive against the plant order `n`.
    pub fn validate(&self, n: usize) -> Result<()> {
        match self {
            Drive::Linear(g) => {
                if g.len() != n {
                    return Err(CoreError::shape(
                        "plant.unmodeled.drive",
                        format!("{n} weights"),
                        format!("{}", g.len()),
                    ));
                }
                check_all_finite("plant.unmodeled.drive", g)
            }
            Drive::Paper2 => {
                if n < 2 {
                    return Err(CoreError::invalid(
                        "plant.unmodeled.drive",
                        "the paper drive v = x1 sin(0.2t) + x2 needs at least 2 states",
                    ));
                }
                Ok(())
            }
        }
    }

    /// `v(x, t)`.
    #[inline]
    pub fn eval(&self, x: &[f64], t: f64) -> f64 {
        match self {
            Drive::Linear(g) => g.iter().zip(x).map(|(a, b)| a * b).sum(),
            Drive::Paper2 => x[0] * (0.2 * t).sin() + x[1],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper1_value() {
        let f = Nonlinearity::Paper1.eval(&[0.5, -1.5], 0.0, 3.0);
        let want = 2.0 * 0.25 + 2.0 * 2.25 + 0.5 * 0.25f64.sin() - 1.5 * 2.25f64.cos();
        assert!((f - want).abs() < 1e-15);
    }

    #[test]
    fn paper2_value() {
        let (x1, x2, z, t) = (0.3f64, -0.7f64, 0.2f64, 1.7f64);
        let want = ((0.4 * t).sin() + 1.0) * x1 * x1
            + (2.0 * (0.35 * t).cos() + 0.5) * x2 * x2
            + ((0.3 * t).sin() + 0.3) * x1 * (x1 * x1).sin()
            + (0.35 * t).sin() * (0.4 * t).cos()
            + 0.5 * x2 * (x2 * x2 + 0.5 * (0.3 * t).cos()).cos()
            + (0.3 * t).sin() * (0.4 * t).cos() * z * z;
        let f = Nonlinearity::Paper2.eval(&[x1, x2], z, t);
        assert!((f - want).abs() < 1e-15);
        let v = Drive::Paper2.eval(&[x1, x2], t);
        assert!((v - (x1 * (0.2 * t).sin() + x2)).abs() < 1e-16);
    }

    #[test]
    fn validation() {
        assert!(Nonlinearity::Linear(vec![1.0]).validate(2).is_err());
        assert!(Nonlinearity::Linear(vec![1.0, f64::NAN])
            .validate(2)
            .is_err());
        assert!(Nonlinearity::Paper1.validate(1).is_err());
        assert!(Drive::Linear(vec![1.0, 2.0, 3.0]).validate(2).is_err());
    }
}
