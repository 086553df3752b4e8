//! Running a campaign: the cases side by side on a pool of workers, the manifest kept current.

use super::manifest::{now_unix, CaseEntry, CaseStatus, Machine, Manifest};
use super::progress::{lock, Progress};
use super::schedule::{choose_split, estimate, Estimate, Split};
use super::{fmt_duration, machine_cores, Campaign, CampaignCase, CampaignError};
use crate::run::{run_case, ProgressHook, RunError, RunOptions, RunSummary};
use indicatif::ProgressBar;
use std::collections::VecDeque;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// Options of `wcmps campaign --out`.
#[derive(Debug, Clone, Default)]
pub struct CampaignOptions {
    /// The campaign folder; each case runs in `out/<name>/`.
    pub out: PathBuf,
    /// Cases at once (default: from the cores and the cases).
    pub jobs: Option<usize>,
    /// Rayon threads per case (default: from the cores and the cases).
    pub threads_per_case: Option<usize>,
    /// No progress output.
    pub quiet: bool,
}

/// What a campaign invocation did.
#[derive(Debug, Clone)]
pub struct CampaignOutcome {
    /// Cases run to completion now.
    pub ran: Vec<String>,
    /// Cases already done (same config hash), not run again.
    pub skipped: Vec<String>,
    /// Cases that failed, with the diagnosis.
    pub failed: Vec<(String, String)>,
    /// Cases stopped by SIGTERM/SIGINT after their checkpoint; running the campaign again
    /// resumes them. Cases not yet started stay pending.
    pub interrupted: Vec<String>,
    /// True when a signal stopped the campaign.
    pub stopped_by_signal: bool,
    /// How the cases were spread over the cores.
    pub split: Split,
    /// Wall time of this invocation, s.
    pub wall_s: f64,
    /// The manifest as written at the end.
    pub manifest: Manifest,
}

/// How to start a case.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mode {
    /// Let `run_case` pick up what the folder holds (resume from a checkpoint); when it refuses
    /// the folder (results but nothing to resume from), start over.
    Resume,
    /// The folder's results belong to another configuration: move them aside and start over.
    Fresh,
}

/// A pending manifest entry for a case, keeping the attempt count of a previous entry with the
/// same config hash.
pub(super) fn entry_for(c: &CampaignCase, e: &Estimate, prev: Option<&CaseEntry>) -> CaseEntry {
    let attempts = prev
        .filter(|p| p.config_hash == c.hash)
        .map(|p| p.attempts)
        .unwrap_or(0);
    CaseEntry {
        name: c.name.clone(),
        config_hash: c.hash.clone(),
        status: CaseStatus::Pending,
        diagnosis: None,
        dir: c.name.clone(),
        assignment: c.assignment.iter().cloned().collect(),
        fluid_particles: e.fluid,
        boundary_particles: e.boundary,
        t_end: c.case.config.run.t_end,
        expect: c.expect,
        estimated_particle_steps: e.particle_steps,
        threads: None,
        attempts,
        steps: None,
        wall_s: None,
        particle_steps_per_s: None,
        mean_dt: None,
        cg_iterations_per_step: None,
        ppe_iterations_per_step: None,
        final_front_x: None,
        started_unix: None,
        finished_unix: None,
    }
}

fn panic_text(p: Box<dyn std::any::Any + Send>) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".into()
    }
}

/// The manifest's diagnosis of a failed run: its kind, then its message.
fn diagnosis(e: &RunError) -> String {
    let kind = match e {
        RunError::Output { .. } => "output folder",
        RunError::BlowUp { .. } => "blow-up",
        RunError::Io { .. } => "i/o",
        RunError::Interrupted { .. } => "interrupted",
    };
    format!("{kind}: {e}")
}

/// Why a case did not finish.
enum Stop {
    /// Stopped by a signal after its checkpoint: resumable.
    Interrupted(String),
    /// Failed, with the diagnosis.
    Failed(String),
}

fn stop_of(e: RunError) -> Stop {
    match e {
        RunError::Interrupted { .. } => Stop::Interrupted(e.to_string()),
        e => Stop::Failed(diagnosis(&e)),
    }
}

