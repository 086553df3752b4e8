//! Same input and thread count give identical output, and so do different thread counts: every
//! pass is a gather and every sum (the implicit solver's dot products included) is added in a
//! fixed order. Bitwise comparison of the state after 150 steps on 1 and 2 threads.

mod common;
use common::*;

/// The bits of x, y, u, v, p (and z, w in 3D) after 150 steps.
fn bits_after_150_steps(mut s: wcmps::mps::Simulation) -> Vec<u64> {
    for _ in 0..150 {
        s.step(f64::INFINITY).unwrap();
    }
    let st = &s.state;
    [&st.x, &st.y, &st.u, &st.v, &st.p, &st.z, &st.w]
        .iter()
        .flat_map(|v| v.iter().map(|f| f.to_bits()))
        .collect()
}

fn state_after(threads: usize, sets: &[&str]) -> Vec<u64> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| bits_after_150_steps(sim("thesis-dam-break.yaml", sets)))
}

#[test]
fn explicit_and_implicit_steps_do_not_depend_on_the_thread_count() {
    for scheme in ["explicit", "implicit"] {
        let v = format!("numerics.viscosity={scheme}");
        let sets = [
            "numerics.spacing=0.01",
            "scene.gate.method=lift",
            v.as_str(),
        ];
        let one = state_after(1, &sets);
        assert_eq!(
            one,
            state_after(1, &sets),
            "{scheme}: two 1-thread runs differ"
        );
        assert_eq!(
            one,
            state_after(2, &sets),
            "{scheme}: 1 and 2 threads differ"
        );
    }
}

/// The `extrapolated` boundary treatment (its wall sums are scattered from the fluid in slot
/// order; every other pass is a gather), water and syrup, the gate lifting.
#[test]
fn extrapolated_steps_do_not_depend_on_the_thread_count() {
    let cases: [(&str, &[&str]); 2] = [
        (
            "thesis-dam-break.yaml",
            &["numerics.spacing=0.01", "scene.gate.method=lift"],
        ),
        ("water-dam-break.yaml", &["numerics.spacing=0.0146"]),
    ];
    for (case, sets) in cases {
        let mut sets = sets.to_vec();
        sets.push("numerics.boundary=extrapolated");
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| bits_after_150_steps(sim(case, &sets)))
        };
        assert_eq!(run(1), run(2), "{case}: 1 and 2 threads differ");
    }
}

/// 3D: the water column (collisions on; and under `extrapolated`), the still tank, and the syrup
/// tank under the semi-implicit pressure and implicit viscosity (with a pressure memory; between free-slip
/// side walls: the mirror images' rows), on 1 and 2 threads.
#[test]
fn steps_in_3d_do_not_depend_on_the_thread_count() {
    let syrup: &[&str] = &[
        "fluid.density=1420",
        "fluid.viscosity=350",
        "numerics.pressure=semi_implicit",
    ];
    let mirrored: &[&str] = &[
        "fluid.density=1420",
        "fluid.viscosity=350",
        "numerics.pressure=semi_implicit",
        "scene.side_walls=free_slip",
    ];
    let extrapolated: &[&str] = &["numerics.spacing=0.0146", "numerics.boundary=extrapolated"];
    let memory: Vec<&str> = syrup.iter().chain(&MEMORY[1..]).copied().collect();
    let cases: [(&str, &[&str]); 6] = [
        ("hydrostatic-3d.yaml", &memory),
        ("water-dam-break-3d.yaml", &["numerics.spacing=0.0146"]),
        ("water-dam-break-3d.yaml", extrapolated),
        ("hydrostatic-3d.yaml", &[]),
        ("hydrostatic-3d.yaml", syrup),
        ("hydrostatic-3d.yaml", mirrored),
    ];
    for (case, sets) in cases {
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| bits_after_150_steps(sim(case, sets)))
        };
        let one = run(1);
        assert!(one.len() > 7 * 1000, "{case}: not a 3D state");
        assert_eq!(one, run(2), "{case}: 1 and 2 threads differ");
    }
}

