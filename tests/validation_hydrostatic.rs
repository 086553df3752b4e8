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
    let mut sim = sim("hydrostatic.yaml", sets);
    let (l0, rho, g) = (sim.params.l0, sim.params.rho, -sim.params.gravity[1]);
    let width = sim.params.bounds[1];
    let depth = fluid(&sim.state).count() as f64 * l0 * l0 / width;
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
        let inner = |x: f64| x > 4.0 * l0 && x < width - 4.0 * l0;
        let pts: Vec<(f64, f64)> = fluid(st)
            .filter(|&i| inner(st.x[i]) && st.y[i] < 0.5 * depth)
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
            if st.kind[i] == Kind::Wall && st.y[i] < 0.0 && st.y[i] > -l0 && inner(st.x[i]) {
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

fn check(name: &str, b: Bed) {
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
        err.abs() < 0.03,
        "{name}: bed pressure error {:+.2} % exceeds 3 %",
        100.0 * err
    );
    assert!(
        b.lowest > -0.5 * b.l0,
        "{name}: a fluid particle reached y = {} m, through the bed",
        b.lowest
    );
}

#[test]
fn water_tank_bed_pressure_is_hydrostatic() {
    check("water", bed_pressure(&[], 0.5, 1.0));
}

#[test]
fn syrup_tank_bed_pressure_is_hydrostatic() {
    let sets = ["fluid.density=1420", "fluid.viscosity=350"];
    check("syrup", bed_pressure(&sets, 0.3, 0.5));
}
