//! The driver loop: step to t_end, writing what the schedule says is due after each step, a
//! checkpoint on a signal, and the summary at the end.

use super::error::{Interrupted, RunError};
use super::output::{Now, Outputs};
use super::progress::Progress;
use super::schedule::{OutputKind, Schedule};
use super::timing::timing_tree;
use super::{build_simulation, describe, RunOptions, RunSummary};
use crate::analysis::Diagnostics;
use crate::config::{config_hash, LoadedCase};
use crate::io::checkpoint::{same_version, Checkpoint, WCMPS_VERSION};
use crate::io::{particles, signals};
use crate::mps::Simulation;
use crate::scene;
use crate::state::{DtLimit, Kind};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The simulation to run: built at t = 0, or from the checkpoint; with the wall seconds and
/// the per-limit step counts so far.
type Start = (Simulation, f64, [u64; DtLimit::COUNT], Option<PathBuf>);

fn start(case: &LoadedCase, resume: Option<(PathBuf, Checkpoint)>) -> Start {
    match resume {
        None => (build_simulation(case), 0.0, [0u64; DtLimit::COUNT], None),
        Some((path, ck)) => {
            eprintln!(
                "resuming from {} (t = {} s, step {})",
                path.display(),
                ck.state.t,
                ck.state.step
            );
            if !same_version(&ck.wcmps_version) {
                eprintln!(
                    "warning: --resume-other-version: the checkpoint was written by wcmps {}, \
                     this is wcmps {WCMPS_VERSION}; the results after t = {} s come from this version",
                    ck.wcmps_version, ck.state.t
                );
            } else if ck.wcmps_version != WCMPS_VERSION {
                eprintln!(
                    "note: the checkpoint was written by wcmps {}, this is wcmps {WCMPS_VERSION}",
                    ck.wcmps_version
                );
            }
            let c = &case.config;
            let sc = scene::build(c);
            let params = crate::resolve::params(c, &sc);
            let mut sim = Simulation::new(params, ck.state);
            sim.nb.rebuilds = ck.rebuilds;
            sim.counters.cg_iterations = ck.cg_iterations;
            sim.counters.ppe_iterations = ck.ppe_iterations;
            (sim, ck.wall_s, ck.limit_steps, Some(path))
        }
    }
}

/// Run `case` in `dir` (prepared, or holding the checkpoint `resume` of this case).
pub(super) fn run_in(
    case: &LoadedCase,
    dir: &Path,
    opts: &RunOptions,
    resume: Option<(PathBuf, Checkpoint)>,
) -> Result<RunSummary, RunError> {
    let c = &case.config;
    let stop_flag = signals::install();
    let (mut sim, wall0, mut limit_steps, resumed) = start(case, resume);
    let name = c.name.clone().unwrap_or_default();
    if !opts.quiet {
        eprintln!(
            "wcmps {} case `{name}` (config hash {})",
            crate::build::BUILD,
            config_hash(c)
        );
        if let Some(note) = &c.numerics.pressure_auto {
            eprintln!("pressure choice       {note}");
        }
        eprint!("{}", describe(&sim));
    }
    let t_end = c.run.t_end;
    let mut sched = Schedule::new(&c.output, t_end, sim.state.t, resumed.is_some());
    let fresh = resumed.is_none();
    let mut out = Outputs::open(case, dir, &sim, resumed)?;
    let start = Instant::now();
    let wall = |start: &Instant| wall0 + start.elapsed().as_secs_f64();
    sim.profile = opts.profile;
    if fresh {
        for (kind, at) in sched.start() {
            let now = Now {
                sim: &sim,
                wall_s: 0.0,
                limit_steps,
            };
            out.write(kind, at, &now)?;
        }
    }
    let steps0 = sim.state.step;
    let mut progress = Progress::new(name, t_end, steps0, opts.quiet, opts.progress.clone());
    let fluid = sim.state.count(Kind::Fluid);
    while sched.running(sim.state.t) {
        sim.step(sched.stop()).inspect_err(|_| out.flush())?;
        limit_steps[sim.state.dt_limit.code() as usize] += 1;
        let t = sim.state.t;
        let interrupted = signals::requested(&stop_flag);
        for kind in OutputKind::ALL {
            let forced =
                kind == OutputKind::Checkpoints && (interrupted || out.checkpoint_wall_due());
            let Some(at) = sched.due(kind, t).or(forced.then_some(t)) else {
                continue;
            };
            let now = Now {
                sim: &sim,
                wall_s: wall(&start),
                limit_steps,
            };
            out.write(kind, at, &now)?;
            sched.done(kind, t);
            if kind == OutputKind::Series {
                progress.row(&sim);
            }
        }
        if interrupted {
            let _ = out.sync();
            progress.finish();
            return Err(Interrupted {
                t,
                step: sim.state.step,
                checkpoint: out.last_checkpoint(),
            }
            .into());
        }
    }
    progress.finish();
    out.sync()?;
    if !out.checkpointed(sim.state.step) {
        let now = Now {
            sim: &sim,
            wall_s: wall(&start),
            limit_steps,
        };
        out.write(OutputKind::Checkpoints, sim.state.t, &now)?;
    }
    let run_wall = start.elapsed().as_secs_f64();
    let summary = summarize(&sim, wall0 + run_wall, &limit_steps, fluid, t_end);
    if !opts.quiet {
        report(&sim, &summary, out.times.total(), run_wall, steps0);
    }
    if opts.profile {
        let tree = timing_tree(&sim, &out.times, run_wall, sim.state.step - steps0, fluid);
        eprint!("{tree}");
    }
    // WCMPS_DUMP=1: also write the final particles as CSV (for quick checks and the post tests).
    if std::env::var_os("WCMPS_DUMP").is_some() {
        particles::write_csv(&dir.join("particles.csv"), &sim.state)?;
    }
    Ok(summary)
}

