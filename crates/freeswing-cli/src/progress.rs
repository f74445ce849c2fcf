//! A progress bar on stderr for long runs, shown only when stderr is a terminal.

use std::io::{IsTerminal, Write};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Progress of `total` steps.
pub(crate) struct Progress {
    label: &'static str,
    total: usize,
    shown: bool,
    last: Mutex<Instant>,
}

impl Progress {
    /// A bar for `total` steps; silent when stderr is not a terminal or `quiet`.
    pub(crate) fn new(label: &'static str, total: usize, quiet: bool) -> Progress {
        Progress {
            label,
            total: total.max(1),
            shown: !quiet && std::io::stderr().is_terminal(),
            last: Mutex::new(Instant::now() - Duration::from_secs(1)),
        }
    }

    /// Reports `done` steps finished (callable from any thread; redraws at most 10 times a second).
    pub(crate) fn set(&self, done: usize) {
        if !self.shown {
            return;
        }
        let Ok(mut last) = self.last.lock() else {
            return;
        };
        if last.elapsed() < Duration::from_millis(100) && done < self.total {
            return;
        }
        *last = Instant::now();
        let frac = done as f64 / self.total as f64;
        let width = 30;
        let filled = (frac * width as f64).round() as usize;
        let bar: String = "#".repeat(filled) + &".".repeat(width - filled.min(width));
        let mut err = std::io::stderr().lock();
        let _ = write!(err, "\r{} [{bar}] {:>3.0}%", self.label, frac * 100.0);
        let _ = err.flush();
    }

    /// Clears the bar.
    pub(crate) fn finish(&self) {
        if self.shown {
            let mut err = std::io::stderr().lock();
            let _ = write!(err, "\r{}\r", " ".repeat(self.label.len() + 40));
            let _ = err.flush();
        }
    }
}
