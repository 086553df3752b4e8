//! Checkpoints: the whole `State` plus the few run counters the outputs depend on, in one binary
//! file that a resumed run continues from bit for bit.
//!
//! Layout (little-endian): magic `WCMPSCK5`, the resolved case's `config_hash` (16 ASCII hex
//! digits), the version of the wcmps that wrote it (one length byte, then UTF-8), scalars (t,
//! step, dt, dt_limit, dt_free, v_max, a_max, gate_active, neighbour rebuilds, wall seconds so
//! far, steps per time-step limit, conjugate-gradient iterations of the viscosity and of the
//! pressure so far), the particle count and every per-particle array of `State` in declaration
//! order; then the FNV-1a 64 hash of all the bytes before it. A file whose
//! length or hash does not match is refused.
//!
//! Files are `DIR/checkpoints/step_NNNNNNNNNN.ckpt`, written to a temporary file, fsynced and
//! renamed into place; the two newest are kept.

use super::IoError;
use crate::config::fnv1a;
use crate::state::{Array, ArrayMut, DtLimit, Kind, State};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

const MAGIC: &[u8; 8] = b"WCMPSCK5";
/// Earlier formats, refused with a clear message: 1 (before the CG iteration count), 2 (before
/// the wcmps version), 3 (before the semi-implicit pressure), 4 (before the viscous warm start).
const OLD_MAGICS: [(&[u8; 8], u8, &str); 4] = [
    (b"WCMPSCK1", 1, "before the CG iteration count"),
    (b"WCMPSCK2", 2, "before the wcmps version was recorded"),
    (
        b"WCMPSCK3",
        3,
        "before the semi-implicit pressure's time-step limits and iteration count",
    ),
    (
        b"WCMPSCK4",
        4,
        "before the implicit viscosity's warm start (viscous_du, viscous_dv)",
    ),
];

/// This wcmps as checkpoints record it: the build string (`crate::build::BUILD`, the version,
/// the commit and the tree's state). A checkpoint resumes without `--resume-other-version` when
/// its first word, the package version, is this one's: those from before the commit was recorded
/// hold the bare version.
pub const WCMPS_VERSION: &str = crate::build::BUILD;

/// Whether a checkpoint's recorded `wcmps_version` is of this package version.
pub fn same_version(recorded: &str) -> bool {
    crate::build::version_of(recorded) == crate::build::VERSION
}

/// A checkpoint: the state and the run counters that are not part of it.
#[derive(Debug, Clone, PartialEq)]
pub struct Checkpoint {
    /// `config_hash` of the resolved case.
    pub config_hash: String,
    /// The wcmps that wrote it (`WCMPS_VERSION`, its build string; a bare version before the
    /// commit was recorded; at most 255 bytes are kept).
    pub wcmps_version: String,
    /// The state to continue from.
    pub state: State,
    /// Neighbour-list rebuilds so far (a series column).
    pub rebuilds: u64,
    /// Wall-clock seconds the run had taken (the series' `wall_s` continues from it).
    pub wall_s: f64,
    /// Steps for which each time-step limit was active (in `DtLimit` order).
    pub limit_steps: [u64; DtLimit::COUNT],
    /// Conjugate-gradient iterations of the implicit viscosity so far (a series column).
    pub cg_iterations: u64,
    /// Conjugate-gradient iterations of the pressure Poisson equation so far (a series column).
    pub ppe_iterations: u64,
}

/// Why a checkpoint file cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    /// The file cannot be read.
    #[error("{0}")]
    Read(#[from] std::io::Error),
    /// An earlier format: (its number, what it lacks).
    #[error(
        "written by an older wcmps (checkpoint format {0}, {1}): resume it with that version, \
         or run the case afresh"
    )]
    OldFormat(u8, &'static str),
    /// Not a checkpoint at all.
    #[error("not a wcmps checkpoint (bad magic or too short)")]
    NotACheckpoint,
    /// The stored hash does not match the bytes.
    #[error(
        "checksum mismatch (stored {stored:016x}, computed {computed:016x}): the file is corrupt or truncated"
    )]
    Checksum {
        /// The hash in the file.
        stored: u64,
        /// The hash of its bytes.
        computed: u64,
    },
    /// The scalars end early.
    #[error("truncated")]
    Truncated,
    /// An unknown time-step limit code.
    #[error("bad dt_limit code")]
    BadDtLimit,
    /// An unknown particle kind code.
    #[error("bad kind code {0}")]
    BadKind(u8),
    /// The arrays do not have the length the particle count asks for.
    #[error("{got} array bytes for {n} particles, expected {expected}")]
    ArrayBytes {
        /// Bytes present.
        got: usize,
        /// Particle count.
        n: usize,
        /// Bytes expected.
        expected: usize,
    },
}

