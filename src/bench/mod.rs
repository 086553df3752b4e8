//! `wcmps bench`: fixed workloads that print (and write as JSON) what a run costs and where the
//! time goes. Figures, not pass/fail: nothing here fails on a slow machine.
//!
//! The workloads are moving dam-breaks from the shipped case files, stepped from rest over a
//! representative stretch exactly as `wcmps run` steps them (`measure`), and reported in its
//! unit: fluid particle-steps per second of the whole step loop. The first one is also run
//! through `run_case` itself, and the ratio of the two wall times is printed. Lattices at rest
//! (full bench only) give the cost growth with size.

mod measure;

pub use measure::{
    measure, run_path, BenchError, Measurement, RunPath, Stretch, Workload, EARLY_STEPS,
};

const WATER: &str = include_str!("../../cases/water-dam-break.yaml");
const SYRUP: &str = include_str!("../../cases/thesis-dam-break.yaml");
const TANK: &str = include_str!("../../cases/hydrostatic.yaml");

/// What `wcmps bench` found (and writes with `--json`).
#[derive(Debug, Clone, serde::Serialize)]
pub struct Report {
    /// Every workload on each thread count.
    pub workloads: Vec<Measurement>,
    /// The first workload through `run_case` (outputs included), 1 thread.
    pub run_path: Option<RunPath>,
    /// Its wall time over the bench loop's on the same workload and thread count.
    pub run_over_bench_wall: Option<f64>,
}

fn sets(v: &[&str]) -> Vec<String> {
    v.iter().map(|x| x.to_string()).collect()
}

/// The workloads. The water case runs from rest through the impact on the far wall: in the
/// shipped case's series the front reaches the wall (x = 0.58 m) at about 0.27 s and the jet
/// runs up it to 0.35 s. The syrup case runs through the release (the gate lifted at once, the
/// column collapsing): 0.3 s explicit (0.1 s quick), 1 s semi-implicit (0.3 s quick).
pub fn workloads(quick: bool) -> Vec<Workload> {
    let syrup_t = if quick { "0.1" } else { "0.3" };
    let semi_t = if quick { "0.3" } else { "1" };
    let run = Stretch::Run;
    let mut w = vec![Workload {
        name: "water dam-break, shipped case, t = 0 to 0.35 s (impact on the far wall)".into(),
        yaml: WATER,
        sets: sets(&["run.t_end=0.35"]),
        stretch: run,
    }];
    for (scheme, t_end, key) in [
        ("explicit", syrup_t, "numerics.viscosity=explicit"),
        ("implicit viscosity", syrup_t, "numerics.viscosity=implicit"),
        (
            "semi-implicit pressure",
            semi_t,
            "numerics.pressure=semi_implicit",
        ),
    ] {
        w.push(Workload {
            name: format!("syrup 0 deg, l0 = 0.01 m, {scheme}, t = 0 to {t_end} s (release)"),
            yaml: SYRUP,
            sets: sets(&["numerics.spacing=0.01", key, &format!("run.t_end={t_end}")]),
            stretch: run,
        });
    }
    if quick {
        return w;
    }
    // The size the DualSPHysics comparison uses (its CaseDambreakVal2D has 20 000 fluid
    // particles; shared/tools/peers/dualsphysics.sh): the water case at 20 000, to 0.1 s.
    w.push(Workload {
        name: "water dam-break, 20 000 particles (l0 = 1.46 mm), t = 0 to 0.1 s".into(),
        yaml: WATER,
        sets: sets(&["numerics.spacing=0.00146", "run.t_end=0.1"]),
        stretch: run,
    });
    // Lattices of 10^3 to 10^5 fluid particles (water tank at rest), for the cost growth.
    for (n, steps) in [(1_000usize, 2000u64), (10_000, 300), (100_000, 30)] {
        let l0 = 0.5 / (n as f64).sqrt();
        w.push(Workload {
            name: format!("lattice of {n} particles at rest, {steps} steps"),
            yaml: TANK,
            sets: vec![
                format!("numerics.spacing={l0}"),
                "scene.tank_width=0.5".into(),
                "scene.fill_depth=0.5".into(),
                "scene.wall_height=0.6".into(),
            ],
            stretch: Stretch::Steps { warm: 5, steps },
        });
    }
    w
}

