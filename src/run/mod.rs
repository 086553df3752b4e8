//! Running one case: build the scene, step to `run.t_end`, write the outputs, show progress.
//! Sits at the edge: the solver itself knows nothing of files.
//!
//! - `driver`: the loop; `schedule`: when each output is due; `output/`: the writers, one file
//!   per kind, behind the `Outputs` sink (`output/series.rs` holds the series column table);
//! - `folder`: resume, refuse or move aside (`--fresh`) what the folder holds;
//! - `describe`: the numerics printout; `timing`: the `--profile` tree; `error`: `RunError`.
//!
//! A new output kind: its writer in `output/<kind>.rs`, a variant of `OutputKind`, its clock
//! (one line in `Schedule::new`) and its arm in `Outputs::write`.

mod describe;
mod driver;
mod error;
mod folder;
mod output;
mod progress;
mod schedule;
mod timing;

pub use describe::describe;
pub use error::{Interrupted, OutputError, RunError};
pub use output::series::{columns, Column, Compute, Ctx, SERIES_COLUMNS, SERIES_COLUMNS_3D};
pub use schedule::{OutputKind, Schedule};

use crate::config::{config_hash, LoadedCase};
use crate::mps::Simulation;
use crate::scene;
use std::collections::BTreeMap;
use std::path::Path;

/// What a finished run reports.
#[derive(Debug, Clone)]
pub struct RunSummary {
    /// Steps taken (resumed runs included).
    pub steps: u64,
    /// Wall-clock seconds of the run (resumed runs included).
    pub wall_s: f64,
    /// Fluid particles.
    pub fluid_particles: usize,
    /// Boundary particles (walls, ghosts, gate).
    pub boundary_particles: usize,
    /// Fluid particle updates per wall-clock second.
    pub particle_steps_per_s: f64,
    /// Steps each time-step limit was active.
    pub dt_limits: BTreeMap<&'static str, u64>,
    /// Surge front at the end, m.
    pub final_front_x: f64,
    /// Simulated end time, s.
    pub t_end: f64,
    /// Conjugate-gradient iterations of the implicit viscosity, all steps.
    pub cg_iterations: u64,
    /// Conjugate-gradient iterations of the pressure Poisson equation, all steps.
    pub ppe_iterations: u64,
}

/// Options of `wcmps run`.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Rayon threads (None: the case's `run.threads`, else all cores).
    pub threads: Option<usize>,
    /// Move existing results aside and start over.
    pub fresh: bool,
    /// Resume from a checkpoint written by another wcmps version (refused otherwise); the log
    /// says so.
    pub resume_other_version: bool,
    /// No progress output.
    pub quiet: bool,
    /// Time the step's phases and the outputs; print the timing tree at the end (stderr).
    pub profile: bool,
    /// Called after each row of `series.csv` with (simulated time s, steps so far); the
    /// campaign runner's progress lines use it.
    pub progress: Option<ProgressHook>,
}

/// A progress callback: (simulated time s, steps so far).
#[derive(Clone)]
pub struct ProgressHook(pub std::sync::Arc<dyn Fn(f64, u64) + Send + Sync>);

impl std::fmt::Debug for ProgressHook {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("ProgressHook")
    }
}

/// Build the simulation of a case at t = 0.
pub fn build_simulation(case: &LoadedCase) -> Simulation {
    scene::start::simulation(&case.config, scene::start::Start::Lattice)
}

/// Run a case into `dir`: resume from the newest valid checkpoint of the same case, or start
/// (see `RunOptions::fresh`).
pub fn run_case(case: &LoadedCase, dir: &Path, opts: &RunOptions) -> Result<RunSummary, RunError> {
    let hash = config_hash(&case.config);
    let resume = folder::resume_or_prepare(dir, &hash, opts.fresh, opts.resume_other_version)?;
    let threads = opts.threads.or(case.config.run.threads).unwrap_or(0);
    let pool = crate::mps::float_mode::pool(threads).map_err(OutputError::Threads)?;
    pool.install(|| driver::run_in(case, dir, opts, resume))
}
