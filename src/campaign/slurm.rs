//! `wcmps campaign FILE --out DIR --backend slurm`: the campaign as a Slurm job array.
//!
//! Writes, under `DIR/slurm/`:
//! - `cases/<case>.yaml`: each case resolved (the text `wcmps run` reads), so that tasks do not
//!   depend on the campaign file or its expansion at run time;
//! - `campaign.sbatch`: an array job, one task per case not yet done; task `i` runs
//!   `wcmps run DIR/slurm/cases/<case>.yaml --out DIR/<case>`, which resumes from the case's newest
//!   checkpoint. `--requeue` is on and Slurm sends the batch shell USR1 `--signal-secs` before
//!   the time limit (`--signal=B:USR1@secs`); the shell passes it on as one SIGTERM (wcmps ends
//!   at once on a second signal, and Slurm's own job-wide SIGTERM reaches wcmps directly), wcmps
//!   writes a checkpoint and exits 75, and the task requeues itself (`scontrol requeue`) to
//!   continue. A task requeued, preempted or cancelled by Slurm gets SIGTERM and stops the same
//!   way; a requeued one continues from the checkpoint. Logs go to
//!   `logs/<case>.log` (appended over restarts); `state/<case>` holds the task's last state and
//!   exit code;
//! - `aggregate.sbatch`: runs after the whole array (`afterany`): `wcmps campaign DIR --status
//!   --collect` (writes the manifest from the case folders), then the report when `post/` is
//!   installed (skipped with a note otherwise).
//!
//! With `--submit` both are submitted with `sbatch` and the job ids recorded in the manifest.

use super::manifest::{now_unix, CaseEntry, CaseStatus, Manifest};
use super::schedule::{estimate, MIN_FLUID_PER_THREAD};
use super::status::case_done;
use super::Campaign;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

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

/// What the manifest records of the Slurm submission.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, Default)]
pub struct SlurmJobs {
    /// The array script, relative to the campaign folder.
    pub script: String,
    /// The aggregation script, relative to the campaign folder.
    pub aggregate_script: String,
    /// The case of each array index.
    pub tasks: Vec<String>,
    pub cpus_per_case: usize,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub partition: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time: Option<String>,
    /// Written, not (yet) submitted, when None.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub array_job_id: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub aggregate_job_id: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub submitted_unix: Option<u64>,
    /// Array job ids of earlier submissions of this campaign folder, oldest first.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub earlier_array_job_ids: Vec<String>,
}

/// The Slurm folder of a campaign folder.
pub fn slurm_dir(out: &Path) -> PathBuf {
    out.join("slurm")
}

/// Quote for the shell: `'...'` with `'` as `'\''`.
pub fn sh_quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', "'\\''"))
}

/// Everything the scripts are made of.
#[derive(Debug, Clone)]
pub struct ScriptSpec {
    pub campaign: String,
    pub campaign_file: String,
    /// The campaign folder, absolute.
    pub dir: PathBuf,
    /// The wcmps binary, absolute.
    pub wcmps: PathBuf,
    /// Case per array index.
    pub tasks: Vec<String>,
    pub cpus_per_case: usize,
    pub partition: Option<String>,
    pub time: Option<String>,
    pub signal_secs: u32,
    pub extra: Vec<String>,
    /// The python that runs the report (`post/`'s venv), when known at generation time.
    pub report_python: Option<PathBuf>,
}

/// `--sbatch-extra` lines split into #SBATCH header lines and commands.
fn split_extra(extra: &[String]) -> (Vec<String>, Vec<String>) {
    let mut header = Vec::new();
    let mut body = Vec::new();
    for l in extra {
        let t = l.trim();
        if t.is_empty() {
            continue;
        }
        if t.starts_with("#SBATCH") {
            header.push(t.to_string());
        } else if t.starts_with('-') {
            header.push(format!("#SBATCH {t}"));
        } else {
            body.push(t.to_string());
        }
    }
    (header, body)
}

fn common_header(s: &ScriptSpec, out: &mut String) {
    let _ = writeln!(out, "#SBATCH --ntasks=1");
    let _ = writeln!(out, "#SBATCH --cpus-per-task={}", s.cpus_per_case);
    if let Some(p) = &s.partition {
        let _ = writeln!(out, "#SBATCH --partition={p}");
    }
}

