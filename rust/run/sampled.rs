//! The sampled-data loop: the plant integrated by RK4 at `dt` with its input held, the
//! deployed controller stepped at every sample `Ts` (docs/DEPLOY.md).
//!
//! Per sample `t_j = j Ts`: the controller reads `x(t_j)`, `r(t_j)`, `ṙ(t_j)` and returns
//! `u_j`; with `delay_samples = d` the plant receives `u_{j−d}` from `t_j` on (0 before
//! the first `d` samples), held to `t_{j+1}`. A transport delay `τ` of the plant input
//! (`plant.input_delay`) shifts that held signal by `τ`; each RK4 step takes the input in
//! force at its midpoint, exact when `τ` is a multiple of `dt`. The record, J, metrics
//! and divergence rules are those of the continuous run (docs/MODEL.md §5).

use std::collections::VecDeque;
use std::sync::atomic::{AtomicBool, Ordering};

use super::discrete_controller::{controller, DynController, Precision};
use super::discrete_design::{samples_per, DiscreteDesign};
use super::score::{divergence_penalty, Scorer};
use super::simulate::{SimOutcome, Trajectory, CONTROL_LIMIT, STATE_LIMIT};
use crate::error::{CoreError, Result};
use crate::integrate::closed_loop::{ClosedLoop, State, MAX_STATE};
use crate::integrate::{Rk4, System};
use crate::model::schedule::GainSchedule;
use crate::model::{Model, MAX_TICKS};
use crate::num::MAX_N;

/// Most samples of computation delay.
pub const MAX_DELAY_SAMPLES: u32 = 1000;

/// How the discrete controller runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscreteRun {
    /// Sample time `Ts` (s), an integer multiple of `dt`.
    pub ts: f64,
    pub precision: Precision,
    /// Whole samples between reading `x(t_j)` and applying `u_j`.
    pub delay_samples: u32,
}

/// The plant alone with its input held (state `[x | ζ | ua]`).
struct HeldPlant<'a, 'b> {
    cl: &'b ClosedLoop<'a>,
    dim: usize,
    u: f64,
}

impl System for HeldPlant<'_, '_> {
    fn dim(&self) -> usize {
        self.dim
    }

    #[inline]
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.cl.plant_rhs(t, y, self.u, dy);
    }
}

/// The input the plant receives, piecewise constant: `(from, value)` in time order.
struct InputHistory {
    tau: f64,
    changes: VecDeque<(f64, f64)>,
}

impl InputHistory {
    fn at(&mut self, t: f64) -> f64 {
        let t = t - self.tau;
        while self.changes.len() > 1 && self.changes[1].0 <= t {
            self.changes.pop_front();
        }
        match self.changes.front() {
            Some(&(from, v)) if from <= t => v,
            _ => 0.0,
        }
    }
}

/// Simulates `model` under `gain` with the deployed controller of `run`. Errors name
/// `sample_time`, `delay_samples`, `dtype`-independent design fields (see
/// [`DiscreteDesign::new`]) or `sample_dt` / `t_end` when they are not multiples of `dt`.
pub fn simulate_discrete(
    model: &Model,
    gain: &GainSchedule,
    run: &DiscreteRun,
    record: bool,
    cancel: Option<&AtomicBool>,
) -> Result<SimOutcome> {
    let design = DiscreteDesign::new(model, gain, run.ts)?;
    if run.delay_samples > MAX_DELAY_SAMPLES {
        return Err(CoreError::OutOfRange {
            field: "delay_samples".into(),
            value: run.delay_samples as f64,
            allowed: format!("0 to {MAX_DELAY_SAMPLES}"),
        });
    }
    let dt = model.dt;
    let per_ts = multiple_of_dt("sample_time", run.ts, dt)?;
    let per_sample = multiple_of_dt("sample_dt", model.sample_dt, dt)?;
    let n_ticks = multiple_of_dt("t_end", model.timing.t_end, dt)?;
    if n_ticks > MAX_TICKS {
        return Err(CoreError::OutOfRange {
            field: "dt".into(),
            value: dt,
            allowed: format!("at most {MAX_TICKS} steps over t_end"),
        });
    }
    let mut ctl = controller(&design, run.precision);
    let gain_every = match gain {
        GainSchedule::Fuzzy(_) => design.gain_every as u64,
        GainSchedule::Fixed => 0,
    };
    let grid = [per_ts, per_sample, n_ticks, gain_every];
    run_loop(model, &mut *ctl, run, grid, record, cancel)
}

/// `v / dt` as a positive integer, or an error naming `field`.
fn multiple_of_dt(field: &str, v: f64, dt: f64) -> Result<u64> {
    samples_per(v, dt, "dt").map_err(|_| {
        CoreError::invalid(
            field,
            format!("{v} s must be an integer multiple of dt = {dt} s for the discrete controller"),
        )
    })
}

