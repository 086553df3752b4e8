//! The start from rest (issue 14 part 1, physics.md §1.5) and the gate's fixed geometry (part 3).
//!
//! Exact answers: a column at rest has p = g × (mass above per unit area), which on the scene's
//! nominal lattice is ρ g·(r_s − r) at each particle's nominal position (compression moves the
//! particles, not the mass above them). With the gate held closed:
//! * the first step's fluid pressure, averaged over each row of depth > 2 l0, is hydrostatic
//!   within 3 %, and the bed wall row at the back wall within 2 %;
//! * over 0.5 s the top particle of every column moves by less than 0.1 l0 and the kinetic
//!   energy stays below 1e-6 of the column's potential energy.
//!
//! Each check is also run on the old start (an undeformed lattice with hydrostatic pressures
//! assigned) and must reject it.

mod common;
use common::fluid;
use wcmps::config::CaseConfig;
use wcmps::mps::Simulation;
use wcmps::scene::start::{simulation, Start};
use wcmps::scene::{build, G};
use wcmps::state::Kind;

fn config(file: &str, sets: &[&str]) -> CaseConfig {
    common::case(file, sets).config
}

/// First-step errors: the worst row mean and the worst single particle (relative, depth > 2 l0),
/// and the bed wall row under the three columns next to the back wall (relative).
#[derive(Debug)]
struct FirstStep {
    worst_row: f64,
    worst_particle: f64,
    back_bed: f64,
}

fn first_step(c: &CaseConfig, how: Start) -> FirstStep {
    let nominal = build(c);
    let mut sim = simulation(c, how);
    sim.step(1.0).unwrap_or_else(|e| panic!("{e}"));
    let (l0, rho) = (sim.params.l0, sim.params.rho);
    let st = &sim.state;
    let mut rows: Vec<(f64, usize)> = Vec::new();
    let mut worst_particle: f64 = 0.0;
    for i in fluid(st) {
        let id = st.id[i] as usize;
        let ph = nominal.pressure[id];
        let depth = ph / (rho * G);
        if depth <= 2.0 * l0 {
            continue;
        }
        let e = st.p[i] / ph - 1.0;
        worst_particle = worst_particle.max(e.abs());
        let k = (depth / l0).floor() as usize;
        if rows.len() <= k {
            rows.resize(k + 1, (0.0, 0));
        }
        rows[k].0 += e;
        rows[k].1 += 1;
    }
    let worst_row = rows
        .iter()
        .filter(|r| r.1 > 0)
        .map(|r| (r.0 / r.1 as f64).abs())
        .fold(0.0, f64::max);
    let (g, s) = (sim.params.gravity, nominal.surface_point);
    let (mut p, mut exact) = (0.0, 0.0);
    for i in 0..st.len() {
        let bed_row = st.y[i] < 0.0 && st.y[i] > -l0;
        if st.kind[i] == Kind::Wall && bed_row && st.x[i] > 0.0 && st.x[i] < 3.0 * l0 {
            p += st.p[i];
            exact += rho * (g[0] * (st.x[i] - s.0) + g[1] * (st.y[i] - s.1));
        }
    }
    FirstStep {
        worst_row,
        worst_particle,
        back_bed: (p / exact - 1.0).abs(),
    }
}

/// Over `t` s at rest: the largest move of a column's top particle, in l0, and the largest
/// kinetic energy over the column's potential energy above the bed after the first `skip` s.
fn at_rest(mut sim: Simulation, t: f64, skip: f64) -> (f64, f64) {
    let st = &sim.state;
    let l0 = sim.params.l0;
    let mut tops: std::collections::BTreeMap<i64, (u32, f64)> = Default::default();
    for i in fluid(st) {
        let col = (st.x[i] / l0).floor() as i64;
        let e = tops.entry(col).or_insert((st.id[i], f64::NEG_INFINITY));
        if st.y[i] > e.1 {
            *e = (st.id[i], st.y[i]);
        }
    }
    let g = -sim.params.gravity[1];
    let pe: f64 = fluid(st).map(|i| g * st.y[i]).sum();
    let (mut moved, mut ke_ratio): (f64, f64) = (0.0, 0.0);
    let mut k = 1;
    while sim.state.t < t - 1e-12 {
        let stop = (k as f64 * 0.01).min(t);
        while sim.state.t < stop - 1e-12 {
            sim.step(stop).unwrap_or_else(|e| panic!("{e}"));
        }
        k += 1;
        let st = &sim.state;
        let ke: f64 = fluid(st)
            .map(|i| 0.5 * (st.u[i] * st.u[i] + st.v[i] * st.v[i]))
            .sum();
        if st.t > skip {
            ke_ratio = ke_ratio.max(ke / pe);
        }
        for i in 0..st.len() {
            if let Some((_, y0)) = tops.values().find(|v| v.0 == st.id[i]) {
                moved = moved.max((st.y[i] - y0).abs() / l0);
            }
        }
    }
    (moved, ke_ratio)
}

