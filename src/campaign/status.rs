//! `wcmps campaign DIR --status [--collect]`: where each case of a campaign folder stands, from
//! the manifest, the case folders (series.csv, checkpoints), the Slurm task records
//! (`DIR/slurm/state/<case>`, `DIR/slurm/logs/<case>.log`) and, where there is one, `squeue`.
//! `--collect` writes the states into the manifest (the Slurm aggregation job runs it).

use super::manifest::{CaseStatus, Manifest};
use super::slurm::slurm_dir;
use crate::io::checkpoint;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Queued jobs: id -> (state, reason).
pub type Queue = BTreeMap<String, (String, String)>;

/// Tolerance on "the run reached t_end".
fn reached(t: f64, t_end: f64) -> bool {
    t >= t_end - 1e-9 * t_end.abs().max(1.0)
}

/// True when the case folder holds a finished run of the case with `hash`: its newest valid
/// checkpoint is of this configuration and at `t_end` (a run always checkpoints at the end).
pub fn case_done(dir: &Path, hash: &str, t_end: f64) -> bool {
    if !dir.join("series.csv").exists() || checkpoint::list(dir).is_empty() {
        return false;
    }
    matches!(checkpoint::latest_valid(dir), Some((_, c)) if c.config_hash == hash && reached(c.state.t, t_end))
}

/// The last row of `series.csv`, by column name.
pub fn last_series_row(dir: &Path) -> Option<BTreeMap<String, String>> {
    let text = std::fs::read_to_string(dir.join("series.csv")).ok()?;
    let header: Vec<&str> = text.lines().next()?.split(',').collect();
    let last = text.lines().rev().find(|l| !l.trim().is_empty())?;
    if std::ptr::eq(last, text.lines().next()?) {
        return None;
    }
    let vals: Vec<&str> = last.split(',').collect();
    if vals.len() != header.len() {
        return None;
    }
    Some(
        header
            .iter()
            .zip(vals)
            .map(|(h, v)| (h.to_string(), v.to_string()))
            .collect(),
    )
}

fn num(row: &BTreeMap<String, String>, k: &str) -> Option<f64> {
    row.get(k)?.parse().ok()
}

/// The jobs of `ids` in the queue: `Some(id -> (state, reason))`, `None` without squeue.
pub fn squeue(ids: &[&str]) -> Option<Queue> {
    if ids.is_empty() {
        return Some(BTreeMap::new());
    }
    let o = Command::new("squeue")
        .args(["-h", "-r", "-o", "%i|%T|%r", "-j", &ids.join(",")])
        .output()
        .ok()?;
    // An id Slurm no longer knows makes squeue fail: nothing of it is queued.
    let text = String::from_utf8_lossy(&o.stdout);
    Some(
        text.lines()
            .filter_map(|l| {
                let mut p = l.trim().splitn(3, '|');
                Some((
                    p.next()?.to_string(),
                    (p.next()?.to_string(), p.next().unwrap_or("").to_string()),
                ))
            })
            .collect(),
    )
}

/// Whether job `id` (or any task of it) is in the queue; `None` without squeue.
pub fn squeue_has(id: &str) -> Option<bool> {
    squeue(&[id]).map(|m| {
        m.keys()
            .any(|k| k == id || k.starts_with(&format!("{id}_")))
    })
}

/// A task's record, `DIR/slurm/state/<case>`: `running UNIX TASK RESTART` or
/// `exited UNIX TASK RESTART RC`.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskRecord {
    /// `exited` (else `running`).
    pub exited: bool,
    /// When it was written, s since the Unix epoch.
    pub unix: u64,
    /// The array task, `JOB_INDEX`.
    pub task: String,
    /// Slurm's restart count.
    pub restart: u32,
    /// wcmps's exit code, once exited.
    pub rc: Option<i32>,
}

/// The record of `case` in the campaign folder `dir`, when there is one.
pub fn task_record(dir: &Path, case: &str) -> Option<TaskRecord> {
    let t = std::fs::read_to_string(slurm_dir(dir).join("state").join(case)).ok()?;
    let f: Vec<&str> = t.split_whitespace().collect();
    if f.len() < 4 {
        return None;
    }
    Some(TaskRecord {
        exited: f[0] == "exited",
        unix: f[1].parse().unwrap_or(0),
        task: f[2].to_string(),
        restart: f[3].parse().unwrap_or(0),
        rc: f.get(4).and_then(|s| s.parse().ok()),
    })
}

/// The case's task log.
pub fn log_path(dir: &Path, case: &str) -> PathBuf {
    slurm_dir(dir).join("logs").join(format!("{case}.log"))
}

/// The last `n` non-empty lines of a file.
pub fn tail(path: &Path, n: usize) -> Vec<String> {
    let Ok(t) = std::fs::read_to_string(path) else {
        return Vec::new();
    };
    let lines: Vec<&str> = t.lines().filter(|l| !l.trim().is_empty()).collect();
    lines[lines.len().saturating_sub(n)..]
        .iter()
        .map(|s| s.to_string())
        .collect()
}

