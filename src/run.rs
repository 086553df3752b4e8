//! Running one case: build the scene, step to `run.t_end`, write `series.csv` and the depth
//! profiles, show progress. Sits at the edge: the solver itself knows nothing of files.

use crate::analysis::{depth_profile, Diagnostics};
use crate::config::{config_hash, LoadedCase};
use crate::io::checkpoint::{self, Checkpoint};
use crate::io::hdf5::CaseH5;
use crate::io::series::{self, Value};
use crate::io::signals;
use crate::io::vtk::{self, Pvd};
use crate::mps::{BlowUp, Simulation};
use crate::scene;
use crate::state::{DtLimit, Kind};
use indicatif::{ProgressBar, ProgressStyle};
use std::collections::BTreeMap;
use std::fs;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The columns of `series.csv`, with their units.
pub const SERIES_COLUMNS: [(&str, &str); 16] = [
    ("t", "s"),
    ("dt", "s"),
    ("dt_limit", "acoustic|viscous|force|cap"),
    ("front_x", "m"),
    ("max_speed", "m/s"),
    ("kinetic_energy", "J/m"),
    ("fluid_volume", "m^2"),
    ("n_surface", "1"),
    ("steps", "1"),
    ("max_pressure", "Pa"),
    ("rebuilds", "1"),
    ("wall_s", "s"),
    ("fluid_particles", "1"),
    ("cg_iterations", "1 (implicit viscosity, cumulative)"),
    (
        "density_error_mean",
        "1 (mean max(n/n0 - 1, 0) of interior fluid)",
    ),
    (
        "density_error_max",
        "1 (largest n/n0 - 1 of interior fluid)",
    ),
];

/// Errors of a run.
#[derive(Debug)]
pub enum RunError {
    /// The output folder cannot be used; nothing was written.
    Output(String),
    /// The solver stopped on a blow-up.
    BlowUp(BlowUp),
    /// Writing failed part-way.
    Io(String),
    /// Stopped by SIGTERM or SIGINT after writing a checkpoint; running again resumes.
    Interrupted(String),
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::Output(m) | RunError::Io(m) | RunError::Interrupted(m) => write!(f, "{m}"),
            RunError::BlowUp(b) => write!(f, "{b}"),
        }
    }
}

impl std::error::Error for RunError {}

/// What a finished run reports.
#[derive(Debug, Clone)]
pub struct RunSummary {
    pub steps: u64,
    pub wall_s: f64,
    pub fluid_particles: usize,
    pub boundary_particles: usize,
    /// Fluid particle updates per wall-clock second.
    pub particle_steps_per_s: f64,
    /// Steps each time-step limit was active.
    pub dt_limits: BTreeMap<&'static str, u64>,
    pub final_front_x: f64,
    pub t_end: f64,
}

/// Options of `wcmps run`.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Rayon threads (None: the case's `run.threads`, else all cores).
    pub threads: Option<usize>,
    /// Move existing results aside and start over.
    pub fresh: bool,
    /// No progress output.
    pub quiet: bool,
    /// Time the step's phases and the outputs; print the timing tree at the end (stderr).
    pub profile: bool,
    /// Called after each row of `series.csv` with (simulated time s, steps so far); the
    /// campaign runner's progress lines use it.
    pub progress: Option<ProgressHook>,
}

/// A progress callback: (simulated time s, steps so far).
#[derive(Clone)]
pub struct ProgressHook(pub std::sync::Arc<dyn Fn(f64, u64) + Send + Sync>);

impl std::fmt::Debug for ProgressHook {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("ProgressHook")
    }
}

/// Build the simulation of a case at t = 0.
pub fn build_simulation(case: &LoadedCase) -> Simulation {
    let sc = scene::build(&case.config);
    let params = crate::resolve::params(&case.config, &sc);
    let state = sc.particles.into_state(sc.pressure, params.n0_pnd);
    Simulation::new(params, state)
}

/// Wall seconds spent on each kind of output.
#[derive(Debug, Default, Clone)]
struct OutputTimes([f64; 4]);

impl OutputTimes {
    const NAMES: [&'static str; 4] = [
        "series (series.csv + case.h5)",
        "depth profiles",
        "VTK snapshots",
        "checkpoints",
    ];

