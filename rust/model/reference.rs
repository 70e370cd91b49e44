//! The reference signal `r(t)` and its exact derivative `ṙ(t)` (the fuzzy schedule needs
//! `ė = ṙ − c ẋ`, so every kind carries an exact rate: analytic, symbolic, or the
//! derivative of the interpolant).

use crate::error::{check_all_finite, check_finite, check_positive, CoreError, Result, G};
use crate::expr::Expr;
use crate::num::trig;

/// A reference signal with an exact derivative.
#[derive(Debug, Clone, PartialEq)]
pub enum Reference {
    /// `r = offset + amplitude · cos(omega·t + phase)`; omega in rad/s, phase in rad.
    Cosine {
        amplitude: f64,
        omega: f64,
        phase: f64,
        offset: f64,
    },
    /// `r = offset + amplitude · sin(omega·t + phase)`.
    Sine {
        amplitude: f64,
        omega: f64,
        phase: f64,
        offset: f64,
    },
    /// `r = value` for `t ≥ start`, 0 before; `ṙ = 0` (the jump itself carries no rate).
    Step { value: f64, start: f64 },
    /// A smoothed square wave `offset ± amplitude` of period `period` (s): `+` on the
    /// first half period, `−` on the second. Each switch at `t = k·period/2` (k ≥ 1) is a
    /// raised-cosine ramp lasting `rise` s (0 → 100 %; the 10–90 % time is 0.59·rise),
    /// so `r` is C¹ and `ṙ` is exact. `0 < rise ≤ period/2`.
    Square {
        amplitude: f64,
        period: f64,
        rise: f64,
        offset: f64,
    },
    /// The sum of several references (and of their rates).
    Sum(Vec<Reference>),
    /// `r(t)` and `ṙ(t)` as compiled expressions of `t` (`dr` derived symbolically from
    /// `r`, or given).
    Expr { r: Box<Expr>, dr: Box<Expr> },
    /// Samples `(t_i, r_i)`, interpolated; see [`Sampled`].
    Sampled(Box<Sampled>),
}

/// How sampled data are interpolated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interpolation {
    /// Piecewise linear; `ṙ` is the slope of the segment (right-continuous at samples).
    Linear,
    /// Monotone piecewise-cubic Hermite (Fritsch–Carlson, the knot slopes of SciPy's
    /// `PchipInterpolator`): C¹, no overshoot between samples; `ṙ` is exact for it.
    Pchip,
}

/// Sampled reference data with precomputed knot slopes.
#[derive(Debug, Clone, PartialEq)]
pub struct Sampled {
    pub t: Vec<f64>,
    pub r: Vec<f64>,
    pub interpolation: Interpolation,
    /// Knot derivatives (PCHIP) or segment slopes (linear, one per segment).
    d: Vec<f64>,
}

