//! Hydrostatic tank (physics.md §5.1): after settling, the bed pressure is ρ g H within 3 % and no
//! particle goes through the bed; for water and for the glucose syrup.

mod common;
use common::*;
use wcmps::state::Kind;

/// The bed pressure seen by the fluid: the fluid pressure field, fitted linearly in y over the
/// lower half of the column away from the side walls, extrapolated to the bed line y = 0 and
/// averaged over [t1, t2]. Also the wall row's own mean pressure (reported, not asserted) and the
/// lowest fluid particle seen.
struct Bed {
    fluid_extrapolated: f64,
    wall_row: f64,
    exact: f64,
    exact_wall_row: f64,
    lowest: f64,
    l0: f64,
}

fn bed_pressure(sets: &[&str], t1: f64, t2: f64) -> Bed {
    bed_pressure_of("hydrostatic.yaml", sets, t1, t2)
}

/// [`bed_pressure`] of the tank in `file` (in 3D the fit also keeps 4 l0 off the side walls).
fn bed_pressure_of(file: &str, sets: &[&str], t1: f64, t2: f64) -> Bed {
    let mut sim = sim(file, sets);
    let (l0, rho, g) = (sim.params.l0, sim.params.rho, -sim.params.gravity[1]);
    let width = sim.params.bounds[1];
    let [z0, z1] = sim.params.bounds_z;
    let three = sim.state.three_d();
    let per_width = if three { l0 / (z1 - z0) } else { 1.0 };
    let depth = fluid(&sim.state).count() as f64 * l0 * l0 * per_width / width;
    let (mut fit_sum, mut fits, mut wall_sum, mut walls, mut lowest) =
        (0.0, 0, 0.0, 0, f64::INFINITY);
    run_sampling(&mut sim, t2, 0.01, |s| {
        let st = &s.state;
        for i in fluid(st) {
            lowest = lowest.min(st.y[i]);
        }
        if st.t < t1 - 1e-9 {
            return;
        }
        let across = |i: usize| !three || (st.z[i] > z0 + 4.0 * l0 && st.z[i] < z1 - 4.0 * l0);
        let inner = |x: f64| x > 4.0 * l0 && x < width - 4.0 * l0;
        let pts: Vec<(f64, f64)> = fluid(st)
            .filter(|&i| inner(st.x[i]) && across(i) && st.y[i] < 0.5 * depth)
            .map(|i| (st.y[i], st.p[i]))
            .collect();
        let n = pts.len() as f64;
        let (my, mp) = pts
            .iter()
            .fold((0.0, 0.0), |a, q| (a.0 + q.0 / n, a.1 + q.1 / n));
        let sxy: f64 = pts.iter().map(|q| (q.0 - my) * (q.1 - mp)).sum();
        let sxx: f64 = pts.iter().map(|q| (q.0 - my).powi(2)).sum();
        fit_sum += mp - sxy / sxx * my;
        fits += 1;
        for i in 0..st.len() {
            let bed = st.y[i] < 0.0 && st.y[i] > -l0 && inner(st.x[i]) && across(i);
            if st.kind[i] == Kind::Wall && bed {
                wall_sum += st.p[i];
                walls += 1;
            }
        }
    });
    Bed {
        fluid_extrapolated: fit_sum / fits as f64,
        wall_row: wall_sum / walls as f64,
        exact: rho * g * depth,
        exact_wall_row: rho * g * (depth + 0.5 * l0),
        lowest,
        l0,
    }
}

/// Bed pressure within `tol` of ρ g H (relative) and no particle through the bed.
fn check(name: &str, b: Bed, tol: f64) {
    let err = b.fluid_extrapolated / b.exact - 1.0;
    println!(
        "{name}: bed pressure from the fluid {:.1} Pa, rho g H = {:.1} Pa, error {:+.2} %; \
         wall row's own pressure {:.1} Pa against rho g (H + l0/2) = {:.1} Pa ({:+.2} %)",
        b.fluid_extrapolated,
        b.exact,
        100.0 * err,
        b.wall_row,
        b.exact_wall_row,
        100.0 * (b.wall_row / b.exact_wall_row - 1.0)
    );
    assert!(
        err.abs() < tol,
        "{name}: bed pressure error {:+.2} % exceeds {} %",
        100.0 * err,
        100.0 * tol
    );
    assert!(
        b.lowest > -0.5 * b.l0,
        "{name}: a fluid particle reached y = {} m, through the bed",
        b.lowest
    );
}

