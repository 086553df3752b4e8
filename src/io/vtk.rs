//! VTK snapshots for ParaView: `DIR/snapshots/step_NNNNNNNN.vtu` (XML UnstructuredGrid, inline
//! base64 binary, little-endian; one vertex cell per particle, z = 0 in 2D) and `DIR/snapshots.pvd`,
//! the collection of every snapshot with its time.
//!
//! Point arrays: `pressure` (Pa), `velocity` (m/s, 3 components, w = 0 in 2D), `number_density_ratio`
//! (n/n0), `kind` (0 fluid, 1 wall, 2 ghost, 3 gate wall, 4 gate ghost), `id`, `free_surface`
//! (0/1). Particles taken out of the scene (a lifted gate) are never written.

use super::{write_atomic, IoError};
use crate::state::{Array, Field, Kind, State};
use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use vtkio::model::*;

/// One point array of a snapshot.
enum Point {
    /// A `State` array as it is, under a VTK name.
    Field(&'static str, Field),
    /// `velocity`: (u, v, 0).
    Velocity,
    /// `number_density_ratio`: n/n0.
    DensityRatio,
}

/// The point arrays, in file order.
const POINTS: [Point; 6] = [
    Point::Field("pressure", Field::P),
    Point::Velocity,
    Point::DensityRatio,
    Point::Field("kind", Field::Kind),
    Point::Field("id", Field::Id),
    Point::Field("free_surface", Field::Surface),
];

fn scalars(name: &str, data: IOBuffer) -> Attribute {
    Attribute::DataArray(DataArray {
        name: name.into(),
        elem: ElementType::Scalars {
            num_comp: 1,
            lookup_table: None,
        },
        data,
    })
}

/// The slots `keep` of one array (kinds and flags as bytes).
fn buffer(a: Array, keep: &[usize]) -> IOBuffer {
    match a {
        Array::F64(a) => IOBuffer::F64(keep.iter().map(|&i| a[i]).collect()),
        Array::U32(a) => IOBuffer::U32(keep.iter().map(|&i| a[i]).collect()),
        Array::Kind(a) => IOBuffer::U8(keep.iter().map(|&i| a[i].code()).collect()),
        Array::Bool(a) => IOBuffer::U8(keep.iter().map(|&i| a[i] as u8).collect()),
    }
}

fn point(p: &Point, s: &State, n0: f64, keep: &[usize]) -> Attribute {
    match *p {
        Point::Field(name, f) => scalars(name, buffer(s.array(f), keep)),
        Point::Velocity => {
            let mut vel = Vec::with_capacity(3 * keep.len());
            for &i in keep {
                let w = if s.three_d() { s.w[i] } else { 0.0 };
                vel.extend_from_slice(&[s.u[i], s.v[i], w]);
            }
            Attribute::DataArray(DataArray {
                name: "velocity".into(),
                elem: ElementType::Vectors,
                data: IOBuffer::F64(vel),
            })
        }
        Point::DensityRatio => scalars(
            "number_density_ratio",
            IOBuffer::F64(keep.iter().map(|&i| s.n[i] / n0).collect()),
        ),
    }
}

/// Write one snapshot to `path` (temporary file, then rename).
pub fn write_snapshot(path: &Path, s: &State, n0: f64, walls: bool) -> Result<(), IoError> {
    let keep: Vec<usize> = (0..s.len())
        .filter(|&i| !s.kind[i].is_gone() && (walls || s.kind[i] == Kind::Fluid))
        .collect();
    let n = keep.len();
    let mut pts = Vec::with_capacity(3 * n);
    for &i in &keep {
        let z = if s.three_d() { s.z[i] } else { 0.0 };
        pts.extend_from_slice(&[s.x[i], s.y[i], z]);
    }
    let piece = UnstructuredGridPiece {
        points: IOBuffer::F64(pts),
        cells: Cells {
            cell_verts: VertexNumbers::XML {
                connectivity: (0..n as u64).collect(),
                offsets: (1..=n as u64).collect(),
            },
            types: vec![CellType::Vertex; n],
        },
        data: Attributes {
            point: POINTS.iter().map(|p| point(p, s, n0, &keep)).collect(),
            cell: vec![],
        },
    };
    let vtk = Vtk {
        version: Version::new((1, 0)),
        title: format!("wcmps t = {} s, step {}", s.t, s.step),
        byte_order: ByteOrder::LittleEndian,
        file_path: None,
        data: DataSet::inline(piece),
    };
    let tmp = path.with_extension("vtu.tmp");
    let res = (|| -> Result<(), IoError> {
        let io = |source| IoError::Snapshot {
            path: path.to_path_buf(),
            source,
        };
        let f = fs::File::create(&tmp).map_err(io)?;
        let mut w = BufWriter::new(f);
        vtk.write_xml(&mut w).map_err(|source| IoError::Vtk {
            path: path.to_path_buf(),
            source,
        })?;
        w.flush().map_err(io)?;
        drop(w);
        fs::rename(&tmp, path).map_err(io)
    })();
    if res.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    res
}

/// The snapshot collection of a run folder (`snapshots.pvd`).
#[derive(Debug, Default)]
pub struct Pvd {
    /// (time s, step) of each snapshot, in order.
    pub entries: Vec<(f64, u64)>,
}

impl Pvd {
    /// File name of the snapshot of `step`, relative to the run folder.
    pub fn file_of(step: u64) -> String {
        format!("snapshots/step_{step:08}.vtu")
    }

    /// Path of the collection file.
    pub fn path(run_dir: &Path) -> PathBuf {
        run_dir.join("snapshots.pvd")
    }

    /// Read the entries of an existing collection (empty when there is none).
    pub fn read(run_dir: &Path) -> Pvd {
        let text = fs::read_to_string(Self::path(run_dir)).unwrap_or_default();
        let attr = |l: &str, k: &str| -> Option<String> {
            let a = l.find(&format!("{k}=\""))? + k.len() + 2;
            let b = a + l[a..].find('"')?;
            Some(l[a..b].to_string())
        };
        let entries = text
            .lines()
            .filter(|l| l.contains("<DataSet"))
            .filter_map(|l| {
                let t = attr(l, "timestep")?.parse().ok()?;
                let f = attr(l, "file")?;
                let step = f
                    .strip_prefix("snapshots/step_")?
                    .strip_suffix(".vtu")?
                    .parse()
                    .ok()?;
                Some((t, step))
            })
            .collect();
        Pvd { entries }
    }

    /// Rewrite the collection file atomically.
    pub fn write(&self, run_dir: &Path) -> Result<(), IoError> {
        let mut t = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
        );
        for (time, step) in &self.entries {
            t.push_str(&format!(
                "    <DataSet timestep=\"{time}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
                Self::file_of(*step)
            ));
        }
        t.push_str("  </Collection>\n</VTKFile>\n");
        let p = Self::path(run_dir);
        write_atomic(&p, t.as_bytes()).map_err(IoError::file(p))
    }
}
