//! What a simulation counts and times while it steps: the work counters of the benchmark and the
//! series, and the wall-clock seconds per phase of `--profile`.

use super::pressure::semi_implicit::PpeStats;
use super::viscous::implicit::SolveStats;

/// Counters for the benchmark and the series.
#[derive(Debug, Clone, Default)]
pub struct Counters {
    /// Pair evaluations (neighbour-list entries visited) in the force passes.
    pub pair_visits: u64,
    /// Particle updates of fluid particles.
    pub fluid_steps: u64,
    /// Conjugate-gradient iterations of the implicit viscosity, in all.
    pub cg_iterations: u64,
    /// The last implicit viscosity solve.
    pub last_cg: SolveStats,
    /// Conjugate-gradient iterations of the pressure Poisson equation, in all.
    pub ppe_iterations: u64,
    /// The last pressure solve.
    pub last_ppe: PpeStats,
    /// Fluid particles moved apart by the smallest-distance pass, in all.
    pub separated: u64,
}

/// Wall-clock seconds spent in each phase of the step, filled only when `Simulation::profile`
/// is on (off, it costs one branch per phase).
#[derive(Debug, Clone, Default)]
pub struct Timings {
    /// Neighbour search (displacement check and rebuilds), s.
    pub neighbours: f64,
    /// Viscous prediction, explicit or implicit, s.
    pub viscous_prediction: f64,
    /// Collisions, number density and pressure (the equation of state), s.
    pub density_pressure: f64,
    /// Number density, free surface and the pressure Poisson equation (semi-implicit), s.
    pub pressure_solve: f64,
    /// Pressure-gradient correction and the guards, s.
    pub pressure_correction: f64,
    /// Time step choice, gate and the rest, s.
    pub other: f64,
}

impl Timings {
    /// (phase, seconds) in step order.
    pub fn phases(&self) -> [(&'static str, f64); 6] {
        [
            ("neighbour search", self.neighbours),
            ("viscous prediction", self.viscous_prediction),
            ("density + pressure", self.density_pressure),
            ("pressure Poisson solve", self.pressure_solve),
            ("pressure correction", self.pressure_correction),
            ("other (dt, gate, guards)", self.other),
        ]
    }
}
