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

/// Write `s` to `path` (atomically).
pub fn write_csv(path: &Path, s: &State) -> Result<(), IoError> {
    let names: Vec<&str> = COLUMNS.iter().map(|f| f.name()).collect();
    let arrays: Vec<_> = COLUMNS.iter().map(|&f| s.array(f)).collect();
    let mut t = names.join(",") + "\n";
    for i in 0..s.len() {
        let row: Vec<String> = arrays.iter().map(|a| a.text(i)).collect();
        t.push_str(&row.join(","));
        t.push('\n');
    }
    write_atomic(path, t.as_bytes()).map_err(IoError::file(path))
}
