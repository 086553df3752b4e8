//! `wcmps bench` measures what `wcmps run` does: the same trajectory (step for step), counted in
//! the same unit, over workloads that are valid cases.

use wcmps::bench::{measure, run_path, workloads, Stretch, Workload};

const WATER: &str = include_str!("../cases/water-dam-break.yaml");

fn water(t_end: &str) -> Workload {
    Workload {
        name: "water, short".into(),
        yaml: WATER,
        sets: vec![format!("run.t_end={t_end}")],
        stretch: Stretch::Run,
    }
}

/// The bench loop lands its steps on the run's output times, so it takes exactly the steps
/// `run_case` takes to the same t_end (a loop that stepped straight to t_end would take fewer),
/// and its rate is fluid particles x steps over its wall time.
#[test]
fn bench_loop_follows_the_run() {
    let w = water("0.03");
    let b = measure(&w, 1).expect("bench workload runs");
    let r = run_path(&w, 1).expect("run path runs");
    assert_eq!(b.steps, r.steps, "bench and run step counts");
    assert!(
        (b.t_end_s - 0.03).abs() < 1e-12,
        "bench ends at t_end: {}",
        b.t_end_s
    );
    let ps = b.particle_steps_per_s * b.wall_s;
    let expected = (b.fluid_particles as u64 * b.steps) as f64;
    assert!(
        (ps - expected).abs() <= 1e-9 * expected,
        "particle-steps {ps} against fluid x steps {expected}"
    );
    assert!((b.mean_dt_s - 0.03 / b.steps as f64).abs() < 1e-15);
    assert_eq!(b.dt_limits.values().sum::<u64>(), b.steps);
    assert!(b.rebuilds > 0 && b.pairs_per_particle_step > 0.0);
    assert_eq!(b.ppe_per_step, 0.0);
}

/// A lattice workload takes exactly its measured steps after the warm-up.
#[test]
fn fixed_step_workload_counts_its_steps() {
    let mut w = water("0.4");
    w.stretch = Stretch::Steps { warm: 3, steps: 17 };
    let m = measure(&w, 1).expect("runs");
    assert_eq!(m.steps, 17);
    assert!(m.t_start_s > 0.0, "the warm-up steps are not measured");
}

/// Every workload, quick and full, is a valid case whose stretch ends where its name says.
#[test]
fn workloads_are_valid_cases() {
    for quick in [true, false] {
        let all = workloads(quick);
        assert!(all.len() >= 4, "water and three syrup schemes");
        for w in &all {
            let c = wcmps::config::parse_case(w.yaml, "<bench>", &w.sets)
                .unwrap_or_else(|e| panic!("{}: {e}", w.name));
            if w.stretch == Stretch::Run {
                let t = format!("to {} s", c.run.t_end);
                assert!(w.name.contains(&t), "{} does not say {t}", w.name);
            }
        }
    }
}
