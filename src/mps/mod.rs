//! The method, pure: kernel, neighbour search, operators, the scheme choices, the parameters and
//! the time step by phase (viscous prediction, collisions, pressure). It depends only on
//! `state`; `crate::resolve` builds its [`Params`] from a case.

#![warn(missing_docs)]

pub mod blow_up;
pub mod cg;
pub mod coarse;
pub mod collision;
pub mod counters;
pub mod float_mode;
pub mod kernel;
pub mod neighbours;
pub mod operators;
pub mod pairs;
pub mod parallel;
pub mod params;
pub mod pressure;
pub mod schemes;
pub mod separation;
pub mod side_wall;
pub mod simd;
pub mod solver;
pub mod viscous;

pub use blow_up::BlowUp;
pub use params::Params;
pub use schemes::{
    Boundary, PressureGradient, PressureScheme, ViscousScheme, WallCondition, AUTO_IMPLICIT_RATIO,
};
pub use solver::Simulation;
pub use viscous::implicit;
