//! VTK snapshots: `snapshots/step_N.vtu` and the collection `snapshots.pvd`.

use crate::io::vtk::{self, Pvd};
use crate::io::IoError;
use crate::mps::Simulation;
use std::path::Path;

/// The snapshots of a run.
pub(super) struct Snapshots {
    pvd: Pvd,
    walls: bool,
}

impl Snapshots {
    /// A fresh collection, or (resumed at `step`) the existing one cut back to it and rewritten
    /// when snapshots are on.
    pub(super) fn open(
        dir: &Path,
        resumed_at: Option<u64>,
        on: bool,
        walls: bool,
    ) -> Result<Snapshots, IoError> {
        let mut pvd = Pvd::default();
        if let Some(step) = resumed_at {
            pvd = Pvd::read(dir);
            pvd.entries.retain(|e| e.1 <= step);
            if on {
                pvd.write(dir)?;
            }
        }
        Ok(Snapshots { pvd, walls })
    }

    /// Write the snapshot of `sim` and rewrite the collection.
    pub(super) fn write(&mut self, sim: &Simulation, dir: &Path) -> Result<(), IoError> {
        let s = &sim.state;
        let n0 = sim.params.n0_pnd;
        vtk::write_snapshot(&dir.join(Pvd::file_of(s.step)), s, n0, self.walls)?;
        self.pvd.entries.push((s.t, s.step));
        self.pvd.write(dir)
    }
}
