//! Running one case: build the scene, step to `run.t_end`, write `series.csv` and the depth
//! profiles, show progress. Sits at the edge: the solver itself knows nothing of files.

use crate::analysis::{depth_profile, Diagnostics};
use crate::config::{config_hash, LoadedCase};
use crate::mps::{BlowUp, Params, Simulation};
use crate::scene;
use crate::state::Kind;
use indicatif::{ProgressBar, ProgressStyle};
use std::collections::BTreeMap;
use std::fs;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The columns of `series.csv`, with their units.
pub const SERIES_COLUMNS: [(&str, &str); 13] = [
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
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::Output(m) | RunError::Io(m) => write!(f, "{m}"),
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
}

/// Build the simulation of a case at t = 0.
pub fn build_simulation(case: &LoadedCase) -> Simulation {
    let sc = scene::build(&case.config);
    let params = Params::new(&case.config, &sc);
    let state = sc.particles.into_state(sc.pressure, params.n0_pnd);
    Simulation::new(params, state)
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
    line(format!("lambda                {:.5} l0^2", p.lambda / (l0 * l0)));
    line(format!(
        "c0                    {:.3} m/s ({})",
        p.c0,
        if p.c0_auto { "chosen from the scene: 10 x sqrt(2 g H_max) or 10 x peak speed" } else { "given" }
    ));
    line(format!("nu                    {:.6e} m^2/s", p.nu));
    line(format!("dt acoustic (at rest) {:.4e} s", p.dt_acoustic(0.0)));
    line(format!("dt viscous            {:.4e} s", p.dt_viscous));
    let g = (p.gravity[0].powi(2) + p.gravity[1].powi(2)).sqrt();
    if g > 0.0 {
        line(format!("dt force (at rest)    {:.4e} s", p.force_coef * (l0 / g).sqrt()));
    }
    line(format!(
        "particles             {} fluid, {} wall, {} ghost, {} gate ({} boundary in reach of fluid)",
        count(Kind::Fluid),
        count(Kind::Wall),
        count(Kind::Ghost),
        gate,
        active
    ));
    line(format!("fluid area            {:.6} m^2 per unit width", p.fluid_area));
    out
}