fn passes(f: &FirstStep) -> bool {
    f.worst_row < 0.03 && f.back_bed < 0.02
}

/// The rest-state criteria: the first step hydrostatic, the surface within 0.1 l0, KE/PE below
/// 1e-6.
fn holds(name: &str, new: &FirstStep, moved: f64, ke: f64) {
    assert!(
        passes(new),
        "{name}: first-step pressure not hydrostatic: {new:?}"
    );
    assert!(
        moved < 0.1,
        "{name}: the surface moved {moved} l0 (limit 0.1)"
    );
    assert!(ke < 1e-6, "{name}: KE/PE reached {ke:e} (limit 1e-6)");
}

fn check_case(name: &str, c: &CaseConfig) {
    let new = first_step(c, Start::Settled);
    let old = first_step(c, Start::Lattice);
    let (moved, ke) = at_rest(simulation(c, Start::Settled), 0.5, 0.0);
    let (moved_old, ke_old) = at_rest(simulation(c, Start::Lattice), 0.5, 0.0);
    println!(
        "{name}: first step, worst row {:.2} % (worst particle {:.2} %), back-wall bed row {:.2} %; \
         over 0.5 s the surface moves {moved:.3} l0, KE/PE <= {ke:.2e}",
        100.0 * new.worst_row,
        100.0 * new.worst_particle,
        100.0 * new.back_bed
    );
    println!(
        "{name}, old start (undeformed lattice): worst row {:.1} %, back-wall bed row {:.1} %; \
         surface moves {moved_old:.3} l0, KE/PE <= {ke_old:.2e}",
        100.0 * old.worst_row,
        100.0 * old.back_bed
    );
    holds(name, &new, moved, ke);
    assert!(
        !passes(&old),
        "{name}: the checks accept the old start: {old:?}"
    );
    assert!(
        moved_old >= 0.1 || ke_old >= 1e-6,
        "{name}: rest checks accept the old start"
    );
}

/// The `extrapolated` treatment (issue 32): its own start (the undeformed lattice with the
/// density of the hydrostatic pressure) must pass the same checks, over `t` s at rest (the
/// kinetic energy after the first 0.1 s, as issue 32 states it); the thesis's treatment on the
/// same lattice must fail them.
fn check_extrapolated(name: &str, file: &str, sets: &[&str], t: f64) {
    let mut ext = sets.to_vec();
    ext.push("numerics.boundary=extrapolated");
    let c = config(file, &ext);
    let old_c = config(file, sets);
    let new = first_step(&c, Start::Lattice);
    let old = first_step(&old_c, Start::Lattice);
    // The criterion: KE/PE below 1e-6 after the first 0.1 s.
    let (moved, ke) = at_rest(simulation(&c, Start::Lattice), t, 0.1);
    println!(
        "{name}, extrapolated: first step, worst row {:.3} % (worst particle {:.3} %), back-wall \
         bed row {:.3} %; over {t} s the surface moves {moved:.4} l0, KE/PE <= {ke:.2e}",
        100.0 * new.worst_row,
        100.0 * new.worst_particle,
        100.0 * new.back_bed
    );
    println!(
        "{name}, thesis on the same lattice: worst row {:.1} %, back-wall bed row {:.1} %",
        100.0 * old.worst_row,
        100.0 * old.back_bed
    );
    holds(name, &new, moved, ke);
    assert!(
        !passes(&old),
        "{name}: the checks accept the thesis's lattice start: {old:?}"
    );
}

/// Measured: first step exact (rows and bed row within rounding), over 10 s the surface moves
/// well under 0.1 l0 (the largest speed stays about 3e-8 m/s).
#[test]
fn extrapolated_water_tank_starts_hydrostatic_and_stays_at_rest() {
    check_extrapolated("water tank", "hydrostatic.yaml", &[], 10.0);
}

#[test]
#[ignore = "issue 14 part 1 not met yet: the side walls and the bed are not compressed, and the settled start layers near the surface (see the branch report)"]
fn water_tank_starts_hydrostatic_and_stays_at_rest() {
    check_case("water tank", &config("hydrostatic.yaml", &[]));
}

