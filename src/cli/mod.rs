//! The command line (binary side): the clap types, one function per subcommand that calls the
//! library and prints what it returns, and the one mapping of errors to exit codes (`exit`).

mod analytic;
mod campaign;
mod exit;

use clap::{Parser, Subcommand};
use exit::{CliError, Exit};
use std::path::PathBuf;
use wcmps::config::load_case;
use wcmps::run::{build_simulation, describe, run_case, RunOptions};

#[derive(Parser)]
#[command(
    name = "wcmps",
    version = wcmps::build::BUILD,
    about = "WC-MPS solver for viscous free-surface flows"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Moving dam-breaks from the shipped cases, stepped as `run` steps them: fluid particle-steps/s
    /// of the whole step loop, rebuilds, pairs, Δt, CG iterations and where the time goes.
    Bench {
        /// A quick look (~15 s): 1 thread, shorter syrup stretches, no lattices.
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
        /// Resume from a checkpoint written by another wcmps version (refused without it; the
        /// log says when it is used).
        #[arg(long)]
        resume_other_version: bool,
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
    /// Print every case key with its type, unit, default, allowed range and meaning, as a
    /// markdown table (the table of docs/cases.md).
    Keys,
    /// Run a campaign: a matrix of cases, side by side, resumable (or list it with --dry-run).
    Campaign(campaign::CampaignArgs),
    /// Print analytical solutions as CSV (the one implementation the report reads).
    Analytic {
        #[command(subcommand)]
        what: AnalyticCmd,
    },
}

#[derive(Subcommand)]
enum AnalyticCmd {
    /// Front positions x_f(t) of Huppert's and Debiane's laws, m from the back wall.
    Front(analytic::FrontArgs),
}

/// `wcmps bench [--quick] [--json FILE]`.
fn bench_main(quick: bool, json: Option<PathBuf>) -> Result<(), CliError> {
    let m = wcmps::bench::run(quick);
    if let Some(path) = json {
        let text = serde_json::to_string_pretty(&m).unwrap_or_default();
        wcmps::io::write_atomic(&path, text.as_bytes())
            .map_err(|source| CliError::Write { path, source })?;
    }
    Ok(())
}

/// `wcmps check CASE`: the case validated and its resolved numerics printed.
fn check_main(case: &std::path::Path, sets: &[String]) -> Result<(), CliError> {
    let c = load_case(case, sets)?;
    let sim = build_simulation(&c);
    println!(
        "{}: valid (config hash {})",
        c.path,
        wcmps::config::config_hash(&c.config)
    );
    if let Some(note) = &c.config.numerics.pressure_auto {
        println!("pressure choice       {note}");
    }
    print!("{}", describe(&sim));
    Ok(())
}

/// Parse the command line and run the subcommand.
fn dispatch(cli: Cli) -> Result<(), CliError> {
    match cli.cmd {
        Cmd::Campaign(a) => campaign::campaign_main(&a),
        Cmd::Bench { quick, json } => bench_main(quick, json),
        Cmd::Run {
            case,
            out,
            sets,
            threads,
            fresh,
            resume_other_version,
            quiet,
            profile,
        } => {
            let loaded = load_case(&case, &sets)?;
            let opts = RunOptions {
                threads,
                fresh,
                resume_other_version,
                quiet,
                profile,
                ..Default::default()
            };
            run_case(&loaded, &out, &opts)?;
            Ok(())
        }
        Cmd::Analytic {
            what: AnalyticCmd::Front(a),
        } => {
            print!("{}", analytic::front_csv(&a)?);
            Ok(())
        }
        Cmd::Check { case, sets } => check_main(&case, &sets),
        Cmd::Keys => {
            print!("{}", wcmps::config::keys::table());
            Ok(())
        }
    }
}

/// The whole program: parse, run, and on failure show it and exit with its code.
pub fn main() -> std::process::ExitCode {
    match dispatch(Cli::parse()) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            exit::report(&e);
            std::process::ExitCode::from(e.exit_code())
        }
    }
}
