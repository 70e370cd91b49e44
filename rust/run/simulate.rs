//! One closed-loop run: fixed-step integration, gain updates on their grid, sampling,
//! divergence detection (docs/MODEL.md §5–§6).

use std::sync::atomic::{AtomicBool, Ordering};

use super::score::{divergence_penalty, Metrics, Scorer};
use crate::error::{CoreError, Result};
use crate::integrate::closed_loop::{ClosedLoop, State, MAX_STATE};
use crate::integrate::delay::{DelayLine, DelayedLoop};
use crate::integrate::multirate::{MacroStep, Multirate};
use crate::integrate::Rk4;
use crate::model::schedule::{GainSchedule, Scheduler};
use crate::model::{IntegratorSpec, Model, MultirateSettings};
use crate::num::dot;

/// A run stops as diverged when `‖x‖∞` exceeds this.
pub const STATE_LIMIT: f64 = 1e6;
/// A run stops as diverged when `|u|` exceeds this.
pub const CONTROL_LIMIT: f64 = 1e12;

/// How often (in steps) a run looks at its cancel flag: a relaxed load every 64 steps
/// costs nothing measurable and answers within ≈ 10 µs of RK4 work (a multirate macro
/// step can hold many sub-steps, so that scheme looks after every step).
const CANCEL_POLL: u64 = 64;

/// Samples of one run, every `sample_dt` from `t = 0` (fewer if it diverged).
/// Matrices are row-major with one row per sample.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trajectory {
    pub t: Vec<f64>,
    pub r: Vec<f64>,
    pub y: Vec<f64>,
    pub e: Vec<f64>,
    pub u: Vec<f64>,
    pub u_ad: Vec<f64>,
    pub k: Vec<f64>,
    /// `n_samples × n` plant states.
    pub x: Vec<f64>,
    /// `n_samples × n` predictor states.
    pub x_hat: Vec<f64>,
    pub omega_hat: Vec<f64>,
    pub theta_hat: Vec<f64>,
    pub sigma_hat: Vec<f64>,
    /// Plant order, the row width of `x` and `x_hat`.
    pub n: usize,
}

impl Trajectory {
    pub(crate) fn with_capacity(samples: usize, n: usize) -> Self {
        let v = || Vec::with_capacity(samples);
        Trajectory {
            t: v(),
            r: v(),
            y: v(),
            e: v(),
            u: v(),
            u_ad: v(),
            k: v(),
            x: Vec::with_capacity(samples * n),
            x_hat: Vec::with_capacity(samples * n),
            omega_hat: v(),
            theta_hat: v(),
            sigma_hat: v(),
            n,
        }
    }
}

/// Result of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct SimOutcome {
    pub metrics: Metrics,
    pub diverged: bool,
    /// Time (s) at which the run was stopped as diverged.
    pub t_diverged: Option<f64>,
    /// Present when the run was asked to record.
    pub trajectory: Option<Trajectory>,
}

/// The integrator of one run.
enum Stepper {
    Rk4(Box<Rk4<MAX_STATE>>),
    /// RK4 with the plant's input read from a delay line (`plant.input_delay > 0`).
    Rk4Delayed(Box<Rk4<MAX_STATE>>, Box<DelayLine>),
    Multirate(Box<Multirate>, MultirateSettings),
}

