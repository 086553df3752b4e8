//! `wcmps bench`: fixed workloads that print (and write as JSON) what a step costs and where the
//! time goes. Figures, not pass/fail: nothing here fails on a slow machine.

use crate::config::parse_case;
use crate::mps::Simulation;
use crate::run::build_simulation;
use crate::state::Kind;
use std::time::Instant;

/// One measured workload.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Measurement {
    /// What was run.
    pub workload: String,
    /// Rayon threads.
    pub threads: usize,
    /// Fluid particles.
    pub fluid_particles: usize,
    /// Boundary particles.
    pub boundary_particles: usize,
    /// Measured steps (after the warm-up).
    pub steps: u64,
    /// Wall-clock seconds of the measured steps.
    pub wall_s: f64,
    /// Fluid particle updates per second.
    pub particle_steps_per_s: f64,
    /// Neighbour-list entries visited by the force passes per second.
    pub pair_evaluations_per_s: f64,
    /// Wall-clock nanoseconds per pair evaluation.
    pub ns_per_pair: f64,
    /// Wall-clock nanoseconds per fluid particle update.
    pub ns_per_particle_step: f64,
    /// Share of the wall time per phase.
    pub phases: Vec<(String, f64)>,
    /// Simulated seconds per wall-clock second (what implicit viscosity buys).
    pub sim_s_per_wall_s: f64,
    /// Conjugate-gradient iterations per step (implicit viscosity; 0 when explicit).
    pub cg_per_step: f64,
    /// The time-step limit active at the end.
    pub dt_limit: String,
    /// The last time step, s.
    pub dt: f64,
}

fn case(yaml: &str, sets: &[String]) -> Simulation {
    let c = parse_case(yaml, "<bench>", sets).expect("bench workload is valid");
    let loaded = crate::config::LoadedCase {
        config: c,
        text: yaml.to_string(),
        path: "<bench>".into(),
    };
    build_simulation(&loaded)
}

const WATER: &str = include_str!("../cases/water-dam-break.yaml");
const SYRUP: &str = include_str!("../cases/thesis-dam-break.yaml");
const TANK: &str = include_str!("../cases/hydrostatic.yaml");

/// The workloads: (name, case text, overrides, warm-up steps, measured steps).
fn workloads(quick: bool) -> Vec<(String, &'static str, Vec<String>, u64, u64)> {
    let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    let k = if quick { 5 } else { 1 };
    let mut w = vec![
        (
            "water dam-break, ~4000 particles".to_string(),
            WATER,
            s(&["numerics.spacing=0.00326"]),
            50,
            1000 / k,
        ),
        (
            "syrup 24 deg, lift gate, l0 = 0.005 m".to_string(),
            SYRUP,
            s(&[
                "numerics.spacing=0.005",
                "scene.slope_deg=24",
                "scene.fill_depth=0.311",
                "scene.gate.method=lift",
            ]),
            20,
            400 / k,
        ),
    ];
    // Explicit against implicit viscosity on the thesis case at l0 = 0.01 and 0.005 m.
    for l0 in ["0.01", "0.005"] {
        for scheme in ["explicit", "implicit"] {
            w.push((
                format!("syrup 0 deg, l0 = {l0} m, {scheme} viscosity"),
                SYRUP,
                s(&[
                    &format!("numerics.spacing={l0}"),
                    &format!("numerics.viscosity={scheme}"),
                ]),
                20,
                400 / k,
            ));
        }
    }
    // Lattices of 10^3 to 10^5 fluid particles (water tank at rest), for the cost growth.
    for (n, steps) in [(1_000usize, 2000u64), (10_000, 300), (100_000, 30)] {
        let side = (n as f64).sqrt();
        let l0 = 0.5 / side;
        w.push((
            format!("lattice of {n} particles"),
            TANK,
            vec![
                format!("numerics.spacing={l0}"),
                "scene.tank_width=0.5".into(),
                "scene.fill_depth=0.5".into(),
                "scene.wall_height=0.6".into(),
            ],
            5,
            (steps / k).max(5),
        ));
    }
    w
}

