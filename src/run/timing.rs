//! The `--profile` timing tree: the step's phases, the outputs by kind, and the rest.

use super::schedule::OutputKind;
use crate::mps::Simulation;
use std::time::Instant;

/// Wall seconds spent on each kind of output.
#[derive(Debug, Default, Clone)]
pub(super) struct OutputTimes(Vec<(OutputKind, f64)>);

impl OutputTimes {
    /// Add the time since `since` to `kind`.
    pub(super) fn lap(&mut self, kind: OutputKind, since: Instant) {
        let secs = since.elapsed().as_secs_f64();
        match self.0.iter_mut().find(|e| e.0 == kind) {
            Some(e) => e.1 += secs,
            None => self.0.push((kind, secs)),
        }
    }

    /// Seconds spent on `kind`.
    fn of(&self, kind: OutputKind) -> f64 {
        self.0.iter().find(|e| e.0 == kind).map_or(0.0, |e| e.1)
    }

    /// Seconds spent on all outputs.
    pub(super) fn total(&self) -> f64 {
        OutputKind::ALL.iter().map(|&k| self.of(k)).sum()
    }
}

/// The timing tree: the step's phases (from `Simulation::timings`), the outputs, and the rest
/// of the session's `wall` seconds.
pub(super) fn timing_tree(
    sim: &Simulation,
    out: &OutputTimes,
    wall: f64,
    steps: u64,
    fluid: usize,
) -> String {
    let phases = sim.timings.phases();
    let step_s: f64 = phases.iter().map(|p| p.1).sum();
    let w = wall.max(1e-12);
    let line = |name: &str, secs: f64, indent: usize, extra: String| {
        format!(
            "{:indent$}{name:<width$} {secs:>9.3} s {:>6.1} %{extra}\n",
            "",
            100.0 * secs / w,
            indent = indent,
            width = 34 - indent
        )
    };
    let per = |secs: f64| {
        format!(
            "  {:.3} us/step, {:.1} ns/particle-step",
            1e6 * secs / steps.max(1) as f64,
            1e9 * secs / (steps.max(1) as f64 * fluid.max(1) as f64)
        )
    };
    let mut t = format!(
        "timing (--profile): {wall:.3} s wall, {steps} steps, {fluid} fluid particles, {} threads\n",
        rayon::current_num_threads()
    );
    t += &line("time steps", step_s, 2, per(step_s));
    for (name, secs) in phases {
        let extra = if name == "viscous prediction" && sim.params.implicit {
            format!(
                "  implicit: {:.2} CG iterations per step",
                sim.counters.cg_iterations as f64 / sim.state.step.max(1) as f64
            )
        } else if name == "pressure correction" && sim.params.min_distance > 0.0 {
            format!(
                "{}; {:.2} particles moved apart per step",
                per(secs),
                sim.counters.separated as f64 / sim.state.step.max(1) as f64
            )
        } else {
            per(secs)
        };
        t += &line(name, secs, 4, extra);
    }
    t += &line("output", out.total(), 2, String::new());
    for kind in OutputKind::ALL {
        t += &line(kind.label(), out.of(kind), 4, String::new());
    }
    t += &line(
        "rest (progress, loop)",
        (wall - step_s - out.total()).max(0.0),
        2,
        String::new(),
    );
    t
}