/// The user's extra header lines, `set -u`, the user's body lines (module loads), and the
/// WCMPS and DIR variables: the part both scripts share after their own #SBATCH lines.
fn preamble(s: &ScriptSpec, header: &[String], body: &[String], d: &str, o: &mut String) {
    for l in header {
        let _ = writeln!(o, "{l}");
    }
    let _ = writeln!(o, "set -u");
    for l in body {
        let _ = writeln!(o, "{l}");
    }
    let _ = writeln!(
        o,
        "WCMPS=${{WCMPS_BIN:-{}}}",
        sh_quote(&s.wcmps.display().to_string())
    );
    let _ = writeln!(o, "DIR={}", sh_quote(d));
}

/// The array script (`campaign.sbatch`).
pub fn array_script(s: &ScriptSpec) -> String {
    let d = s.dir.display().to_string();
    let (xh, xb) = split_extra(&s.extra);
    let mut o = String::new();
    let _ = writeln!(o, "#!/bin/bash");
    let _ = writeln!(
        o,
        "# Campaign `{}` ({}) as a Slurm job array, written by wcmps {}: one task per case not yet done.",
        s.campaign,
        s.campaign_file,
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        o,
        "# Task i runs case CASES[i]: wcmps run {d}/slurm/cases/<case>.yaml --out {d}/<case>, resuming from\n\
         # the case's newest checkpoint. {}s before the time limit Slurm sends USR1, passed on to wcmps as\n\
         # SIGTERM (on requeue or preemption Slurm sends wcmps SIGTERM itself); wcmps writes a checkpoint\n\
         # and exits 75, and the task requeues itself to continue.\n\
         # Submit with `wcmps campaign ... --backend slurm --submit`, or by hand:\n\
         #   A=$(sbatch --parsable {d}/slurm/campaign.sbatch)\n\
         #   sbatch --dependency=afterany:${{A%%;*}} {d}/slurm/aggregate.sbatch\n\
         # Logs: {d}/slurm/logs/<case>.log. State: wcmps campaign {d} --status",
        s.signal_secs
    );
    let _ = writeln!(o, "#SBATCH --job-name=wcmps-{}", s.campaign);
    let _ = writeln!(o, "#SBATCH --array=0-{}", s.tasks.len().saturating_sub(1));
    common_header(s, &mut o);
    if let Some(t) = &s.time {
        let _ = writeln!(o, "#SBATCH --time={t}");
    }
    let _ = writeln!(o, "#SBATCH --requeue");
    let _ = writeln!(o, "#SBATCH --open-mode=append");
    let _ = writeln!(o, "#SBATCH --signal=B:USR1@{}", s.signal_secs);
    let _ = writeln!(o, "#SBATCH --output={d}/slurm/logs/slurm-%A_%a.out");
    preamble(s, &xh, &xb, &d, &mut o);
    let _ = writeln!(o, "CASES=(");
    for c in &s.tasks {
        let _ = writeln!(o, "  {}", sh_quote(c));
    }
    let _ = writeln!(o, ")");
    o.push_str(ARRAY_BODY);
    o
}

