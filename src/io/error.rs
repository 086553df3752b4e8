//! The error of the output layer: what failed, on which file, and the cause it came from.

use std::path::PathBuf;

/// Writing or reading an output file failed. Every variant names the file and keeps its cause.
#[derive(Debug, thiserror::Error)]
pub enum IoError {
    /// A file or folder could not be read, written or created.
    #[error("{}: {source}", path.display())]
    File {
        /// The file or folder.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// A folder (a checkpoint folder, a campaign folder) could not be created.
    #[error("cannot create {}: {source}", path.display())]
    CreateDir {
        /// The folder.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// A checkpoint could not be written (the older ones are left as they were).
    #[error("cannot write checkpoint {}: {source}", path.display())]
    Checkpoint {
        /// The checkpoint file.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// A VTK snapshot could not be written.
    #[error("cannot write snapshot {}: {source}", path.display())]
    Snapshot {
        /// The `.vtu` file.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// A VTK snapshot could not be encoded.
    #[error("cannot write snapshot {}: {source}", path.display())]
    Vtk {
        /// The `.vtu` file.
        path: PathBuf,
        /// The cause.
        #[source]
        source: vtkio::Error,
    },
    /// `case.h5` could not be created, opened or appended to.
    #[error("{}: {source}", path.display())]
    Hdf5 {
        /// The HDF5 file.
        path: PathBuf,
        /// The cause.
        #[source]
        source: hdf5::Error,
    },
}

impl IoError {
    /// `map_err` helper: a std::io error on `path`.
    pub fn file(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> IoError {
        let path = path.into();
        move |source| IoError::File { path, source }
    }
}
