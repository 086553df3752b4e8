//! The semi-implicit pressure (physics.md §1.9): `--set numerics.pressure=semi_implicit` alone
//! runs (implicit viscosity and the repulsive gradient follow it; explicit viscosity is refused
//! with the reason), the still tank holds its hydrostatic pressure without a sound speed, and the
//! syrup's front stays beside the weakly-compressible scheme's.

mod common;
use common::*;
use wcmps::mps::{PressureGradient, PressureScheme};
use wcmps::state::DtLimit;

#[test]
fn semi_implicit_takes_implicit_viscosity_and_refuses_explicit() {
    let s = sim(
        "thesis-dam-break.yaml",
        &["numerics.pressure=semi_implicit"],
    );
    let p = &s.params;
    assert_eq!(p.pressure, PressureScheme::SemiImplicit);
    assert!(
        p.implicit,
        "the viscosity did not follow the pressure scheme"
    );
    assert_eq!(p.pressure_gradient, PressureGradient::Symmetric);
    assert_eq!(p.dt_viscous, f64::INFINITY);
    // The scheme's defaults for the skin and the smallest distance, and a named 0 that turns the
    // separation off (it once fell back to the default).
    let l0 = p.l0;
    assert!((p.skin - 0.7 * l0).abs() < 1e-15 && (p.min_distance - 0.5 * l0).abs() < 1e-15);
    let off = sim(
        "thesis-dam-break.yaml",
        &["numerics.pressure=semi_implicit", "numerics.min_distance=0"],
    );
    assert_eq!(off.params.min_distance, 0.0);
    // The weakly-compressible default is unchanged.
    let w = sim("thesis-dam-break.yaml", &[]);
    assert!(!w.params.implicit);
    assert_eq!(w.params.pressure_gradient, PressureGradient::Symmetric);
    assert!((w.params.skin - 0.4 * l0).abs() < 1e-15 && w.params.min_distance == 0.0);
    let err = wcmps::config::load_case(
        std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/cases/thesis-dam-break.yaml"
        )),
        &[
            "numerics.pressure=semi_implicit".to_string(),
            "numerics.viscosity=explicit".to_string(),
        ],
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("numerics.viscosity") && err.contains("would again set the time step"),
        "{err}"
    );
}

/// The time step follows the flow: at rest it is the body-force limit C √(l0/g) (no acoustic
/// limit), never more than `dt_growth` times the last step.
#[test]
fn the_time_step_follows_the_flow_not_the_sound_speed() {
    let mut s = sim(
        "thesis-dam-break.yaml",
        &["numerics.pressure=semi_implicit"],
    );
    let p = s.params.clone();
    s.step(f64::INFINITY).unwrap();
    let at_rest = p.ppe.gravity_coef * (p.l0 / 9.81f64).sqrt();
    assert!(
        (s.state.dt / at_rest - 1.0).abs() < 1e-12,
        "dt {}",
        s.state.dt
    );
    assert_eq!(s.state.dt_limit, DtLimit::Force);
    assert!(s.state.dt > 10.0 * p.dt_acoustic(0.0));
    let mut last = s.state.dt;
    for _ in 0..50 {
        s.step(f64::INFINITY).unwrap();
        assert!(s.state.dt <= p.ppe.dt_growth * last * (1.0 + 1e-12));
        last = s.state.dt;
    }
    assert!(s.counters.ppe_iterations > 0);
}

/// The front x_f(t) of the thesis case at l0 = 0.02 m with `sets`, every `every` s to `t_end`.
fn fronts(sets: &[&str], t_end: f64, every: f64) -> Vec<f64> {
    let mut all = vec!["numerics.spacing=0.02"];
    all.extend_from_slice(sets);
    let mut s = sim("thesis-dam-break.yaml", &all);
    let mut out = vec![];
    run_sampling(&mut s, t_end, every, |s| {
        out.push(wcmps::analysis::diagnostics::Diagnostics::of(&s.state, &s.params).front_x)
    });
    out
}

/// The semi-implicit fronts, without and with the pressure memory (`MEMORY`), within 2 % of the
/// weakly-compressible one at every sample; returns the fronts of both.
fn fronts_agree(what: &str, sets: &[&str], t_end: f64, every: f64) -> [Vec<f64>; 2] {
    let wc = fronts(sets, t_end, every);
    let form = |extra: &[&str]| {
        let mut with = sets.to_vec();
        with.extend_from_slice(extra);
        fronts(&with, t_end, every)
    };
    let both = [form(&["numerics.pressure=semi_implicit"]), form(&MEMORY)];
    for (name, si) in ["SI", "SI with memory"].iter().zip(&both) {
        for (k, (a, b)) in wc.iter().zip(si).enumerate() {
            let e = b / a - 1.0;
            let t = every * k as f64;
            println!(
                "{what} t = {t:.1} s: WC {a:.4} m, {name} {b:.4} m ({:+.2} %)",
                100.0 * e
            );
            assert!(
                e.abs() < 0.02,
                "{what}, {name}, t = {t} s: {:+.2} %",
                100.0 * e
            );
        }
    }
    both
}

/// The late exponent: the slope of ln x_f against ln t over 5–20 s, fronts every 1 s.
fn late_exponent(x: &[f64]) -> f64 {
    let pts: Vec<(f64, f64)> = (5..=20).map(|k| (k as f64, x[k])).collect();
    loglog_slope(&pts)
}