const ARRAY_BODY: &str = r#"CASE=${CASES[$SLURM_ARRAY_TASK_ID]}
OUT="$DIR/$CASE"
TASK="${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}"
RESTART=${SLURM_RESTART_COUNT:-0}
STATE="$DIR/slurm/state/$CASE"
mkdir -p "$DIR/slurm/state" "$DIR/slurm/logs"
exec >>"$DIR/slurm/logs/$CASE.log" 2>&1
say() { echo "[wcmps-slurm $(date '+%F %T')] $*"; }
say "task $TASK (job $SLURM_JOB_ID, restart $RESTART) case $CASE on $(hostname)"
echo "running $(date +%s) $TASK $RESTART" >"$STATE"
child=0
rc=0
# Slurm signals every process of the job on requeue, preemption, scancel and at the time limit:
# wcmps gets that SIGTERM itself (a second one would end it before its checkpoint). Before the
# time limit Slurm sends this shell alone USR1 (--signal=B:USR1@secs), passed on as one SIGTERM.
# Only then does the task requeue itself: after Slurm's own SIGTERM, Slurm decides (a requeued
# or preempted task comes back, a cancelled one stays cancelled).
limit=0
on_term() { say "SIGTERM: wcmps writes a checkpoint and stops"; }
on_usr1() {
  say "USR1: the time limit is near; SIGTERM to wcmps, which writes a checkpoint and stops"
  limit=1
  if [ "$child" -ne 0 ]; then kill -TERM "$child" 2>/dev/null; fi
}
trap on_term TERM
trap on_usr1 USR1
run() {
  "$WCMPS" run "$DIR/slurm/cases/$CASE.yaml" --out "$OUT" --threads "${SLURM_CPUS_PER_TASK:-1}" "$@" &
  child=$!
  # wait returns early (> 128) when the trap runs; wait again until wcmps has exited.
  while :; do wait "$child"; rc=$?; kill -0 "$child" 2>/dev/null || break; done
  if [ "$rc" -gt 128 ]; then wait "$child"; r=$?; [ "$r" -ne 127 ] && rc=$r; fi
  child=0
}
run
if [ "$rc" -eq 2 ] && [ -e "$OUT/series.csv" ]; then
  say "wcmps cannot resume $OUT (see above): moving its results aside (--fresh) and starting over"
  run --fresh
fi
echo "exited $(date +%s) $TASK $RESTART $rc" >"$STATE"
case "$rc" in
  0) say "case done"; exit 0 ;;
  75)
    if [ "$limit" -eq 1 ]; then
      say "checkpointed before the time limit (exit 75); requeueing $TASK to continue"
      scontrol requeue "$TASK" 2>&1 || say "could not requeue $TASK: submit the campaign again to continue"
    else
      say "checkpointed and stopped by Slurm (exit 75): a requeued task continues from the checkpoint; a cancelled one resumes when the campaign is submitted again"
    fi
    exit 75 ;;
  *) say "FAILED: wcmps exit code $rc"; exit "$rc" ;;
esac
"#;

/// The aggregation script (`aggregate.sbatch`), run after the array.
pub fn aggregate_script(s: &ScriptSpec) -> String {
    let d = s.dir.display().to_string();
    let (xh, xb) = split_extra(&s.extra);
    let mut o = String::new();
    let _ = writeln!(o, "#!/bin/bash");
    let _ = writeln!(
        o,
        "# Campaign `{}`: after the array (afterany), write the manifest from the case folders and\n\
         # make the report ({d}/report) when post/ (python -m wcmps_post) is installed.",
        s.campaign
    );
    let _ = writeln!(o, "#SBATCH --job-name=wcmps-{}-report", s.campaign);
    let one = ScriptSpec {
        cpus_per_case: 1,
        ..s.clone()
    };
    common_header(&one, &mut o);
    let _ = writeln!(o, "#SBATCH --open-mode=append");
    let _ = writeln!(o, "#SBATCH --output={d}/slurm/logs/aggregate.log");
    preamble(s, &xh, &xb, &d, &mut o);
    let _ = writeln!(
        o,
        "PY={}",
        sh_quote(
            &s.report_python
                .as_ref()
                .map(|p| p.display().to_string())
                .unwrap_or_default()
        )
    );
    o.push_str(AGGREGATE_BODY);
    o
}

const AGGREGATE_BODY: &str = r#"say() { echo "[wcmps-slurm $(date '+%F %T')] $*"; }
say "aggregation job ${SLURM_JOB_ID:-?}: collecting the cases"
"$WCMPS" campaign "$DIR" --status --collect || say "warning: collecting the cases failed (exit $?)"
if [ -z "$PY" ] || [ ! -x "$PY" ]; then
  if command -v python3 >/dev/null 2>&1 && python3 -c 'import wcmps_post' 2>/dev/null; then PY=python3; else PY=; fi
fi
if [ "${WCMPS_NO_REPORT:-0}" = 1 ]; then
  say "WCMPS_NO_REPORT=1: no report"
