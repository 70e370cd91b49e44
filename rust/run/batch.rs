//! Many runs of one model in parallel: the fitness evaluation behind the PSO.
//!
//! Every run is independent and reads only the shared immutable `Model`, so the costs are
//! bit-identical for any thread count; rayon's work stealing balances runs that end early
//! (diverged) against full-length ones.

use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;

use super::simulate::simulate;
use crate::error::{CoreError, Result};
use crate::fuzzy::paper::paper_system;
use crate::model::schedule::GainSchedule;
use crate::model::Model;

/// Most rows one batch may hold: the costs alone take 80 MB at the limit, and a batch of
/// the paper case this large runs for hours on one core.
pub const MAX_ROWS: usize = 10_000_000;

/// Most threads a batch may ask for. Fixed (not a multiple of the core count) so that a
/// setting valid on one machine is valid on every other; beyond a few times the core
/// count more threads only cost memory.
pub const MAX_WORKERS: usize = 1024;

fn check_rows(n: usize) -> Result<()> {
    if n > MAX_ROWS {
        return Err(CoreError::OutOfRange {
            field: "params".into(),
            value: n as f64,
            allowed: format!("at most {MAX_ROWS} rows"),
        });
    }
    Ok(())
}

/// One run's cost, unless the batch was cancelled before it started (so that many short
/// runs stop between runs, not only inside long ones).
fn row_cost(model: &Model, gain: &GainSchedule, cancel: &AtomicBool) -> Result<f64> {
    if cancel.load(Ordering::Relaxed) {
        return Err(CoreError::Cancelled);
    }
    simulate(model, gain, false, Some(cancel)).map(|o| o.metrics.cost)
}

/// Costs `J` of `model` under each schedule in `gains`, in order.
///
/// Runs on the current rayon pool (see [`with_threads`]). A set `cancel` flag makes the
/// whole batch return [`CoreError::Cancelled`] promptly: it is read before every run and
/// every few dozen steps inside one.
pub fn cost_batch(model: &Model, gains: &[GainSchedule], cancel: &AtomicBool) -> Result<Vec<f64>> {
    check_rows(gains.len())?;
    gains
        .par_iter()
        .with_max_len(1)
        .map(|g| row_cost(model, g, cancel))
        .collect()
}

/// Costs `J` of the paper FLC for each row of 9 output-MF parameters (docs/MODEL.md §4).
///
/// Every row is validated first (the error names the first bad row), then each run builds
/// its own fuzzy system: the memory per row is the row and its cost, whatever the batch
/// size, and nothing of a run outlives it.
pub fn paper_cost_batch(model: &Model, rows: &[[f64; 9]], cancel: &AtomicBool) -> Result<Vec<f64>> {
    check_rows(rows.len())?;
    for (i, p) in rows.iter().enumerate() {
        if i % 4096 == 0 && cancel.load(Ordering::Relaxed) {
            return Err(CoreError::Cancelled);
        }
        paper_schedule(i, p)?;
    }
    rows.par_iter()
        .enumerate()
        .with_max_len(1)
        .map(|(i, p)| row_cost(model, &paper_schedule(i, p)?, cancel))
        .collect()
}

/// Builds the paper's fuzzy schedule for every row of 9 output-MF parameters (docs/MODEL.md §4),
/// validating each row; the error names the row.
pub fn paper_schedules(rows: &[[f64; 9]]) -> Result<Vec<GainSchedule>> {
    check_rows(rows.len())?;
    rows.iter()
        .enumerate()
        .map(|(i, p)| paper_schedule(i, p))
        .collect()
}

/// The paper's schedule for row `i`; an error names the row.
fn paper_schedule(i: usize, p: &[f64; 9]) -> Result<GainSchedule> {
    paper_system(p)
        .map(|s| GainSchedule::Fuzzy(Box::new(s)))
        .map_err(|e| match e {
            CoreError::OutOfRange {
                field,
                value,
                allowed,
            } => CoreError::OutOfRange {
                field: format!("params[{i}]: {field}"),
                value,
                allowed,
            },
            CoreError::NonFinite { field } => CoreError::NonFinite {
                field: format!("params[{i}]: {field}"),
            },
            CoreError::Invalid { field, reason } => CoreError::Invalid {
                field: format!("params[{i}]: {field}"),
                reason,
            },
            other => other,
        })
}

/// Runs `f` on a dedicated pool of `threads` threads, or on rayon's global pool (sized by
/// `RAYON_NUM_THREADS` or the core count) when `threads` is `None`.
pub fn with_threads<T: Send>(threads: Option<usize>, f: impl FnOnce() -> T + Send) -> Result<T> {
    match threads {
        None => Ok(f()),
        Some(0) => Err(CoreError::OutOfRange {
            field: "workers".into(),
            value: 0.0,
            allowed: ">= 1".into(),
        }),
        Some(n) if n > MAX_WORKERS => Err(CoreError::OutOfRange {
            field: "workers".into(),
            value: n as f64,
            allowed: format!("1 to {MAX_WORKERS}"),
        }),
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| CoreError::invalid("workers", e.to_string()))?;
            Ok(pool.install(f))
        }
    }
}