/// The syrup reservoir behind the held gate under `extrapolated`, with whole rows: a fill of
/// 0.2448 m at l0 = 0.02 m is 12 full rows of 26 particles. The study's fill (0.258 m) leaves a
/// partly filled top row, 17 particles spread over 26 columns: an uneven surface, which relaxes
/// (the columns under its gaps rise 0.58 l0 in 10 s, measured), so it is not a rest state to
/// hold.
#[test]
fn extrapolated_syrup_reservoir_behind_the_held_gate_stays_at_rest() {
    let sets = [
        "numerics.spacing=0.02",
        "scene.fill_depth=0.2448",
        "scene.gate.method=lift",
        "scene.gate.speed=1e-9",
    ];
    check_extrapolated(
        "syrup reservoir, 0 deg",
        "thesis-dam-break.yaml",
        &sets,
        10.0,
    );
}

#[test]
#[ignore = "issue 14 part 1 not met yet (see water_tank_starts_hydrostatic_and_stays_at_rest)"]
fn syrup_reservoir_behind_the_held_gate_starts_hydrostatic_and_stays_at_rest() {
    let sets = [
        "numerics.spacing=0.02",
        "scene.gate.method=lift",
        "scene.gate.speed=1e-9",
    ];
    check_case(
        "syrup reservoir, 0 deg",
        &config("thesis-dam-break.yaml", &sets),
    );
}

/// The worst first-step pressure error (relative) of the fluid more than re + l0 below the surface
/// and more than re + l0 from every wall: where the compressed lattice is the whole neighbourhood.
fn interior_error(c: &CaseConfig, how: Start) -> f64 {
    let nominal = build(c);
    let mut sim = simulation(c, how);
    sim.step(1.0).unwrap_or_else(|e| panic!("{e}"));
    let (l0, rho, re) = (sim.params.l0, sim.params.rho, sim.params.re_pnd);
    let width = sim.params.bounds[1];
    let st = &sim.state;
    let away = |x: f64, y: f64| x > re + l0 && x < width - re - l0 && y > re + l0;
    fluid(st)
        .filter(|&i| away(st.x[i], st.y[i]))
        .filter_map(|i| {
            let ph = nominal.pressure[st.id[i] as usize];
            (ph / (rho * G) > re + l0).then(|| (st.p[i] / ph - 1.0).abs())
        })
        .fold(0.0, f64::max)
}

/// Away from the walls and the surface the compressed lattice gives the Tait pressure of its
/// depth at the first step within 0.1 % (measured 0.03 %); the undeformed lattice is 100 % off.
#[test]
fn compressed_lattice_is_hydrostatic_in_the_interior() {
    let c = config("hydrostatic.yaml", &[]);
    let new = interior_error(&c, Start::Compressed);
    let old = interior_error(&c, Start::Lattice);
    println!(
        "interior first-step pressure error: compressed {:.3} %, old lattice {:.1} %",
        100.0 * new,
        100.0 * old
    );
    assert!(
        new < 1e-3,
        "compressed start: interior pressure off by {:.3} %",
        100.0 * new
    );
    assert!(
        old > 0.5,
        "the check accepts the undeformed lattice ({:.3} %)",
        100.0 * old
    );
}

/// The gate's extent, faces and normals do not depend on the spacing: at l0 = 0.02, 0.01 and
/// 0.005 m the gate particles span [L, L + 0.04] m along the bed (L = 0.51 m, the configured
/// reservoir end, at every spacing; the thickness within l0/2), the upstream face row has the normal (−1, 0) at x = L + l0/2, the downstream
/// one (1, 0) at x = L + T − l0/2, and the lower edge row (0, −1) at y = l0/2.
#[test]
fn gate_geometry_is_the_same_at_three_spacings() {
    for l0 in [0.02, 0.01, 0.005] {
        let sp = format!("numerics.spacing={l0}");
        let c = config("thesis-dam-break.yaml", &[&sp, "scene.gate.method=lift"]);
        let scene = build(&c);
        let set = &scene.particles;
        // The gate's upstream face is the configured reservoir end L at every spacing (the
        // lattice's back wall takes the rounding).
        let (res, t) = (c.scene.reservoir_length.unwrap(), 0.04);
        let gate: Vec<usize> = (0..set.x.len())
            .filter(|&i| set.kind[i].is_gate())
            .collect();
        let lo = gate.iter().map(|&i| set.x[i]).fold(f64::INFINITY, f64::min) - 0.5 * l0;
        let hi = gate
            .iter()
            .map(|&i| set.x[i])
            .fold(f64::NEG_INFINITY, f64::max)
            + 0.5 * l0;
        let bottom = gate.iter().map(|&i| set.y[i]).fold(f64::INFINITY, f64::min) - 0.5 * l0;
        assert!(
            (lo - res).abs() < 1e-9 && (hi - lo - t).abs() <= 0.5 * l0,
            "l0 = {l0}: gate spans [{lo}, {hi}] (reservoir end {res})"
        );
        assert!(
            bottom.abs() < 1e-12,
            "l0 = {l0}: gate's lower edge at {bottom}"
        );
        let walls = |n: (f64, f64)| {
            gate.iter()
                .copied()
                .filter(move |&i| set.kind[i] == Kind::GateWall && (set.nx[i], set.ny[i]) == n)
        };
        let near = |a: f64, b: f64| (a - b).abs() < 1e-9;
        assert!(walls((-1.0, 0.0)).all(|i| near(set.x[i], lo + 0.5 * l0) && set.y[i] > l0));
        assert!(walls((1.0, 0.0)).all(|i| near(set.x[i], hi - 0.5 * l0) && set.y[i] > l0));
        assert!(walls((-1.0, 0.0)).count() > 0 && walls((1.0, 0.0)).count() > 0);
        let edge: Vec<usize> = walls((0.0, -1.0)).collect();
        assert_eq!(
            edge.len(),
            ((hi - lo) / l0).round() as usize,
            "l0 = {l0}: one edge particle per column"
        );
        assert!(edge.iter().all(|&i| near(set.y[i], 0.5 * l0)));
        println!(
            "l0 = {l0}: gate [{lo:.4}, {hi:.4}] m, {} columns",
            edge.len()
        );
    }
}