    fn lap(&mut self, k: usize, since: Instant) {
        self.0[k] += since.elapsed().as_secs_f64();
    }

    fn total(&self) -> f64 {
        self.0.iter().sum()
    }
}

/// The `--profile` timing tree: the step's phases (from `Simulation::timings`), the outputs, and
/// the rest of the session's wall time.
fn timing_tree(sim: &Simulation, out: &OutputTimes, wall: f64, steps: u64, fluid: usize) -> String {
    let phases = sim.timings.phases();
    let step_s: f64 = phases.iter().map(|p| p.1).sum();
    let w = wall.max(1e-12);
    let line = |name: &str, secs: f64, indent: usize, extra: String| {
        format!(
            "{:indent$}{name:<width$} {secs:>9.3} s {:>6.1} %{extra}\n",
            "",
            100.0 * secs / w,
            indent = indent,
            width = 34 - indent
        )
    };
    let per = |secs: f64| {
        format!(
            "  {:.3} us/step, {:.1} ns/particle-step",
            1e6 * secs / steps.max(1) as f64,
            1e9 * secs / (steps.max(1) as f64 * fluid.max(1) as f64)
        )
    };
    let mut t = format!(
        "timing (--profile): {wall:.3} s wall, {steps} steps, {fluid} fluid particles, {} threads\n",
        rayon::current_num_threads()
    );
    t += &line("time steps", step_s, 2, per(step_s));
    for (name, secs) in phases {
        let extra = if name == "viscous prediction" && sim.params.implicit {
            format!(
                "  implicit: {:.2} CG iterations per step",
                sim.counters.cg_iterations as f64 / sim.state.step.max(1) as f64
            )
        } else {
            per(secs)
        };
        t += &line(name, secs, 4, extra);
    }
    t += &line("output", out.total(), 2, String::new());
    for (name, secs) in OutputTimes::NAMES.iter().zip(out.0) {
        t += &line(name, secs, 4, String::new());
    }
    t += &line(
        "rest (progress, loop)",
        (wall - step_s - out.total()).max(0.0),
        2,
        String::new(),
    );
    t
}

/// Human-readable resolved numerics, printed by `wcmps check` and at the start of a run.
pub fn describe(sim: &Simulation) -> String {
    let p = &sim.params;
    let s = &sim.state;
    let l0 = p.l0;
    let count = |k: Kind| s.count(k);
    let gate = count(Kind::GateWall) + count(Kind::GateGhost);
    let active = sim.nb.active.iter().filter(|&&a| a).count() - count(Kind::Fluid);
    let mut out = String::new();
    let mut line = |t: String| {
        out.push_str(&t);
        out.push('\n');
    };
    line(format!("spacing l0            {l0} m"));
    for a in &p.adjusted {
        line(format!("note                  {a}"));
    }
    line(format!(
        "radii re (pnd/grad/lap) {:.3} / {:.3} / {:.3} l0; skin {:.2} l0",
        p.re_pnd / l0,
        p.re_grad / l0,
        p.re_lap / l0,
        p.skin / l0
    ));
    line(format!(
        "n0 (pnd/grad/lap)     {:.5} / {:.5} / {:.5}",
        p.n0_pnd, p.n0_grad, p.n0_lap
    ));
    line(format!(
        "lambda                {:.5} l0^2",
        p.lambda / (l0 * l0)
    ));
    line(format!(
        "c0                    {:.3} m/s ({})",
        p.c0,
        if p.c0_auto {
            "chosen from the scene: 10 x max(sqrt(g H_max), speed scale)"
        } else {
            "given"
        }
    ));
    line(format!("nu                    {:.6e} m^2/s", p.nu));
    line(format!(
        "dt acoustic (at rest) {:.4e} s",
        p.dt_acoustic(0.0)
    ));
    line(format!("dt viscous            {:.4e} s", p.dt_viscous));
    line(format!(
        "viscosity             {}",
        if p.nu == 0.0 {
            "none"
        } else if p.implicit {
            "implicit (conjugate gradients; no viscous dt limit)"
        } else {
            "explicit"
        }
    ));
    let g = (p.gravity[0].powi(2) + p.gravity[1].powi(2)).sqrt();
    if g > 0.0 {
        line(format!(
            "dt force (at rest)    {:.4e} s",
            p.force_coef * (l0 / g).sqrt()
        ));
    }
    line(format!(
        "particles             {} fluid, {} wall, {} ghost, {} gate ({} boundary in reach of fluid)",
        count(Kind::Fluid),
        count(Kind::Wall),
        count(Kind::Ghost),
        gate,
        active
    ));
    line(format!(
        "fluid area            {:.6} m^2 per unit width",
        p.fluid_area
    ));
    out
}