/// The semi-implicit pressure (the PPE's conjugate gradient adds its chunks' sums in chunk
/// order too), with both gates, and with a pressure memory.
#[test]
fn semi_implicit_steps_do_not_depend_on_the_thread_count() {
    for (gate, form) in [("instant", &[][..]), ("lift", &[]), ("lift", &MEMORY[1..])] {
        let g = format!("scene.gate.method={gate}");
        let mut sets = vec![
            "numerics.spacing=0.01",
            "numerics.pressure=semi_implicit",
            g.as_str(),
        ];
        sets.extend_from_slice(form);
        let one = state_after(1, &sets);
        assert_eq!(
            one,
            state_after(1, &sets),
            "{gate}: two 1-thread runs differ"
        );
        assert_eq!(one, state_after(2, &sets), "{gate}: 1 and 2 threads differ");
    }
}

fn state_with(gather: bool, case: &str, sets: &[&str]) -> Vec<u64> {
    let mut s = sim(case, sets);
    s.gather_pairs = gather;
    bits_after_150_steps(s)
}

/// The gradient pass on the pairs gathered by the density pass gives the same bits as the sum
/// over the neighbour list (for each pressure-gradient form, and with collisions on).
#[test]
fn gathered_pairs_give_the_same_bits_as_the_neighbour_list() {
    let cases: [(&str, &[&str]); 4] = [
        ("thesis-dam-break.yaml", &["numerics.spacing=0.01"]),
        (
            "thesis-dam-break.yaml",
            &[
                "numerics.spacing=0.01",
                "numerics.pressure_gradient=repulsive",
            ],
        ),
        (
            "thesis-dam-break.yaml",
            &["numerics.spacing=0.01", "numerics.pressure_gradient=thesis"],
        ),
        ("water-dam-break.yaml", &["numerics.spacing=0.0146"]),
    ];
    for (case, sets) in cases {
        assert_eq!(
            state_with(true, case, sets),
            state_with(false, case, sets),
            "{case} {sets:?}"
        );
    }
}

/// The compute threads' flush-to-zero/denormals-are-zero mode (`mps::float_mode`) is a speed
/// setting only: no value of these runs is subnormal, so the bits are the same with and without it.
#[test]
fn subnormal_mode_does_not_change_the_results() {
    let cases: [(&str, &[&str]); 2] = [
        ("water-dam-break.yaml", &["numerics.spacing=0.0146"]),
        (
            "thesis-dam-break.yaml",
            &["numerics.spacing=0.01", "numerics.viscosity=implicit"],
        ),
    ];
    for (case, sets) in cases {
        let plain = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
            .install(|| bits_after_150_steps(sim(case, sets)));
        let flushed = wcmps::mps::float_mode::pool(1)
            .unwrap()
            .install(|| bits_after_150_steps(sim(case, sets)));
        assert_eq!(plain, flushed, "{case} {sets:?}");
    }
}

/// The pair loops' AVX weights (`mps::simd`, four candidates per instruction) give the same bits
/// as SSE2's two: water with collisions, the syrup with no-slip walls (explicit and implicit
/// viscosity), a free-slip wall and the semi-implicit pressure. On a CPU without AVX both runs
/// take SSE2 and the test says so.
#[test]
fn avx_pair_loops_give_the_same_bits_as_sse2() {
    if wcmps::mps::simd::avx(true).is_none() {
        eprintln!("this CPU has no AVX: both runs below take SSE2");
    }
    let cases: [(&str, &[&str]); 5] = [
        ("water-dam-break.yaml", &["numerics.spacing=0.0146"]),
        ("thesis-dam-break.yaml", &["numerics.spacing=0.01"]),
        (
            "thesis-dam-break.yaml",
            &["numerics.spacing=0.01", "numerics.viscosity=implicit"],
        ),
        (
            "thesis-dam-break.yaml",
            &["numerics.spacing=0.01", "numerics.wall=free_slip"],
        ),
        (
            "thesis-dam-break.yaml",
            &["numerics.spacing=0.01", "numerics.pressure=semi_implicit"],
        ),
    ];
    for (case, sets) in cases {
        let with = |avx: bool| {
            let mut s = sim(case, sets);
            s.params.avx = avx;
            bits_after_150_steps(s)
        };
        assert_eq!(with(true), with(false), "{case} {sets:?}");
    }
}