elif [ -n "$PY" ]; then
  say "report into $DIR/report"
  MPLBACKEND=Agg VTK_DEFAULT_OPENGL_WINDOW=vtkEGLRenderWindow \
    "$PY" -m wcmps_post report "$DIR" --out "$DIR/report" --wcmps "$WCMPS" \
    || say "warning: the report failed (exit $?)"
else
  say "the report tool (post/: python -m wcmps_post) is not installed here: no report; run \`make report CAMPAIGN=$DIR\` where it is"
fi
mkdir -p "$DIR/slurm/state"
echo "finished $(date +%s) ${SLURM_JOB_ID:-?}" >"$DIR/slurm/state/aggregate"
say "aggregation done"
exit 0
"#;

/// The python of `post/`'s virtual environment next to this crate's sources, if there is one.
fn report_python() -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv/bin/python");
    p.exists().then_some(p)
}

fn write_file(path: &Path, text: &str, exec: bool) -> Result<(), String> {
    crate::run::write_atomic(path, text.as_bytes())
        .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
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

fn sbatch(args: &[&str]) -> Result<String, String> {
    let o = Command::new("sbatch")
        .arg("--parsable")
        .args(args)
        .output()
        .map_err(|e| format!("cannot run sbatch: {e} (is Slurm installed here?)"))?;
    if !o.status.success() {
        return Err(format!(
            "sbatch {} failed: {}",
            args.join(" "),
            String::from_utf8_lossy(&o.stderr).trim()
        ));
    }
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    parse_job_id(&text).ok_or_else(|| format!("sbatch printed no job id: {text:?}"))
}

fn new_entry(k: &super::CampaignCase) -> CaseEntry {
    super::runner::entry_for(k, &estimate(&k.case), None)
}

/// `--backend slurm`: write the scripts (and submit them with `--submit`).
pub fn slurm_main(c: &Campaign, out: &Path, a: &SlurmArgs) -> ExitCode {
    match write_and_submit(c, out, a) {
        Ok(msg) => {
            print!("{msg}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(super::EXIT_INPUT)
        }
    }
}

fn write_and_submit(c: &Campaign, out: &Path, a: &SlurmArgs) -> Result<String, String> {
    if a.cpus_per_case == Some(0) {
        return Err("--cpus-per-case must be at least 1".into());
    }
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let dir = std::path::absolute(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let sd = slurm_dir(&dir);
    for sub in ["cases", "logs", "state"] {
        std::fs::create_dir_all(sd.join(sub))
            .map_err(|e| format!("cannot create {}: {e}", sd.join(sub).display()))?;
    }
    let (mpath, mut manifest) = Manifest::open_for(&dir, &c.name, &c.file)?;
    if let Some(j) = manifest.slurm.as_ref().and_then(|s| s.array_job_id.clone()) {
        if a.submit && super::status::squeue_has(&j) == Some(true) {
            return Err(format!(
                "the array job {j} of this campaign is still in the queue; wait for it (wcmps campaign {} --status) or scancel it first",
                dir.display()
            ));
        }
    }
    manifest.campaign_file = c.file.clone();
    manifest.wcmps_version = env!("CARGO_PKG_VERSION").into();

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
    let cpus = a
        .cpus_per_case
        .unwrap_or_else(|| (largest / MIN_FLUID_PER_THREAD).clamp(1, 16));
    let wcmps = std::env::current_exe()
        .and_then(std::path::absolute)
        .map_err(|e| format!("cannot locate the wcmps binary: {e}"))?;
    let spec = ScriptSpec {
        campaign: c.name.clone(),
        campaign_file: c.file.clone(),
        dir: dir.clone(),
        wcmps,
        tasks: tasks.clone(),
        cpus_per_case: cpus,
        partition: a.partition.clone(),
        time: a.time.clone(),
        signal_secs: a.signal_secs,
        extra: a.sbatch_extra.clone(),
        report_python: report_python(),
    };
    let script = sd.join("campaign.sbatch");
    let agg = sd.join("aggregate.sbatch");
    write_file(&agg, &aggregate_script(&spec), true)?;
    let mut msg = String::new();
    let _ = writeln!(
        msg,
        "campaign `{}`: {} cases, {} done already, {} in the array",
        c.name,
        c.cases.len(),
        done.len(),
        tasks.len()
    );
    let mut rec = SlurmJobs {
        script: "slurm/campaign.sbatch".into(),
        aggregate_script: "slurm/aggregate.sbatch".into(),
        tasks: tasks.clone(),
        cpus_per_case: cpus,
        partition: a.partition.clone(),
        time: a.time.clone(),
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
    if tasks.is_empty() {
        let _ = std::fs::remove_file(&script);
        let _ = writeln!(
            msg,
            "every case is done: no array to run (the report: make report CAMPAIGN={})",
            dir.display()
        );
        manifest.slurm = Some(SlurmJobs {
            array_job_id: None,
            ..rec
        });
        manifest
            .save(&mpath)
            .map_err(|e| format!("cannot write {}: {e}", mpath.display()))?;
        return Ok(msg);
    }
    write_file(&script, &array_script(&spec), true)?;
    let _ = writeln!(msg, "wrote {} and {}", script.display(), agg.display());
    if a.submit {
        let s = script.display().to_string();
        let arr = sbatch(&[&s])?;
        let dep = format!("--dependency=afterany:{arr}");
        let ag = agg.display().to_string();
        let agj = match sbatch(&[&dep, &ag]) {
            Ok(j) => Some(j),
            Err(e) => {
                eprintln!("warning: {e}; the array runs, but collect the results by hand: wcmps campaign {} --status --collect", dir.display());
                None
            }
        };
        rec.array_job_id = Some(arr.clone());
        rec.aggregate_job_id = agj.clone();
        rec.submitted_unix = Some(now_unix());
        let _ = writeln!(
            msg,
            "submitted: array job {arr} ({} tasks), aggregation job {} (afterany:{arr})",
            tasks.len(),
            agj.as_deref().unwrap_or("-")
        );
    } else {
        let _ = writeln!(
            msg,
            "not submitted (add --submit, or sbatch the scripts as their header says)"
        );
    }
    let _ = writeln!(
        msg,
        "follow it with: wcmps campaign {} --status",
        dir.display()
    );
    manifest.slurm = Some(rec);
    manifest
        .save(&mpath)
        .map_err(|e| format!("cannot write {}: {e}", mpath.display()))?;
    Ok(msg)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec() -> ScriptSpec {
        ScriptSpec {
            campaign: "smoke".into(),
            campaign_file: "campaigns/smoke.yaml".into(),
            dir: PathBuf::from("/data/c it's"),
            wcmps: PathBuf::from("/opt/wcmps"),
            tasks: vec!["a-0".into(), "b-1".into()],
            cpus_per_case: 2,
            partition: Some("long".into()),
            time: Some("1:00:00".into()),
            signal_secs: 120,
            extra: vec!["--mem=2G".into(), "module load hdf5".into()],
            report_python: None,
        }
    }

    #[test]
    fn array_script_header_and_body() {
        let s = array_script(&spec());
        for l in [
            "#SBATCH --array=0-1",
            "#SBATCH --cpus-per-task=2",
            "#SBATCH --partition=long",
            "#SBATCH --time=1:00:00",
            "#SBATCH --requeue",
            "#SBATCH --signal=B:USR1@120",
            "#SBATCH --mem=2G",
            "module load hdf5",
            "DIR='/data/c it'\\''s'",
            "  'b-1'",
            "scontrol requeue",
        ] {
            assert!(s.lines().any(|x| x == l || x.contains(l)), "{l} missing");
        }
        // Every #SBATCH line comes before the first command.
        let first_cmd = s.lines().position(|l| l == "set -u").unwrap();
        let lines: Vec<&str> = s.lines().collect();
        let last_sbatch = lines
            .iter()
            .rposition(|l| l.starts_with("#SBATCH"))
            .unwrap();
        assert!(last_sbatch < first_cmd);
        let a = aggregate_script(&spec());
        assert!(a.contains("--status --collect"));
        assert!(a.contains("#SBATCH --cpus-per-task=1"));
    }

    #[test]
    fn job_ids() {
        assert_eq!(parse_job_id("123\n").as_deref(), Some("123"));
        assert_eq!(parse_job_id("123;cluster\n").as_deref(), Some("123"));
        assert_eq!(parse_job_id("oops"), None);
    }
}