/// Run one case into `dir`: resume or start over as `mode` says.
fn run_one(
    case: &CampaignCase,
    dir: &Path,
    mode: Mode,
    threads: usize,
    hook: ProgressHook,
    log: &dyn Fn(&str),
) -> Result<RunSummary, Stop> {
    let mut opts = RunOptions {
        threads: Some(threads),
        fresh: mode == Mode::Fresh,
        quiet: true,
        ..Default::default()
    };
    opts.progress = Some(hook);
    let attempt = |opts: &RunOptions| {
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            run_case(&case.case, dir, opts)
        }))
        .map_err(|p| Stop::Failed(format!("panic: {}", panic_text(p))))
    };
    match attempt(&opts)? {
        Ok(s) => Ok(s),
        Err(m @ RunError::Output { .. })
            if mode == Mode::Resume && dir.join("series.csv").exists() =>
        {
            // An interrupted case with no checkpoint `run_case` can resume from (killed before
            // its first one, or one of another configuration): start it over (its
            // partial results are moved to previous-N/ by `run_case`).
            log(&format!(
                "[{}] cannot resume ({m}); starting it over",
                case.name
            ));
            opts.fresh = true;
            attempt(&opts)?.map_err(stop_of)
        }
        Err(e) => Err(stop_of(e)),
    }
}

/// The manifest brought up to date for this invocation: the cases already done (same config
/// hash, skipped) and those to run, with how to start each and its estimate.
fn plan(
    c: &Campaign,
    out: &Path,
    manifest: &mut Manifest,
) -> (Vec<String>, Vec<(usize, Mode, Estimate)>) {
    let mut skipped = Vec::new();
    let mut todo = Vec::new();
    for (i, k) in c.cases.iter().enumerate() {
        let dir = out.join(&k.name);
        let prev = manifest.get(&k.name).cloned();
        let same = prev.as_ref().is_some_and(|p| p.config_hash == k.hash);
        if same
            && prev.as_ref().is_some_and(|p| p.status == CaseStatus::Done)
            && dir.join("series.csv").exists()
        {
            // The expectation is not part of the config hash: take the file's latest.
            if let Some(e) = manifest.get_mut(&k.name) {
                e.expect = k.expect;
            }
            skipped.push(k.name.clone());
            continue;
        }
        let e = estimate(&k.case);
        let mode = if prev.is_some() && !same {
            Mode::Fresh
        } else {
            Mode::Resume
        };
        manifest.upsert(entry_for(k, &e, prev.as_ref()));
        todo.push((i, mode, e));
    }
    (skipped, todo)
}

/// What the workers share while the campaign runs.
struct Shared<'a> {
    c: &'a Campaign,
    out: &'a Path,
    todo: &'a [(usize, Mode, Estimate)],
    threads_per_case: usize,
    progress: Arc<Progress>,
    mpath: PathBuf,
    manifest: Mutex<Manifest>,
    /// The latest failure to write the manifest.
    save_err: Mutex<Option<CampaignError>>,
    ran: Mutex<Vec<String>>,
    failed: Mutex<Vec<(String, String)>>,
    interrupted: Mutex<Vec<String>>,
}