fn summarize(
    sim: &Simulation,
    wall_s: f64,
    limit_steps: &[u64; DtLimit::COUNT],
    fluid: usize,
    t_end: f64,
) -> RunSummary {
    let d = Diagnostics::of(&sim.state, &sim.params);
    let dt_limits: BTreeMap<&'static str, u64> = limit_steps
        .iter()
        .enumerate()
        .filter(|(_, &n)| n > 0)
        .filter_map(|(k, &n)| DtLimit::from_code(k as u8).map(|l| (l.name(), n)))
        .collect();
    RunSummary {
        steps: sim.state.step,
        wall_s,
        fluid_particles: fluid,
        boundary_particles: sim.state.len() - fluid,
        particle_steps_per_s: (fluid as f64 * sim.state.step as f64) / wall_s.max(1e-9),
        dt_limits,
        final_front_x: d.front_x,
        t_end,
        cg_iterations: sim.counters.cg_iterations,
        ppe_iterations: sim.counters.ppe_iterations,
    }
}

/// The closing lines on stderr.
fn report(sim: &Simulation, summary: &RunSummary, out_s: f64, run_wall: f64, steps0: u64) {
    eprintln!(
        "done: {} steps in {:.2} s ({:.3e} particle-steps/s); time-step limits: {}; front {:.4} m; \
         output took {:.3} s ({:.1} % of this session's {:.2} s)",
        summary.steps,
        summary.wall_s,
        summary.particle_steps_per_s,
        summary
            .dt_limits
            .iter()
            .map(|(k, v)| format!("{k} {v}"))
            .collect::<Vec<_>>()
            .join(", "),
        summary.final_front_x,
        out_s,
        100.0 * out_s / run_wall.max(1e-9),
        run_wall
    );
    if sim.params.implicit {
        let steps = (sim.state.step - steps0).max(1);
        eprintln!(
            "implicit viscosity: {:.2} conjugate-gradient iterations per step (last solve: {}, \
             relative residual {:.1e})",
            sim.counters.cg_iterations as f64 / steps as f64,
            sim.counters.last_cg.iterations,
            sim.counters.last_cg.relative_residual
        );
    }
    if sim.params.semi_implicit() {
        let steps = (sim.state.step - steps0).max(1);
        let e = &sim.counters.last_ppe;
        eprintln!(
            "pressure Poisson equation: {:.2} conjugate-gradient iterations per step (last solve: \
             {}, relative residual {:.1e}, {} unknowns; fluid on the surface {}, of which below \
             the density threshold {}, with few neighbours {})",
            sim.counters.ppe_iterations as f64 / steps as f64,
            e.iterations,
            e.relative_residual,
            e.unknowns,
            e.surface,
            e.low_density,
            e.few_neighbours
        );
    }
}
