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
//! With `--submit` both are submitted with `sbatch` and the job ids recorded in the manifest
//! (`submit.rs`).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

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
    /// The campaign's name.
    pub campaign: String,
    /// The campaign file, as given.
    pub campaign_file: String,
    /// The campaign folder, absolute.
    pub dir: PathBuf,
    /// The wcmps binary, absolute.
    pub wcmps: PathBuf,
    /// Case per array index.
    pub tasks: Vec<String>,
    /// CPUs (rayon threads) per task.
    pub cpus_per_case: usize,
    /// Slurm partition, if given.
    pub partition: Option<String>,
    /// Time limit of each array task, as sbatch takes it.
    pub time: Option<String>,
    /// Seconds before the time limit at which Slurm signals a task (USR1).
    pub signal_secs: u32,
    /// `--sbatch-extra` lines.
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
}