/// The syrup's front beside the weakly-compressible scheme's at the same spacing, both gates,
/// 24°, to 3 s, within the 2 %. Measured within 1.13 % (lift, 2.5 s) with the
/// symmetric gradient (1.01 % before the reservoir held the configured area); the repulsive one reached +2.85 % (instant, 2 s) and fails it.
#[test]
fn syrup_fronts_stay_beside_the_weakly_compressible_ones() {
    for gate in ["instant", "lift"] {
        let g = format!("scene.gate.method={gate}");
        let sets = ["scene.slope_deg=24", "scene.fill_depth=0.372", &g];
        fronts_agree(gate, &sets, 3.0, 0.5);
    }
}

/// The late, thin current (instant gate, to 20 s): within 2 % of the weakly-compressible front
/// at every second, and the late exponent (5–20 s) within ±0.03 of Huppert's 1/5 on the
/// horizontal bed and of the kinematic wave's 1/3 at 24°. Measured: within 0.79 % (0°, 8 s)
/// and 1.05 % (24°, 12 s; +0.75 % at 20 s), exponents 0.187 and 0.337; the repulsive gradient falls 4.7 % behind at
/// 10 s on the horizontal bed (its spurious repulsion in a current a few particles deep) with
/// an exponent of 0.14, and fails both.
#[test]
fn late_fronts_stay_beside_the_weakly_compressible_ones() {
    let flat = fronts_agree("0 deg", &[], 20.0, 1.0);
    let sets = ["scene.slope_deg=24", "scene.fill_depth=0.372"];
    let steep = fronts_agree("24 deg", &sets, 20.0, 1.0);
    for (what, both, law) in [("0 deg", flat, 0.2), ("24 deg", steep, 1.0 / 3.0)] {
        for (name, x) in ["SI", "SI with memory"].iter().zip(&both) {
            let p = late_exponent(x);
            println!("{what}, {name}: late exponent {p:.4} (law {law:.4})");
            assert!((p - law).abs() < 0.03, "{what}, {name}: late exponent {p}");
        }
    }
}

fn loaded(file: &str, sets: &[&str]) -> wcmps::config::CaseConfig {
    case(file, sets).config
}

/// `numerics.pressure: auto` takes the cheaper scheme by the expected time steps and the
/// measured step costs, and the resolved case is the one that names that scheme (same hash).
/// Expected (SEMI_IMPLICIT_STEP_COST = 4.8): the syrup (viscous dt 5.07e-5 s against a flow
/// limit of 2.27e-3 s) goes semi-implicit at 4.8 × 5.07e-5/2.27e-3 = 0.11x the work; water (an inertial flow), the
/// channel and a case that names explicit viscosity stay weakly compressible.
#[test]
fn auto_takes_the_cheaper_scheme() {
    let auto = "numerics.pressure=auto";
    let syrup = loaded("thesis-dam-break.yaml", &[auto]);
    assert_eq!(syrup.numerics.pressure, PressureScheme::SemiImplicit);
    assert_eq!(
        syrup.numerics.viscosity,
        Some(wcmps::mps::ViscousScheme::Implicit)
    );
    let note = syrup.numerics.pressure_auto.clone().unwrap();
    assert!(note.contains("0.11x"), "{note}");
    let named = loaded(
        "thesis-dam-break.yaml",
        &["numerics.pressure=semi_implicit"],
    );
    assert_eq!(
        wcmps::config::config_hash(&syrup),
        wcmps::config::config_hash(&named)
    );
    // Water is inertial (g H²/(3ν) far above 2√(gH)): weakly compressible, in the tank too,
    // whose semi-implicit surface is not still; a syrup tank goes semi-implicit.
    for file in ["water-dam-break.yaml", "hydrostatic.yaml"] {
        let water = loaded(file, &[auto]);
        assert_eq!(water.numerics.pressure, PressureScheme::WeaklyCompressible);
        assert!(water.numerics.pressure_auto.unwrap().contains("inertial"));
    }
    let tank = loaded(
        "hydrostatic.yaml",
        &[auto, "fluid.density=1420", "fluid.viscosity=350"],
    );
    assert_eq!(tank.numerics.pressure, PressureScheme::SemiImplicit);
    let channel = loaded("poiseuille.yaml", &[auto]);
    assert_eq!(
        channel.numerics.pressure,
        PressureScheme::WeaklyCompressible
    );
    let explicit = loaded(
        "thesis-dam-break.yaml",
        &[auto, "numerics.viscosity=explicit"],
    );
    assert_eq!(
        explicit.numerics.pressure,
        PressureScheme::WeaklyCompressible
    );
    // At l0 = 0.05 m the acoustic limit (6.0e-4 s) sets the weakly-compressible step and the
    // semi-implicit one (its body-force limit, 7.1e-3 s) is 12x larger: above the 4.8x, so
    // semi-implicit at 0.40x the work (measured, 20 s on one thread: 0.90 s semi-implicit against
    // 1.51 s weakly compressible with explicit viscosity; at a cost of 15, before the solver work
    // of issue 15, this case went weakly compressible).
    let coarse = loaded("thesis-dam-break.yaml", &[auto, "numerics.spacing=0.05"]);
    assert_eq!(coarse.numerics.pressure, PressureScheme::SemiImplicit);
    assert!(coarse.numerics.pressure_auto.unwrap().contains("0.40x"));
}