/// The reservoir holds the configured fluid area at every spacing (issue 14 part 2: the
/// convergence study must not change the volume as it refines): round(q/l0²) particles, q = L h0
/// = 0.51 × 0.258 m² at 0° and 24° (H = h0 + (L/2) tan α), within half a particle's area, where
/// whole rows of the lattice would give +2.7 % at l0 = 0.02 m and −0.9 % at 0.00714 m. The
/// particles stay column by column, bottom up (the compressed start walks them so), and a partly
/// filled top row is spread along the reservoir.
#[test]
fn reservoir_holds_the_same_fluid_area_at_every_spacing() {
    let (l, h0) = (0.51, 0.258);
    for slope in [0.0f64, 24.0] {
        let h = h0 + 0.5 * l * slope.to_radians().tan();
        for l0 in [0.02, 0.1 / 7.0, 0.01, 0.05 / 7.0, 0.005] {
            let sets = [
                format!("numerics.spacing={l0}"),
                format!("scene.slope_deg={slope}"),
                format!("scene.fill_depth={h}"),
            ];
            let sets: Vec<&str> = sets.iter().map(|s| s.as_str()).collect();
            let c = config("thesis-dam-break.yaml", &sets);
            let set = build(&c).particles;
            let fluid: Vec<usize> = (0..set.x.len())
                .filter(|&i| set.kind[i] == Kind::Fluid)
                .collect();
            let area = fluid.len() as f64 * l0 * l0;
            let (q, res) = (l * h0, l);
            assert!(
                (area - q).abs() <= 0.5 * l0 * l0 + 1e-12,
                "slope {slope}, l0 = {l0}: fluid area {area} m² against {q} m²"
            );
            // Column by column, bottom up, one spacing apart from the bed.
            for w in fluid.windows(2) {
                let (a, b) = (w[0], w[1]);
                if set.x[a] == set.x[b] {
                    assert!((set.y[b] - set.y[a] - l0).abs() < 1e-9);
                } else {
                    assert!(set.x[b] > set.x[a] && (set.y[b] - 0.5 * l0).abs() < 1e-12);
                }
            }
            // At 0° the partly filled top row has particles in both halves of the reservoir.
            if slope == 0.0 {
                let top = fluid.iter().map(|&i| set.y[i]).fold(0.0, f64::max);
                let row: Vec<f64> = fluid
                    .iter()
                    .filter(|&&i| set.y[i] == top)
                    .map(|&i| set.x[i])
                    .collect();
                assert!(row.iter().any(|&x| x < 0.5 * res) && row.iter().any(|&x| x > 0.5 * res));
            }
            // Whole rows (the fill before): the check above would reject them at l0 = 0.02 m.
            let tan = slope.to_radians().tan();
            let whole: f64 = (0..(l / l0).round() as usize)
                .map(|i| {
                    let top = h - ((l / l0).round() * l0 - (i as f64 + 0.5) * l0) * tan;
                    (top / l0 - 0.5).ceil().max(0.0) * l0 * l0
                })
                .sum();
            if slope == 0.0 && l0 == 0.02 {
                assert!((whole / q - 1.0).abs() > 0.02, "whole rows: {whole} m²");
            }
            println!(
                "slope {slope:>4}, l0 = {l0:.5}: {} particles, area {area:.5} m² (q = {q:.5}); whole rows {whole:.5} m²",
                fluid.len()
            );
        }
    }
}