/// Why a run folder's checkpoints cannot be resumed from.
#[derive(Debug, thiserror::Error)]
pub enum ResumeError {
    /// There are checkpoints, but none reads back.
    #[error(
        "{} holds checkpoints but none of them is valid; pass --fresh to move the results aside and start over",
        dir.display()
    )]
    NoneValid {
        /// The checkpoint folder.
        dir: PathBuf,
    },
    /// The newest valid checkpoint is of another case.
    #[error(
        "{} holds a run of a different case (checkpoint {} has config hash {found}, this case has {expected}); \
         use another --out folder, or pass --fresh to move those results aside",
        run_dir.display(),
        path.display()
    )]
    OtherCase {
        /// The run folder.
        run_dir: PathBuf,
        /// The checkpoint.
        path: PathBuf,
        /// Its config hash.
        found: String,
        /// This case's config hash.
        expected: String,
    },
    /// The newest valid checkpoint was written by another version of wcmps.
    #[error(
        "{} was written by wcmps {found}, this is wcmps {}: the resumed run would not be the run \
         either version gives alone. To resume from it deliberately pass --resume-other-version \
         (the log says so); or pass --fresh to move the results aside and start over",
        path.display(),
        WCMPS_VERSION
    )]
    OtherVersion {
        /// The checkpoint.
        path: PathBuf,
        /// The version that wrote it.
        found: String,
    },
}

/// The folder of the checkpoints of a run folder.
pub fn dir_of(run_dir: &Path) -> PathBuf {
    run_dir.join("checkpoints")
}

fn put_f64s(b: &mut Vec<u8>, a: &[f64]) {
    b.reserve(a.len() * 8);
    for v in a {
        b.extend_from_slice(&v.to_le_bytes());
    }
}

fn put_u32s(b: &mut Vec<u8>, a: &[u32]) {
    b.reserve(a.len() * 4);
    for v in a {
        b.extend_from_slice(&v.to_le_bytes());
    }
}

/// Bytes per particle of one array in the file.
fn width(a: &ArrayMut) -> usize {
    match a {
        ArrayMut::F64(_) => 8,
        ArrayMut::U32(_) => 4,
        ArrayMut::Kind(_) | ArrayMut::Bool(_) => 1,
    }
}

/// Bytes per particle of the arrays of the plane (every 2D `State` array, in declaration
/// order), and of the third dimension's arrays (written after them in 3D only).
fn particle_bytes() -> (usize, usize) {
    let mut s = State::zeroed(0);
    let plane = s.arrays_mut().iter().map(|(_, a)| width(a)).sum();
    let third = s.arrays3_mut().iter().map(|(_, a)| width(a)).sum();
    (plane, third)
}