/// One case's state.
#[derive(Debug, Clone)]
pub struct CaseView {
    /// The case.
    pub name: String,
    /// done, running, queued, stopped, failed, pending, …
    pub state: String,
    /// The manifest status it stands for.
    pub status: CaseStatus,
    /// Simulated time of the last row, s.
    pub t: Option<f64>,
    /// Simulated end time, s.
    pub t_end: f64,
    /// Checkpoints in its folder.
    pub checkpoints: usize,
    /// Its array task, `JOB_INDEX`, once submitted.
    pub task: Option<String>,
    /// Its state in the queue (and the reason), when queued.
    pub slurm: Option<String>,
    /// Slurm's restart count of its task.
    pub restart: Option<u32>,
    /// A note on what to do or what happened.
    pub note: String,
    /// The last lines of its log, when it failed.
    pub log_tail: Vec<String>,
    /// The last row of its `series.csv`, by column.
    pub row: Option<BTreeMap<String, String>>,
    /// When its task exited, s since the Unix epoch.
    pub finished_unix: Option<u64>,
}

/// The states of every case of the manifest.
pub fn survey(dir: &Path, m: &Manifest) -> (Vec<CaseView>, Option<Queue>) {
    let sl = m.slurm.as_ref();
    let arr = sl.and_then(|s| s.array_job_id.clone());
    let agg = sl.and_then(|s| s.aggregate_job_id.clone());
    let ids: Vec<&str> = arr.iter().chain(agg.iter()).map(|s| s.as_str()).collect();
    let queue = if ids.is_empty() { None } else { squeue(&ids) };
    let mut out = Vec::new();
    for e in &m.cases {
        let cdir = dir.join(&e.dir);
        let row = last_series_row(&cdir);
        let t = row.as_ref().and_then(|r| num(r, "t"));
        let checkpoints = checkpoint::list(&cdir).len();
        let idx = sl.and_then(|s| s.tasks.iter().position(|c| *c == e.name));
        let task = match (&arr, idx) {
            (Some(a), Some(i)) => Some(format!("{a}_{i}")),
            _ => None,
        };
        let rec = task_record(dir, &e.name);
        let queued = match (&queue, &task) {
            (Some(q), Some(tk)) => q.get(tk).cloned(),
            _ => None,
        };
        let mut v = CaseView {
            name: e.name.clone(),
            state: String::new(),
            status: CaseStatus::Pending,
            t,
            t_end: e.t_end,
            checkpoints,
            task: task.clone(),
            slurm: queued.as_ref().map(|(s, r)| {
                if r.is_empty() || r == "None" {
                    s.clone()
                } else {
                    format!("{s} ({r})")
                }
            }),
            restart: rec.as_ref().map(|r| r.restart),
            note: String::new(),
            log_tail: Vec::new(),
            row: row.clone(),
            finished_unix: rec.as_ref().filter(|r| r.exited).map(|r| r.unix),
        };
        let log = log_path(dir, &e.name);
        if case_done(&cdir, &e.config_hash, e.t_end) {
            v.state = "done".into();
            v.status = CaseStatus::Done;
            if let Some(r) = &row {
                v.note = format!(
                    "front {} m, {} steps",
                    num(r, "front_x")
                        .map(|x| format!("{x:.4}"))
                        .unwrap_or("?".into()),
                    r.get("steps").map(String::as_str).unwrap_or("?")
                );
            }
        } else if let Some((st, _)) = &queued {
            v.state = match st.as_str() {
                "RUNNING" => "running",
                "PENDING" => "queued",
                "COMPLETING" => "stopping",
                "REQUEUED" | "REQUEUE_FED" | "REQUEUE_HOLD" => "requeued",
                "SUSPENDED" => "suspended",
                _ => "in queue",
            }
            .into();
            v.status = if st == "RUNNING" {
                CaseStatus::Running
            } else {
                CaseStatus::Pending
            };
            if checkpoints > 0 && st != "RUNNING" {
                v.note = "resumes from its checkpoint".into();
            }
        } else if let Some(r) = rec.as_ref().filter(|r| r.exited) {
            match r.rc {
                Some(75) => {
                    v.state = "stopped".into();
                    v.note = "checkpointed (exit 75); submit the campaign again to continue".into();
                }
                Some(rc) => {
                    v.state = "failed".into();
                    v.status = CaseStatus::Failed;
                    v.note = if rc == 0 {
                        "wcmps exited 0 but the folder does not reach t_end".into()
                    } else {
                        format!("exit code {rc} (log {})", log.display())
                    };
                    v.log_tail = tail(&log, 6);
                }
                None => v.state = "unknown".into(),
            }
        } else if rec.is_some() && queue.is_some() {
            // The task started and left no exit record, and is not in the queue.
            v.state = "failed".into();
            v.status = CaseStatus::Failed;
            v.note = format!(
                "the task ended without an exit record (killed: time limit, memory, node?) (log {})",
                log.display()
            );
            v.log_tail = tail(&log, 6);
        } else if rec.is_some() {
            v.state = "running?".into();
            v.status = CaseStatus::Running;
            v.note = "started; no squeue here to tell".into();
        } else if task.is_some() && queue.is_some() {
            v.state = "not run".into();
            v.note = "not in the queue and never started (cancelled?); submit again".into();
        } else {
            v.state = "pending".into();
        }
        out.push(v);
    }
    (out, queue)
}

