//! Viscous dam-breaks of the glucose syrup at l0 = 0.02 m to 20 s against Huppert (1982a, b):
//! late-time growth exponents 1/5 (horizontal) and 1/3 (24°) within ±0.03, and the front within
//! 15 % of Huppert's formula at 20 s. Also the lifting gate against the instant one.

mod common;
use common::*;
use wcmps::analysis::analytic::{huppert_horizontal, huppert_inclined};
use wcmps::analysis::Diagnostics;
use wcmps::state::Kind;

const NU: f64 = 350.0 / 1420.0;
const Q: f64 = 0.1;

/// Fronts every 0.25 s to 20 s.
fn fronts(slope: f64, depth: f64) -> Vec<(f64, f64)> {
    let slope = format!("scene.slope_deg={slope}");
    let depth = format!("scene.fill_depth={depth}");
    let mut sim = sim(
        "thesis-dam-break.yaml",
        &["numerics.spacing=0.02", &slope, &depth],
    );
    let mut out = Vec::new();
    run_sampling(&mut sim, 20.0, 0.25, |s| {
        out.push((s.state.t, Diagnostics::of(&s.state, &s.params).front_x));
    });
    out
}

fn check(name: &str, f: &[(f64, f64)], exponent: f64, law: impl Fn(f64) -> f64) {
    let late: Vec<(f64, f64)> = f.iter().copied().filter(|p| p.0 >= 5.0).collect();
    let b = loglog_slope(&late);
    let (t, x) = *f.last().unwrap();
    let hx = law(t);
    println!(
        "{name}: late-time exponent (5-20 s) {b:.4} (Huppert {exponent:.4}); x_f(20 s) = {x:.4} m, \
         Huppert {hx:.4} m ({:+.1} %)",
        100.0 * (x / hx - 1.0)
    );
    for p in f.iter().filter(|p| [1.0, 5.0, 10.0, 20.0].contains(&p.0)) {
        println!(
            "  t = {:>4} s: x_f = {:.4} m, Huppert {:.4} m",
            p.0,
            p.1,
            law(p.0)
        );
    }
    assert!(
        (b - exponent).abs() <= 0.03,
        "{name}: exponent {b:.4} not within 0.03 of {exponent}"
    );
    assert!(
        (x / hx - 1.0).abs() <= 0.15,
        "{name}: x_f {x:.4} m not within 15 % of {hx:.4} m"
    );
}

#[test]
fn horizontal_front_spreads_as_t_to_the_fifth() {
    let f = fronts(0.0, 0.2);
    check("0 deg", &f, 0.2, |t| huppert_horizontal(Q, NU, t, 9.81));
}

#[test]
fn inclined_front_spreads_as_t_to_the_third() {
    let f = fronts(24.0, 0.311);
    let a = 24f64.to_radians();
    check("24 deg", &f, 1.0 / 3.0, |t| {
        huppert_inclined(Q, NU, t, a, 9.81)
    });
}

#[test]
fn lifting_gate_holds_the_fluid_back() {
    let run = |method: &str| {
        let m = format!("scene.gate.method={method}");
        let mut sim = sim("thesis-dam-break.yaml", &["numerics.spacing=0.02", &m]);
        let l = 0.5;
        let mut violations = 0;
        run_sampling(&mut sim, 0.5, 0.01, |s| {
            let st = &s.state;
            if !st.gate_active {
                return;
            }
            let edge = (0..st.len())
                .filter(|&i| st.kind[i].is_gate())
                .map(|i| st.y[i])
                .fold(f64::INFINITY, f64::min)
                - 0.5 * s.params.l0;
            // Downstream of the gate's upstream face, fluid can only be below the lower edge.
            violations += (0..st.len())
                .filter(|&i| st.kind[i] == Kind::Fluid && st.x[i] > l && st.y[i] > edge)
                .count();
        });
        (Diagnostics::of(&sim.state, &sim.params).front_x, violations)
    };
    let (instant, _) = run("instant");
    let (lift, violations) = run("lift");
    println!("front at 0.5 s: instant {instant:.4} m, lift {lift:.4} m; fluid above the gate's edge: {violations}");
    assert_eq!(
        violations, 0,
        "fluid passed the gate other than under its edge"
    );
    assert!(
        lift < instant,
        "the lifting gate's front ({lift}) should lag the instant one ({instant})"
    );
}