fn prepare_dir(dir: &Path, fresh: bool) -> Result<(), RunError> {
    let series = dir.join("series.csv");
    if series.exists() {
        if !fresh {
            return Err(RunError::Output(format!(
                "{} already holds results (series.csv); pass --fresh to move them aside and start over",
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
        fs::create_dir_all(&aside).map_err(|e| RunError::Output(format!("{}: {e}", aside.display())))?;
        for entry in fs::read_dir(dir).map_err(|e| RunError::Output(e.to_string()))? {
            let entry = entry.map_err(|e| RunError::Output(e.to_string()))?;
            let name = entry.file_name();
            if name.to_string_lossy().starts_with("previous-") {
                continue;
            }
            fs::rename(entry.path(), aside.join(&name))
                .map_err(|e| RunError::Output(format!("cannot move {}: {e}", entry.path().display())))?;
        }
        eprintln!("moved the previous results to {}", aside.display());
    }
    fs::create_dir_all(dir.join("profiles"))
        .map_err(|e| RunError::Output(format!("cannot create {}: {e}", dir.display())))?;
    let probe = dir.join(".write-test");
    fs::write(&probe, b"")
        .map_err(|e| RunError::Output(format!("{} is not writable: {e}", dir.display())))?;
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

fn fmt_f(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else {
        format!("{v:.9e}")
    }
}

fn series_row(sim: &Simulation, wall_s: f64) -> String {
    let d = Diagnostics::of(&sim.state, &sim.params);
    let s = &sim.state;
    [
        fmt_f(s.t),
        fmt_f(s.dt),
        s.dt_limit.name().to_string(),
        fmt_f(d.front_x),
        fmt_f(d.max_speed),
        fmt_f(d.kinetic_energy),
        fmt_f(d.fluid_volume),
        d.n_surface.to_string(),
        s.step.to_string(),
        fmt_f(d.max_pressure),
        sim.nb.rebuilds.to_string(),
        format!("{wall_s:.3}"),
        s.count(Kind::Fluid).to_string(),
    ]
    .join(",")
}

fn write_profile(sim: &Simulation, dir: &Path, t: f64, bin: f64) -> Result<(), RunError> {
    let p = &sim.params;
    let x_max = if p.bounds[1].is_finite() { p.bounds[1] } else { 1.0 };
    let (xc, h) = depth_profile(&sim.state, p.l0, bin * p.l0, x_max);
    let mut text = format!("# depth profile at t = {t} s; x along the bed from the back wall (m), h bed-normal depth (m)\nx,h\n");
    for (x, h) in xc.iter().zip(&h) {
        text.push_str(&format!("{x:.6},{h:.6e}\n"));
    }
    let path = dir.join("profiles").join(format!("h_t{t:09.4}.csv"));
    write_atomic(&path, text.as_bytes()).map_err(|e| RunError::Io(format!("{}: {e}", path.display())))
}

/// Run a case into `dir`.
pub fn run_case(case: &LoadedCase, dir: &Path, opts: &RunOptions) -> Result<RunSummary, RunError> {
    prepare_dir(dir, opts.fresh)?;
    let threads = opts.threads.or(case.config.run.threads).unwrap_or(0);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| RunError::Output(format!("cannot start threads: {e}")))?;
    pool.install(|| run_in(case, dir, opts))
}

fn run_in(case: &LoadedCase, dir: &Path, opts: &RunOptions) -> Result<RunSummary, RunError> {
    let c = &case.config;
    let mut sim = build_simulation(case);
    let name = c.name.clone().unwrap_or_default();
    if !opts.quiet {
        eprintln!("wcmps {} case `{name}` (config hash {})", env!("CARGO_PKG_VERSION"), config_hash(c));
        eprint!("{}", describe(&sim));
    }
    write_atomic(&dir.join("case.yaml"), case.text.as_bytes()).map_err(|e| RunError::Io(e.to_string()))?;
    let resolved = serde_json::to_string_pretty(c).unwrap_or_default();
    write_atomic(&dir.join("resolved.json"), resolved.as_bytes()).map_err(|e| RunError::Io(e.to_string()))?;

    let series_path: PathBuf = dir.join("series.csv");
    let mut series = fs::File::create(&series_path).map_err(|e| RunError::Io(format!("{}: {e}", series_path.display())))?;
    let header: Vec<&str> = SERIES_COLUMNS.iter().map(|c| c.0).collect();
    let io = |e: std::io::Error| RunError::Io(format!("{}: {e}", series_path.display()));
    writeln!(series, "{}", header.join(",")).map_err(io)?;

    let t_end = c.run.t_end;
    let interval = c.output.interval;
    let eps = 1e-12 * t_end.max(1.0);
    let mut profiles: Vec<f64> = c.output.profile_times.clone();
    profiles.sort_by(f64::total_cmp);
    profiles.dedup();
    let mut next_profile = 0;
    while next_profile < profiles.len() && profiles[next_profile] <= eps {
        write_profile(&sim, dir, 0.0, c.output.profile_bin)?;
        next_profile += 1;
    }
    let start = Instant::now();
    writeln!(series, "{}", series_row(&sim, 0.0)).map_err(io)?;
    let mut k_out: u64 = 1;
    let mut limits: BTreeMap<&'static str, u64> = BTreeMap::new();

    let bar = if !opts.quiet && std::io::stderr().is_terminal() {
        let b = ProgressBar::new(1000);
        b.set_style(
            ProgressStyle::with_template("{spinner} [{elapsed_precise}] {bar:40} {msg} (ETA {eta})")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        Some(b)
    } else {
        None
    };
    let mut last_log = 0u32;
    let fluid = sim.state.count(Kind::Fluid);
    while sim.state.t < t_end - eps {
        let t_out = (k_out as f64 * interval).min(t_end);
        let t_prof = profiles.get(next_profile).copied().unwrap_or(f64::INFINITY);
        let stop = t_out.min(t_prof).min(t_end);
        sim.step(stop).map_err(|b| {
            let _ = series.flush();
            RunError::BlowUp(b)
        })?;
        *limits.entry(sim.state.dt_limit.name()).or_insert(0) += 1;
        let t = sim.state.t;
        if t >= t_prof - eps {
            write_profile(&sim, dir, t_prof, c.output.profile_bin)?;
            next_profile += 1;
        }
        if t >= t_out - eps {
            writeln!(series, "{}", series_row(&sim, start.elapsed().as_secs_f64())).map_err(io)?;
            series.flush().map_err(io)?;
            k_out += 1;
            let frac = (t / t_end).min(1.0);
            let rate = sim.state.step as f64 / start.elapsed().as_secs_f64().max(1e-9);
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
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    series.sync_all().map_err(io)?;
    let wall_s = start.elapsed().as_secs_f64();
    let d = Diagnostics::of(&sim.state, &sim.params);
    let summary = RunSummary {
        steps: sim.state.step,
        wall_s,
        fluid_particles: fluid,
        boundary_particles: sim.state.len() - fluid,
        particle_steps_per_s: (fluid as f64 * sim.state.step as f64) / wall_s.max(1e-9),
        dt_limits: limits,
        final_front_x: d.front_x,
        t_end,
    };
    if !opts.quiet {
        eprintln!(
            "done: {} steps in {:.2} s ({:.3e} particle-steps/s); time-step limits: {}; front {:.4} m",
            summary.steps,
            wall_s,
            summary.particle_steps_per_s,
            summary
                .dt_limits
                .iter()
                .map(|(k, v)| format!("{k} {v}"))
                .collect::<Vec<_>>()
                .join(", "),
            summary.final_front_x
        );
    }
    if std::env::var_os("WCMPS_DUMP").is_some() {
        let st = &sim.state;
        let mut t = String::from("id,kind,x,y,u,v,p,n,surface\n");
        for i in 0..st.len() {
            t.push_str(&format!(
                "{},{},{},{},{},{},{},{},{}\n",
                st.id[i], st.kind[i].code(), st.x[i], st.y[i], st.u[i], st.v[i], st.p[i], st.n[i], st.surface[i] as u8
            ));
        }
        let _ = fs::write(dir.join("particles.csv"), t);
    }
    Ok(summary)
}
