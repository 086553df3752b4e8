//! `wcmps campaign FILE (--dry-run | --out DIR [--backend slurm])`, `wcmps campaign DIR --status
//! [--collect]` and `wcmps campaign DIR --check [--json]`: the options, and the library's results
//! printed.

use super::exit::CliError;
use std::path::{Path, PathBuf};
use wcmps::campaign::{
    check::{check_dir, check_table},
    dry_run, load_campaign, run_campaign,
    status::{collect_into, status_text, survey},
    summary_table, write_slurm, CampaignError, CampaignOptions, Manifest, SlurmOptions,
    MANIFEST_FILE,
};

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
    pub slurm: SlurmArgs,
    /// Check every case of the campaign folder (FILE, or --out): finite, inside the walls,
    /// fluid volume within 2 %, bounded kinetic energy, or stopped by a guard; print the table
    /// (exit 0 all pass, 6 one fails).
    #[arg(long)]
    pub check: bool,
    /// With --check: the checks as JSON.
    #[arg(long, requires = "check")]
    pub json: bool,
}

/// Where the cases run.
#[derive(clap::ValueEnum, Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Backend {
    /// On this machine, side by side (the default).
    #[default]
    Local,
    /// As a Slurm job array (writes DIR/slurm/campaign.sbatch; --submit submits it).
    Slurm,
}

/// The Slurm options of `wcmps campaign`.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct SlurmArgs {
    /// Where the cases run: `local` (this machine) or `slurm` (a job array; see --submit).
    #[arg(long, value_enum, default_value_t = Backend::Local)]
    pub backend: Backend,
    /// Slurm partition (--backend slurm).
    #[arg(long, value_name = "P")]
    pub partition: Option<String>,
    /// Time limit of each array task, as sbatch takes it, e.g. 4:00:00 (--backend slurm).
    #[arg(long, value_name = "T")]
    pub time: Option<String>,
    /// CPUs (rayon threads) per case (--backend slurm; default from the largest case).
    #[arg(long, value_name = "N")]
    pub cpus_per_case: Option<usize>,
    /// A line for the job scripts (repeatable): `--mem=8G` or `#SBATCH ...` goes into the
    /// #SBATCH header; anything else (e.g. `module load hdf5`) runs before wcmps.
    #[arg(long = "sbatch-extra", value_name = "LINE", allow_hyphen_values = true)]
    pub sbatch_extra: Vec<String>,
    /// Seconds before the time limit at which Slurm asks a task to checkpoint and stop.
    #[arg(long, value_name = "S", default_value_t = 300)]
    pub signal_secs: u32,
    /// Submit the scripts with sbatch and record the job ids in the manifest (--backend slurm).
    #[arg(long)]
    pub submit: bool,
    /// Show each case's state: `wcmps campaign DIR --status` (DIR the campaign folder; or FILE
    /// --out DIR). Reads the manifest, the case folders and, where there is one, squeue.
    #[arg(long)]
    pub status: bool,
    /// With --status: also write the states into the manifest (the aggregation job does this).
    #[arg(long, requires = "status")]
    pub collect: bool,
}

/// Run the subcommand: check a folder, show its status, list the campaign, write it for Slurm,
/// or run it here.
pub fn campaign_main(a: &CampaignArgs) -> Result<(), CliError> {
    if a.check {
        return check_main(a.out.as_deref().unwrap_or(&a.file), a.json);
    }
    if a.slurm.status {
        return status_main(&a.file, a.out.as_deref(), a.slurm.collect);
    }
    let c = load_campaign(&a.file)?;
    if a.jobs == Some(0) || a.threads_per_case == Some(0) {
        return Err(CliError::Usage(
            "--jobs and --threads-per-case must be at least 1".into(),
        ));
    }
    if a.dry_run {
        print!(
            "{}",
            dry_run(&c, a.out.as_deref(), a.jobs, a.threads_per_case)
        );
        return Ok(());
    }
    let Some(out) = &a.out else {
        return Err(CliError::Usage(
            "give --out DIR to run the campaign, or --dry-run to list it".into(),
        ));
    };
    if a.slurm.backend == Backend::Slurm {
        return slurm_main(&c, out, &a.slurm);
    }
    let opts = CampaignOptions {
        out: out.clone(),
        jobs: a.jobs,
        threads_per_case: a.threads_per_case,
        quiet: a.quiet,
    };
    let o = run_campaign(&c, &opts)?;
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
        out.join(MANIFEST_FILE).display()
    );
    if o.stopped_by_signal {
        Err(CliError::CampaignInterrupted(o.interrupted.len()))
    } else if o.failed.is_empty() {
        Ok(())
    } else {
        Err(CliError::CasesFailed(o.failed))
    }
}

/// `--check [--json]`: the table (or JSON) of the checks; an error when one fails.
fn check_main(dir: &Path, json: bool) -> Result<(), CliError> {
    let checks = check_dir(dir)?;
    if json {
        println!(
            "{}",
            serde_json::to_string_pretty(&checks).expect("checks serialise")
        );
    } else {
        print!("{}", check_table(&checks));
    }
    match checks.iter().filter(|c| !c.pass).count() {
        0 => Ok(()),
        n => Err(CliError::CheckFailed(n)),
    }
}

/// `--status [--collect]` of the campaign folder (`FILE` itself, or `--out`).
fn status_main(file: &Path, out: Option<&Path>, collect: bool) -> Result<(), CliError> {
    let dir = if file.is_dir() {
        file.to_path_buf()
    } else if let Some(o) = out {
        o.to_path_buf()
    } else {
        return Err(CliError::Usage(
            "--status takes the campaign folder: wcmps campaign DIR --status (or FILE --out DIR --status)".into(),
        ));
    };
    let mpath = dir.join(MANIFEST_FILE);
    let Some(mut m) = Manifest::load(&mpath)? else {
        return Err(CampaignError::NoManifest { dir }.into());
    };
    let (views, queue) = survey(&dir, &m);
    print!("{}", status_text(&dir, &m, &views, &queue));
    if collect {
        collect_into(&mut m, &views);
        m.save(&mpath).map_err(|source| CampaignError::Collect {
            path: mpath.clone(),
            source,
        })?;
        println!("manifest written: {}", mpath.display());
    }
    Ok(())
}

/// `--backend slurm`: write the scripts (and submit them with `--submit`).
fn slurm_main(c: &wcmps::campaign::Campaign, out: &Path, a: &SlurmArgs) -> Result<(), CliError> {
    if a.cpus_per_case == Some(0) {
        return Err(CliError::Usage("--cpus-per-case must be at least 1".into()));
    }
    let opts = SlurmOptions {
        partition: a.partition.clone(),
        time: a.time.clone(),
        cpus_per_case: a.cpus_per_case,
        sbatch_extra: a.sbatch_extra.clone(),
        signal_secs: a.signal_secs,
        submit: a.submit,
    };
    let r = write_slurm(c, out, &opts)?;
    if let Some(w) = &r.warning {
        eprintln!("warning: {w}");
    }
    print!("{}", r.text);
    Ok(())
}
