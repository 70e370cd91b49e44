//! The signals a robustness study perturbs the loop with besides its parameters
//! (docs/MODEL.md §1): the initial state `x(0)` (`plant.x0`), the predictor's start
//! `x̂(0)` (`l1.xhat0`), the external disturbance `d(t)` (`plant.disturbance`) and the
//! sensor noise `n(t)` (`sensor.noise`). Each is a pure function of `t` (and the noise
//! seed), so every integrator reads the same signals; all absent is today's loop, bit
//! for bit (nothing is added, not even zeros).

use super::disturbance::{Disturbance, DisturbanceSpec};
use super::noise::{NoiseSpec, SensorNoise};
use crate::error::{check_all_finite, CoreError, Result};
use crate::num::MAX_N;

/// The signals as given. Empty `x0` means zeros; `xhat0 = None` means `x0`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SignalsSpec {
    pub x0: Vec<f64>,
    pub xhat0: Option<Vec<f64>>,
    pub disturbance: Option<DisturbanceSpec>,
    pub noise: Option<NoiseSpec>,
}

/// The validated signals of a model.
#[derive(Debug, Clone, PartialEq)]
pub struct Signals {
    pub x0: [f64; MAX_N],
    pub xhat0: [f64; MAX_N],
    pub disturbance: Option<Disturbance>,
    pub noise: Option<SensorNoise>,
}

fn state(field: &str, v: &[f64], n: usize) -> Result<[f64; MAX_N]> {
    if v.len() != n {
        return Err(CoreError::shape(
            field,
            format!("{n} entries (one per state)"),
            format!("{}", v.len()),
        ));
    }
    check_all_finite(field, v)?;
    let mut out = [0.0; MAX_N];
    out[..n].copy_from_slice(v);
    Ok(out)
}

impl SignalsSpec {
    /// Validates the signals for a plant of order `n` over `t_end` s.
    pub fn build(&self, n: usize, t_end: f64) -> Result<Signals> {
        let x0 = if self.x0.is_empty() {
            [0.0; MAX_N]
        } else {
            state("plant.x0", &self.x0, n)?
        };
        let xhat0 = match &self.xhat0 {
            None => x0,
            Some(v) => state("l1.xhat0", v, n)?,
        };
        Ok(Signals {
            x0,
            xhat0,
            disturbance: self.disturbance.as_ref().map(|d| d.build(n)).transpose()?,
            noise: self.noise.as_ref().map(|s| s.build(n, t_end)).transpose()?,
        })
    }
}

impl Signals {
    /// The measured state `x + n(t)` of the controller (`x` itself without noise).
    #[inline(always)]
    pub fn measured<const N: usize>(&self, t: f64, x: &[f64; N]) -> [f64; N] {
        match &self.noise {
            None => *x,
            Some(nz) => {
                let mut v = [0.0; MAX_N];
                nz.value(t, &mut v);
                std::array::from_fn(|i| x[i] + v[i])
            }
        }
    }

    /// The sensor noise `n(t)` and its rate (zeros without noise).
    pub fn noise_at(&self, t: f64) -> ([f64; MAX_N], [f64; MAX_N]) {
        let (mut v, mut rate) = ([0.0; MAX_N], [0.0; MAX_N]);
        if let Some(nz) = &self.noise {
            nz.value_rate(t, &mut v, &mut rate);
        }
        (v, rate)
    }

    /// The times in `(0, ∞)` at which a signal jumps.
    pub fn jump_times(&self) -> Vec<f64> {
        self.disturbance
            .as_ref()
            .map_or_else(Vec::new, Disturbance::jump_times)
    }
}
