//! The progress of a sweep on standard error: on a terminal an indicatif bar (runs done, rate,
//! time left); elsewhere — a batch job's log — a line every few seconds,
//! `sweep: 250/1000 runs (25.0%), 27.5 runs/s, ETA 27 s`, every `GIMBALGEN_PROGRESS_S`
//! seconds (default 10; 0 writes one per run).

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// Seconds between two progress lines in a log, unless `GIMBALGEN_PROGRESS_S` says otherwise.
const LOG_INTERVAL_S: f64 = 10.0;

/// The progress of `total` runs, counted from any thread.
pub struct SweepProgress {
    total: u64,
    done: AtomicU64,
    start: Instant,
    shown: Shown,
}

enum Shown {
    Bar(ProgressBar),
    Lines {
        interval: Duration,
        last: Mutex<Instant>,
    },
}

impl SweepProgress {
    /// Progress of `total` runs, a bar on a terminal and lines otherwise.
    pub fn new(total: usize) -> Self {
        let total = total as u64;
        let shown = if std::io::stderr().is_terminal() {
            let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
            bar.set_style(
                ProgressStyle::with_template(
                    "sweep [{bar:30}] {pos}/{len} runs, {per_sec}, {eta} left",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("#>-"),
            );
            Shown::Bar(bar)
        } else {
            let interval = std::env::var("GIMBALGEN_PROGRESS_S")
                .ok()
                .and_then(|s| s.trim().parse::<f64>().ok())
                .filter(|s| s.is_finite() && *s >= 0.0)
                .unwrap_or(LOG_INTERVAL_S);
            Shown::Lines {
                interval: Duration::from_secs_f64(interval),
                last: Mutex::new(Instant::now()),
            }
        };
        Self {
            total,
            done: AtomicU64::new(0),
            start: Instant::now(),
            shown,
        }
    }

    /// One more run is done.
    pub fn inc(&self) {
        match &self.shown {
            Shown::Bar(bar) => bar.inc(1),
            Shown::Lines { interval, last } => {
                // Counted under the lock, so that the lines' counts never go back.
                let Ok(mut last) = last.lock() else { return };
                let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
                if last.elapsed() >= *interval {
                    *last = Instant::now();
                    eprintln!("{}", line(done, self.total, self.start.elapsed()));
                }
            }
        }
    }

    /// Clears the bar.
    pub fn finish(&self) {
        if let Shown::Bar(bar) = &self.shown {
            bar.finish_and_clear();
        }
    }
}

/// `sweep: 250/1000 runs (25.0%), 27.5 runs/s, ETA 27 s`.
fn line(done: u64, total: u64, elapsed: Duration) -> String {
    let seconds = elapsed.as_secs_f64();
    let rate = done as f64 / seconds.max(1e-9);
    let left = total.saturating_sub(done) as f64 / rate;
    format!(
        "sweep: {done}/{total} runs ({:.1}%), {rate:.1} runs/s, ETA {left:.0} s",
        100.0 * done as f64 / total.max(1) as f64
    )
}

#[cfg(test)]
mod tests {
    use super::line;
    use std::time::Duration;

    #[test]
    fn a_log_line_gives_the_count_the_rate_and_the_time_left() {
        assert_eq!(
            line(250, 1000, Duration::from_secs(10)),
            "sweep: 250/1000 runs (25.0%), 25.0 runs/s, ETA 30 s"
        );
    }
}
