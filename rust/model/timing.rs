//! The tick grid of a run ([`Timing`]) and its validation: every period an integer number
//! of ticks, every count bounded before any work.

use super::integrator::{validate_multirate, IntegratorSpec, STARTUP_DECAYS};
use super::signals::Signals;
use super::spec::ModelSpec;
use crate::error::{check_positive, CoreError, Result, G};

/// The time grid of a run, in integer ticks so that no time is ever accumulated.
///
/// A tick is `dt` for RK4 and the start-up macro step for the multirate scheme; every
/// sample, gain update and step boundary falls on a tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    /// Tick length in s.
    pub tick: f64,
    pub t_end: f64,
    pub n_ticks: u64,
    pub ticks_per_sample: u64,
    pub ticks_per_gain: u64,
    /// Ticks per macro step after start-up (1 for RK4).
    pub ticks_per_step: u64,
    /// Ticks of the careful start-up phase (0 for RK4).
    pub startup_ticks: u64,
    /// Ticks per hold period of the sensor noise (0 without noise): the multirate scheme
    /// never steps across a hold instant, where the noise's rate jumps.
    pub ticks_per_noise: u64,
}

impl Timing {
    /// The same RK4 grid with each tick split into `m` (the sample and gain periods stay
    /// integer multiples; `m ≥ 1`).
    pub fn refined(&self, m: u64) -> Timing {
        Timing {
            tick: self.tick / m as f64,
            n_ticks: self.n_ticks * m,
            ticks_per_sample: self.ticks_per_sample * m,
            ticks_per_gain: self.ticks_per_gain * m,
            ticks_per_noise: self.ticks_per_noise * m,
            ..*self
        }
    }
}

/// Largest number of recorded samples a single simulation may ask for.
pub const MAX_SAMPLES: u64 = 50_000_000;

/// Most ticks of the time grid over `t_end` (2³¹ ≈ 2.1e9). The paper's cases use 8e4; at
/// the limit one RK4 run of a second-order loop takes a few minutes, and every tick
/// counter stays far from `u64` overflow (and exact in `f64`), whatever `dt`.
pub const MAX_TICKS: u64 = 1 << 31;

/// `period / dt` as an integer, or an error if it is not one (to 1e-9 relative) or if it
/// exceeds [`MAX_TICKS`] (checked before any conversion, so nothing saturates).
pub(super) fn ratio(field: &str, period: f64, dt: f64) -> Result<u64> {
    let q = period / dt;
    if !(q <= MAX_TICKS as f64) {
        return Err(CoreError::OutOfRange {
            field: field.into(),
            value: period,
            allowed: format!("at most {MAX_TICKS} steps of {} s", G(dt)),
        });
    }
    let k = q.round();
    if k < 1.0 || (q - k).abs() > 1e-9 * q.max(1.0) {
        return Err(CoreError::invalid(
            field,
            format!(
                "{} s must be a positive integer multiple of dt = {} s",
                G(period),
                G(dt)
            ),
        ));
    }
    Ok(k as u64)
}

pub(super) fn validate_timing(spec: &ModelSpec, slowest_pole: f64) -> Result<Timing> {
    check_positive("t_end", spec.t_end)?;
    check_positive("sample_dt", spec.sample_dt)?;
    check_positive("schedule.gain_period", spec.schedule.gain_period)?;
    // dt is checked for the multirate scheme too: it is the step of its RK4 fallback.
    check_positive("dt", spec.dt)?;
    let (tick, tick_field, ticks_per_step, startup_time) = match &spec.integrator {
        IntegratorSpec::Rk4 => (spec.dt, "dt", 1, 0.0),
        IntegratorSpec::Multirate(m) => {
            validate_multirate(m)?;
            let per = ratio("integrator.macro_step", m.macro_step, m.startup_step)?;
            let ts = m.startup_time.unwrap_or(STARTUP_DECAYS / slowest_pole);
            (m.startup_step, "integrator.startup_step", per, ts)
        }
    };
    // The horizon in ticks first: beyond the limit, it is the step that is too small.
    if !(spec.t_end / tick <= MAX_TICKS as f64) {
        return Err(CoreError::OutOfRange {
            field: tick_field.into(),
            value: tick,
            allowed: format!(
                ">= t_end / {MAX_TICKS} = {:e} s (at most {MAX_TICKS} steps over t_end)",
                spec.t_end / MAX_TICKS as f64
            ),
        });
    }
    let multiple = |field: &str, period: f64| {
        ratio(field, period, tick).map_err(|e| {
            if matches!(e, CoreError::OutOfRange { .. }) {
                return e;
            }
            CoreError::invalid(
                field,
                format!(
                    "{} s must be a positive integer multiple of {tick_field} = {} s",
                    G(period),
                    G(tick)
                ),
            )
        })
    };
    let n_ticks = multiple("t_end", spec.t_end)?;
    let ticks_per_sample = multiple("sample_dt", spec.sample_dt)?;
    // J and the metrics need a sample after the one at t = 0 (docs/MODEL.md §5).
    if ticks_per_sample > n_ticks {
        return Err(CoreError::OutOfRange {
            field: "sample_dt".into(),
            value: spec.sample_dt,
            allowed: format!(
                "<= t_end = {} s (at least two samples: t = 0 and t = sample_dt)",
                G(spec.t_end)
            ),
        });
    }
    let ticks_per_gain = multiple("schedule.gain_period", spec.schedule.gain_period)?;
    // A careful phase longer than the horizon covers the whole run: capped there, so that
    // a huge `startup_time` can neither saturate nor overflow the tick arithmetic.
    let wanted = (startup_time / tick).ceil();
    let capped = if wanted < n_ticks as f64 {
        wanted as u64
    } else {
        n_ticks
    };
    let startup_ticks = capped.div_ceil(ticks_per_step) * ticks_per_step;
    if n_ticks / ticks_per_sample + 1 > MAX_SAMPLES {
        return Err(CoreError::OutOfRange {
            field: "sample_dt".into(),
            value: spec.sample_dt,
            allowed: format!("at most {MAX_SAMPLES} samples over t_end"),
        });
    }
    Ok(Timing {
        tick,
        t_end: spec.t_end,
        n_ticks,
        ticks_per_sample,
        ticks_per_gain,
        ticks_per_step,
        startup_ticks,
        ticks_per_noise: 0,
    })
}

/// Ticks per noise hold period on the grid of `timing`, 0 without noise.
pub(super) fn noise_ticks(signals: &Signals, timing: &Timing) -> Result<u64> {
    match &signals.noise {
        None => Ok(0),
        Some(nz) => ratio("sensor.noise.noise_dt", nz.noise_dt(), timing.tick).map_err(|e| {
            if matches!(e, CoreError::OutOfRange { .. }) {
                return e;
            }
            CoreError::invalid(
                "sensor.noise.noise_dt",
                format!(
                    "{} s must be a positive integer multiple of the integration tick {} s",
                    nz.noise_dt(),
                    timing.tick
                ),
            )
        }),
    }
}
