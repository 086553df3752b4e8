//! The series columns, as one table (name, unit, how the value is computed), and the writer of
//! `series.csv`. `case.h5`'s `/series/` takes its datasets, units and values from the same table.

use crate::analysis::Diagnostics;
use crate::io::series::{self, ColumnSpec, Value, ValueType};
use crate::io::IoError;
use crate::mps::Simulation;
use crate::state::Kind;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

/// What a column's value is computed from.
pub struct Ctx<'a> {
    /// The simulation after the step.
    pub sim: &'a Simulation,
    /// Its diagnostics.
    pub d: Diagnostics,
    /// Wall-clock seconds of the run so far (resumed runs included).
    pub wall_s: f64,
}

/// How a column's value is computed; the variant is the value's type.
#[derive(Clone, Copy)]
pub enum Compute {
    /// A real number.
    F(fn(&Ctx) -> f64),
    /// Wall-clock seconds.
    Wall(fn(&Ctx) -> f64),
    /// A count.
    I(fn(&Ctx) -> u64),
    /// A label.
    S(fn(&Ctx) -> &'static str),
}

/// One column of `series.csv` and `/series/` of `case.h5`.
#[derive(Clone, Copy)]
pub struct Column {
    /// Name (CSV header, HDF5 dataset).
    pub name: &'static str,
    /// Unit (HDF5 `units` attribute).
    pub unit: &'static str,
    /// The value.
    pub value: Compute,
}

impl ColumnSpec for Column {
    fn name(&self) -> &'static str {
        self.name
    }
    fn unit(&self) -> &'static str {
        self.unit
    }
    fn ty(&self) -> ValueType {
        match self.value {
            Compute::F(_) => ValueType::F,
            Compute::Wall(_) => ValueType::Wall,
            Compute::I(_) => ValueType::I,
            Compute::S(_) => ValueType::S,
        }
    }
}

impl Column {
    fn eval(&self, c: &Ctx) -> Value {
        match self.value {
            Compute::F(f) => Value::F(f(c)),
            Compute::Wall(f) => Value::Wall(f(c)),
            Compute::I(f) => Value::I(f(c)),
            Compute::S(f) => Value::S(f(c)),
        }
    }
}

const fn col(name: &'static str, unit: &'static str, value: Compute) -> Column {
    Column { name, unit, value }
}

/// The columns of `series.csv`, in file order, with their units.
pub const SERIES_COLUMNS: [Column; 20] = [
    col("t", "s", Compute::F(|c| c.sim.state.t)),
    col("dt", "s", Compute::F(|c| c.sim.state.dt)),
    col(
        "dt_limit",
        "acoustic|viscous|force|cap",
        Compute::S(|c| c.sim.state.dt_limit.name()),
    ),
    col(
        "front_x",
        "m (nose of the smoothed depth, sub-particle)",
        Compute::F(|c| c.d.front_x),
    ),
    col("max_speed", "m/s", Compute::F(|c| c.d.max_speed)),
    col("kinetic_energy", "J/m", Compute::F(|c| c.d.kinetic_energy)),
    col("fluid_volume", "m^2", Compute::F(|c| c.d.fluid_volume)),
    col("n_surface", "1", Compute::I(|c| c.d.n_surface as u64)),
    col("steps", "1", Compute::I(|c| c.sim.state.step)),
    col("max_pressure", "Pa", Compute::F(|c| c.d.max_pressure)),
    col("rebuilds", "1", Compute::I(|c| c.sim.nb.rebuilds)),
    col("wall_s", "s", Compute::Wall(|c| c.wall_s)),
    col(
        "fluid_particles",
        "1",
        Compute::I(|c| c.sim.state.count(Kind::Fluid) as u64),
    ),
    col(
        "cg_iterations",
        "1 (implicit viscosity, cumulative)",
        Compute::I(|c| c.sim.counters.cg_iterations),
    ),
    col(
        "density_error_mean",
        "1 (mean max(n/n0 - 1, 0) of interior fluid)",
        Compute::F(|c| c.d.density_error_mean),
    ),
    col(
        "density_error_max",
        "1 (largest n/n0 - 1 of interior fluid)",
        Compute::F(|c| c.d.density_error_max),
    ),
    col(
        "particles_out",
        "1 (fluid particles that left over a wall, cumulative)",
        Compute::I(|c| c.sim.state.count(Kind::Outflow) as u64),
    ),
    col(
        "outflow_volume",
        "m^2 (their area per unit width: l0^2 each; 3D: l0^3 over the width)",
        Compute::F(|c| {
            let p = &c.sim.params;
            let each = if c.sim.state.three_d() {
                p.l0 * p.l0 * p.l0 / (p.bounds_z[1] - p.bounds_z[0])
            } else {
                p.l0 * p.l0
            };
            c.sim.state.count(Kind::Outflow) as f64 * each
        }),
    ),
    col(
        "front_x_particle",
        "m (furthest near-bed particle joined to the body, + l0/2)",
        Compute::F(|c| c.d.front_x_particle),
    ),
    col(
        "ppe_iterations",
        "1 (pressure Poisson equation, semi-implicit; cumulative)",
        Compute::I(|c| c.sim.counters.ppe_iterations),
    ),
];

