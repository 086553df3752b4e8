//! When each output is due: one `Clock` per `OutputKind`, set up by one line each in
//! `Schedule::new`. The schedule is derived from t alone, so a resumed run continues it exactly
//! as the uninterrupted run would have.

use crate::config::OutputConfig;

/// The kinds of output, in the order they are written after a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputKind {
    /// A row of `series.csv` and `/series/` of `case.h5`, every `output.interval`.
    Series,
    /// A depth profile (`profiles/` and `case.h5`) at each of `output.profile_times`.
    Profiles,
    /// A VTK snapshot, every `output.snapshot_every`.
    Snapshots,
    /// A checkpoint, every `output.checkpoint_every` (and on wall-clock time or a signal).
    Checkpoints,
}

impl OutputKind {
    /// Every kind, in writing order.
    pub const ALL: [OutputKind; 4] = [
        OutputKind::Series,
        OutputKind::Profiles,
        OutputKind::Snapshots,
        OutputKind::Checkpoints,
    ];

    /// Label in the `--profile` timing tree.
    pub fn label(self) -> &'static str {
        match self {
            OutputKind::Series => "series (series.csv + case.h5)",
            OutputKind::Profiles => "depth profiles",
            OutputKind::Snapshots => "VTK snapshots",
            OutputKind::Checkpoints => "checkpoints",
        }
    }
}

/// When one kind of output is due.
#[derive(Debug, Clone)]
enum Clock {
    /// At k·every, capped at `cap`; `k` is the next event.
    Every {
        every: f64,
        cap: f64,
        k: u64,
        /// Steps end on its events (else they are only checked after each step).
        lands: bool,
        /// Also written at t = 0 on a fresh run.
        at_start: bool,
    },
    /// At listed times (sorted, distinct); `next` indexes the next one.
    At { times: Vec<f64>, next: usize },
    /// Never.
    Off,
}

impl Clock {
    /// Periodic from t0.
    fn every(every: f64, cap: f64, t0: f64, eps: f64, lands: bool, at_start: bool) -> Clock {
        Clock::Every {
            every,
            cap,
            k: next_index(t0, every, cap, eps),
            lands,
            at_start,
        }
    }

    /// The next event time (infinite when none).
    fn next(&self) -> f64 {
        match self {
            Clock::Every { every, cap, k, .. } => (*k as f64 * every).min(*cap),
            Clock::At { times, next } => times.get(*next).copied().unwrap_or(f64::INFINITY),
            Clock::Off => f64::INFINITY,
        }
    }
}

/// The output schedule of a run.
#[derive(Debug, Clone)]
pub struct Schedule {
    clocks: Vec<(OutputKind, Clock)>,
    t_end: f64,
    /// Times within eps of an event count as at it, s.
    pub eps: f64,
}

impl Schedule {
    /// The schedule of a run that stands at `t0` (0 on a fresh run, s) and ends at `t_end` (s).
    pub fn new(o: &OutputConfig, t_end: f64, t0: f64, resumed: bool) -> Schedule {
        let eps = 1e-12 * t_end.max(1.0);
        let mut times: Vec<f64> = o.profile_times.clone();
        times.sort_by(f64::total_cmp);
        times.dedup();
        // On a fresh run the profiles at t = 0 are still to be written (`start`).
        let next = if resumed {
            times.iter().filter(|&&p| t0 >= p - eps).count()
        } else {
            0
        };
        let clock = |kind| match kind {
            OutputKind::Series => Clock::every(o.interval, t_end, t0, eps, true, true),
            OutputKind::Profiles => Clock::At {
                times: times.clone(),
                next,
            },
            OutputKind::Snapshots => match o.snapshot_every {
                Some(e) => Clock::every(e, t_end, t0, eps, true, true),
                None => Clock::Off,
            },
            OutputKind::Checkpoints => match o.checkpoint_every {
                Some(e) => Clock::every(e, f64::INFINITY, t0, eps, false, false),
                None => Clock::Off,
            },
        };
        Schedule {
            clocks: OutputKind::ALL.iter().map(|&k| (k, clock(k))).collect(),
            t_end,
            eps,
        }
    }

    fn clock(&mut self, kind: OutputKind) -> &mut Clock {
        let c = self.clocks.iter_mut().find(|c| c.0 == kind);
        &mut c.expect("every kind has a clock").1
    }

    /// The time the next step must not pass: the next event of a kind that steps land on, or
    /// t_end, s.
    pub fn stop(&self) -> f64 {
        self.clocks
            .iter()
            .filter(|(_, c)| !matches!(c, Clock::Every { lands: false, .. }))
            .map(|(_, c)| c.next())
            .fold(self.t_end, f64::min)
    }

    /// True while t is short of t_end.
    pub fn running(&self, t: f64) -> bool {
        t < self.t_end - self.eps
    }

    /// The outputs of a fresh run at t = 0, with the time each is labelled with; the listed
    /// times at 0 are consumed, periodic clocks stay as they are.
    pub fn start(&mut self) -> Vec<(OutputKind, f64)> {
        let eps = self.eps;
        let mut due = Vec::new();
        for (kind, c) in &mut self.clocks {
            match c {
                Clock::Every { at_start: true, .. } => due.push((*kind, 0.0)),
                Clock::At { times, next } => {
                    while *next < times.len() && times[*next] <= eps {
                        due.push((*kind, 0.0));
                        *next += 1;
                    }
                }
                _ => {}
            }
        }
        due
    }

    /// When `kind` is due at `t`: the event time it is labelled with.
    pub fn due(&self, kind: OutputKind, t: f64) -> Option<f64> {
        let c = &self.clocks.iter().find(|c| c.0 == kind)?.1;
        let at = c.next();
        (t >= at - self.eps).then_some(at)
    }

    /// `kind` was written at `t`: advance its clock past t.
    pub fn done(&mut self, kind: OutputKind, t: f64) {
        let eps = self.eps;
        match self.clock(kind) {
            Clock::Every { every, cap, k, .. } => *k = next_index(t, *every, *cap, eps),
            Clock::At { next, .. } => *next += 1,
            Clock::Off => {}
        }
    }
}

/// Smallest k ≥ 1 with t < min(k·every, t_end) − eps: the index of the next event of a schedule
/// k·every (capped at t_end) once every event up to t has been handled. A resumed run derives
/// its schedule from the checkpoint's t with this, exactly as the loop advanced it.
fn next_index(t: f64, every: f64, t_end: f64, eps: f64) -> u64 {
    let at = |k: u64| (k as f64 * every).min(t_end);
    let mut k = ((t / every).floor().max(1.0)) as u64;
    while k > 1 && t < at(k - 1) - eps {
        k -= 1;
    }
    while t >= at(k) - eps && (k as f64 * every) < t_end {
        k += 1;
    }
    k
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn next_index_after_each_event() {
        let eps = 1e-12;
        assert_eq!(next_index(0.0, 0.1, 1.0, eps), 1);
        assert_eq!(next_index(0.1, 0.1, 1.0, eps), 2);
        assert_eq!(next_index(0.1 - 1e-13, 0.1, 1.0, eps), 2);
        assert_eq!(next_index(0.25, 0.1, 1.0, eps), 3);
        // Capped at t_end: the last event is t_end itself.
        assert_eq!(next_index(0.95, 0.3, 1.0, eps), 4);
        assert_eq!(next_index(1.0, 0.3, 1.0, eps), 4);
    }
}