fn prepare_dir(dir: &Path, fresh: bool) -> Result<(), RunError> {
    // A case's results, or a campaign's folder.
    let held = ["series.csv", "campaign.json"]
        .into_iter()
        .find(|f| dir.join(f).exists());
    if let Some(held) = held {
        if !fresh {
            return Err(RunError::Output(format!(
                "--out {} already holds results ({held}); use another --out folder, or pass --fresh to move them aside and start over",
                dir.display()
            )));
        }
        let mut k = 1;
        let aside = loop {
            let c = dir.join(format!("previous-{k}"));
            if !c.exists() {
                break c;
            }
            k += 1;
        };
        fs::create_dir_all(&aside)
            .map_err(|e| RunError::Output(format!("{}: {e}", aside.display())))?;
        for entry in fs::read_dir(dir).map_err(|e| RunError::Output(e.to_string()))? {
            let entry = entry.map_err(|e| RunError::Output(e.to_string()))?;
            let name = entry.file_name();
            if name.to_string_lossy().starts_with("previous-") {
                continue;
            }
            fs::rename(entry.path(), aside.join(&name)).map_err(|e| {
                RunError::Output(format!("cannot move {}: {e}", entry.path().display()))
            })?;
        }
        eprintln!("moved the previous results to {}", aside.display());
    }
    if dir.exists() && !dir.is_dir() {
        return Err(RunError::Output(format!(
            "--out {}: is a file, not a folder; give a folder to write the results in",
            dir.display()
        )));
    }
    let existed = dir.exists();
    let had_profiles = dir.join("profiles").exists();
    fs::create_dir_all(dir.join("profiles")).map_err(|e| {
        RunError::Output(format!(
            "--out {}: cannot create the output folder: {e}",
            dir.display()
        ))
    })?;
    let probe = dir.join(".write-test");
    fs::write(&probe, b"").map_err(|e| {
        // Leave nothing behind: remove what was just created.
        if !had_profiles {
            let _ = fs::remove_dir(dir.join("profiles"));
        }
        if !existed {
            let _ = fs::remove_dir(dir);
        }
        RunError::Output(format!(
            "--out {}: the output folder is not writable: {e}",
            dir.display()
        ))
    })?;
    let _ = fs::remove_file(probe);
    Ok(())
}

/// Write `text` to `path` atomically: temporary file, flush, rename.
pub fn write_atomic(path: &Path, text: &[u8]) -> std::io::Result<()> {
    let tmp = path.with_extension("tmp");
    {
        let mut f = fs::File::create(&tmp)?;
        f.write_all(text)?;
        f.sync_all()?;
    }
    fs::rename(tmp, path)
}

fn series_row(sim: &Simulation, wall_s: f64) -> Vec<Value> {
    let d = Diagnostics::of(&sim.state, &sim.params);
    let s = &sim.state;
    vec![
        Value::F(s.t),
        Value::F(s.dt),
        Value::S(s.dt_limit.name()),
        Value::F(d.front_x),
        Value::F(d.max_speed),
        Value::F(d.kinetic_energy),
        Value::F(d.fluid_volume),
        Value::I(d.n_surface as u64),
        Value::I(s.step),
        Value::F(d.max_pressure),
        Value::I(sim.nb.rebuilds),
        Value::Wall(wall_s),
        Value::I(s.count(Kind::Fluid) as u64),
        Value::I(sim.counters.cg_iterations),
        Value::F(d.density_error_mean),
        Value::F(d.density_error_max),
    ]
}

/// Column index of `steps` in `SERIES_COLUMNS` (rows are cut back to a checkpoint by it).
fn steps_col() -> usize {
    SERIES_COLUMNS
        .iter()
        .position(|c| c.0 == "steps")
        .expect("a steps column")
}