impl Shared<'_> {
    /// Change the entry of case `name` and write the manifest.
    fn update(&self, name: &str, f: &dyn Fn(&mut CaseEntry)) {
        let mut m = lock(&self.manifest);
        if let Some(e) = m.get_mut(name) {
            f(e);
        }
        if let Err(e) = m.save(&self.mpath) {
            *lock(&self.save_err) = Some(CampaignError::write(&self.mpath, e));
        }
    }

    /// The progress hook of the case in `slot`: its bar, or a line per tenth of its run.
    fn hook(&self, slot: usize, k: &CampaignCase, bar: Option<ProgressBar>) -> ProgressHook {
        let t_end = k.case.config.run.t_end;
        let case_start = Instant::now();
        let last_decile = Mutex::new((0u32, None::<(f64, u64, Instant)>));
        let p2 = Arc::clone(&self.progress);
        let name = k.name.clone();
        ProgressHook(Arc::new(move |t: f64, steps: u64| {
            let frac = (t / t_end).clamp(0.0, 1.0);
            p2.set_frac(slot, frac);
            let mut g = lock(&last_decile);
            // Rates from the first report on, so that a resumed case reads right.
            let (t_first, s_first, w_first) = *g.1.get_or_insert((t, steps, Instant::now()));
            let el = w_first.elapsed().as_secs_f64();
            let (rate, eta) = if el > 0.0 && t > t_first {
                (
                    (steps - s_first) as f64 / el,
                    (t_end - t) * el / (t - t_first),
                )
            } else {
                (
                    steps as f64 / case_start.elapsed().as_secs_f64().max(1e-9),
                    f64::NAN,
                )
            };
            let msg = format!(
                "t = {t:.3}/{t_end} s, {rate:.0} steps/s, ETA {}",
                fmt_duration(eta)
            );
            if let Some(b) = &bar {
                b.set_position((frac * 1000.0) as u64);
                b.set_message(msg);
            } else if (frac * 10.0) as u32 > g.0 {
                g.0 = (frac * 10.0) as u32;
                p2.log(&format!(
                    "[{name}] {msg} ({:.0} %, step {steps})",
                    frac * 100.0
                ));
            }
        }))
    }

    /// Run the case `i` of the campaign (queue slot `slot`) and record how it ended.
    fn run_case(&self, slot: usize, i: usize, mode: Mode) {
        let (k, tpc, progress) = (&self.c.cases[i], self.threads_per_case, &self.progress);
        let dir = self.out.join(&k.name);
        self.update(&k.name, &|e| {
            e.status = CaseStatus::Running;
            e.threads = Some(tpc);
            e.attempts += 1;
            e.started_unix = Some(now_unix());
        });
        progress.started();
        let bar = progress.case_bar(&k.name);
        progress.log(&format!(
            "[{}] start: {} fluid particles, {} threads{}",
            k.name,
            self.todo[slot].2.fluid,
            tpc,
            if mode == Mode::Fresh {
                ", config changed: starting over"
            } else {
                ""
            }
        ));
        let hook = self.hook(slot, k, bar.clone());
        let result = run_one(k, &dir, mode, tpc, hook, &|l: &str| progress.log(l));
        if let Some(b) = bar {
            b.finish_and_clear();
            if let Some(mp) = &progress.mp {
                mp.remove(&b);
            }
        }
        match result {
            Ok(s) => {
                self.update(&k.name, &|e| {
                    e.status = CaseStatus::Done;
                    e.diagnosis = None;
                    e.fluid_particles = s.fluid_particles;
                    e.boundary_particles = s.boundary_particles;
                    e.steps = Some(s.steps);
                    e.wall_s = Some(s.wall_s);
                    e.particle_steps_per_s = Some(s.particle_steps_per_s);
                    let per_step = |n: u64| n as f64 / s.steps.max(1) as f64;
                    e.mean_dt = Some(s.t_end / s.steps.max(1) as f64);
                    e.cg_iterations_per_step = Some(per_step(s.cg_iterations));
                    e.ppe_iterations_per_step = Some(per_step(s.ppe_iterations));
                    e.final_front_x = Some(s.final_front_x);
                    e.finished_unix = Some(now_unix());
                });
                let overall = progress.finished(slot, true);
                progress.log(&format!(
                    "[{}] done: {} steps in {:.1} s ({:.3e} particle-steps/s), front {:.4} m; campaign {overall}",
                    k.name, s.steps, s.wall_s, s.particle_steps_per_s, s.final_front_x
                ));
                lock(&self.ran).push(k.name.clone());
            }
            Err(Stop::Interrupted(m)) => {
                self.update(&k.name, &|e| {
                    e.status = CaseStatus::Pending;
                    e.diagnosis = Some(format!("interrupted (resumes from its checkpoint): {m}"));
                });
                progress.finished(slot, false);
                progress.log(&format!("[{}] interrupted: {m}", k.name));
                lock(&self.interrupted).push(k.name.clone());
            }
            Err(Stop::Failed(d)) => {
                self.update(&k.name, &|e| {
                    e.status = CaseStatus::Failed;
                    e.diagnosis = Some(d.clone());
                    e.finished_unix = Some(now_unix());
                });
                let overall = progress.finished(slot, false);
                progress.log(&format!("[{}] FAILED: {d}; campaign {overall}", k.name));
                lock(&self.failed).push((k.name.clone(), d));
            }
        }
    }
}

