//! Cost estimates of cases and the split of the machine's cores between cases.

use crate::config::LoadedCase;
use crate::run::build_simulation;
use crate::state::Kind;

/// Assumed throughput of one case on one thread, fluid particle updates per second with explicit
/// viscosity, rounded down: the convergence campaign (campaigns/convergence.yaml, 40 cases, two
/// side by side with one thread each on this project's 2-core machine) ran its explicit syrup
/// cases at 2.5e6 to 3.2e6 (2.5e6 for 250 particles, 3.1e6 for 4000).
pub const ASSUMED_PARTICLE_STEPS_PER_S: f64 = 2.5e6;

pub use crate::mps::schemes::{
    EXTRAPOLATED_STEP_COST, IMPLICIT_STEP_COST, SEMI_IMPLICIT_STEP_COST, THREE_D_STEP_COST,
};
use crate::mps::Boundary;

/// What each thread beyond the first adds to one case's throughput, as a fraction of a thread.
/// Small cases scale poorly inside one case, which is why cases run side by side first.
pub const THREAD_EFFICIENCY: f64 = 0.5;

/// Fewest fluid particles per thread before more threads in one case are worth it.
pub const MIN_FLUID_PER_THREAD: usize = 2000;

/// The size and cost of a case, from its scene at t = 0 and its resolved numerics.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    /// Fluid particles.
    pub fluid: usize,
    /// Wall and ghost particles.
    pub boundary: usize,
    /// The time step at rest: min of the acoustic (u = 0), viscous, force (|g|) limits and the cap.
    pub dt: f64,
    /// Which limit sets `dt`.
    pub dt_limit: &'static str,
    /// t_end / dt.
    pub steps: f64,
    /// fluid × steps.
    pub particle_steps: f64,
    /// Particle-steps weighted by their cost (× IMPLICIT_STEP_COST with implicit viscosity,
    /// × SEMI_IMPLICIT_STEP_COST with the semi-implicit pressure): what
    /// the wall-time estimate and the longest-first order use.
    pub work: f64,
}

/// Build the scene of a case and estimate its cost.
pub fn estimate(case: &LoadedCase) -> Estimate {
    let sim = build_simulation(case);
    let p = &sim.params;
    let fluid = sim.state.count(Kind::Fluid);
    let boundary = sim.state.len() - fluid;
    let (mut dt, mut lim) = if p.semi_implicit() {
        // The flow limit at rest is infinite; the body-force limit (or the cap) sets it.
        let dt = p.dt_at_rest();
        (dt, if dt == p.dt_max { "cap" } else { "force" })
    } else {
        (p.dt_acoustic(0.0), "acoustic")
    };
    if !p.semi_implicit() {
        if p.dt_viscous < dt {
            dt = p.dt_viscous;
            lim = "viscous";
        }
        let g = [
            p.gravity[0] + p.body_force[0],
            p.gravity[1] + p.body_force[1],
        ];
        let a = (g[0] * g[0] + g[1] * g[1]).sqrt();
        if a > 0.0 && p.force_coef * (p.l0 / a).sqrt() < dt {
            dt = p.force_coef * (p.l0 / a).sqrt();
            lim = "force";
        }
        if p.dt_max < dt {
            dt = p.dt_max;
            lim = "cap";
        }
    }
    let steps = (case.config.run.t_end / dt).ceil();
    Estimate {
        fluid,
        boundary,
        dt,
        dt_limit: lim,
        steps,
        particle_steps: steps * fluid as f64,
        work: steps
            * fluid as f64
            * if p.semi_implicit() {
                SEMI_IMPLICIT_STEP_COST
            } else if p.implicit && p.nu > 0.0 {
                IMPLICIT_STEP_COST
            } else {
                1.0
            }
            * if p.boundary == Boundary::Extrapolated {
                EXTRAPOLATED_STEP_COST
            } else {
                1.0
            }
            * if p.dims == 3 { THREE_D_STEP_COST } else { 1.0 },
    }
}

