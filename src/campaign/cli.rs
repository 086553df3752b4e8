//! `wcmps campaign FILE (--dry-run | --out DIR)`.

use super::{dry_run, load_campaign, run_campaign, summary_table, CampaignOptions};
use std::path::PathBuf;
use std::process::ExitCode;

/// Exit code for bad input (campaign file, base case, command line, output folder).
pub const EXIT_INPUT: u8 = 2;
/// Exit code when the campaign ran but some of its cases failed.
pub const EXIT_CASES_FAILED: u8 = 5;
/// Exit code when SIGTERM/SIGINT stopped the campaign (as `wcmps run`: `EX_TEMPFAIL`); running
/// the same command again resumes it.
pub const EXIT_INTERRUPTED: u8 = 75;

/// Arguments of `wcmps campaign`.
#[derive(clap::Args, Debug, Clone)]
pub struct CampaignArgs {
    /// The campaign file (YAML).
    pub file: PathBuf,
    /// The campaign folder: each case in DIR/<case>/, the manifest in DIR/campaign.json.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// List the cases, their particle counts and the cost estimate; run nothing.
    #[arg(long)]
    pub dry_run: bool,
    /// Cases run at once (default: from the cores and the cases).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Rayon threads per case (default: from the cores and the cases).
    #[arg(long)]
    pub threads_per_case: Option<usize>,
    /// No progress output.
    #[arg(long, short)]
    pub quiet: bool,
    /// Slurm backend and --status.
    #[command(flatten)]
    pub slurm: super::SlurmArgs,
    /// Check every case of the campaign folder (FILE, or --out): finite, inside the walls,
    /// fluid volume within 2 %, bounded kinetic energy, or stopped by a guard; print the table
    /// (exit 0 all pass, 6 one fails).
    #[arg(long)]
    pub check: bool,
    /// With --check: the checks as JSON.
    #[arg(long, requires = "check")]
    pub json: bool,
}

/// Run the subcommand. Exit codes: 0 all cases done; 2 bad input (nothing written); 5 some
/// cases failed (the others ran; see the manifest); 75 stopped by SIGTERM/SIGINT (run again to
/// resume).
pub fn cli_main(a: &CampaignArgs) -> ExitCode {
    if a.check {
        let dir = a.out.as_deref().unwrap_or(&a.file);
        return super::check::check_main(dir, a.json);
    }
    if a.slurm.status {
        return super::status::status_main(&a.file, a.out.as_deref(), a.slurm.collect);
    }
    let c = match load_campaign(&a.file) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(EXIT_INPUT);
        }
    };
    if a.jobs == Some(0) || a.threads_per_case == Some(0) {
        eprintln!("error: --jobs and --threads-per-case must be at least 1");
        return ExitCode::from(EXIT_INPUT);
    }
    if a.dry_run {
        print!(
            "{}",
            dry_run(&c, a.out.as_deref(), a.jobs, a.threads_per_case)
        );
        return ExitCode::SUCCESS;
    }
    let Some(out) = &a.out else {
        eprintln!("error: give --out DIR to run the campaign, or --dry-run to list it");
        return ExitCode::from(EXIT_INPUT);
    };
    if a.slurm.backend == super::Backend::Slurm {
        return super::slurm::slurm_main(&c, out, &a.slurm);
    }
    let opts = CampaignOptions {
        out: out.clone(),
        jobs: a.jobs,
        threads_per_case: a.threads_per_case,
        quiet: a.quiet,
    };
    match run_campaign(&c, &opts) {
        Ok(o) => {
            print!("{}", summary_table(&c, &o.manifest));
            println!(
                "campaign `{}`: {} run, {} already done, {} failed, in {:.1} s ({} jobs x {} threads); manifest {}",
                c.name,
                o.ran.len(),
                o.skipped.len(),
                o.failed.len(),
                o.wall_s,
                o.split.jobs,
                o.split.threads_per_case,
                out.join(super::MANIFEST_FILE).display()
            );
            if o.stopped_by_signal {
                eprintln!(
                    "interrupted: {} case(s) checkpointed; run the same command again to resume",
                    o.interrupted.len()
                );
                return ExitCode::from(EXIT_INTERRUPTED);
            }
            if o.failed.is_empty() {
                ExitCode::SUCCESS
            } else {
                for (n, d) in &o.failed {
                    eprintln!("error: case `{n}` failed: {d}");
                }
                ExitCode::from(EXIT_CASES_FAILED)
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(EXIT_INPUT)
        }
    }
}
