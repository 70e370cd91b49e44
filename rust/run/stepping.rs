//! One closed-loop run under a [`Plan`]: fixed-step integration, gain updates on their
//! grid, sampling, divergence detection (docs/MODEL.md §5–§6), and the stiffness watch or
//! step check the guarded default path stops a run on (`run::guarded`).

use std::sync::atomic::{AtomicBool, Ordering};

use super::score::{divergence_penalty, Metrics, Scorer};
use crate::error::{CoreError, Result};
use crate::integrate::closed_loop::{ClosedLoop, State, MAX_STATE};
use crate::integrate::delay::{DelayLine, DelayedLoop};
use crate::integrate::multirate::check::{Deviation, StepCheck};
use crate::integrate::multirate::{MacroStep, Multirate};
use crate::integrate::stiffness::{AmRate, Stiffness};
use crate::integrate::Rk4;
use crate::model::schedule::{GainSchedule, Scheduler};
use crate::model::timing::Timing;
use crate::model::{IntegratorSpec, Model, MultirateSettings};
use crate::num::dot;

/// A run stops as diverged when `‖x‖∞` exceeds this.
pub const STATE_LIMIT: f64 = 1e6;
/// A run stops as diverged when `|u|` exceeds this.
pub const CONTROL_LIMIT: f64 = 1e12;

/// `h·ω` up to which RK4 is stable on the imaginary axis.
const RK4_STABLE: f64 = 2.8;

/// Factor below [`STATE_LIMIT`] up to which the stiffness watch reads the state.
const WATCH_MARGIN: f64 = 1e3;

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
    /// `n_samples × n` sensor noise `n(t)` the controller measured (zeros without noise).
    pub noise: Vec<f64>,
    /// Plant order, the row width of `x`, `x_hat` and `noise`.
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
            noise: Vec::with_capacity(samples * n),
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
    /// The integrator that produced this result.
    pub integrator: IntegratorSpec,
    /// Why the run used another integrator or grid than the one asked for, what its
    /// checks found and how a divergence was confirmed (`None` when it ran as asked).
    pub note: Option<String>,
}

/// The integrator of one run.
enum Stepper {
    Rk4(Box<Rk4<MAX_STATE>>),
    /// RK4 with the plant's input read from a delay line (`plant.input_delay > 0`).
    Rk4Delayed(Box<Rk4<MAX_STATE>>, Box<DelayLine>),
    Multirate(Box<Multirate>, MultirateSettings),
}

/// How one run is integrated: the scheme, its time grid, and what it watches for.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Plan {
    pub integrator: IntegratorSpec,
    pub timing: Timing,
    pub watch: Watch,
}

impl Plan {
    /// The model's own integrator and grid, unwatched.
    pub fn of(model: &Model) -> Self {
        Plan {
            integrator: model.integrator,
            timing: model.timing,
            watch: Watch::None,
        }
    }
}

/// What a run watches for besides divergence.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Watch {
    None,
    /// RK4: stop when `tick · ω_f` (docs/MODEL.md §6.3) exceeds this.
    Stiffness(f64),
    /// Multirate: compare the first macro step after start-up and every `every`-th after
    /// it against RK4 ([`StepCheck`]); stop when the relative deviation exceeds
    /// `tol_first` on the first and `tol` on the others.
    Check {
        every: u64,
        tol_first: f64,
        tol: f64,
    },
}

/// How a run ended.
#[derive(Debug, Clone)]
pub(crate) enum Ended {
    /// Over the horizon, or diverged.
    Done(Box<SimOutcome>),
    /// The RK4 step is too coarse for the fast mode at `t` (rate `ω_f` in rad/s).
    Stiff { t: f64, rate: f64 },
    /// The multirate macro step at `t` failed its check.
    CheckFailed { t: f64, deviation: Deviation },
}

/// The per-run counters the step loop keeps.
#[derive(Debug, Default)]
struct Counts {
    clamps: u64,
    no_rule: u64,
    updates: u64,
    steps: u64,
    substeps: u64,
    /// Macro steps after start-up (the check's schedule).
    fast_steps: u64,
}

