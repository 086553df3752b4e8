//! `DIR/case.h5`: the run's results, self-describing, appended as the run goes.
//!
//! - root attributes: `wcmps_version`, `wcmps_build` (`crate::build::BUILD`: version, commit,
//!   clean or dirty), `case_text` (the case file as read), `case_path`,
//!   `config_hash`, `resolved_json` (the resolved case), and the resolved numerics (`l0`, `rho`,
//!   `nu`, `c0`, `re_pnd`, `re_grad`, `re_lap`, `skin`, `reach`, `n0_pnd`, `n0_grad`, `n0_lap`,
//!   `lambda`, `beta`, `gamma`, `dt_acoustic_rest`, `dt_viscous`, `dt_force_rest`, `dt_max`),
//!   each with a companion `<name>_units` attribute;
//! - `/series/<column>`: one 1-D dataset per column of `series.csv` (same names and order), each
//!   with a `units` attribute; `dt_limit` is a fixed-length ASCII string;
//! - `/profiles/x` (bin centres, m), `/profiles/t` (s), `/profiles/step`, `/profiles/h` (smoothed
//!   depth, B-spline over ±2 l0) and `/profiles/h_binned` (whole particles per bin), in 3D
//!   averaged across the width, and in 3D `/profiles/h_centreline` (the smoothed depth on the
//!   centreline)
//!   (n_times × n_bins bed-normal depth, m), each with `units`.
//!
//! The file is flushed after every append, and it is opened without HDF5's file lock so that
//! h5py can read it while the run goes on (or after a crash).

use super::series::{ColumnSpec, Value, ValueType};
use super::IoError;
use crate::mps::Simulation;
use hdf5::types::{FixedAscii, VarLenUnicode};
use hdf5::{Dataset, File, H5Type};
use std::path::{Path, PathBuf};
use std::str::FromStr;

type Label = FixedAscii<16>;

/// An open `case.h5`.
pub struct CaseH5 {
    path: PathBuf,
    file: File,
    series: Vec<Dataset>,
    rows: usize,
    prof_t: Dataset,
    prof_step: Dataset,
    /// `h` (smoothed depth), `h_binned` (whole particles per bin) and, in 3D, `h_centreline`.
    prof_h: Vec<Dataset>,
    profiles: usize,
}

/// The depth datasets of `/profiles/`: the smoothed depth and the whole-particle bins (3D: averaged
/// across the width), and in 3D the smoothed depth on the centreline.
const PROFILE_DEPTHS: [&str; 3] = ["h", "h_binned", "h_centreline"];

fn err(path: &Path) -> impl Fn(hdf5::Error) -> IoError + '_ {
    move |source| IoError::Hdf5 {
        path: path.to_path_buf(),
        source,
    }
}

fn text_attr(loc: &hdf5::Location, name: &str, value: &str) -> hdf5::Result<()> {
    let v = VarLenUnicode::from_str(value).map_err(|e| hdf5::Error::from(e.to_string()))?;
    loc.new_attr::<VarLenUnicode>()
        .create(name)?
        .write_scalar(&v)
}

fn builder(path: &Path, create: bool) -> hdf5::Result<File> {
    let mut b = File::with_options();
    b.with_fapl(|p| p.file_locking(false));
    if create {
        b.create(path)
    } else {
        b.open_rw(path)
    }
}

fn resizable<T: H5Type>(g: &hdf5::Group, name: &str, units: &str) -> hdf5::Result<Dataset> {
    let ds = g.new_dataset::<T>().chunk(256).shape(0..).create(name)?;
    text_attr(&ds, "units", units)?;
    Ok(ds)
}

