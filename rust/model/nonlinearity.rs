//! The unknown nonlinearity `f(x, z, t)` of the plant and the signal `v(x, t)` that drives
//! the unmodeled dynamics (docs/MODEL.md §1).
//!
//! Both are closed enums dispatched once per right-hand-side evaluation; a `match` on a
//! small enum costs next to nothing against the trigonometry inside. Besides the built-in
//! paper kinds, either can be a compiled expression ([`crate::expr`]).
//!
//! **What `u` means in `f(x, z, t, u)`.** It is the input the plant actually receives,
//! `W{u}` in docs/MODEL.md §1 (the `w_in` of [`crate::integrate::closed_loop::ClosedLoop::slow_rhs`]): the lag
//! state `ua` for a lag channel, `g (u_ad − kmᵀx)` for a static gain, and
//! `u_ad − kmᵀx` for the identity channel. So `f = -0.3*u` models a 30 % loss of actuator
//! effectiveness whatever the channel.

use crate::error::{check_all_finite, CoreError, Result};
use crate::expr::Expr;
use crate::num::trig;

/// Field names used in errors (they match the Python scenario and the TOML keys).
const F_FIELD: &str = "plant.nonlinearity";
const V_FIELD: &str = "plant.unmodeled.drive";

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
    /// A compiled expression of `x1..xn, z, t, u` ([`crate::expr::Context::Plant`]).
    Expr(Box<Expr>),
}

impl Nonlinearity {
    /// Checks the nonlinearity against the plant order `n`.
    pub fn validate(&self, n: usize) -> Result<()> {
        match self {
            Nonlinearity::Zero => Ok(()),
            Nonlinearity::Linear(w) => {
                if w.len() != n {
                    return Err(CoreError::shape(
                        F_FIELD,
                        format!("{n} weights"),
                        format!("{}", w.len()),
                    ));
                }
                check_all_finite(F_FIELD, w)
            }
            Nonlinearity::Paper1 | Nonlinearity::Paper2 => {
                if n < 2 {
                    return Err(CoreError::invalid(
                        F_FIELD,
                        "the paper nonlinearities need at least 2 states (x1, x2)",
                    ));
                }
                Ok(())
            }
            Nonlinearity::Expr(e) => e.check_order(n, F_FIELD),
        }
    }

    /// Whether the nonlinearity reads the unmodeled output `z`.
    pub fn uses_z(&self) -> bool {
        match self {
            Nonlinearity::Paper2 => true,
            Nonlinearity::Expr(e) => e.uses_z(),
            _ => false,
        }
    }

