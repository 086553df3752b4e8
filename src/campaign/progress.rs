//! The campaign's progress display: an indicatif MultiProgress on a terminal (one bar per running
//! case and one for the campaign), plain stderr lines otherwise.

use super::fmt_duration;
use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::Instant;

/// Lock a mutex, a poisoned one too (a panicking case is caught and reported).
pub(super) fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// Progress display: an indicatif MultiProgress on a terminal, plain stderr lines otherwise.
pub(super) struct Progress {
    /// The bars, on a terminal.
    pub mp: Option<MultiProgress>,
    /// The campaign's own bar.
    pub overall: Option<ProgressBar>,
    quiet: bool,
    start: Instant,
    state: Mutex<ProgressState>,
}

struct ProgressState {
    /// Estimated cost of each queued case and its completed fraction.
    weight: Vec<f64>,
    frac: Vec<f64>,
    done: usize,
    failed: usize,
    running: usize,
    total: usize,
}

impl Progress {
    pub fn new(quiet: bool, total: usize, weights: Vec<f64>) -> Progress {
        let n = weights.len();
        let (mp, overall) = if !quiet && std::io::stderr().is_terminal() {
            let mp = MultiProgress::with_draw_target(ProgressDrawTarget::stderr());
            let b = mp.add(ProgressBar::new(1000));
            b.set_style(
                ProgressStyle::with_template(
                    "{prefix:.bold} [{elapsed_precise}] {bar:30.cyan/blue} {msg}",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            b.set_prefix("campaign");
            (Some(mp), Some(b))
        } else {
            (None, None)
        };
        Progress {
            mp,
            overall,
            quiet,
            start: Instant::now(),
            state: Mutex::new(ProgressState {
                weight: weights,
                frac: vec![0.0; n],
                done: 0,
                failed: 0,
                running: 0,
                total,
            }),
        }
    }

    /// A log line that does not tear the bars.
    pub fn log(&self, line: &str) {
        if self.quiet {
            return;
        }
        match &self.mp {
            Some(mp) => mp.suspend(|| eprintln!("{line}")),
            None => eprintln!("{line}"),
        }
    }

    fn overall_text(&self, s: &ProgressState) -> (f64, String) {
        let wsum: f64 = s.weight.iter().sum::<f64>().max(1e-300);
        let frac = s
            .weight
            .iter()
            .zip(&s.frac)
            .map(|(w, f)| w * f)
            .sum::<f64>()
            / wsum;
        let el = self.start.elapsed().as_secs_f64();
        let eta = if frac > 1e-6 {
            el / frac * (1.0 - frac)
        } else {
            f64::NAN
        };
        (
            frac,
            format!(
                "{}/{} done, {} running, {} failed; remaining ~{}",
                s.done,
                s.total,
                s.running,
                s.failed,
                fmt_duration(eta)
            ),
        )
    }

    fn refresh_overall(&self, s: &ProgressState) {
        if let Some(b) = &self.overall {
            let (frac, msg) = self.overall_text(s);
            b.set_position((frac * 1000.0) as u64);
            b.set_message(msg);
        }
    }

    pub fn case_bar(&self, name: &str) -> Option<ProgressBar> {
        let mp = self.mp.as_ref()?;
        let b = mp.add(ProgressBar::new(1000));
        b.set_style(
            ProgressStyle::with_template("{prefix:34} {bar:30} {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        b.set_prefix(name.to_string());
        b.set_message("starting");
        Some(b)
    }

    pub fn set_frac(&self, slot: usize, frac: f64) {
        let mut s = lock(&self.state);
        s.frac[slot] = frac;
        self.refresh_overall(&s);
    }

    pub fn started(&self) {
        let mut s = lock(&self.state);
        s.running += 1;
        self.refresh_overall(&s);
    }

    pub fn finished(&self, slot: usize, ok: bool) -> String {
        let mut s = lock(&self.state);
        s.running -= 1;
        s.frac[slot] = 1.0;
        if ok {
            s.done += 1;
        } else {
            s.failed += 1;
        }
        self.refresh_overall(&s);
        self.overall_text(&s).1
    }
}
