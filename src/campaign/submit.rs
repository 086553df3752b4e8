//! `--backend slurm`: the resolved cases and the two job scripts written into the campaign
//! folder, the scripts submitted with `sbatch` when asked, and the submission recorded in the
//! manifest.

use super::manifest::{now_unix, CaseEntry, CaseStatus, Manifest};
use super::schedule::{estimate, MIN_FLUID_PER_THREAD};
use super::slurm::{aggregate_script, array_script, slurm_dir, ScriptSpec};
use super::status::{case_done, squeue_has};
use super::{Campaign, CampaignCase, CampaignError};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

/// What the Slurm backend is asked to do (`wcmps campaign --backend slurm` options).
#[derive(Debug, Clone, Default)]
pub struct SlurmOptions {
    /// Slurm partition.
    pub partition: Option<String>,
    /// Time limit of each array task, as sbatch takes it, e.g. `4:00:00`.
    pub time: Option<String>,
    /// CPUs (rayon threads) per case (default from the largest case); at least 1.
    pub cpus_per_case: Option<usize>,
    /// Extra lines for the job scripts (`--mem=8G`, `#SBATCH ...`, `module load hdf5`).
    pub sbatch_extra: Vec<String>,
    /// Seconds before the time limit at which Slurm asks a task to checkpoint and stop.
    pub signal_secs: u32,
    /// Submit the scripts with sbatch.
    pub submit: bool,
}

/// What `write_slurm` did, in words.
#[derive(Debug, Clone, Default)]
pub struct SlurmReport {
    /// What was written and submitted (for stdout).
    pub text: String,
    /// A problem that did not stop it (for stderr), e.g. the aggregation job not submitted.
    pub warning: Option<String>,
}

/// What the manifest records of the Slurm submission.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, Default)]
pub struct SlurmJobs {
    /// The array script, relative to the campaign folder.
    pub script: String,
    /// The aggregation script, relative to the campaign folder.
    pub aggregate_script: String,
    /// The case of each array index.
    pub tasks: Vec<String>,
    /// CPUs (rayon threads) per task.
    pub cpus_per_case: usize,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    /// Slurm partition, if given.
    pub partition: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    /// Time limit of each array task, if given.
    pub time: Option<String>,
    /// Written, not (yet) submitted, when None.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub array_job_id: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    /// The aggregation job's id, once submitted.
    pub aggregate_job_id: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    /// When it was submitted, s since the Unix epoch.
    pub submitted_unix: Option<u64>,
    /// Array job ids of earlier submissions of this campaign folder, oldest first.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub earlier_array_job_ids: Vec<String>,
}

/// The python of `post/`'s virtual environment next to this crate's sources, if there is one.
fn report_python() -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv/bin/python");
    p.exists().then_some(p)
}

fn write_file(path: &Path, text: &str, exec: bool) -> Result<(), CampaignError> {
    crate::io::write_atomic(path, text.as_bytes()).map_err(|e| CampaignError::write(path, e))?;
    if exec {
        use std::os::unix::fs::PermissionsExt;
        let _ = std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755));
    }
    Ok(())
}

/// The job id in `sbatch --parsable` output (`id` or `id;cluster`).
fn parse_job_id(out: &str) -> Option<String> {
    let id = out.trim().lines().last()?.split(';').next()?.trim();
    (!id.is_empty() && id.chars().all(|c| c.is_ascii_digit())).then(|| id.to_string())
}

fn sbatch(args: &[&str]) -> Result<String, CampaignError> {
    let o = Command::new("sbatch")
        .arg("--parsable")
        .args(args)
        .output()
        .map_err(CampaignError::SbatchMissing)?;
    if !o.status.success() {
        return Err(CampaignError::SbatchFailed {
            args: args.join(" "),
            stderr: String::from_utf8_lossy(&o.stderr).trim().to_string(),
        });
    }
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    parse_job_id(&text).ok_or(CampaignError::SbatchNoId(text))
}

fn new_entry(k: &CampaignCase) -> CaseEntry {
    super::runner::entry_for(k, &estimate(&k.case), None)
}

/// The campaign folder (absolute) with its `slurm/{cases,logs,state}` folders made.
fn make_folders(out: &Path) -> Result<PathBuf, CampaignError> {
    std::fs::create_dir_all(out).map_err(|e| CampaignError::create_dir(out, e))?;
    let dir = std::path::absolute(out).map_err(|e| CampaignError::read(out, e))?;
    let sd = slurm_dir(&dir);
    for sub in ["cases", "logs", "state"] {
        std::fs::create_dir_all(sd.join(sub))
            .map_err(|e| CampaignError::create_dir(sd.join(sub), e))?;
    }
    Ok(dir)
}

/// The cases to run (each resolved into `slurm/cases/<case>.yaml`) and those done already, the
/// manifest's entries brought up to date; also the largest case's fluid particles.
fn queue_cases(
    c: &Campaign,
    dir: &Path,
    manifest: &mut Manifest,
) -> Result<(Vec<String>, Vec<String>, usize), CampaignError> {
    let sd = slurm_dir(dir);
    let mut tasks = Vec::new();
    let mut done = Vec::new();
    let mut largest = 0;
    for k in &c.cases {
        let cdir = dir.join(&k.name);
        let prev = manifest.get(&k.name).cloned();
        let is_done = case_done(&cdir, &k.hash, k.case.config.run.t_end);
        let mut e = match prev {
            Some(p) if p.config_hash == k.hash => p,
            _ => new_entry(k),
        };
        e.expect = k.expect;
        largest = largest.max(e.fluid_particles);
        if is_done {
            if e.status != CaseStatus::Done {
                e.status = CaseStatus::Done;
                e.diagnosis = None;
            }
            done.push(k.name.clone());
        } else {
            e.status = CaseStatus::Pending;
            e.diagnosis = None;
            let path = sd.join("cases").join(format!("{}.yaml", k.name));
            write_file(&path, &k.case.text, false)?;
            tasks.push(k.name.clone());
        }
        manifest.upsert(e);
    }
    Ok((tasks, done, largest))
}