fn profile_of(sim: &Simulation, bin: f64) -> (Vec<f64>, Vec<f64>) {
    let p = &sim.params;
    let x_max = if p.bounds[1].is_finite() {
        p.bounds[1]
    } else {
        1.0
    };
    depth_profile(&sim.state, p.l0, bin * p.l0, x_max)
}

fn write_profile(
    sim: &Simulation,
    dir: &Path,
    t: f64,
    bin: f64,
    h5: &mut CaseH5,
) -> Result<(), RunError> {
    let (xc, h) = profile_of(sim, bin);
    let mut text = format!("# depth profile at t = {t} s; x along the bed from the back wall (m), h bed-normal depth (m)\nx,h\n");
    for (x, h) in xc.iter().zip(&h) {
        text.push_str(&format!("{x:.6},{h:.6e}\n"));
    }
    let path = dir.join("profiles").join(format!("h_t{t:09.4}.csv"));
    write_atomic(&path, text.as_bytes())
        .map_err(|e| RunError::Io(format!("{}: {e}", path.display())))?;
    h5.append_profile(t, sim.state.step, &h)
        .map_err(RunError::Io)
}

/// Smallest k ≥ 1 with t < min(k·every, t_end) − eps: the index of the next event of a schedule
/// k·every (capped at t_end) once every event up to t has been handled. A resumed run derives
/// its schedule from the checkpoint's t with this, exactly as the loop advanced it.
fn next_index(t: f64, every: f64, t_end: f64, eps: f64) -> u64 {
    let at = |k: u64| (k as f64 * every).min(t_end);
    let mut k = ((t / every).floor().max(1.0)) as u64;
    while k > 1 && t < at(k - 1) - eps {
        k -= 1;
    }
    while t >= at(k) - eps && (k as f64 * every) < t_end {
        k += 1;
    }
    k
}

/// Run a case into `dir`: resume from the newest valid checkpoint of the same case, or start
/// (see `RunOptions::fresh`).
pub fn run_case(case: &LoadedCase, dir: &Path, opts: &RunOptions) -> Result<RunSummary, RunError> {
    let resume = if opts.fresh {
        None
    } else {
        checkpoint::find_resume(dir, &config_hash(&case.config)).map_err(RunError::Output)?
    };
    if resume.is_none() {
        prepare_dir(dir, opts.fresh)?;
    }
    let threads = opts.threads.or(case.config.run.threads).unwrap_or(0);
    let pool = crate::mps::float_mode::pool(threads)
        .map_err(|e| RunError::Output(format!("cannot start threads: {e}")))?;
    pool.install(|| run_in(case, dir, opts, resume))
}

/// Open the HDF5 file of a resumed run, cut back to the checkpoint; recreated (with a warning)
/// when it cannot be opened.
fn reopen_h5(
    path: &Path,
    step: u64,
    create: impl Fn() -> Result<CaseH5, String>,
) -> Result<CaseH5, RunError> {
    match CaseH5::open(path, &SERIES_COLUMNS)
        .and_then(|mut h| h.truncate(steps_col(), step).map(|_| h))
    {
        Ok(h) => Ok(h),
        Err(e) => {
            eprintln!(
                "warning: cannot reopen {} ({e}); writing a new one from the checkpoint on",
                path.display()
            );
            create().map_err(RunError::Io)
        }
    }
}