/// The columns a 3D run adds after [`SERIES_COLUMNS`] (`front_x` is then the front of the whole
/// width's fluid: its area ahead is the width's).
pub const SERIES_COLUMNS_3D: [Column; 1] = [col(
    "front_x_centreline",
    "m (front_x of the fluid within l0 of the centreline plane)",
    Compute::F(|c| crate::analysis::front::front_centreline(&c.sim.state, &c.sim.params)),
)];

/// The columns of a run's `series.csv`: [`SERIES_COLUMNS`], and in 3D [`SERIES_COLUMNS_3D`].
pub fn columns(three_d: bool) -> Vec<Column> {
    let extra: &[Column] = if three_d { &SERIES_COLUMNS_3D } else { &[] };
    SERIES_COLUMNS.iter().chain(extra).copied().collect()
}

/// The row of `sim` after `wall_s` wall-clock seconds.
pub fn row(sim: &Simulation, wall_s: f64) -> Vec<Value> {
    let c = Ctx {
        sim,
        d: Diagnostics::of(&sim.state, &sim.params),
        wall_s,
    };
    columns(sim.state.three_d())
        .iter()
        .map(|col| col.eval(&c))
        .collect()
}

/// Column index of `steps` (rows are cut back to a checkpoint by it).
pub(crate) fn steps_col() -> usize {
    series::position(&SERIES_COLUMNS, "steps").expect("a steps column")
}

/// `series.csv`, open for appending.
pub(super) struct SeriesCsv {
    path: PathBuf,
    file: fs::File,
}

impl SeriesCsv {
    /// A new file with the header of `cols`.
    pub(super) fn create(dir: &Path, cols: &[Column]) -> Result<SeriesCsv, IoError> {
        let path = dir.join("series.csv");
        let mut file = fs::File::create(&path).map_err(IoError::file(&path))?;
        writeln!(file, "{}", series::csv_header(cols)).map_err(IoError::file(&path))?;
        Ok(SeriesCsv { path, file })
    }

    /// The existing file of `cols`, cut back to the rows with steps ≤ `step`.
    pub(super) fn reopen(dir: &Path, step: u64, cols: &[Column]) -> Result<SeriesCsv, IoError> {
        let path = dir.join("series.csv");
        series::truncate_csv(&path, steps_col(), cols.len(), step).map_err(IoError::file(&path))?;
        let file = fs::OpenOptions::new()
            .append(true)
            .create(true)
            .open(&path)
            .map_err(IoError::file(&path))?;
        Ok(SeriesCsv { path, file })
    }

    /// Append one row and flush.
    pub(super) fn write(&mut self, row: &[Value]) -> Result<(), IoError> {
        writeln!(self.file, "{}", series::csv_line(row)).map_err(IoError::file(&self.path))?;
        self.file.flush().map_err(IoError::file(&self.path))
    }

    /// Flush (best effort: before an error is reported).
    pub(super) fn flush(&mut self) {
        let _ = self.file.flush();
    }

    /// Flush to disk.
    pub(super) fn sync(&self) -> Result<(), IoError> {
        self.file.sync_all().map_err(IoError::file(&self.path))
    }
}