impl Checkpoint {
    /// Serialise, checksum included.
    pub fn encode(&self) -> Vec<u8> {
        let s = &self.state;
        let n = s.len();
        let (plane, third) = particle_bytes();
        let mut b = Vec::with_capacity(128 + n * (plane + third));
        b.extend_from_slice(MAGIC);
        let mut h = [b'0'; 16];
        for (d, c) in h.iter_mut().zip(self.config_hash.bytes()) {
            *d = c;
        }
        b.extend_from_slice(&h);
        let v = &self.wcmps_version.as_bytes()[..self.wcmps_version.len().min(255)];
        b.push(v.len() as u8);
        b.extend_from_slice(v);
        b.extend_from_slice(&s.t.to_le_bytes());
        b.extend_from_slice(&s.step.to_le_bytes());
        b.extend_from_slice(&s.dt.to_le_bytes());
        b.push(s.dt_limit.code());
        b.extend_from_slice(&s.dt_free.to_le_bytes());
        b.extend_from_slice(&s.v_max.to_le_bytes());
        b.extend_from_slice(&s.a_max.to_le_bytes());
        b.push(s.gate_active as u8);
        b.extend_from_slice(&self.rebuilds.to_le_bytes());
        b.extend_from_slice(&self.wall_s.to_le_bytes());
        for c in self.limit_steps {
            b.extend_from_slice(&c.to_le_bytes());
        }
        b.extend_from_slice(&self.cg_iterations.to_le_bytes());
        b.extend_from_slice(&self.ppe_iterations.to_le_bytes());
        b.extend_from_slice(&(n as u64).to_le_bytes());
        // A 2D state's third-dimension arrays are empty: its bytes are those of a 2D format.
        for (_, a) in s.arrays().into_iter().chain(s.arrays3()) {
            match a {
                Array::F64(a) => put_f64s(&mut b, a),
                Array::U32(a) => put_u32s(&mut b, a),
                Array::Kind(a) => b.extend(a.iter().map(|k| k.code())),
                Array::Bool(a) => b.extend(a.iter().map(|&f| f as u8)),
            }
        }
        let sum = fnv1a(&b);
        b.extend_from_slice(&sum.to_le_bytes());
        b
    }

    /// Parse and verify; the error says what is wrong.
    pub fn decode(bytes: &[u8]) -> Result<Checkpoint, CheckpointError> {
        for (magic, format, lacks) in OLD_MAGICS {
            if bytes.len() >= 8 && &bytes[..8] == magic {
                return Err(CheckpointError::OldFormat(format, lacks));
            }
        }
        if bytes.len() < 8 + 16 + 8 || &bytes[..8] != MAGIC {
            return Err(CheckpointError::NotACheckpoint);
        }
        let (body, tail) = bytes.split_at(bytes.len() - 8);
        let stored = u64::from_le_bytes(tail.try_into().expect("8 bytes"));
        let computed = fnv1a(body);
        if stored != computed {
            return Err(CheckpointError::Checksum { stored, computed });
        }
        let mut r = Reader { b: body, at: 8 };
        let config_hash = String::from_utf8_lossy(r.take(16)?).into_owned();
        let len = r.u8()? as usize;
        let wcmps_version = String::from_utf8_lossy(r.take(len)?).into_owned();
        let mut s = State::zeroed(0);
        s.t = r.f64()?;
        s.step = r.u64()?;
        s.dt = r.f64()?;
        s.dt_limit = DtLimit::from_code(r.u8()?).ok_or(CheckpointError::BadDtLimit)?;
        s.dt_free = r.f64()?;
        s.v_max = r.f64()?;
        s.a_max = r.f64()?;
        s.gate_active = r.u8()? != 0;
        let rebuilds = r.u64()?;
        let wall_s = r.f64()?;
        let mut limit_steps = [0u64; DtLimit::COUNT];
        for c in limit_steps.iter_mut() {
            *c = r.u64()?;
        }
        let cg_iterations = r.u64()?;
        let ppe_iterations = r.u64()?;
        let n = r.u64()? as usize;
        // The arrays of the plane, then (3D: the file is longer by exactly those) the third
        // dimension's.
        let (plane, third) = particle_bytes();
        let got = body.len() - r.at;
        let three = n > 0 && got == n * (plane + third);
        if got != n * plane && !three {
            return Err(CheckpointError::ArrayBytes {
                got,
                n,
                expected: n * plane,
            });
        }
        for (_, a) in s.arrays_mut() {
            r.array(a, n)?;
        }
        if three {
            for (_, a) in s.arrays3_mut() {
                r.array(a, n)?;
            }
        }
        Ok(Checkpoint {
            config_hash,
            wcmps_version,
            state: s,
            rebuilds,
            wall_s,
            limit_steps,
            cg_iterations,
            ppe_iterations,
        })
    }

