//! Checkpoints of a run: by simulated time (the schedule), by wall-clock time, on a signal and
//! at the end.

use crate::io::checkpoint::{Checkpoint, WCMPS_VERSION};
use crate::io::IoError;
use crate::mps::Simulation;
use crate::state::DtLimit;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The checkpoint writer of a run.
pub(super) struct Checkpoints {
    hash: String,
    /// Wall-clock time between checkpoints.
    wall_every: Option<Duration>,
    last_at: Instant,
    /// Step and file of the newest checkpoint (the one resumed from, on a resumed run).
    pub(super) last: Option<(u64, PathBuf)>,
}

impl Checkpoints {
    /// Checkpoints every `wall_min` wall-clock minutes (if any); `resumed` is the checkpoint the
    /// run resumed from.
    pub(super) fn new(
        hash: String,
        wall_min: Option<f64>,
        resumed: Option<(u64, PathBuf)>,
    ) -> Checkpoints {
        Checkpoints {
            hash,
            wall_every: wall_min.map(|m| Duration::from_secs_f64(m * 60.0)),
            last_at: Instant::now(),
            last: resumed,
        }
    }

    /// True when the wall-clock interval has passed since the last checkpoint.
    pub(super) fn wall_due(&self) -> bool {
        self.wall_every.is_some_and(|d| self.last_at.elapsed() >= d)
    }

    /// True when the newest checkpoint is of `step`.
    pub(super) fn holds(&self, step: u64) -> bool {
        self.last.as_ref().is_some_and(|l| l.0 == step)
    }

    /// Write the checkpoint of `sim`.
    pub(super) fn write(
        &mut self,
        sim: &Simulation,
        dir: &Path,
        limit_steps: [u64; DtLimit::COUNT],
        wall_s: f64,
    ) -> Result<(), IoError> {
        let p = Checkpoint {
            config_hash: self.hash.clone(),
            wcmps_version: WCMPS_VERSION.to_string(),
            state: sim.state.clone(),
            rebuilds: sim.nb.rebuilds,
            wall_s,
            limit_steps,
            cg_iterations: sim.counters.cg_iterations,
            ppe_iterations: sim.counters.ppe_iterations,
        }
        .write(dir)?;
        self.last = Some((sim.state.step, p));
        self.last_at = Instant::now();
        Ok(())
    }
}