/// Submit the array and, after it, the aggregation job; record their ids in `rec`.
fn submit(
    script: &Path,
    agg: &Path,
    dir: &Path,
    rec: &mut SlurmJobs,
    report: &mut SlurmReport,
) -> Result<(), CampaignError> {
    let s = script.display().to_string();
    let arr = sbatch(&[&s])?;
    let dep = format!("--dependency=afterany:{arr}");
    let ag = agg.display().to_string();
    let agj = match sbatch(&[&dep, &ag]) {
        Ok(j) => Some(j),
        Err(e) => {
            report.warning = Some(format!("{e}; the array runs, but collect the results by hand: wcmps campaign {} --status --collect", dir.display()));
            None
        }
    };
    rec.array_job_id = Some(arr.clone());
    rec.aggregate_job_id = agj.clone();
    rec.submitted_unix = Some(now_unix());
    let _ = writeln!(
        report.text,
        "submitted: array job {arr} ({} tasks), aggregation job {} (afterany:{arr})",
        rec.tasks.len(),
        agj.as_deref().unwrap_or("-")
    );
    Ok(())
}

/// Write the campaign's cases and job scripts into `out/slurm/` (and submit them with
/// `opts.submit`), recording it in the manifest. Errors leave nothing submitted.
pub fn write_slurm(
    c: &Campaign,
    out: &Path,
    opts: &SlurmOptions,
) -> Result<SlurmReport, CampaignError> {
    let dir = make_folders(out)?;
    let sd = slurm_dir(&dir);
    let (mpath, mut manifest) = Manifest::open_for(&dir, &c.name, &c.file)?;
    if let Some(j) = manifest.slurm.as_ref().and_then(|s| s.array_job_id.clone()) {
        if opts.submit && squeue_has(&j) == Some(true) {
            return Err(CampaignError::StillQueued { job: j, dir });
        }
    }
    manifest.campaign_file = c.file.clone();
    manifest.wcmps_version = env!("CARGO_PKG_VERSION").into();
    manifest.wcmps_build = crate::build::BUILD.into();
    let (tasks, done, largest) = queue_cases(c, &dir, &mut manifest)?;
    let cpus = opts
        .cpus_per_case
        .unwrap_or_else(|| (largest / MIN_FLUID_PER_THREAD).clamp(1, 16));
    let wcmps = std::env::current_exe()
        .and_then(std::path::absolute)
        .map_err(CampaignError::Binary)?;
    let spec = ScriptSpec {
        campaign: c.name.clone(),
        campaign_file: c.file.clone(),
        dir: dir.clone(),
        wcmps,
        tasks: tasks.clone(),
        cpus_per_case: cpus,
        partition: opts.partition.clone(),
        time: opts.time.clone(),
        signal_secs: opts.signal_secs,
        extra: opts.sbatch_extra.clone(),
        report_python: report_python(),
    };
    let script = sd.join("campaign.sbatch");
    let agg = sd.join("aggregate.sbatch");
    write_file(&agg, &aggregate_script(&spec), true)?;
    let mut report = SlurmReport::default();
    let _ = writeln!(
        report.text,
        "campaign `{}`: {} cases, {} done already, {} in the array",
        c.name,
        c.cases.len(),
        done.len(),
        tasks.len()
    );
    let mut rec = SlurmJobs {
        script: "slurm/campaign.sbatch".into(),
        aggregate_script: "slurm/aggregate.sbatch".into(),
        tasks,
        cpus_per_case: cpus,
        partition: opts.partition.clone(),
        time: opts.time.clone(),
        earlier_array_job_ids: manifest
            .slurm
            .as_ref()
            .map(|s| {
                let mut v = s.earlier_array_job_ids.clone();
                v.extend(s.array_job_id.clone());
                v
            })
            .unwrap_or_default(),
        ..Default::default()
    };
    if rec.tasks.is_empty() {
        let _ = std::fs::remove_file(&script);
        let _ = writeln!(
            report.text,
            "every case is done: no array to run (the report: make report CAMPAIGN={})",
            dir.display()
        );
    } else {
        write_file(&script, &array_script(&spec), true)?;
        let _ = writeln!(
            report.text,
            "wrote {} and {}",
            script.display(),
            agg.display()
        );
        if opts.submit {
            submit(&script, &agg, &dir, &mut rec, &mut report)?;
        } else {
            let _ = writeln!(
                report.text,
                "not submitted (add --submit, or sbatch the scripts as their header says)"
            );
        }
        let _ = writeln!(
            report.text,
            "follow it with: wcmps campaign {} --status",
            dir.display()
        );
    }
    manifest.slurm = Some(rec);
    manifest
        .save(&mpath)
        .map_err(|e| CampaignError::write(&mpath, e))?;
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn job_ids() {
        assert_eq!(parse_job_id("123\n").as_deref(), Some("123"));
        assert_eq!(parse_job_id("123;cluster\n").as_deref(), Some("123"));
        assert_eq!(parse_job_id("oops"), None);
    }
}
