//! Viscous dam-breaks of the glucose syrup at l0 = 0.02 m to 20 s against Huppert (1982a, b):
//! late-time growth exponents 1/5 (horizontal) and 1/3 (24°) within ±0.03, and the fronts over
//! 5-20 s within FRONT_TOL (RMS) of Huppert's formula, a tolerance the same runs with ν/2 or 2ν
//! fail (tests show it). Also the lifting gate against the instant one.

mod common;
use common::*;
use wcmps::analysis::analytic::{huppert_horizontal, huppert_inclined};
use wcmps::analysis::Diagnostics;
use wcmps::state::Kind;

const NU: f64 = 350.0 / 1420.0;
const Q: f64 = 0.1;
/// Largest RMS relative distance of the fronts over 5-20 s from Huppert's. Tight enough that the
/// same runs with ν/2 or 2ν fail it (`wrong_viscosity_fails_the_front_check_*`), since
/// x_f ∝ ν^(-1/5) (0°) or ν^(-1/3) (24°). Measured at l0 = 0.02 m: 1.9 % (0°) and 3.3 % (24°)
/// with the syrup's ν; 11.6 % and 21.9 % with ν/2; 13.5 % and 21.8 % with 2ν. (The former
/// bound, 15 % on x_f(20 s) alone, passed the 0° run with ν/2: +9.6 %.)
const FRONT_TOL: f64 = 0.06;
/// Largest distance of the late-time (5-20 s) growth exponent from Huppert's.
const EXPONENT_TOL: f64 = 0.03;

type Fronts = Vec<(f64, f64)>;

/// Fronts every 0.25 s to 20 s, with the syrup's viscosity times `nu_factor`.
fn fronts(slope: f64, depth: f64, nu_factor: f64) -> Fronts {
    fronts_with(slope, depth, nu_factor, &[])
}

/// `fronts` with more `--set`s (e.g. the boundary treatment).
fn fronts_with(slope: f64, depth: f64, nu_factor: f64, more: &[&str]) -> Fronts {
    let slope = format!("scene.slope_deg={slope}");
    let depth = format!("scene.fill_depth={depth}");
    let mu = format!("fluid.viscosity={}", 350.0 * nu_factor);
    let mut sets = vec!["numerics.spacing=0.02", &slope, &depth, &mu];
    sets.extend_from_slice(more);
    let mut sim = sim("thesis-dam-break.yaml", &sets);
    let mut out = Vec::new();
    run_sampling(&mut sim, 20.0, 0.25, |s| {
        out.push((s.state.t, Diagnostics::of(&s.state, &s.params).front_x));
    });
    out
}

