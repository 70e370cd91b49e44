//! The one way a heavy call runs: on a worker thread, without the interpreter lock, with
//! Ctrl-C polled and a panic turned into an exception.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Condvar, Mutex};
use std::time::Duration;

use pyo3::prelude::*;

use crate::error::CoreError;

use super::errors::to_pyerr;

/// How often a waiting call lets Python look for signals: Ctrl-C is seen within this
/// time, and the core stops within a few dozen steps of it.
const POLL: Duration = Duration::from_millis(5);

/// Runs `work` on a worker thread without the interpreter lock, polling for signals.
pub(super) fn run_interruptible<T: Send>(
    py: Python<'_>,
    work: impl FnOnce(&AtomicBool) -> Result<T, CoreError> + Send,
) -> PyResult<T> {
    let cancel = AtomicBool::new(false);
    let slot: (Mutex<Option<Result<T, CoreError>>>, Condvar) = (Mutex::new(None), Condvar::new());
    std::thread::scope(|scope| {
        scope.spawn(|| {
            // A bug must surface as an exception, never abort the interpreter.
            let out = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| work(&cancel)))
                .unwrap_or_else(|panic| {
                    let what = panic
                        .downcast_ref::<&str>()
                        .map(|s| s.to_string())
                        .or_else(|| panic.downcast_ref::<String>().cloned())
                        .unwrap_or_else(|| "unknown panic".to_string());
                    Err(CoreError::invalid(
                        "internal",
                        format!("core failure: {what}"),
                    ))
                });
            *slot.0.lock().unwrap_or_else(|e| e.into_inner()) = Some(out);
            slot.1.notify_all();
        });
        loop {
            let done = py.detach(|| {
                let guard = slot.0.lock().unwrap_or_else(|e| e.into_inner());
                let (mut guard, _) = slot
                    .1
                    .wait_timeout_while(guard, POLL, |r| r.is_none())
                    .unwrap_or_else(|e| e.into_inner());
                guard.take()
            });
            if let Some(result) = done {
                return result.map_err(to_pyerr);
            }
            if let Err(interrupt) = py.check_signals() {
                // The worker sees the flag within a few thousand steps; the scope joins it.
                cancel.store(true, Ordering::Relaxed);
                return Err(interrupt);
            }
        }
    })
}
