//! One workload measured: the step loop of `wcmps run` (steps landing on the same output times,
//! so the trajectory and the step count are the run's) without writing anything, timed as a
//! whole; and the same case through `run_case` itself, outputs and all, for the comparison.

use crate::config::{parse_case, ConfigError, LoadedCase};
use crate::mps::{BlowUp, Simulation};
use crate::run::{build_simulation, run_case, OutputKind, RunError, RunOptions, Schedule};
use crate::state::{DtLimit, Kind};
use std::collections::BTreeMap;
use std::time::Instant;

/// How far a workload runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stretch {
    /// From t = 0 to the case's `run.t_end`, as `wcmps run` steps it (a moving flow).
    Run,
    /// `warm` unmeasured steps, then `steps` measured ones (a lattice at rest: the cost growth
    /// with size, not what a run costs).
    Steps {
        /// Unmeasured steps first.
        warm: u64,
        /// Measured steps.
        steps: u64,
    },
}

/// A workload: a shipped case with `--set` overrides.
#[derive(Debug, Clone)]
pub struct Workload {
    /// What is run (printed).
    pub name: String,
    /// The case file's text.
    pub yaml: &'static str,
    /// Overrides, KEY=VALUE, as `--set` takes them (`run.t_end` sets the stretch).
    pub sets: Vec<String>,
    /// How far it runs.
    pub stretch: Stretch,
}

/// Steps over which the "early" rate is taken: about what the old bench measured (a short
/// stretch near rest).
pub const EARLY_STEPS: u64 = 1000;

/// One measured workload on one thread count.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Measurement {
    /// What was run.
    pub workload: String,
    /// Rayon threads.
    pub threads: usize,
    /// Fluid particles (at the start).
    pub fluid_particles: usize,
    /// Boundary particles (walls, ghosts, gate).
    pub boundary_particles: usize,
    /// Simulated time at the start of the measured stretch, s.
    pub t_start_s: f64,
    /// Simulated time at its end, s.
    pub t_end_s: f64,
    /// Measured steps.
    pub steps: u64,
    /// Wall-clock seconds of the whole measured step loop.
    pub wall_s: f64,
    /// CPU seconds of the process (all threads) during the loop, from /proc/self/stat (10 ms
    /// ticks; 0 where there is none). Below `threads x wall_s` when the cores were shared.
    pub cpu_s: f64,
    /// Fluid particle updates per wall-clock second of the whole step loop (the unit of
    /// `wcmps run`'s closing line), 1/s.
    pub particle_steps_per_s: f64,
    /// The same over the first `EARLY_STEPS` steps only (near rest, in a dam-break), 1/s;
    /// none when the loop is shorter.
    pub early_particle_steps_per_s: Option<f64>,
    /// Neighbour-list rebuilds in those first `EARLY_STEPS` steps.
    pub early_rebuilds: Option<u64>,
    /// Neighbour-list rebuilds during the loop.
    pub rebuilds: u64,
    /// Neighbour-list entries visited by the force passes per fluid particle-step.
    pub pairs_per_particle_step: f64,
    /// Neighbour-list entries visited per wall-clock second, 1/s.
    pub pair_evaluations_per_s: f64,
    /// Wall-clock nanoseconds per pair evaluation (whole loop / pairs), ns.
    pub ns_per_pair: f64,
    /// Wall-clock nanoseconds per fluid particle-step, ns.
    pub ns_per_particle_step: f64,
    /// Mean time step, s.
    pub mean_dt_s: f64,
    /// The time-step limit active in most steps.
    pub dt_limit: String,
    /// Steps per active time-step limit.
    pub dt_limits: BTreeMap<String, u64>,
    /// Share of the step time per phase (`Timings::phases`).
    pub phases: Vec<(String, f64)>,
    /// Simulated seconds per wall-clock second.
    pub sim_s_per_wall_s: f64,
    /// Conjugate-gradient iterations of the viscous solve per step (0 when explicit).
    pub cg_per_step: f64,
    /// Conjugate-gradient iterations of the pressure Poisson equation per step (0 for WC).
    pub ppe_per_step: f64,
    /// Wall-clock milliseconds per pressure Poisson solve (0 for WC), ms.
    pub pressure_solve_ms: f64,
}

/// The same workload through `run_case` (what `wcmps run` does), outputs included.
#[derive(Debug, Clone, serde::Serialize)]
pub struct RunPath {
    /// The workload.
    pub workload: String,
    /// Rayon threads.
    pub threads: usize,
    /// Steps the run took.
    pub steps: u64,
    /// The run's wall-clock seconds (its closing line's figure).
    pub wall_s: f64,
    /// CPU seconds of the process during the run (as `Measurement::cpu_s`).
    pub cpu_s: f64,
    /// The run's fluid particle-steps per second (its closing line's figure), 1/s.
    pub particle_steps_per_s: f64,
}

