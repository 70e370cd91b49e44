//! The guarded default path: the multirate scheme checked as it runs, RK4 at a step the
//! stiffness allows where it is not accurate, and every divergence confirmed on a finer
//! grid before it is reported (docs/MODEL.md §6.4).
//!
//! A model takes this path when the multirate scheme was asked for with `fallback` (the
//! default). Then:
//!
//! 1. a model of a covered shape runs the multirate scheme with its step check
//!    ([`StepCheck`](crate::integrate::multirate::check::StepCheck)); a failed check
//!    restarts the run on RK4 (below);
//! 2. RK4 starts at the scenario's `dt` and watches the stiffness estimate of
//!    docs/MODEL.md §6.3: where `dt · ω_f` exceeds [`STIFF_LIMIT`] the run restarts on a
//!    grid refined by the factor that brings it to [`STIFF_TARGET`] (at most
//!    [`MAX_REFINE`] per restart, [`MAX_RESTARTS`] restarts);
//! 3. a run that diverges is repeated by RK4 on a grid twice as fine as the finest
//!    reached so far (with the same watch); the repetition's result is the one reported —
//!    diverged if the divergence is confirmed, bounded if not.
//!
//! Every restart and confirmation is deterministic (same model, same gain, same result)
//! and is written into the result's note.

use std::sync::atomic::AtomicBool;

use super::stepping::{run, Ended, Plan, SimOutcome, Watch};
use crate::error::Result;
use crate::model::schedule::GainSchedule;
use crate::model::{IntegratorSpec, Model, Timing};

/// `dt · ω_f` above which an RK4 run restarts on a finer grid. RK4 is stable up to
/// `h·ω ≈ 2.8` on the imaginary axis; the lightly damped mode needs a margin below it for
/// `J` to be right (paper case 1 at `dt = 1e-5` s: 0.49, `J` within 2.3e-8 of LSODA; a
/// random second-order plant with a gain channel stayed below 1.0 at `dt = 1e-5` s and
/// was 3.8e-6 off in `J`).
pub const STIFF_LIMIT: f64 = 0.6;
/// `dt · ω_f` a refined grid aims at.
pub const STIFF_TARGET: f64 = 0.4;
/// Largest refinement of the grid in one restart (a divergence drives `ω_f` up without
/// bound; the confirmation, not the watch, decides such a run).
pub const MAX_REFINE: u64 = 16;
/// Most stiffness restarts of one RK4 run.
pub const MAX_RESTARTS: u32 = 2;
/// Macro steps after start-up between two checks of the multirate scheme (the first
/// macro step after start-up is always checked). A check costs about as much as 15
/// macro steps on paper case 1, so this is ≈ 6 % of the run.
pub const CHECK_EVERY: u64 = 256;
/// Largest relative deviation of a checked macro step from RK4 (see
/// `integrate::multirate::check`), after the first. Measured on 55 random covered draws
/// of 2 s: at most 3.3e-9 (typically 1e-11), with `J` within 7e-7 of RK4 at `dt/4`; an
/// error of this size at every step would move `J` by a few 1e-7.
pub const CHECK_TOL: f64 = 2e-8;
/// The same for the first macro step after start-up, where the scheme switches from the
/// careful settings and makes a one-off error (paper cases 1 and 2, fixed gain: 1.2e-7 and
/// 2.1e-7; the 55 draws: at most 8.0e-8; an identity input channel: 2.3e-4, J 2.4e-4 off).
pub const CHECK_TOL_FIRST: f64 = 1e-6;