#[test]
fn water_tank_bed_pressure_is_hydrostatic() {
    check("water", bed_pressure(&[], 0.5, 1.0), 0.03);
}

/// The same tank in 3D (cases/hydrostatic-3d.yaml: 0.2 m wide and deep as in 2D, 0.1 m across,
/// l0 = 0.01 m, the collision model on): the same bound. **Not met**, so not run by `make test`
/// (`cargo test --release --test validation_hydrostatic 3d -- --ignored --nocapture`, 36 s):
/// measured −3.14 % (the wall row's own pressure −1.81 %); 0.1 m deep, −5.58 %. Without the
/// collision model a surface particle goes through a side wall within 1 s (0.78 s here). The
/// thesis's free surface is not still in 2D either (docs/hard-cases.md); in 3D it is worse.
#[test]
#[ignore]
fn water_tank_3d_bed_pressure_is_hydrostatic() {
    check(
        "water 3D",
        bed_pressure_of("hydrostatic-3d.yaml", &[], 0.5, 1.0),
        0.03,
    );
}

/// The same tank under `extrapolated` (issue 32's rest state: continuity density, walls from the
/// fluid), without the collision model: the 2D bound. Measured −0.00 %; the wall row's own
/// pressure −0.00 %.
#[test]
fn water_tank_3d_extrapolated_bed_pressure_is_hydrostatic() {
    check(
        "water 3D, extrapolated",
        bed_pressure_of(
            "hydrostatic-3d.yaml",
            &["numerics.boundary=extrapolated", "numerics.collision=false"],
            0.5,
            1.0,
        ),
        0.03,
    );
}

#[test]
fn syrup_tank_bed_pressure_is_hydrostatic() {
    let sets = ["fluid.density=1420", "fluid.viscosity=350"];
    check("syrup", bed_pressure(&sets, 0.3, 0.5), 0.03);
}

/// A spacing that does not divide the tank (0.2 m / 0.0097 m = 20.6): the walls move onto the
/// lattice (21 columns, 0.2037 m), no fluid particle starts closer than l0 to a wall particle,
/// and the tank stays hydrostatic. Before the walls were snapped, the last fluid column sat
/// 0.6 l0 from the right wall and a tank like this blew up within 0.1 s.
#[test]
fn tank_with_a_spacing_that_does_not_divide_it_stays_hydrostatic() {
    let sets = ["numerics.spacing=0.0097"];
    let s = sim("hydrostatic.yaml", &sets);
    let l0 = s.params.l0;
    assert!((s.params.bounds[1] - 21.0 * l0).abs() < 1e-12);
    assert!(s
        .params
        .adjusted
        .iter()
        .any(|a| a.contains("scene.tank_width")));
    let st = &s.state;
    let closest = fluid(st)
        .flat_map(|i| {
            (0..st.len())
                .filter(|&j| st.kind[j] == Kind::Wall)
                .map(move |j| (st.x[i] - st.x[j]).hypot(st.y[i] - st.y[j]))
        })
        .fold(f64::INFINITY, f64::min);
    assert!(
        closest > (1.0 - 1e-9) * l0,
        "fluid starts {closest} m from a wall particle (l0 = {l0} m)"
    );
    check("water, l0 = 0.0097 m", bed_pressure(&sets, 0.3, 0.6), 0.03);
}