fn measure(
    name: &str,
    yaml: &str,
    sets: &[String],
    warm: u64,
    steps: u64,
    threads: usize,
) -> Result<Measurement, String> {
    let pool = crate::mps::float_mode::pool(threads).expect("threads");
    pool.install(|| {
        let mut sim = case(yaml, sets);
        let step = |sim: &mut Simulation| {
            sim.step(f64::INFINITY)
                .map(|_| ())
                .map_err(|e| format!("{name}: the workload stopped: {e}"))
        };
        for _ in 0..warm {
            step(&mut sim)?;
        }
        sim.profile = true;
        sim.timings = Default::default();
        let pairs0 = sim.counters.pair_visits;
        let (t0_sim, cg0) = (sim.state.t, sim.counters.cg_iterations);
        let fluid = sim.state.count(Kind::Fluid);
        let t0 = Instant::now();
        for _ in 0..steps {
            step(&mut sim)?;
        }
        let wall = t0.elapsed().as_secs_f64();
        let pairs = (sim.counters.pair_visits - pairs0) as f64;
        let ps = fluid as f64 * steps as f64;
        let total: f64 = sim.timings.phases().iter().map(|p| p.1).sum();
        Ok(Measurement {
            workload: name.to_string(),
            threads,
            fluid_particles: fluid,
            boundary_particles: sim.state.len() - fluid,
            steps,
            wall_s: wall,
            particle_steps_per_s: ps / wall,
            pair_evaluations_per_s: pairs / wall,
            ns_per_pair: 1e9 * wall / pairs,
            ns_per_particle_step: 1e9 * wall / ps,
            phases: sim
                .timings
                .phases()
                .iter()
                .map(|(k, v)| (k.to_string(), v / total.max(1e-300)))
                .collect(),
            sim_s_per_wall_s: (sim.state.t - t0_sim) / wall,
            cg_per_step: (sim.counters.cg_iterations - cg0) as f64 / steps as f64,
            dt_limit: sim.state.dt_limit.name().to_string(),
            dt: sim.state.dt,
        })
    })
}

/// Run every workload with 1 and 2 threads; print the table and return the measurements.
pub fn run(quick: bool) -> Vec<Measurement> {
    let mut out = Vec::new();
    println!(
        "{:<42} {:>3} {:>7} {:>7} {:>11} {:>11} {:>8} {:>9}  time shares",
        "workload", "thr", "fluid", "bound", "p-steps/s", "pairs/s", "ns/pair", "ns/p-step",
    );
    for (name, yaml, sets, warm, steps) in workloads(quick) {
        let mut one = None;
        for threads in [1, 2] {
            let m = match measure(&name, yaml, &sets, warm, steps, threads) {
                Ok(m) => m,
                Err(e) => {
                    println!("{e}");
                    continue;
                }
            };
            let shares: Vec<String> = m
                .phases
                .iter()
                .map(|(k, v)| format!("{k} {:.0}%", 100.0 * v))
                .collect();
            println!(
                "{:<42} {:>3} {:>7} {:>7} {:>11.3e} {:>11.3e} {:>8.2} {:>9.1}  {} (dt {:.2e} s, {}; {:.2e} simulated s per s{})",
                m.workload,
                threads,
                m.fluid_particles,
                m.boundary_particles,
                m.particle_steps_per_s,
                m.pair_evaluations_per_s,
                m.ns_per_pair,
                m.ns_per_particle_step,
                shares.join(", "),
                m.dt,
                m.dt_limit,
                m.sim_s_per_wall_s,
                if m.cg_per_step > 0.0 { format!(", {:.1} CG iterations per step", m.cg_per_step) } else { String::new() }
            );
            if threads == 1 {
                one = Some(m.particle_steps_per_s);
            } else if let Some(o) = one {
                println!(
                    "{:<42}     2-thread speed-up {:.2} (efficiency {:.0} %)",
                    "",
                    m.particle_steps_per_s / o,
                    50.0 * m.particle_steps_per_s / o
                );
            }
            out.push(m);
        }
    }
    let lat: Vec<&Measurement> = out
        .iter()
        .filter(|m| m.workload.starts_with("lattice") && m.threads == 1)
        .collect();
    if let (Some(a), Some(b)) = (lat.first(), lat.last()) {
        println!(
            "cost per particle-step, 1 thread: {:.1} ns at {} particles, {:.1} ns at {} particles (ratio {:.2})",
            a.ns_per_particle_step,
            a.fluid_particles,
            b.ns_per_particle_step,
            b.fluid_particles,
            b.ns_per_particle_step / a.ns_per_particle_step
        );
    }
    out
}
