//! Many runs of one model in parallel: the fitness evaluation behind the PSO.
//!
//! Every run is independent and reads only the shared immutable `Model`, so the costs are
//! bit-identical for any thread count; rayon's work stealing balances runs that end early
//! (diverged) against full-length ones.

use std::sync::atomic::AtomicBool;

use rayon::prelude::*;

use super::simulate::simulate;
use crate::error::{CoreError, Result};
use crate::fuzzy::paper::paper_system;
use crate::model::schedule::GainSchedule;
use crate::model::Model;

/// Costs `J` of `model` under each schedule in `gains`, in order.
///
/// Runs on the current rayon pool (see [`with_threads`]). A set `cancel` flag makes the
/// whole batch return [`CoreError::Cancelled`] promptly.
pub fn cost_batch(model: &Model, gains: &[GainSchedule], cancel: &AtomicBool) -> Result<Vec<f64>> {
    gains
        .par_iter()
        .with_max_len(1)
        .map(|g| simulate(model, g, false, Some(cancel)).map(|o| o.metrics.cost))
        .collect()
}

/// Builds the paper's fuzzy schedule for every row of 9 output-MF parameters (docs/MODEL.md §4),
/// validating each row; the error names the row.
pub fn paper_schedules(rows: &[[f64; 9]]) -> Result<Vec<GainSchedule>> {
    rows.iter()
        .enumerate()
        .map(|(i, p)| {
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
        })
        .collect()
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
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| CoreError::invalid("workers", e.to_string()))?;
            Ok(pool.install(f))
        }
    }
}
