//! The errors of a run. `RunError`'s variants are what the CLI maps to exit codes.

use crate::io::checkpoint::ResumeError;
use crate::io::IoError;
use crate::mps::BlowUp;
use std::path::PathBuf;

/// Errors of a run.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The output folder cannot be used; nothing was written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// The solver stopped on a blow-up.
    #[error(transparent)]
    BlowUp(#[from] BlowUp),
    /// Writing failed part-way.
    #[error(transparent)]
    Io(#[from] IoError),
    /// Stopped by SIGTERM or SIGINT after writing a checkpoint; running again resumes.
    #[error(transparent)]
    Interrupted(#[from] Interrupted),
}

/// Why a run could not start (nothing was written).
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The folder holds a case's or a campaign's results and `--fresh` was not given.
    #[error(
        "--out {} already holds results ({held}); use another --out folder, or pass --fresh to move them aside and start over",
        dir.display()
    )]
    HoldsResults {
        /// The output folder.
        dir: PathBuf,
        /// The file that shows it (`series.csv` or `campaign.json`).
        held: &'static str,
    },
    /// `--fresh`: the previous results could not be moved aside.
    #[error("{}: {source}", path.display())]
    Aside {
        /// The folder read or created.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// `--fresh`: one entry could not be moved aside.
    #[error("cannot move {}: {source}", path.display())]
    Move {
        /// The entry.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// `--out` names a file.
    #[error("--out {}: is a file, not a folder; give a folder to write the results in", dir.display())]
    NotAFolder {
        /// The path given.
        dir: PathBuf,
    },
    /// The folder cannot be created.
    #[error("--out {}: cannot create the output folder: {source}", dir.display())]
    Create {
        /// The output folder.
        dir: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// The folder cannot be written to.
    #[error("--out {}: the output folder is not writable: {source}", dir.display())]
    NotWritable {
        /// The output folder.
        dir: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// Its checkpoints cannot be resumed from.
    #[error(transparent)]
    Resume(#[from] ResumeError),
    /// The compute threads cannot be started.
    #[error("cannot start threads: {0}")]
    Threads(#[source] rayon::ThreadPoolBuildError),
}

/// A run stopped by a signal, after its checkpoint.
#[derive(Debug, thiserror::Error)]
#[error(
    "stopped by a signal at t = {t} s (step {step}); checkpoint {}; run the same command again to resume",
    checkpoint.display()
)]
pub struct Interrupted {
    /// Simulated time reached, s.
    pub t: f64,
    /// Steps taken.
    pub step: u64,
    /// The checkpoint written.
    pub checkpoint: PathBuf,
}
