//! `particles.csv`: the particles of a state as CSV, one row per slot (for quick checks and the
//! post tests; `WCMPS_DUMP=1` writes it at the end of a run). Columns are `State` arrays by name.

use super::{write_atomic, IoError};
use crate::state::{Field, State};
use std::path::Path;

/// The columns, in file order.
const COLUMNS: [Field; 9] = [
    Field::Id,
    Field::Kind,
    Field::X,
    Field::Y,
    Field::U,
    Field::V,
    Field::P,
    Field::N,
    Field::Surface,
];

/// The columns a 3D state adds at the end.
const COLUMNS_3D: [Field; 2] = [Field::Z, Field::W];

/// Write `s` to `path` (atomically).
pub fn write_csv(path: &Path, s: &State) -> Result<(), IoError> {
    let extra: &[Field] = if s.three_d() { &COLUMNS_3D } else { &[] };
    let cols: Vec<Field> = COLUMNS.iter().chain(extra).copied().collect();
    let names: Vec<&str> = cols.iter().map(|f| f.name()).collect();
    let arrays: Vec<_> = cols.iter().map(|&f| s.array(f)).collect();
    let mut t = names.join(",") + "\n";
    for i in 0..s.len() {
        let row: Vec<String> = arrays.iter().map(|a| a.text(i)).collect();
        t.push_str(&row.join(","));
        t.push('\n');
    }
    write_atomic(path, t.as_bytes()).map_err(IoError::file(path))
}
