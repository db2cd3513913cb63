//! Progress on stderr, never with --quiet: on a terminal a bar, shown once a run has taken a
//! second; elsewhere (a log file, a pipe) a plain line every [`LINE_EVERY`], so that an
//! hour-long sweep in a batch job says how far it is.

use crate::sweep::SweepObserver;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// How often a plain progress line is written where stderr is not a terminal
/// (`CABLEDAMP_PROGRESS_EVERY_S` sets another interval, in seconds).
pub const LINE_EVERY: Duration = Duration::from_secs(30);

fn line_every() -> Duration {
    std::env::var("CABLEDAMP_PROGRESS_EVERY_S")
        .ok()
        .and_then(|v| v.parse::<f64>().ok())
        .filter(|s| s.is_finite() && *s >= 0.0 && *s < 1e6)
        .map_or(LINE_EVERY, Duration::from_secs_f64)
}

/// A progress bar that appears after one second.
pub struct Progress {
    bar: ProgressBar,
    started: Instant,
    shown: AtomicBool,
    quiet: bool,
    /// Where stderr is no terminal: when the last plain line was written, and the stage.
    line: Option<Mutex<(Instant, String)>>,
    every: Duration,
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
        let now = Instant::now();
        Self {
            bar,
            started: now,
            shown: AtomicBool::new(false),
            quiet,
            line: (!std::io::stderr().is_terminal()).then(|| Mutex::new((now, what.to_string()))),
            every: line_every(),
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
        if let (false, Some(line)) = (self.quiet, &self.line) {
            // try_lock: a worker that finds another writing goes on.
            if let Ok(mut last) = line.try_lock()
                && last.0.elapsed() >= self.every
            {
                last.0 = Instant::now();
                let (done, total) = (self.bar.position(), self.bar.length().unwrap_or(0));
                let elapsed = self.started.elapsed().as_secs_f64();
                let left = if done > 0 && total >= done {
                    format!(
                        ", about {:.0} s left",
                        elapsed * (total - done) as f64 / done as f64
                    )
                } else {
                    String::new()
                };
                eprintln!(
                    "{}: {done} of {total} ({:.1} %) after {elapsed:.0} s{left}",
                    last.1,
                    100.0 * done as f64 / total.max(1) as f64
                );
            }
            return;
        }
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
        if let Some(line) = &self.line
            && let Ok(mut last) = line.lock()
        {
            last.1 = what.to_string();
        }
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