/// Why a workload could not be measured; each names the workload.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    /// The workload's case does not validate.
    #[error("{workload}: the workload is not a valid case: {source}")]
    Case {
        /// The workload.
        workload: String,
        /// Why.
        source: Box<ConfigError>,
    },
    /// Its thread pool cannot be built.
    #[error("{workload}: {source}")]
    Pool {
        /// The workload.
        workload: String,
        /// Why.
        source: rayon::ThreadPoolBuildError,
    },
    /// A blow-up guard stopped it.
    #[error("{workload}: the workload stopped: {source}")]
    Stopped {
        /// The workload.
        workload: String,
        /// The diagnosis.
        source: BlowUp,
    },
    /// The run path (`run_case`) failed.
    #[error("{workload}: the run path failed: {source}")]
    RunPath {
        /// The workload.
        workload: String,
        /// Why.
        source: Box<RunError>,
    },
    /// No repetition of the run path was asked for.
    #[error("{workload}: no run")]
    NoRun {
        /// The workload.
        workload: String,
    },
}

fn loaded(w: &Workload) -> Result<LoadedCase, BenchError> {
    let config = parse_case(w.yaml, "<bench>", &w.sets).map_err(|e| BenchError::Case {
        workload: w.name.clone(),
        source: Box::new(e),
    })?;
    Ok(LoadedCase {
        config,
        text: w.yaml.to_string(),
        path: "<bench>".into(),
    })
}

/// Counter values at one moment, for differences.
#[derive(Clone, Copy)]
struct Marks {
    t: f64,
    fluid_steps: u64,
    pairs: u64,
    rebuilds: u64,
    cg: u64,
    ppe: u64,
}

impl Marks {
    fn of(sim: &Simulation) -> Marks {
        Marks {
            t: sim.state.t,
            fluid_steps: sim.counters.fluid_steps,
            pairs: sim.counters.pair_visits,
            rebuilds: sim.nb.rebuilds,
            cg: sim.counters.cg_iterations,
            ppe: sim.counters.ppe_iterations,
        }
    }
}

/// CPU seconds used by this process so far (user + system, all threads), from /proc/self/stat
/// (Linux; its clock ticks are USER_HZ = 100 per second); 0 where it cannot be read.
pub fn process_cpu_s() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else {
        return 0.0;
    };
    // Fields after the command name (in parentheses, which may hold spaces): state is field 3,
    // utime field 14 and stime field 15.
    let rest = stat.rsplit_once(')').map_or("", |r| r.1);
    let f: Vec<&str> = rest.split_whitespace().collect();
    let tick = |i: usize| f.get(i).and_then(|v| v.parse::<u64>().ok()).unwrap_or(0);
    (tick(11) + tick(12)) as f64 / 100.0
}

/// What the loop returns: steps per limit, the wall and CPU time, the early rate.
struct Looped {
    limit_steps: [u64; DtLimit::COUNT],
    steps: u64,
    wall: f64,
    cpu: f64,
    /// Rate and rebuilds over the first `EARLY_STEPS` steps.
    early: Option<(f64, u64)>,
}

/// Step `sim` over the stretch, as `wcmps run`'s driver does (minus the writing).
fn step_loop(
    sim: &mut Simulation,
    case: &LoadedCase,
    stretch: Stretch,
    name: &str,
) -> Result<(Looped, Marks), BenchError> {
    let fail = |source: BlowUp| BenchError::Stopped {
        workload: name.to_string(),
        source,
    };
    let t_end = case.config.run.t_end;
    let mut sched = Schedule::new(&case.config.output, t_end, sim.state.t, false);
    sched.start();
    let measured = match stretch {
        Stretch::Run => u64::MAX,
        Stretch::Steps { warm, steps } => {
            for _ in 0..warm {
                sim.step(f64::INFINITY).map_err(fail)?;
            }
            steps
        }
    };
    sim.profile = true;
    sim.timings = Default::default();
    let m0 = Marks::of(sim);
    let mut limit_steps = [0u64; DtLimit::COUNT];
    let mut early = None;
    let mut steps = 0u64;
    let cpu0 = process_cpu_s();
    let start = Instant::now();
    loop {
        let more = match stretch {
            Stretch::Run => sched.running(sim.state.t),
            Stretch::Steps { .. } => steps < measured,
        };
        if !more {
            break;
        }
        let stop = match stretch {
            Stretch::Run => sched.stop(),
            Stretch::Steps { .. } => f64::INFINITY,
        };
        sim.step(stop).map_err(fail)?;
        steps += 1;
        limit_steps[sim.state.dt_limit.code() as usize] += 1;
        if stretch == Stretch::Run {
            for kind in OutputKind::ALL {
                if sched.due(kind, sim.state.t).is_some() {
                    sched.done(kind, sim.state.t);
                }
            }
        }
        if steps == EARLY_STEPS {
            let fs = (sim.counters.fluid_steps - m0.fluid_steps) as f64;
            early = Some((
                fs / start.elapsed().as_secs_f64(),
                sim.nb.rebuilds - m0.rebuilds,
            ));
        }
    }
    let wall = start.elapsed().as_secs_f64();
    let looped = Looped {
        limit_steps,
        steps,
        wall,
        cpu: process_cpu_s() - cpu0,
        early,
    };
    Ok((looped, m0))
}