const HEADER: &str =
    "  thr    steps   wall s    cpu s    p-steps/s  first 1000   rebuilds  pairs/p-step  \
                      ns/pair  mean dt s  dt limit (share of steps)";

fn print_row(m: &Measurement) {
    let limits: Vec<String> = m
        .dt_limits
        .iter()
        .map(|(k, n)| format!("{k} {:.0}%", 100.0 * *n as f64 / m.steps.max(1) as f64))
        .collect();
    println!(
        "  {:>3} {:>8} {:>8.2} {:>8.2} {:>12.3e} {:>11} {:>10} {:>13.1} {:>8.2} {:>10.3e}  {}",
        m.threads,
        m.steps,
        m.wall_s,
        m.cpu_s,
        m.particle_steps_per_s,
        m.early_particle_steps_per_s
            .map_or("-".to_string(), |r| format!("{r:.3e}")),
        m.rebuilds,
        m.pairs_per_particle_step,
        m.ns_per_pair,
        m.mean_dt_s,
        limits.join(", ")
    );
    let shares: Vec<String> = m
        .phases
        .iter()
        .filter(|(_, v)| *v >= 0.005)
        .map(|(k, v)| format!("{k} {:.0}%", 100.0 * v))
        .collect();
    let mut extra = format!("{:.3e} simulated s per s", m.sim_s_per_wall_s);
    if m.threads == 1 && m.cpu_s > 0.0 && m.cpu_s < 0.9 * m.wall_s {
        extra += &format!(
            "; SHARED CORES: the process ran {:.0} % of the wall time, so the rates are low",
            100.0 * m.cpu_s / m.wall_s
        );
    }
    if m.cg_per_step > 0.0 {
        extra += &format!(", {:.1} viscous CG iterations per step", m.cg_per_step);
    }
    if m.ppe_per_step > 0.0 {
        extra += &format!(
            ", {:.1} PPE CG iterations per step, {:.3} ms per pressure solve",
            m.ppe_per_step, m.pressure_solve_ms
        );
    }
    println!("        {}; {extra}", shares.join(", "));
}

/// The workload through `run_case` and the bench loop, alternately, `reps` times (the bench
/// loop's first time is `b`, already measured): the fastest of each, since on shared cores the
/// noise only ever adds time.
fn compare(
    w: &Workload,
    b: Measurement,
    reps: usize,
) -> Result<(Measurement, RunPath, usize), BenchError> {
    let mut best_b = b;
    let mut best_r: Option<RunPath> = None;
    for i in 0..reps {
        if i > 0 {
            let m = measure(w, 1)?;
            if m.wall_s < best_b.wall_s {
                best_b = m;
            }
        }
        let r = run_path(w, 1)?;
        if best_r.as_ref().is_none_or(|x| r.wall_s < x.wall_s) {
            best_r = Some(r);
        }
    }
    let r = best_r.ok_or_else(|| BenchError::NoRun {
        workload: w.name.clone(),
    })?;
    Ok((best_b, r, reps))
}