/// One run of `model` under `plan`.
pub(crate) fn run(
    model: &Model,
    plan: &Plan,
    gain: &GainSchedule,
    record: bool,
    cancel: Option<&AtomicBool>,
) -> Result<Ended> {
    let timing = plan.timing;
    let tick = timing.tick;
    let n = model.plant.n;
    let mut sched = Scheduler::new(gain, &model.schedule);
    let mut cl = ClosedLoop::new(model, model.schedule.k_fixed);
    let mut s: State = cl.initial_state();
    let mut stepper = match plan.integrator {
        IntegratorSpec::Rk4 if model.plant.input_delay > 0.0 => Stepper::Rk4Delayed(
            Box::default(),
            Box::new(DelayLine::new(model.plant.input_delay, tick)),
        ),
        IntegratorSpec::Rk4 => Stepper::Rk4(Box::default()),
        IntegratorSpec::Multirate(m) => Stepper::Multirate(Box::new(Multirate::new(&cl)), m),
    };
    let careful_windows = match plan.integrator {
        IntegratorSpec::Rk4 => Vec::new(),
        IntegratorSpec::Multirate(_) => careful_windows(model, &timing),
    };
    let stiffness = match plan.watch {
        Watch::Stiffness(_) => Some(Stiffness::new(&cl, AmRate::Spectral)),
        _ => None,
    };
    let mut check = match plan.watch {
        Watch::Check { .. } => Some(StepCheck::new(&cl)),
        _ => None,
    };
    let mut scratch: State = [0.0; MAX_STATE];
    let mut scorer = Scorer::new(model.gamma1, model.gamma2, model.sample_dt);
    let mut traj = record.then(|| Trajectory::with_capacity(model.n_samples(), n));
    let mut c = Counts::default();
    let mut t_div = None;
    let fuzzy = !sched.is_fixed();
    let poll = match plan.integrator {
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
            // (slow) half of the right-hand side. Both read the measured state: with
            // sensor noise, e − c n and ė − c ṅ.
            let (r, dr) = model.reference.eval(t);
            let (noise, noise_rate) = model.signals.noise_at(t);
            let e = r - model.plant.output(&s[..n]) - model.plant.output(&noise[..n]);
            let coupling = match &stepper {
                Stepper::Rk4Delayed(_, line) => line.coupling(&cl, t, &s),
                _ => cl.coupling(&s),
            };
            let d = sched.gain(e, || {
                cl.slow_rhs(t, &s, coupling, &mut scratch);
                dr - dot(&model.plant.c[..n], &scratch[..n]) - model.plant.output(&noise_rate[..n])
            });
            cl.k = d.k;
            c.no_rule += d.no_rule as u64;
            c.updates += 1;
        }
        if i == next_sample {
            next_sample += timing.ticks_per_sample;
            sample(model, &cl, t, &s, &mut scorer, traj.as_mut());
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
        if timing.ticks_per_noise > 0 {
            // Nor across a hold instant of the noise, where its rate jumps.
            span = span.min(timing.ticks_per_noise - i % timing.ticks_per_noise);
        }
        let t_next = (i + span) as f64 * tick;
        if let (Watch::Stiffness(limit), Some(stiff)) = (plan.watch, &stiffness) {
            let rate = stiff.rate(&cl, &s);
            let ratio = tick * rate;
            // Past RK4's stability limit within one step is the blow-up itself, not a
            // stiffness the step missed: a rising stiffness is caught just above `limit`.
            if ratio > limit && ratio <= RK4_STABLE && watched_state(&s[..n]) {
                return Ok(Ended::Stiff { t, rate });
            }
        }
        let start = s;
        let peak_u = match &mut stepper {
            Stepper::Rk4(rk) => {
                rk.step(&cl, t, tick, &mut s);
                cl.control(t_next, &s).abs()
            }
            Stepper::Rk4Delayed(rk, line) => {
                // RK4 steps are one tick, so the history grid is the tick grid.
                line.record(&cl, i, t, &s);
                rk.step(&DelayedLoop { cl: &cl, line }, t, tick, &mut s);
                cl.control(t_next, &s).abs()
            }
            Stepper::Multirate(mr, set) => {
                if careful_windows.iter().any(|&(a, _)| a == i) {
                    mr.reset();
                }
                let step = macro_step(set, careful, span as f64 * tick, tick);
                let out = mr.step(&cl, t, step, &mut s);
                c.substeps += out.substeps;
                out.peak_u.max(cl.control(t_next, &s).abs())
            }
        };
        c.clamps += cl.clamp_estimates(&mut s) as u64;
        c.steps += 1;
        i += span;

        let x_inf = s[..n].iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let all_finite = s[..cl.layout.dim].iter().sum::<f64>().is_finite();
        if !all_finite || !(x_inf <= STATE_LIMIT) || !(peak_u <= CONTROL_LIMIT) {
            t_div = Some(i as f64 * tick);
            break;
        }
        if let (
            Some(chk),
            Watch::Check {
                every,
                tol_first,
                tol,
            },
            false,
        ) = (check.as_mut(), plan.watch, careful)
        {
            if c.fast_steps % every == 0 {
                let d = chk.deviation(&cl, t, span as f64 * tick, &start, &s);
                // The first step after start-up switches from the careful settings to the
                // long macro step (its coupling held, not extrapolated); its error is a
                // one-off, not one that repeats every step.
                let tol = if c.fast_steps == 0 { tol_first } else { tol };
                if !(d.relative <= tol) {
                    return Ok(Ended::CheckFailed { t, deviation: d });
                }
            }
            c.fast_steps += 1;
        }
        scorer.step_peak(peak_u);
        if c.steps % poll == 0 {
            if let Some(flag) = cancel {
                if flag.load(Ordering::Relaxed) {
                    return Err(CoreError::Cancelled);
                }
            }
        }
    }

    let penalty = t_div.map(|td| divergence_penalty(td, timing.t_end));
    Ok(Ended::Done(Box::new(SimOutcome {
        metrics: scorer.finish(penalty, c.clamps, c.no_rule, c.updates, c.steps, c.substeps),
        diverged: t_div.is_some(),
        t_diverged: t_div,
        trajectory: traj,
        integrator: plan.integrator,
        note: model.integrator_note.clone(),
    })))
}

