//! `wcmps`: the command line.

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;
use wcmps::config::load_case;
use wcmps::run::{build_simulation, describe, run_case, RunError, RunOptions};

/// Exit code for bad input (case file, command line, output folder).
const EXIT_INPUT: u8 = 2;
/// Exit code for a run stopped by a blow-up guard.
const EXIT_BLOWUP: u8 = 3;
/// Exit code for an I/O failure part-way through a run.
const EXIT_IO: u8 = 4;
/// Exit code for a run stopped by SIGTERM/SIGINT after writing a checkpoint (EX_TEMPFAIL: run
/// the same command again to resume).
const EXIT_INTERRUPTED: u8 = 75;

#[derive(Parser)]
#[command(
    name = "wcmps",
    version,
    about = "WC-MPS solver for viscous free-surface flows"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Fixed workloads that print particle-steps/s, pairs/s and where the time goes.
    Bench {
        /// Fewer steps per workload (a quick look).
        #[arg(long)]
        quick: bool,
        /// Also write the figures as JSON.
        #[arg(long)]
        json: Option<PathBuf>,
    },
    /// Run one case into an output folder.
    Run {
        /// The case file (YAML).
        case: PathBuf,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
        /// Override a value: KEY=VALUE, e.g. numerics.spacing=0.005 (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Rayon threads for the case.
        #[arg(long)]
        threads: Option<usize>,
        /// Move existing results aside (to previous-N/) and start over.
        #[arg(long)]
        fresh: bool,
        /// No progress output.
        #[arg(long, short)]
        quiet: bool,
        /// Time each phase of the step and each kind of output, and print the timing tree at the
        /// end (off, it costs one branch per phase).
        #[arg(long)]
        profile: bool,
    },
    /// Validate a case file and print the resolved numerics, without running.
    Check {
        /// The case file (YAML).
        case: PathBuf,
        /// Override a value: KEY=VALUE (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
    },
    /// Run a campaign: a matrix of cases, side by side, resumable (or list it with --dry-run).
    Campaign(wcmps::campaign::CampaignArgs),
    /// Print analytical solutions as CSV (the one implementation the report reads).
    Analytic {
        #[command(subcommand)]
        what: AnalyticCmd,
    },
}

#[derive(Subcommand)]
enum AnalyticCmd {
    /// Front positions x_f(t) of Huppert's and Debiane's laws, m from the back wall.
    Front(wcmps::analysis::cli_analytic::FrontArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.cmd {
        Cmd::Campaign(a) => wcmps::campaign::cli_main(&a),
        Cmd::Bench { quick, json } => {
            let m = wcmps::bench::run(quick);
            if let Some(path) = json {
                let text = serde_json::to_string_pretty(&m).unwrap_or_default();
                if let Err(e) = wcmps::run::write_atomic(&path, text.as_bytes()) {
                    eprintln!("error: {}: {e}", path.display());
                    return ExitCode::from(EXIT_IO);
                }
            }
            ExitCode::SUCCESS
        }
        Cmd::Run {
            case,
            out,
            sets,
            threads,
            fresh,
            quiet,
            profile,
        } => {
            let loaded = match load_case(&case, &sets) {
                Ok(c) => c,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(EXIT_INPUT);
                }
            };
            match run_case(
                &loaded,
                &out,
                &RunOptions {
                    threads,
                    fresh,
                    quiet,
                    profile,
                    ..Default::default()
                },
            ) {
                Ok(_) => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(match e {
                        RunError::Output(_) => EXIT_INPUT,
                        RunError::BlowUp(_) => EXIT_BLOWUP,
                        RunError::Io(_) => EXIT_IO,
                        RunError::Interrupted(_) => EXIT_INTERRUPTED,
                    })
                }
            }
        }
        Cmd::Analytic {
            what: AnalyticCmd::Front(a),
        } => match wcmps::analysis::cli_analytic::front_csv(&a) {
            Ok(csv) => {
                print!("{csv}");
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(EXIT_INPUT)
            }
        },
        Cmd::Check { case, sets } => match load_case(&case, &sets) {
            Ok(c) => {
                let sim = build_simulation(&c);
                println!(
                    "{}: valid (config hash {})",
                    c.path,
                    wcmps::config::config_hash(&c.config)
                );
                print!("{}", describe(&sim));
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(EXIT_INPUT)
            }
        },
    }
}