/// The density error the series reports (mean max(n/n0 − 1, 0) over the interior fluid) against the
/// Tait compression of a column at rest, (1 + γ g (H − y)/c0²)^(1/γ) − 1, averaged over the same
/// particles: syrup tank (it settles), within 10 %. With the default c0 = 10 √(g H) the bed's
/// compression is 1 % and the mean about half of it.
#[test]
fn reported_density_error_is_the_hydrostatic_compression() {
    let mut s = sim(
        "hydrostatic.yaml",
        &["fluid.density=1420", "fluid.viscosity=350"],
    );
    run_to(&mut s, 0.5);
    let (l0, g, c0, gamma) = (
        s.params.l0,
        -s.params.gravity[1],
        s.params.c0,
        s.params.gamma,
    );
    let st = &s.state;
    let width = s.params.bounds[1];
    let depth = fluid(st).count() as f64 * l0 * l0 / width;
    let interior: Vec<usize> = fluid(st).filter(|&i| !st.surface[i]).collect();
    let expected = interior
        .iter()
        .map(|&i| {
            (1.0 + gamma * g * (depth - st.y[i]).max(0.0) / (c0 * c0)).powf(1.0 / gamma) - 1.0
        })
        .sum::<f64>()
        / interior.len() as f64;
    let d = wcmps::analysis::Diagnostics::of(st, &s.params);
    println!(
        "syrup tank at rest: mean density error {:.4} %, Tait hydrostatic {:.4} %; largest {:.4} % \
         (bed, g H/c0^2 = {:.4} %)",
        100.0 * d.density_error_mean,
        100.0 * expected,
        100.0 * d.density_error_max,
        100.0 * g * depth / (c0 * c0)
    );
    assert!(
        (d.density_error_mean / expected - 1.0).abs() < 0.10,
        "mean density error {} against {expected}",
        d.density_error_mean
    );
}

/// 3D, the semi-implicit pressure and the implicit viscosity (the syrup step of the 3D flume):
/// the syrup tank of cases/hydrostatic-3d.yaml (0.2 m deep, 0.1 m across) to the 2D bound, and
/// again with the pressure memory (`MEMORY`).
#[test]
fn semi_implicit_syrup_tank_3d_bed_pressure_is_hydrostatic() {
    let sets = [
        "fluid.density=1420",
        "fluid.viscosity=350",
        "numerics.pressure=semi_implicit",
        "numerics.collision=false",
    ];
    check(
        "syrup 3D, semi-implicit",
        bed_pressure_of("hydrostatic-3d.yaml", &sets, 0.3, 1.0),
        0.02,
    );
    let memory: Vec<&str> = sets.iter().chain(&MEMORY).copied().collect();
    check(
        "syrup 3D, semi-implicit, memory",
        bed_pressure_of("hydrostatic-3d.yaml", &memory, 0.3, 1.0),
        0.02,
    );
}

/// The semi-implicit pressure (physics.md §1.9) holds the tank up without a sound speed: the bed
/// pressure from the fluid within 2 % of ρ g H (issue 15; measured −0.00 % and −0.25 %). Syrup
/// over 0.3–2 s, water over 0.5–1 s.
#[test]
fn semi_implicit_syrup_tank_bed_pressure_is_hydrostatic() {
    let sets = [
        "fluid.density=1420",
        "fluid.viscosity=350",
        "numerics.pressure=semi_implicit",
    ];
    check("syrup, semi-implicit", bed_pressure(&sets, 0.3, 2.0), 0.02);
}

#[test]
fn semi_implicit_water_tank_bed_pressure_is_hydrostatic() {
    check(
        "water, semi-implicit",
        bed_pressure(&["numerics.pressure=semi_implicit"], 0.5, 1.0),
        0.02,
    );
}

/// A still tank over `t_end` s: the largest interior pressure error (particles deeper than 2 l0,
/// each against ρ g (H − y), relative to ρ g H), its rms (the pressure noise), and the largest
/// move of a column's top particle from its start, in l0.
fn still_tank(sets: &[&str], t_end: f64) -> (f64, f64, f64) {
    let mut sim = sim("hydrostatic.yaml", sets);
    let (l0, rho, g) = (sim.params.l0, sim.params.rho, -sim.params.gravity[1]);
    let width = sim.params.bounds[1];
    let depth = fluid(&sim.state).count() as f64 * l0 * l0 / width;
    let st = &sim.state;
    let mut tops: std::collections::BTreeMap<i64, (u32, f64)> = Default::default();
    for i in fluid(st) {
        let e = tops
            .entry((st.x[i] / l0).floor() as i64)
            .or_insert((st.id[i], f64::NEG_INFINITY));
        if st.y[i] > e.1 {
            *e = (st.id[i], st.y[i]);
        }
    }
    let start: std::collections::HashMap<u32, f64> = tops.values().copied().collect();
    let (mut worst, mut sq, mut n, mut moved) = (0.0f64, 0.0, 0usize, 0.0f64);
    run_sampling(&mut sim, t_end, 0.1, |s| {
        let st = &s.state;
        for i in fluid(st) {
            if let Some(y0) = start.get(&st.id[i]) {
                moved = moved.max((st.y[i] - y0).abs() / l0);
            }
            if s.state.t > 0.0 && st.y[i] < depth - 2.0 * l0 {
                let e = (st.p[i] - rho * g * (depth - st.y[i])) / (rho * g * depth);
                worst = worst.max(e.abs());
                sq += e * e;
                n += 1;
            }
        }
    });
    (worst, (sq / n as f64).sqrt(), moved)
}