/// Whether the stiffness watch reads the state `x`: not once it is within
/// [`WATCH_MARGIN`] of the divergence limit, where the estimate grows with the blow-up
/// itself and says nothing of the step (the divergence is then confirmed on a finer grid).
fn watched_state(x: &[f64]) -> bool {
    x.iter().all(|v| v.abs() <= STATE_LIMIT / WATCH_MARGIN)
}

/// The macro step's options: careful (one tick, start-up settings) or the regular step of
/// length `h`.
fn macro_step(set: &MultirateSettings, careful: bool, h: f64, tick: f64) -> MacroStep {
    if careful {
        MacroStep {
            h: tick,
            ratio: set.startup_ratio,
            correctors: set.startup_correctors,
        }
    } else {
        MacroStep {
            h,
            ratio: set.ratio,
            correctors: set.correctors,
        }
    }
}

/// Scores (and records, when asked) the sample at `t`.
fn sample(
    model: &Model,
    cl: &ClosedLoop<'_>,
    t: f64,
    s: &State,
    scorer: &mut Scorer,
    traj: Option<&mut Trajectory>,
) {
    let n = model.plant.n;
    let (r, _) = model.reference.eval(t);
    let y = model.plant.output(&s[..n]);
    let u_ad = cl.u_ad(s);
    let u = cl.control(t, s);
    // J reads the true output; the noise on the measured output is reported apart.
    scorer.sample(r - y, u, cl.k);
    let (noise, _) = model.signals.noise_at(t);
    scorer.sample_noise(model.plant.output(&noise[..n]));
    if let Some(tr) = traj {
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
        tr.noise.extend_from_slice(&noise[..n]);
    }
}

/// Tick ranges integrated carefully by the multirate scheme: the start-up transient and
/// the same span after each jump of the reference or the disturbance.
fn careful_windows(model: &Model, t: &Timing) -> Vec<(u64, u64)> {
    if t.startup_ticks == 0 {
        return Vec::new();
    }
    let mut w = vec![(0, t.startup_ticks)];
    let jumps = model.reference.jump_times().into_iter();
    for start in jumps.chain(model.signals.jump_times()) {
        if start > 0.0 && start < t.t_end {
            // Land the careful phase on a macro-step boundary at or before the jump.
            let a = ((start / t.tick).floor() as u64) / t.ticks_per_step * t.ticks_per_step;
            w.push((a, a + t.startup_ticks + t.ticks_per_step));
        }
    }
    w
}
