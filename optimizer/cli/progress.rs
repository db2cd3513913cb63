//! Progress bars on stderr: shown only once a run has taken a second, only on a terminal, and
//! never with --quiet.

use crate::sweep::SweepObserver;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// A progress bar that appears after one second.
pub struct Progress {
    bar: ProgressBar,
    started: Instant,
    shown: AtomicBool,
    quiet: bool,
}

impl Progress {
    /// A hidden bar for `total` units of `what`.
    pub fn new(total: u64, what: &str, quiet: bool) -> Self {
        let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::hidden());
        bar.set_style(
            ProgressStyle::with_template(&format!(
                "{{spinner}} {what} [{{bar:40}}] {{pos}}/{{len}} ({{per_sec}}, {{eta}} left)"
            ))
            .expect("valid template")
            .progress_chars("=> "),
        );
        Self {
            bar,
            started: Instant::now(),
            shown: AtomicBool::new(false),
            quiet,
        }
    }

    /// Moves the bar to `done`.
    pub fn set(&self, done: u64) {
        self.reveal();
        self.bar.set_position(done);
    }

    /// Advances the bar by one.
    pub fn tick(&self) {
        self.advance(1);
    }

    /// Advances the bar by `n`.
    pub fn advance(&self, n: u64) {
        self.reveal();
        self.bar.inc(n);
    }

    fn reveal(&self) {
        if !self.quiet
            && !self.shown.load(Ordering::Relaxed)
            && self.started.elapsed() > Duration::from_secs(1)
        {
            self.shown.store(true, Ordering::Relaxed);
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
        }
    }

    /// Resets the bar for a new stage.
    pub fn restart(&self, total: u64, what: &str) {
        self.bar.set_length(total);
        self.bar.set_position(0);
        self.bar.set_message(what.to_string());
    }

    /// Removes the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

impl SweepObserver for Progress {
    fn progress(&self, done: u64, _total: u64) {
        self.set(done);
    }
}