    /// Read and verify the checkpoint file `path`.
    pub fn read(path: &Path) -> Result<Checkpoint, CheckpointError> {
        Checkpoint::decode(&fs::read(path)?)
    }

    /// Write into `DIR/checkpoints/` (temporary file, fsync, rename, fsync of the folder) and
    /// keep the two newest. On failure the temporary file is removed and the older checkpoints
    /// are left as they were.
    pub fn write(&self, run_dir: &Path) -> Result<PathBuf, IoError> {
        let dir = dir_of(run_dir);
        fs::create_dir_all(&dir).map_err(|source| IoError::CreateDir {
            path: dir.clone(),
            source,
        })?;
        let name = format!("step_{:010}.ckpt", self.state.step);
        let path = dir.join(&name);
        let tmp = dir.join(format!(".{name}.tmp"));
        let bytes = self.encode();
        let res = (|| -> std::io::Result<()> {
            let mut f = fs::File::create(&tmp)?;
            f.write_all(&bytes)?;
            f.sync_all()?;
            drop(f);
            fs::rename(&tmp, &path)?;
            if let Ok(d) = fs::File::open(&dir) {
                let _ = d.sync_all();
            }
            Ok(())
        })();
        if let Err(source) = res {
            let _ = fs::remove_file(&tmp);
            return Err(IoError::Checkpoint { path, source });
        }
        for (_, old) in list(run_dir).into_iter().skip(2) {
            let _ = fs::remove_file(old);
        }
        Ok(path)
    }
}

/// The checkpoint files of a run folder, newest (highest step) first.
pub fn list(run_dir: &Path) -> Vec<(u64, PathBuf)> {
    let mut v: Vec<(u64, PathBuf)> = fs::read_dir(dir_of(run_dir))
        .into_iter()
        .flatten()
        .flatten()
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            let step = name
                .strip_prefix("step_")?
                .strip_suffix(".ckpt")?
                .parse()
                .ok()?;
            Some((step, e.path()))
        })
        .collect();
    v.sort_by_key(|a| std::cmp::Reverse(a.0));
    v
}

/// The newest checkpoint that reads back and verifies; corrupt ones are skipped with a warning
/// on stderr. `None` when there is no valid one.
pub fn latest_valid(run_dir: &Path) -> Option<(PathBuf, Checkpoint)> {
    for (_, path) in list(run_dir) {
        match Checkpoint::read(&path) {
            Ok(c) => return Some((path, c)),
            Err(e) => eprintln!("warning: skipping checkpoint {}: {e}", path.display()),
        }
    }
    None
}

/// What a run folder holds for a run of the case with `config_hash`: `Ok(None)` when there are no
/// checkpoints, the newest valid checkpoint when it is of this case (and of this wcmps version,
/// unless `other_version` allows another), and why not when the folder belongs to another case,
/// another version, or none of its checkpoints is valid.
pub fn find_resume(
    run_dir: &Path,
    config_hash: &str,
    other_version: bool,
) -> Result<Option<(PathBuf, Checkpoint)>, ResumeError> {
    if list(run_dir).is_empty() {
        return Ok(None);
    }
    match latest_valid(run_dir) {
        None => Err(ResumeError::NoneValid {
            dir: dir_of(run_dir),
        }),
        Some((path, c)) if c.config_hash != config_hash => Err(ResumeError::OtherCase {
            run_dir: run_dir.to_path_buf(),
            path,
            found: c.config_hash,
            expected: config_hash.to_string(),
        }),
        Some((path, c)) if !same_version(&c.wcmps_version) && !other_version => {
            Err(ResumeError::OtherVersion {
                path,
                found: c.wcmps_version,
            })
        }
        Some(found) => Ok(Some(found)),
    }
}

