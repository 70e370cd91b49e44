//! The smooth membership shapes of the MATLAB / fuzzylite families (and the constant),
//! next to the piecewise-linear ones in [`super::mf`].
//!
//! Definitions, with parameters in MATLAB's order (`sig(a, c)(x) = 1 / (1 + e^{-a(x-c)})`):
//!
//! | shape | parameters | `mu(x)` |
//! |---|---|---|
//! | `Gauss2` | `s1, c1, s2, c2` | `g(s1,c1)(x)` for `x < c1` (else 1) times `g(s2,c2)(x)` for `x > c2` (else 1) |
//! | `Bell` | `a, b, c` | `1 / (1 + |(x-c)/a|^{2b})` |
//! | `Sigmoid` | `a, c` | `sig(a, c)(x)` |
//! | `SigmoidDiff` | `a1, c1, a2, c2` | `|sig(a1,c1)(x) - sig(a2,c2)(x)|` |
//! | `SigmoidProd` | `a1, c1, a2, c2` | `sig(a1,c1)(x) * sig(a2,c2)(x)` |
//! | `SShape` | `a, b` | 0, `2t^2`, `1 - 2(1-t)^2`, 1 with `t = (x-a)/(b-a)`, split at `t = 1/2` |
//! | `ZShape` | `a, b` | `1 - SShape(a, b)` |
//! | `PiShape` | `a, b, c, d` | `SShape(a, b)` for `x <= b`, 1 on `[b, c]`, `ZShape(c, d)` for `x >= c` |
//! | `Constant` | `v` | `v` everywhere (`0 <= v <= 1`) |
//!
//! `g(s, c)(x) = exp(-(x-c)^2 / (2 s^2))`.

use crate::error::{check_all_finite, CoreError, Result};

/// A smooth (or constant) membership shape; see the module table for the definitions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// Two-sided Gaussian `[s1, c1, s2, c2]`; `s1, s2 > 0`.
    Gauss2 { s1: f64, c1: f64, s2: f64, c2: f64 },
    /// Generalised bell `[a, b, c]`; `a != 0`, `b > 0`.
    Bell { a: f64, b: f64, c: f64 },
    /// Sigmoid `[a, c]` (slope `a`, inflection `c`).
    Sigmoid { a: f64, c: f64 },
    /// Difference of two sigmoids `[a1, c1, a2, c2]`.
    SigmoidDiff { a1: f64, c1: f64, a2: f64, c2: f64 },
    /// Product of two sigmoids `[a1, c1, a2, c2]`.
    SigmoidProd { a1: f64, c1: f64, a2: f64, c2: f64 },
    /// S curve rising from 0 at `a` to 1 at `b`; `a < b`.
    SShape { a: f64, b: f64 },
    /// Z curve falling from 1 at `a` to 0 at `b`; `a < b`.
    ZShape { a: f64, b: f64 },
    /// Pi curve: S from `a` to `b`, 1 on `[b, c]`, Z from `c` to `d`; `a < b <= c < d`.
    PiShape { a: f64, b: f64, c: f64, d: f64 },
    /// Constant membership `value` in `[0, 1]`.
    Constant { value: f64 },
}

#[inline]
fn gauss(x: f64, s: f64, c: f64) -> f64 {
    let z = (x - c) / s;
    (-0.5 * z * z).exp()
}

#[inline]
fn sig(x: f64, a: f64, c: f64) -> f64 {
    1.0 / (1.0 + (-a * (x - c)).exp())
}

#[inline]
fn s_curve(x: f64, a: f64, b: f64) -> f64 {
    if x <= a {
        0.0
    } else if x >= b {
        1.0
    } else {
        let t = (x - a) / (b - a);
        if t <= 0.5 {
            2.0 * t * t
        } else {
            let u = 1.0 - t;
            1.0 - 2.0 * u * u
        }
    }
}

impl Shape {
    /// Parameters in MATLAB order (the order of the table in the module docs).
    pub fn params(&self) -> Vec<f64> {
        match *self {
            Shape::Gauss2 { s1, c1, s2, c2 } => vec![s1, c1, s2, c2],
            Shape::Bell { a, b, c } => vec![a, b, c],
            Shape::Sigmoid { a, c } => vec![a, c],
            Shape::SigmoidDiff { a1, c1, a2, c2 } | Shape::SigmoidProd { a1, c1, a2, c2 } => {
                vec![a1, c1, a2, c2]
            }
            Shape::SShape { a, b } | Shape::ZShape { a, b } => vec![a, b],
            Shape::PiShape { a, b, c, d } => vec![a, b, c, d],
            Shape::Constant { value } => vec![value],
        }
    }

