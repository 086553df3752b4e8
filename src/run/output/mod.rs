//! The outputs of a run, one file per kind; `Outputs` owns them (and `case.h5`, which the
//! series and the profiles share) and writes the kind the schedule says is due.

mod checkpoints;
mod profiles;
pub mod series;
mod snapshots;

use super::schedule::OutputKind;
use super::timing::OutputTimes;
use crate::config::{config_hash, LoadedCase};
use crate::io::hdf5::CaseH5;
use crate::io::{write_atomic, IoError};
use crate::mps::Simulation;
use crate::state::DtLimit;
use checkpoints::Checkpoints;
use series::{Column, SeriesCsv};
use snapshots::Snapshots;
use std::fs;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What the writers take besides the simulation.
pub(super) struct Now<'a> {
    /// The simulation after the step.
    pub sim: &'a Simulation,
    /// Wall-clock seconds of the run so far (resumed runs included).
    pub wall_s: f64,
    /// Steps each time-step limit was active.
    pub limit_steps: [u64; DtLimit::COUNT],
}

/// The output sink of a run.
pub(super) struct Outputs<'a> {
    dir: &'a Path,
    h5: CaseH5,
    series: SeriesCsv,
    profile_bin: f64,
    snapshots: Snapshots,
    checkpoints: Checkpoints,
    /// Wall seconds spent on each kind.
    pub times: OutputTimes,
}

/// Open `case.h5` of a resumed run, cut back to `step`; recreated (with a warning) when it
/// cannot be opened.
fn reopen_h5(
    path: &Path,
    step: u64,
    cols: &[Column],
    create: impl Fn() -> Result<CaseH5, IoError>,
) -> Result<CaseH5, IoError> {
    match CaseH5::open(path, cols)
        .and_then(|mut h| h.truncate(series::steps_col(), step).map(|_| h))
    {
        Ok(h) => Ok(h),
        Err(e) => {
            eprintln!(
                "warning: cannot reopen {} ({e}); writing a new one from the checkpoint on",
                path.display()
            );
            create()
        }
    }
}

impl<'a> Outputs<'a> {
    /// Open the outputs in `dir`: new ones, or (`resumed` from that checkpoint) the existing
    /// ones cut back to the state of `sim`.
    pub(super) fn open(
        case: &LoadedCase,
        dir: &'a Path,
        sim: &Simulation,
        resumed: Option<PathBuf>,
    ) -> Result<Outputs<'a>, IoError> {
        let c = &case.config;
        let o = &c.output;
        let hash = config_hash(c);
        for sub in ["profiles", "snapshots"] {
            let p = dir.join(sub);
            fs::create_dir_all(&p).map_err(IoError::file(p))?;
        }
        let resolved = serde_json::to_string_pretty(c).unwrap_or_default();
        if resumed.is_none() {
            for (name, text) in [("case.yaml", &case.text), ("resolved.json", &resolved)] {
                let p = dir.join(name);
                write_atomic(&p, text.as_bytes()).map_err(IoError::file(p))?;
            }
        }
        let h5_path = dir.join("case.h5");
        let profile_x = profiles::profile_of(sim, o.profile_bin).x;
        let cols = series::columns(sim.state.three_d());
        let new_h5 = || {
            CaseH5::create(
                &h5_path, &case.text, &case.path, &resolved, &hash, sim, &cols, &profile_x,
            )
        };
        let step = sim.state.step;
        let resumed_at = resumed.as_ref().map(|_| step);
        let (series, h5) = match resumed_at {
            Some(step) => (
                SeriesCsv::reopen(dir, step, &cols)?,
                reopen_h5(&h5_path, step, &cols, new_h5)?,
            ),
            None => (SeriesCsv::create(dir, &cols)?, new_h5()?),
        };
        let snapshots = Snapshots::open(
            dir,
            resumed_at,
            o.snapshot_every.is_some(),
            o.snapshot_walls,
        )?;
        let wall_min = o
            .checkpoint_every_wall_min
            .or(o.checkpoint_every.is_none().then_some(30.0));
        let checkpoints = Checkpoints::new(hash, wall_min, resumed.map(|p| (step, p)));
        Ok(Outputs {
            dir,
            h5,
            series,
            profile_bin: o.profile_bin,
            snapshots,
            checkpoints,
            times: OutputTimes::default(),
        })
    }

    /// Write `kind` for `now` (`at`: the event time it is labelled with, s).
    pub(super) fn write(&mut self, kind: OutputKind, at: f64, now: &Now) -> Result<(), IoError> {
        let t0 = Instant::now();
        let dir = self.dir;
        match kind {
            OutputKind::Series => {
                let row = series::row(now.sim, now.wall_s);
                self.series.write(&row)?;
                self.h5.append_row(&row)?;
            }
            OutputKind::Profiles => {
                profiles::write(now.sim, dir, at, self.profile_bin, &mut self.h5)?
            }
            OutputKind::Snapshots => self.snapshots.write(now.sim, dir)?,
            OutputKind::Checkpoints => {
                self.checkpoints
                    .write(now.sim, dir, now.limit_steps, now.wall_s)?
            }
        }
        self.times.lap(kind, t0);
        Ok(())
    }

    /// True when a checkpoint is due by wall-clock time.
    pub(super) fn checkpoint_wall_due(&self) -> bool {
        self.checkpoints.wall_due()
    }

    /// True when the newest checkpoint is of `step`.
    pub(super) fn checkpointed(&self, step: u64) -> bool {
        self.checkpoints.holds(step)
    }

    /// The newest checkpoint file.
    pub(super) fn last_checkpoint(&self) -> PathBuf {
        self.checkpoints
            .last
            .clone()
            .map(|l| l.1)
            .unwrap_or_default()
    }

    /// Flush `series.csv` (best effort, before an error is reported).
    pub(super) fn flush(&mut self) {
        self.series.flush();
    }

    /// Flush `series.csv` to disk.
    pub(super) fn sync(&self) -> Result<(), IoError> {
        self.series.sync()
    }
}