struct Reader<'a> {
    b: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], CheckpointError> {
        if self.at + n > self.b.len() {
            return Err(CheckpointError::Truncated);
        }
        let s = &self.b[self.at..self.at + n];
        self.at += n;
        Ok(s)
    }
    fn u8(&mut self) -> Result<u8, CheckpointError> {
        Ok(self.take(1)?[0])
    }
    fn u64(&mut self) -> Result<u64, CheckpointError> {
        Ok(u64::from_le_bytes(self.take(8)?.try_into().expect("8")))
    }
    fn f64(&mut self) -> Result<f64, CheckpointError> {
        Ok(f64::from_le_bytes(self.take(8)?.try_into().expect("8")))
    }
    fn f64s(&mut self, n: usize) -> Result<Vec<f64>, CheckpointError> {
        Ok(self
            .take(n * 8)?
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().expect("8")))
            .collect())
    }
    /// Fill one per-particle array with `n` values.
    fn array(&mut self, a: ArrayMut, n: usize) -> Result<(), CheckpointError> {
        match a {
            ArrayMut::F64(a) => *a = self.f64s(n)?,
            ArrayMut::U32(a) => *a = self.u32s(n)?,
            ArrayMut::Kind(a) => {
                *a = self
                    .take(n)?
                    .iter()
                    .map(|&c| Kind::from_code(c).ok_or(CheckpointError::BadKind(c)))
                    .collect::<Result<Vec<_>, _>>()?
            }
            ArrayMut::Bool(a) => *a = self.take(n)?.iter().map(|&c| c != 0).collect(),
        }
        Ok(())
    }

    fn u32s(&mut self, n: usize) -> Result<Vec<u32>, CheckpointError> {
        Ok(self
            .take(n * 4)?
            .chunks_exact(4)
            .map(|c| u32::from_le_bytes(c.try_into().expect("4")))
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::ParticleSet;
    use std::time::Instant;

    fn synthetic(n: usize) -> Checkpoint {
        let mut ps = ParticleSet::default();
        for i in 0..n {
            ps.fluid(i as f64 * 1e-3, (i % 97) as f64 * 1e-3);
        }
        let mut s = ps.into_state(vec![1.5; n], 30.0);
        s.t = 0.123;
        s.step = 4567;
        s.surface[3.min(n - 1)] = true;
        Checkpoint {
            config_hash: "0123456789abcdef".into(),
            wcmps_version: WCMPS_VERSION.into(),
            state: s,
            rebuilds: 9,
            wall_s: 1.25,
            limit_steps: [1, 2, 3, 4, 5, 6, 7],
            cg_iterations: 77,
            ppe_iterations: 88,
        }
    }

    #[test]
    fn round_trip_and_corruption() {
        let c = synthetic(1000);
        let b = c.encode();
        assert_eq!(Checkpoint::decode(&b).unwrap(), c);
        let mut bad = b.clone();
        bad[b.len() / 2] ^= 0x10;
        assert!(Checkpoint::decode(&bad)
            .unwrap_err()
            .to_string()
            .contains("checksum"));
        assert!(Checkpoint::decode(&b[..b.len() - 100]).is_err());
        // Earlier formats are refused with their number.
        let mut old = b.clone();
        old[..8].copy_from_slice(b"WCMPSCK2");
        let e = Checkpoint::decode(&old).unwrap_err().to_string();
        assert!(e.contains("checkpoint format 2"), "{e}");
    }

    /// Prints the time to write a checkpoint of 1e4 and 1e5 particles (see the note).
    #[test]
    fn write_time() {
        let dir = std::env::temp_dir().join(format!("wcmps-ckpt-time-{}", std::process::id()));
        for n in [10_000usize, 100_000] {
            let mut c = synthetic(n);
            let t0 = Instant::now();
            let reps = 3;
            for k in 0..reps {
                c.state.step = k;
                c.write(&dir).unwrap();
            }
            let per = t0.elapsed().as_secs_f64() / reps as f64;
            let size = fs::metadata(&list(&dir)[0].1).unwrap().len();
            eprintln!(
                "checkpoint of {n} particles: {:.1} ms, {:.2} MB (encode + checksum + write + fsync + rename)",
                per * 1e3,
                size as f64 / 1e6
            );
            assert_eq!(list(&dir).len(), 2);
            let (_, back) = latest_valid(&dir).unwrap();
            assert_eq!(back, c);
        }
        let _ = fs::remove_dir_all(&dir);
    }
}