/// Simulates `model` under `gain` with the model's integrator (RK4 at `dt`, or the
/// multirate scheme).
///
/// With `record = false` nothing is stored and nothing is allocated after set-up; this is
/// the path of the batch fitness. `cancel`, when set from another thread, stops the run
/// within about a millisecond with [`CoreError::Cancelled`].
pub fn simulate(
    model: &Model,
    gain: &GainSchedule,
    record: bool,
    cancel: Option<&AtomicBool>,
) -> Result<SimOutcome> {
    let timing = model.timing;
    let tick = timing.tick;
    let n = model.plant.n;
    let mut sched = Scheduler::new(gain, &model.schedule);
    let mut cl = ClosedLoop::new(model, model.schedule.k_fixed);
    let mut s: State = cl.initial_state();
    let mut stepper = match model.integrator {
        IntegratorSpec::Rk4 if model.plant.input_delay > 0.0 => Stepper::Rk4Delayed(
            Box::default(),
            Box::new(DelayLine::new(model.plant.input_delay, tick)),
        ),
        IntegratorSpec::Rk4 => Stepper::Rk4(Box::default()),
        IntegratorSpec::Multirate(m) => Stepper::Multirate(Box::new(Multirate::new(&cl)), m),
    };
    let careful_windows = careful_windows(model);
    let mut scratch: State = [0.0; MAX_STATE];
    let mut scorer = Scorer::new(model.gamma1, model.gamma2, model.sample_dt);
    let mut traj = record.then(|| Trajectory::with_capacity(model.n_samples(), n));
    let (mut clamps, mut no_rule, mut updates) = (0u64, 0u64, 0u64);
    let mut t_div = None;
    let (mut steps, mut substeps) = (0u64, 0u64);
    let fuzzy = !sched.is_fixed();
    let poll = match model.integrator {
        IntegratorSpec::Rk4 => CANCEL_POLL,
        IntegratorSpec::Multirate(_) => 1,
    };

    // The next gain update and sample, as tick counters: integer division per macro step
    // is a visible share of the loop's overhead.
    let (mut next_gain, mut next_sample) = (0u64, 0u64);
    let mut i = 0u64;
    loop {
        let t = i as f64 * tick;
        if fuzzy && i == next_gain && i < timing.n_ticks {
            next_gain += timing.ticks_per_gain;
            // ė = ṙ − c ẋ from the model itself, at the update instant; ẋ is the plant
            // (slow) half of the right-hand side.
            let (r, dr) = model.reference.eval(t);
            let e = r - model.plant.output(&s[..n]);
            let c = match &stepper {
                Stepper::Rk4Delayed(_, line) => line.coupling(&cl, t, &s),
                _ => cl.coupling(&s),
            };
            let d = sched.gain(e, || {
                cl.slow_rhs(t, &s, c, &mut scratch);
                dr - dot(&model.plant.c[..n], &scratch[..n])
            });
            cl.k = d.k;
            no_rule += d.no_rule as u64;
            updates += 1;
        }
        if i == next_sample {
            next_sample += timing.ticks_per_sample;
            let (r, _) = model.reference.eval(t);
            let y = model.plant.output(&s[..n]);
            let u_ad = cl.u_ad(&s);
            let u = model.plant.total_input(u_ad, &s[..n]);
            scorer.sample(r - y, u, cl.k);
            if let Some(tr) = traj.as_mut() {
                let l = &cl.layout;
                tr.t.push(t);
                tr.r.push(r);
                tr.y.push(y);
                tr.e.push(r - y);
                tr.u.push(u);
                tr.u_ad.push(u_ad);
                tr.k.push(cl.k);
                tr.x.extend_from_slice(&s[..n]);
                tr.x_hat.extend_from_slice(&s[l.x_hat..l.x_hat + n]);
                tr.omega_hat.push(s[l.est]);
                tr.theta_hat.push(s[l.est + 1]);
                tr.sigma_hat.push(s[l.est + 2]);
            }
            // A cost that is no longer finite (huge weights, an output or reference that
            // overflows) is a run the objective cannot rank: flagged like a divergence,
            // so J is always finite.
            if !scorer.cost_is_finite() {
                t_div = Some(t);
                break;
            }
        }
        if i == timing.n_ticks {
            break;
        }
        let careful = careful_windows.iter().any(|&(a, b)| i >= a && i < b);
        let mut span = if careful { 1 } else { timing.ticks_per_step };
        // Never step across a sample, a gain update or the end of the horizon.
        span = span.min(next_sample - i).min(timing.n_ticks - i);
        if fuzzy {
            span = span.min(next_gain - i);
        }
        let peak_u = match &mut stepper {
            Stepper::Rk4(rk) => {
                rk.step(&cl, t, tick, &mut s);
                cl.total_input(&s).abs()
            }
            Stepper::Rk4Delayed(rk, line) => {
                // RK4 steps are one tick, so the history grid is the tick grid.
                line.record(&cl, i, t, &s);
                rk.step(&DelayedLoop { cl: &cl, line }, t, tick, &mut s);
                cl.total_input(&s).abs()
            }
            Stepper::Multirate(mr, set) => {
                if careful_windows.iter().any(|&(a, _)| a == i) {
                    mr.reset();
                }
                let step = if careful {
                    MacroStep {
                        h: tick,
                        ratio: set.startup_ratio,
                        correctors: set.startup_correctors,
                    }
                } else {
                    MacroStep {
                        h: span as f64 * tick,
                        ratio: set.ratio,
                        correctors: set.correctors,
                    }
                };
                let out = mr.step(&cl, t, step, &mut s);
                substeps += out.substeps;
                out.peak_u.max(cl.total_input(&s).abs())
            }
        };
        clamps += cl.clamp_estimates(&mut s) as u64;
        steps += 1;
        i += span;

        let x_inf = s[..n].iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let all_finite = s[..cl.layout.dim].iter().sum::<f64>().is_finite();
        if !all_finite || !(x_inf <= STATE_LIMIT) || !(peak_u <= CONTROL_LIMIT) {
            t_div = Some(i as f64 * tick);
            break;
        }
        scorer.step_peak(peak_u);
        if steps % poll == 0 {
            if let Some(c) = cancel {
                if c.load(Ordering::Relaxed) {
                    return Err(CoreError::Cancelled);
                }
            }
        }
    }

    let penalty = t_div.map(|td| divergence_penalty(td, timing.t_end));
    Ok(SimOutcome {
        metrics: scorer.finish(penalty, clamps, no_rule, updates, steps, substeps),
        diverged: t_div.is_some(),
        t_diverged: t_div,
        trajectory: traj,
    })
}

/// Tick ranges integrated carefully by the multirate scheme: the start-up transient and
/// the same span after each jump of the reference.
fn careful_windows(model: &Model) -> Vec<(u64, u64)> {
    let t = model.timing;
    if t.startup_ticks == 0 {
        return Vec::new();
    }
    let mut w = vec![(0, t.startup_ticks)];
    for start in model.reference.jump_times() {
        if start > 0.0 && start < t.t_end {
            // Land the careful phase on a macro-step boundary at or before the jump.
            let a = ((start / t.tick).floor() as u64) / t.ticks_per_step * t.ticks_per_step;
            w.push((a, a + t.startup_ticks + t.ticks_per_step));
        }
    }
    w
}