fn run_loop(
    model: &Model,
    ctl: &mut dyn DynController,
    run: &DiscreteRun,
    [per_ts, per_sample, n_ticks, gain_every]: [u64; 4],
    record: bool,
    cancel: Option<&AtomicBool>,
) -> Result<SimOutcome> {
    let n = model.plant.n;
    let dt = model.dt;
    let cl = ClosedLoop::new(model, model.schedule.k_fixed);
    let dim = cl.layout.slow_end + cl.layout.ua.map_or(0, |_| 1);
    // The plant starts at x0 (its other states at rest) and the predictor at xhat0.
    let mut s: State = [0.0; MAX_STATE];
    s[..n].copy_from_slice(&model.signals.x0[..n]);
    ctl.start_predictor(&model.signals.xhat0[..n]);
    let mut rk = Box::<Rk4<MAX_STATE>>::default();
    let mut scorer = Scorer::new(model.gamma1, model.gamma2, model.sample_dt);
    let samples = (n_ticks / per_sample + 1) as usize;
    let mut traj = record.then(|| Trajectory::with_capacity(samples, n));
    let mut queue: VecDeque<f64> = std::iter::repeat(0.0)
        .take(run.delay_samples as usize)
        .collect();
    let mut input = InputHistory {
        tau: model.plant.input_delay,
        changes: VecDeque::new(),
    };
    let mut x_hat = [0.0; MAX_N];
    let (mut u_applied, mut steps, mut t_div) = (0.0, 0u64, None);
    let mut i = 0u64;
    loop {
        let t = i as f64 * dt;
        if i % per_ts == 0 && i < n_ticks {
            let (r, dr) = model.reference.eval(t);
            // The controller reads the measured state: sensor noise sampled at its instants.
            let mut x = [0.0; MAX_N];
            x[..n].copy_from_slice(&s[..n]);
            let measured = model.signals.measured(t, &x);
            queue.push_back(ctl.step(&measured[..n], r, dr));
            u_applied = queue.pop_front().unwrap_or(0.0);
            input.changes.push_back((t, u_applied));
        }
        if i % per_sample == 0 {
            let (r, _) = model.reference.eval(t);
            let y = model.plant.output(&s[..n]);
            let (sigma_m, u_ad) = ctl.sigma_m_u_ad();
            scorer.sample(r - y, u_applied, ctl.k());
            // The noise on the measured output at this sample, reported beside J.
            let (noise, _) = model.signals.noise_at(t);
            scorer.sample_noise(model.plant.output(&noise[..n]));
            if let Some(tr) = traj.as_mut() {
                ctl.x_hat(&mut x_hat[..n]);
                tr.t.push(t);
                tr.r.push(r);
                tr.y.push(y);
                tr.e.push(r - y);
                tr.u.push(u_applied);
                tr.u_ad.push(u_ad);
                tr.k.push(ctl.k());
                tr.x.extend_from_slice(&s[..n]);
                tr.x_hat.extend_from_slice(&x_hat[..n]);
                // No ω̂ or θ̂ in the discrete law: the nominal 1 and 0 are recorded.
                tr.omega_hat.push(1.0);
                tr.theta_hat.push(0.0);
                tr.sigma_hat.push(sigma_m);
                tr.noise.extend_from_slice(&noise[..n]);
            }
            if !scorer.cost_is_finite() {
                t_div = Some(t);
                break;
            }
        }
        if i == n_ticks {
            break;
        }
        let u_in = input.at(t + 0.5 * dt);
        rk.step(
            &HeldPlant {
                cl: &cl,
                dim,
                u: u_in,
            },
            t,
            dt,
            &mut s,
        );
        steps += 1;
        i += 1;
        let x_inf = s[..n].iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let finite = s[..dim].iter().sum::<f64>().is_finite() && u_applied.is_finite();
        if !finite || !(x_inf <= STATE_LIMIT) || !(u_applied.abs() <= CONTROL_LIMIT) {
            t_div = Some(i as f64 * dt);
            break;
        }
        scorer.step_peak(u_applied.abs());
        if steps % 64 == 0 && cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
            return Err(CoreError::Cancelled);
        }
    }
    let tel = ctl.telemetry();
    let penalty = t_div.map(|td| divergence_penalty(td, model.timing.t_end));
    let updates = (tel.steps as u64).div_ceil(gain_every.max(1)) * (gain_every > 0) as u64;
    Ok(SimOutcome {
        metrics: scorer.finish(penalty, 0, tel.no_rule as u64, updates, steps, 0),
        diverged: t_div.is_some(),
        t_diverged: t_div,
        trajectory: traj,
        integrator: crate::model::IntegratorSpec::Rk4,
        note: None,
    })
}