/// Measure one workload on `threads` threads.
pub fn measure(w: &Workload, threads: usize) -> Result<Measurement, BenchError> {
    let case = loaded(w)?;
    let pool = crate::mps::float_mode::pool(threads).map_err(|source| BenchError::Pool {
        workload: w.name.clone(),
        source,
    })?;
    pool.install(|| {
        let mut sim = build_simulation(&case);
        let (l, m0) = step_loop(&mut sim, &case, w.stretch, &w.name)?;
        Ok(assemble(w, threads, &sim, &l, m0))
    })
}

fn assemble(w: &Workload, threads: usize, sim: &Simulation, l: &Looped, m0: Marks) -> Measurement {
    let m1 = Marks::of(sim);
    let fluid = sim.state.count(Kind::Fluid);
    let steps = l.steps.max(1) as f64;
    let ps = (m1.fluid_steps - m0.fluid_steps) as f64;
    let pairs = (m1.pairs - m0.pairs) as f64;
    let wall = l.wall.max(1e-12);
    let phases = sim.timings.phases();
    let total: f64 = phases.iter().map(|p| p.1).sum();
    let dt_limits: BTreeMap<String, u64> = l
        .limit_steps
        .iter()
        .enumerate()
        .filter(|(_, &n)| n > 0)
        .filter_map(|(k, &n)| DtLimit::from_code(k as u8).map(|d| (d.name().to_string(), n)))
        .collect();
    let dt_limit = dt_limits
        .iter()
        .max_by_key(|(_, &n)| n)
        .map(|(k, _)| k.clone())
        .unwrap_or_default();
    let semi = sim.params.semi_implicit();
    Measurement {
        workload: w.name.clone(),
        threads,
        fluid_particles: fluid,
        boundary_particles: sim.state.len() - fluid,
        t_start_s: m0.t,
        t_end_s: m1.t,
        steps: l.steps,
        wall_s: l.wall,
        cpu_s: l.cpu,
        particle_steps_per_s: ps / wall,
        early_particle_steps_per_s: l.early.map(|e| e.0),
        early_rebuilds: l.early.map(|e| e.1),
        rebuilds: m1.rebuilds - m0.rebuilds,
        pairs_per_particle_step: pairs / ps.max(1.0),
        pair_evaluations_per_s: pairs / wall,
        ns_per_pair: 1e9 * wall / pairs.max(1.0),
        ns_per_particle_step: 1e9 * wall / ps.max(1.0),
        mean_dt_s: (m1.t - m0.t) / steps,
        dt_limit,
        dt_limits,
        phases: phases
            .iter()
            .map(|(k, v)| (k.to_string(), v / total.max(1e-300)))
            .collect(),
        sim_s_per_wall_s: (m1.t - m0.t) / wall,
        cg_per_step: (m1.cg - m0.cg) as f64 / steps,
        ppe_per_step: (m1.ppe - m0.ppe) as f64 / steps,
        pressure_solve_ms: if semi {
            1e3 * sim.timings.pressure_solve / steps
        } else {
            0.0
        },
    }
}

/// Run the workload through `run_case` (what `wcmps run` does: outputs, checkpoint, summary)
/// into a scratch folder under the system's temporary directory, removed afterwards.
pub fn run_path(w: &Workload, threads: usize) -> Result<RunPath, BenchError> {
    let case = loaded(w)?;
    let dir = std::env::temp_dir().join(format!("wcmps-bench-{}", std::process::id()));
    let opts = RunOptions {
        threads: Some(threads),
        fresh: true,
        quiet: true,
        ..Default::default()
    };
    let cpu0 = process_cpu_s();
    let result = run_case(&case, &dir, &opts);
    let cpu_s = process_cpu_s() - cpu0;
    let _ = std::fs::remove_dir_all(&dir);
    let s = result.map_err(|e| BenchError::RunPath {
        workload: w.name.clone(),
        source: Box::new(e),
    })?;
    Ok(RunPath {
        workload: w.name.clone(),
        threads,
        steps: s.steps,
        wall_s: s.wall_s,
        cpu_s,
        particle_steps_per_s: s.particle_steps_per_s,
    })
}
