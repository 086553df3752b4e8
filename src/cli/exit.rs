//! The one place where an error becomes an exit code, and how a failure is shown on stderr.
//!
//! | code | meaning |
//! |---|---|
//! | 0 | done (every case of a campaign done, every check passed) |
//! | 2 | bad input: a case or campaign file, the command line, the output or campaign folder; nothing was run |
//! | 3 | a blow-up guard stopped the run (the diagnosis is printed) |
//! | 4 | an I/O failure part-way through (writing results, the collected manifest, `bench --json`) |
//! | 5 | the campaign ran but some of its cases failed (the others ran; see the manifest) |
//! | 6 | `campaign --check`: a case failed a check |
//! | 75 | stopped by SIGTERM/SIGINT after writing a checkpoint (`EX_TEMPFAIL`): run the same command again to resume |

use std::path::PathBuf;
use wcmps::campaign::CampaignError;
use wcmps::config::ConfigError;
use wcmps::run::RunError;

/// Bad input: nothing was run.
pub const EXIT_INPUT: u8 = 2;
/// A blow-up guard stopped the run.
pub const EXIT_BLOWUP: u8 = 3;
/// An I/O failure part-way through.
pub const EXIT_IO: u8 = 4;
/// Some cases of the campaign failed.
pub const EXIT_CASES_FAILED: u8 = 5;
/// `campaign --check`: a case failed a check.
pub const EXIT_CHECK_FAILED: u8 = 6;
/// Stopped by SIGTERM/SIGINT after a checkpoint; running the same command again resumes.
pub const EXIT_INTERRUPTED: u8 = 75;

/// Why a command did not end with everything done.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// A case file or an override is wrong.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// A run stopped (output folder, blow-up, I/O, signal).
    #[error(transparent)]
    Run(#[from] RunError),
    /// The campaign layer failed (its file, folder, manifest, checks, Slurm backend).
    #[error(transparent)]
    Campaign(#[from] CampaignError),
    /// The command line asks for something that cannot be done.
    #[error("{0}")]
    Usage(String),
    /// `wcmps analytic front`'s options do not give what its laws need.
    #[error(transparent)]
    Front(#[from] super::analytic::FrontError),
    /// A file the command writes (`bench --json`) cannot be written.
    #[error("{}: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// Cases of the campaign failed: (case, diagnosis).
    #[error("{} case(s) failed", .0.len())]
    CasesFailed(Vec<(String, String)>),
    /// `campaign --check`: this many cases failed a check (the table says which).
    #[error("{0} case(s) failed a check")]
    CheckFailed(usize),
    /// A signal stopped the campaign after this many cases checkpointed.
    #[error("{0} case(s) checkpointed; run the same command again to resume")]
    CampaignInterrupted(usize),
}

/// The exit code of an error.
pub trait Exit {
    /// The process exit code (see the module's table).
    fn exit_code(&self) -> u8;
}

impl Exit for ConfigError {
    fn exit_code(&self) -> u8 {
        EXIT_INPUT
    }
}

impl Exit for RunError {
    fn exit_code(&self) -> u8 {
        match self {
            RunError::Output { .. } => EXIT_INPUT,
            RunError::BlowUp { .. } => EXIT_BLOWUP,
            RunError::Io { .. } => EXIT_IO,
            RunError::Interrupted { .. } => EXIT_INTERRUPTED,
        }
    }
}

impl Exit for CampaignError {
    fn exit_code(&self) -> u8 {
        match self {
            CampaignError::Collect { .. } => EXIT_IO,
            CampaignError::Case { source, .. } => source.exit_code(),
            // The folder, the manifest, the checks' inputs, Slurm: nothing (more) was run.
            _ => EXIT_INPUT,
        }
    }
}

impl Exit for CliError {
    fn exit_code(&self) -> u8 {
        match self {
            CliError::Config(e) => e.exit_code(),
            CliError::Run(e) => e.exit_code(),
            CliError::Campaign(e) => e.exit_code(),
            CliError::Usage(_) | CliError::Front(_) => EXIT_INPUT,
            CliError::Write { .. } => EXIT_IO,
            CliError::CasesFailed(_) => EXIT_CASES_FAILED,
            CliError::CheckFailed(_) => EXIT_CHECK_FAILED,
            CliError::CampaignInterrupted(_) => EXIT_INTERRUPTED,
        }
    }
}

/// Show the failure on stderr: `error: ...`, one line per failed case, `interrupted: ...`, or
/// nothing after `--check`'s table.
pub fn report(e: &CliError) {
    match e {
        CliError::CasesFailed(cases) => {
            for (n, d) in cases {
                eprintln!("error: case `{n}` failed: {d}");
            }
        }
        CliError::CheckFailed(_) => {}
        CliError::CampaignInterrupted(_) => eprintln!("interrupted: {e}"),
        e => eprintln!("error: {e}"),
    }
}
