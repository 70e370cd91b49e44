//! The external disturbance `d(t)` at the plant (`plant.disturbance`, docs/MODEL.md §1):
//! `ẋ = A x + b (W{u} + f + d(t))`, or `ẋ = A x + b (W{u} + f) + e_d d(t)` when an
//! unmatched direction `e_d` is given.
//!
//! `d` is a pure function of `t`, evaluated exactly at every point an integrator asks for;
//! the only discontinuity a shape has (the step) is reported by [`Disturbance::jump_times`]
//! so that the multirate scheme treats it like a jump of the reference.

use super::reference::{Interpolation, Sampled};
use crate::error::{check_all_finite, check_finite, CoreError, Result};
use crate::expr::Expr;
use crate::num::{trig, MAX_N};

/// The time course of `d(t)`.
#[derive(Debug, Clone, PartialEq)]
pub enum DisturbanceShape {
    /// `amplitude` for `t ≥ start` (s), 0 before.
    Step { amplitude: f64, start: f64 },
    /// `amplitude · sin(frequency·t + phase)`, `frequency` in rad/s.
    Sine {
        amplitude: f64,
        frequency: f64,
        phase: f64,
    },
    /// `amplitude · sin φ(t)` with the instantaneous frequency `φ̇` swept linearly from
    /// `frequency` to `frequency_end` (rad/s) over `[0, duration]` s and held after.
    Chirp {
        amplitude: f64,
        frequency: f64,
        frequency_end: f64,
        duration: f64,
    },
    /// A compiled expression of `t` (docs/EXPRESSIONS.md).
    Expr(Box<Expr>),
    /// A table `(t_i, d_i)` read by linear interpolation, held outside it.
    Table(Box<Sampled>),
}

/// A validated disturbance: its shape and the direction it enters through.
#[derive(Debug, Clone, PartialEq)]
pub struct Disturbance {
    pub shape: DisturbanceShape,
    /// The unmatched direction `e_d` (length n); `None`: matched, through `b`.
    pub direction: Option<[f64; MAX_N]>,
}

/// `plant.disturbance` as given: the shape and an optional direction of any length
/// (checked against the plant order by [`DisturbanceSpec::build`]).
#[derive(Debug, Clone, PartialEq)]
pub struct DisturbanceSpec {
    pub shape: DisturbanceShape,
    pub direction: Option<Vec<f64>>,
}

const FIELD: &str = "plant.disturbance";

fn finite(name: &str, v: f64) -> Result<()> {
    check_finite(&format!("{FIELD}.{name}"), v)
}

fn at_least(name: &str, v: f64, low: f64, strict: bool) -> Result<()> {
    finite(name, v)?;
    if (strict && !(v > low)) || !(v >= low) {
        return Err(CoreError::OutOfRange {
            field: format!("{FIELD}.{name}"),
            value: v,
            allowed: format!("{} {low}", if strict { ">" } else { ">=" }),
        });
    }
    Ok(())
}

impl DisturbanceSpec {
    /// Validates the spec for a plant of order `n`; errors name `plant.disturbance.<key>`.
    pub fn build(&self, n: usize) -> Result<Disturbance> {
        match &self.shape {
            DisturbanceShape::Step { amplitude, start } => {
                finite("amplitude", *amplitude)?;
                at_least("start", *start, 0.0, false)?;
            }
            DisturbanceShape::Sine {
                amplitude,
                frequency,
                phase,
            } => {
                finite("amplitude", *amplitude)?;
                at_least("frequency", *frequency, 0.0, false)?;
                finite("phase", *phase)?;
            }
            DisturbanceShape::Chirp {
                amplitude,
                frequency,
                frequency_end,
                duration,
            } => {
                finite("amplitude", *amplitude)?;
                at_least("frequency", *frequency, 0.0, false)?;
                at_least("frequency_end", *frequency_end, 0.0, false)?;
                at_least("duration", *duration, 0.0, true)?;
            }
            DisturbanceShape::Expr(_) => {}
            DisturbanceShape::Table(s) => {
                if s.interpolation != Interpolation::Linear {
                    return Err(CoreError::invalid(FIELD, "a table is read linearly"));
                }
            }
        }
        let direction = match &self.direction {
            None => None,
            Some(v) => {
                let field = format!("{FIELD}.direction");
                if v.len() != n {
                    return Err(CoreError::shape(
                        &field,
                        format!("{n} entries (one per state)"),
                        format!("{}", v.len()),
                    ));
                }
                check_all_finite(&field, v)?;
                let mut d = [0.0; MAX_N];
                d[..n].copy_from_slice(v);
                Some(d)
            }
        };
        Ok(Disturbance {
            shape: self.shape.clone(),
            direction,
        })
    }
}