fn sgn(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// SciPy's one-sided three-point estimate at an end, made shape-preserving.
fn pchip_end(h0: f64, h1: f64, m0: f64, m1: f64) -> f64 {
    let mut d = ((2.0 * h0 + h1) * m0 - h0 * m1) / (h0 + h1);
    if sgn(d) != sgn(m0) {
        d = 0.0;
    }
    if sgn(m0) != sgn(m1) && d.abs() > 3.0 * m0.abs() {
        d = 3.0 * m0;
    }
    d
}

/// Most samples of a sampled reference: with its slopes and rates it then holds about
/// 400 MB, far more than any measured signal needs (one sample per tick of a 2e6-step run
/// is 16 MB).
pub const MAX_SAMPLED_POINTS: usize = 10_000_000;

impl Sampled {
    /// Validates the samples (`field` names them in errors) and precomputes the slopes.
    pub fn new(
        field: &str,
        t: Vec<f64>,
        r: Vec<f64>,
        interpolation: Interpolation,
    ) -> Result<Self> {
        let tf = format!("{field}.times");
        let rf = format!("{field}.values");
        if t.len() > MAX_SAMPLED_POINTS {
            return Err(CoreError::OutOfRange {
                field: tf,
                value: t.len() as f64,
                allowed: format!("at most {MAX_SAMPLED_POINTS} samples"),
            });
        }
        if t.len() < 2 {
            return Err(CoreError::shape(
                &tf,
                "at least 2 samples",
                format!("{}", t.len()),
            ));
        }
        if r.len() != t.len() {
            return Err(CoreError::shape(
                &rf,
                format!("{} values (one per time)", t.len()),
                format!("{}", r.len()),
            ));
        }
        check_all_finite(&tf, &t)?;
        check_all_finite(&rf, &r)?;
        if let Some(i) = t.windows(2).position(|w| !(w[1] > w[0])) {
            return Err(CoreError::invalid(
                format!("{tf}[{}]", i + 1),
                format!(
                    "times must increase strictly ({} after {})",
                    G(t[i + 1]),
                    G(t[i])
                ),
            ));
        }
        let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        let m: Vec<f64> = r
            .windows(2)
            .zip(&h)
            .map(|(w, h)| (w[1] - w[0]) / h)
            .collect();
        let d = match interpolation {
            Interpolation::Linear => m,
            Interpolation::Pchip if t.len() == 2 => vec![m[0], m[0]],
            Interpolation::Pchip => {
                let n = t.len();
                let mut d = vec![0.0; n];
                for k in 1..n - 1 {
                    let (m0, m1) = (m[k - 1], m[k]);
                    if sgn(m0) != sgn(m1) || m0 == 0.0 || m1 == 0.0 {
                        continue;
                    }
                    let w1 = 2.0 * h[k] + h[k - 1];
                    let w2 = h[k] + 2.0 * h[k - 1];
                    d[k] = (w1 + w2) / (w1 / m0 + w2 / m1);
                }
                d[0] = pchip_end(h[0], h[1], m[0], m[1]);
                d[n - 1] = pchip_end(h[n - 2], h[n - 3], m[n - 2], m[n - 3]);
                d
            }
        };
        Ok(Sampled {
            t,
            r,
            interpolation,
            d,
        })
    }

    /// `(r, ṙ)` of the interpolant; held constant (rate 0) outside the samples.
    #[inline]
    pub fn eval(&self, t: f64) -> (f64, f64) {
        let n = self.t.len();
        if t <= self.t[0] {
            return (self.r[0], if t == self.t[0] { self.d[0] } else { 0.0 });
        }
        if t >= self.t[n - 1] {
            let last = match self.interpolation {
                Interpolation::Linear => self.d[n - 2],
                Interpolation::Pchip => self.d[n - 1],
            };
            return (self.r[n - 1], if t == self.t[n - 1] { last } else { 0.0 });
        }
        let i = self.t.partition_point(|&ti| ti <= t) - 1;
        let h = self.t[i + 1] - self.t[i];
        let s = (t - self.t[i]) / h;
        let (r0, r1) = (self.r[i], self.r[i + 1]);
        match self.interpolation {
            Interpolation::Linear => (r0 + (r1 - r0) * s, self.d[i]),
            Interpolation::Pchip => {
                let (d0, d1) = (self.d[i], self.d[i + 1]);
                let (s2, s3) = (s * s, s * s * s);
                let r = (2.0 * s3 - 3.0 * s2 + 1.0) * r0
                    + (s3 - 2.0 * s2 + s) * h * d0
                    + (3.0 * s2 - 2.0 * s3) * r1
                    + (s3 - s2) * h * d1;
                let dr = (6.0 * s2 - 6.0 * s) / h * (r0 - r1)
                    + (3.0 * s2 - 4.0 * s + 1.0) * d0
                    + (3.0 * s2 - 2.0 * s) * d1;
                (r, dr)
            }
        }
    }
}

impl Reference {
    /// Times at which the signal jumps (steps, also inside sums), where an integrator
    /// that assumes smooth inputs should restart carefully.
    /// The left limit `(r(t⁻), ṙ(t⁻))`: equal to [`Reference::eval`] except exactly at a
    /// jump, where it is the value just before it. An integrator step that ends on a
    /// jump must not see the new value yet.
    pub fn eval_left(&self, t: f64) -> (f64, f64) {
        match self {
            Reference::Step { value, start } => (if t > *start { *value } else { 0.0 }, 0.0),
            Reference::Sum(parts) => parts.iter().fold((0.0, 0.0), |(r, d), p| {
                let (pr, pd) = p.eval_left(t);
                (r + pr, d + pd)
            }),
            _ => self.eval(t),
        }
    }

    pub fn jump_times(&self) -> Vec<f64> {
        match self {
            Reference::Step { start, .. } => vec![*start],
            Reference::Sum(parts) => parts.iter().flat_map(Reference::jump_times).collect(),
            _ => Vec::new(),
        }
    }

    /// The paper's reference `cos(0.5 t)`.
    pub fn paper() -> Self {
        Reference::Cosine {
            amplitude: 1.0,
            omega: 0.5,
            phase: 0.0,
            offset: 0.0,
        }
    }

    /// Checks every parameter (field names start with `"reference"`).
    pub fn validate(&self) -> Result<()> {
        self.validate_at("reference")
    }

    fn validate_at(&self, path: &str) -> Result<()> {
        let f = |name: &str| format!("{path}.{name}");
        match self {
            Reference::Cosine {
                amplitude,
                omega,
                phase,
                offset,
            }
            | Reference::Sine {
                amplitude,
                omega,
                phase,
                offset,
            } => {
                check_finite(&f("amplitude"), *amplitude)?;
                check_finite(&f("phase"), *phase)?;
                check_finite(&f("offset"), *offset)?;
                if *omega != 0.0 {
                    check_positive(&f("omega"), *omega)?;
                }
                Ok(())
            }
            Reference::Step { value, start } => {
                check_finite(&f("value"), *value)?;
                check_finite(&f("start"), *start)
            }
            Reference::Square {
                amplitude,
                period,
                rise,
                offset,
            } => {
                check_finite(&f("amplitude"), *amplitude)?;
                check_finite(&f("offset"), *offset)?;
                check_positive(&f("period"), *period)?;
                check_positive(&f("rise"), *rise)?;
                if *rise > 0.5 * period {
                    return Err(CoreError::OutOfRange {
                        field: f("rise"),
                        value: *rise,
                        allowed: format!("(0, period/2 = {}]", G(0.5 * period)),
                    });
                }
                Ok(())
            }
            Reference::Sum(terms) => {
                if terms.is_empty() {
                    return Err(CoreError::invalid(
                        f("terms"),
                        "a sum needs at least one term",
                    ));
                }
                for (i, term) in terms.iter().enumerate() {
                    term.validate_at(&format!("{path}.terms[{i}]"))?;
                }
                Ok(())
            }
            Reference::Expr { .. } | Reference::Sampled(_) => Ok(()),
        }
    }

    /// Checks that sampled data cover the run `[0, t_end]` (nothing is extrapolated).
    pub fn check_covers(&self, t_end: f64) -> Result<()> {
        self.covers_at("reference", t_end)
    }

    fn covers_at(&self, path: &str, t_end: f64) -> Result<()> {
        match self {
            Reference::Sampled(s) => {
                let (a, b) = (s.t[0], s.t[s.t.len() - 1]);
                let slack = 1e-9 * t_end.abs().max(1.0);
                if a > slack || b < t_end - slack {
                    return Err(CoreError::invalid(
                        format!("{path}.times"),
                        format!(
                            "the samples cover [{}, {}] s but the run needs [0, {}] s",
                            G(a),
                            G(b),
                            G(t_end)
                        ),
                    ));
                }
                Ok(())
            }
            Reference::Sum(terms) => terms
                .iter()
                .enumerate()
                .try_for_each(|(i, term)| term.covers_at(&format!("{path}.terms[{i}]"), t_end)),
            _ => Ok(()),
        }
    }

    /// `(r(t), ṙ(t))`.
    #[inline]
    pub fn eval(&self, t: f64) -> (f64, f64) {
        match self {
            Reference::Cosine {
                amplitude,
                omega,
                phase,
                offset,
            } => {
                let (s, c) = trig::sin_cos(omega * t + phase);
                (offset + amplitude * c, -amplitude * omega * s)
            }
            Reference::Sine {
                amplitude,
                omega,
                phase,
                offset,
            } => {
                let (s, c) = trig::sin_cos(omega * t + phase);
                (offset + amplitude * s, amplitude * omega * c)
            }
            Reference::Step { value, start } => (if t >= *start { *value } else { 0.0 }, 0.0),
            Reference::Square {
                amplitude,
                period,
                rise,
                offset,
            } => {
                let (w, dw) = square_wave(t, *period, *rise);
                (offset + amplitude * w, amplitude * dw)
            }
            Reference::Sum(terms) => terms.iter().fold((0.0, 0.0), |(r, dr), term| {
                let (a, b) = term.eval(t);
                (r + a, dr + b)
            }),
            Reference::Expr { r, dr } => (r.eval_t(t), dr.eval_t(t)),
            Reference::Sampled(s) => s.eval(t),
        }
    }
}

/// The unit smoothed square wave of [`Reference::Square`] and its rate.
fn square_wave(t: f64, period: f64, rise: f64) -> (f64, f64) {
    let half = 0.5 * period;
    let k = (t / half).floor();
    if k < 1.0 {
        return (1.0, 0.0);
    }
    let into = (t - k * half).max(0.0);
    // After an even number of switches the wave is high again.
    let new = if k % 2.0 == 0.0 { 1.0 } else { -1.0 };
    if into >= rise {
        return (new, 0.0);
    }
    let a = std::f64::consts::PI * into / rise;
    let (s, c) = trig::sin_cos(a);
    // From -new to new along (1 − cos)/2.
    (
        -new + new * (1.0 - c),
        new * std::f64::consts::PI / rise * s,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::Context;

    fn check_rate(r: &Reference, ts: &[f64]) {
        let h = 1e-6;
        for &t in ts {
            let (_, dr) = r.eval(t);
            let fd = (r.eval(t + h).0 - r.eval(t - h).0) / (2.0 * h);
            assert!(
                (dr - fd).abs() < 1e-6 * (1.0 + dr.abs()),
                "{r:?} at {t}: {dr} vs {fd}"
            );
        }
    }

    #[test]
    fn cosine_derivative_matches_difference() {
        let r = Reference::Cosine {
            amplitude: 2.0,
            omega: 0.7,
            phase: 0.3,
            offset: 1.0,
        };
        check_rate(&r, &[0.0, 1.3, 7.9]);
        assert_eq!(Reference::paper().eval(0.0), (1.0, -0.0));
    }

    #[test]
    fn sine_square_sum_rates() {
        let sine = Reference::Sine {
            amplitude: 1.5,
            omega: 2.0,
            phase: -0.2,
            offset: 0.1,
        };
        check_rate(&sine, &[0.0, 0.4, 3.3]);
        let sq = Reference::Square {
            amplitude: 2.0,
            period: 4.0,
            rise: 0.5,
            offset: 1.0,
        };
        assert_eq!(sq.eval(0.0), (3.0, 0.0));
        assert_eq!(sq.eval(1.9), (3.0, 0.0));
        assert_eq!(sq.eval(3.0), (-1.0, 0.0));
        assert_eq!(sq.eval(4.6), (3.0, 0.0));
        let mid = sq.eval(2.25);
        assert!((mid.0 - 1.0).abs() < 1e-12 && mid.1 < 0.0);
        check_rate(&sq, &[2.1, 2.3, 2.45, 4.05, 4.4, 6.2]);
        let sum = Reference::Sum(vec![sine.clone(), sq.clone()]);
        let (a, b) = (sine.eval(2.2), sq.eval(2.2));
        assert_eq!(sum.eval(2.2), (a.0 + b.0, a.1 + b.1));
        assert!(Reference::Square {
            amplitude: 1.0,
            period: 1.0,
            rise: 0.6,
            offset: 0.0
        }
        .validate()
        .is_err());
        let bad = Reference::Sum(vec![Reference::Step {
            value: f64::NAN,
            start: 0.0,
        }]);
        assert_eq!(
            bad.validate().unwrap_err().field(),
            Some("reference.terms[0].value")
        );
    }

    #[test]
    fn expression_reference() {
        let r = Expr::parse("0.5*sin(2*t) + t^2/10", Context::Reference).unwrap();
        let dr = r.derivative_t().unwrap();
        let re = Reference::Expr {
            r: Box::new(r),
            dr: Box::new(dr),
        };
        check_rate(&re, &[0.0, 0.5, 2.0]);
    }

    #[test]
    fn sampled_linear_and_pchip() {
        let t = vec![0.0, 1.0, 2.5, 3.0, 5.0];
        let r = vec![0.0, 1.0, 1.0, 0.5, 2.0];
        let lin = Sampled::new("reference", t.clone(), r.clone(), Interpolation::Linear).unwrap();
        assert_eq!(lin.eval(0.5), (0.5, 1.0));
        assert_eq!(lin.eval(2.75), (0.75, -1.0));
        let p = Reference::Sampled(Box::new(
            Sampled::new("reference", t.clone(), r.clone(), Interpolation::Pchip).unwrap(),
        ));
        for (ti, ri) in t.iter().zip(&r) {
            assert!((p.eval(*ti).0 - ri).abs() < 1e-15);
        }
        // Flat between equal samples: no overshoot.
        for i in 0..=20 {
            let tt = 1.0 + 1.5 * i as f64 / 20.0;
            assert!((p.eval(tt).0 - 1.0).abs() < 1e-15);
        }
        check_rate(&p, &[0.3, 1.7, 2.7, 4.1]);
        assert!(p.check_covers(5.0).is_ok());
        assert_eq!(
            p.check_covers(6.0).unwrap_err().field(),
            Some("reference.times")
        );
        let e = Sampled::new(
            "reference",
            vec![0.0, 1.0, 1.0],
            vec![0.0; 3],
            Interpolation::Linear,
        );
        assert_eq!(e.unwrap_err().field(), Some("reference.times[2]"));
        let e = Sampled::new(
            "reference",
            vec![0.0, 1.0],
            vec![0.0; 3],
            Interpolation::Linear,
        );
        assert_eq!(e.unwrap_err().field(), Some("reference.values"));
    }
}
