//! Periodic channel flows against the exact series (physics.md §5.2 and §5.3).

mod common;
use common::*;
use wcmps::analysis::analytic::{couette, poiseuille};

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
