//! Periodic channel flows against the exact series (physics.md §5.2 and §5.3).

mod common;
use common::*;
use wcmps::analysis::analytic::{couette, poiseuille};
use wcmps::mps::side_wall::duct_flux_ratio;

/// Plane Poiseuille flow of cases/poiseuille.yaml with `sets`, labelled `name`: the transient
/// profiles at 0.2, 0.5 and 1 s within 5 % of F L²/(8ν) and the steady centre line at 4 s within
/// 3 % of the exact series.
fn check_poiseuille(name: &str, sets: &[&str]) {
    let mut sim = sim("poiseuille.yaml", sets);
    let (f, nu, h) = (0.025, 1e-4, 0.02);
    let umax = f * h * h / (8.0 * nu);
    for t in [0.2, 0.5, 1.0] {
        run_to(&mut sim, t);
        let e = profile_error(&sim, h, umax, |y| poiseuille(y, t, f, nu, h));
        println!(
            "{name} t = {t} s: largest profile error {:.2} % of F L^2/(8 nu)",
            100.0 * e
        );
        assert!(
            e < 0.05,
            "{name}: transient profile error {:.2} % at t = {t} s exceeds 5 %",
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
        "{name} steady: centre-line {uc:.6} m/s, exact {exact:.6} (F L^2/8nu = {umax:.6}), error {:+.2} %",
        100.0 * err
    );
    assert!(
        err.abs() < 0.03,
        "{name}: centre-line error {:+.2} % exceeds 3 %",
        100.0 * err
    );
}

#[test]
fn poiseuille_transient_and_steady() {
    check_poiseuille("Poiseuille", &[]);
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

/// Flux per unit width of the periodic channel, m²/s: Σ u l0² / period.
fn flux(sim: &wcmps::mps::Simulation) -> f64 {
    let l0 = sim.params.l0;
    let per = sim.params.period_x.unwrap();
    fluid(&sim.state).map(|i| sim.state.u[i]).sum::<f64>() * l0 * l0 / per
}

/// Side-wall friction (scene.canal_width, physics.md §5 item 8): steady uniform flow between two
/// plates a distance H apart in a canal of width W is that of an H × W duct, i.e. two open
/// channels of depth h = H/2 (mirror images about the mid-plane), whose flux per unit width is
/// 2 φ(h/W) F h³/(3ν) by the classical series. The model, with κ from the local depth, must give
/// it within 1 % at h/W = 0.1, 0.5, 1 and 2, with both viscous schemes. Without the model the
/// flux is 1/φ too large (14 % at h/W = 0.1, 19x at h/W = 2); with the old constant drag
/// 12 ν/W² it is 11 % too small at h/W = 0.1.
#[test]
fn side_wall_friction_gives_the_exact_duct_flux() {
    let (f, nu, l0): (f64, f64, f64) = (0.025, 1e-4, 0.001);
    // (h/W, W): the canal at least 10 l0 wide, so the side-wall layer (about W/√12 thick at
    // h ≫ W) spans a few spacings; the plates 2h apart (20 to 40 layers).
    for (r, w) in [(0.1, 0.1), (0.5, 0.02), (1.0, 0.01), (2.0, 0.01)] {
        let h: f64 = r * w;
        let plain = 2.0 * f * h.powi(3) / (3.0 * nu);
        let (phi, _) = duct_flux_ratio(r);
        let exact = phi * plain;
        for scheme in ["explicit", "implicit"] {
            let v = format!("numerics.viscosity={scheme}");
            let cw = format!("scene.canal_width={w}");
            let ch = format!("scene.channel_height={}", 2.0 * h);
            let sp = format!("numerics.spacing={l0}");
            let mut sim = sim("poiseuille.yaml", &[&cw, &ch, &sp, &v]);
            run_to(&mut sim, 3.0);
            let q = flux(&sim);
            let err = q / exact - 1.0;
            println!(
                "side walls ({scheme}), h/W = {r}, W = {w} m, H = {} m: flux {q:.4e} m^2/s, exact \
                 duct {exact:.4e} (phi = {phi:.4}, no side walls {plain:.4e}), error {:+.2} %",
                2.0 * h,
                100.0 * err
            );
            assert!(
                err.abs() < 0.01,
                "{scheme}, h/W = {r}: flux error {:+.2} % exceeds 1 %",
                100.0 * err
            );
        }
    }
}

/// 3D Poiseuille between plates (issue 33): the channel of cases/poiseuille.yaml extruded across
/// 6 spacings between free-slip side walls (`scene.side_walls: free_slip`), so that the flow is
/// the plane one: the transient profiles (layer means over the whole width) and the steady
/// centre line against the exact series, to the 2D test's bounds (5 %, 3 %). Measured: profile
/// errors 0.34 / 0.37 / 0.41 % at 0.2 / 0.5 / 1 s, centre line +0.20 % (2D: 0.42 %, +0.22 %).
/// With the planes' particles alone in the viscous term (only the normal part of u_j − u_i,
/// before `mps::viscous::mirror`) it was 7.23 % at 1 s and +10.52 %.
#[test]
fn poiseuille_3d_between_plates() {
    let sets = [
        "scene.dimensions=3",
        "scene.canal_width=0.006",
        "scene.side_walls=free_slip",
    ];
    check_poiseuille("3D Poiseuille", &sets);
}

/// Flux per unit width of a 3D periodic duct, m²/s: Σ u l0³ / (period × width simulated).
fn flux_3d(sim: &wcmps::mps::Simulation) -> f64 {
    let l0 = sim.params.l0;
    let per = sim.params.period_x.unwrap();
    let [z0, z1] = sim.params.bounds_z;
    fluid(&sim.state).map(|i| sim.state.u[i]).sum::<f64>() * l0 * l0 * l0 / (per * (z1 - z0))
}

/// The steady flux of the 3D duct at h/W = `r`, `w` (m) wide between no-slip side walls (the
/// half width with `symmetry`), 2h = `height` (m) between the plates, spacing `l0` (m), under the
/// semi-implicit pressure and implicit viscosity (a steady viscous flow: the syrup's scheme), at
/// 2 s (the slowest mode, h/W = 0.1's, has decayed by e⁻⁹): (simulated, exact) per unit width,
/// m²/s.
fn duct_3d(r: f64, w: f64, height: f64, symmetry: bool, l0: f64) -> (f64, f64) {
    let (f, nu) = (0.025, 1e-4);
    let h = 0.5 * height;
    let exact = duct_flux_ratio(r).0 * 2.0 * f * h.powi(3) / (3.0 * nu);
    let cw = format!("scene.canal_width={w}");
    let ch = format!("scene.channel_height={height}");
    let sp = format!("numerics.spacing={l0}");
    let sy = format!("scene.symmetry={symmetry}");
    let sets = [
        "scene.dimensions=3",
        &cw,
        &ch,
        &sp,
        &sy,
        "numerics.pressure=semi_implicit",
        "numerics.viscosity=implicit",
    ];
    let mut sim = sim("poiseuille.yaml", &sets);
    run_to(&mut sim, 2.0);
    let q = flux_3d(&sim);
    println!(
        "3D duct, h/W = {r}, W = {w} m, H = {height} m, l0 = {l0} m, symmetry {symmetry}: \
         flux {q:.5e} m^2/s, exact {exact:.5e}, error {:+.2} %",
        100.0 * (q / exact - 1.0)
    );
    (q, exact)
}

/// 3D (physics.md §1.11): the same duct solved rather than modelled. The channel between plates
/// H = 2h apart, extruded across W between no-slip side walls (`scene.dimensions: 3`), should
/// carry the duct series' flux 2 φ(h/W) F h³/(3ν) per unit width within 1 % at h/W = 0.1, 0.5
/// and 1, with 30 spacings across the narrow side (l0 = 0.5 mm); at h/W = 0.1 over the half
/// width with a symmetry plane (`scene.symmetry`), and at 0.5 both ways (the half width should
/// give the full width's flux within 0.5 %). The error is the no-slip walls' own, that of the 2D
/// plates (+0.75 % of the flux at 20 spacings, +0.17 % at 40): it falls as l0², which the square
/// duct at 20 and 30 spacings checks (an order of at least 1.5). Measured: +0.41 % (h/W = 0.1,
/// half width), +0.78 % (0.5, both ways), +0.51 % (1); at 20 spacings the square is +1.68 %
/// (order 1.88). About 55 s.
#[test]
fn duct_3d_carries_the_exact_flux() {
    let l0 = 0.0005;
    let (mut half_and_full, mut errors) = (Vec::new(), Vec::new());
    // (h/W, W, H = 2h, symmetry): the narrow side 0.015 m, 30 spacings.
    for (r, w, height, symmetry) in [
        (0.1, 0.075, 0.015, true),
        (0.5, 0.015, 0.015, false),
        (0.5, 0.015, 0.015, true),
        (1.0, 0.015, 0.03, false),
    ] {
        let (q, exact) = duct_3d(r, w, height, symmetry, l0);
        let err = q / exact - 1.0;
        errors.push((r, symmetry, err));
        if r == 0.5 {
            half_and_full.push((q, err));
        }
    }
    let (q, exact) = duct_3d(0.5, 0.015, 0.015, true, 0.00075);
    let coarse = q / exact - 1.0;
    let order = (coarse / half_and_full[1].1).ln() / 1.5f64.ln();
    println!(
        "3D square duct: error {:+.2} % at 20 spacings, {:+.2} % at 30: order {order:.2}",
        100.0 * coarse,
        100.0 * half_and_full[1].1
    );
    let d = half_and_full[1].0 / half_and_full[0].0 - 1.0;
    println!(
        "3D duct h/W = 0.5: half width against full width {:+.3} %",
        100.0 * d
    );
    assert!(
        order > 1.5,
        "the square duct's flux error converges at order {order:.2}, under 1.5"
    );
    for (r, symmetry, err) in errors {
        assert!(
            err.abs() < 0.01,
            "3D duct h/W = {r} (symmetry {symmetry}): flux error {:+.2} % exceeds 1 %",
            100.0 * err
        );
    }
    assert!(
        d.abs() < 0.005,
        "symmetry plane off the full width by {:+.3} %",
        100.0 * d
    );
}