/// The fronts `f` against Huppert's `law` (with the syrup's ν): the late-time (5-20 s) exponent
/// within EXPONENT_TOL of `exponent` and the RMS relative distance of the fronts over 5-20 s
/// within FRONT_TOL; `Err` says which failed (each failure in its own string).
fn check(
    name: &str,
    f: &[(f64, f64)],
    exponent: f64,
    law: impl Fn(f64) -> f64,
) -> Result<(), Vec<String>> {
    let late: Vec<(f64, f64)> = f.iter().copied().filter(|p| p.0 >= 5.0).collect();
    let b = loglog_slope(&late);
    let rms = (late
        .iter()
        .map(|p| (p.1 / law(p.0) - 1.0).powi(2))
        .sum::<f64>()
        / late.len() as f64)
        .sqrt();
    let (t, x) = *f.last().unwrap();
    let hx = law(t);
    println!(
        "{name}: late-time exponent (5-20 s) {b:.4} (Huppert {exponent:.4}); fronts 5-20 s \
         {:.1} % RMS from Huppert's; x_f(20 s) = {x:.4} m, Huppert {hx:.4} m ({:+.1} %)",
        100.0 * rms,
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
    let mut failed = Vec::new();
    if (b - exponent).abs() > EXPONENT_TOL {
        failed.push(format!(
            "{name}: exponent {b:.4} not within {EXPONENT_TOL} of {exponent:.4}"
        ));
    }
    if rms > FRONT_TOL {
        failed.push(format!(
            "{name}: {FRONT_FAILS} ({:.1} % RMS over 5-20 s, more than {:.0} %)",
            100.0 * rms,
            100.0 * FRONT_TOL
        ));
    }
    if failed.is_empty() {
        Ok(())
    } else {
        Err(failed)
    }
}

/// How `check` says the fronts are too far from Huppert's.
const FRONT_FAILS: &str = "fronts too far from Huppert's";

/// The 0° run with ν times `nu_factor`, checked against Huppert with the syrup's ν.
fn horizontal(nu_factor: f64) -> Result<(), Vec<String>> {
    let f = fronts(0.0, 0.2, nu_factor);
    let name = format!("0 deg, {nu_factor} nu");
    check(&name, &f, 0.2, |t| huppert_horizontal(Q, NU, t, 9.81))
}

/// The 24° run with ν times `nu_factor`, checked against Huppert with the syrup's ν.
fn inclined(nu_factor: f64) -> Result<(), Vec<String>> {
    let f = fronts(24.0, 0.311, nu_factor);
    let a = 24f64.to_radians();
    let name = format!("24 deg, {nu_factor} nu");
    check(&name, &f, 1.0 / 3.0, |t| {
        huppert_inclined(Q, NU, t, a, 9.81)
    })
}

/// Both wrong viscosities must be rejected by `check`'s front criterion (whatever the exponent).
fn rejects_wrong_viscosity(run: fn(f64) -> Result<(), Vec<String>>) {
    let passed: Vec<f64> = [0.5, 2.0]
        .into_iter()
        .filter(|&k| match run(k) {
            Err(e) if e.iter().any(|m| m.contains(FRONT_FAILS)) => {
                println!("rejected, as it must be: {}", e.join("; "));
                false
            }
            _ => true,
        })
        .collect();
    assert!(
        passed.is_empty(),
        "the fronts with nu x {passed:?} passed the front check against the syrup's nu"
    );
}

const EXTRAPOLATED: &[&str] = &["numerics.boundary=extrapolated"];

/// `horizontal` under the `extrapolated` boundary treatment (issue 32).
fn horizontal_extrapolated(nu_factor: f64) -> Result<(), Vec<String>> {
    let f = fronts_with(0.0, 0.2, nu_factor, EXTRAPOLATED);
    let name = format!("extrapolated, 0 deg, {nu_factor} nu");
    check(&name, &f, 0.2, |t| huppert_horizontal(Q, NU, t, 9.81))
}

/// `inclined` under the `extrapolated` boundary treatment.
fn inclined_extrapolated(nu_factor: f64) -> Result<(), Vec<String>> {
    let f = fronts_with(24.0, 0.311, nu_factor, EXTRAPOLATED);
    let a = 24f64.to_radians();
    let name = format!("extrapolated, 24 deg, {nu_factor} nu");
    check(&name, &f, 1.0 / 3.0, |t| {
        huppert_inclined(Q, NU, t, a, 9.81)
    })
}

/// The `extrapolated` treatment on both slopes: the same exponent and front bounds, and both
/// wrong viscosities rejected.
#[test]
fn extrapolated_fronts_follow_huppert_and_reject_wrong_viscosity() {
    horizontal_extrapolated(1.0).unwrap_or_else(|e| panic!("{}", e.join("; ")));
    inclined_extrapolated(1.0).unwrap_or_else(|e| panic!("{}", e.join("; ")));
    rejects_wrong_viscosity(horizontal_extrapolated);
    rejects_wrong_viscosity(inclined_extrapolated);
}

#[test]
fn horizontal_front_spreads_as_t_to_the_fifth() {
    horizontal(1.0).unwrap_or_else(|e| panic!("{}", e.join("; ")));
}

#[test]
fn inclined_front_spreads_as_t_to_the_third() {
    inclined(1.0).unwrap_or_else(|e| panic!("{}", e.join("; ")));
}

/// The check can fail: the 0° run with ν/2 and with 2ν is rejected.
#[test]
fn wrong_viscosity_fails_the_front_check_horizontal() {
    rejects_wrong_viscosity(horizontal);
}

/// The check can fail: the 24° run with ν/2 and with 2ν is rejected.
#[test]
fn wrong_viscosity_fails_the_front_check_inclined() {
    rejects_wrong_viscosity(inclined);
}

#[test]
fn lifting_gate_holds_the_fluid_back() {
    lifting_gate_holds_back(&[]);
}

/// The same under the `extrapolated` boundary treatment (the gate's rows take the fluid's
/// pressure, and none once clear of it).
#[test]
fn extrapolated_lifting_gate_holds_the_fluid_back() {
    lifting_gate_holds_back(EXTRAPOLATED);
}

fn lifting_gate_holds_back(more: &[&str]) {
    let run = |method: &str| {
        let m = format!("scene.gate.method={method}");
        let mut sets = vec!["numerics.spacing=0.02", m.as_str()];
        sets.extend_from_slice(more);
        let mut sim = sim("thesis-dam-break.yaml", &sets);
        // The gate's upstream face (the reservoir's end on the lattice); instant: no gate, no check.
        let st = &sim.state;
        let l = (0..st.len())
            .filter(|&i| st.kind[i].is_gate())
            .map(|i| st.x[i])
            .fold(f64::INFINITY, f64::min)
            - 0.5 * sim.params.l0;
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

/// 3D (issue 33): the 0° syrup dam-break between free-slip side walls (`scene.side_walls:
/// free_slip`, over the half width of a 0.12 m channel with its symmetry plane: 3 spacings, every
/// particle within reach of a plane) is the 2D flow: its front should be within 2 % of the 2D
/// front at the same l0 (0.02 m) at 5 and 20 s, both under the semi-implicit pressure. Measured
/// −0.29 % and −0.40 % (with the plane's particles alone in the viscous term, before the mirror
/// images of `mps::viscous::mirror`: +3.7 % at 5 s).
#[test]
fn free_slip_3d_front_is_the_2d_front() {
    let base = [
        "numerics.spacing=0.02",
        "numerics.pressure=semi_implicit",
        "run.t_end=20",
    ];
    let three = [
        "scene.dimensions=3",
        "scene.canal_width=0.12",
        "scene.symmetry=true",
        "scene.side_walls=free_slip",
    ];
    let fronts = |extra: &[&str]| {
        let sets: Vec<&str> = base.iter().chain(extra).copied().collect();
        let mut sim = sim("thesis-dam-break.yaml", &sets);
        [5.0, 20.0].map(|t| {
            run_to(&mut sim, t);
            wcmps::analysis::Diagnostics::of(&sim.state, &sim.params).front_x
        })
    };
    let (d3, d2) = (fronts(&three), fronts(&[]));
    for (k, t) in [5.0, 20.0].into_iter().enumerate() {
        let err = d3[k] / d2[k] - 1.0;
        println!(
            "free-slip 3D against 2D, 0 deg, t = {t} s: {:.4} m against {:.4} m ({:+.2} %)",
            d3[k],
            d2[k],
            100.0 * err
        );
        assert!(
            err.abs() < 0.02,
            "t = {t} s: 3D {:+.2} % off the 2D front",
            100.0 * err
        );
    }
}
