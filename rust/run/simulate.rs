//! One closed-loop run with the model's integrator (docs/MODEL.md §5–§6): unguarded, or
//! on the guarded default path (`run::guarded`). The run itself is `run::stepping`.

use std::sync::atomic::AtomicBool;

use super::stepping::{run, Ended, Plan};
pub use super::stepping::{SimOutcome, Trajectory, CONTROL_LIMIT, STATE_LIMIT};
use crate::error::Result;
use crate::model::schedule::GainSchedule;
use crate::model::Model;

/// Simulates `model` under `gain` with the model's integrator (RK4 at `dt`, or the
/// multirate scheme; on the guarded default path, with its checks, docs/MODEL.md §6.4).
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
    if model.guard.is_some() {
        return super::guarded::simulate_guarded(model, gain, record, cancel);
    }
    match run(model, &Plan::of(model), gain, record, cancel)? {
        Ended::Done(out) => Ok(*out),
        // An unwatched run only ends done.
        Ended::Stiff { .. } | Ended::CheckFailed { .. } => unreachable!("unwatched run"),
    }
}