/// `run::simulate::simulate` on the guarded path; `model.guard` must be set.
pub fn simulate_guarded(
    model: &Model,
    gain: &GainSchedule,
    record: bool,
    cancel: Option<&AtomicBool>,
) -> Result<SimOutcome> {
    let grid = model.guard.expect("the guarded path needs the RK4 grid");
    let mut notes: Vec<String> = model.integrator_note.iter().cloned().collect();
    if let IntegratorSpec::Multirate(_) = model.integrator {
        let plan = Plan {
            watch: Watch::Check {
                every: CHECK_EVERY,
                tol_first: CHECK_TOL_FIRST,
                tol: CHECK_TOL,
            },
            ..Plan::of(model)
        };
        match run(model, &plan, gain, record, cancel)? {
            Ended::Done(out) if !out.diverged => return Ok(with_notes(*out, notes)),
            Ended::Done(out) => {
                notes.push(format!(
                    "the multirate run diverged at t = {} s",
                    fmt_t(out.t_diverged)
                ));
                let confirm = rk4_fixed(model, &grid, 2, gain, record, cancel)?;
                return Ok(with_notes(confirmed(confirm, &grid, 2, &mut notes), notes));
            }
            Ended::CheckFailed { t, deviation } => notes.push(format!(
                "the multirate check failed at t = {t:.6} s (plant state {:.1e} relative off \
                 RK4 at h = {:.3e} s over one macro step, above its tolerance); rerun on RK4",
                deviation.relative, deviation.reference_dt
            )),
            Ended::Stiff { .. } => unreachable!("the multirate run watches no stiffness"),
        }
    }
    let (out, m) = rk4_watched(model, &grid, 1, gain, record, cancel, &mut notes)?;
    if !out.diverged {
        return Ok(with_notes(out, notes));
    }
    notes.push(format!(
        "RK4 at dt = {:.3e} s diverged at t = {} s",
        grid.tick / m as f64,
        fmt_t(out.t_diverged)
    ));
    let confirm = rk4_fixed(model, &grid, 2 * m, gain, record, cancel)?;
    Ok(with_notes(
        confirmed(confirm, &grid, 2 * m, &mut notes),
        notes,
    ))
}

/// Notes whether the confirming run (RK4 on `grid` refined `m` times) shares the
/// divergence, and returns it.
fn confirmed(out: SimOutcome, grid: &Timing, m: u64, notes: &mut Vec<String>) -> SimOutcome {
    let dt = grid.tick / m as f64;
    notes.push(if out.diverged {
        format!(
            "divergence confirmed by RK4 at dt = {dt:.3e} s (diverged at t = {} s, the time \
             reported)",
            fmt_t(out.t_diverged)
        )
    } else {
        format!(
            "divergence not confirmed: RK4 at dt = {dt:.3e} s stays bounded, and its result is \
             reported"
        )
    });
    out
}

/// RK4 on `grid` refined `m` times, unwatched: the confirmation of a divergence, where
/// the stiffness estimate grows with the diverging state and says nothing of the step.
fn rk4_fixed(
    model: &Model,
    grid: &Timing,
    m: u64,
    gain: &GainSchedule,
    record: bool,
    cancel: Option<&AtomicBool>,
) -> Result<SimOutcome> {
    let plan = Plan {
        integrator: IntegratorSpec::Rk4,
        timing: grid.refined(m),
        watch: Watch::None,
    };
    match run(model, &plan, gain, record, cancel)? {
        Ended::Done(out) => Ok(*out),
        Ended::Stiff { .. } | Ended::CheckFailed { .. } => unreachable!("unwatched run"),
    }
}

/// RK4 on `grid` refined `m` times, restarted on finer grids while the stiffness watch
/// fires; returns the result and the final refinement.
fn rk4_watched(
    model: &Model,
    grid: &Timing,
    mut m: u64,
    gain: &GainSchedule,
    record: bool,
    cancel: Option<&AtomicBool>,
    notes: &mut Vec<String>,
) -> Result<(SimOutcome, u64)> {
    for restart in 0..=MAX_RESTARTS {
        let timing = grid.refined(m);
        let watch = if restart < MAX_RESTARTS {
            Watch::Stiffness(STIFF_LIMIT)
        } else {
            Watch::None
        };
        let plan = Plan {
            integrator: IntegratorSpec::Rk4,
            timing,
            watch,
        };
        match run(model, &plan, gain, record, cancel)? {
            Ended::Done(out) => return Ok((*out, m)),
            Ended::Stiff { t, rate } => {
                let wanted = (timing.tick * rate / STIFF_TARGET).ceil();
                let factor = (wanted as u64).clamp(2, MAX_REFINE);
                notes.push(format!(
                    "RK4 at dt = {:.3e} s is too coarse for the fast mode at t = {t:.6} s \
                     (dt·ω_f = {:.2} > {STIFF_LIMIT}); restarted at dt = {:.3e} s",
                    timing.tick,
                    timing.tick * rate,
                    timing.tick / factor as f64
                ));
                m *= factor;
            }
            Ended::CheckFailed { .. } => unreachable!("an RK4 run is not step-checked"),
        }
    }
    unreachable!("the last attempt runs unwatched")
}

/// `out` with the integrator note replaced by `notes` (joined), if any.
fn with_notes(mut out: SimOutcome, notes: Vec<String>) -> SimOutcome {
    out.note = (!notes.is_empty()).then(|| notes.join("; "));
    out
}

fn fmt_t(t: Option<f64>) -> String {
    t.map_or_else(|| "?".into(), |v| format!("{v:.6}"))
}