/// The line that says how the bench's figure and `wcmps run`'s differ, and why, measured.
fn gap_line(b: &Measurement, r: &RunPath, reps: usize) -> String {
    let ratio = r.wall_s / b.wall_s.max(1e-12);
    let cpu_ratio = r.cpu_s / b.cpu_s.max(1e-12);
    let early = b
        .early_particle_steps_per_s
        .unwrap_or(b.particle_steps_per_s);
    format!(
        "bench against run, fastest of {reps} alternated: `wcmps run`'s own path on the first \
         workload ({} thread) took {} \
         steps in {:.2} s (cpu {:.2} s), {:.3e} particle-steps/s; the bench loop {} steps in \
         {:.2} s (cpu {:.2} s), {:.3e}: run/bench wall {ratio:.3}, cpu {cpu_ratio:.3} ({:+.1} % \
         wall: {}). \
         The old bench's workloads were ~{EARLY_STEPS} steps near rest: over the first \
         {EARLY_STEPS} steps here {:.3e} particle-steps/s, {:.2}x the whole stretch, with {} \
         neighbour rebuilds in them against {:.0} per {EARLY_STEPS} steps over the whole.",
        r.threads,
        r.steps,
        r.wall_s,
        r.cpu_s,
        r.particle_steps_per_s,
        b.steps,
        b.wall_s,
        b.cpu_s,
        b.particle_steps_per_s,
        100.0 * (ratio - 1.0),
        if r.steps == b.steps {
            "the same steps, so this is the run's outputs, checkpoint and progress, and noise"
        } else {
            "NOT the same steps: the bench loop does not follow the run's trajectory"
        },
        early,
        early / b.particle_steps_per_s.max(1e-300),
        b.early_rebuilds.unwrap_or(0),
        EARLY_STEPS as f64 * b.rebuilds as f64 / b.steps.max(1) as f64,
    )
}

/// Run every workload (1 and 2 threads; 1 only with `quick`), then the first one through
/// `run_case`; print the table and return what was measured.
pub fn run(quick: bool) -> Report {
    let threads: &[usize] = if quick { &[1] } else { &[1, 2] };
    let list = workloads(quick);
    let mut out = Vec::new();
    let simd = crate::mps::simd::describe(crate::mps::simd::avx_allowed());
    println!("pair loops: {simd}");
    for w in &list {
        println!("{}", w.name);
        let mut one: Option<Measurement> = None;
        for &t in threads {
            let m = match measure(w, t) {
                Ok(m) => m,
                Err(e) => {
                    println!("  {e}");
                    continue;
                }
            };
            if one.is_none() {
                println!(
                    "  {} fluid, {} boundary particles",
                    m.fluid_particles, m.boundary_particles
                );
                println!("{HEADER}");
            }
            print_row(&m);
            match &one {
                None => one = Some(m.clone()),
                Some(o) => {
                    let s = m.particle_steps_per_s / o.particle_steps_per_s.max(1e-300);
                    println!(
                        "        {t}-thread speed-up {s:.2} (efficiency {:.0} %)",
                        100.0 * s / t as f64
                    );
                }
            }
            out.push(m);
        }
    }
    let mut report = Report {
        workloads: out,
        run_path: None,
        run_over_bench_wall: None,
    };
    let first = report
        .workloads
        .iter()
        .find(|m| m.threads == 1 && m.workload == list[0].name)
        .cloned();
    if let Some(b) = first {
        match compare(&list[0], b, if quick { 1 } else { 3 }) {
            Ok((b, r, reps)) => {
                println!("{}", gap_line(&b, &r, reps));
                report.run_over_bench_wall = Some(r.wall_s / b.wall_s.max(1e-12));
                report.run_path = Some(r);
            }
            Err(e) => println!("{e}"),
        }
    }
    lattice_line(&report.workloads);
    report
}

fn lattice_line(all: &[Measurement]) {
    let lat: Vec<&Measurement> = all
        .iter()
        .filter(|m| m.workload.starts_with("lattice") && m.threads == 1)
        .collect();
    if let (Some(a), Some(b)) = (lat.first(), lat.last()) {
        println!(
            "cost per particle-step at rest, 1 thread: {:.1} ns at {} particles, {:.1} ns at {} \
             particles (ratio {:.2})",
            a.ns_per_particle_step,
            a.fluid_particles,
            b.ns_per_particle_step,
            b.fluid_particles,
            b.ns_per_particle_step / a.ns_per_particle_step
        );
    }
}
