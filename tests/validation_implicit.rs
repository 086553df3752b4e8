//! Implicit viscosity (issue 9): the channel flows at ten times the explicit viscous time-step
//! limit against the exact series, and the thesis cases' fronts against explicit viscosity.

mod common;
use common::*;
use wcmps::analysis::analytic::{couette, poiseuille};
use wcmps::analysis::Diagnostics;

/// Ten times the explicit limit 0.125 l0²/ν of cases/poiseuille.yaml (l0 = 1 mm, ν = 1e-4).
const DT_10X: &str = "numerics.dt_fixed=0.0125";

#[test]
fn poiseuille_at_ten_times_the_explicit_limit() {
    let mut sim = sim("poiseuille.yaml", &["numerics.viscosity=implicit", DT_10X]);
    let (f, nu, h) = (0.025, 1e-4, 0.02);
    let umax = f * h * h / (8.0 * nu);
    for t in [0.25, 0.5, 1.0, 4.0] {
        run_to(&mut sim, t);
        let e = profile_error(&sim, h, umax, |y| poiseuille(y, t, f, nu, h));
        println!(
            "implicit Poiseuille, dt = 10x explicit limit, t = {t} s: error {:.2} % of F L^2/8nu \
             ({} CG iterations in all, {} steps)",
            100.0 * e,
            sim.counters.cg_iterations,
            sim.state.step
        );
        assert!(
            e < 0.05,
            "error {:.2} % at t = {t} s exceeds 5 %",
            100.0 * e
        );
    }
}

#[test]
fn couette_at_ten_times_the_explicit_limit() {
    let v0 = 0.01;
    let mut sim = sim(
        "poiseuille.yaml",
        &[&["numerics.viscosity=implicit", DT_10X][..], &COUETTE[..]].concat(),
    );
    let (nu, h) = (1e-4, 0.02);
    for t in [0.25, 0.5, 2.0] {
        run_to(&mut sim, t);
        let e = profile_error(&sim, h, v0, |y| couette(y, t, v0, nu, h));
        println!(
            "implicit Couette, dt = 10x explicit limit, t = {t} s: error {:.2} % of V0",
            100.0 * e
        );
        assert!(
            e < 0.05,
            "error {:.2} % at t = {t} s exceeds 5 %",
            100.0 * e
        );
    }
}

/// Implicit against explicit viscosity at the same (explicit) time step in both channels, each
/// against the exact series (physics.md §5.2, §5.3) within 1 % of the scale (measured ≤ 0.42 %)
/// and against each other within 0.5 % (measured ≤ 0.14 %): agreement of the schemes alone would
/// pass two equally wrong schemes.
#[test]
fn channels_implicit_and_explicit_against_the_exact_series() {
    let (f, nu, h, v0) = (0.025, 1e-4, 0.02, 0.01);
    let umax = f * h * h / (8.0 * nu);
    type Exact = fn(f64, f64) -> f64;
    let flows: [(&str, &[&str], f64, Exact); 2] = [
        ("Poiseuille", &[], umax, |y, t| {
            poiseuille(y, t, 0.025, 1e-4, 0.02)
        }),
        ("Couette", &COUETTE, v0, |y, t| {
            couette(y, t, 0.01, 1e-4, 0.02)
        }),
    ];
    for (name, sets, scale, exact) in flows {
        // The explicit limit 0.125 l0²/ν for both.
        let run = |scheme: &str| {
            let v = format!("numerics.viscosity={scheme}");
            let sets = [&["numerics.dt_fixed=0.00125", &v][..], sets].concat();
            sim("poiseuille.yaml", &sets)
        };
        let (mut e, mut i) = (run("explicit"), run("implicit"));
        for t in [0.25, 1.0] {
            run_to(&mut e, t);
            run_to(&mut i, t);
            let ee = profile_error(&e, h, scale, |y| exact(y, t));
            let ei = profile_error(&i, h, scale, |y| exact(y, t));
            let me = layer_means(&e, h);
            let l0 = e.params.l0;
            let d = profile_error(&i, h, scale, |y| me[(y / l0) as usize]);
            println!(
                "{name}, t = {t} s, dt = 1.25e-3 s: error against the exact series explicit \
                 {:.2} %, implicit {:.2} %; implicit against explicit {:.3} % of the scale",
                100.0 * ee,
                100.0 * ei,
                100.0 * d
            );
            assert!(
                ee < 0.01,
                "{name} explicit at t = {t} s: {:.2} %",
                100.0 * ee
            );
            assert!(
                ei < 0.01,
                "{name} implicit at t = {t} s: {:.2} %",
                100.0 * ei
            );
            assert!(
                d < 0.005,
                "{name} at t = {t} s: schemes differ by {:.2} %",
                100.0 * d
            );
        }
    }
}

