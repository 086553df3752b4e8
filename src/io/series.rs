//! Rows of `series.csv` (and `/series/` of `case.h5`): typed values, what a writer needs to know
//! of a column (`ColumnSpec`; the run layer's column table implements it), and the cut back to a
//! checkpoint on resume.

use std::fs;
use std::path::Path;

/// One value of a series row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// A real number (written `{:.9e}`, or `nan`).
    F(f64),
    /// Wall-clock seconds (written `{:.3}`).
    Wall(f64),
    /// A count.
    I(u64),
    /// A label (the time-step limit).
    S(&'static str),
}

/// The type of a column's values (decides the CSV format and the HDF5 dataset type).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ValueType {
    /// `Value::F`.
    F,
    /// `Value::Wall`.
    Wall,
    /// `Value::I`.
    I,
    /// `Value::S`.
    S,
}

/// What the writers need to know of a series column.
pub trait ColumnSpec {
    /// Column name (CSV header, HDF5 dataset name).
    fn name(&self) -> &'static str;
    /// Unit (HDF5 `units` attribute).
    fn unit(&self) -> &'static str;
    /// Type of its values.
    fn ty(&self) -> ValueType;
}

/// Index of the column called `name`.
pub fn position(columns: &[impl ColumnSpec], name: &str) -> Option<usize> {
    columns.iter().position(|c| c.name() == name)
}

/// The CSV header line (no newline).
pub fn csv_header(columns: &[impl ColumnSpec]) -> String {
    let names: Vec<&str> = columns.iter().map(|c| c.name()).collect();
    names.join(",")
}

impl Value {
    /// The CSV text of the value.
    pub fn csv(&self) -> String {
        match *self {
            Value::F(v) if v.is_nan() => "nan".into(),
            Value::F(v) => format!("{v:.9e}"),
            Value::Wall(v) => format!("{v:.3}"),
            Value::I(v) => v.to_string(),
            Value::S(s) => s.to_string(),
        }
    }
}

/// A row as one CSV line (no newline).
pub fn csv_line(row: &[Value]) -> String {
    row.iter().map(Value::csv).collect::<Vec<_>>().join(",")
}

/// Cut `series.csv` back to its header and the rows with `steps` ≤ `step` (a row cut short by a
/// crash is dropped too). Returns the number of data rows kept.
pub fn truncate_csv(
    path: &Path,
    steps_col: usize,
    ncols: usize,
    step: u64,
) -> std::io::Result<usize> {
    let text = match fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(0),
        Err(e) => return Err(e),
    };
    let mut out = String::new();
    let mut kept = 0;
    for (i, line) in text.split_inclusive('\n').enumerate() {
        if i == 0 {
            out.push_str(line);
            continue;
        }
        let complete = line.ends_with('\n');
        let cols: Vec<&str> = line.trim_end().split(',').collect();
        let s = cols.get(steps_col).and_then(|c| c.parse::<u64>().ok());
        match s {
            Some(s) if complete && cols.len() == ncols && s <= step => {
                out.push_str(line);
                kept += 1;
            }
            _ => break,
        }
    }
    super::write_atomic(path, out.as_bytes())?;
    Ok(kept)
}
