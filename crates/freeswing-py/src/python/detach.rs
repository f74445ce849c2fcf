//! Long computations: run without the GIL on a worker thread, while the calling thread waits
//! detached from the interpreter and looks for Ctrl-C (and other signals) between waits.
//!
//! After Ctrl-C the call returns at once with `KeyboardInterrupt`, and the interrupted
//! computation ends at its next progress report ([`Stop::check`] unwinds from it, as the
//! library's `ProgressFn` allows): a map after the rows under way, a workspace after the batch
//! of samples or the pass of solves under way, a trace after the starts under way. It runs on a
//! thread pool of its own, so that a later call never queues behind what is left of it.

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{RecvTimeoutError, channel};
use std::time::Duration;

/// How often the waiting thread looks for signals.
const POLL: Duration = Duration::from_millis(50);

/// The stop flag a computation's progress callback consults ([`Stop::check`]).
#[derive(Clone, Default)]
pub(crate) struct Stop(Arc<AtomicBool>);

/// The unwinding payload that ends a stopped computation.
struct Stopped;

impl Stop {
    /// Ends the computation (by unwinding to [`run`]'s worker) when the caller was interrupted.
    /// Called from progress callbacks, on any of the library's threads.
    pub(crate) fn check(&self) {
        if self.0.load(Ordering::Relaxed) {
            std::panic::resume_unwind(Box::new(Stopped));
        }
    }
}

/// Runs `work` on a worker thread without the GIL; the calling thread waits detached (other
/// Python threads run) and checks for signals every [`POLL`]. On Ctrl-C the signal's exception
/// (`KeyboardInterrupt`) is raised at once and the worker is told to stop at its next progress
/// report, its result dropped. A panic in the library is a `RuntimeError`, never a crash.
pub(crate) fn run<T, F>(py: Python<'_>, work: F) -> PyResult<T>
where
    T: Send + 'static,
    F: FnOnce(&Stop) -> PyResult<T> + Send + 'static,
{
    let stop = Stop::default();
    let (tx, mut rx) = channel();
    let worker_stop = stop.clone();
    let pool = rayon::ThreadPoolBuilder::new()
        .thread_name(|i| format!("freeswing-{i}"))
        .build()
        .map_err(|e| PyRuntimeError::new_err(format!("cannot start worker threads: {e}")))?;
    std::thread::Builder::new()
        .name("freeswing".into())
        .spawn(move || {
            let out = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                pool.install(|| work(&worker_stop))
            }));
            // The receiver is gone when the caller was interrupted: nothing to hand back.
            let _ = tx.send(out);
        })
        .map_err(|e| PyRuntimeError::new_err(format!("cannot start a worker thread: {e}")))?;
    loop {
        // The receiver goes into the detached wait and comes back (it may not be shared).
        let (got, back) = py.detach(move || (rx.recv_timeout(POLL), rx));
        rx = back;
        match got {
            Ok(Ok(result)) => return result,
            Ok(Err(panic)) => {
                let what = panic
                    .downcast_ref::<String>()
                    .map(String::as_str)
                    .or_else(|| panic.downcast_ref::<&str>().copied())
                    .unwrap_or("a panic");
                return Err(PyRuntimeError::new_err(format!(
                    "freeswing failed internally ({what}); please report it"
                )));
            }
            Err(RecvTimeoutError::Timeout) => {
                if let Err(e) = py.check_signals() {
                    stop.0.store(true, Ordering::Relaxed);
                    return Err(e);
                }
            }
            Err(RecvTimeoutError::Disconnected) => {
                return Err(PyRuntimeError::new_err(
                    "the worker thread ended without a result",
                ));
            }
        }
    }
}
