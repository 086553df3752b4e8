//! wcmps: a Weakly-Compressible Moving Particle Semi-implicit (WC-MPS) solver for free-surface
//! flows of very viscous fluids, after Shakibaeinia & Jin (2010) and the glucose-syrup dam-break
//! study it reproduces.
//!
//! Data flows one way: `config` → `scene` → `mps` (the solver, pure) → `analysis` / `run`
//! (outputs). The solver knows nothing of files or progress bars.

pub mod analysis;
pub mod bench;
pub mod build;
pub mod campaign;
pub mod config;
pub mod io;
pub mod mps;
pub mod resolve;
pub mod run;
pub mod scene;
pub mod state;
