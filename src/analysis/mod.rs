//! Diagnostics of a state (front, depth profile, energy, volume) and the analytical solutions.

pub mod analytic;
pub mod diagnostics;
pub mod front;

pub use diagnostics::{depth_profile, front_x, Diagnostics};