impl CaseH5 {
    /// Create (truncating) `path` for a fresh run.
    #[allow(clippy::too_many_arguments)]
    pub fn create(
        path: &Path,
        case_text: &str,
        case_path: &str,
        resolved_json: &str,
        config_hash: &str,
        sim: &Simulation,
        columns: &[impl ColumnSpec],
        profile_x: &[f64],
    ) -> Result<CaseH5, IoError> {
        let e = err(path);
        let file = builder(path, true).map_err(&e)?;
        (|| -> hdf5::Result<()> {
            text_attr(&file, "wcmps_version", crate::build::VERSION)?;
            text_attr(&file, "wcmps_build", crate::build::BUILD)?;
            text_attr(&file, "case_text", case_text)?;
            text_attr(&file, "case_path", case_path)?;
            text_attr(&file, "config_hash", config_hash)?;
            text_attr(&file, "resolved_json", resolved_json)?;
            let p = &sim.params;
            let g = (p.gravity[0].powi(2) + p.gravity[1].powi(2)).sqrt();
            let num: [(&str, f64, &str); 19] = [
                ("l0", p.l0, "m"),
                ("rho", p.rho, "kg/m^3"),
                ("nu", p.nu, "m^2/s"),
                ("c0", p.c0, "m/s"),
                ("re_pnd", p.re_pnd, "m"),
                ("re_grad", p.re_grad, "m"),
                ("re_lap", p.re_lap, "m"),
                ("skin", p.skin, "m"),
                ("reach", p.reach, "m"),
                ("n0_pnd", p.n0_pnd, "1"),
                ("n0_grad", p.n0_grad, "1"),
                ("n0_lap", p.n0_lap, "1"),
                ("lambda", p.lambda, "m^2"),
                ("beta", p.beta, "1"),
                ("gamma", p.gamma, "1"),
                ("dt_acoustic_rest", p.dt_acoustic(0.0), "s"),
                ("dt_viscous", p.dt_viscous, "s"),
                (
                    "dt_force_rest",
                    if g > 0.0 {
                        p.force_coef * (p.l0 / g).sqrt()
                    } else {
                        f64::INFINITY
                    },
                    "s",
                ),
                ("dt_max", p.dt_max, "s"),
            ];
            for (name, v, units) in num {
                file.new_attr::<f64>().create(name)?.write_scalar(&v)?;
                text_attr(&file, &format!("{name}_units"), units)?;
            }
            let s = file.create_group("series")?;
            text_attr(
                &s,
                "description",
                "one row per output interval; the columns of series.csv",
            )?;
            for c in columns {
                let (name, units) = (c.name(), c.unit());
                match c.ty() {
                    ValueType::S => resizable::<Label>(&s, name, units)?,
                    ValueType::I => resizable::<u64>(&s, name, units)?,
                    ValueType::F | ValueType::Wall => resizable::<f64>(&s, name, units)?,
                };
            }
            let pr = file.create_group("profiles")?;
            text_attr(
                &pr,
                "description",
                "bed-normal depth h(x) at the output.profile_times",
            )?;
            let x = pr.new_dataset::<f64>().shape(profile_x.len()).create("x")?;
            x.write_raw(profile_x)?;
            text_attr(&x, "units", "m")?;
            resizable::<f64>(&pr, "t", "s")?;
            resizable::<u64>(&pr, "step", "1")?;
            let depths = if sim.state.three_d() { 3 } else { 2 };
            for &name in &PROFILE_DEPTHS[..depths] {
                let h = pr
                    .new_dataset::<f64>()
                    .chunk((1, profile_x.len().max(1)))
                    .shape((0.., profile_x.len()))
                    .create(name)?;
                text_attr(&h, "units", "m")?;
            }
            file.flush()
        })()
        .map_err(&e)?;
        drop(file);
        Self::open(path, columns)
    }

