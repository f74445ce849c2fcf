//! A progress bar on stderr for long runs, shown only when stderr is a terminal.

use std::io::{IsTerminal, Write};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// A bar that follows `(done, total)` reports of one or more stages.
pub(crate) struct Progress {
    shown: bool,
    started: Instant,
    last: Mutex<Instant>,
}

impl Progress {
    /// A bar; silent when stderr is not a terminal or `quiet`.
    pub(crate) fn new(quiet: bool) -> Progress {
        let now = Instant::now();
        Progress {
            shown: !quiet && std::io::stderr().is_terminal(),
            started: now,
            last: Mutex::new(now),
        }
    }

    /// Reports `done` of `total` steps of stage `label` (callable from any thread; nothing is drawn
    /// in the first half second, then at most 10 times a second).
    pub(crate) fn set(&self, label: &str, done: usize, total: usize) {
        if !self.shown || self.started.elapsed() < Duration::from_millis(500) {
            return;
        }
        let Ok(mut last) = self.last.lock() else {
            return;
        };
        if last.elapsed() < Duration::from_millis(100) && done < total {
            return;
        }
        *last = Instant::now();
        let frac = (done as f64 / total.max(1) as f64).clamp(0.0, 1.0);
        let width = 30;
        let filled = (frac * width as f64).round() as usize;
        let bar: String = "#".repeat(filled) + &".".repeat(width - filled.min(width));
        let mut err = std::io::stderr().lock();
        let _ = write!(err, "\r{label:<6} [{bar}] {:>3.0}%", frac * 100.0);
        let _ = err.flush();
    }

    /// Clears the bar.
    pub(crate) fn finish(&self) {
        if self.shown && self.started.elapsed() >= Duration::from_millis(500) {
            let mut err = std::io::stderr().lock();
            let _ = write!(err, "\r{}\r", " ".repeat(50));
            let _ = err.flush();
        }
    }
}
