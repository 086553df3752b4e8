//! The method, pure: kernel, neighbour search, resolved parameters and the time step.

pub mod float_mode;
pub mod implicit;
pub mod kernel;
pub mod neighbours;
pub mod operators;
pub mod pairs;
pub mod params;
pub mod solver;

pub use params::Params;
pub use solver::{BlowUp, Simulation};
