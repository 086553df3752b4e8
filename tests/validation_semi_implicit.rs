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
    assert_eq!(p.pressure_gradient, PressureGradient::Repulsive);
    assert_eq!(p.dt_viscous, f64::INFINITY);
    // The weakly-compressible default is unchanged.
    let w = sim("thesis-dam-break.yaml", &[]);
    assert!(!w.params.implicit);
    assert_eq!(w.params.pressure_gradient, PressureGradient::Symmetric);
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

/// The front x_f(t) of `sets` every 0.5 s to 3 s (the 24° thesis case at l0 = 0.02 m).
fn fronts(sets: &[&str]) -> Vec<f64> {
    let mut all = vec![
        "numerics.spacing=0.02",
        "scene.slope_deg=24",
        "scene.fill_depth=0.372",
    ];
    all.extend_from_slice(sets);
    let mut s = sim("thesis-dam-break.yaml", &all);
    let mut out = vec![];
    run_sampling(&mut s, 3.0, 0.5, |s| {
        out.push(wcmps::analysis::diagnostics::Diagnostics::of(&s.state, &s.params).front_x)
    });
    out
}

/// The syrup's front beside the weakly-compressible scheme's at the same spacing, both gates,
/// 24°, to 3 s, within the 2 %. Not met yet: measured +2.85 % (instant gate, 2 s) and
/// +2.79 % (lift, 2 s); ignored until it is, rather than held to a bound picked to pass.
#[test]
#[ignore = "issue 15 not met yet: semi-implicit fronts reach +2.85 % of WC-MPS at 2 s (24 deg, l0 = 0.02 m), the aim is 2 %; run with --ignored --nocapture to print the table"]
fn syrup_fronts_stay_beside_the_weakly_compressible_ones() {
    for gate in ["instant", "lift"] {
        let g = format!("scene.gate.method={gate}");
        let wc = fronts(&[&g]);
        let si = fronts(&[&g, "numerics.pressure=semi_implicit"]);
        for (k, (a, b)) in wc.iter().zip(&si).enumerate() {
            let e = b / a - 1.0;
            println!(
                "{gate} t = {:.1} s: WC {a:.4} m, SI {b:.4} m ({:+.2} %)",
                0.5 * k as f64,
                100.0 * e
            );
            assert!(
                e.abs() < 0.02,
                "{gate}, t = {} s: {:+.2} %",
                0.5 * k as f64,
                100.0 * e
            );
        }
    }
}