impl Disturbance {
    /// `d(t)`.
    #[inline]
    pub fn eval(&self, t: f64) -> f64 {
        match &self.shape {
            DisturbanceShape::Step { amplitude, start } => {
                if t >= *start {
                    *amplitude
                } else {
                    0.0
                }
            }
            DisturbanceShape::Sine {
                amplitude,
                frequency,
                phase,
            } => amplitude * trig::sin(frequency * t + phase),
            DisturbanceShape::Chirp {
                amplitude,
                frequency,
                frequency_end,
                duration,
            } => {
                let sweep = (frequency_end - frequency) / duration;
                let tc = t.min(*duration);
                // φ(t) = ω₀ t + ½ (ω₁ − ω₀) t²/T up to T, then advancing at ω₁.
                let phi = frequency * tc + 0.5 * sweep * tc * tc + frequency_end * (t - tc);
                amplitude * trig::sin(phi)
            }
            DisturbanceShape::Expr(e) => e.eval_t(t),
            DisturbanceShape::Table(s) => s.eval(t).0,
        }
    }

    /// Times in `(0, ∞)` at which `d` jumps (the multirate scheme steps carefully there).
    pub fn jump_times(&self) -> Vec<f64> {
        match &self.shape {
            DisturbanceShape::Step { start, .. } if *start > 0.0 => vec![*start],
            _ => Vec::new(),
        }
    }

    /// Adds the disturbance's contribution `dir · d(t)` to the plant rate `dx[..n]`, with
    /// `b` the matched direction.
    #[inline]
    pub fn add_to(&self, t: f64, b: &[f64], dx: &mut [f64]) {
        let d = self.eval(t);
        let dir = self.direction.as_ref().map_or(b, |v| &v[..]);
        for (r, e) in dx.iter_mut().zip(dir) {
            *r += e * d;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::Context;

    fn spec(shape: DisturbanceShape) -> DisturbanceSpec {
        DisturbanceSpec {
            shape,
            direction: None,
        }
    }

    /// The chirp's phase is the integral of its linear frequency sweep (closed form).
    #[test]
    fn chirp_matches_its_phase() {
        let d = spec(DisturbanceShape::Chirp {
            amplitude: 2.0,
            frequency: 1.0,
            frequency_end: 5.0,
            duration: 4.0,
        })
        .build(2)
        .unwrap();
        for t in [0.0, 0.3, 2.0, 3.9, 4.0, 6.5] {
            let phi = if t <= 4.0 {
                t + 0.5 * t * t
            } else {
                4.0 + 8.0 + 5.0 * (t - 4.0)
            };
            assert!((d.eval(t) - 2.0 * phi.sin()).abs() < 1e-13, "t = {t}");
        }
    }

    #[test]
    fn shapes_and_direction() {
        let step = spec(DisturbanceShape::Step {
            amplitude: 0.5,
            start: 1.0,
        })
        .build(2)
        .unwrap();
        assert_eq!((step.eval(0.999), step.eval(1.0)), (0.0, 0.5));
        assert_eq!(step.jump_times(), vec![1.0]);
        let e = Expr::parse("0.2*t", Context::Disturbance).unwrap();
        let mut d = spec(DisturbanceShape::Expr(Box::new(e))).build(2).unwrap();
        d.direction = Some([1.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let mut dx = [0.0, 0.0];
        d.add_to(2.0, &[0.0, 1.0], &mut dx);
        assert!((dx[0] - 0.4).abs() < 1e-15 && (dx[1] + 0.4).abs() < 1e-15);
        let table = Sampled::new(FIELD, vec![0.0, 2.0], vec![1.0, 3.0], Interpolation::Linear);
        let d = spec(DisturbanceShape::Table(Box::new(table.unwrap())))
            .build(2)
            .unwrap();
        assert_eq!((d.eval(1.0), d.eval(5.0)), (2.0, 3.0));
    }

    #[test]
    fn bad_values_name_their_key() {
        let bad = DisturbanceSpec {
            shape: DisturbanceShape::Step {
                amplitude: 1.0,
                start: 0.0,
            },
            direction: Some(vec![1.0]),
        };
        assert_eq!(
            bad.build(2).unwrap_err().field(),
            Some("plant.disturbance.direction")
        );
        let chirp = spec(DisturbanceShape::Chirp {
            amplitude: 1.0,
            frequency: 1.0,
            frequency_end: 2.0,
            duration: 0.0,
        });
        assert_eq!(
            chirp.build(2).unwrap_err().field(),
            Some("plant.disturbance.duration")
        );
    }
}