    /// `f(x, z, t, u)`, with `u` the input the plant receives (see the module docs); the
    /// built-in kinds ignore it.
    #[inline]
    pub fn eval(&self, x: &[f64], z: f64, t: f64, u: f64) -> f64 {
        match self {
            Nonlinearity::Zero => 0.0,
            Nonlinearity::Linear(w) => w.iter().zip(x).map(|(a, b)| a * b).sum(),
            Nonlinearity::Paper1 => {
                let (x1, x2) = (x[0], x[1]);
                let (s1, c2) = (trig::sin(x1 * x1), trig::cos(x2 * x2));
                2.0 * x1 * x1 + 2.0 * x2 * x2 + x1 * s1 + x2 * c2
            }
            Nonlinearity::Paper2 => {
                let (x1, x2) = (x[0], x[1]);
                let (s03, c03) = trig::sin_cos(0.3 * t);
                let (s035, c035) = trig::sin_cos(0.35 * t);
                let (s04, c04) = trig::sin_cos(0.4 * t);
                (s04 + 1.0) * x1 * x1
                    + (2.0 * c035 + 0.5) * x2 * x2
                    + (s03 + 0.3) * x1 * trig::sin(x1 * x1)
                    + s035 * c04
                    + 0.5 * x2 * trig::cos(x2 * x2 + 0.5 * c03)
                    + s03 * c04 * z * z
            }
            Nonlinearity::Expr(e) => e.eval(x, z, t, u),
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
    /// A compiled expression of `x1..xn, t` ([`crate::expr::Context::Drive`]).
    Expr(Box<Expr>),
}

impl Drive {
    /// Checks the drive against the plant order `n`.
    pub fn validate(&self, n: usize) -> Result<()> {
        match self {
            Drive::Linear(g) => {
                if g.len() != n {
                    return Err(CoreError::shape(
                        V_FIELD,
                        format!("{n} weights"),
                        format!("{}", g.len()),
                    ));
                }
                check_all_finite(V_FIELD, g)
            }
            Drive::Expr(e) => e.check_order(n, V_FIELD),
            Drive::Paper2 => {
                if n < 2 {
                    return Err(CoreError::invalid(
                        V_FIELD,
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
            Drive::Paper2 => x[0] * trig::sin(0.2 * t) + x[1],
            Drive::Expr(e) => e.eval(x, 0.0, t, 0.0),
        }
    }
}

/// Paper case 1 as an expression (same value as [`Nonlinearity::Paper1`] to rounding).
pub const PAPER1_EXPR: &str = "2*x1^2 + 2*x2^2 + x1*sin(x1^2) + x2*cos(x2^2)";

/// Paper cases 2–3 as an expression (same value as [`Nonlinearity::Paper2`] to rounding).
pub const PAPER2_EXPR: &str = "(sin(0.4*t) + 1)*x1^2 + (2*cos(0.35*t) + 0.5)*x2^2 \
    + (sin(0.3*t) + 0.3)*x1*sin(x1^2) + sin(0.35*t)*cos(0.4*t) \
    + 0.5*x2*cos(x2^2 + 0.5*cos(0.3*t)) + sin(0.3*t)*cos(0.4*t)*z^2";

/// The paper's drive `v = x1 sin(0.2t) + x2` as an expression (bit-identical).
pub const PAPER2_DRIVE_EXPR: &str = "x1*sin(0.2*t) + x2";

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::Context;

    #[test]
    fn paper1_value() {
        let f = Nonlinearity::Paper1.eval(&[0.5, -1.5], 0.0, 3.0, 0.0);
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
        let f = Nonlinearity::Paper2.eval(&[x1, x2], z, t, 0.0);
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
        let f = |s: &str| Nonlinearity::Expr(Box::new(Expr::parse(s, Context::Plant).unwrap()));
        assert!(f("x1 + x3").validate(2).is_err());
        assert!(f("x1 + x3").validate(3).is_ok());
        assert!(f("z^2").uses_z() && !f("x1").uses_z());
    }

    /// The paper nonlinearities written as expressions agree with the built-ins.
    #[test]
    fn paper_expressions_match_builtins() {
        let f1 = Expr::parse(PAPER1_EXPR, Context::Plant).unwrap();
        let f2 = Expr::parse(PAPER2_EXPR, Context::Plant).unwrap();
        let v2 = Expr::parse(PAPER2_DRIVE_EXPR, Context::Drive).unwrap();
        for i in 0..500 {
            let s = i as f64 * 0.37;
            let (x1, x2, z, t) = (s.sin() * 2.0, (1.3 * s).cos() * 3.0, (0.7 * s).sin(), s);
            let x = [x1, x2];
            let close = |a: f64, b: f64| (a - b).abs() <= 4.0 * f64::EPSILON * (1.0 + b.abs());
            assert!(close(
                f1.eval(&x, z, t, 0.0),
                Nonlinearity::Paper1.eval(&x, z, t, 0.0)
            ));
            assert!(close(
                f2.eval(&x, z, t, 0.0),
                Nonlinearity::Paper2.eval(&x, z, t, 0.0)
            ));
            assert_eq!(v2.eval(&x, 0.0, t, 0.0), Drive::Paper2.eval(&x, t));
        }
    }
}
