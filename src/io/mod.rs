//! Output formats, one per file: `series` (series.csv rows), `hdf5` (case.h5), `checkpoint`
//! (binary restart files), `vtk` (ParaView snapshots) and `signals` (SIGTERM/SIGINT). `run`
//! orchestrates them.

pub mod checkpoint;
pub mod hdf5;
pub mod series;
pub mod signals;
pub mod vtk;