    /// Builds a validated shape from its MATLAB name (`gauss2mf`, `gbellmf`, `sigmf`,
    /// `dsigmf`, `psigmf`, `smf`, `zmf`, `pimf`, `constant`) and parameters; `None`
    /// when the name is not one of these. Errors name `field`.
    pub fn from_name(field: &str, name: &str, p: &[f64]) -> Option<Result<Self>> {
        let n = match name {
            "gauss2mf" | "dsigmf" | "psigmf" | "pimf" => 4,
            "gbellmf" => 3,
            "sigmf" | "smf" | "zmf" => 2,
            "constant" => 1,
            _ => return None,
        };
        if p.len() != n {
            return Some(Err(CoreError::shape(
                field,
                format!("{n} parameters for a {name}"),
                format!("{}", p.len()),
            )));
        }
        let shape = match name {
            "gauss2mf" => Shape::Gauss2 {
                s1: p[0],
                c1: p[1],
                s2: p[2],
                c2: p[3],
            },
            "gbellmf" => Shape::Bell {
                a: p[0],
                b: p[1],
                c: p[2],
            },
            "sigmf" => Shape::Sigmoid { a: p[0], c: p[1] },
            "dsigmf" => Shape::SigmoidDiff {
                a1: p[0],
                c1: p[1],
                a2: p[2],
                c2: p[3],
            },
            "psigmf" => Shape::SigmoidProd {
                a1: p[0],
                c1: p[1],
                a2: p[2],
                c2: p[3],
            },
            "smf" => Shape::SShape { a: p[0], b: p[1] },
            "zmf" => Shape::ZShape { a: p[0], b: p[1] },
            "pimf" => Shape::PiShape {
                a: p[0],
                b: p[1],
                c: p[2],
                d: p[3],
            },
            _ => Shape::Constant { value: p[0] },
        };
        Some(shape.validate(field).map(|()| shape))
    }

    /// The MATLAB name of the shape.
    pub fn name(&self) -> &'static str {
        match self {
            Shape::Gauss2 { .. } => "gauss2mf",
            Shape::Bell { .. } => "gbellmf",
            Shape::Sigmoid { .. } => "sigmf",
            Shape::SigmoidDiff { .. } => "dsigmf",
            Shape::SigmoidProd { .. } => "psigmf",
            Shape::SShape { .. } => "smf",
            Shape::ZShape { .. } => "zmf",
            Shape::PiShape { .. } => "pimf",
            Shape::Constant { .. } => "constant",
        }
    }

    /// Checks finiteness (`field[i]`) and the constraints of the table.
    pub fn validate(&self, field: &str) -> Result<()> {
        check_all_finite(field, &self.params())?;
        let bad = |what: &str| {
            Err(CoreError::invalid(
                field,
                format!("{}: {what}", self.name()),
            ))
        };
        match *self {
            Shape::Gauss2 { s1, s2, .. } if !(s1 > 0.0 && s2 > 0.0) => bad("needs s1, s2 > 0"),
            Shape::Bell { a, b, .. } if a == 0.0 || b <= 0.0 => bad("needs a != 0 and b > 0"),
            Shape::SShape { a, b } | Shape::ZShape { a, b } if a >= b => bad("needs a < b"),
            Shape::PiShape { a, b, c, d } if !(a < b && b <= c && c < d) => {
                bad("needs a < b <= c < d")
            }
            Shape::Constant { value } if !(0.0..=1.0).contains(&value) => {
                bad("needs 0 <= value <= 1")
            }
            _ => Ok(()),
        }
    }

    /// Membership degree at `x` (not NaN; callers screen NaN out).
    #[inline]
    pub fn eval(&self, x: f64) -> f64 {
        match *self {
            Shape::Gauss2 { s1, c1, s2, c2 } => {
                let left = if x < c1 { gauss(x, s1, c1) } else { 1.0 };
                let right = if x > c2 { gauss(x, s2, c2) } else { 1.0 };
                left * right
            }
            Shape::Bell { a, b, c } => 1.0 / (1.0 + ((x - c) / a).abs().powf(2.0 * b)),
            Shape::Sigmoid { a, c } => sig(x, a, c),
            Shape::SigmoidDiff { a1, c1, a2, c2 } => (sig(x, a1, c1) - sig(x, a2, c2)).abs(),
            Shape::SigmoidProd { a1, c1, a2, c2 } => sig(x, a1, c1) * sig(x, a2, c2),
            Shape::SShape { a, b } => s_curve(x, a, b),
            Shape::ZShape { a, b } => 1.0 - s_curve(x, a, b),
            Shape::PiShape { a, b, c, d } => {
                if x <= b {
                    s_curve(x, a, b)
                } else if x >= c {
                    1.0 - s_curve(x, c, d)
                } else {
                    1.0
                }
            }
            Shape::Constant { value } => value,
        }
    }

    /// A representative point of maximal membership (used by the weighted average).
    pub fn peak(&self) -> f64 {
        match *self {
            Shape::Gauss2 { c1, c2, .. } => 0.5 * (c1 + c2),
            Shape::Bell { c, .. } => c,
            Shape::Sigmoid { a, .. } => {
                if a >= 0.0 {
                    f64::INFINITY
                } else {
                    f64::NEG_INFINITY
                }
            }
            Shape::SigmoidDiff { c1, c2, .. } | Shape::SigmoidProd { c1, c2, .. } => {
                0.5 * (c1 + c2)
            }
            Shape::SShape { .. } => f64::INFINITY,
            Shape::ZShape { .. } => f64::NEG_INFINITY,
            Shape::PiShape { b, c, .. } => 0.5 * (b + c),
            Shape::Constant { .. } => f64::NAN,
        }
    }

    /// Points where the shape is not smooth (a kink or a switch of formula), for the
    /// quadrature to split at; `(points, count)`.
    pub fn kinks(&self) -> ([f64; 4], usize) {
        match *self {
            Shape::Gauss2 { c1, c2, .. } => ([c1, c2, 0.0, 0.0], 2),
            Shape::Bell { c, .. } => ([c, 0.0, 0.0, 0.0], 1),
            Shape::SigmoidDiff { c1, c2, .. } => ([c1, c2, 0.0, 0.0], 2),
            Shape::SShape { a, b } | Shape::ZShape { a, b } => ([a, 0.5 * (a + b), b, 0.0], 3),
            Shape::PiShape { a, b, c, d } => ([a, b, c, d], 4),
            _ => ([0.0; 4], 0),
        }
    }
}