/// Estimated seconds of a case of `work` (cost-weighted particle-steps, `Estimate::work`) run on
/// `threads` threads.
pub fn case_seconds(work: f64, threads: usize) -> f64 {
    let speed = 1.0 + THREAD_EFFICIENCY * (threads.max(1) - 1) as f64;
    work / (ASSUMED_PARTICLE_STEPS_PER_S * speed)
}

/// Wall time of running cases of the given durations on `jobs` slots, longest first.
pub fn makespan(seconds: &[f64], jobs: usize) -> f64 {
    let mut s: Vec<f64> = seconds.to_vec();
    s.sort_by(|a, b| b.total_cmp(a));
    let mut slots = vec![0.0f64; jobs.max(1)];
    for t in s {
        let i = (0..slots.len())
            .min_by(|&a, &b| slots[a].total_cmp(&slots[b]))
            .unwrap_or(0);
        slots[i] += t;
    }
    slots.into_iter().fold(0.0, f64::max)
}

/// How the cores are shared: `jobs` cases at once, each with `threads_per_case` rayon threads.
#[derive(Debug, Clone, PartialEq)]
pub struct Split {
    /// Cases run at once.
    pub jobs: usize,
    /// Rayon threads per case.
    pub threads_per_case: usize,
    /// Why, in words.
    pub why: String,
}

/// Choose the split for cases of the given fluid particle counts on `cores` cores. Cases side by
/// side scale better than threads inside a case, so: as many cases at once as there are cores
/// (or cases), and the cores left over go to threads inside each case, but no more threads than
/// leave each at least `MIN_FLUID_PER_THREAD` fluid particles of the largest case.
pub fn choose_split(
    cores: usize,
    fluid: &[usize],
    jobs: Option<usize>,
    threads: Option<usize>,
) -> Split {
    let cores = cores.max(1);
    let n = fluid.len().max(1);
    match (jobs, threads) {
        (Some(j), Some(t)) => Split {
            jobs: j.max(1),
            threads_per_case: t.max(1),
            why: "--jobs and --threads-per-case given".into(),
        },
        (Some(j), None) => Split {
            jobs: j.max(1),
            threads_per_case: (cores / j.max(1)).max(1),
            why: "--jobs given; the cores shared between them".into(),
        },
        (None, Some(t)) => Split {
            jobs: (cores / t.max(1)).clamp(1, n),
            threads_per_case: t.max(1),
            why: "--threads-per-case given; as many cases at once as the cores allow".into(),
        },
        (None, None) => {
            let j = cores.min(n);
            let spare = (cores / j).max(1);
            let largest = fluid.iter().copied().max().unwrap_or(0);
            let useful = (largest / MIN_FLUID_PER_THREAD).max(1);
            let t = spare.min(useful);
            let why = if j == cores {
                "one case per core: cases side by side scale better than threads inside one"
                    .to_string()
            } else if t < spare {
                format!(
                    "{n} cases on {cores} cores; threads per case capped at one per {MIN_FLUID_PER_THREAD} fluid particles"
                )
            } else {
                format!("{n} cases on {cores} cores; the spare cores as threads inside each case")
            };
            Split {
                jobs: j,
                threads_per_case: t,
                why,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_rules() {
        let s = choose_split(2, &[1000; 10], None, None);
        assert_eq!((s.jobs, s.threads_per_case), (2, 1));
        let s = choose_split(16, &[100_000; 2], None, None);
        assert_eq!((s.jobs, s.threads_per_case), (2, 8));
        let s = choose_split(16, &[3000; 2], None, None);
        assert_eq!((s.jobs, s.threads_per_case), (2, 1));
        let s = choose_split(8, &[1000; 10], Some(2), None);
        assert_eq!((s.jobs, s.threads_per_case), (2, 4));
        let s = choose_split(8, &[1000; 3], None, Some(2));
        assert_eq!((s.jobs, s.threads_per_case), (3, 2));
    }

    #[test]
    fn makespan_longest_first() {
        assert_eq!(makespan(&[3.0, 3.0, 2.0, 2.0, 2.0], 2), 7.0);
        assert_eq!(makespan(&[5.0, 1.0], 4), 5.0);
    }
}