/// Issue 15's tank, semi-implicit over 10 s, syrup: interior pressure within 3 % of
/// ρ g (H − y) (of ρ g H, at every particle deeper than 2 l0, every 0.1 s). Measured 1.09 %
/// (rms 0.10 %); WC-MPS's over its first second, printed beside it, 17.6 % (rms 4.0 %: its
/// start on the undeformed lattice rings, issue 14 part 1).
#[test]
fn semi_implicit_syrup_tank_interior_is_hydrostatic() {
    let mut sets = vec!["fluid.density=1420", "fluid.viscosity=350"];
    let (wc_worst, wc_rms, _) = still_tank(&sets, 1.0);
    sets.push("numerics.pressure=semi_implicit");
    let (worst, rms, moved) = still_tank(&sets, 10.0);
    println!(
        "syrup: semi-implicit over 10 s: interior error <= {:.2} % (rms {:.3} %), surface moved \
         {moved:.4} l0; WC-MPS over 1 s: <= {:.2} % (rms {:.3} %)",
        100.0 * worst,
        100.0 * rms,
        100.0 * wc_worst,
        100.0 * wc_rms
    );
    assert!(worst < 0.03, "interior pressure error {worst}");
}

/// The pressure memory (`MEMORY`: θ = 0.75, Δt twice the plain form's) on the still syrup tank:
/// the bed pressure within 2 % of ρ g H and the interior within 3 % of ρ g (H − y) over 10 s
/// (measured +0.23 % and 1.30 %, rms 0.18 %; θ = 1, the incremental pressure, was 7.0 % and is
/// not allowed).
#[test]
fn semi_implicit_with_memory_syrup_tank_is_hydrostatic() {
    let mut sets = vec!["fluid.density=1420", "fluid.viscosity=350"];
    sets.extend_from_slice(&MEMORY);
    check("syrup, memory", bed_pressure(&sets, 0.3, 2.0), 0.02);
    let (worst, rms, moved) = still_tank(&sets, 10.0);
    println!(
        "syrup, memory, over 10 s: interior error <= {:.2} % (rms {:.3} %), surface moved \
         {moved:.4} l0",
        100.0 * worst,
        100.0 * rms
    );
    assert!(worst < 0.03, "interior pressure error {worst}");
}

/// Issue 15's still surface: over 10 s the top particle of every column moves less than
/// 0.1 l0, both fluids, semi-implicit. Not met, so ignored with the measured numbers rather
/// than held to a bound picked to pass. Traced in the syrup tank (snapshots every 0.1 s, rows
/// of the start's lattice followed by id; the same with the memory 0.75): only the surface row
/// moves, 0.037 l0 down at 0.1 s, 0.101 at 1 s, 0.119 at 2 s, 0.128 at 10 s (the worst column
/// 0.136), a viscous settling of the p = 0 row into the row below it (that row's n/n0 1.015,
/// the next 1.011), not a compaction: the interior rises 0.01 l0 at once and then stays, and
/// the second row ends 0.023 l0 up. From 2 s to 10 s the surface moves 0.017 l0.
#[test]
#[ignore = "not met: the semi-implicit syrup tank's surface row settles 0.101 l0 in the first \
            second and 0.128 l0 (worst column 0.136) by 10 s, the rows below within 0.024 l0; \
            the water tank's surface rows slosh (the surface 1.78 l0 off, speeds up to \
            0.18 m/s), no particle leaving"]
fn semi_implicit_tank_surface_stays_still() {
    let syrup = ["fluid.density=1420", "fluid.viscosity=350"];
    for (name, fluid_sets) in [("syrup", &syrup[..]), ("water", &[][..])] {
        let mut sets = fluid_sets.to_vec();
        sets.push("numerics.pressure=semi_implicit");
        let (_, _, moved) = still_tank(&sets, 10.0);
        println!("{name}: the surface moved {moved:.4} l0 in 10 s");
        assert!(moved < 0.1, "{name}: the surface moved {moved} l0");
    }
}