#[test]
fn thesis_fronts_implicit_match_explicit() {
    for (slope, depth) in [(0.0, 0.2), (24.0, 0.311)] {
        let front = |scheme: &str| {
            let sets = [
                "numerics.spacing=0.02".to_string(),
                format!("scene.slope_deg={slope}"),
                format!("scene.fill_depth={depth}"),
                format!("numerics.viscosity={scheme}"),
            ];
            let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
            let mut sim = sim("thesis-dam-break.yaml", &sets);
            let mut fronts = Vec::new();
            run_sampling(&mut sim, 5.0, 1.0, |s| {
                fronts.push(Diagnostics::of(&s.state, &s.params).front_x)
            });
            (fronts, sim.state.step, sim.counters.cg_iterations)
        };
        let (e, se, _) = front("explicit");
        let (i, si, it) = front("implicit");
        for (k, (a, b)) in e.iter().zip(&i).enumerate().skip(1) {
            let d = b / a - 1.0;
            println!(
                "{slope} deg, t = {k} s: front explicit {a:.4} m, implicit {b:.4} m ({:+.2} %)",
                100.0 * d
            );
            assert!(
                d.abs() <= 0.02,
                "{slope} deg at t = {k} s: fronts differ by {:.2} %",
                100.0 * d
            );
        }
        println!(
            "{slope} deg: explicit {se} steps, implicit {si} steps, {:.1} CG iterations per step",
            it as f64 / si as f64
        );
    }
}

/// `numerics.viscosity: auto` takes implicit viscosity only where the explicit viscous limit is
/// more than AUTO_IMPLICIT_RATIO (2.0) times below the acoustic one: not at l0 = 0.02 m (ratio
/// 1.4, where implicit measured 0.80-0.95x) nor at 0.0143 m (1.96, 1.01-1.32x), yes at the
/// thesis's 0.01 m (2.8, 1.60-2.21x to 10 s) and at 0.005 m (5.6); never for water.
#[test]
fn auto_viscosity_takes_implicit_where_it_pays() {
    let auto = |case: &str, l0: &str| {
        let s = sim(
            case,
            &["numerics.viscosity=auto", &format!("numerics.spacing={l0}")],
        );
        s.params.implicit
    };
    assert!(!auto("thesis-dam-break.yaml", "0.02"));
    assert!(!auto("thesis-dam-break.yaml", "0.014285714286"));
    assert!(auto("thesis-dam-break.yaml", "0.01"));
    assert!(auto("thesis-dam-break.yaml", "0.005"));
    assert!(!auto("water-dam-break.yaml", "0.0073"));
    let s = sim(
        "thesis-dam-break.yaml",
        &["numerics.viscosity=auto", "numerics.spacing=0.005"],
    );
    assert!(s.params.dt_viscous.is_infinite());
}

/// A conjugate-gradient solve that stops at its iteration cap short of the tolerance stops the run
/// with a diagnosis and exit code 3 (it is not accepted silently): one iteration cannot bring the
/// channel's first solve to a relative residual of 1e-12.
#[test]
fn cg_stopped_at_its_cap_stops_the_run() {
    let dir = std::env::temp_dir().join(format!("wcmps-cg-cap-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let case = concat!(env!("CARGO_MANIFEST_DIR"), "/cases/poiseuille.yaml");
    let run = |iterations: &str| {
        let cap = format!("numerics.implicit_max_iterations={iterations}");
        std::process::Command::new(env!("CARGO_BIN_EXE_wcmps"))
            .args(["run", case, "-q", "--out"])
            .arg(dir.join(iterations))
            .args(["--set", "numerics.viscosity=implicit", "--set", DT_10X])
            .args(["--set", "numerics.implicit_tolerance=1e-12", "--set", &cap])
            .args(["--set", "run.t_end=0.05"])
            .output()
            .unwrap()
    };
    let out = run("1");
    let err = String::from_utf8_lossy(&out.stderr);
    println!("{err}");
    assert_eq!(out.status.code(), Some(3), "expected exit code 3: {err}");
    for part in [
        "blow-up at t = 0.000000 s (step 0)",
        "conjugate gradient stopped at its cap of 1 iterations",
        "relative residual of",
        "numerics.implicit_max_iterations",
        "smaller time step",
    ] {
        assert!(err.contains(part), "the diagnosis lacks {part:?}: {err}");
    }
    // The same run with the default cap converges and finishes.
    let ok = run("500");
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let _ = std::fs::remove_dir_all(&dir);
}
