//! `CampaignError`: what goes wrong in the campaign layer (its folder, its manifest, the checks,
//! the Slurm backend), the cause kept. The campaign file's own errors are `ConfigError`s (file,
//! key, line:column), carried in `Config`. Exit codes are the CLI's business (`src/cli/exit.rs`).

use crate::config::ConfigError;
use crate::io::IoError;
use std::path::PathBuf;

/// An error of the campaign layer.
#[derive(Debug, thiserror::Error)]
pub enum CampaignError {
    /// The campaign file, a base case or a case's resolved configuration is wrong.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// A file or folder cannot be read (or its path made absolute), or a folder created.
    #[error(transparent)]
    Io(#[from] IoError),
    /// A file (the manifest, a script, a resolved case) cannot be written.
    #[error("cannot write {}: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// `--status --collect` read the states but cannot write them into the manifest (an I/O
    /// failure after the work, not bad input).
    #[error("cannot write {}: {source}", path.display())]
    Collect {
        /// The manifest.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// The manifest is not valid JSON of a manifest.
    #[error(
        "{}: cannot read the campaign manifest: {source}; move it aside to start the campaign over",
        path.display()
    )]
    Manifest {
        /// The manifest.
        path: PathBuf,
        /// The cause.
        #[source]
        source: serde_json::Error,
    },
    /// The folder holds no manifest where one is needed.
    #[error(
        "{} holds no campaign manifest ({}); run or write the campaign first",
        dir.display(),
        super::MANIFEST_FILE
    )]
    NoManifest {
        /// The folder.
        dir: PathBuf,
    },
    /// The folder's manifest is of another campaign.
    #[error("{} holds the campaign `{found}`, not `{wanted}`; use another --out folder", dir.display())]
    OtherCampaign {
        /// The folder.
        dir: PathBuf,
        /// The campaign its manifest names.
        found: String,
        /// The campaign given.
        wanted: String,
    },
    /// `--check` was given a folder that is neither a campaign's nor a case's.
    #[error(
        "{}: neither a campaign folder ({}) nor a case folder (series.csv)",
        dir.display(),
        super::MANIFEST_FILE
    )]
    NotAFolder {
        /// The folder.
        dir: PathBuf,
    },
    /// A case's `series.csv` has no header line.
    #[error("{}: empty", path.display())]
    SeriesEmpty {
        /// The file.
        path: PathBuf,
    },
    /// A row of `series.csv` has another number of values than its header.
    #[error("{}: row {row} has {values} values, the header {header}", path.display())]
    SeriesRow {
        /// The file.
        path: PathBuf,
        /// 1-based row after the header.
        row: usize,
        /// Values in the row.
        values: usize,
        /// Columns in the header.
        header: usize,
    },
    /// `series.csv` lacks a column the checks need.
    #[error("series.csv has no column `{0}`")]
    SeriesColumn(String),
    /// An error about one case of the campaign.
    #[error("case `{name}`: {source}")]
    Case {
        /// The case.
        name: String,
        /// The cause.
        #[source]
        source: Box<CampaignError>,
    },
    /// The running binary's path cannot be found (the Slurm scripts call it).
    #[error("cannot locate the wcmps binary: {0}")]
    Binary(#[source] std::io::Error),
    /// `sbatch` cannot be started.
    #[error("cannot run sbatch: {0} (is Slurm installed here?)")]
    SbatchMissing(#[source] std::io::Error),
    /// `sbatch` refused a script.
    #[error("sbatch {args} failed: {stderr}")]
    SbatchFailed {
        /// Its arguments, joined.
        args: String,
        /// What it printed on stderr.
        stderr: String,
    },
    /// `sbatch` printed no job id.
    #[error("sbatch printed no job id: {0:?}")]
    SbatchNoId(String),
    /// The campaign's array job is still queued: submitting again would run cases twice.
    #[error(
        "the array job {job} of this campaign is still in the queue; wait for it (wcmps campaign {} --status) or scancel it first",
        dir.display()
    )]
    StillQueued {
        /// The array job id.
        job: String,
        /// The campaign folder.
        dir: PathBuf,
    },
}

impl CampaignError {
    /// A file or folder `path` cannot be read.
    pub fn read(path: impl Into<PathBuf>, source: std::io::Error) -> CampaignError {
        CampaignError::Io(IoError::File {
            path: path.into(),
            source,
        })
    }

    /// The folder `path` cannot be created.
    pub fn create_dir(path: impl Into<PathBuf>, source: std::io::Error) -> CampaignError {
        CampaignError::Io(IoError::CreateDir {
            path: path.into(),
            source,
        })
    }

    /// `Write` of `path`.
    pub fn write(path: impl Into<PathBuf>, source: std::io::Error) -> CampaignError {
        CampaignError::Write {
            path: path.into(),
            source,
        }
    }

    /// This error, about case `name`.
    pub fn in_case(self, name: &str) -> CampaignError {
        CampaignError::Case {
            name: name.to_string(),
            source: Box::new(self),
        }
    }
}
