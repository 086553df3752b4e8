//! Progress of a run: a bar on a terminal, else a line per tenth of the run on stderr, and the
//! caller's hook.

use super::ProgressHook;
use crate::mps::Simulation;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::time::Instant;

/// The progress display of one run.
pub(super) struct Progress {
    bar: Option<ProgressBar>,
    quiet: bool,
    hook: Option<ProgressHook>,
    name: String,
    t_end: f64,
    start: Instant,
    steps0: u64,
    last_log: u32,
}

impl Progress {
    /// Progress of case `name` to `t_end` (s), from step `steps0` on.
    pub(super) fn new(
        name: String,
        t_end: f64,
        steps0: u64,
        quiet: bool,
        hook: Option<ProgressHook>,
    ) -> Progress {
        let bar = (!quiet && std::io::stderr().is_terminal()).then(|| {
            let b = ProgressBar::new(1000);
            b.set_style(
                ProgressStyle::with_template(
                    "{spinner} [{elapsed_precise}] {bar:40} {msg} (ETA {eta})",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            b
        });
        Progress {
            bar,
            quiet,
            hook,
            name,
            t_end,
            start: Instant::now(),
            steps0,
            last_log: 0,
        }
    }

    /// A series row was written.
    pub(super) fn row(&mut self, sim: &Simulation) {
        let (t, t_end) = (sim.state.t, self.t_end);
        if let Some(p) = &self.hook {
            (p.0)(t, sim.state.step);
        }
        let frac = (t / t_end).min(1.0);
        let rate =
            (sim.state.step - self.steps0) as f64 / self.start.elapsed().as_secs_f64().max(1e-9);
        if let Some(b) = &self.bar {
            b.set_position((frac * 1000.0) as u64);
            b.set_message(format!("t = {t:.3}/{t_end} s, {rate:.0} steps/s"));
        } else if !self.quiet && (frac * 10.0) as u32 > self.last_log {
            self.last_log = (frac * 10.0) as u32;
            eprintln!(
                "[{}] t = {t:.3}/{t_end} s ({:.0} %), step {}, dt {:.3e} s ({}), {rate:.0} steps/s",
                self.name,
                frac * 100.0,
                sim.state.step,
                sim.state.dt,
                sim.state.dt_limit.name()
            );
        }
    }

    /// Clear the bar.
    pub(super) fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}