/// Run a campaign into `opts.out`. Errors are about the folder or its manifest (nothing run, or
/// the manifest not written); failed cases are reported in the outcome.
pub fn run_campaign(
    c: &Campaign,
    opts: &CampaignOptions,
) -> Result<CampaignOutcome, CampaignError> {
    let t0 = Instant::now();
    let out = &opts.out;
    std::fs::create_dir_all(out).map_err(|e| CampaignError::create_dir(out, e))?;
    let (mpath, mut manifest) = Manifest::open_for(out, &c.name, &c.file)?;
    manifest.campaign_file = c.file.clone();
    manifest.wcmps_version = env!("CARGO_PKG_VERSION").into();
    manifest.wcmps_build = crate::build::BUILD.into();
    manifest.machine = Machine::this();
    let (skipped, mut todo) = plan(c, out, &mut manifest);
    let fluid: Vec<usize> = todo.iter().map(|t| t.2.fluid).collect();
    let split = choose_split(machine_cores(), &fluid, opts.jobs, opts.threads_per_case);
    if !todo.is_empty() {
        manifest.jobs = split.jobs;
        manifest.threads_per_case = split.threads_per_case;
    }
    manifest
        .save(&mpath)
        .map_err(|e| CampaignError::write(&mpath, e))?;

    // Longest first, so that the last case to finish is a short one.
    todo.sort_by(|a, b| b.2.work.total_cmp(&a.2.work));
    let weights: Vec<f64> = todo.iter().map(|t| t.2.work).collect();
    let progress = Arc::new(Progress::new(opts.quiet, todo.len(), weights));
    progress.log(&format!(
        "[campaign] `{}`: {} cases, {} done already, {} to run; {} jobs x {} threads per case ({}); into {}",
        c.name,
        c.cases.len(),
        skipped.len(),
        todo.len(),
        split.jobs,
        split.threads_per_case,
        split.why,
        out.display()
    ));
    for s in &skipped {
        progress.log(&format!(
            "[campaign] {s}: done (config hash matches), skipped"
        ));
    }

    // SIGTERM/SIGINT: each running case writes its checkpoint and stops; no new case starts.
    let signal = if todo.is_empty() {
        None
    } else {
        Some(crate::io::signals::install())
    };
    let signalled = || {
        signal
            .as_ref()
            .is_some_and(|f| crate::io::signals::requested(f))
    };
    let queue: Mutex<VecDeque<(usize, usize, Mode)>> = Mutex::new(
        todo.iter()
            .enumerate()
            .map(|(slot, t)| (slot, t.0, t.1))
            .collect(),
    );
    let shared = Shared {
        c,
        out,
        todo: &todo,
        threads_per_case: split.threads_per_case,
        progress,
        mpath,
        manifest: Mutex::new(manifest),
        save_err: Mutex::new(None),
        ran: Mutex::new(Vec::new()),
        failed: Mutex::new(Vec::new()),
        interrupted: Mutex::new(Vec::new()),
    };
    std::thread::scope(|scope| {
        for _ in 0..split.jobs.min(todo.len()) {
            scope.spawn(|| {
                while !signalled() {
                    let Some((slot, i, mode)) = lock(&queue).pop_front() else {
                        break;
                    };
                    shared.run_case(slot, i, mode);
                }
            });
        }
    });
    if let Some(b) = &shared.progress.overall {
        b.finish_and_clear();
    }
    if let Some(e) = shared.save_err.into_inner().unwrap_or(None) {
        return Err(e);
    }
    Ok(CampaignOutcome {
        ran: shared.ran.into_inner().unwrap_or_default(),
        skipped,
        failed: shared.failed.into_inner().unwrap_or_default(),
        interrupted: shared.interrupted.into_inner().unwrap_or_default(),
        stopped_by_signal: signalled(),
        split,
        wall_s: t0.elapsed().as_secs_f64(),
        manifest: shared
            .manifest
            .into_inner()
            .unwrap_or_else(|e| e.into_inner()),
    })
}

/// The closing table: one line per case of the campaign, from the manifest.
pub fn summary_table(c: &Campaign, m: &Manifest) -> String {
    let w = c.name_width();
    let mut s = format!(
        "{:<w$}  {:<7}  {:>6}  {:>9}  {:>9}  {:>15}  {:>9}\n",
        "case", "status", "fluid", "steps", "wall s", "p-steps/s", "front m"
    );
    for k in &c.cases {
        let Some(e) = m.get(&k.name) else { continue };
        let opt =
            |v: Option<f64>, p: usize| v.map(|x| format!("{x:.p$}")).unwrap_or_else(|| "-".into());
        s.push_str(&format!(
            "{:<w$}  {:<7}  {:>6}  {:>9}  {:>9}  {:>15}  {:>9}{}\n",
            e.name,
            e.status.name(),
            e.fluid_particles,
            e.steps.map(|v| v.to_string()).unwrap_or_else(|| "-".into()),
            opt(e.wall_s, 1),
            e.particle_steps_per_s
                .map(|v| format!("{v:.3e}"))
                .unwrap_or_else(|| "-".into()),
            opt(e.final_front_x, 4),
            e.diagnosis
                .as_ref()
                .map(|d| format!("  ({d})"))
                .unwrap_or_default()
        ));
    }
    s
}
