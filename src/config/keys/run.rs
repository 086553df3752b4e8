//! The keys of the case's name and fluid, and of its run and outputs.

use super::{closed, key, num, open, Key, Type};
use crate::config::schema::OutputConfig;

/// The case's name and its fluid.
pub(super) static FLUID: &[Key] = &[
    key(
        "name",
        Type::Text,
        "",
        || "the file stem".into(),
        None,
        "short name of the case",
    ),
    key(
        "fluid.density",
        Type::Number,
        "kg/m^3",
        || "required".into(),
        open(0.0, 1e5),
        "density ρ0",
    ),
    key(
        "fluid.viscosity",
        Type::Number,
        "Pa s",
        || "required".into(),
        open(0.0, 1e7),
        "dynamic viscosity μ (ν = μ/ρ0); use a small value for an almost inviscid fluid",
    ),
];

/// The run's and the outputs' keys.
pub(super) static RUN: &[Key] = &[
    key(
        "run.t_end",
        Type::Number,
        "s",
        || "required".into(),
        open(0.0, 1e5),
        "simulated end time",
    ),
    key(
        "run.threads",
        Type::Integer,
        "",
        || "all cores (or RAYON_NUM_THREADS)".into(),
        closed(1.0, 1024.0),
        "rayon threads for this case",
    ),
    key(
        "output.interval",
        Type::Number,
        "s",
        || num(OutputConfig::default().interval),
        open(0.0, 1e5),
        "interval between rows of `series.csv`",
    ),
    key(
        "output.profile_times",
        Type::Numbers,
        "s",
        || "none".into(),
        closed(0.0, 1e5),
        "times of the depth profiles h(x) (`profiles/`)",
    ),
    key(
        "output.profile_bin",
        Type::Number,
        "l0",
        || num(OutputConfig::default().profile_bin),
        closed(1.0, 20.0),
        "bin width of the depth profiles along the bed",
    ),
    key(
        "output.checkpoint_every",
        Type::Number,
        "s",
        || "every 30 wall minutes (neither set)".into(),
        open(0.0, 1e5),
        "simulated time between checkpoints (always one at the end and on SIGTERM/SIGINT)",
    ),
    key(
        "output.checkpoint_every_wall_min",
        Type::Number,
        "min",
        || "see `checkpoint_every`".into(),
        open(0.0, 1e4),
        "wall-clock time between checkpoints",
    ),
    key(
        "output.snapshot_every",
        Type::Number,
        "s",
        || "off".into(),
        open(0.0, 1e5),
        "simulated time between VTK snapshots (`snapshots/`)",
    ),
    key(
        "output.snapshot_walls",
        Type::Bool,
        "",
        || OutputConfig::default().snapshot_walls.to_string(),
        None,
        "include wall, ghost and gate particles in the snapshots",
    ),
];