/// The `--status` text.
pub fn status_text(dir: &Path, m: &Manifest, views: &[CaseView], queue: &Option<Queue>) -> String {
    let mut s = String::new();
    let _ = write!(
        s,
        "campaign `{}` ({}): {} cases",
        m.campaign,
        dir.display(),
        m.cases.len()
    );
    if let Some(sl) = &m.slurm {
        match &sl.array_job_id {
            Some(a) => {
                let _ = write!(s, "; array job {a} ({} tasks)", sl.tasks.len());
            }
            None => {
                let _ = write!(s, "; array script written, not submitted");
            }
        }
        if let Some(g) = &sl.aggregate_job_id {
            let st = queue
                .as_ref()
                .and_then(|q| q.get(g))
                .map(|(a, r)| format!("{a} ({r})"))
                .or_else(|| {
                    std::fs::read_to_string(slurm_dir(dir).join("state/aggregate"))
                        .ok()
                        .map(|_| "finished".to_string())
                })
                .unwrap_or_else(|| {
                    if queue.is_some() {
                        "not in the queue".into()
                    } else {
                        "?".into()
                    }
                });
            let _ = write!(s, ", aggregation job {g}: {st}");
        }
    }
    if queue.is_none() && m.slurm.as_ref().is_some_and(|s| s.array_job_id.is_some()) {
        let _ = write!(s, " (no squeue here: states from the folders only)");
    }
    s.push('\n');
    let w = views.iter().map(|v| v.name.len()).max().unwrap_or(4).max(4);
    let _ = writeln!(
        s,
        "{:<w$}  {:<8}  {:>17}  {:>5}  {:<10}  {:<22}  note",
        "case", "state", "t / t_end s", "ckpts", "task", "slurm"
    );
    for v in views {
        let t = format!(
            "{}/{}",
            v.t.map(|t| format!("{t:.3}")).unwrap_or_else(|| "-".into()),
            v.t_end
        );
        let slurm = match (&v.slurm, v.restart) {
            (Some(q), Some(r)) if r > 0 => format!("{q} restart {r}"),
            (Some(q), _) => q.clone(),
            (None, Some(r)) if r > 0 => format!("- (restarts {r})"),
            _ => "-".into(),
        };
        let _ = writeln!(
            s,
            "{:<w$}  {:<8}  {:>17}  {:>5}  {:<10}  {:<22}  {}",
            v.name,
            v.state,
            t,
            v.checkpoints,
            v.task.as_deref().unwrap_or("-"),
            slurm,
            v.note
        );
        for l in &v.log_tail {
            let _ = writeln!(s, "    | {l}");
        }
    }
    let mut counts: BTreeMap<&str, usize> = BTreeMap::new();
    for v in views {
        *counts.entry(v.state.as_str()).or_default() += 1;
    }
    let _ = writeln!(
        s,
        "{}",
        counts
            .iter()
            .map(|(k, n)| format!("{n} {k}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    s
}

/// Write the survey into the manifest's entries.
pub fn collect_into(m: &mut Manifest, views: &[CaseView]) {
    let cpus = m.slurm.as_ref().map(|s| s.cpus_per_case);
    for v in views {
        let Some(e) = m.get_mut(&v.name) else {
            continue;
        };
        e.status = v.status;
        e.diagnosis = match v.status {
            CaseStatus::Failed => Some(if v.log_tail.is_empty() {
                v.note.clone()
            } else {
                format!("{}; log tail: {}", v.note, v.log_tail.join(" | "))
            }),
            _ if !v.note.is_empty() && v.status != CaseStatus::Done => Some(v.note.clone()),
            _ => None,
        };
        if let Some(r) = v.restart {
            e.attempts = e.attempts.max(r + 1);
        }
        if e.threads.is_none() {
            e.threads = cpus;
        }
        if v.status == CaseStatus::Done {
            if let Some(r) = &v.row {
                e.steps = num(r, "steps").map(|x| x as u64);
                e.wall_s = num(r, "wall_s");
                e.final_front_x = num(r, "front_x");
                if let Some(st) = e.steps.filter(|&s| s > 0) {
                    let per_step = |col: &str| num(r, col).map(|n| n / st as f64);
                    e.mean_dt = num(r, "t").map(|t| t / st as f64);
                    e.cg_iterations_per_step = per_step("cg_iterations");
                    e.ppe_iterations_per_step = per_step("ppe_iterations");
                }
                if let Some(f) = num(r, "fluid_particles") {
                    e.fluid_particles = f as usize;
                }
                if let (Some(st), Some(w)) = (e.steps, e.wall_s) {
                    e.particle_steps_per_s =
                        Some(e.fluid_particles as f64 * st as f64 / w.max(1e-9));
                }
            }
            if e.finished_unix.is_none() {
                e.finished_unix = v.finished_unix;
            }
        }
    }
}