fn run_in(
    case: &LoadedCase,
    dir: &Path,
    opts: &RunOptions,
    resume: Option<(PathBuf, Checkpoint)>,
) -> Result<RunSummary, RunError> {
    let c = &case.config;
    let hash = config_hash(c);
    let o = &c.output;
    let stop_flag = signals::install();
    let ioe = |e: std::io::Error| RunError::Io(e.to_string());
    let resumed = resume.is_some();
    let (mut sim, wall0, mut limit_steps) = match resume {
        None => (build_simulation(case), 0.0, [0u64; DtLimit::COUNT]),
        Some((path, ck)) => {
            eprintln!(
                "resuming from {} (t = {} s, step {})",
                path.display(),
                ck.state.t,
                ck.state.step
            );
            let sc = scene::build(c);
            let params = crate::resolve::params(c, &sc);
            let mut sim = Simulation::new(params, ck.state);
            sim.nb.rebuilds = ck.rebuilds;
            sim.counters.cg_iterations = ck.cg_iterations;
            (sim, ck.wall_s, ck.limit_steps)
        }
    };
    let name = c.name.clone().unwrap_or_default();
    if !opts.quiet {
        eprintln!(
            "wcmps {} case `{name}` (config hash {hash})",
            env!("CARGO_PKG_VERSION"),
        );
        eprint!("{}", describe(&sim));
    }
    for sub in ["profiles", "snapshots"] {
        fs::create_dir_all(dir.join(sub)).map_err(ioe)?;
    }
    let resolved = serde_json::to_string_pretty(c).unwrap_or_default();
    if !resumed {
        write_atomic(&dir.join("case.yaml"), case.text.as_bytes()).map_err(ioe)?;
        write_atomic(&dir.join("resolved.json"), resolved.as_bytes()).map_err(ioe)?;
    }

    let t_end = c.run.t_end;
    let interval = o.interval;
    let eps = 1e-12 * t_end.max(1.0);
    let mut profiles: Vec<f64> = o.profile_times.clone();
    profiles.sort_by(f64::total_cmp);
    profiles.dedup();

    // series.csv and case.h5: new, or cut back to the checkpoint.
    let series_path: PathBuf = dir.join("series.csv");
    let io = |e: std::io::Error| RunError::Io(format!("{}: {e}", series_path.display()));
    let h5_path = dir.join("case.h5");
    let (profile_x, _) = profile_of(&sim, o.profile_bin);
    let new_h5 = || {
        CaseH5::create(
            &h5_path,
            &case.text,
            &case.path,
            &resolved,
            &hash,
            &sim,
            &SERIES_COLUMNS,
            &profile_x,
        )
    };
    let mut pvd = Pvd::default();
    let (mut series, mut h5) = if resumed {
        let step = sim.state.step;
        series::truncate_csv(&series_path, steps_col(), SERIES_COLUMNS.len(), step).map_err(io)?;
        let f = fs::OpenOptions::new()
            .append(true)
            .create(true)
            .open(&series_path)
            .map_err(io)?;
        let h5 = reopen_h5(&h5_path, step, new_h5)?;
        pvd = Pvd::read(dir);
        pvd.entries.retain(|e| e.1 <= step);
        if o.snapshot_every.is_some() {
            pvd.write(dir).map_err(RunError::Io)?;
        }
        (f, h5)
    } else {
        let mut f = fs::File::create(&series_path).map_err(io)?;
        let header: Vec<&str> = SERIES_COLUMNS.iter().map(|c| c.0).collect();
        writeln!(f, "{}", header.join(",")).map_err(io)?;
        (f, new_h5().map_err(RunError::Io)?)
    };

    // The output schedule, derived from t (0 on a fresh run).
    let t0 = sim.state.t;
    // (On a fresh run the profiles at t = 0 are still to be written, below.)
    let mut next_profile = if resumed {
        profiles.iter().filter(|&&p| t0 >= p - eps).count()
    } else {
        0
    };
    let mut k_out = next_index(t0, interval, t_end, eps);
    let mut k_snap = o.snapshot_every.map(|e| next_index(t0, e, t_end, eps));
    let mut k_ckpt = o
        .checkpoint_every
        .map(|e| next_index(t0, e, f64::INFINITY, eps));
    let wall_ckpt = o
        .checkpoint_every_wall_min
        .or(if o.checkpoint_every.is_none() {
            Some(30.0)
        } else {
            None
        })
        .map(|m| std::time::Duration::from_secs_f64(m * 60.0));

    let start = Instant::now();
    let wall = |start: &Instant| wall0 + start.elapsed().as_secs_f64();
    // Wall seconds spent writing each kind of output: series (csv + h5), profiles, snapshots,
    // checkpoints.
    let mut out = OutputTimes::default();
    sim.profile = opts.profile;
    let n0 = sim.params.n0_pnd;
    let snapshot = |sim: &Simulation, pvd: &mut Pvd| -> Result<(), RunError> {
        let s = &sim.state;
        vtk::write_snapshot(&dir.join(Pvd::file_of(s.step)), s, n0, o.snapshot_walls)
            .map_err(RunError::Io)?;
        pvd.entries.push((s.t, s.step));
        pvd.write(dir).map_err(RunError::Io)
    };
    let write_ckpt = |sim: &Simulation,
                      limit_steps: [u64; DtLimit::COUNT],
                      wall_s: f64|
     -> Result<PathBuf, RunError> {
        Checkpoint {
            config_hash: hash.clone(),
            state: sim.state.clone(),
            rebuilds: sim.nb.rebuilds,
            wall_s,
            limit_steps,
            cg_iterations: sim.counters.cg_iterations,
        }
        .write(dir)
        .map_err(RunError::Io)
    };
    if !resumed {
        let t_io = Instant::now();
        while next_profile < profiles.len() && profiles[next_profile] <= eps {
            write_profile(&sim, dir, 0.0, o.profile_bin, &mut h5)?;
            next_profile += 1;
        }
        out.lap(1, t_io);
        let t_io = Instant::now();
        let row = series_row(&sim, 0.0);
        writeln!(series, "{}", series::csv_line(&row)).map_err(io)?;
        h5.append_row(&row).map_err(RunError::Io)?;
        out.lap(0, t_io);
        let t_io = Instant::now();
        if k_snap.is_some() {
            snapshot(&sim, &mut pvd)?;
        }
        out.lap(2, t_io);
    }
    let mut last_ckpt = Instant::now();
    let mut ckpt_step = if resumed { Some(sim.state.step) } else { None };

    let bar = if !opts.quiet && std::io::stderr().is_terminal() {
        let b = ProgressBar::new(1000);
        b.set_style(
            ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {bar:40} {msg} (ETA {eta})",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        Some(b)
    } else {
        None
    };
    let mut last_log = 0u32;
    let fluid = sim.state.count(Kind::Fluid);
    let steps0 = sim.state.step;
    while sim.state.t < t_end - eps {
        let t_out = (k_out as f64 * interval).min(t_end);
        let t_prof = profiles.get(next_profile).copied().unwrap_or(f64::INFINITY);
        let t_snap = match (k_snap, o.snapshot_every) {
            (Some(k), Some(e)) => (k as f64 * e).min(t_end),
            _ => f64::INFINITY,
        };
        let stop = t_out.min(t_prof).min(t_snap).min(t_end);
        sim.step(stop).map_err(|b| {
            let _ = series.flush();
            RunError::BlowUp(b)
        })?;
        limit_steps[sim.state.dt_limit.code() as usize] += 1;
        let t = sim.state.t;
        let t_io = Instant::now();
        if t >= t_prof - eps {
            write_profile(&sim, dir, t_prof, o.profile_bin, &mut h5)?;
            next_profile += 1;
            out.lap(1, t_io);
        }
        let t_io = Instant::now();
        if t >= t_out - eps {
            let row = series_row(&sim, wall(&start));
            writeln!(series, "{}", series::csv_line(&row)).map_err(io)?;
            series.flush().map_err(io)?;
            h5.append_row(&row).map_err(RunError::Io)?;
            if let Some(p) = &opts.progress {
                (p.0)(sim.state.t, sim.state.step);
            }
            k_out += 1;
            let frac = (t / t_end).min(1.0);
            let rate = (sim.state.step - steps0) as f64 / start.elapsed().as_secs_f64().max(1e-9);
            if let Some(b) = &bar {
                b.set_position((frac * 1000.0) as u64);
                b.set_message(format!("t = {t:.3}/{t_end} s, {rate:.0} steps/s"));
            } else if !opts.quiet && (frac * 10.0) as u32 > last_log {
                last_log = (frac * 10.0) as u32;
                eprintln!(
                    "[{name}] t = {t:.3}/{t_end} s ({:.0} %), step {}, dt {:.3e} s ({}), {rate:.0} steps/s",
                    frac * 100.0,
                    sim.state.step,
                    sim.state.dt,
                    sim.state.dt_limit.name()
                );
            }
            out.lap(0, t_io);
        }
        let t_io = Instant::now();
        if t >= t_snap - eps {
            snapshot(&sim, &mut pvd)?;
            k_snap = o.snapshot_every.map(|e| next_index(t, e, t_end, eps));
            out.lap(2, t_io);
        }
        let due_sim = match (k_ckpt, o.checkpoint_every) {
            (Some(k), Some(e)) => t >= k as f64 * e - eps,
            _ => false,
        };
        let due_wall = wall_ckpt.is_some_and(|d| last_ckpt.elapsed() >= d);
        let interrupted = signals::requested(&stop_flag);
        if due_sim || due_wall || interrupted {
            let t_io = Instant::now();
            let p = write_ckpt(&sim, limit_steps, wall(&start))?;
            out.lap(3, t_io);
            ckpt_step = Some(sim.state.step);
            last_ckpt = Instant::now();
            k_ckpt = o
                .checkpoint_every
                .map(|e| next_index(t, e, f64::INFINITY, eps));
            if interrupted {
                let _ = series.sync_all();
                if let Some(b) = &bar {
                    b.finish_and_clear();
                }
                return Err(RunError::Interrupted(format!(
                    "stopped by a signal at t = {t} s (step {}); checkpoint {}; run the same command again to resume",
                    sim.state.step,
                    p.display()
                )));
            }
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    series.sync_all().map_err(io)?;
    if ckpt_step != Some(sim.state.step) {
        let t_io = Instant::now();
        write_ckpt(&sim, limit_steps, wall(&start))?;
        out.lap(3, t_io);
    }
    let run_wall = start.elapsed().as_secs_f64();
    let out_s = out.total();
    let wall_s = wall0 + run_wall;
    let d = Diagnostics::of(&sim.state, &sim.params);
    let dt_limits: BTreeMap<&'static str, u64> = limit_steps
        .iter()
        .enumerate()
        .filter(|(_, &n)| n > 0)
        .filter_map(|(k, &n)| DtLimit::from_code(k as u8).map(|l| (l.name(), n)))
        .collect();
    let summary = RunSummary {
        steps: sim.state.step,
        wall_s,
        fluid_particles: fluid,
        boundary_particles: sim.state.len() - fluid,
        particle_steps_per_s: (fluid as f64 * sim.state.step as f64) / wall_s.max(1e-9),
        dt_limits,
        final_front_x: d.front_x,
        t_end,
    };
    if !opts.quiet {
        eprintln!(
            "done: {} steps in {:.2} s ({:.3e} particle-steps/s); time-step limits: {}; front {:.4} m; \
             output took {:.3} s ({:.1} % of this session's {:.2} s)",
            summary.steps,
            wall_s,
            summary.particle_steps_per_s,
            summary
                .dt_limits
                .iter()
                .map(|(k, v)| format!("{k} {v}"))
                .collect::<Vec<_>>()
                .join(", "),
            summary.final_front_x,
            out_s,
            100.0 * out_s / run_wall.max(1e-9),
            run_wall
        );
        if sim.params.implicit {
            let steps = (sim.state.step - steps0).max(1);
            eprintln!(
                "implicit viscosity: {:.2} conjugate-gradient iterations per step (last solve: {}, \
                 relative residual {:.1e})",
                sim.counters.cg_iterations as f64 / steps as f64,
                sim.counters.last_cg.iterations,
                sim.counters.last_cg.relative_residual
            );
        }
    }
    if opts.profile {
        eprint!(
            "{}",
            timing_tree(&sim, &out, run_wall, sim.state.step - steps0, fluid)
        );
    }
    // WCMPS_DUMP=1: also write the final particles as CSV (for quick checks and the post tests).
    if std::env::var_os("WCMPS_DUMP").is_some() {
        let st = &sim.state;
        let mut t = String::from("id,kind,x,y,u,v,p,n,surface\n");
        for i in 0..st.len() {
            t.push_str(&format!(
                "{},{},{},{},{},{},{},{},{}\n",
                st.id[i],
                st.kind[i].code(),
                st.x[i],
                st.y[i],
                st.u[i],
                st.v[i],
                st.p[i],
                st.n[i],
                st.surface[i] as u8
            ));
        }
        write_atomic(&dir.join("particles.csv"), t.as_bytes())
            .map_err(|e| RunError::Io(e.to_string()))?;
    }
    Ok(summary)
}
