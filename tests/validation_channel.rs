//! Periodic channel flows against the exact series (physics.md §5.2 and §5.3).

mod common;
use common::*;
use wcmps::analysis::analytic::{couette, poiseuille, poiseuille_with_drag};

#[test]
fn poiseuille_transient_and_steady() {
    let mut sim = sim("poiseuille.yaml", &[]);
    let (f, nu, h) = (0.025, 1e-4, 0.02);
    let umax = f * h * h / (8.0 * nu);
    for t in [0.2, 0.5, 1.0] {
        run_to(&mut sim, t);
        let e = profile_error(&sim, h, umax, |y| poiseuille(y, t, f, nu, h));
        println!(
            "Poiseuille t = {t} s: largest profile error {:.2} % of F L^2/(8 nu)",
            100.0 * e
        );
        assert!(
            e < 0.05,
            "transient profile error {:.2} % at t = {t} s exceeds 5 %",
            100.0 * e
        );
    }
    run_to(&mut sim, 4.0);
    let centre: Vec<f64> = fluid(&sim.state)
        .filter(|&i| (sim.state.y[i] - 0.5 * h).abs() < sim.params.l0)
        .map(|i| sim.state.u[i])
        .collect();
    let uc = centre.iter().sum::<f64>() / centre.len() as f64;
    let exact = poiseuille(0.5 * h, 4.0, f, nu, h);
    let err = uc / exact - 1.0;
    println!(
        "Poiseuille steady: centre-line {uc:.6} m/s, exact {exact:.6} (F L^2/8nu = {umax:.6}), error {:+.2} %",
        100.0 * err
    );
    assert!(
        err.abs() < 0.03,
        "centre-line error {:+.2} % exceeds 3 %",
        100.0 * err
    );
}

#[test]
fn couette_transient() {
    let v0 = 0.01;
    let mut sim = sim("poiseuille.yaml", &COUETTE);
    let (nu, h) = (1e-4, 0.02);
    for t in [0.2, 0.5, 2.0] {
        run_to(&mut sim, t);
        let e = profile_error(&sim, h, v0, |y| couette(y, t, v0, nu, h));
        println!(
            "Couette t = {t} s: largest profile error {:.2} % of V0",
            100.0 * e
        );
        assert!(
            e < 0.05,
            "Couette profile error {:.2} % at t = {t} s exceeds 5 %",
            100.0 * e
        );
    }
}

/// Side-wall friction (scene.canal_width): the channel with the drag −12 ν u / W² reaches the exact
/// steady profile of Poiseuille flow with a linear drag.
#[test]
fn side_wall_friction_matches_the_exact_steady_profile() {
    let (f, nu, h, w) = (0.025, 1e-4, 0.02, 0.02);
    let k = 12.0 * nu / (w * w);
    for scheme in ["explicit", "implicit"] {
        let v = format!("numerics.viscosity={scheme}");
        let mut sim = sim("poiseuille.yaml", &["scene.canal_width=0.02", &v]);
        run_to(&mut sim, 2.0);
        let uc = poiseuille_with_drag(0.5 * h, f, nu, h, k);
        let e = profile_error(&sim, h, uc, |y| poiseuille_with_drag(y, f, nu, h, k));
        println!(
            "side-wall friction ({scheme}), W = {w} m: centre-line exact {uc:.6} m/s (no friction \
             {:.6}); largest profile error {:.2} %",
            f * h * h / (8.0 * nu),
            100.0 * e
        );
        assert!(
            e < 0.03,
            "{scheme}: profile error {:.2} % exceeds 3 %",
            100.0 * e
        );
    }
}
