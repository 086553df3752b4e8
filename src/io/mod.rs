//! Output formats, one per file: `series` (series.csv rows), `hdf5` (case.h5), `checkpoint`
//! (binary restart files), `vtk` (ParaView snapshots), `particles` (the `WCMPS_DUMP` CSV) and
//! `signals` (SIGTERM/SIGINT); `IoError` is their error. `run` orchestrates them; nothing here
//! knows of `run`.

pub mod checkpoint;
mod error;
pub mod hdf5;
pub mod particles;
pub mod series;
pub mod signals;
pub mod vtk;

pub use error::IoError;

use std::fs;
use std::io::Write;
use std::path::Path;

/// Write `text` to `path` atomically: temporary file, flush, rename.
pub fn write_atomic(path: &Path, text: &[u8]) -> std::io::Result<()> {
    let tmp = path.with_extension("tmp");
    {
        let mut f = fs::File::create(&tmp)?;
        f.write_all(text)?;
        f.sync_all()?;
    }
    fs::rename(tmp, path)
}