    /// Open an existing file for appending.
    pub fn open(path: &Path, columns: &[impl ColumnSpec]) -> Result<CaseH5, IoError> {
        let e = err(path);
        let file = builder(path, false).map_err(&e)?;
        let series = columns
            .iter()
            .map(|c| file.dataset(&format!("series/{}", c.name())))
            .collect::<hdf5::Result<Vec<_>>>()
            .map_err(&e)?;
        let rows = series.first().map(|d| d.shape()[0]).unwrap_or(0);
        let prof_t = file.dataset("profiles/t").map_err(&e)?;
        let prof_step = file.dataset("profiles/step").map_err(&e)?;
        // `h` and `h_binned` always; `h_centreline` where the file has it (3D).
        let mut prof_h = Vec::new();
        for (k, name) in PROFILE_DEPTHS.iter().enumerate() {
            match file.dataset(&format!("profiles/{name}")) {
                Ok(d) => prof_h.push(d),
                Err(err) if k < 2 => return Err(e(err)),
                Err(_) => {}
            }
        }
        let profiles = prof_t.shape()[0];
        Ok(CaseH5 {
            path: path.to_path_buf(),
            file,
            series,
            rows,
            prof_t,
            prof_step,
            prof_h,
            profiles,
        })
    }

    /// Cut the series and the profiles back to the rows with step ≤ `step` (resume).
    pub fn truncate(&mut self, steps_col: usize, step: u64) -> Result<(), IoError> {
        let r = (|| -> hdf5::Result<()> {
            let steps: Vec<u64> = self.series[steps_col].read_raw()?;
            let keep = steps
                .iter()
                .take_while(|&&s| s <= step)
                .count()
                .min(self.min_rows()?);
            for d in &self.series {
                d.resize(keep)?;
            }
            self.rows = keep;
            let psteps: Vec<u64> = self.prof_step.read_raw()?;
            let pkeep = psteps.iter().take_while(|&&s| s <= step).count();
            self.prof_t.resize(pkeep)?;
            self.prof_step.resize(pkeep)?;
            for d in &self.prof_h {
                let nx = d.shape()[1];
                d.resize((pkeep, nx))?;
            }
            self.profiles = pkeep;
            self.file.flush()
        })();
        r.map_err(err(&self.path))
    }

    fn min_rows(&self) -> hdf5::Result<usize> {
        Ok(self.series.iter().map(|d| d.shape()[0]).min().unwrap_or(0))
    }

    /// Append one series row (same order as the columns) and flush.
    pub fn append_row(&mut self, row: &[Value]) -> Result<(), IoError> {
        let n = self.rows;
        let r = (|| -> hdf5::Result<()> {
            for (d, v) in self.series.iter().zip(row) {
                d.resize(n + 1)?;
                match *v {
                    Value::F(x) | Value::Wall(x) => d.write_slice(&[x][..], n..n + 1)?,
                    Value::I(x) => d.write_slice(&[x][..], n..n + 1)?,
                    Value::S(s) => {
                        let l = Label::from_ascii(s.as_bytes()).unwrap_or_default();
                        d.write_slice(&[l][..], n..n + 1)?
                    }
                }
            }
            self.file.flush()
        })();
        r.map_err(err(&self.path))?;
        self.rows += 1;
        Ok(())
    }

    /// Append one depth profile, its depths (m) in the order of the file's datasets (`h`,
    /// `h_binned`, in 3D `h_centreline`), and flush.
    pub fn append_profile(&mut self, t: f64, step: u64, depths: &[&[f64]]) -> Result<(), IoError> {
        let k = self.profiles;
        let r = (|| -> hdf5::Result<()> {
            self.prof_t.resize(k + 1)?;
            self.prof_t.write_slice(&[t][..], k..k + 1)?;
            self.prof_step.resize(k + 1)?;
            self.prof_step.write_slice(&[step][..], k..k + 1)?;
            for (d, h) in self.prof_h.iter().zip(depths) {
                let nx = d.shape()[1];
                d.resize((k + 1, nx))?;
                if nx > 0 {
                    let view = ndarray::ArrayView2::from_shape((1, nx), &h[..nx])
                        .map_err(|e| hdf5::Error::from(e.to_string()))?;
                    d.write_slice(view, ndarray::s![k..k + 1, ..])?;
                }
            }
            self.file.flush()
        })();
        r.map_err(err(&self.path))?;
        self.profiles += 1;
        Ok(())
    }
}
