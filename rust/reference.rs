//! The reference signal `r(t)` and its exact derivative `ṙ(t)`.

use crate::error::{check_finite, check_positive, Result};

/// A reference signal with an exact derivative (the fuzzy schedule needs `ė = ṙ − c ẋ`).
#[derive(Debug, Clone, PartialEq)]
pub enum Reference {
    /// `r = offset + amplitude · cos(omega·t + phase)`; omega in rad/s, phase in rad.
    Cosine {
        amplitude: f64,
        omega: f64,
        phase: f64,
        offset: f64,
    },
    /// `r = value` for `t ≥ start`, 0 before; `ṙ = 0` (the jump itself carries no rate).
    Step { value: f64, start: f64 },
}

impl Reference {
    /// The paper's reference `cos(0.5 t)`.
    pub fn paper() -> Self {
        Reference::Cosine {
            amplitude: 1.0,
            omega: 0.5,
            phase: 0.0,
            offset: 0.0,
        }
    }

    /// Checks every parameter is finite (and `omega ≥ 0`).
    pub fn validate(&self) -> Result<()> {
        match *self {
            Reference::Cosine {
                amplitude,
                omega,
                phase,
                offset,
            } => {
                check_finite("reference.amplitude", amplitude)?;
                check_finite("reference.phase", phase)?;
                check_finite("reference.offset", offset)?;
                if omega != 0.0 {
                    check_positive("reference.omega", omega)?;
                }
                Ok(())
            }
            Reference::Step { value, start } => {
                check_finite("reference.value", value)?;
                check_finite("reference.start", start)
            }
        }
    }

    /// `(r(t), ṙ(t))`.
    #[inline]
    pub fn eval(&self, t: f64) -> (f64, f64) {
        match *self {
            Reference::Cosine {
                amplitude,
                omega,
                phase,
                offset,
            } => {
                let (s, c) = (omega * t + phase).sin_cos();
                (offset + amplitude * c, -amplitude * omega * s)
            }
            Reference::Step { value, start } => (if t >= start { value } else { 0.0 }, 0.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cosine_derivative_matches_difference() {
        let r = Reference::Cosine {
            amplitude: 2.0,
            omega: 0.7,
            phase: 0.3,
            offset: 1.0,
        };
        let h = 1e-6;
        for &t in &[0.0, 1.3, 7.9] {
            let (_, dr) = r.eval(t);
            let fd = (r.eval(t + h).0 - r.eval(t - h).0) / (2.0 * h);
            assert!((dr - fd).abs() < 1e-8);
        }
        assert_eq!(Reference::paper().eval(0.0), (1.0, -0.0));
    }
}
