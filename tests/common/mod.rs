//! Helpers shared by the validation tests: build a simulation from a shipped case file with
//! overrides, and step it to given times.
#![allow(dead_code)]

use std::path::Path;
use wcmps::config::{load_case, LoadedCase};
use wcmps::mps::Simulation;
use wcmps::run::build_simulation;
use wcmps::state::{Kind, State};

/// The semi-implicit pressure with the memory and time step of `campaigns/thesis-semi-implicit.yaml`.
pub const MEMORY: [&str; 3] = [
    "numerics.pressure=semi_implicit",
    "numerics.ppe.memory=0.75",
    "numerics.ppe.gravity_coef=0.2",
];

/// The loaded case `cases/<file>` with `--set` overrides.
pub fn case(file: &str, sets: &[&str]) -> LoadedCase {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("cases")
        .join(file);
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    load_case(&path, &sets).unwrap_or_else(|e| panic!("{e}"))
}

/// The simulation of `cases/<file>` with `--set` overrides.
pub fn sim(file: &str, sets: &[&str]) -> Simulation {
    build_simulation(&case(file, sets))
}

/// Step to exactly `t`.
pub fn run_to(sim: &mut Simulation, t: f64) {
    while sim.state.t < t - 1e-12 {
        sim.step(t).unwrap_or_else(|e| panic!("{e}"));
    }
}

/// Step to `t_end`, calling `f` at every multiple of `every`.
pub fn run_sampling(sim: &mut Simulation, t_end: f64, every: f64, mut f: impl FnMut(&Simulation)) {
    let mut k = 1;
    f(sim);
    while sim.state.t < t_end - 1e-12 {
        let stop = (k as f64 * every).min(t_end);
        run_to(sim, stop);
        f(sim);
        k += 1;
    }
}

/// Indices of the fluid particles.
pub fn fluid(s: &State) -> impl Iterator<Item = usize> + '_ {
    (0..s.len()).filter(|&i| s.kind[i] == Kind::Fluid)
}

/// Least-squares slope of ln y against ln t.
pub fn loglog_slope(pts: &[(f64, f64)]) -> f64 {
    let n = pts.len() as f64;
    let (mx, my) = pts
        .iter()
        .fold((0.0, 0.0), |a, p| (a.0 + p.0.ln() / n, a.1 + p.1.ln() / n));
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for p in pts {
        sxy += (p.0.ln() - mx) * (p.1.ln() - my);
        sxx += (p.0.ln() - mx).powi(2);
    }
    sxy / sxx
}

/// The layer-averaged u of a channel of height `h`, one layer per spacing from the bed (NaN
/// for an empty layer), m/s.
pub fn layer_means(s: &Simulation, h: f64) -> Vec<f64> {
    let l0 = s.params.l0;
    let layers = (h / l0).round() as usize;
    let (mut sum, mut cnt) = (vec![0.0; layers], vec![0usize; layers]);
    for i in fluid(&s.state) {
        let k = ((s.state.y[i] / l0).floor().max(0.0) as usize).min(layers - 1);
        sum[k] += s.state.u[i];
        cnt[k] += 1;
    }
    sum.iter().zip(&cnt).map(|(s, &c)| s / c as f64).collect()
}

/// Largest error of the layer-averaged u of a channel of height `h` against `exact(y)` (y at
/// the layer's middle), relative to `scale`.
pub fn profile_error(s: &Simulation, h: f64, scale: f64, exact: impl Fn(f64) -> f64) -> f64 {
    let l0 = s.params.l0;
    layer_means(s, h)
        .iter()
        .enumerate()
        .filter(|(_, m)| !m.is_nan())
        .map(|(k, m)| (m - exact((k as f64 + 0.5) * l0)).abs() / scale)
        .fold(0.0, f64::max)
}

/// The Couette overrides of cases/poiseuille.yaml (top plate at 0.01 m/s).
pub const COUETTE: [&str; 3] = [
    "scene.flow=couette",
    "scene.body_force=null",
    "scene.wall_speed=0.01",
];

/// Water released on a 24° bed towards an end wall 0.12 m high, with more water than the wedge
/// behind the wall holds at rest, so that part of it goes over (tests/outflow.rs, restart.rs); on
/// cases/thesis-dam-break.yaml.
pub const OVERTOP: [&str; 12] = [
    "fluid.density=1000",
    "fluid.viscosity=1e-3",
    "scene.slope_deg=24",
    "scene.canal_length=0.5",
    "scene.wall_height=0.12",
    "scene.reservoir_length=0.3",
    "scene.fill_depth=0.1",
    "numerics.spacing=0.01",
    "numerics.collision=true",
    "run.t_end=1.0",
    "output.interval=0.05",
    "output.profile_times=[0.5]",
];
